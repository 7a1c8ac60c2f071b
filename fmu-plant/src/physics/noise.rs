//! Reference-sensor noise (MODEL.md §7): zero-mean Gaussian noise on `I_av`, a new draw
//! at every multiple of `noise_period` inside `[noise_start, noise_stop)`, held between.
//!
//! The generator is counter-based: the draw of hold period
//! `j = floor((t − noise_start) / noise_period)` is a pure function of `(seed, j)`.
//! So the sequence cannot depend on how the master slices time, the "generator state"
//! is just the time (restored with the FMU state for free), and nothing is stored.

/// SplitMix64's increment (the golden ratio in 64-bit fixed point).
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output mix (Steele, Lea & Flood 2014): a bijective avalanche of 64 bits.
#[inline]
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The `i`-th output of the SplitMix64 stream whose state starts at `state0`.
#[inline]
fn splitmix64_at(state0: u64, i: u64) -> u64 {
    mix64(state0.wrapping_add(i.wrapping_add(1).wrapping_mul(GOLDEN)))
}

/// Top 53 bits of `x` as a uniform in [0, 1).
#[inline]
fn unit(x: u64) -> f64 {
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Standard normal draw number `j` of the stream seeded by `seed`: outputs `2j` and
/// `2j + 1` of a SplitMix64 stream (started at `mix64(seed)`) as two uniforms, then
/// Box–Muller.
pub fn standard_normal(seed: u64, j: u64) -> f64 {
    let state0 = mix64(seed);
    let u1 = unit(splitmix64_at(state0, j.wrapping_mul(2)));
    let u2 = unit(splitmix64_at(state0, j.wrapping_mul(2).wrapping_add(1)));
    // 1 − u1 ∈ (0, 1], so the logarithm is finite.
    (-2.0 * (1.0 - u1).ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Relative tolerance when mapping a time to its hold period: a time that is a
/// multiple of the period up to round-off (e.g. `start + k·h` summed in floating
/// point) belongs to the period that starts there.
const GRID_EPS: f64 = 1e-9;

/// Sensor-noise parameters of §7.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SensorNoise {
    /// Standard deviation σ, W/m² (0: no noise).
    pub sigma: f64,
    /// Seed of the generator.
    pub seed: i32,
    /// Start of the noise window, s.
    pub start: f64,
    /// End of the noise window (exclusive), s.
    pub stop: f64,
    /// Hold period, s.
    pub period: f64,
}

impl SensorNoise {
    /// Hold-period index `j` of time `t`, or `None` outside `[start, stop)` or when the
    /// noise is off.
    pub fn hold_index(&self, t: f64) -> Option<u64> {
        if !(self.sigma > 0.0 && self.period > 0.0) {
            return None;
        }
        let x = (t - self.start) / self.period;
        let eps = GRID_EPS * (1.0 + x.abs());
        let x_stop = (self.stop - self.start) / self.period;
        if !(x + eps >= 0.0 && x + eps < x_stop) {
            return None;
        }
        // Saturating float→int cast: an absurd window cannot wrap around.
        Some((x + eps).floor() as u64)
    }

    /// The noise to add to `I_av` at time `t`, W/m² (0 outside the window).
    pub fn at(&self, t: f64) -> f64 {
        match self.hold_index(t) {
            // Sign-extend the seed so −1 and u32::MAX stay distinct streams.
            Some(j) => self.sigma * standard_normal(i64::from(self.seed) as u64, j),
            None => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> SensorNoise {
        SensorNoise {
            sigma: 50.0,
            seed: 7,
            start: 43_200.0,
            stop: 45_000.0,
            period: 1.0,
        }
    }

    #[test]
    fn splitmix_reference_values() {
        // SplitMix64 seeded with 0: the first output is 0xE220A8397B1DCDAF (reference
        // value of the published algorithm).
        assert_eq!(splitmix64_at(0, 0), 0xE220_A839_7B1D_CDAF);
    }

    #[test]
    fn outside_window_or_off_is_zero() {
        let n = paper();
        assert_eq!(n.at(43_199.999), 0.0);
        assert_eq!(n.at(45_000.0), 0.0);
        assert_eq!(n.at(50_000.0), 0.0);
        assert_ne!(n.at(43_200.0), 0.0);
        assert_ne!(n.at(44_999.9), 0.0);
        let off = SensorNoise { sigma: 0.0, ..n };
        assert_eq!(off.at(44_000.0), 0.0);
    }

    #[test]
    fn held_within_a_period_and_new_at_each_multiple() {
        let n = paper();
        let a = n.at(43_500.0);
        assert_eq!(a, n.at(43_500.3));
        assert_eq!(a, n.at(43_500.999_999));
        assert_ne!(a, n.at(43_501.0));
        assert_eq!(n.hold_index(43_500.0), Some(300));
    }

    #[test]
    fn round_off_maps_to_the_right_period() {
        let n = paper();
        // 43 200 + 0.1 summed ten times lands a hair below 43 201.
        let mut t = 43_200.0;
        for _ in 0..10 {
            t += 0.1;
        }
        assert_eq!(n.hold_index(t), Some(1));
        assert_eq!(n.hold_index(43_201.0 - 1e-10), Some(1));
        assert_eq!(n.hold_index(43_201.0 - 1e-3), Some(0));
        // A period that is not a binary fraction.
        let m = SensorNoise { period: 0.3, ..n };
        assert_eq!(m.hold_index(43_200.0 + 3.0 * 0.3), Some(3));
        assert_eq!(m.hold_index(43_200.0 + 0.1 + 0.2), Some(1));
    }

    #[test]
    fn pure_function_of_seed_and_index() {
        let n = paper();
        // Query order does not matter.
        let forward: Vec<f64> = (0..50).map(|k| n.at(43_200.0 + f64::from(k))).collect();
        let backward: Vec<f64> = (0..50)
            .rev()
            .map(|k| n.at(43_200.0 + f64::from(k)))
            .collect();
        assert!(forward.iter().eq(backward.iter().rev()));
        // Other seeds give other streams.
        let other = SensorNoise { seed: 8, ..n };
        assert_ne!(n.at(43_210.0), other.at(43_210.0));
        let neg = SensorNoise { seed: -1, ..n };
        assert!(neg.at(43_210.0).is_finite());
    }

    #[test]
    fn gaussian_moments() {
        // 200 000 draws: mean within 4σ/√N = 0.009, variance within ~1 %.
        let n = 200_000u64;
        let (mut s1, mut s2) = (0.0, 0.0);
        for j in 0..n {
            let z = standard_normal(7, j);
            assert!(z.is_finite());
            s1 += z;
            s2 += z * z;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.009, "mean {mean}");
        assert!((var - 1.0).abs() < 0.013, "var {var}");
    }
}
