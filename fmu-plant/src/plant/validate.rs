//! The rules that relate several parameters. Each variable's own range, finiteness and
//! choices come from its declaration ([`fmu_export::declared_problems`], which
//! [`super::Plant::validate`] runs first); what is here is what no single declaration
//! can say. Each rule is checked only where the variables it relates passed their own
//! checks, so that one bad value gives one message, about itself.

use fmu_export::Problem;

use super::{MountType, PlantParams};

/// The problems of `p` that involve more than one parameter, each naming the variable
/// and value to change.
pub fn relations(p: &PlantParams) -> Vec<Problem> {
    let mut v = Vec::new();
    // Conditions are written so that NaN fails them.
    let mut check = |ok: bool, name: &'static str, value: f64, reason: String| {
        if !ok {
            v.push(Problem::new(name, value, reason));
        }
    };
    let positive = |x: f64| x > 0.0 && x.is_finite();

    let (d, pitch) = (p.array.d, p.array.p);
    if positive(d) && positive(pitch) {
        check(
            pitch > d,
            "array.P",
            pitch,
            format!("must exceed array.D = {d} mm"),
        );
    }

    let k = &p.linkage;
    let geometry = positive(k.l) && positive(k.stroke) && k.e.is_finite();
    if geometry {
        check(
            k.stroke <= 2.0 * k.l,
            "linkage.stroke",
            k.stroke,
            format!("must lie in (0, 2 linkage.L] = (0, {}] mm", 2.0 * k.l),
        );
    }
    if geometry && k.stroke <= 2.0 * k.l {
        check(
            k.stroke + k.e.abs() <= 2.0 * k.l,
            "linkage.e",
            k.e,
            format!(
                "linkage undefined: need linkage.stroke + |linkage.e| <= 2 linkage.L = {} mm",
                2.0 * k.l
            ),
        );
    }
    let linkage = p.linkage();
    let (lo, hi) = (linkage.beta_min(), linkage.beta_max());
    let hw_ok = k.beta_hw > 0.0 && k.beta_hw <= 90.0;
    if geometry && k.stroke + k.e.abs() <= 2.0 * k.l && hw_ok {
        check(
            k.beta_offset.is_finite() && lo < hi,
            "linkage.beta_offset",
            k.beta_offset,
            format!("the tilt range [{lo}, {hi}] deg is empty within +-linkage.beta_hw"),
        );
    }

    let m = &p.mech;
    if m.tau_c >= 0.0 && m.tau_c.is_finite() {
        check(
            m.tau_s >= m.tau_c,
            "mech.tau_s",
            m.tau_s,
            format!("must be >= mech.tau_c = {} N.m", m.tau_c),
        );
    }
    if positive(m.h) && positive(m.j) && positive(m.k_v) && m.b >= 0.0 {
        // Classical RK4 is stable for h·λ ≤ 2.78 on the real axis; the servo and the
        // viscous term give λ = (K_v + b)·(180/π)/J. Beyond it the tilt oscillates.
        let h_max = 2.78 * m.j / ((m.k_v + m.b) * 180.0 / std::f64::consts::PI);
        check(
            m.h <= h_max,
            "mech.h",
            m.h,
            format!(
                "RK4 is unstable for the servo beyond h = 2.78 J / ((K_v + b) 180/pi) = {h_max:.4} s"
            ),
        );
    }
    // The limits come out clamped to ±beta_hw even for an invalid geometry (reported
    // above), which still bounds where a start tilt can be.
    if p.mount() == MountType::Tracker && !m.start_aligned && lo < hi {
        check(
            m.beta_start >= lo && m.beta_start <= hi,
            "mech.beta_start",
            m.beta_start,
            format!(
                "must lie within the linkage limits [{lo}, {hi}] deg when mech.start_aligned = false"
            ),
        );
    }

    let s = &p.sensor;
    if s.noise_start.is_finite() {
        check(
            s.noise_stop >= s.noise_start,
            "sensor.noise_stop",
            s.noise_stop,
            format!("must be >= sensor.noise_start = {} s", s.noise_start),
        );
    }
    v
}
