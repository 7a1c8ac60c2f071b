//! The equations of MODEL.md §12 as pure functions: heat flows of the lumped culture,
//! the RK4 substep, and the cardinal temperature factor. SI units, temperatures in °C
//! except where a name says kelvin.

use serde::{Deserialize, Serialize};

/// Stefan–Boltzmann constant, W/(m²·K⁴) (CODATA 2018, exact in SI).
pub const SIGMA: f64 = 5.670_374_419e-8;
/// 0 °C in kelvin.
pub const KELVIN: f64 = 273.15;
/// Right edge of classical RK4's stability interval on the negative real axis
/// (|1 + z + z²/2 + z³/6 + z⁴/24| ≤ 1 for z ∈ [−2.785…, 0]), rounded down.
pub const RK4_STABLE: f64 = 2.78;

/// Outer tube surface A_s = N·π·D·L, m², with D in mm and L in m.
pub fn surface_area(tubes: i32, d_mm: f64, l_tube: f64) -> f64 {
    f64::from(tubes) * std::f64::consts::PI * (d_mm * 1e-3) * l_tube
}

/// McAdams' flat-plate convection coefficient h_c = 5.7 + 3.8·v, W/(m²·K).
pub fn h_conv(wind_speed: f64) -> f64 {
    5.7 + 3.8 * wind_speed
}

/// Swinbank's clear-sky temperature T_sky = 0.0552·T_a^1.5, K, for t_amb in °C.
pub fn t_sky(t_amb: f64) -> f64 {
    0.0552 * (t_amb + KELVIN).powf(1.5)
}

/// The cardinal temperature model with inflexion (Rosso et al. 1993): for
/// T_min < T < T_max
///
/// f_T = (T − T_max)(T − T_min)² / ((T_opt − T_min)·[(T_opt − T_min)(T − T_opt)
///        − (T_opt − T_max)(T_opt + T_min − 2T)]),
///
/// else 0. f_T(T_opt) = 1. The bracket is linear in T and negative on
/// [T_opt, T_max]; it stays negative down to T_min only if T_opt ≥ (T_min + T_max)/2,
/// otherwise it vanishes in (T_min, T_opt) and f_T has a pole there (validation
/// refuses such cardinal temperatures).
pub fn f_t(t: f64, t_min: f64, t_opt: f64, t_max: f64) -> f64 {
    if !(t > t_min && t < t_max) {
        return 0.0;
    }
    let num = (t - t_max) * (t - t_min) * (t - t_min);
    let den = (t_opt - t_min)
        * ((t_opt - t_min) * (t - t_opt) - (t_opt - t_max) * (t_opt + t_min - 2.0 * t));
    num / den
}

/// Proportional cooling (when enabled).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cooling {
    /// Set point T_set, °C.
    pub t_set: f64,
    /// Gain K, W/K.
    pub k: f64,
    /// Capacity Q_max, W.
    pub q_max: f64,
    /// Coefficient of performance (heat removed per electrical energy).
    pub cop: f64,
}

impl Cooling {
    /// Q_cool = min(Q_max, max(0, K·(T − T_set))), W.
    pub fn q(&self, t: f64) -> f64 {
        (self.k * (t - self.t_set)).max(0.0).min(self.q_max)
    }
}

/// The constants of the heat balance, derived once from the parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeatBalance {
    /// Heat capacity C, J/K.
    pub c: f64,
    /// α·A: Q_sun per W/m² of I_eff, m².
    pub alpha_area: f64,
    /// Outer surface A_s, m².
    pub a_s: f64,
    /// ε·σ·F_sky·A_s, W/K⁴.
    pub rad: f64,
    /// Cooling, `None` when disabled.
    pub cooling: Option<Cooling>,
}

/// The inputs of a substep with what they fix: Q_sun, h_c·A_s and T_sky⁴.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive {
    /// Q_sun = α·A·I_eff, W.
    pub q_sun: f64,
    /// h_c·A_s, W/K.
    pub ha: f64,
    /// Ambient temperature, °C.
    pub t_amb: f64,
    /// T_sky⁴, K⁴.
    pub t_sky4: f64,
}

/// The heat flows at one temperature, W.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Flows {
    /// Absorbed sunlight Q_sun.
    pub q_sun: f64,
    /// Convection to the air Q_conv.
    pub q_conv: f64,
    /// Long-wave exchange with the sky Q_rad.
    pub q_rad: f64,
    /// Heat removed by cooling Q_cool.
    pub q_cool: f64,
    /// Cooling electricity P_cool = Q_cool / COP.
    pub p_cool: f64,
}

impl HeatBalance {
    /// What the inputs fix for a substep: I_eff (W/m²), t_amb (°C), wind speed (m/s).
    pub fn drive(&self, i_eff: f64, t_amb: f64, wind_speed: f64) -> Drive {
        Drive {
            q_sun: self.alpha_area * i_eff,
            ha: h_conv(wind_speed) * self.a_s,
            t_amb,
            t_sky4: t_sky(t_amb).powi(4),
        }
    }

    /// The heat flows at culture temperature `t` (°C).
    pub fn flows(&self, t: f64, d: &Drive) -> Flows {
        let tk = t + KELVIN;
        let q_cool = self.cooling.map_or(0.0, |c| c.q(t));
        Flows {
            q_sun: d.q_sun,
            q_conv: d.ha * (t - d.t_amb),
            q_rad: self.rad * (tk * tk * tk * tk - d.t_sky4),
            q_cool,
            p_cool: self.cooling.map_or(0.0, |c| q_cool / c.cop),
        }
    }

    /// (dT/dt in K/s, P_cool in W) at temperature `t`.
    pub fn rate(&self, t: f64, d: &Drive) -> (f64, f64) {
        let f = self.flows(t, d);
        ((f.q_sun - f.q_conv - f.q_rad - f.q_cool) / self.c, f.p_cool)
    }

    /// An upper bound of |∂(dT/dt)/∂T| at temperature `t`, namely
    /// (h_c·A_s + 4·εσF·A_s·T_K³ + K)/C with the cooling's K counted whenever cooling
    /// is enabled (its slope where it is proportional). RK4 is stable for h times
    /// this up to [`RK4_STABLE`].
    pub fn stiffness(&self, t: f64, d: &Drive) -> f64 {
        let tk = (t + KELVIN).abs();
        let k = self.cooling.map_or(0.0, |c| c.k);
        (d.ha + 4.0 * self.rad * tk * tk * tk + k) / self.c
    }

    /// One classical RK4 substep of length `h` for the state (T, E_cool) with the
    /// drive held; E_cool integrates P_cool alongside T.
    pub fn rk4(&self, t: f64, e_cool: f64, h: f64, d: &Drive) -> (f64, f64) {
        let (k1, p1) = self.rate(t, d);
        let (k2, p2) = self.rate(t + 0.5 * h * k1, d);
        let (k3, p3) = self.rate(t + 0.5 * h * k2, d);
        let (k4, p4) = self.rate(t + h * k3, d);
        (
            t + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4),
            e_cool + h / 6.0 * (p1 + 2.0 * p2 + 2.0 * p3 + p4),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_geometry_and_correlations() {
        // 77 tubes × π × 50 mm × 1.5 m = 18.14 m² (MODEL.md: 18.1 m²).
        let a = surface_area(77, 50.0, 1.5);
        assert!((a - 77.0 * std::f64::consts::PI * 0.05 * 1.5).abs() < 1e-12);
        assert!((a - 18.1).abs() < 0.05);
        assert_eq!(h_conv(0.0), 5.7);
        assert!((h_conv(2.0) - 13.3).abs() < 1e-12);
        // Swinbank at 20 °C: 0.0552 · 293.15^1.5 = 277.06 K.
        assert!((t_sky(20.0) - 0.0552 * 293.15_f64 * 293.15_f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn rk4_stability_limit() {
        // RK4's amplification factor for dT/dt = λT at z = hλ.
        let r = |z: f64| 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z.powi(4) / 24.0;
        assert!(r(-RK4_STABLE).abs() <= 1.0);
        assert!(r(-2.79).abs() > 1.0);
        // The RK4 substep reproduces it on a linear balance.
        let hb = HeatBalance {
            c: 1000.0,
            alpha_area: 0.0,
            a_s: 1.0,
            rad: 0.0,
            cooling: None,
        };
        let d = hb.drive(0.0, 0.0, 0.0);
        let h = 10.0;
        let z = -hb.stiffness(0.0, &d) * h;
        assert!((hb.rk4(1.0, 0.0, h, &d).0 - r(z)).abs() < 1e-15);
    }

    #[test]
    fn cooling_is_proportional_then_saturates() {
        let c = Cooling {
            t_set: 32.0,
            k: 2000.0,
            q_max: 5000.0,
            cop: 3.0,
        };
        assert_eq!(c.q(30.0), 0.0);
        assert_eq!(c.q(32.0), 0.0);
        assert_eq!(c.q(33.0), 2000.0);
        assert_eq!(c.q(34.5), 5000.0);
        assert_eq!(c.q(60.0), 5000.0);
    }

    #[test]
    fn flows_follow_their_formulas() {
        let hb = HeatBalance {
            c: 1e6,
            alpha_area: 0.8 * 8.0,
            a_s: 18.0,
            rad: 0.9 * SIGMA * 0.5 * 18.0,
            cooling: Some(Cooling {
                t_set: 32.0,
                k: 2000.0,
                q_max: 5000.0,
                cop: 3.0,
            }),
        };
        let d = hb.drive(800.0, 25.0, 2.0);
        let f = hb.flows(33.0, &d);
        assert!((f.q_sun - 0.8 * 8.0 * 800.0).abs() < 1e-9);
        assert!((f.q_conv - 13.3 * 18.0 * 8.0).abs() < 1e-9);
        let tsky = 0.0552 * 298.15_f64.powf(1.5);
        let q_rad = 0.9 * SIGMA * 0.5 * 18.0 * (306.15_f64.powi(4) - tsky.powi(4));
        assert!((f.q_rad - q_rad).abs() < 1e-9 * q_rad.abs());
        assert_eq!((f.q_cool, f.p_cool), (2000.0, 2000.0 / 3.0));
        let (r, p) = hb.rate(33.0, &d);
        assert!((r - (f.q_sun - f.q_conv - f.q_rad - f.q_cool) / 1e6).abs() < 1e-18);
        assert_eq!(p, f.p_cool);
    }
}
