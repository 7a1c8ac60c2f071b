//! Sun position (MODEL.md §1 and §2): Cooper declination, equation of time, solar time,
//! hour angle, altitude, zenith and azimuth (clockwise from north, pvlib's convention).
//!
//! Time is local clock seconds since midnight of `day_of_year`; a run longer than a day
//! rolls over: `n = day_of_year + floor(t / 86400)`, `clock = t mod 86400`.

use super::clamp;

/// Seconds in a day.
pub const DAY: f64 = 86_400.0;

/// Day number, clock time and day start for simulation time `t` (§1):
/// `n = ((day_of_year − 1 + floor(t / 86400)) mod 365) + 1`, `clock = t mod 86400` in
/// `[0, 86400)`, and the simulation time at which that day began,
/// `floor(t / 86400) · 86400`.
///
/// The day number wraps every 365 days, so a multi-year run repeats the same 365-day
/// year (a TMY year has no 29 February) and the same calendar day gives the same sun in
/// year 0 and year 30. A `day_of_year` of 366 reads as day 1.
pub fn day_and_clock(day_of_year: i32, t: f64) -> (i64, f64, f64) {
    let mut days = (t / DAY).floor();
    // t − days·86400 is exact (cheaper than `rem_euclid`, which is an fmod); the
    // division can round to a whole day for t a hair below one, folded back here.
    let mut clock = t - days * DAY;
    if clock < 0.0 {
        clock += DAY;
        days -= 1.0;
    } else if clock >= DAY {
        clock -= DAY;
        days += 1.0;
    }
    let n = (i64::from(day_of_year) - 1 + days as i64).rem_euclid(365) + 1;
    (n, clock, days * DAY)
}

/// Cooper's declination δ in degrees: `δ = 23.45° · sin(360° · (284 + n) / 365)`.
pub fn declination(n: f64) -> f64 {
    23.45 * (360.0 * (284.0 + n) / 365.0).to_radians().sin()
}

/// Equation of time in minutes: `B = 360° · (n − 81) / 364`,
/// `EoT = 9.87 sin 2B − 7.53 cos B − 1.5 sin B`.
pub fn equation_of_time(n: f64) -> f64 {
    let b = (360.0 * (n - 81.0) / 364.0).to_radians();
    9.87 * (2.0 * b).sin() - 7.53 * b.cos() - 1.5 * b.sin()
}

/// Solar time in hours from the clock (s since local midnight), the longitude λ
/// (degrees east), the clock's UTC offset (h) and the equation of time (min):
/// `t_s = clock/3600 + (4 · (λ − 15 · utc_offset) + EoT) / 60`.
pub fn solar_time(clock: f64, longitude: f64, utc_offset: f64, eot: f64) -> f64 {
    clock / 3600.0 + solar_time_correction(longitude, utc_offset, eot)
}

/// The constant part of [`solar_time`] in hours, `(4 · (λ − 15 · utc_offset) + EoT) / 60`,
/// which only changes with the day.
pub fn solar_time_correction(longitude: f64, utc_offset: f64, eot: f64) -> f64 {
    (4.0 * (longitude - 15.0 * utc_offset) + eot) / 60.0
}

/// Hour angle in degrees, `ω = 15° · (t_s − 12)`; negative in the morning.
pub fn hour_angle(solar_time: f64) -> f64 {
    15.0 * (solar_time - 12.0)
}

/// Sine of the solar altitude: `sin α = sin φ sin δ + cos φ cos δ cos ω`, clamped to
/// [−1, 1] (round-off can push it past 1 when the sun stands at the zenith).
pub fn sin_altitude(
    sin_phi: f64,
    cos_phi: f64,
    sin_delta: f64,
    cos_delta: f64,
    cos_omega: f64,
) -> f64 {
    clamp(
        sin_phi * sin_delta + cos_phi * cos_delta * cos_omega,
        -1.0,
        1.0,
    )
}

/// Solar azimuth in degrees clockwise from north, in [0, 360) (pvlib's convention).
///
/// MODEL.md §2: `cos γ_S = (sin α sin φ − sin δ) / (cos α cos φ)`, γ_S measured from
/// south, west positive for ω > 0; `azimuth = 180° + γ_S`. The cosine is clamped to
/// [−1, 1] (round-off near due south/north), and the sign is taken from the hour angle
/// wrapped into (−180°, 180°] (a far-off time zone can push ω past ±180°, where the sun
/// is east again although ω > 0). Where the formula is 0/0 (sun at the zenith, or an
/// observer at a pole) the equivalent vector form `atan2(east, north)` is used.
/// Valid by night too: it is then the azimuth of the sun below the horizon.
pub fn azimuth(
    sin_alpha: f64,
    cos_alpha: f64,
    sin_phi: f64,
    cos_phi: f64,
    sin_delta: f64,
    omega: f64,
) -> f64 {
    let omega = wrap_180(omega);
    let denom = cos_alpha * cos_phi;
    let az = if denom > 1e-9 {
        let cos_gamma = clamp((sin_alpha * sin_phi - sin_delta) / denom, -1.0, 1.0);
        let gamma = cos_gamma.acos().to_degrees();
        180.0 + if omega < 0.0 { -gamma } else { gamma }
    } else {
        // East and north components of the unit sun vector (up = sin α).
        let (sin_w, cos_w) = omega.to_radians().sin_cos();
        let cos_delta = (1.0 - sin_delta * sin_delta).max(0.0).sqrt();
        let east = -cos_delta * sin_w;
        let north = cos_phi * sin_delta - sin_phi * cos_delta * cos_w;
        east.atan2(north).to_degrees()
    };
    // Both branches give az in [−180°, 540°]: fold into [0, 360) without an fmod.
    if az >= 360.0 {
        az - 360.0
    } else if az < 0.0 {
        // A tiny negative az would round to 360 when shifted.
        if az + 360.0 >= 360.0 { 0.0 } else { az + 360.0 }
    } else {
        az
    }
}

/// Wrap an angle in degrees into (−180°, 180°].
fn wrap_180(x: f64) -> f64 {
    if x > -180.0 && x <= 180.0 {
        return x; // the usual case: no fmod
    }
    let w = (x + 180.0).rem_euclid(360.0) - 180.0;
    if w == -180.0 { 180.0 } else { w }
}

/// Clock time of solar noon (hour angle 0) on day `day`, s since local midnight. It lies
/// outside [0, 86400) for a clock far from its standard meridian; the sun's path repeats
/// every 86400 s of clock time within one day's constants.
pub fn solar_noon_clock(day: &DayConstants) -> f64 {
    (12.0 - day.solar_time_correction) * 3600.0
}

/// When `sin α` can exceed a threshold during a day (in exact arithmetic).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeAbove {
    /// Never: `sin α ≤ s` all day.
    Never,
    /// Possibly at any time (or the geometry gave no usable bound).
    Always,
    /// Only within this many seconds of solar noon (modulo 86400 s of clock time).
    Within(f64),
}

/// When the sun's `sin α` can exceed `s` on day `day`: `sin α = a + b cos ω` with
/// `a = sin φ sin δ`, `b = cos φ cos δ ≥ 0` exceeds `s` exactly where
/// `cos ω > (s − a)/b`, i.e. within `acos((s − a)/b)` degrees of hour angle, or
/// 240 s per degree, of solar noon. The bound is the exact-arithmetic one: callers add
/// their own margins for round-off.
pub fn time_above(day: &DayConstants, s: f64) -> TimeAbove {
    let a = day.sin_phi * day.sin_delta;
    let b = day.cos_phi * day.cos_delta;
    let sun_moves = b > 0.0; // false only for an invalid latitude (or NaN)
    if !sun_moves {
        return TimeAbove::Always; // no bound
    }
    let c = (s - a) / b;
    if c.is_nan() {
        TimeAbove::Always // a NaN threshold: no bound
    } else if c >= 1.0 {
        TimeAbove::Never
    } else if c < -1.0 {
        TimeAbove::Always
    } else {
        TimeAbove::Within(c.acos().to_degrees() * 240.0)
    }
}

/// Where the sun is observed from: latitude φ and longitude λ in degrees (north and
/// east positive), the clock's UTC offset in hours, and the day of year at `t = 0`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Site {
    /// Latitude φ, degrees north.
    pub latitude: f64,
    /// Longitude λ, degrees east.
    pub longitude: f64,
    /// UTC offset of the local clock, hours.
    pub utc_offset: f64,
    /// Day of year at `t = 0` (1 = 1 January).
    pub day_of_year: i32,
}

/// Everything of the sun's geometry that is constant over one day: computed once per
/// day, not once per RK4 stage.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DayConstants {
    /// Day number n (not wrapped at the end of the year).
    pub n: i64,
    /// Declination δ, degrees.
    pub delta: f64,
    /// Equation of time, minutes.
    pub eot: f64,
    /// sin φ.
    pub sin_phi: f64,
    /// cos φ.
    pub cos_phi: f64,
    /// sin δ.
    pub sin_delta: f64,
    /// cos δ.
    pub cos_delta: f64,
    /// `(4 · (λ − 15 · utc_offset) + EoT) / 60`, hours.
    pub solar_time_correction: f64,
}

impl DayConstants {
    /// The constants of day `n` at `site`.
    pub fn new(site: &Site, n: i64) -> Self {
        let delta = declination(n as f64);
        let eot = equation_of_time(n as f64);
        let (sin_phi, cos_phi) = site.latitude.to_radians().sin_cos();
        let (sin_delta, cos_delta) = delta.to_radians().sin_cos();
        Self {
            n,
            delta,
            eot,
            sin_phi,
            cos_phi,
            sin_delta,
            cos_delta,
            solar_time_correction: solar_time_correction(site.longitude, site.utc_offset, eot),
        }
    }
}

/// The sun's position at one instant, without the azimuth (which only the fixed mount
/// and the outputs need; see [`SunPosition::azimuth`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SunPosition {
    /// Hour angle ω, degrees (not wrapped).
    pub omega: f64,
    /// sin α = cos θ_z.
    pub sin_alpha: f64,
    /// cos α = sin θ_z (≥ 0).
    pub cos_alpha: f64,
    /// cos ω, kept for [`SunPosition::east_north`].
    pub cos_omega: f64,
}

impl SunPosition {
    /// Position at clock time `clock` (s since local midnight) of the day `day`.
    pub fn at(day: &DayConstants, clock: f64) -> Self {
        Self::at_each(day, [clock])[0]
    }

    /// Positions at several clock times of the same day (bit-identical to [`Self::at`]
    /// for each). Computed lane by lane: the libm call chains of the times are
    /// independent, and issuing them interleaved lets the CPU overlap their latencies
    /// (the RK4 midpoint and end of a substep cost about a third less together).
    pub fn at_each<const N: usize>(day: &DayConstants, clock: [f64; N]) -> [Self; N] {
        let mut out = [Self::ZERO; N];
        Self::at_many(day, &clock, &mut out);
        out
    }

    /// [`Self::at_each`] for a run-time number of times: `out[i]` is the position at
    /// `clock[i]` (`out` at least as long as `clock`). Each step of the formula is one
    /// loop over all times, so the libm calls of different times follow each other
    /// without a data dependency: with 8–10 times at once the CPU overlaps their
    /// latencies, and the optics of a time cost less than half of what they do alone.
    pub fn at_many(day: &DayConstants, clock: &[f64], out: &mut [Self]) {
        let out = &mut out[..clock.len()];
        for (o, &c) in out.iter_mut().zip(clock) {
            o.omega = hour_angle(c / 3600.0 + day.solar_time_correction);
        }
        for o in out.iter_mut() {
            o.cos_omega = o.omega.to_radians().cos();
            o.sin_alpha = sin_altitude(
                day.sin_phi,
                day.cos_phi,
                day.sin_delta,
                day.cos_delta,
                o.cos_omega,
            );
        }
        for o in out.iter_mut() {
            o.cos_alpha = (1.0 - o.sin_alpha * o.sin_alpha).max(0.0).sqrt();
        }
    }

    /// Altitude α, degrees (negative at night). Computed on demand, not per RK4 stage:
    /// the stages need only sin α and cos α, and with the DNI from the input (the
    /// weather-driven runs) nothing but the outputs needs the angle itself.
    #[inline]
    pub fn altitude(&self) -> f64 {
        self.sin_alpha.asin().to_degrees()
    }

    /// Zenith θ_z = 90° − α, degrees.
    #[inline]
    pub fn zenith(&self) -> f64 {
        90.0 - self.altitude()
    }

    /// A placeholder for buffers (hour angle 0, sun on the horizon).
    pub const ZERO: Self = Self {
        omega: 0.0,
        sin_alpha: 0.0,
        cos_alpha: 1.0,
        cos_omega: 1.0,
    };

    /// East and north components of the unit vector toward the sun (up = sin α):
    /// `east = −cos δ sin ω`, `north = cos φ sin δ − sin φ cos δ cos ω`.
    /// Equivalent to `cos α · (sin, cos)(azimuth)` without the inverse cosine.
    pub fn east_north(&self, day: &DayConstants) -> (f64, f64) {
        // sin_cos is (sin, cos): the kept cosine is the one it would compute.
        let sin_w = self.omega.to_radians().sin();
        let east = -day.cos_delta * sin_w;
        let north = day.cos_phi * day.sin_delta - day.sin_phi * day.cos_delta * self.cos_omega;
        (east, north)
    }

    /// Azimuth in degrees clockwise from north, see [`azimuth`].
    pub fn azimuth(&self, day: &DayConstants) -> f64 {
        azimuth(
            self.sin_alpha,
            self.cos_alpha,
            day.sin_phi,
            day.cos_phi,
            day.sin_delta,
            self.omega,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design_site() -> Site {
        Site {
            latitude: 23.5,
            longitude: 120.0,
            utc_offset: 8.0,
            day_of_year: 172,
        }
    }

    #[test]
    fn declination_day_172() {
        // 360 · (284 + 172) / 365 = 449.7534° ≡ 89.7534°, sin = 0.9999907,
        // δ = 23.45 · 0.9999907 = 23.4498°.
        assert!(
            (declination(172.0) - 23.4498).abs() < 1e-4,
            "{}",
            declination(172.0)
        );
        // Equinox-ish: day 81 → 360·365/365 = 360° → δ = 0.
        assert!(declination(81.0).abs() < 1e-9);
    }

    #[test]
    fn equation_of_time_values() {
        // n = 81: B = 0 → EoT = −7.53 min.
        assert!((equation_of_time(81.0) + 7.53).abs() < 1e-12);
        // n = 172: B = 360·91/364 = 90° → EoT = 9.87·sin 180° − 7.53·cos 90° − 1.5·sin 90°
        // = −1.5 min.
        assert!((equation_of_time(172.0) + 1.5).abs() < 1e-9);
    }

    #[test]
    fn solar_time_at_standard_meridian() {
        // λ = 120° E, UTC+8: the longitude correction vanishes, t_s = clock/3600 + EoT/60.
        let ts = solar_time(43_200.0, 120.0, 8.0, -1.5);
        assert!((ts - (12.0 - 0.025)).abs() < 1e-12);
        assert!((hour_angle(ts) + 0.375).abs() < 1e-12);
        // One degree of longitude east is 4 minutes earlier solar noon.
        let ts2 = solar_time(43_200.0, 121.0, 8.0, 0.0);
        assert!((ts2 - (12.0 + 4.0 / 60.0)).abs() < 1e-12);
    }

    #[test]
    fn day_and_clock_rollover() {
        assert_eq!(day_and_clock(172, 28_800.0), (172, 28_800.0, 0.0));
        assert_eq!(day_and_clock(172, 86_400.0), (173, 0.0, 86_400.0));
        assert_eq!(
            day_and_clock(172, 2.5 * 86_400.0),
            (174, 43_200.0, 172_800.0)
        );
        assert_eq!(day_and_clock(172, -3_600.0), (171, 82_800.0, -86_400.0));
        // The year wraps (§1): day 365 is followed by day 1, and year 10 is year 0.
        assert_eq!(day_and_clock(365, 86_400.0).0, 1);
        assert_eq!(day_and_clock(1, -86_400.0).0, 365);
        let ten_years = 10.0 * 365.0 * 86_400.0;
        assert_eq!(day_and_clock(172, ten_years + 43_200.0).0, 172);
        assert_eq!(day_and_clock(366, 0.0).0, 1);
        // Just below a day boundary must never give clock = 86400.
        let (n, c, _) = day_and_clock(172, 86_400.0 - 1e-12);
        assert!(c < DAY && (n == 172 || (n == 173 && c == 0.0)));
    }

    #[test]
    fn noon_position_design_day() {
        // At solar noon ω = 0: α = 90° − |φ − δ| = 90 − (23.5 − 23.4498) = 89.9502°.
        let site = design_site();
        let day = DayConstants::new(&site, 172);
        // Solar noon: t_s = 12 → clock = (12 − EoT/60)·3600 = 12.025 h.
        let p = SunPosition::at(&day, 12.025 * 3600.0);
        assert!(p.omega.abs() < 1e-9);
        assert!((p.altitude() - 89.9502).abs() < 1e-3, "{}", p.altitude());
        assert!((p.zenith() - 0.0498).abs() < 1e-3);
        // φ > δ: the noon sun is (just) south. 0.05° from the zenith the azimuth is
        // ill-conditioned (ω is only zero to round-off), hence the loose tolerance.
        assert!(
            (p.azimuth(&day) - 180.0).abs() < 1e-2,
            "{}",
            p.azimuth(&day)
        );
    }

    #[test]
    fn morning_east_afternoon_west_symmetric() {
        let site = design_site();
        let day = DayConstants::new(&site, 172);
        let noon = 12.025 * 3600.0;
        let am = SunPosition::at(&day, noon - 3.0 * 3600.0);
        let pm = SunPosition::at(&day, noon + 3.0 * 3600.0);
        // ω = ∓45°: same altitude, azimuths mirror about south.
        assert!((am.altitude() - pm.altitude()).abs() < 1e-9);
        let (a_am, a_pm) = (am.azimuth(&day), pm.azimuth(&day));
        assert!(a_am > 0.0 && a_am < 180.0 && a_pm > 180.0 && a_pm < 360.0);
        assert!((a_am + a_pm - 360.0).abs() < 1e-9);
        // Hand check at ω = −45°: sin α = sin23.5 sin23.4498 + cos23.5 cos23.4498 cos45
        // = 0.39875·0.39795 + 0.91706·0.91741·0.70711 = 0.15869 + 0.59491 = 0.75360,
        // α = 48.90°.
        assert!((am.altitude() - 48.90).abs() < 0.01, "{}", am.altitude());
        // June morning in the tropics: the sun rises north of east (azimuth < 90°).
        assert!(a_am < 90.0, "{a_am}");
    }

    #[test]
    fn azimuth_due_north_and_edges() {
        // Tropical noon with δ > φ: sun due north → 0°, never 360°.
        let site = Site {
            latitude: 10.0,
            ..design_site()
        };
        let day = DayConstants::new(&site, 172);
        let p = SunPosition::at(&day, 12.025 * 3600.0);
        let a = p.azimuth(&day);
        assert!((0.0..360.0).contains(&a));
        assert!(!(1e-4..=360.0 - 1e-4).contains(&a), "{a}");
        // North pole: cos φ = 0 uses the vector form and stays finite.
        let pole = Site {
            latitude: 90.0,
            ..design_site()
        };
        let day = DayConstants::new(&pole, 172);
        for k in 0..48 {
            let p = SunPosition::at(&day, k as f64 * 1800.0);
            let a = p.azimuth(&day);
            assert!(a.is_finite() && (0.0..360.0).contains(&a));
            assert!((p.altitude() - day.delta).abs() < 1e-6);
        }
        // Sun exactly at the zenith: finite.
        let a = azimuth(1.0, 0.0, 0.4, 0.9, 0.4, 0.0);
        assert!(a.is_finite());
    }

    #[test]
    fn night_is_finite() {
        let site = design_site();
        let day = DayConstants::new(&site, 172);
        for k in 0..=96 {
            let p = SunPosition::at(&day, k as f64 * 900.0);
            let a = p.azimuth(&day);
            assert!(p.altitude().is_finite() && p.zenith().is_finite() && a.is_finite());
            assert!((0.0..360.0).contains(&a));
        }
        // Midnight: below the horizon, sun to the north.
        let p = SunPosition::at(&day, 0.0);
        assert!(p.altitude() < 0.0);
        let a = p.azimuth(&day);
        assert!(!(90.0..=270.0).contains(&a), "{a}");
    }

    #[test]
    fn hour_angle_past_180_gets_the_right_side() {
        // ω = 190° is 170° east of the meridian: azimuth must be east-ish (< 180°).
        let (sp, cp) = 60f64.to_radians().sin_cos();
        let (sd, cd) = 23.0f64.to_radians().sin_cos();
        let sa = sin_altitude(sp, cp, sd, cd, 190f64.to_radians().cos());
        let ca = (1.0 - sa * sa).sqrt();
        let a = azimuth(sa, ca, sp, cp, sd, 190.0);
        let b = azimuth(sa, ca, sp, cp, sd, -170.0);
        assert!((a - b).abs() < 1e-9 && a < 180.0, "{a} {b}");
    }

    #[test]
    fn wrap_and_fold() {
        assert_eq!(wrap_180(190.0), -170.0);
        assert_eq!(wrap_180(-180.0), 180.0);
        assert_eq!(wrap_180(-190.0), 170.0);
        assert_eq!(wrap_180(540.0), 180.0);
        assert_eq!(wrap_180(12.5), 12.5);
        // atan2 branch: exactly west of north gives 360 − x, never 360.
        let a = azimuth(1.0, 0.0, 1.0, 0.0, 0.4, -1e-300);
        assert!((0.0..360.0).contains(&a));
    }

    #[test]
    fn sun_vector_matches_azimuth() {
        let site = design_site();
        let day = DayConstants::new(&site, 172);
        for k in 0..96 {
            let p = SunPosition::at(&day, f64::from(k) * 900.0 + 7.0);
            let (east, north) = p.east_north(&day);
            let az = p.azimuth(&day).to_radians();
            assert!((east - p.cos_alpha * az.sin()).abs() < 1e-9, "k = {k}");
            assert!((north - p.cos_alpha * az.cos()).abs() < 1e-9, "k = {k}");
            let norm = east * east + north * north + p.sin_alpha * p.sin_alpha;
            assert!((norm - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn lanes_are_single_calls_bit_for_bit() {
        let day = DayConstants::new(&design_site(), 172);
        let clock: Vec<f64> = (0..10).map(|k| 21_600.0 + 3_719.3 * f64::from(k)).collect();
        let mut many = [SunPosition::ZERO; 10];
        SunPosition::at_many(&day, &clock, &mut many);
        for (c, m) in clock.iter().zip(&many) {
            let one = SunPosition::at(&day, *c);
            let bits = |p: &SunPosition| {
                [
                    p.omega,
                    p.sin_alpha,
                    p.cos_alpha,
                    p.cos_omega,
                    p.altitude(),
                    p.zenith(),
                ]
                .map(f64::to_bits)
            };
            assert_eq!(bits(&one), bits(m), "clock {c}");
        }
    }

    #[test]
    fn east_north_with_the_kept_cosine_is_the_sin_cos_form_bit_for_bit() {
        let day = DayConstants::new(&design_site(), 172);
        for k in 0..2000 {
            let p = SunPosition::at(&day, 43.21 * f64::from(k));
            let (sin_w, cos_w) = p.omega.to_radians().sin_cos();
            let east = -day.cos_delta * sin_w;
            let north = day.cos_phi * day.sin_delta - day.sin_phi * day.cos_delta * cos_w;
            let (e, n) = p.east_north(&day);
            assert_eq!(
                (e.to_bits(), n.to_bits()),
                (east.to_bits(), north.to_bits()),
                "k = {k}"
            );
        }
    }

    #[test]
    fn time_above_bounds_the_sampled_sun() {
        for (lat, n) in [
            (23.5, 172),
            (23.5, 355),
            (62.0, 355),
            (-45.0, 172),
            (89.9, 172),
        ] {
            let site = Site {
                latitude: lat,
                ..design_site()
            };
            let day = DayConstants::new(&site, n);
            let noon = solar_noon_clock(&day);
            for s in [-0.5, 0.0, 0.3, 0.587, 0.95] {
                let above = time_above(&day, s);
                for k in 0..=2880 {
                    let c = f64::from(k) * 30.0;
                    let p = SunPosition::at(&day, c);
                    let off = ((c - noon).rem_euclid(DAY) + DAY / 2.0).rem_euclid(DAY) - DAY / 2.0;
                    let may = match above {
                        TimeAbove::Never => false,
                        TimeAbove::Always => true,
                        // 1 ms of slack for round-off at the boundary.
                        TimeAbove::Within(w) => off.abs() < w + 1e-3,
                    };
                    assert!(
                        may || p.sin_alpha <= s,
                        "{lat} {n} {s}: clock {c}, {above:?}"
                    );
                }
            }
        }
        // Design day: the canyon cut-off (sin 35.93 deg = 0.5869) is cleared for about
        // 3 h 58 min either side of noon.
        let day = DayConstants::new(&design_site(), 172);
        let TimeAbove::Within(w) = time_above(&day, 0.5868) else {
            panic!()
        };
        assert!((w / 3600.0 - 3.96).abs() < 0.05, "{}", w / 3600.0);
    }

    #[test]
    fn day_constants_follow_the_day() {
        let site = design_site();
        let d1 = DayConstants::new(&site, 172);
        let d2 = DayConstants::new(&site, 173);
        assert_eq!((d1.n, d2.n), (172, 173));
        assert!((d2.delta - declination(173.0)).abs() < 1e-15);
        assert!((d1.solar_time_correction + 1.5 / 60.0).abs() < 1e-9);
        let (p1, p2) = (
            SunPosition::at(&d1, 43_200.0),
            SunPosition::at(&d2, 43_200.0),
        );
        assert!(p1.altitude() != p2.altitude());
    }
}
