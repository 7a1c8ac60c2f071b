//! The BpvThermal model: parameters, inputs, state and outputs around the heat
//! balance of [`crate::physics`]. No FMI types except [`fmu_export::Problem`]; the
//! variables themselves are declared in [`variables`], which the FMI face serves.
//!
//! One communication step is cut into RK4 substeps aligned to `startTime + k·h`, as
//! the plant does ([`fmu_export::substeps`]): a step that ends off the grid ends with one shorter substep and the
//! next step completes it, so steps that are multiples of h give bit-identical
//! trajectories however the master slices time.

use fmu_export::Problem;
use fmu_export::substeps::SubstepGrid;
use serde::{Deserialize, Serialize};

use crate::physics::{Cooling, Drive, HeatBalance, RK4_STABLE, SIGMA, f_t, surface_area};

pub mod variables;

pub use variables::{ThermalInputs, ThermalParams};

/// Physical range of the input `I_eff`, W/m² (the plant's I_eff is at most a few
/// hundred; ten suns leaves room for any concentrator).
pub const I_EFF_RANGE: (f64, f64) = (0.0, 1.0e4);
/// Physical range of the input `t_amb`, °C (the records are −89 °C and 57 °C).
pub const T_AMB_RANGE: (f64, f64) = (-100.0, 100.0);
/// Physical range of the input `wind_speed`, m/s (above any sustained wind recorded).
pub const WIND_RANGE: (f64, f64) = (0.0, 100.0);
/// Range of every temperature parameter, °C: a liquid culture, with margin.
pub const T_PARAM_RANGE: (f64, f64) = (-100.0, 150.0);
/// Range of the substep `h`, s: the lower bound bounds a step's work (at most
/// 1000 substeps per simulated second), the upper is a day.
pub const H_RANGE: (f64, f64) = (1e-3, 86_400.0);
/// Culture temperature at which validation bounds the RK4 substep's radiative
/// stiffness, K (100 °C: beyond it the culture boils and the model does not apply;
/// a hotter state is checked at run time, see [`Thermal::do_step`]).
pub const T_STIFF_REF: f64 = 373.15;
/// The highest culture temperature the model applies to, degC (MODEL.md section 12:
/// a liquid culture); a step that would go beyond it is refused with fmi2Discard.
pub const T_BOIL: f64 = 100.0;

impl ThermalParams {
    /// Outer tube surface A_s, m².
    pub fn surface(&self) -> f64 {
        surface_area(self.tubes, self.d, self.l_tube)
    }

    /// The heat-balance constants.
    pub fn heat_balance(&self) -> HeatBalance {
        let a_s = self.surface();
        HeatBalance {
            c: self.c,
            alpha_area: self.absorptance * self.area,
            a_s,
            rad: self.emissivity * SIGMA * self.f_sky * a_s,
            cooling: self.cool_enabled.then_some(Cooling {
                t_set: self.cool_t_set,
                k: self.cool_k,
                q_max: self.cool_q_max,
                cop: self.cool_cop,
            }),
        }
    }

    /// The longest substep for which RK4 is stable at every admissible input and
    /// culture temperatures up to [`T_STIFF_REF`]: `2.78 / λ` with λ =
    /// [`HeatBalance::stiffness`] at the highest wind speed ([`WIND_RANGE`]), s.
    pub fn h_stable(&self) -> f64 {
        let hb = self.heat_balance();
        let d = hb.drive(0.0, 0.0, WIND_RANGE.1);
        RK4_STABLE / hb.stiffness(T_STIFF_REF - crate::physics::KELVIN, &d)
    }
}

impl ThermalInputs {
    /// Every input outside its physical range ([`I_EFF_RANGE`], [`T_AMB_RANGE`],
    /// [`WIND_RANGE`]; NaN is outside), naming the variable and value.
    pub fn check(&self) -> Vec<Problem> {
        let mut v = Vec::new();
        for (name, x, (lo, hi), unit) in [
            ("I_eff", self.i_eff, I_EFF_RANGE, "W/m2"),
            ("t_amb", self.t_amb, T_AMB_RANGE, "degC"),
            ("wind_speed", self.wind_speed, WIND_RANGE, "m/s"),
        ] {
            if !(lo..=hi).contains(&x) {
                v.push(Problem::new(
                    name,
                    x,
                    format!("must lie in [{lo}, {hi}] {unit}"),
                ));
            }
        }
        v
    }
}

/// Every output of INTERFACE.md's BpvThermal table.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ThermalOutputs {
    /// Culture temperature T, °C.
    pub temp: f64,
    /// Temperature factor f_T(T) → plant `bio_scale`.
    pub f_t: f64,
    /// Absorbed sunlight, W.
    pub q_sun: f64,
    /// Convection to the air, W.
    pub q_conv: f64,
    /// Long-wave exchange with the sky, W.
    pub q_rad: f64,
    /// Heat removed by cooling, W.
    pub q_cool: f64,
    /// Cooling electricity, W.
    pub p_cool: f64,
    /// Cooling electricity since startTime, J.
    pub e_cool: f64,
    /// Highest T so far (at substep boundaries), °C.
    pub t_peak: f64,
    /// Time with T ≥ T_max (at substep starts), s.
    pub t_above_t_max: f64,
}

/// The integrated state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct State {
    time: f64,
    temp: f64,
    e_cool: f64,
    t_peak: f64,
    t_above: f64,
}

/// Why a step stopped early. The state is that of `last_successful_time`.
#[derive(Clone, Debug, PartialEq)]
pub enum StepFailure {
    /// An input outside its range; nothing was integrated.
    Input(Vec<Problem>),
    /// RK4 would be unstable with this h at the state reached (or the state turned
    /// non-finite); the master may retry with other inputs or stop.
    Numerical {
        /// What happened, with the values.
        message: String,
        /// The time up to which the step succeeded, s.
        last_successful_time: f64,
    },
}

impl std::fmt::Display for StepFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Input(p) => {
                let all: Vec<String> = p.iter().map(Problem::to_string).collect();
                write!(f, "{}", all.join("; "))
            }
            Self::Numerical { message, .. } => f.write_str(message),
        }
    }
}

/// The BpvThermal model.
///
/// Use: set `params` and `inputs`; [`Thermal::validate`]; [`Thermal::initialize`] at
/// the start time (reads `inputs.t_amb` when `start_at_ambient`); then, per
/// communication step, set `inputs` and call [`Thermal::do_step`]; read
/// [`Thermal::outputs`] at any time.
///
/// The heat-balance constants derived from the parameters are not part of the
/// serialized form: a deserialized state derives them again, so a crafted one cannot
/// carry others (a negative heat capacity, say).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "ThermalData")]
pub struct Thermal {
    /// Parameters (fixed after initialisation).
    pub params: ThermalParams,
    /// Inputs, held over each communication step.
    pub inputs: ThermalInputs,
    #[serde(skip_serializing)]
    hb: HeatBalance,
    start_time: f64,
    state: State,
}

/// [`Thermal`] as serialized: everything but the derived heat balance.
#[derive(Deserialize)]
struct ThermalData {
    params: ThermalParams,
    inputs: ThermalInputs,
    start_time: f64,
    state: State,
}

impl From<ThermalData> for Thermal {
    fn from(d: ThermalData) -> Self {
        Self {
            hb: d.params.heat_balance(),
            params: d.params,
            inputs: d.inputs,
            start_time: d.start_time,
            state: d.state,
        }
    }
}

impl Default for Thermal {
    /// The INTERFACE defaults, initialised at the default experiment's start (08:00).
    fn default() -> Self {
        Self::new(ThermalParams::default())
    }
}

impl Thermal {
    /// Start time of the DefaultExperiment (08:00), used by [`Thermal::new`].
    pub const DEFAULT_START: f64 = 28_800.0;

    /// A model with `params`, default inputs, initialised at [`Thermal::DEFAULT_START`].
    pub fn new(params: ThermalParams) -> Self {
        let hb = params.heat_balance();
        let mut m = Self {
            params,
            inputs: ThermalInputs::default(),
            hb,
            start_time: Self::DEFAULT_START,
            state: State {
                time: Self::DEFAULT_START,
                temp: 0.0,
                e_cool: 0.0,
                t_peak: 0.0,
                t_above: 0.0,
            },
        };
        m.initialize(Self::DEFAULT_START);
        m
    }

    /// Check the parameters and inputs: every problem, each naming the variable and
    /// value. Each variable's own range and finiteness come from its declaration
    /// ([`fmu_export::declared_problems`]); [`relations`] adds what no single
    /// declaration can say.
    pub fn validate(&self) -> Vec<Problem> {
        let mut v = fmu_export::declared_problems(self);
        let each_ok = v.is_empty();
        v.extend(relations(&self.params, each_ok));
        v
    }

    /// The initial state at `start_time`: T = `t_amb` (input) when
    /// `start_at_ambient`, else `T_start`; E_cool = 0, T_peak = T, t_above_T_max = 0.
    /// Idempotent; never panics, whatever the parameters.
    pub fn initialize(&mut self, start_time: f64) {
        self.hb = self.params.heat_balance();
        self.start_time = start_time;
        let t0 = if self.params.start_at_ambient {
            self.inputs.t_amb
        } else {
            self.params.t_start
        };
        self.state = State {
            time: start_time,
            temp: t0,
            e_cool: 0.0,
            t_peak: t0,
            t_above: 0.0,
        };
    }

    /// Problems of a deserialized state beyond its parameters (whose heat balance is
    /// derived again on deserialization): the state finite and within what a run can
    /// reach.
    pub fn validate_state(&self) -> Vec<Problem> {
        let mut v = Vec::new();
        let s = &self.state;
        // t_above_T_max sums substep lengths: round-off may take it past the elapsed time.
        let elapsed = (s.time - self.start_time).max(0.0);
        let (lo, _) = T_PARAM_RANGE;
        for (name, x, ok) in [
            (
                "T",
                s.temp,
                (lo..=T_BOIL.max(self.params.t_start)).contains(&s.temp),
            ),
            (
                "T_peak",
                s.t_peak,
                s.t_peak >= s.temp && s.t_peak <= T_BOIL.max(self.params.t_start),
            ),
            ("E_cool", s.e_cool, s.e_cool >= 0.0 && s.e_cool.is_finite()),
            (
                "t_above_T_max",
                s.t_above,
                s.t_above >= 0.0 && s.t_above <= elapsed * (1.0 + 1e-9) + 1e-9,
            ),
            (
                "time",
                s.time,
                s.time.is_finite() && s.time >= self.start_time,
            ),
            ("start time", self.start_time, self.start_time.is_finite()),
        ] {
            if !ok {
                v.push(Problem::new(name, x, "is not a value a run can reach"));
            }
        }
        v
    }

    /// The heat-balance constants in use (derived from the parameters).
    pub fn heat_balance(&self) -> &HeatBalance {
        &self.hb
    }

    /// The current time, s.
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// The start time given to [`Thermal::initialize`], s.
    pub fn start_time(&self) -> f64 {
        self.start_time
    }

    /// The outputs at the current time: the state's T, E_cool, T_peak and
    /// t_above_T_max, and f_T and the heat flows at that T with the current inputs (so
    /// Q_sun, Q_conv and Q_rad follow an input set after the last step; Q_cool,
    /// P_cool and f_T depend on T alone).
    pub fn outputs(&self) -> ThermalOutputs {
        let s = &self.state;
        let p = &self.params;
        let d = self.drive();
        let f = self.hb.flows(s.temp, &d);
        ThermalOutputs {
            temp: s.temp,
            f_t: f_t(s.temp, p.t_min, p.t_opt, p.t_max),
            q_sun: f.q_sun,
            q_conv: f.q_conv,
            q_rad: f.q_rad,
            q_cool: f.q_cool,
            p_cool: f.p_cool,
            e_cool: s.e_cool,
            t_peak: s.t_peak,
            t_above_t_max: s.t_above,
        }
    }

    fn drive(&self) -> Drive {
        let i = &self.inputs;
        self.hb.drive(i.i_eff, i.t_amb, i.wind_speed)
    }

    /// Advance from `t` to `t + dt` with the inputs held.
    ///
    /// Substeps end on the grid `startTime + k·h` (computed from k, never
    /// accumulated) and at `t + dt`. Each substep checks, at its start, that h·λ ≤ 2.78
    /// for the stiffness λ at the current T (validation guarantees it up to
    /// [`T_STIFF_REF`]); t_above_T_max gains the substep's length when T ≥ T_max at its
    /// start, T_peak is the highest T at substep ends. Inputs outside their ranges
    /// are refused before anything moves.
    pub fn do_step(&mut self, t: f64, dt: f64) -> Result<(), StepFailure> {
        let problems = self.inputs.check();
        if !problems.is_empty() {
            return Err(StepFailure::Input(problems));
        }
        if !(dt > 0.0 && t.is_finite() && dt.is_finite()) {
            return Ok(());
        }
        let (start, h) = (self.start_time, self.params.h);
        let d = self.drive();
        if !(H_RANGE.0..=H_RANGE.1).contains(&h) {
            // Only with a parameter set validation rejects: one substep, so that the
            // work stays bounded whatever h is.
            self.substep(t, t + dt, &d)?;
            self.state.time = t + dt;
            return Ok(());
        }
        let mut substeps = SubstepGrid::new(start, h).substeps(t, dt);
        let mut cur = substeps.current();
        for t1 in substeps.by_ref() {
            self.substep(cur, t1, &d)?;
            cur = t1;
            self.state.time = cur;
        }
        self.state.time = substeps.current();
        Ok(())
    }

    /// One RK4 substep from `t0` to `t1`; on failure the state is left at `t0`.
    fn substep(&mut self, t0: f64, t1: f64, d: &Drive) -> Result<(), StepFailure> {
        let hs = t1 - t0;
        let s = &mut self.state;
        let lambda = self.hb.stiffness(s.temp, d);
        let fail = |message: String| StepFailure::Numerical {
            message,
            last_successful_time: t0,
        };
        // NaN (a non-finite state) fails this too.
        let stable = hs * lambda <= RK4_STABLE;
        if !stable {
            return Err(fail(format!(
                "h = {hs} s is too long for RK4 at T = {} degC with wind_speed = {} m/s \
                 (stiffness {lambda:e} 1/s: h must be <= {} s); reduce h",
                s.temp,
                self.inputs.wind_speed,
                RK4_STABLE / lambda
            )));
        }
        let (t_new, e_new) = self.hb.rk4(s.temp, s.e_cool, hs, d);
        if !(t_new.is_finite() && e_new.is_finite()) {
            return Err(fail(format!(
                "the heat balance gave T = {t_new}, E_cool = {e_new} from T = {} degC",
                s.temp
            )));
        }
        if t_new > T_BOIL {
            return Err(fail(format!(
                "the culture would reach T = {t_new:.1} degC from T = {:.1} degC with I_eff = \
                 {} W/m2, t_amb = {} degC, wind_speed = {} m/s: beyond {T_BOIL} degC it boils \
                 and the heat balance (MODEL.md section 12) does not apply; check area, \
                 absorptance and the tube surface (tubes, D, L_tube)",
                s.temp, self.inputs.i_eff, self.inputs.t_amb, self.inputs.wind_speed
            )));
        }
        if s.temp >= self.params.t_max {
            s.t_above += hs;
        }
        s.temp = t_new;
        s.e_cool = e_new;
        s.t_peak = s.t_peak.max(t_new);
        Ok(())
    }
}

/// Check a parameter set (with default inputs): [`Thermal::validate`].
pub fn validate(p: &ThermalParams) -> Vec<Problem> {
    Thermal::new(p.clone()).validate()
}

/// The problems of `p` that involve more than one parameter, each naming the variable
/// and value to change: the cardinal temperatures' order and the RK4 stability bound
/// on h. Conditions are written so that NaN fails them. The bound on h reads most of
/// the set, so it is checked only when `each_ok` says every variable passed its own
/// declaration.
pub fn relations(p: &ThermalParams, each_ok: bool) -> Vec<Problem> {
    let mut v = Vec::new();
    if p.t_min.is_finite() && p.t_opt.is_finite() && p.t_max.is_finite() {
        check(
            &mut v,
            p.t_min < p.t_opt,
            "T_opt",
            p.t_opt,
            format!("must exceed T_min = {} degC", p.t_min),
        );
        check(
            &mut v,
            p.t_opt < p.t_max,
            "T_opt",
            p.t_opt,
            format!("must be below T_max = {} degC", p.t_max),
        );
        let mid = 0.5 * (p.t_min + p.t_max);
        check(
            &mut v,
            !(p.t_min < p.t_opt && p.t_opt < p.t_max) || p.t_opt >= mid,
            "T_opt",
            p.t_opt,
            format!(
                "must be >= (T_min + T_max)/2 = {mid} degC: below it the cardinal temperature \
                 model's denominator vanishes between T_min and T_opt (f_T has a pole)"
            ),
        );
    }
    if each_ok {
        let h_max = p.h_stable();
        check(
            &mut v,
            p.h <= h_max,
            "h",
            p.h,
            format!(
                "RK4 is unstable beyond h = 2.78 C / ((5.7 + 3.8 wind_max) A_s + 4 eps sigma \
                 f_sky a_s t_ref^3 + cool.K) = {h_max:.4} s (wind_max = {} m/s, t_ref = {} K)",
                WIND_RANGE.1, T_STIFF_REF
            ),
        );
    }
    v
}

/// Record a problem unless `ok`.
fn check(v: &mut Vec<Problem>, ok: bool, name: &'static str, value: f64, reason: String) {
    if !ok {
        v.push(Problem::new(name, value, reason));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn states_no_run_can_reach_are_named() {
        let good = Thermal::new(ThermalParams::default());
        assert!(good.validate_state().is_empty());
        for (name, edit) in [
            (
                "T",
                (|m: &mut Thermal| m.state.temp = f64::NAN) as fn(&mut Thermal),
            ),
            ("T", |m| m.state.temp = 3.6e12),
            ("T_peak", |m| m.state.t_peak = m.state.temp - 1.0),
            ("E_cool", |m| m.state.e_cool = -1e308),
            ("t_above_T_max", |m| m.state.t_above = 1e9),
            ("time", |m| m.state.time = f64::INFINITY),
        ] {
            let mut m = good.clone();
            edit(&mut m);
            let names: Vec<_> = m.validate_state().iter().map(|p| p.variable).collect();
            assert!(names.contains(&name), "{name}: {names:?}");
        }
    }
}
