//! Biology (MODEL.md §4): Steele's photosynthesis–irradiance response and the
//! resulting biological electrical power of the array.

/// Steele response `f_bio(I) = (I / I_sat) · exp(1 − I / I_sat)`: rises to 1 at
/// `I = I_sat` and falls beyond it (photo-inhibition), which is why the controller
/// defocuses under strong sun.
#[inline]
pub fn f_bio(i: f64, i_sat: f64) -> f64 {
    let x = i / i_sat;
    x * (1.0 - x).exp()
}

/// Biological electrical power `P_bio = η_ext · bio_scale · P_max · A · f_bio` in W,
/// with P_max in W/m², the aperture A in m² and η_ext the electrode extraction
/// efficiency (1 in the paper's numbers).
#[inline]
pub fn p_bio(eta_ext: f64, bio_scale: f64, p_max: f64, area: f64, f_bio: f64) -> f64 {
    eta_ext * bio_scale * p_max * area * f_bio
}

/// The culture on its aperture: what turns effective irradiance into electrical power
/// (MODEL.md §4), as [`crate::physics::dynamics::Mechanics`] is the tilt axis.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Biology {
    /// Saturation irradiance I_sat, W/m².
    pub i_sat: f64,
    /// Peak areal power density P_max, W/m².
    pub p_max: f64,
    /// Aperture A, m².
    pub area: f64,
    /// Electrode extraction efficiency η_ext.
    pub eta_ext: f64,
}

impl Biology {
    /// The Steele response [`f_bio`] at this culture's I_sat.
    #[inline]
    pub fn response(&self, i: f64) -> f64 {
        f_bio(i, self.i_sat)
    }

    /// The power [`p_bio`] of the array at response `f_bio` and multiplier `bio_scale`.
    #[inline]
    pub fn power(&self, bio_scale: f64, f_bio: f64) -> f64 {
        p_bio(self.eta_ext, bio_scale, self.p_max, self.area, f_bio)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steele_peak_and_shape() {
        // f(450) = 1 · e^0 = 1 exactly.
        assert_eq!(f_bio(450.0, 450.0), 1.0);
        assert_eq!(f_bio(0.0, 450.0), 0.0);
        // f(900) = 2 · e^−1 = 0.735759; f(225) = 0.5 · e^0.5 = 0.824361.
        assert!((f_bio(900.0, 450.0) - 0.735_758_88).abs() < 1e-8);
        assert!((f_bio(225.0, 450.0) - 0.824_360_64).abs() < 1e-8);
        // Peak is at I_sat.
        assert!(f_bio(440.0, 450.0) < 1.0 && f_bio(460.0, 450.0) < 1.0);
    }

    #[test]
    fn power_scales() {
        // 7.7 W/m² · 8 m² = 61.6 W at the peak.
        assert!((p_bio(1.0, 1.0, 7.7, 8.0, 1.0) - 61.6).abs() < 1e-12);
        assert!((p_bio(1.0, 0.5, 7.7, 8.0, 1.0) - 30.8).abs() < 1e-12);
        // The paper's electrode extraction efficiency, 0.82.
        assert!((p_bio(0.82, 1.0, 7.7, 8.0, 1.0) - 50.512).abs() < 1e-12);
    }
}
