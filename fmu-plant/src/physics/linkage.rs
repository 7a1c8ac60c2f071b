//! Linkage kinematics and limits (MODEL.md §5): tilt β from actuator displacement s,
//! its inverse, and the tilt limits the stroke and the rigid hardware impose.

use super::clamp;

/// Geometry of the crank–rocker linkage that turns actuator travel into tilt.
/// Lengths in mm, angles in degrees.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Linkage {
    /// Link length L, mm.
    pub l: f64,
    /// Actuator stroke each way, mm (s ∈ [−stroke, +stroke]).
    pub stroke: f64,
    /// Eccentricity e, mm.
    pub e: f64,
    /// Mounting angle β_offset, degrees.
    pub beta_offset: f64,
    /// Rigid hardware limit β_hw, degrees (limits are clamped to ±β_hw).
    pub beta_hw: f64,
}

impl Linkage {
    /// Tilt from actuator displacement, `g(s) = β_offset + 2 · asin((s − e) / (2L))`.
    ///
    /// The asin argument is clamped to [−1, 1] (the linkage folds flat there) and a
    /// degenerate L ≤ 0 gives β_offset, so the result is always finite.
    pub fn beta(&self, s: f64) -> f64 {
        if self.l > 0.0 {
            self.beta_offset + 2.0 * asin_deg_guarded((s - self.e) / (2.0 * self.l))
        } else {
            self.beta_offset // a link of no length does not turn
        }
    }

    /// Actuator displacement for tilt β, the inverse of [`Linkage::beta`]:
    /// `s = e + 2L · sin((β − β_offset) / 2)`.
    pub fn s(&self, beta: f64) -> f64 {
        self.e + 2.0 * self.l * ((beta - self.beta_offset) / 2.0).to_radians().sin()
    }

    /// Lower tilt limit `β_min = g(−stroke)`, clamped to [−β_hw, β_hw].
    pub fn beta_min(&self) -> f64 {
        clamp(self.beta(-self.stroke), -self.beta_hw, self.beta_hw)
    }

    /// Upper tilt limit `β_max = g(+stroke)`, clamped to [−β_hw, β_hw].
    pub fn beta_max(&self) -> f64 {
        clamp(self.beta(self.stroke), -self.beta_hw, self.beta_hw)
    }

    /// Whether every displacement in [−stroke, +stroke] lies inside asin's domain,
    /// i.e. `|±stroke − e| ≤ 2L`, so `g` is defined on the whole stroke.
    pub fn is_defined(&self) -> bool {
        self.l > 0.0 && self.stroke + self.e.abs() <= 2.0 * self.l
    }
}

/// `asin(x)` in degrees with x clamped to [−1, 1], and 0 for NaN.
fn asin_deg_guarded(x: f64) -> f64 {
    if x.is_nan() {
        0.0
    } else {
        clamp(x, -1.0, 1.0).asin().to_degrees()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn linkage(l: f64) -> Linkage {
        Linkage {
            l,
            stroke: 280.0,
            e: 0.0,
            beta_offset: 0.0,
            beta_hw: 70.0,
        }
    }

    #[test]
    fn limits_at_l300() {
        // 2 · asin(280 / 600) = 2 · asin(0.466667) = 2 · 27.8181° = 55.6363°.
        let k = linkage(300.0);
        assert!((k.beta_max() - 55.636).abs() < 1e-3, "{}", k.beta_max());
        assert!((k.beta_min() + 55.636).abs() < 1e-3);
    }

    #[test]
    fn limits_at_l250() {
        // 2 · asin(280 / 500) = 2 · asin(0.56) = 2 · 34.0558° = 68.1117°.
        let k = linkage(250.0);
        assert!((k.beta_max() - 68.12).abs() < 0.01, "{}", k.beta_max());
        assert!((k.beta_min() + 68.12).abs() < 0.01);
    }

    #[test]
    fn hardware_limit_binds_at_l200() {
        // 2 · asin(280 / 400) = 2 · asin(0.7) = 88.85° > 70° → clamped to ±70°.
        let k = linkage(200.0);
        assert!((k.beta(280.0) - 88.854).abs() < 1e-3);
        assert_eq!(k.beta_max(), 70.0);
        assert_eq!(k.beta_min(), -70.0);
    }

    #[test]
    fn s_inverts_beta() {
        let k = Linkage {
            l: 300.0,
            stroke: 280.0,
            e: 12.0,
            beta_offset: 4.0,
            beta_hw: 70.0,
        };
        for i in -28..=28 {
            let s = f64::from(i) * 10.0;
            assert!((k.s(k.beta(s)) - s).abs() < 1e-9, "s = {s}");
        }
        // And β(s(β)) = β on the tilt range.
        for b in [-50.0, -10.0, 0.0, 4.0, 33.3, 55.0] {
            assert!((k.beta(k.s(b)) - b).abs() < 1e-9);
        }
        // s(0) with no eccentricity or offset is the mid-stroke.
        assert_eq!(linkage(300.0).s(0.0), 0.0);
    }

    #[test]
    fn asin_domain_guarded() {
        let k = linkage(100.0); // stroke 280 > 2L = 200: undefined past ±200 mm
        assert!(!k.is_defined());
        assert!((k.beta(280.0) - 180.0).abs() < 1e-9);
        let zero = linkage(0.0);
        assert_eq!(zero.beta(10.0), 0.0);
        assert!(zero.beta_min().is_finite() && zero.beta_max().is_finite());
        assert!(linkage(300.0).is_defined());
        let bad_hw = Linkage {
            beta_hw: -5.0,
            ..linkage(300.0)
        };
        // Inverted clamp bounds must not panic.
        assert!(bad_hw.beta_min().is_finite() && bad_hw.beta_max().is_finite());
    }
}
