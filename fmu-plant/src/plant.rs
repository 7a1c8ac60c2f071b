//! The BpvPlant model: parameters, inputs, state and outputs, composed from the physics
//! modules. No FMI types here except [`fmu_export::Problem`] for validation.
//!
//! One job per file:
//! - [`params`]: typed views of the declared parameters and the constants derived from
//!   them once per initialisation;
//! - [`validate`]: the rules that relate several parameters;
//! - `step`: time slicing into RK4 substeps aligned to `startTime + k·h` (MODEL.md §6),
//!   and the substep itself;
//! - `optics`: the light at given times and what is kept between substeps because it is
//!   expensive and a pure function of its key (the day's sun constants and dark window,
//!   the optics of stage times, the last I_eff evaluation, the last actuator
//!   displacement), each with the inputs its key covers.
//!
//! The fast paths (blocks of substeps whose optics are computed together, the rest
//! block, the dark window) change no bit of the result: the tests step a copy along the
//! plain path (`Plant::do_step_plain`, one substep at a time with its own stage
//! optics) and compare both bit for bit over days and nights.

use fmu_export::Problem;
use serde::{Deserialize, Serialize};

use crate::physics::clamp;
use crate::physics::dynamics;
use crate::physics::irradiance::{clear_sky_dni, external_dni};

mod optics;
pub mod params;
mod step;
pub mod validate;
pub mod variables;

pub use variables::{
    ArrayParams, BioParams, LinkageParams, MechParams, MountParams, PlantInputs, PlantOutputs,
    PlantParams, SensorParams, SiteParams, SkyParams,
};

use optics::{DarkFixedPoint, Day, LastS, Light, Optics, StageMemo};
use params::Derived;
pub use params::{MountType, SkySource, StandbyMode};
use step::State;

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
    /// The outputs of the current time, read by the variable table.
    pub(crate) outputs: PlantOutputs,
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
}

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
                t_over_band: 0.0,
                h_over: 0.0,
                e_standby: 0.0,
                t_awake: 0.0,
                last_active: Self::DEFAULT_START,
            },
            outputs: PlantOutputs::default(),
            day: Day::default(),
            end_optics: None,
            memo: StageMemo::default(),
            dark_fixed_point: None,
            s_memo: LastS::default(),
        };
        plant.initialize(Self::DEFAULT_START);
        plant
    }

    /// Forget every cache, as a restored state does (they are rebuilt on demand).
    #[cfg(test)]
    pub(crate) fn clear_caches(&mut self) {
        self.day = Day::default();
        self.end_optics = None;
        self.memo = StageMemo::default();
        self.dark_fixed_point = None;
        self.s_memo = LastS::default();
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
        let mut problems = fmu_export::declared_problems(self);
        problems.extend(validate::relations(&self.params));
        problems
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
            MountType::Fixed => self.params.mount.fixed_tilt,
            MountType::Tracker => {
                let target = if self.params.mech.start_aligned {
                    // Aligned: tilt = zenith, so the sun is normal to the array.
                    self.optics(start_time).sun.zenith()
                } else {
                    self.params.mech.beta_start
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
            t_over_band: 0.0,
            h_over: 0.0,
            e_standby: 0.0,
            t_awake: 0.0,
            last_active: start_time,
        };
        self.update_outputs();
        // Only here: during initialisation the parameter set may still be one that
        // validation will reject, and a master may read outputs then. After a step a
        // non-finite value is not hidden but reported (fmi2Discard) by the export layer.
        self.outputs.sanitize();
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
                clear_sky_dni(day.dni_scale, o.sun.zenith(), o.sun.sin_alpha)
            }
            None => o.dni_clear,
        };
        let light = Light {
            beam: o.beam(dni_ext),
            diffuse: d.diffuse_factor * inputs.dhi_in,
        };
        // The reference sensor faces the sun: I_dif(θ_z), cos θ_z = sin α (§3).
        let i_dif_av = light.diffuse_on(o.sun.sin_alpha);
        // After a stuck substep this is the memo of its end stage.
        let (i_eff, f) = self.memo.eval(&o, light, s.beta, d);
        let p_bio_now = d.bio.power(inputs.bio_scale, f);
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
        let run = t - d.start_time;
        let (p_standby, e_standby, t_awake) = match d.standby_mode {
            StandbyMode::WholeRun => (
                d.p_standby,
                d.p_standby * run,
                if tracker { run } else { 0.0 },
            ),
            StandbyMode::SunUp => (
                if day.sun_up(t) { d.p_standby } else { 0.0 },
                s.e_standby,
                s.t_awake,
            ),
            StandbyMode::SleepWhenIdle => {
                // Awake over the next substep if it would count as such (step.rs).
                let active = tracker && (inputs.u_cmd != 0.0 || s.omega != 0.0);
                let awake = tracker && (active || t - s.last_active < d.sleep_delay);
                (
                    if awake { d.p_standby } else { d.p_sleep },
                    d.p_standby * s.t_awake + d.p_sleep * (run - s.t_awake),
                    s.t_awake,
                )
            }
        };

        // One inverse sine for both (SunPosition::zenith is 90° − altitude).
        let altitude = o.sun.altitude();
        self.outputs = PlantOutputs {
            beta: s.beta,
            omega: s.omega,
            s_actuator: self.s_memo.get(s.beta, |b| d.linkage.s(b)),
            // The hard stop sets β exactly to the limit, so equality is the test.
            at_limit: tracker && (s.beta >= d.beta_max || s.beta <= d.beta_min),
            sun_zenith: 90.0 - altitude,
            sun_azimuth: o.sun.azimuth(&day.sun),
            sun_altitude: altitude,
            dni,
            xi: o.xi,
            i_av: light.beam + i_dif_av + d.noise.at(t),
            i_dif_av,
            i_eff,
            f_bio: f,
            p_bio: p_bio_now,
            p_drive,
            p_standby,
            p_net: p_bio_now - p_drive - p_standby,
            e_bio: s.e_bio,
            e_drive: s.e_drive,
            e_standby,
            e_net: s.e_bio - s.e_drive - e_standby,
            t_over: s.t_over,
            t_moving: s.t_moving,
            t_over_band: s.t_over_band,
            h_over: s.h_over,
            t_awake,
            beta_min: d.beta_min,
            beta_max: d.beta_max,
        };
    }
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
            &mut self.i_av,
            &mut self.i_dif_av,
            &mut self.i_eff,
            &mut self.f_bio,
            &mut self.p_bio,
            &mut self.p_drive,
            &mut self.p_standby,
            &mut self.p_net,
            &mut self.e_bio,
            &mut self.e_drive,
            &mut self.e_standby,
            &mut self.e_net,
            &mut self.t_over,
            &mut self.t_moving,
            &mut self.t_over_band,
            &mut self.h_over,
            &mut self.t_awake,
            &mut self.beta_min,
            &mut self.beta_max,
        ] {
            if !x.is_finite() {
                *x = 0.0;
            }
        }
    }
}

#[cfg(test)]
mod tests;
