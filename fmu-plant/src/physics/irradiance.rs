//! Irradiance (MODEL.md §3): Kasten–Young air mass, Meinel clear-sky transmittance,
//! DNI (normalised to `I_peak` at solar noon, raw Meinel, or external), the canyon
//! factor ξ of the tube array, and the effective irradiance on tracker and fixed mount.
//! No diffuse component, no glass loss (the paper's numbers show none).

use super::clamp;

/// Kasten–Young (1989) air mass, θ_z in degrees:
/// `AM = 1 / (cos θ_z + 0.50572 · (96.07995 − θ_z)^−1.6364)`.
///
/// Only meaningful above the horizon; θ_z is clamped to [0°, 90°] so the value stays
/// finite (the formula's pole is at 96.08°). [`meinel`] is 0 below the horizon anyway.
pub fn air_mass(zenith: f64) -> f64 {
    let z = clamp(zenith, 0.0, 90.0);
    air_mass_with_cos(z, z.to_radians().cos())
}

/// [`air_mass`] when cos θ_z (= sin α) is already known, saving a cosine per call.
#[inline]
pub fn air_mass_with_cos(zenith: f64, cos_zenith: f64) -> f64 {
    let z = clamp(zenith, 0.0, 90.0);
    1.0 / (cos_zenith.max(0.0) + 0.50572 * (96.07995 - z).powf(-1.6364))
}

/// Meinel clear-sky beam transmittance `M(θ_z) = 0.7^(AM^0.678)`; 0 for θ_z ≥ 90°.
///
/// The paper's form. What runs per RK4 stage is [`meinel_fast`] and [`meinel_many`],
/// the same expression rewritten as a chain of `ln` and `exp`; a test pins them to
/// this one.
pub fn meinel(zenith: f64) -> f64 {
    if zenith >= 90.0 || zenith.is_nan() {
        return 0.0;
    }
    0.7f64.powf(air_mass(zenith).powf(0.678))
}

/// [`meinel`] in the form that runs (see [`meinel_many`]).
pub fn meinel_fast(zenith: f64) -> f64 {
    if zenith >= 90.0 || zenith.is_nan() {
        return 0.0;
    }
    meinel_fast_with_cos(zenith, zenith.to_radians().cos())
}

/// [`meinel_fast`] when cos θ_z is already known.
#[inline]
pub fn meinel_fast_with_cos(zenith: f64, cos_zenith: f64) -> f64 {
    meinel_each([zenith], [cos_zenith])[0]
}

/// [`meinel_fast_with_cos`] for several zeniths at once, lane by lane (bit-identical per
/// lane): the call chains are independent and interleaving them overlaps their latency.
///
/// Evaluated as `exp(ln 0.7 · exp(0.678 · ln AM))` with
/// `ln AM = −ln(cos θ_z + 0.50572 · exp(−1.6364 · ln(96.07995 − θ_z)))`: the same
/// expression as `0.7^(AM^0.678)`, with two ln and three exp instead of three `powf`.
pub fn meinel_each<const N: usize>(zenith: [f64; N], cos_zenith: [f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    meinel_many(&zenith, &cos_zenith, &mut out);
    out
}

/// [`meinel_each`] for a run-time number of zeniths: `out[i] = M(zenith[i])` given
/// `cos_zenith[i]` (all three slices of the same length); one loop per step of the
/// formula, so the libm calls of different lanes overlap.
pub fn meinel_many(zenith: &[f64], cos_zenith: &[f64], out: &mut [f64]) {
    let n = zenith.len();
    let (cos_zenith, out) = (&cos_zenith[..n], &mut out[..n]);
    // Lanes below the horizon run on the clamped zenith (finite) and are dropped.
    // `out` holds the intermediate of each lane until the last loop.
    for (o, &z) in out.iter_mut().zip(zenith) {
        *o = (96.07995 - clamp(z, 0.0, 90.0)).ln(); // ln(96.07995 − θ_z)
    }
    for o in out.iter_mut() {
        *o = (-1.6364 * *o).exp(); // (96.07995 − θ_z)^−1.6364
    }
    for (o, &c) in out.iter_mut().zip(cos_zenith) {
        *o = -(c.max(0.0) + 0.50572 * *o).ln(); // ln AM
    }
    for o in out.iter_mut() {
        *o = (0.678 * *o).exp(); // AM^0.678
    }
    for (o, &z) in out.iter_mut().zip(zenith) {
        *o = if z >= 90.0 || z.is_nan() {
            0.0
        } else {
            (LN_0_7 * *o).exp()
        };
    }
}

/// ln 0.7.
const LN_0_7: f64 = -0.35667494393873245;

/// The day's solar-noon zenith `θ_noon = |φ − δ|`, degrees.
pub fn noon_zenith(latitude: f64, declination: f64) -> f64 {
    (latitude - declination).abs()
}

/// The day's DNI scale `k` such that clear-sky `DNI = k · M(θ_z)`:
///
/// - `I_peak > 0`: `k = I_peak / M(θ_noon)`, so DNI equals `I_peak` at solar noon;
///   `k = 0` when θ_noon ≥ 90° (polar night: the sun never rises);
/// - `I_peak ≤ 0`: raw Meinel, `k = I_sc`.
///
/// Constant over a day, so computed once per day.
pub fn dni_scale(i_peak: f64, i_sc: f64, theta_noon: f64) -> f64 {
    if i_peak > 0.0 {
        let m_noon = meinel_fast(theta_noon);
        // M(θ) ≥ M(90⁻) ≈ 0.015 above the horizon, so the ratio is finite.
        if m_noon > 0.0 { i_peak / m_noon } else { 0.0 }
    } else {
        i_sc
    }
}

/// Clear-sky DNI `k · M(θ_z)` with `k` from [`dni_scale`].
pub fn clear_sky_dni(scale: f64, zenith: f64, cos_zenith: f64) -> f64 {
    scale * meinel_fast_with_cos(zenith, cos_zenith)
}

/// External DNI from the `dni_in` input (`sky.source = 2`). A negative or non-finite
/// input is treated as 0: a DNI below zero has no physical meaning, and a measured
/// series may carry small negative night-time offsets.
pub fn external_dni(dni_in: f64) -> f64 {
    if dni_in.is_finite() {
        dni_in.max(0.0)
    } else {
        0.0
    }
}

/// Canyon-effect factor (eq. 4) `ξ = max(0, 1 − (D/P) · cot α)` for α > 0, else 0,
/// from `D/P` (tube diameter over pitch) and sin α, cos α.
///
/// Neighbouring tubes shade a sun-facing plane inside the array when the sun is low.
pub fn canyon_factor(d_over_p: f64, sin_alpha: f64, cos_alpha: f64) -> f64 {
    if sin_alpha > 0.0 {
        clamp(1.0 - d_over_p * (cos_alpha / sin_alpha), 0.0, 1.0)
    } else {
        0.0
    }
}

/// The sine of the canyon's cut-off altitude `α_c = atan(D/P)`, below which ξ = 0:
/// `sin α_c = (D/P) / √(1 + (D/P)²)`.
pub fn canyon_cutoff_sin(d_over_p: f64) -> f64 {
    d_over_p / (1.0 + d_over_p * d_over_p).sqrt()
}

/// Cosine of the incidence angle on the tracker: the azimuth axis follows the sun
/// exactly, so the incidence is θ_z − β and
/// `cos(θ_z − β) = cos θ_z cos β + sin θ_z sin β` (sin α, cos α and sin β, cos β given,
/// so no trigonometric call is needed per RK4 stage beyond β's).
#[inline]
pub fn tracker_cos_incidence(sin_alpha: f64, cos_alpha: f64, sin_beta: f64, cos_beta: f64) -> f64 {
    sin_alpha * cos_beta + cos_alpha * sin_beta
}

/// Cosine of the incidence angle on a fixed plane of tilt β_f and azimuth γ_f (degrees):
/// `cos θ = cos θ_z cos β_f + sin θ_z sin β_f cos(azimuth − γ_f)`.
pub fn fixed_cos_incidence(zenith: f64, azimuth: f64, tilt: f64, panel_azimuth: f64) -> f64 {
    let (sz, cz) = zenith.to_radians().sin_cos();
    let (st, ct) = tilt.to_radians().sin_cos();
    cz * ct + sz * st * (azimuth - panel_azimuth).to_radians().cos()
}

/// [`fixed_cos_incidence`] from the sun vector: with `east`, `north` from
/// [`crate::physics::sun::SunPosition::east_north`] and the plane's sin/cos of tilt β_f
/// and azimuth γ_f, `cos θ = sin α cos β_f + sin β_f (north cos γ_f + east sin γ_f)`
/// (the same quantity, since `sin θ_z · (cos, sin)(azimuth) = (north, east)`), without
/// the inverse cosine of the azimuth; used per RK4 stage.
#[inline]
pub fn fixed_cos_incidence_vector(
    sin_alpha: f64,
    east: f64,
    north: f64,
    (sin_tilt, cos_tilt): (f64, f64),
    (sin_gamma, cos_gamma): (f64, f64),
) -> f64 {
    sin_alpha * cos_tilt + sin_tilt * (north * cos_gamma + east * sin_gamma)
}

/// Effective irradiance (eq. 5): `I_eff = ξ · DNI · max(0, cos θ)`, with `beam = ξ · DNI`.
#[inline]
pub fn effective_irradiance(beam: f64, cos_incidence: f64) -> f64 {
    beam * cos_incidence.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sin_cos_deg(a: f64) -> (f64, f64) {
        a.to_radians().sin_cos()
    }

    #[test]
    fn air_mass_values() {
        // Zenith: AM = 1 / (1 + 0.50572 · 96.07995^−1.6364)
        // 96.07995^−1.6364 = exp(−1.6364 · 4.56518) = exp(−7.47050) = 5.6958e−4,
        // · 0.50572 = 2.8805e−4 → AM = 0.999712.
        assert!((air_mass(0.0) - 0.999712).abs() < 1e-6, "{}", air_mass(0.0));
        // 60°: cos = 0.5; 36.07995^−1.6364 = exp(−1.6364 · 3.58575) = 2.8325e−3,
        // · 0.50572 = 1.4325e−3 → AM = 1 / 0.5014325 = 1.99429.
        assert!(
            (air_mass(60.0) - 1.99429).abs() < 1e-4,
            "{}",
            air_mass(60.0)
        );
        // Horizon: finite, about 38.
        assert!(air_mass(90.0).is_finite() && (air_mass(90.0) - 37.9).abs() < 0.5);
        assert!(air_mass(120.0).is_finite());
    }

    #[test]
    fn meinel_values() {
        // Zenith: 0.7^(0.999712^0.678) = 0.7^0.999805 = 0.700049.
        assert!((meinel(0.0) - 0.700049).abs() < 1e-5, "{}", meinel(0.0));
        // 60°: 1.99429^0.678 = exp(0.678 · 0.690288) = 1.59686;
        // 0.7^1.59686 = exp(−0.356675 · 1.59686) = exp(−0.569560) = 0.56578.
        assert!((meinel(60.0) - 0.56578).abs() < 1e-5, "{}", meinel(60.0));
        assert_eq!(meinel(90.0), 0.0);
        assert_eq!(meinel(135.0), 0.0);
        assert!(meinel(89.999) > 0.01);
    }

    #[test]
    fn meinel_fast_form_equals_the_formula() {
        for i in 0..900 {
            let z = f64::from(i) * 0.1;
            let paper = meinel(z);
            let fast = meinel_fast(z);
            assert!((fast - paper).abs() <= 1e-14 * paper, "θ_z = {z}");
        }
    }

    #[test]
    fn meinel_lanes_are_single_calls_bit_for_bit() {
        let z: Vec<f64> = (0..10).map(|k| f64::from(k) * 10.3 - 5.0).collect();
        let c: Vec<f64> = z.iter().map(|z| z.to_radians().cos()).collect();
        let mut many = [0.0; 10];
        meinel_many(&z, &c, &mut many);
        for ((z, c), m) in z.iter().zip(&c).zip(many) {
            assert_eq!(
                meinel_fast_with_cos(*z, *c).to_bits(),
                m.to_bits(),
                "zenith {z}"
            );
        }
    }

    #[test]
    fn canyon_cutoff() {
        let dp = 50.0 / 69.0;
        let s = canyon_cutoff_sin(dp);
        // atan(50/69) = 35.9285 deg.
        assert!((s.asin().to_degrees() - 35.9285).abs() < 1e-4);
        let c = (1.0 - s * s).sqrt();
        assert!(canyon_factor(dp, s - 1e-9, c) == 0.0);
        assert!(canyon_factor(dp, s + 1e-6, (1.0 - (s + 1e-6) * (s + 1e-6)).sqrt()) > 0.0);
    }

    #[test]
    fn fixed_incidence_vector_form_equals_the_formula() {
        use crate::physics::sun::{DayConstants, Site, SunPosition};
        let site = Site {
            latitude: 23.5,
            longitude: 120.0,
            utc_offset: 8.0,
            day_of_year: 172,
        };
        let day = DayConstants::new(&site, 172);
        let tilt = sin_cos_deg(23.5);
        let gamma = sin_cos_deg(180.0);
        for k in 0..96 {
            let p = SunPosition::at(&day, f64::from(k) * 900.0);
            let (e, n) = p.east_north(&day);
            let fast = fixed_cos_incidence_vector(p.sin_alpha, e, n, tilt, gamma);
            let slow = fixed_cos_incidence(p.zenith(), p.azimuth(&day), 23.5, 180.0);
            assert!((fast - slow).abs() < 1e-9, "k = {k}: {fast} vs {slow}");
        }
    }

    #[test]
    fn dni_normalised_at_noon() {
        let theta_noon = noon_zenith(23.5, 23.4498);
        let k = dni_scale(1000.0, 1353.0, theta_noon);
        let (s, _) = sin_cos_deg(90.0 - theta_noon);
        assert!((clear_sky_dni(k, theta_noon, s) - 1000.0).abs() < 1e-9);
        // Lower sun, lower DNI.
        let (s60, _) = sin_cos_deg(30.0);
        assert!(clear_sky_dni(k, 60.0, s60) < 1000.0);
        // Raw Meinel: I_sc · M(θ_z).
        assert_eq!(dni_scale(0.0, 1353.0, theta_noon), 1353.0);
        assert_eq!(dni_scale(-5.0, 1353.0, theta_noon), 1353.0);
        // Polar night: θ_noon ≥ 90 → DNI 0.
        assert_eq!(dni_scale(1000.0, 1353.0, 95.0), 0.0);
    }

    #[test]
    fn external_dni_clamps() {
        assert_eq!(external_dni(812.5), 812.5);
        assert_eq!(external_dni(-3.0), 0.0);
        assert_eq!(external_dni(f64::NAN), 0.0);
    }

    #[test]
    fn canyon_factor_values() {
        let dp = 50.0 / 69.0; // 0.7246377
        // α = 90°: cot = 0 → ξ = 1.
        let (s, c) = sin_cos_deg(90.0);
        assert!((canyon_factor(dp, s, c) - 1.0).abs() < 1e-15);
        // α = 35.9°: cot 35.9° = 1 / tan 35.9° = 1 / 0.723879 = 1.381446;
        // (D/P)·cot = 0.7246377 · 1.381446 = 1.001048 > 1 → ξ = 0 (fully shaded: the
        // cut-off altitude is atan(D/P) = 35.925°).
        let (s, c) = sin_cos_deg(35.9);
        assert_eq!(canyon_factor(dp, s, c), 0.0);
        // α = 60°: cot = 0.577350 → ξ = 1 − 0.7246377 · 0.577350 = 0.581630.
        let (s, c) = sin_cos_deg(60.0);
        assert!((canyon_factor(dp, s, c) - 0.581630).abs() < 1e-6);
        // Night.
        let (s, c) = sin_cos_deg(-5.0);
        assert_eq!(canyon_factor(dp, s, c), 0.0);
    }

    #[test]
    fn incidence_tracker_and_fixed() {
        // Tracker aligned (β = θ_z): cos = 1.
        let z = 37.0;
        let (sa, ca) = sin_cos_deg(90.0 - z);
        let (sb, cb) = sin_cos_deg(z);
        assert!((tracker_cos_incidence(sa, ca, sb, cb) - 1.0).abs() < 1e-15);
        // β = θ_z − 30° → cos 30°.
        let (sb, cb) = sin_cos_deg(z - 30.0);
        assert!((tracker_cos_incidence(sa, ca, sb, cb) - 30f64.to_radians().cos()).abs() < 1e-15);
        // Fixed plane facing the sun exactly: tilt = θ_z, azimuth = sun azimuth → 1.
        assert!((fixed_cos_incidence(40.0, 200.0, 40.0, 200.0) - 1.0).abs() < 1e-15);
        // Horizontal plane: cos θ_z.
        assert!(
            (fixed_cos_incidence(40.0, 95.0, 0.0, 180.0) - 40f64.to_radians().cos()).abs() < 1e-15
        );
        // Sun behind the plane: clipped to 0.
        assert_eq!(
            effective_irradiance(800.0, fixed_cos_incidence(80.0, 0.0, 60.0, 180.0)),
            0.0
        );
    }
}
