//! The dual-mode tilt controller of MODEL.md section 8 (paper section 2.3, Fig. 5), as
//! plain Rust: no FMI types. Angles in degrees, irradiance in W/m², time in seconds.
//!
//! One [`Controller::sample`] is steps 1–7 of section 8, in order; [`Controller::do_step`]
//! decides which samples fall in a communication step.

use serde::{Deserialize, Serialize};

use fmu_export::Problem;

pub mod variables;

pub use variables::{ControllerInputs, ControllerParams};

/// Samples within this fraction of `Ts` of a step boundary count as lying on it, so a
/// master whose clock has drifted by round-off neither skips nor doubles a sample.
/// 1e-6 s at Ts = 1 s: far above f64 round-off at t ≈ 1e5 s (≈ 1e-11 s per operation),
/// far below any meaningful step.
pub const SAMPLE_TOLERANCE: f64 = 1e-6;

fmu_export::declare_choices! {
    /// Which control law runs (the `strategy` parameter).
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
    pub enum Strategy {
        /// Dual mode: track the sun below I_sat, defocus above it (paper 2.3).
        DualMode = 1 => "dual_mode", "track the sun below I_sat, defocus above it (paper 2.3)";
        /// Continuous sun tracking, never defocus (Baseline B).
        Tracking = 2 => "tracking", "continuous sun tracking (Baseline B)";
        /// Diffuse-optimal dual mode (MODEL.md §8.2): the same filter, hysteresis and PID,
        /// with the targets of the closed-form optimum of beam plus isotropic diffuse light.
        DiffuseOptimal = 3 => "diffuse_optimal",
            "dual mode on the closed-form optimum of beam plus diffuse light: face beta_opt \
             (flat under overcast), defocus to I_sat toward the horizontal (MODEL.md 8.2)";
    }
}

impl Strategy {
    /// The FMI enumeration value.
    pub fn value(self) -> i32 {
        self as i32
    }
}

/// The controller's operating mode (the `mode` output).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// Mode I: face the sun (β_ref = θ_z).
    Tracking = 1,
    /// Mode II: tilt away so the incidence is θ* = acos(I_sat / I_f).
    Defocusing = 2,
}

impl Mode {
    /// The FMI output value (1 or 2).
    pub fn value(self) -> i32 {
        self as i32
    }
}

impl ControllerParams {
    /// The control law; an invalid value reads as dual mode (validation reports it).
    pub fn strategy(&self) -> Strategy {
        Strategy::try_from(self.strategy).unwrap_or(Strategy::DualMode)
    }
}

/// Everything that evolves from sample to sample, plus the held outputs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerState {
    /// Start of the sample grid: sample k is at `start_time + k·Ts`.
    pub start_time: f64,
    /// Index of the next sample to take. An integer, so sample instants never
    /// accumulate floating-point error.
    pub next_k: u64,
    /// Filtered irradiance I_f, W/m² (the `I_filt` output).
    pub i_f: f64,
    /// Filtered diffuse share I_df, W/m² (strategy 3).
    pub i_df: f64,
    /// The most light any tilt gives, W/m², at the last sample (strategy 3; else I_f).
    pub i_max: f64,
    /// The tilt that gives it, deg, at the last sample (strategy 3; else θ_z).
    pub beta_opt: f64,
    /// False until the first sample has initialised I_f (and β_prev).
    pub filter_initialised: bool,
    /// Current mode.
    pub mode: Mode,
    /// Mode switches so far.
    pub switches: u32,
    /// Index of the sample at which the mode last switched (for the event log).
    pub last_switch_k: Option<u64>,
    /// Σ e·Ts, deg·s.
    pub integral: f64,
    /// β at the previous sample, deg (derivative on measurement).
    pub beta_prev: f64,
    /// Held command u, deg/s (the `u_cmd` output).
    pub u: f64,
    /// Target tilt at the last sample, deg.
    pub beta_ref: f64,
    /// β_ref − β at the last sample, deg.
    pub error: f64,
}

impl Default for ControllerState {
    /// The state before the first sample: every output 0 except `mode` = 1.
    fn default() -> Self {
        Self {
            start_time: 0.0,
            next_k: 0,
            i_f: 0.0,
            i_df: 0.0,
            i_max: 0.0,
            beta_opt: 0.0,
            filter_initialised: false,
            mode: Mode::Tracking,
            switches: 0,
            last_switch_k: None,
            integral: 0.0,
            beta_prev: 0.0,
            u: 0.0,
            beta_ref: 0.0,
            error: 0.0,
        }
    }
}

/// Why [`Controller::do_step`] cannot run.
#[derive(Clone, Debug, PartialEq)]
pub enum StepProblem {
    /// `Ts` is not a positive finite number, so there is no sample grid.
    InvalidSamplePeriod(f64),
    /// The step does not end at a finite time (it would never finish sampling).
    InvalidStep {
        /// Start of the step.
        t: f64,
        /// Its length.
        h: f64,
    },
}

impl std::fmt::Display for StepProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::InvalidSamplePeriod(ts) => write!(f, "Ts = {ts}: no sample grid (must be > 0)"),
            Self::InvalidStep { t, h } => write!(f, "step from {t} by {h} does not end"),
        }
    }
}

/// The sampled dual-mode controller: parameters, inputs and state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    /// Parameters.
    pub params: ControllerParams,
    /// Inputs as last set.
    pub inputs: ControllerInputs,
    /// Sample-to-sample state and held outputs.
    pub state: ControllerState,
    /// Filter coefficient a = exp(−Ts/τ_f), computed once by [`Controller::initialize`]
    /// (Ts and τ_f are fixed) so a sample costs no `exp`.
    filter_a: f64,
}

impl Default for Controller {
    fn default() -> Self {
        let mut c = Self {
            params: ControllerParams::default(),
            inputs: ControllerInputs::default(),
            state: ControllerState::default(),
            filter_a: 0.0,
        };
        c.initialize(0.0);
        c
    }
}

/// −1, 0 or 1 (sgn(0) = 0, unlike `f64::signum`).
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `x` limited to [lo, hi]; unlike `f64::clamp` it never panics (lo > hi can reach here
/// from an invalid parameter set, which must not crash `initialize` or a getter).
fn limit(x: f64, lo: f64, hi: f64) -> f64 {
    x.max(lo).min(hi)
}

impl Controller {
    /// A controller with the given parameters, initialised at `start_time`.
    pub fn new(params: ControllerParams, start_time: f64) -> Self {
        let mut c = Self {
            params,
            ..Self::default()
        };
        c.initialize(start_time);
        c
    }

    /// Every problem with the parameter set, each naming the FMI variable and its value.
    ///
    /// Beyond the obvious signs, `beta_min`/`beta_max` must lie inside ±`beta_hw`: a
    /// target beyond the rigid dead zone can never be reached, and the integral would
    /// sit at the anti-windup bound for as long as it is commanded.
    pub fn validate(&self) -> Vec<Problem> {
        let p = &self.params;
        // Each variable's own range and choices come from its declaration.
        let mut out = fmu_export::declared_problems(self);

        let hw_ok = p.beta_hw.is_finite() && p.beta_hw > 0.0 && p.beta_hw <= 90.0;
        for (name, v) in [("beta_min", p.beta_min), ("beta_max", p.beta_max)] {
            if v.is_finite() && hw_ok && v.abs() > p.beta_hw {
                out.push(Problem::new(
                    name,
                    v,
                    format!(
                        "must lie within ±beta_hw = ±{} deg (a target beyond the dead zone \
                         cannot be reached)",
                        p.beta_hw
                    ),
                ));
            }
        }
        if p.beta_min.is_finite() && p.beta_max.is_finite() && p.beta_min >= p.beta_max {
            out.push(Problem::new(
                "beta_min",
                p.beta_min,
                format!("must be < beta_max = {} deg", p.beta_max),
            ));
        }
        out
    }

    /// Reset the sample grid to `start_time + k·Ts` and every state and output to its
    /// pre-sample value (`u_cmd` = 0, `mode` = 1, `switches` = 0, and `beta_ref`,
    /// `I_filt`, `error` = 0: nothing has been sampled yet, and constants keep the outputs
    /// independent of the inputs until the first `do_step`, as declared). Idempotent;
    /// never panics, whatever the parameters.
    pub fn initialize(&mut self, start_time: f64) {
        self.state = ControllerState {
            start_time,
            ..ControllerState::default()
        };
        let p = &self.params;
        // τ_f = 0 means no filter (a = 0). An invalid Ts or τ_f gives a finite a
        // anyway; validate() reports them and do_step() refuses to run without a grid.
        let a = if p.tau_f > 0.0 && p.ts > 0.0 {
            (-p.ts / p.tau_f).exp()
        } else {
            0.0
        };
        self.filter_a = if a.is_finite() { a } else { 0.0 };
    }

    /// Time of sample `k`: `start_time + k·Ts`, computed from the integer index.
    pub fn sample_time(&self, k: u64) -> f64 {
        self.state.start_time + k as f64 * self.params.ts
    }

    /// Time of the next sample to be taken.
    pub fn next_sample_time(&self) -> f64 {
        self.sample_time(self.state.next_k)
    }

    /// Advance from `t` to `t + h`: take every sample `t_k` with `t_k < t + h` not yet
    /// taken (normally those in [t, t + h); a `t_k` within [`SAMPLE_TOLERANCE`]·Ts of
    /// `t + h` belongs to the next step, one that close to `t` to this one). All use the
    /// inputs as set now, so with steps longer than Ts they are held across the step.
    /// Returns the number of samples taken. No allocation.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<u64, StepProblem> {
        self.do_step_observed(t, h, |_, _| {})
    }

    /// [`Controller::do_step`], calling `observe(k, self)` after each sample `k` (to
    /// record every sample of a step that takes several).
    pub fn do_step_observed(
        &mut self,
        t: f64,
        h: f64,
        mut observe: impl FnMut(u64, &Self),
    ) -> Result<u64, StepProblem> {
        let ts = self.params.ts;
        if !(ts.is_finite() && ts > 0.0) {
            return Err(StepProblem::InvalidSamplePeriod(ts));
        }
        if !(t + h).is_finite() {
            return Err(StepProblem::InvalidStep { t, h });
        }
        let end = t + h - SAMPLE_TOLERANCE * ts;
        let mut n = 0;
        // Samples are taken in order and exactly once, so no lower bound on t_k is
        // needed: any earlier sample was taken by an earlier step.
        while self.next_sample_time() < end {
            self.sample();
            let k = self.state.next_k;
            self.state.next_k += 1;
            n += 1;
            observe(k, self);
        }
        Ok(n)
    }

    /// One sample: steps 1–7 of MODEL.md section 8, in order. Does not advance the
    /// sample index (that is [`Controller::do_step`]'s job). Assumes Ts > 0, which
    /// `do_step` checks; it never panics.
    pub fn sample(&mut self) {
        let p = &self.params;
        let s = &mut self.state;

        // 1. Read inputs.
        let ControllerInputs {
            i_av,
            beta,
            sun_zenith,
            i_dif,
        } = self.inputs;

        // 2. Filter; the first sample initialises I_f.
        let first = !s.filter_initialised;
        let strategy = p.strategy();
        let diffuse_optimal = strategy == Strategy::DiffuseOptimal;
        if first {
            s.i_f = i_av;
            s.i_df = i_dif;
            s.filter_initialised = true;
        } else {
            let a = self.filter_a;
            s.i_f = a * s.i_f + (1.0 - a) * i_av;
            if diffuse_optimal {
                s.i_df = a * s.i_df + (1.0 - a) * i_dif;
            }
        }
        let i_f = s.i_f;
        // §8.2: the optimum over the tracker's tilt of beam plus isotropic sky; strategies
        // 1 and 2 report I_f and θ_z (their Mode I target) in its place.
        let optimum = if diffuse_optimal {
            Optimum::of(i_f, s.i_df, sun_zenith)
        } else {
            Optimum {
                i_max: i_f,
                beta_opt: sun_zenith,
                r_m: i_f,
                half_sky: 0.0,
            }
        };
        s.i_max = optimum.i_max;
        s.beta_opt = optimum.beta_opt;

        // 3. Mode, with hysteresis: on I_f (strategy 1), on I_max (strategy 3).
        // Tracking (Baseline B) never leaves Mode I.
        let level = optimum.i_max;
        let new_mode = match (strategy, s.mode) {
            (Strategy::Tracking, _) => Mode::Tracking,
            (_, Mode::Tracking) if level > p.i_sat + p.di_hys => Mode::Defocusing,
            (_, Mode::Defocusing) if level < p.i_sat - p.di_hys => Mode::Tracking,
            (_, m) => m,
        };
        if new_mode != s.mode {
            s.mode = new_mode;
            s.switches = s.switches.saturating_add(1);
            s.last_switch_k = Some(s.next_k);
        }

        // 4. Target tilt. Tilting attenuates only the beam share b = I_f − I_dif of the
        // sensor's light (§8); with I_dif = 0 this is eq. 13, θ* = acos(I_sat / I_f).
        let mut beta_ref = optimum.beta_opt;
        if diffuse_optimal {
            // §8.2: the tilt toward the horizontal that gives exactly I_sat.
            if s.mode == Mode::Defocusing && optimum.i_max > p.i_sat && optimum.r_m > 0.0 {
                let ratio = (p.i_sat - optimum.half_sky) / optimum.r_m;
                beta_ref -= limit(ratio, -1.0, 1.0).acos().to_degrees();
            }
        } else {
            let b = i_f - i_dif;
            if s.mode == Mode::Defocusing && b > 0.0 && p.i_sat - i_dif < b {
                // The ratio is in [0, 1) here; the limit only keeps an invalid (negative)
                // I_sat from producing NaN.
                let ratio = (p.i_sat - i_dif).max(0.0) / b;
                let theta_star = limit(ratio, -1.0, 1.0).acos().to_degrees();
                beta_ref = sun_zenith - theta_star;
            }
        }
        let beta_ref = limit(beta_ref, p.beta_min, p.beta_max);

        // 5. PID, derivative on measurement, conditional anti-windup; §8.3: inside the
        // deadband the axis is held (u = 0, no integral update).
        let ts = p.ts;
        let e = beta_ref - beta;
        let mut u = 0.0;
        if !(p.deadband > 0.0 && e.abs() < p.deadband) {
            let integral = s.integral + e * ts;
            // β_prev = β at the first sample: no derivative kick.
            let beta_prev = if first { beta } else { s.beta_prev };
            let derivative = (beta - beta_prev) / ts;
            u = p.k_p * e + p.k_i * integral - p.k_d * derivative;
            // As written in §8: the update is discarded when it would push further into
            // saturation; u keeps the value computed with it and is then saturated.
            if !(u.abs() > p.omega_max && sign(e) == sign(u)) {
                s.integral = integral;
            }
            u = limit(u, -p.omega_max, p.omega_max);
        }

        // 6. Rigid dead zone ±β_hw.
        let hw = p.beta_hw;
        if beta + u * ts > hw {
            u = (hw - beta) / ts;
        } else if beta + u * ts < -hw {
            u = (-hw - beta) / ts;
        }
        // Only binds when β is already outside ±β_hw (impossible with the plant's hard
        // stop): the return command then still respects the slew-rate limit.
        u = limit(u, -p.omega_max, p.omega_max);

        // 7. Zero-order hold: u is held until the next sample.
        s.u = u;
        s.beta_ref = beta_ref;
        s.error = e;
        s.beta_prev = beta;
    }

    /// `u_cmd`, deg/s: the held command.
    pub fn u_cmd(&self) -> f64 {
        self.state.u
    }

    /// `mode`.
    pub fn mode(&self) -> Mode {
        self.state.mode
    }

    /// `beta_ref`, deg: target tilt at the last sample (0 before the first).
    pub fn beta_ref(&self) -> f64 {
        self.state.beta_ref
    }

    /// `I_filt`, W/m²: filtered irradiance (0 before the first sample).
    pub fn i_filt(&self) -> f64 {
        self.state.i_f
    }

    /// `switches`: mode switches so far.
    pub fn switches(&self) -> u32 {
        self.state.switches
    }

    /// `error`, deg: β_ref − β at the last sample (0 before the first).
    pub fn error(&self) -> f64 {
        self.state.error
    }

    /// `I_max`, W/m²: the most light any tilt gives at the last sample (§8.2; I_f
    /// under strategies 1 and 2; 0 before the first sample).
    pub fn i_max(&self) -> f64 {
        self.state.i_max
    }

    /// `beta_opt`, deg: the tilt that gives `I_max` (§8.2; θ_z under strategies 1 and
    /// 2; 0 before the first sample).
    pub fn beta_opt(&self) -> f64 {
        self.state.beta_opt
    }
}

/// Light below this (W/m²) is darkness for §8.2's "R_m = 0 (no light)": nine orders of
/// magnitude below a sensor's resolution.
pub const NO_LIGHT: f64 = 1e-9;

/// The closed-form optimum of §8.2 over the tracker's tilt β:
/// `I_eff(β) = R_m·cos(β − β_opt) + D_h/2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Optimum {
    /// `I_max = R_m + D_h/2`, W/m².
    pub i_max: f64,
    /// `β_opt`, deg.
    pub beta_opt: f64,
    /// `R_m`, W/m².
    pub r_m: f64,
    /// `D_h/2`, W/m²: what the sky gives on top of the cosine term.
    pub half_sky: f64,
}

impl Optimum {
    /// From the filtered sensor `i_f` (beam on a sun-facing plane plus its diffuse
    /// share), the filtered diffuse share `i_df` and the zenith `theta_z` (deg).
    pub fn of(i_f: f64, i_df: f64, theta_z: f64) -> Self {
        let (sin_z, cos_z) = theta_z.to_radians().sin_cos();
        // B = ξ·DNI; the sensor's diffuse I_dif(θ_z) = D_h (1 + cos θ_z)/2.
        let beam = (i_f - i_df).max(0.0);
        let d_h = if 1.0 + cos_z > 1e-9 {
            2.0 * i_df / (1.0 + cos_z)
        } else {
            0.0
        };
        let (r_m, beta_opt) = if d_h == 0.0 {
            // No sky: exactly R_m = B and β_opt = θ_z (the paper's Mode I target), taken
            // as such rather than through hypot and atan2's round-off, so that strategy 3
            // gives strategy 1's bits without diffuse light.
            (beam, theta_z)
        } else {
            let c = beam * cos_z + 0.5 * d_h;
            let s = beam * sin_z;
            let r_m = c.hypot(s);
            // No light at all: the paper's Mode I target. The filters decay to a
            // subnormal residue after dark and stay there (a·x rounds back to x), so
            // "no light" is R_m below any irradiance that matters, not R_m = 0.
            let lit = r_m > NO_LIGHT;
            (
                r_m,
                if lit {
                    s.atan2(c).to_degrees()
                } else {
                    theta_z
                },
            )
        };
        Self {
            i_max: r_m + 0.5 * d_h,
            beta_opt,
            r_m,
            half_sky: 0.5 * d_h,
        }
    }
}

#[cfg(test)]
mod tests;
