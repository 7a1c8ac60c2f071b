//! The BpvPlant model: parameters, inputs, state and outputs, composed from the physics
//! modules. No FMI types here except [`fmu_export::Problem`] for validation.
//!
//! One communication step is cut into RK4 substeps aligned to `startTime + k·h`
//! (MODEL.md §6). The sun and the β-independent optics are evaluated only at the three
//! times an RK4 substep needs (start, midpoint, end), and the end is the next
//! substep's start. Everything constant over a day is cached per day. The substeps go
//! in blocks of five (`Plant::run_block`):
//!
//! - the optics of all stage times of a block are computed together, one libm function
//!   at a time over all of them, so that the CPU overlaps the calls' latencies;
//! - while the axis is at rest (stuck with held inputs, or the fixed mount) the block's
//!   P_bio values are computed the same way, then the RK4 sums in order;
//! - where the beam is certainly 0 (night, the sun below the canyon's cut-off, or no
//!   DNI; a per-day analytic window with margins, `Dark`) no optics are computed,
//!   and a dark substep that leaves the state unchanged is not repeated.
//!
//! None of this changes a bit of the result: `plain = true` (tests only) steps one
//! substep at a time with its own stage optics, and the tests compare both paths bit
//! for bit over days and nights.
#![deny(unsafe_code)]
// Field names mirror the FMI names (`array.P` → `array_P`, `I_av`), so code, interface
// and paper read side by side.
#![allow(non_snake_case)]

use fmu_export::Problem;
use nalgebra::Vector4;
use serde::{Deserialize, Serialize};

use crate::physics::biology::{f_bio, p_bio};
use crate::physics::clamp;
use crate::physics::dynamics::{self, Augmented, E_BIO, E_DRIVE, Mechanics, Stage, SubstepInput};
use crate::physics::irradiance::{
    canyon_cutoff_sin, canyon_factor, clear_sky_dni, dni_scale, effective_irradiance, external_dni,
    fixed_cos_incidence_vector, meinel_many, noon_zenith, tracker_cos_incidence,
};
use crate::physics::linkage::Linkage;
use crate::physics::noise::SensorNoise;
use crate::physics::sun::{
    DAY, DayConstants, Site, SunPosition, TimeAbove, day_and_clock, solar_noon_clock, time_above,
};

/// Where the DNI comes from (`sky.source`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SkySource {
    /// Clear-sky Meinel model (§3).
    ClearSky = 1,
    /// The `dni_in` input (measured or TMY data).
    Input = 2,
}

impl SkySource {
    /// The item with FMI enumeration value `v`.
    pub fn from_i32(v: i32) -> Option<Self> {
        match v {
            1 => Some(Self::ClearSky),
            2 => Some(Self::Input),
            _ => None,
        }
    }
}

/// What carries the array (`mount.type`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum MountType {
    /// Single-axis tilt tracker with the linkage and servo (the azimuth follows the sun).
    Tracker = 1,
    /// Fixed plane (Baseline A): no dynamics, no actuator losses.
    Fixed = 2,
}

impl MountType {
    /// The item with FMI enumeration value `v`.
    pub fn from_i32(v: i32) -> Option<Self> {
        match v {
            1 => Some(Self::Tracker),
            2 => Some(Self::Fixed),
            _ => None,
        }
    }
}

/// Every parameter of INTERFACE.md's BpvPlant table, one field each, named after the
/// FMI variable with `.` replaced by `_`. Units as in the interface (degrees, mm, …).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// `site.latitude`, φ in degrees north.
    pub site_latitude: f64,
    /// `site.longitude`, λ in degrees east.
    pub site_longitude: f64,
    /// `site.utc_offset`, hours.
    pub site_utc_offset: f64,
    /// `site.day_of_year`, n at t = 0.
    pub site_day_of_year: i32,
    /// `sky.source`: 1 clear sky, 2 input ([`SkySource`]).
    pub sky_source: i32,
    /// `sky.I_peak`, DNI at solar noon, W/m² (≤ 0: raw Meinel).
    pub sky_I_peak: f64,
    /// `sky.I_sc`, solar constant for raw Meinel, W/m².
    pub sky_I_sc: f64,
    /// `array.D`, tube outer diameter, mm.
    pub array_D: f64,
    /// `array.P`, tube pitch, mm.
    pub array_P: f64,
    /// `array.area`, aperture A, m².
    pub array_area: f64,
    /// `linkage.L`, link length, mm.
    pub linkage_L: f64,
    /// `linkage.stroke`, actuator stroke each way, mm.
    pub linkage_stroke: f64,
    /// `linkage.e`, eccentricity, mm.
    pub linkage_e: f64,
    /// `linkage.beta_offset`, mounting angle, degrees.
    pub linkage_beta_offset: f64,
    /// `linkage.beta_hw`, rigid hardware limit, degrees.
    pub linkage_beta_hw: f64,
    /// `mount.type`: 1 tracker, 2 fixed ([`MountType`]).
    pub mount_type: i32,
    /// `mount.fixed_tilt`, Baseline A tilt, degrees.
    pub mount_fixed_tilt: f64,
    /// `mount.fixed_azimuth`, Baseline A facing, degrees clockwise from north.
    pub mount_fixed_azimuth: f64,
    /// `bio.I_sat`, saturation irradiance, W/m².
    pub bio_I_sat: f64,
    /// `bio.P_max`, peak areal power density, W/m².
    pub bio_P_max: f64,
    /// `mech.J`, inertia, kg·m².
    pub mech_J: f64,
    /// `mech.K_v`, servo stiffness, N·m/(deg/s).
    pub mech_K_v: f64,
    /// `mech.tau_s`, static friction, N·m.
    pub mech_tau_s: f64,
    /// `mech.tau_c`, Coulomb friction, N·m.
    pub mech_tau_c: f64,
    /// `mech.omega_s`, Stribeck velocity, deg/s.
    pub mech_omega_s: f64,
    /// `mech.b`, viscous coefficient, N·m/(deg/s).
    pub mech_b: f64,
    /// `mech.eta_drive`, drive-chain efficiency.
    pub mech_eta_drive: f64,
    /// `mech.P_standby`, standby power, W.
    pub mech_P_standby: f64,
    /// `mech.h`, RK4 substep, s.
    pub mech_h: f64,
    /// `mech.start_aligned`: start aligned with the sun (§9).
    pub mech_start_aligned: bool,
    /// `mech.beta_start`, start tilt when not aligned, degrees.
    pub mech_beta_start: f64,
    /// `sensor.noise_sigma`, W/m².
    pub sensor_noise_sigma: f64,
    /// `sensor.noise_seed`.
    pub sensor_noise_seed: i32,
    /// `sensor.noise_start`, s.
    pub sensor_noise_start: f64,
    /// `sensor.noise_stop`, s.
    pub sensor_noise_stop: f64,
    /// `sensor.noise_period`, s.
    pub sensor_noise_period: f64,
}

impl Default for PlantParams {
    /// The INTERFACE.md defaults (the paper's design case).
    fn default() -> Self {
        Self {
            site_latitude: 23.5,
            site_longitude: 120.0,
            site_utc_offset: 8.0,
            site_day_of_year: 172,
            sky_source: SkySource::ClearSky as i32,
            sky_I_peak: 1000.0,
            sky_I_sc: 1353.0,
            array_D: 50.0,
            array_P: 69.0,
            array_area: 8.0,
            linkage_L: 300.0,
            linkage_stroke: 280.0,
            linkage_e: 0.0,
            linkage_beta_offset: 0.0,
            linkage_beta_hw: 70.0,
            mount_type: MountType::Tracker as i32,
            mount_fixed_tilt: 23.5,
            mount_fixed_azimuth: 180.0,
            bio_I_sat: 450.0,
            bio_P_max: 7.7,
            mech_J: 770.0,
            mech_K_v: 100.0,
            mech_tau_s: 65.0,
            mech_tau_c: 40.0,
            mech_omega_s: 0.1,
            mech_b: 5.0,
            mech_eta_drive: 0.6,
            mech_P_standby: 3.5,
            mech_h: 0.1,
            mech_start_aligned: true,
            mech_beta_start: 0.0,
            sensor_noise_sigma: 0.0,
            sensor_noise_seed: 7,
            sensor_noise_start: 43_200.0,
            sensor_noise_stop: 45_000.0,
            sensor_noise_period: 1.0,
        }
    }
}

impl PlantParams {
    /// The site of the sun calculation.
    pub fn site(&self) -> Site {
        Site {
            latitude: self.site_latitude,
            longitude: self.site_longitude,
            utc_offset: self.site_utc_offset,
            day_of_year: self.site_day_of_year,
        }
    }

    /// The linkage geometry.
    pub fn linkage(&self) -> Linkage {
        Linkage {
            l: self.linkage_L,
            stroke: self.linkage_stroke,
            e: self.linkage_e,
            beta_offset: self.linkage_beta_offset,
            beta_hw: self.linkage_beta_hw,
        }
    }

    /// The mechanical parameters of the tilt axis.
    pub fn mechanics(&self) -> Mechanics {
        Mechanics {
            j: self.mech_J,
            k_v: self.mech_K_v,
            tau_s: self.mech_tau_s,
            tau_c: self.mech_tau_c,
            omega_s: self.mech_omega_s,
            b: self.mech_b,
            eta_drive: self.mech_eta_drive,
        }
    }

    /// The sensor-noise parameters.
    pub fn noise(&self) -> SensorNoise {
        SensorNoise {
            sigma: self.sensor_noise_sigma,
            seed: self.sensor_noise_seed,
            start: self.sensor_noise_start,
            stop: self.sensor_noise_stop,
            period: self.sensor_noise_period,
        }
    }

    /// The mount; an invalid value reads as the tracker (validation reports it).
    pub fn mount(&self) -> MountType {
        MountType::from_i32(self.mount_type).unwrap_or(MountType::Tracker)
    }

    /// The DNI source; an invalid value reads as clear sky (validation reports it).
    pub fn source(&self) -> SkySource {
        SkySource::from_i32(self.sky_source).unwrap_or(SkySource::ClearSky)
    }
}

/// The inputs, held over a communication step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantInputs {
    /// `u_cmd`, commanded tilt rate, deg/s.
    pub u_cmd: f64,
    /// `dni_in`, external DNI (used when `sky.source = 2`), W/m²; negative reads as 0.
    pub dni_in: f64,
    /// `tau_ext`, external torque on the tilt axis, N·m.
    pub tau_ext: f64,
    /// `bio_scale`, multiplier on the biological power.
    pub bio_scale: f64,
}

impl Default for PlantInputs {
    fn default() -> Self {
        Self {
            u_cmd: 0.0,
            dni_in: 0.0,
            tau_ext: 0.0,
            bio_scale: 1.0,
        }
    }
}

/// Every output of INTERFACE.md's BpvPlant table at the current time, plus the
/// calculated parameters `linkage.beta_min`/`linkage.beta_max`. Always finite.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlantOutputs {
    /// Tilt β, deg.
    pub beta: f64,
    /// Tilt rate ω, deg/s.
    pub omega: f64,
    /// Actuator displacement s(β), mm, the inverse of the linkage's g (for the fixed
    /// mount: where the actuator would stand at the fixed tilt).
    pub s_actuator: f64,
    /// The tracker sits on a linkage limit.
    pub at_limit: bool,
    /// Sun zenith θ_z, deg.
    pub sun_zenith: f64,
    /// Sun azimuth, deg clockwise from north.
    pub sun_azimuth: f64,
    /// Sun altitude α, deg.
    pub sun_altitude: f64,
    /// Direct normal irradiance, W/m².
    pub dni: f64,
    /// Canyon factor ξ.
    pub xi: f64,
    /// Reference-sensor irradiance ξ·DNI plus noise, W/m².
    pub I_av: f64,
    /// Effective irradiance on the array, W/m².
    pub I_eff: f64,
    /// Steele response f_bio(I_eff).
    pub f_bio: f64,
    /// Biological power, W.
    pub P_bio: f64,
    /// Drive electrical power, W.
    pub P_drive: f64,
    /// Standby power, W (tracker only).
    pub P_standby: f64,
    /// Net power P_bio − P_drive − P_standby, W.
    pub P_net: f64,
    /// Biological energy since startTime, J.
    pub E_bio: f64,
    /// Drive energy since startTime, J.
    pub E_drive: f64,
    /// Standby energy since startTime, J.
    pub E_standby: f64,
    /// Net energy since startTime, J.
    pub E_net: f64,
    /// Time with I_eff > I_sat (at substep starts), s.
    pub t_over: f64,
    /// Time the axis moved, s.
    pub t_moving: f64,
    /// Calculated parameter `linkage.beta_min`, deg.
    pub beta_min: f64,
    /// Calculated parameter `linkage.beta_max`, deg.
    pub beta_max: f64,
}

impl PlantOutputs {
    /// Replace anything non-finite by 0, so that the outputs read during
    /// initialisation are finite even for a parameter set validation will reject.
    fn sanitize(&mut self) {
        for x in [
            &mut self.beta,
            &mut self.omega,
            &mut self.s_actuator,
            &mut self.sun_zenith,
            &mut self.sun_azimuth,
            &mut self.sun_altitude,
            &mut self.dni,
            &mut self.xi,
            &mut self.I_av,
            &mut self.I_eff,
            &mut self.f_bio,
            &mut self.P_bio,
            &mut self.P_drive,
            &mut self.P_standby,
            &mut self.P_net,
            &mut self.E_bio,
            &mut self.E_drive,
            &mut self.E_standby,
            &mut self.E_net,
            &mut self.t_over,
            &mut self.t_moving,
            &mut self.beta_min,
            &mut self.beta_max,
        ] {
            if !x.is_finite() {
                *x = 0.0;
            }
        }
    }
}

/// Constants derived from the parameters once, in [`Plant::initialize`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Derived {
    start_time: f64,
    h: f64,
    /// 1/h, for substep-index estimates.
    inv_h: f64,
    mount: MountType,
    source: SkySource,
    site: Site,
    linkage: Linkage,
    mech: Mechanics,
    noise: SensorNoise,
    beta_min: f64,
    beta_max: f64,
    /// D/P of the canyon factor.
    d_over_p: f64,
    p_max: f64,
    area: f64,
    i_sat: f64,
    p_standby: f64,
    /// sin, cos of the fixed plane's tilt β_f and azimuth γ_f.
    sin_cos_tilt: (f64, f64),
    sin_cos_gamma: (f64, f64),
}

impl Derived {
    fn new(p: &PlantParams, start_time: f64) -> Self {
        let linkage = p.linkage();
        let mount = p.mount();
        Self {
            start_time,
            h: p.mech_h,
            inv_h: 1.0 / p.mech_h,
            mount,
            source: p.source(),
            site: p.site(),
            linkage,
            mech: p.mechanics(),
            noise: p.noise(),
            beta_min: linkage.beta_min(),
            beta_max: linkage.beta_max(),
            d_over_p: p.array_D / p.array_P,
            p_max: p.bio_P_max,
            area: p.array_area,
            i_sat: p.bio_I_sat,
            // §7: the fixed mount has no actuator losses at all.
            sin_cos_tilt: p.mount_fixed_tilt.to_radians().sin_cos(),
            sin_cos_gamma: p.mount_fixed_azimuth.to_radians().sin_cos(),
            p_standby: if mount == MountType::Tracker {
                p.mech_P_standby
            } else {
                0.0
            },
        }
    }
}

/// The integrated state (everything that determines the future besides parameters
/// and inputs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct State {
    /// Current time, s.
    time: f64,
    beta: f64,
    omega: f64,
    e_bio: f64,
    e_drive: f64,
    t_over: f64,
    t_moving: f64,
}

/// A state that a dark substep maps onto itself bit for bit, and the substep lengths
/// (f64 bits) for which that was seen.
#[derive(Clone, Debug)]
struct DarkFixedPoint {
    state: State,
    lengths: [u64; 4],
    /// The entry of `lengths` to replace next.
    next: usize,
}

impl State {
    /// Equal bit for bit (unlike `==`, which equates ±0 and never NaN).
    fn same_bits(&self, o: &Self) -> bool {
        let bits = |s: &Self| {
            [
                s.time, s.beta, s.omega, s.e_bio, s.e_drive, s.t_over, s.t_moving,
            ]
            .map(f64::to_bits)
        };
        // OR of the XORs rather than `==` on the arrays, which is a memcmp call.
        let (a, b) = (bits(self), bits(o));
        a.iter().zip(&b).fold(0, |acc, (x, y)| acc | (x ^ y)) == 0
    }
}

/// Day-level optics constants: the sun's day constants, the DNI scale (which needs
/// M(θ_noon)) and where the day is certainly dark, valid for simulation times in
/// `[t_start, t_end)`.
#[derive(Clone, Copy, Debug)]
struct Day {
    sun: DayConstants,
    dni_scale: f64,
    t_start: f64,
    t_end: f64,
    dark: Dark,
}

/// Where in a day the beam ξ·DNI is certainly 0 at every instant, so that a substep
/// there needs no optics: its RK4 stages all see I_eff = 0, f_bio = 0, whatever β.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Dark {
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
const DARK_SIN_MARGIN: f64 = 1e-9;
const DARK_TIME_MARGIN: f64 = 1.0;

impl Dark {
    fn new(sun: &DayConstants, t_start: f64, d_over_p: f64, no_dni: bool) -> Self {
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
    /// Whether every instant of `[t0, t1]` is certainly dark and lies in this day.
    #[inline]
    fn dark(&self, t0: f64, t1: f64) -> bool {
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
        }
    }
}

/// The sun and the β-independent optics at one instant.
#[derive(Clone, Copy, Debug)]
struct Optics {
    t: f64,
    sun: SunPosition,
    xi: f64,
    /// Clear-sky DNI, W/m²; NaN where it was not needed (ξ = 0 at both times computed
    /// together: no stage can use it), computed on demand for the outputs.
    dni_clear: f64,
    /// cos of the incidence on the fixed plane (fixed mount only, else 0).
    cos_fixed: f64,
}

impl Optics {
    /// A placeholder for buffers.
    const ZERO: Self = Self {
        t: f64::NAN,
        sun: SunPosition::ZERO,
        xi: 0.0,
        dni_clear: f64::NAN,
        cos_fixed: 0.0,
    };

    /// The beam ξ·DNI available to a sun-facing plane (DNI from `dni_ext` if given).
    #[inline]
    fn beam(&self, dni_ext: Option<f64>) -> f64 {
        if self.xi > 0.0 {
            self.xi * dni_ext.unwrap_or(self.dni_clear)
        } else {
            0.0
        }
    }
}

/// The last I_eff evaluation and the last β's sine and cosine, kept across substeps:
/// a stuck substep evaluates the same (time, β) at both midpoint stages, and its end
/// stage is the next substep's start. A pure function of its key, so never stale.
#[derive(Clone, Copy, Debug)]
struct StageMemo {
    beta: f64,
    sin_beta: f64,
    cos_beta: f64,
    /// Key of the last evaluation: time, beam ξ·DNI, tilt.
    key: (f64, f64, f64),
    i_eff: f64,
    f_bio: f64,
}

impl Default for StageMemo {
    fn default() -> Self {
        // NaN keys never compare equal: the first evaluation always computes.
        Self {
            beta: f64::NAN,
            sin_beta: 0.0,
            cos_beta: 1.0,
            key: (f64::NAN, f64::NAN, f64::NAN),
            i_eff: 0.0,
            f_bio: 0.0,
        }
    }
}

impl StageMemo {
    /// I_eff and f_bio(I_eff) for the optics `o`, beam ξ·DNI and tilt β.
    #[inline]
    fn eval(&mut self, o: &Optics, beam: f64, beta: f64, tracker: bool, i_sat: f64) -> (f64, f64) {
        let key = (o.t, beam, beta);
        if key == self.key {
            return (self.i_eff, self.f_bio);
        }
        let i_eff = self.irradiance(o, beam, beta, tracker);
        let f = bio_response(i_eff, i_sat);
        self.remember(key, i_eff, f);
        (i_eff, f)
    }

    /// I_eff for the optics `o`, beam ξ·DNI and tilt β (not memoised; β's sine and
    /// cosine are).
    #[inline]
    fn irradiance(&mut self, o: &Optics, beam: f64, beta: f64, tracker: bool) -> f64 {
        let lit = beam > 0.0;
        if !lit {
            0.0 // night, or fully shaded: skip the trigonometry
        } else if tracker {
            if beta != self.beta {
                (self.sin_beta, self.cos_beta) = beta.to_radians().sin_cos();
                self.beta = beta;
            }
            tracker_irradiance(o, beam, (self.sin_beta, self.cos_beta))
        } else {
            effective_irradiance(beam, o.cos_fixed)
        }
    }

    /// Make `(i_eff, f_bio)` the memo of `key` = (time, beam, tilt).
    #[inline]
    fn remember(&mut self, key: (f64, f64, f64), i_eff: f64, f_bio: f64) {
        (self.key, self.i_eff, self.f_bio) = (key, i_eff, f_bio);
    }
}

/// I_eff on the tracker at tilt β (given as sin β, cos β) for the optics `o` and a beam
/// ξ·DNI > 0.
#[inline]
fn tracker_irradiance(o: &Optics, beam: f64, (sin_beta, cos_beta): (f64, f64)) -> f64 {
    let cos_inc = tracker_cos_incidence(o.sun.sin_alpha, o.sun.cos_alpha, sin_beta, cos_beta);
    effective_irradiance(beam, cos_inc)
}

/// f_bio(I_eff), with the exponential skipped where there is no light.
#[inline]
fn bio_response(i_eff: f64, i_sat: f64) -> f64 {
    if i_eff > 0.0 {
        f_bio(i_eff, i_sat)
    } else {
        0.0
    }
}

/// The last actuator displacement s(β), keyed by β's bits: the outputs need s at every
/// communication point, and between two the tilt rarely changes (a stuck axis). Valid
/// for one linkage geometry: cleared by [`Plant::initialize`].
#[derive(Clone, Copy, Debug, Default)]
struct LastS(Option<(u64, f64)>);

impl LastS {
    #[inline]
    fn get(&mut self, beta: f64, s: impl FnOnce(f64) -> f64) -> f64 {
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

/// Relative tolerance, in units of h, within which a time counts as a substep grid
/// point `startTime + k·h` (round-off of a master's time arithmetic).
const GRID_SNAP: f64 = 1e-6;

/// `floor(x)` as an integer without a libm call (baseline x86-64 has no rounding
/// instruction, and this runs on every step); saturates, NaN gives 0.
#[inline]
fn floor_i64(x: f64) -> i64 {
    let k = x as i64; // truncates toward zero
    if (k as f64) > x { k - 1 } else { k }
}

/// The BpvPlant model: parameters, held inputs, derived constants, state and the
/// outputs of the current time.
///
/// Use: set `params` and `inputs`, call [`Plant::validate`] and [`Plant::initialize`],
/// then [`Plant::do_step`] repeatedly and read [`Plant::outputs`].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plant {
    /// Parameters (fixed after initialisation).
    pub params: PlantParams,
    /// Inputs, held over each communication step.
    pub inputs: PlantInputs,
    derived: Derived,
    state: State,
    outputs: PlantOutputs,
    // Caches are pure functions of time and parameters: not serialized, rebuilt on
    // demand with bit-identical values, so a restored state continues identically.
    #[serde(skip)]
    day: Day,
    #[serde(skip)]
    end_optics: Option<Optics>,
    #[serde(skip)]
    memo: StageMemo,
    /// A state that dark substeps map onto itself with the inputs of the current step
    /// (see [`Plant::dark_substep`]).
    #[serde(skip)]
    dark_fixed_point: Option<DarkFixedPoint>,
    #[serde(skip)]
    s_memo: LastS,
    /// Test switch: one substep at a time with its own stage optics and no dark
    /// window, the plain path that the fast paths must reproduce bit for bit.
    #[serde(skip)]
    plain: bool,
}

/// Substeps per block of [`Plant::run_block`]: 10 stage times at once is where the
/// overlap of their libm calls stops paying, and 1 s communication steps (10
/// substeps) split into two whole blocks.
const BLOCK: usize = 5;

impl Default for Plant {
    /// The INTERFACE defaults, initialised at the default experiment's start (08:00).
    fn default() -> Self {
        Self::new(PlantParams::default())
    }
}

impl Plant {
    /// Start time of the DefaultExperiment (08:00), used by [`Plant::new`].
    pub const DEFAULT_START: f64 = 28_800.0;

    /// A plant with `params`, default inputs, initialised at [`Plant::DEFAULT_START`].
    pub fn new(params: PlantParams) -> Self {
        let derived = Derived::new(&params, Self::DEFAULT_START);
        let mut plant = Self {
            params,
            inputs: PlantInputs::default(),
            derived,
            state: State {
                time: Self::DEFAULT_START,
                beta: 0.0,
                omega: 0.0,
                e_bio: 0.0,
                e_drive: 0.0,
                t_over: 0.0,
                t_moving: 0.0,
            },
            outputs: PlantOutputs::default(),
            day: Day::default(),
            end_optics: None,
            memo: StageMemo::default(),
            dark_fixed_point: None,
            s_memo: LastS::default(),
            plain: false,
        };
        plant.initialize(Self::DEFAULT_START);
        plant
    }

    /// The outputs at the current time.
    pub fn outputs(&self) -> &PlantOutputs {
        &self.outputs
    }

    /// The current time, s.
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// The start time given to [`Plant::initialize`], s.
    pub fn start_time(&self) -> f64 {
        self.derived.start_time
    }

    /// Check the whole parameter set; returns every problem found, each naming the FMI
    /// variable and its value.
    pub fn validate(&self) -> Vec<Problem> {
        validate(&self.params)
    }

    /// Compute the derived constants and the initial state at `start_time` (§9), and
    /// the outputs for that time. Idempotent; never panics, and the outputs are finite
    /// even for a parameter set [`Plant::validate`] rejects.
    pub fn initialize(&mut self, start_time: f64) {
        self.derived = Derived::new(&self.params, start_time);
        self.day = Day::default();
        self.end_optics = None;
        self.memo = StageMemo::default();
        self.dark_fixed_point = None;
        self.s_memo = LastS::default();
        let beta = match self.derived.mount {
            MountType::Fixed => self.params.mount_fixed_tilt,
            MountType::Tracker => {
                let target = if self.params.mech_start_aligned {
                    // Aligned: tilt = zenith, so the sun is normal to the array.
                    self.optics(start_time).sun.zenith
                } else {
                    self.params.mech_beta_start
                };
                clamp(target, self.derived.beta_min, self.derived.beta_max)
            }
        };
        self.state = State {
            time: start_time,
            beta,
            omega: 0.0,
            e_bio: 0.0,
            e_drive: 0.0,
            t_over: 0.0,
            t_moving: 0.0,
        };
        self.update_outputs();
        // Only here: during initialisation the parameter set may still be one that
        // validation will reject, and a master may read outputs then. After a step a
        // non-finite value is not hidden but reported (fmi2Discard) by the export layer.
        self.outputs.sanitize();
    }

    /// Advance from `t` to `t + dt` with the inputs held; on return the outputs are
    /// those of `t + dt`.
    ///
    /// Substep boundaries are the grid `startTime + k·h` (computed from k, never by
    /// accumulating) plus the communication points: a step that ends off the grid ends
    /// with one shorter substep, and the next step starts by completing it. Steps that
    /// are multiples of h therefore give bit-identical trajectories however the master
    /// slices time.
    pub fn do_step(&mut self, t: f64, dt: f64) {
        let sane = dt > 0.0 && t.is_finite() && dt.is_finite();
        if !sane {
            return;
        }
        // The inputs may have changed since the last step.
        self.dark_fixed_point = None;
        let (start, h) = (self.derived.start_time, self.derived.h);
        let valid_h = h > 0.0 && h.is_finite();
        if !valid_h {
            // Only reachable with a parameter set validation rejects: one substep.
            self.substep(t, t + dt);
            self.state.time = t + dt;
            self.update_outputs();
            return;
        }
        let grid = |k: i64| start + k as f64 * h;
        let tol = GRID_SNAP * h + 8.0 * f64::EPSILON * (t + dt).abs().max(start.abs());
        // The index estimates multiply by 1/h (no division on every step); the grid
        // values themselves always come from `grid(k)`, and k is corrected below.
        let inv_h = self.derived.inv_h;
        // A time within `tol` of a grid point is that grid point (round-off of the
        // master's time arithmetic must not create sliver substeps).
        let near_grid = |x: f64| {
            let k = floor_i64((x - start) * inv_h + 0.5);
            ((x - grid(k)).abs() <= tol).then_some(k)
        };
        let end = match near_grid(t + dt) {
            Some(k) => grid(k),
            None => t + dt,
        };
        // cur, and k: the last grid point at or before cur.
        let (mut cur, mut k) = match near_grid(t) {
            Some(k) => (grid(k), k),
            None => {
                let mut k = floor_i64((t - start) * inv_h);
                if grid(k) > t {
                    k = k.saturating_sub(1);
                } else if grid(k.saturating_add(1)) <= t {
                    k = k.saturating_add(1);
                }
                (t, k)
            }
        };

        // The substep boundaries go into blocks of up to `block` substeps; each block
        // computes the optics of all its stage times together (see `run_block`).
        let block = if self.plain { 1 } else { BLOCK };
        let mut bounds = [0.0; BLOCK + 1];
        bounds[0] = cur;
        let mut n = 0;
        while cur < end {
            let next = grid(k.saturating_add(1));
            let mut t1 = if next <= end {
                k = k.saturating_add(1);
                next
            } else {
                end
            };
            if t1 <= cur {
                // h below the time's round-off: no grid progress possible.
                t1 = end;
            }
            n += 1;
            bounds[n] = t1;
            cur = t1;
            if n == block {
                self.run_block(&bounds[..=n]);
                bounds[0] = cur;
                n = 0;
            }
        }
        if n > 0 {
            self.run_block(&bounds[..=n]);
        }
        self.state.time = cur;
        self.update_outputs();
    }

    /// One substep from `t0` to `t1`.
    fn substep(&mut self, t0: f64, t1: f64) {
        self.run_block(&[t0, t1]);
    }

    /// The consecutive substeps `[b[0], b[1]], [b[1], b[2]], …` (at most [`BLOCK`]).
    ///
    /// The optics are a function of time alone, so those of every stage time of the
    /// block (each substep's midpoint and end; its start is the previous end) are
    /// computed first, lane by lane, which lets the CPU overlap their libm calls
    /// ([`SunPosition::at_many`]); then the substeps run in order. Inside the day's
    /// certified dark window ([`Day::dark`]) no optics are computed at all. Both give
    /// the bits of the plain path, substep by substep with its three stage optics
    /// (`plain = true`, which the tests compare against).
    fn run_block(&mut self, b: &[f64]) {
        let n = b.len() - 1;
        let dni_ext =
            (self.derived.source == SkySource::Input).then(|| external_dni(self.inputs.dni_in));
        if !self.plain {
            self.day_clock(b[0]);
            // DNI = 0 from the input, or the whole block in the dark window.
            if dni_ext == Some(0.0) || self.day.dark(b[0], b[n]) {
                for i in 0..n {
                    self.dark_substep(b[i], b[i + 1]);
                }
                self.end_optics = None;
                return;
            }
        }
        // stage = [start of the block, mid 0, end 0, mid 1, end 1, …]: substep i reads
        // its start, midpoint and end optics at stage[2i..2i + 3], in place.
        let mut times = [0.0; 2 * BLOCK];
        for i in 0..n {
            let (t0, t1) = (b[i], b[i + 1]);
            // The same midpoint as the plain path computes.
            times[2 * i] = t0 + 0.5 * (t1 - t0);
            times[2 * i + 1] = t1;
        }
        let mut stage = [Optics::ZERO; 2 * BLOCK + 1];
        stage[0] = match self.end_optics {
            Some(o) if o.t == b[0] => o,
            _ => self.optics(b[0]),
        };
        self.optics_many(&times[..2 * n], &mut stage[1..]);
        let d = &self.derived;
        let at_rest = !self.plain
            && match d.mount {
                MountType::Fixed => true,
                MountType::Tracker => {
                    let input = self.substep_input();
                    dynamics::stuck_at(&d.mech, self.state.beta, self.state.omega, &input)
                }
            };
        if at_rest {
            self.rest_block(b, &stage[..=2 * n], dni_ext);
        } else {
            for i in 0..n {
                self.substep_with(b[i], b[i + 1], Some(&stage[2 * i..2 * i + 3]));
            }
        }
        self.end_optics = Some(stage[2 * n]);
    }

    /// The substeps of a block in which the axis does not move: stuck at the block's
    /// start (and so, with held inputs, throughout: a stuck substep leaves β and ω), or
    /// the fixed mount. Only E_bio integrates, P_bio at the stage times and the one tilt
    /// β, so the stage values are computed first, lane by lane like the optics (their
    /// exponentials overlap), then the RK4 sums in order with
    /// [`dynamics::rk4_at_rest`], which is the plain path's stuck RK4 written out.
    fn rest_block(&mut self, b: &[f64], stage: &[Optics], dni_ext: Option<f64>) {
        let n = b.len() - 1;
        let d = &self.derived;
        let tracker = d.mount == MountType::Tracker;
        // The plain path's tilt after a stuck substep is β + 0, which is β up to the
        // sign of a zero, and that sign cannot change I_eff where there is a beam
        // (sin α > 0 there, so sin α cos β + cos α sin β = sin α for β = ±0).
        let beta = self.state.beta;
        let (mut i_eff, mut f) = ([0.0; 2 * BLOCK + 1], [0.0; 2 * BLOCK + 1]);
        // The block's start is the previous end: usually in the memo.
        let o = &stage[0];
        (i_eff[0], f[0]) = self.memo.eval(o, o.beam(dni_ext), beta, tracker, d.i_sat);
        for (i, o) in i_eff.iter_mut().zip(stage).skip(1) {
            *i = self.memo.irradiance(o, o.beam(dni_ext), beta, tracker);
        }
        for (f, &i) in f.iter_mut().zip(&i_eff).take(stage.len()).skip(1) {
            *f = bio_response(i, d.i_sat);
        }
        let p = f.map(|f| p_bio(self.inputs.bio_scale, d.p_max, d.area, f));
        let s = &mut self.state;
        let mut y: Augmented = Vector4::new(s.beta, s.omega, s.e_bio, s.e_drive);
        for i in 0..n {
            let hs = b[i + 1] - b[i];
            y = dynamics::rk4_at_rest(&y, hs, [p[2 * i], p[2 * i + 1], p[2 * i + 2]]);
            // §7: over-saturated when the condition holds at the substep's start.
            if i_eff[2 * i] > d.i_sat {
                s.t_over += hs;
            }
        }
        (s.beta, s.omega, s.e_bio, s.e_drive) =
            (y[dynamics::BETA], y[dynamics::OMEGA], y[E_BIO], y[E_DRIVE]);
        // The end stage, as the plain path leaves it, for the outputs and the next block.
        let o = &stage[2 * n];
        self.memo
            .remember((o.t, o.beam(dni_ext), beta), i_eff[2 * n], f[2 * n]);
    }

    /// The held inputs and limits of a substep of the tracker.
    fn substep_input(&self) -> SubstepInput {
        SubstepInput {
            u: self.inputs.u_cmd,
            tau_ext: self.inputs.tau_ext,
            beta_min: self.derived.beta_min,
            beta_max: self.derived.beta_max,
        }
    }

    /// A substep in the certified dark (no optics). Such a substep is a pure function
    /// of the state, the held inputs and its length; once one has mapped the state onto
    /// itself bit for bit (a stuck axis: ω = 0, β held, the energies gain +0), the next
    /// one of the same length would do the same, so it is skipped: a night at rest then
    /// costs nothing per substep.
    fn dark_substep(&mut self, t0: f64, t1: f64) {
        let hs = (t1 - t0).to_bits();
        let known = (self.dark_fixed_point.as_ref()).filter(|f| f.state.same_bits(&self.state));
        if known.is_some_and(|f| f.lengths.contains(&hs)) {
            return;
        }
        let same_state = known.is_some();
        let before = self.state.clone();
        self.substep_with(t0, t1, None);
        if !before.same_bits(&self.state) {
            self.dark_fixed_point = None;
        } else if let (true, Some(f)) = (same_state, self.dark_fixed_point.as_mut()) {
            // Another length of the grid (t1 − t0 varies in its last bits along it).
            f.lengths[f.next] = hs;
            f.next = (f.next + 1) % f.lengths.len();
        } else {
            self.dark_fixed_point = Some(DarkFixedPoint {
                state: before,
                lengths: [hs; 4],
                next: 1,
            });
        }
    }

    /// One substep from `t0` to `t1` (§6, §7), with the optics at its start, midpoint
    /// and end, or `None` where they are certainly dark (every stage then has
    /// I_eff = 0 and f_bio = 0, which is what the optics would give).
    fn substep_with(&mut self, t0: f64, t1: f64, optics: Option<&[Optics]>) {
        let hs = t1 - t0;
        let d = &self.derived;
        let inputs = &self.inputs;
        let memo = &mut self.memo;
        let dni_ext = (d.source == SkySource::Input).then(|| external_dni(inputs.dni_in));
        let tracker = d.mount == MountType::Tracker;

        let mut i_eff_start = 0.0;
        let p_bio_at = |stage: Stage, beta: f64| -> f64 {
            let (i, f) = match optics {
                Some(stages) => {
                    let o = &stages[stage as usize];
                    memo.eval(o, o.beam(dni_ext), beta, tracker, d.i_sat)
                }
                None => (0.0, 0.0),
            };
            if stage == Stage::Start {
                i_eff_start = i;
            }
            p_bio(inputs.bio_scale, d.p_max, d.area, f)
        };

        let y0: Augmented = Vector4::new(
            self.state.beta,
            self.state.omega,
            self.state.e_bio,
            self.state.e_drive,
        );
        let (y, moving) = if tracker {
            let input = SubstepInput {
                u: inputs.u_cmd,
                tau_ext: inputs.tau_ext,
                beta_min: d.beta_min,
                beta_max: d.beta_max,
            };
            let out = dynamics::substep(&d.mech, &y0, hs, &input, p_bio_at);
            (out.y, out.moving)
        } else {
            // Fixed mount: no dynamics, only the biological energy integrates.
            (dynamics::energies_only(&y0, hs, p_bio_at), false)
        };

        let i_sat = d.i_sat;
        let s = &mut self.state;
        s.beta = y[dynamics::BETA];
        s.omega = y[dynamics::OMEGA];
        s.e_bio = y[E_BIO];
        s.e_drive = y[E_DRIVE];
        // §7: a substep counts as over-saturated when the condition holds at its start.
        if i_eff_start > i_sat {
            s.t_over += hs;
        }
        if moving {
            s.t_moving += hs;
        }
    }

    /// Make `self.day` the day containing `t` (recomputed only when the day changes)
    /// and return the clock time of `t` in it.
    fn day_clock(&mut self, t: f64) -> f64 {
        // The common case, a time inside the cached day: no floor, no division.
        if t >= self.day.t_start && t < self.day.t_end {
            return t - self.day.t_start;
        }
        let site = &self.derived.site;
        let (n, clock) = day_and_clock(site.day_of_year, t);
        let sun = DayConstants::new(site, n);
        let theta_noon = noon_zenith(site.latitude, sun.delta);
        let t_start = (n - i64::from(site.day_of_year)) as f64 * DAY;
        let scale = dni_scale(self.params.sky_I_peak, self.params.sky_I_sc, theta_noon);
        // Clear sky with a zero scale (polar night with I_peak > 0): DNI = 0 all day.
        let no_dni = self.derived.source == SkySource::ClearSky && scale == 0.0;
        self.day = Day {
            sun,
            dni_scale: scale,
            t_start,
            t_end: t_start + DAY,
            dark: Dark::new(&sun, t_start, self.derived.d_over_p, no_dni),
        };
        clock
    }

    /// The sun and the β-independent optics at time `t`.
    fn optics(&mut self, t: f64) -> Optics {
        let clock = self.day_clock(t);
        let mut o = [Optics::ZERO];
        self.optics_in_day(&[t], &[clock], &mut o);
        o[0]
    }

    /// [`Plant::optics`] at the increasing times `t` (at most `2·BLOCK`) into `out`,
    /// computed together when all lie in one day; bit-identical to single calls.
    fn optics_many(&mut self, t: &[f64], out: &mut [Optics]) {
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
    fn optics_in_day(&self, t: &[f64], clock: &[f64], out: &mut [Optics]) {
        let n = t.len();
        let out = &mut out[..n];
        let day = &self.day;
        let d = &self.derived;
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
        // (night, or a sun below the canyon cut-off altitude) at every lane.
        if any_lit {
            let zenith: [f64; 2 * BLOCK] = std::array::from_fn(|i| sun[i].zenith);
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

    /// Fill the outputs for the current time from the state and the held inputs.
    fn update_outputs(&mut self) {
        let t = self.state.time;
        let o = match self.end_optics {
            Some(o) if o.t == t => o,
            _ => self.optics(t),
        };
        self.day_clock(t);
        let day = &self.day;
        let d = &self.derived;
        let inputs = &self.inputs;
        let s = &self.state;
        let tracker = d.mount == MountType::Tracker;

        let dni_ext = (d.source == SkySource::Input).then(|| external_dni(inputs.dni_in));
        let dni = match dni_ext {
            Some(x) => x,
            None if o.dni_clear.is_nan() => {
                clear_sky_dni(day.dni_scale, o.sun.zenith, o.sun.sin_alpha)
            }
            None => o.dni_clear,
        };
        let beam = o.beam(dni_ext);
        // After a stuck substep this is the memo of its end stage.
        let (i_eff, f) = self.memo.eval(&o, beam, s.beta, tracker, d.i_sat);
        let p_bio_now = p_bio(inputs.bio_scale, d.p_max, d.area, f);
        let p_drive = if tracker {
            let blocked = dynamics::drive_blocked(s.beta, inputs.u_cmd, d.beta_min, d.beta_max);
            let tau = if blocked {
                0.0
            } else {
                d.mech.drive_torque(inputs.u_cmd, s.omega)
            };
            d.mech.drive_power(tau, s.omega)
        } else {
            0.0
        };
        let e_standby = d.p_standby * (t - d.start_time);

        self.outputs = PlantOutputs {
            beta: s.beta,
            omega: s.omega,
            s_actuator: self.s_memo.get(s.beta, |b| d.linkage.s(b)),
            // The hard stop sets β exactly to the limit, so equality is the test.
            at_limit: tracker && (s.beta >= d.beta_max || s.beta <= d.beta_min),
            sun_zenith: o.sun.zenith,
            sun_azimuth: o.sun.azimuth(&day.sun),
            sun_altitude: o.sun.altitude,
            dni,
            xi: o.xi,
            I_av: beam + d.noise.at(t),
            I_eff: i_eff,
            f_bio: f,
            P_bio: p_bio_now,
            P_drive: p_drive,
            P_standby: d.p_standby,
            P_net: p_bio_now - p_drive - d.p_standby,
            E_bio: s.e_bio,
            E_drive: s.e_drive,
            E_standby: e_standby,
            E_net: s.e_bio - s.e_drive - e_standby,
            t_over: s.t_over,
            t_moving: s.t_moving,
            beta_min: d.beta_min,
            beta_max: d.beta_max,
        };
    }
}

/// Check a parameter set (see [`Plant::validate`]).
pub fn validate(p: &PlantParams) -> Vec<Problem> {
    let mut v = Vec::new();
    // Conditions are written so that NaN fails them.
    let mut check = |ok: bool, name: &'static str, value: f64, reason: String| {
        if !ok {
            v.push(Problem::new(name, value, reason));
        }
    };
    let finite = |x: f64| x.is_finite();

    check(
        p.site_latitude.abs() <= 90.0,
        "site.latitude",
        p.site_latitude,
        "must lie in [-90, 90] deg".into(),
    );
    check(
        p.site_longitude.abs() <= 180.0,
        "site.longitude",
        p.site_longitude,
        "must lie in [-180, 180] deg".into(),
    );
    check(
        p.site_utc_offset.abs() <= 14.0,
        "site.utc_offset",
        p.site_utc_offset,
        "must lie in [-14, 14] h".into(),
    );
    check(
        (1..=366).contains(&p.site_day_of_year),
        "site.day_of_year",
        f64::from(p.site_day_of_year),
        "must lie in 1..366".into(),
    );
    check(
        SkySource::from_i32(p.sky_source).is_some(),
        "sky.source",
        f64::from(p.sky_source),
        "must be 1 (clear_sky) or 2 (input)".into(),
    );
    check(
        finite(p.sky_I_peak),
        "sky.I_peak",
        p.sky_I_peak,
        "must be finite".into(),
    );
    check(
        p.sky_I_sc > 0.0 && finite(p.sky_I_sc),
        "sky.I_sc",
        p.sky_I_sc,
        "must be > 0 W/m2".into(),
    );

    check(
        p.array_D > 0.0 && finite(p.array_D),
        "array.D",
        p.array_D,
        "must be > 0 mm".into(),
    );
    check(
        p.array_P > p.array_D && finite(p.array_P),
        "array.P",
        p.array_P,
        format!("must exceed array.D = {} mm", p.array_D),
    );
    check(
        p.array_area > 0.0 && finite(p.array_area),
        "array.area",
        p.array_area,
        "must be > 0 m2".into(),
    );

    let l_ok = p.linkage_L > 0.0 && finite(p.linkage_L);
    check(l_ok, "linkage.L", p.linkage_L, "must be > 0 mm".into());
    let stroke_ok = p.linkage_stroke > 0.0 && p.linkage_stroke <= 2.0 * p.linkage_L;
    check(
        stroke_ok,
        "linkage.stroke",
        p.linkage_stroke,
        format!(
            "must lie in (0, 2 linkage.L] = (0, {}] mm",
            2.0 * p.linkage_L
        ),
    );
    check(
        finite(p.linkage_e)
            && (!(l_ok && stroke_ok) || p.linkage_stroke + p.linkage_e.abs() <= 2.0 * p.linkage_L),
        "linkage.e",
        p.linkage_e,
        format!(
            "linkage undefined: need linkage.stroke + |linkage.e| <= 2 linkage.L = {} mm",
            2.0 * p.linkage_L
        ),
    );
    let hw_ok = p.linkage_beta_hw > 0.0 && p.linkage_beta_hw <= 90.0;
    check(
        hw_ok,
        "linkage.beta_hw",
        p.linkage_beta_hw,
        "must lie in (0, 90] deg".into(),
    );
    let k = p.linkage();
    let (lo, hi) = (k.beta_min(), k.beta_max());
    check(
        finite(p.linkage_beta_offset) && (!(l_ok && stroke_ok && hw_ok) || lo < hi),
        "linkage.beta_offset",
        p.linkage_beta_offset,
        format!("the tilt range [{lo}, {hi}] deg is empty within +-linkage.beta_hw"),
    );

    check(
        MountType::from_i32(p.mount_type).is_some(),
        "mount.type",
        f64::from(p.mount_type),
        "must be 1 (tracker) or 2 (fixed)".into(),
    );
    check(
        (0.0..=90.0).contains(&p.mount_fixed_tilt),
        "mount.fixed_tilt",
        p.mount_fixed_tilt,
        "must lie in [0, 90] deg".into(),
    );
    check(
        (0.0..=360.0).contains(&p.mount_fixed_azimuth),
        "mount.fixed_azimuth",
        p.mount_fixed_azimuth,
        "must lie in [0, 360] deg".into(),
    );

    check(
        p.bio_I_sat > 0.0 && finite(p.bio_I_sat),
        "bio.I_sat",
        p.bio_I_sat,
        "must be > 0 W/m2".into(),
    );
    check(
        p.bio_P_max >= 0.0 && finite(p.bio_P_max),
        "bio.P_max",
        p.bio_P_max,
        "must be >= 0 W/m2".into(),
    );

    check(
        p.mech_J > 0.0 && finite(p.mech_J),
        "mech.J",
        p.mech_J,
        "must be > 0 kg.m2".into(),
    );
    check(
        p.mech_K_v > 0.0 && finite(p.mech_K_v),
        "mech.K_v",
        p.mech_K_v,
        "must be > 0 N.m.s/deg".into(),
    );
    check(
        p.mech_tau_c >= 0.0 && finite(p.mech_tau_c),
        "mech.tau_c",
        p.mech_tau_c,
        "must be >= 0 N.m".into(),
    );
    check(
        p.mech_tau_s >= p.mech_tau_c && finite(p.mech_tau_s),
        "mech.tau_s",
        p.mech_tau_s,
        format!("must be >= mech.tau_c = {} N.m", p.mech_tau_c),
    );
    check(
        p.mech_omega_s > 0.0 && finite(p.mech_omega_s),
        "mech.omega_s",
        p.mech_omega_s,
        "must be > 0 deg/s".into(),
    );
    check(
        p.mech_b >= 0.0 && finite(p.mech_b),
        "mech.b",
        p.mech_b,
        "must be >= 0 N.m.s/deg".into(),
    );
    check(
        p.mech_eta_drive > 0.0 && p.mech_eta_drive <= 1.0,
        "mech.eta_drive",
        p.mech_eta_drive,
        "must lie in (0, 1]".into(),
    );
    check(
        p.mech_P_standby >= 0.0 && finite(p.mech_P_standby),
        "mech.P_standby",
        p.mech_P_standby,
        "must be >= 0 W".into(),
    );
    let h_ok = p.mech_h > 0.0 && finite(p.mech_h);
    check(h_ok, "mech.h", p.mech_h, "must be > 0 s".into());
    check(
        !h_ok || p.mech_h >= 1e-6,
        "mech.h",
        p.mech_h,
        "must be >= 1e-6 s: finer substeps are not resolved on a day-long time axis".into(),
    );
    if h_ok && p.mech_J > 0.0 && p.mech_K_v > 0.0 && p.mech_b >= 0.0 {
        // Classical RK4 is stable for h·λ ≤ 2.78 on the real axis; the servo and the
        // viscous term give λ = (K_v + b)·(180/π)/J. Beyond it the tilt oscillates.
        let h_max = 2.78 * p.mech_J / ((p.mech_K_v + p.mech_b) * 180.0 / std::f64::consts::PI);
        check(
            p.mech_h <= h_max,
            "mech.h",
            p.mech_h,
            format!(
                "RK4 is unstable for the servo beyond h = 2.78 J / ((K_v + b) 180/pi) = {h_max:.4} s"
            ),
        );
    }
    check(
        finite(p.mech_beta_start),
        "mech.beta_start",
        p.mech_beta_start,
        "must be finite".into(),
    );
    if p.mount() == MountType::Tracker && !p.mech_start_aligned && lo < hi {
        check(
            p.mech_beta_start >= lo && p.mech_beta_start <= hi,
            "mech.beta_start",
            p.mech_beta_start,
            format!(
                "must lie within the linkage limits [{lo}, {hi}] deg when mech.start_aligned = false"
            ),
        );
    }

    check(
        p.sensor_noise_sigma >= 0.0 && finite(p.sensor_noise_sigma),
        "sensor.noise_sigma",
        p.sensor_noise_sigma,
        "must be >= 0 W/m2".into(),
    );
    check(
        p.sensor_noise_period > 0.0 && finite(p.sensor_noise_period),
        "sensor.noise_period",
        p.sensor_noise_period,
        "must be > 0 s".into(),
    );
    check(
        finite(p.sensor_noise_start),
        "sensor.noise_start",
        p.sensor_noise_start,
        "must be finite".into(),
    );
    check(
        p.sensor_noise_stop >= p.sensor_noise_start && finite(p.sensor_noise_stop),
        "sensor.noise_stop",
        p.sensor_noise_stop,
        format!("must be >= sensor.noise_start = {} s", p.sensor_noise_start),
    );
    v
}

#[cfg(test)]
mod tests;
