//! The optics pipeline: the light on the array and the sensor at given times, and what
//! the plant keeps between substeps because it is expensive and a pure function of its
//! key (the day's sun constants and dark window, the optics of stage times, the last
//! I_eff evaluation, the last actuator displacement). Each cache says which inputs its key covers; the tests change every input
//! that feeds a cached quantity and check that the cache follows.

use crate::physics::irradiance::{
    canyon_cutoff_sin, canyon_factor, dni_scale, effective_irradiance, fixed_cos_incidence_vector,
    meinel_many, noon_zenith, tracker_cos_incidence,
};
use crate::physics::sun::{
    DAY, DayConstants, SunPosition, TimeAbove, day_and_clock, solar_noon_clock, time_above,
};

use crate::physics::biology::f_bio;
use crate::physics::sun::Site;

use super::SkyParams;
use super::params::Derived;
use super::step::{BLOCK, State};
use super::{MountType, Plant, SkySource};

/// A state that a dark substep maps onto itself bit for bit, and the substep lengths
/// (f64 bits) for which that was seen.
///
/// Key: the state's bits and the substep length. Inputs covered: none, so it is
/// dropped at the start of every communication step (the inputs may have changed).
#[derive(Clone, Debug)]
pub(super) struct DarkFixedPoint {
    pub(super) state: State,
    pub(super) lengths: [u64; 4],
    /// The entry of `lengths` to replace next.
    pub(super) next: usize,
}

/// Day-level optics constants: the sun's day constants, the DNI scale (which needs
/// M(θ_noon)) and where the day is certainly dark, valid for simulation times in
/// `[t_start, t_end)`.
///
/// Key: the day (time range). Inputs covered: none; it depends on fixed parameters only
/// (cleared by [`Plant::initialize`]). Inside the dark window ξ = 0, so no DNI input
/// can light it; an input that brings light there (diffuse) must disable the window.
#[derive(Clone, Copy, Debug)]
pub(super) struct Day {
    pub(super) sun: DayConstants,
    pub(super) dni_scale: f64,
    pub(super) t_start: f64,
    pub(super) t_end: f64,
    pub(super) dark: Dark,
    /// Where the sun is above the horizon (`sin α > 0`), for `mech.standby_mode = 2`.
    pub(super) daylight: TimeAbove,
    /// This day's solar noon, simulation time.
    pub(super) noon: f64,
}

/// Where in a day the beam ξ·DNI is certainly 0 at every instant, so that a substep
/// there needs no optics: its RK4 stages all see I_eff = 0, f_bio = 0, whatever β.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Dark {
    /// Nothing certified: every substep computes its optics.
    Nowhere,
    /// All day (the sun never clears the canyon's cut-off altitude, or DNI = 0).
    AllDay,
    /// Everywhere farther than `half` seconds from the solar noons `noon + k·86400`.
    Outside { noon: f64, half: f64 },
}

/// Margins of the dark window. The canyon factor is 0 exactly where sin α ≤ sin α_c
/// (the cut-off); the window is computed for sin α ≤ sin α_c − 1e-9, and then widened by
/// 1 s on each side. Round-off in the computed sin α and ξ is about 1e-16. The window's
/// own bounds are good to well under a millisecond (the inverse cosine is
/// ill-conditioned near ±1, but only like a square root: 1e-8 rad for 1e-16), and where
/// the sun's daily path is nearly flat (cos φ cos δ near 0, a pole) the 1e-9 on sin α
/// covers what the time margin cannot. So inside the window the plain computation
/// yields ξ = 0 exactly: skipping it changes no bit.
pub(super) const DARK_SIN_MARGIN: f64 = 1e-9;
pub(super) const DARK_TIME_MARGIN: f64 = 1.0;

impl Dark {
    pub(super) fn new(sun: &DayConstants, t_start: f64, d_over_p: f64, no_dni: bool) -> Self {
        if no_dni {
            return Self::AllDay;
        }
        match time_above(sun, canyon_cutoff_sin(d_over_p) - DARK_SIN_MARGIN) {
            TimeAbove::Never => Self::AllDay,
            TimeAbove::Always => Self::Nowhere,
            TimeAbove::Within(w) if w + DARK_TIME_MARGIN < DAY / 2.0 => Self::Outside {
                // The noon of this day's constants inside [t_start, t_start + DAY).
                noon: t_start + solar_noon_clock(sun).rem_euclid(DAY),
                half: w + DARK_TIME_MARGIN,
            },
            TimeAbove::Within(_) => Self::Nowhere,
        }
    }
}

impl Day {
    /// Whether the sun is above the horizon at `t` (a time in this day), by the day's
    /// analytic daylight window: within `w` of a solar noon `noon + k·86400`.
    pub(super) fn sun_up(&self, t: f64) -> bool {
        match self.daylight {
            TimeAbove::Never => false,
            TimeAbove::Always => true,
            TimeAbove::Within(w) => {
                // rem_euclid without its fmod where |t − noon| < DAY (t in this day),
                // where fmod returns its argument exactly: the same bits.
                let x = t - self.noon;
                let x = if x.abs() >= DAY {
                    x.rem_euclid(DAY)
                } else if x < 0.0 {
                    x + DAY
                } else {
                    x
                };
                x.min(DAY - x) < w
            }
        }
    }

    /// The day containing simulation time `t`, and the clock time of `t` in it.
    pub(super) fn containing(d: &Derived, sky: &SkyParams, t: f64) -> (Self, f64) {
        let site = &d.site;
        let (n, clock, t_start) = day_and_clock(site.day_of_year, t);
        let sun = DayConstants::new(site, n);
        let theta_noon = noon_zenith(site.latitude, sun.delta);
        let scale = dni_scale(sky.i_peak, sky.i_sc, theta_noon);
        // Clear sky with a zero scale (polar night with I_peak > 0): DNI = 0 all day.
        let no_dni = d.source == SkySource::ClearSky && scale == 0.0;
        let day = Day {
            sun,
            dni_scale: scale,
            t_start,
            t_end: t_start + DAY,
            dark: Dark::new(&sun, t_start, d.d_over_p, no_dni),
            daylight: time_above(&sun, 0.0),
            noon: t_start + solar_noon_clock(&sun).rem_euclid(DAY),
        };
        (day, clock)
    }

    /// Whether every instant of `[t0, t1]` is certainly dark and lies in this day.
    #[inline]
    pub(super) fn dark(&self, t0: f64, t1: f64) -> bool {
        // The end must lie before midnight: a stage at t_end uses the next day's sun.
        if !(t0 >= self.t_start && t1 < self.t_end) {
            return false;
        }
        match self.dark {
            Dark::Nowhere => false,
            Dark::AllDay => true,
            // Clear of the lit interval around this day's noon and its neighbours (a
            // noon near midnight puts part of the lit interval in the next day's clock).
            Dark::Outside { noon, half } => [noon - DAY, noon, noon + DAY]
                .iter()
                .all(|&c| t1 <= c - half || t0 >= c + half),
        }
    }
}

impl Default for Day {
    /// An empty range (NaN bounds), so the first use computes the day.
    fn default() -> Self {
        let site = Site {
            latitude: 0.0,
            longitude: 0.0,
            utc_offset: 0.0,
            day_of_year: 1,
        };
        Self {
            sun: DayConstants::new(&site, 1),
            dni_scale: 0.0,
            t_start: f64::NAN,
            t_end: f64::NAN,
            dark: Dark::Nowhere,
            daylight: TimeAbove::Always,
            noon: f64::NAN,
        }
    }
}

/// The sun and the β-independent optics at one instant (the end of the last block is
/// kept as `Plant::end_optics`). Key: the time. Inputs covered: none; the optics are
/// the sun and the clear-sky DNI, and the input DNI enters only through
/// [`Optics::beam`] at each use.
#[derive(Clone, Copy, Debug)]
pub(super) struct Optics {
    pub(super) t: f64,
    pub(super) sun: SunPosition,
    pub(super) xi: f64,
    /// Clear-sky DNI, W/m²; NaN where it was not needed (ξ = 0 at every time computed
    /// together, or the DNI is the input's: no stage can use it), computed on demand
    /// for the outputs.
    pub(super) dni_clear: f64,
    /// cos of the incidence on the fixed plane (fixed mount only, else 0).
    pub(super) cos_fixed: f64,
}

impl Optics {
    /// A placeholder for buffers.
    pub(super) const ZERO: Self = Self {
        t: f64::NAN,
        sun: SunPosition::ZERO,
        xi: 0.0,
        dni_clear: f64::NAN,
        cos_fixed: 0.0,
    };

    /// The beam ξ·DNI available to a sun-facing plane (DNI from `dni_ext` if given).
    #[inline]
    pub(super) fn beam(&self, dni_ext: Option<f64>) -> f64 {
        if self.xi > 0.0 {
            self.xi * dni_ext.unwrap_or(self.dni_clear)
        } else {
            0.0
        }
    }
}

/// The light on the array at one stage apart from its geometry: the beam ξ·DNI
/// available to a sun-facing plane, and the isotropic diffuse irradiance on a
/// horizontal plane, `sky.diffuse_factor · dhi_in` (§3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Light {
    pub(super) beam: f64,
    pub(super) diffuse: f64,
}

impl Light {
    /// The diffuse irradiance on a plane tilted by γ with cos γ given:
    /// `I_dif(γ) = diffuse · (1 + cos γ) / 2` (§3).
    #[inline]
    pub(super) fn diffuse_on(&self, cos_tilt: f64) -> f64 {
        self.diffuse * (1.0 + cos_tilt) / 2.0
    }
}

/// The last I_eff evaluation and the last β's sine and cosine, kept across substeps:
/// a stuck substep evaluates the same (time, β) at both midpoint stages, and its end
/// stage is the next substep's start. A pure function of its key, so never stale.
///
/// Key: (time, beam ξ·DNI, diffuse, β). Inputs covered: `dni_in` (through the beam),
/// `dhi_in` (through the diffuse term) and `u_cmd`, `tau_ext` (through β). It holds
/// I_eff and f_bio, not P_bio, so `bio_scale` needs no place in the key; an input that
/// changes I_eff otherwise must be added to it.
#[derive(Clone, Copy, Debug)]
pub(super) struct StageMemo {
    pub(super) beta: f64,
    pub(super) sin_beta: f64,
    pub(super) cos_beta: f64,
    /// Key of the last evaluation: time, beam ξ·DNI, diffuse, tilt.
    pub(super) key: (f64, f64, f64, f64),
    pub(super) i_eff: f64,
    pub(super) f_bio: f64,
}

impl Default for StageMemo {
    fn default() -> Self {
        // NaN keys never compare equal: the first evaluation always computes.
        Self {
            beta: f64::NAN,
            sin_beta: 0.0,
            cos_beta: 1.0,
            key: (f64::NAN, f64::NAN, f64::NAN, f64::NAN),
            i_eff: 0.0,
            f_bio: 0.0,
        }
    }
}

impl StageMemo {
    /// I_eff and f_bio(I_eff) for the optics `o`, the light and tilt β.
    #[inline]
    pub(super) fn eval(&mut self, o: &Optics, light: Light, beta: f64, d: &Derived) -> (f64, f64) {
        let key = (o.t, light.beam, light.diffuse, beta);
        if key == self.key {
            return (self.i_eff, self.f_bio);
        }
        let i_eff = self.irradiance(o, light, beta, d);
        let f = bio_response(i_eff, d.bio.i_sat);
        self.remember(key, i_eff, f);
        (i_eff, f)
    }

    /// I_eff (eq. 5 and §3) for the optics `o`, the light and tilt β (not memoised; β's
    /// sine and cosine are): `glass · (ξ·DNI·max(0, cos θ) + I_dif(γ))`, the aperture's
    /// tilt γ being |β| on the tracker and β_f on the fixed mount.
    #[inline]
    pub(super) fn irradiance(&mut self, o: &Optics, light: Light, beta: f64, d: &Derived) -> f64 {
        let tracker = d.mount == MountType::Tracker;
        if tracker && (light.beam > 0.0 || light.diffuse != 0.0) && beta != self.beta {
            (self.sin_beta, self.cos_beta) = beta.to_radians().sin_cos();
            self.beta = beta;
        }
        let beam = if light.beam <= 0.0 {
            0.0 // night, or fully shaded: skip the trigonometry
        } else if tracker {
            tracker_irradiance(o, light.beam, (self.sin_beta, self.cos_beta))
        } else {
            effective_irradiance(light.beam, o.cos_fixed)
        };
        if light.diffuse == 0.0 {
            return d.glass * beam;
        }
        // cos |β| = cos β.
        let cos_tilt = if tracker {
            self.cos_beta
        } else {
            d.sin_cos_tilt.1
        };
        d.glass * (beam + light.diffuse_on(cos_tilt))
    }

    /// Make `(i_eff, f_bio)` the memo of `key` = (time, beam, diffuse, tilt).
    #[inline]
    pub(super) fn remember(&mut self, key: (f64, f64, f64, f64), i_eff: f64, f_bio: f64) {
        (self.key, self.i_eff, self.f_bio) = (key, i_eff, f_bio);
    }
}

/// I_eff on the tracker at tilt β (given as sin β, cos β) for the optics `o` and a beam
/// ξ·DNI > 0.
#[inline]
pub(super) fn tracker_irradiance(o: &Optics, beam: f64, (sin_beta, cos_beta): (f64, f64)) -> f64 {
    let cos_inc = tracker_cos_incidence(o.sun.sin_alpha, o.sun.cos_alpha, sin_beta, cos_beta);
    effective_irradiance(beam, cos_inc)
}

/// f_bio(I_eff), with the exponential skipped where there is no light.
#[inline]
pub(super) fn bio_response(i_eff: f64, i_sat: f64) -> f64 {
    if i_eff > 0.0 {
        f_bio(i_eff, i_sat)
    } else {
        0.0
    }
}

/// The last actuator displacement s(β), keyed by β's bits: the outputs need s at every
/// communication point, and between two the tilt rarely changes (a stuck axis). Valid
/// for one linkage geometry: cleared by [`Plant::initialize`]. Inputs covered: all of
/// them, through β (s depends on nothing else).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct LastS(pub(super) Option<(u64, f64)>);

impl LastS {
    #[inline]
    pub(super) fn get(&mut self, beta: f64, s: impl FnOnce(f64) -> f64) -> f64 {
        match self.0 {
            Some((bits, value)) if bits == beta.to_bits() => value,
            _ => {
                let value = s(beta);
                self.0 = Some((beta.to_bits(), value));
                value
            }
        }
    }
}

impl Plant {
    /// Make `self.day` the day containing `t` (recomputed only when the day changes)
    /// and return the clock time of `t` in it.
    pub(super) fn day_clock(&mut self, t: f64) -> f64 {
        // The common case, a time inside the cached day: no floor, no division.
        if t >= self.day.t_start && t < self.day.t_end {
            return t - self.day.t_start;
        }
        let clock;
        (self.day, clock) = Day::containing(&self.derived, &self.params.sky, t);
        clock
    }

    /// The sun and the β-independent optics at time `t`.
    pub(super) fn optics(&mut self, t: f64) -> Optics {
        let clock = self.day_clock(t);
        let mut o = [Optics::ZERO];
        self.optics_in_day(&[t], &[clock], &mut o);
        o[0]
    }

    /// [`Plant::optics`] at the increasing times `t` (at most `2·BLOCK`) into `out`,
    /// computed together when all lie in one day; bit-identical to single calls.
    pub(super) fn optics_many(&mut self, t: &[f64], out: &mut [Optics]) {
        let n = t.len();
        let mut clock = [0.0; 2 * BLOCK];
        clock[0] = self.day_clock(t[0]);
        if t[n - 1] >= self.day.t_start && t[n - 1] < self.day.t_end {
            for i in 1..n {
                clock[i] = t[i] - self.day.t_start;
            }
            self.optics_in_day(t, &clock[..n], out);
        } else {
            // The block crosses midnight: one day at a time.
            for (o, &ti) in out.iter_mut().zip(t) {
                *o = self.optics(ti);
            }
        }
    }

    /// Optics at times `t` with clock times `clock` (at most `2·BLOCK`), all in the
    /// cached day, into `out`. Lane by lane, like [`SunPosition::at_many`].
    pub(super) fn optics_in_day(&self, t: &[f64], clock: &[f64], out: &mut [Optics]) {
        optics_in_day(&self.day, &self.derived, t, clock, out);
    }
}

/// The sun and the β-independent optics at the times `t` (at most `2·BLOCK`) with clock
/// times `clock`, all in `day`, into `out`. Lane by lane, like [`SunPosition::at_many`].
pub(super) fn optics_in_day(day: &Day, d: &Derived, t: &[f64], clock: &[f64], out: &mut [Optics]) {
    let n = t.len();
    let out = &mut out[..n];
    let mut sun = [SunPosition::ZERO; 2 * BLOCK];
    SunPosition::at_many(&day.sun, clock, &mut sun);
    let mut any_lit = false;
    for ((o, &ti), &s) in out.iter_mut().zip(t).zip(&sun) {
        let xi = canyon_factor(d.d_over_p, s.sin_alpha, s.cos_alpha);
        any_lit |= xi > 0.0;
        *o = Optics {
            t: ti,
            sun: s,
            xi,
            dni_clear: f64::NAN,
            cos_fixed: 0.0,
        };
    }
    // The DNI only reaches the stages through ξ·DNI: skip Meinel where ξ = 0
    // (night, or a sun below the canyon cut-off altitude) at every lane, and where the
    // DNI is the input's (`sky.source = 2`: no stage reads the clear sky; the outputs
    // compute it on demand from the NaN).
    if any_lit && d.source != SkySource::Input {
        let zenith: [f64; 2 * BLOCK] = std::array::from_fn(|i| sun[i].zenith());
        let sin_alpha: [f64; 2 * BLOCK] = std::array::from_fn(|i| sun[i].sin_alpha);
        let mut m = [0.0; 2 * BLOCK];
        meinel_many(&zenith[..n], &sin_alpha[..n], &mut m);
        for (o, m) in out.iter_mut().zip(m) {
            o.dni_clear = day.dni_scale * m;
        }
    }
    if d.mount == MountType::Fixed {
        for o in out.iter_mut().filter(|o| o.sun.sin_alpha > 0.0) {
            let (east, north) = o.sun.east_north(&day.sun);
            o.cos_fixed = fixed_cos_incidence_vector(
                o.sun.sin_alpha,
                east,
                north,
                d.sin_cos_tilt,
                d.sin_cos_gamma,
            );
        }
    }
}

/// The optics at a time `t` that no block precomputed (a stage inside a substep, from
/// the event-located rule), in `day` if `t` lies in it, else in its own day.
pub(super) fn optics_at(day: &Day, d: &Derived, sky: &SkyParams, t: f64) -> Optics {
    let mut o = [Optics::ZERO];
    if t >= day.t_start && t < day.t_end {
        optics_in_day(day, d, &[t], &[t - day.t_start], &mut o);
    } else {
        let (other, clock) = Day::containing(d, sky, t);
        optics_in_day(&other, d, &[t], &[clock], &mut o);
    }
    o[0]
}
