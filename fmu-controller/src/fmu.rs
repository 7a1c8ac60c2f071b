//! The FMI face of [`Controller`]: model facts, the variable table (INTERFACE.md,
//! BpvController) and the [`FmuModel`] glue. No physics here.

use fmu_export::{
    EnumDef, FmuModel, ModelInfo, Problem, StepError, UnitDef, Variability, Variable, units,
};

use crate::controller::{Controller, SAMPLE_TOLERANCE};

/// Value references: inputs 1–9, parameters 100–199, outputs 300–399. Explicit, so
/// reordering the table can never renumber a variable.
pub mod vr {
    /// `I_av` (input).
    pub const I_AV: u32 = 1;
    /// `beta` (input).
    pub const BETA: u32 = 2;
    /// `sun_zenith` (input).
    pub const SUN_ZENITH: u32 = 3;
    /// `strategy` (parameter).
    pub const STRATEGY: u32 = 100;
    /// `I_sat` (tunable parameter).
    pub const I_SAT: u32 = 101;
    /// `dI_hys` (tunable parameter).
    pub const DI_HYS: u32 = 102;
    /// `K_p` (tunable parameter).
    pub const K_P: u32 = 103;
    /// `K_i` (tunable parameter).
    pub const K_I: u32 = 104;
    /// `K_d` (tunable parameter).
    pub const K_D: u32 = 105;
    /// `Ts` (parameter).
    pub const TS: u32 = 106;
    /// `tau_f` (parameter).
    pub const TAU_F: u32 = 107;
    /// `omega_max` (tunable parameter).
    pub const OMEGA_MAX: u32 = 108;
    /// `beta_min` (parameter).
    pub const BETA_MIN: u32 = 109;
    /// `beta_max` (parameter).
    pub const BETA_MAX: u32 = 110;
    /// `beta_hw` (parameter).
    pub const BETA_HW: u32 = 111;
    /// `u_cmd` (output).
    pub const U_CMD: u32 = 300;
    /// `mode` (output).
    pub const MODE: u32 = 301;
    /// `beta_ref` (output).
    pub const BETA_REF: u32 = 302;
    /// `I_filt` (output).
    pub const I_FILT: u32 = 303;
    /// `switches` (output).
    pub const SWITCHES: u32 = 304;
    /// `error` (output).
    pub const ERROR: u32 = 305;
}

static UNITS: [UnitDef; 7] = [
    units::ONE,
    units::PER_S,
    units::PER_S2,
    units::W_PER_M2,
    units::DEG_ANGLE,
    units::DEG_PER_S,
    units::S,
];

static ENUMS: [EnumDef; 1] = [EnumDef {
    name: "Strategy",
    items: &[
        (
            "dual_mode",
            1,
            "track the sun below I_sat, defocus above it (paper 2.3)",
        ),
        ("tracking", 2, "continuous sun tracking (Baseline B)"),
    ],
}];

static INFO: ModelInfo = ModelInfo {
    model_name: "BpvController",
    model_identifier: "BpvController",
    description: "Dual-mode tilt controller of a bio-photovoltaic tube array: \
                  sampled PID on the tilt with irradiance-triggered defocusing (hysteresis), \
                  anti-windup, slew-rate limit and rigid dead zone",
    author: "BPV FMU project",
    version: env!("CARGO_PKG_VERSION"),
    default_experiment: (28800.0, 64800.0, 1.0),
    units: &UNITS,
    enumerations: &ENUMS,
};

type V = Variable<Controller>;

/// Held outputs change only at samples, inside `fmi2DoStep`: discrete, and with no
/// direct dependency on any input.
const fn sampled(mut v: V) -> V {
    v.variability = Variability::Discrete;
    v.depends_on(&[])
}

static VARIABLES: [V; 21] = [
    // Inputs.
    V::real(vr::I_AV, "I_av", |m| m.inputs.i_av)
        .describe("Reference-sensor beam irradiance inside the array (the switching signal)")
        .unit("W/m2")
        .start(0.0)
        .set_real(|m, v| m.inputs.i_av = v)
        .input(),
    V::real(vr::BETA, "beta", |m| m.inputs.beta)
        .describe("Encoder tilt of the array")
        .unit("deg")
        .start(0.0)
        .set_real(|m, v| m.inputs.beta = v)
        .input(),
    V::real(vr::SUN_ZENITH, "sun_zenith", |m| m.inputs.sun_zenith)
        .describe("Solar zenith angle, the Mode I target")
        .unit("deg")
        .start(0.0)
        .set_real(|m, v| m.inputs.sun_zenith = v)
        .input(),
    // Parameters.
    V::enumeration(vr::STRATEGY, "strategy", "Strategy", |m| m.strategy_value())
        .describe("1 dual_mode (defocus above I_sat), 2 tracking (Baseline B, always Mode I)")
        .start_int(1)
        .set_int(|m, v| m.set_strategy_value(v))
        .parameter(),
    V::real(vr::I_SAT, "I_sat", |m| m.params.i_sat)
        .describe("Saturation irradiance: the defocusing setpoint (must be > 0)")
        .unit("W/m2")
        .range(0.0, f64::INFINITY)
        .start(450.0)
        .set_real(|m, v| m.params.i_sat = v)
        .tunable(),
    V::real(vr::DI_HYS, "dI_hys", |m| m.params.di_hys)
        .describe("Hysteresis half-band: Mode II above I_sat + dI_hys, Mode I below I_sat - dI_hys")
        .unit("W/m2")
        .range(0.0, f64::INFINITY)
        .start(20.0)
        .set_real(|m, v| m.params.di_hys = v)
        .tunable(),
    V::real(vr::K_P, "K_p", |m| m.params.k_p)
        .describe("Proportional gain")
        .unit("1/s")
        .range(0.0, f64::INFINITY)
        .start(1.25)
        .set_real(|m, v| m.params.k_p = v)
        .tunable(),
    V::real(vr::K_I, "K_i", |m| m.params.k_i)
        .describe("Integral gain")
        .unit("1/s2")
        .range(0.0, f64::INFINITY)
        .start(0.05)
        .set_real(|m, v| m.params.k_i = v)
        .tunable(),
    V::real(vr::K_D, "K_d", |m| m.params.k_d)
        .describe("Derivative gain (derivative on the measured tilt)")
        .unit("1")
        .range(0.0, f64::INFINITY)
        .start(0.10)
        .set_real(|m, v| m.params.k_d = v)
        .tunable(),
    V::real(vr::TS, "Ts", |m| m.params.ts)
        .describe("Sample period; samples at startTime + k*Ts (must be > 0)")
        .unit("s")
        .range(0.0, f64::INFINITY)
        .start(1.0)
        .set_real(|m, v| m.params.ts = v)
        .parameter(),
    V::real(vr::TAU_F, "tau_f", |m| m.params.tau_f)
        .describe("Time constant of the first-order filter on I_av (0: no filter)")
        .unit("s")
        .range(0.0, f64::INFINITY)
        .start(15.0)
        .set_real(|m, v| m.params.tau_f = v)
        .parameter(),
    V::real(vr::OMEGA_MAX, "omega_max", |m| m.params.omega_max)
        .describe("Slew-rate limit on the commanded tilt rate (must be > 0)")
        .unit("deg/s")
        .range(0.0, f64::INFINITY)
        .start(1.4)
        .set_real(|m, v| m.params.omega_max = v)
        .tunable(),
    V::real(vr::BETA_MIN, "beta_min", |m| m.params.beta_min)
        .describe("Lower clamp on beta_ref: the plant's linkage.beta_min (within -beta_hw)")
        .unit("deg")
        .range(-90.0, 90.0)
        .start(-55.636)
        .set_real(|m, v| m.params.beta_min = v)
        .parameter(),
    V::real(vr::BETA_MAX, "beta_max", |m| m.params.beta_max)
        .describe("Upper clamp on beta_ref: the plant's linkage.beta_max (within beta_hw)")
        .unit("deg")
        .range(-90.0, 90.0)
        .start(55.636)
        .set_real(|m, v| m.params.beta_max = v)
        .parameter(),
    V::real(vr::BETA_HW, "beta_hw", |m| m.params.beta_hw)
        .describe(
            "Rigid dead zone: the command never takes the tilt beyond +-beta_hw (must be > 0)",
        )
        .unit("deg")
        .range(0.0, 90.0)
        .start(70.0)
        .set_real(|m, v| m.params.beta_hw = v)
        .parameter(),
    // Outputs.
    sampled(
        V::real(vr::U_CMD, "u_cmd", |m| m.u_cmd())
            .describe("Commanded tilt rate, held between samples (0 before the first sample)")
            .unit("deg/s")
            .output(),
    ),
    sampled(
        V::integer(vr::MODE, "mode", |m| m.mode().value())
            .describe("1 tracking (Mode I), 2 defocusing (Mode II)")
            .int_range(1, 2)
            .output(),
    ),
    sampled(
        V::real(vr::BETA_REF, "beta_ref", |m| m.beta_ref())
            .describe("Target tilt at the last sample (0 before the first sample)")
            .unit("deg")
            .output(),
    ),
    sampled(
        V::real(vr::I_FILT, "I_filt", |m| m.i_filt())
            .describe("Filtered irradiance at the last sample (0 before the first sample)")
            .unit("W/m2")
            .output(),
    ),
    sampled(
        V::integer(vr::SWITCHES, "switches", |m| {
            i32::try_from(m.switches()).unwrap_or(i32::MAX)
        })
        .describe("Mode switches so far")
        .int_range(0, i32::MAX)
        .output(),
    ),
    sampled(
        V::real(vr::ERROR, "error", |m| m.error())
            .describe("beta_ref - beta at the last sample (0 before the first sample)")
            .unit("deg")
            .output(),
    ),
];

impl FmuModel for Controller {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn validate(&self) -> Vec<Problem> {
        Controller::validate(self)
    }

    fn initialize(&mut self, start_time: f64) {
        Controller::initialize(self, start_time);
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), StepError> {
        Controller::do_step(self, t, h)
            .map(|_| ())
            .map_err(|e| StepError::Error(e.to_string()))
    }

    /// A mode switch at a sample of this step (the last one, if the step took several
    /// samples that switched).
    fn report_events(&self, t: f64, h: f64, report: &mut dyn FnMut(std::fmt::Arguments<'_>)) {
        let Some(k) = self.state.last_switch_k else {
            return;
        };
        // The windows [t, t + h) shifted by the sample tolerance, as `do_step` assigns
        // samples to steps: consecutive steps report each switch exactly once.
        let (tk, tol) = (self.sample_time(k), SAMPLE_TOLERANCE * self.params.ts);
        if tk >= t - tol && tk < t + h - tol {
            report(format_args!(
                "mode switch to {} ({:?}) at the sample at t = {tk} s, switch {} of the run",
                self.state.mode.value(),
                self.state.mode,
                self.state.switches
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_export::{Access, Causality, VarType};

    #[test]
    fn model_description_is_lint_clean() {
        let md = fmu_export::model_description::<Controller>();
        let problems = model_description::lint(&md);
        assert!(problems.is_empty(), "{problems:#?}");
        let xml = md.to_xml();
        for needle in [
            r#"modelName="BpvController""#,
            r#"modelIdentifier="BpvController""#,
            r#"name="strategy""#,
            r#"declaredType="Strategy""#,
            r#"name="deg""#,
        ] {
            assert!(xml.contains(needle), "{needle} not in\n{xml}");
        }
    }

    #[test]
    fn table_sorted_unique_and_complete() {
        let vars = Controller::variables();
        assert!(vars.windows(2).all(|w| w[0].vr < w[1].vr));
        let names: Vec<_> = vars.iter().map(|v| v.name).collect();
        for n in [
            "I_av",
            "beta",
            "sun_zenith",
            "strategy",
            "I_sat",
            "dI_hys",
            "K_p",
            "K_i",
            "K_d",
            "Ts",
            "tau_f",
            "omega_max",
            "beta_min",
            "beta_max",
            "beta_hw",
            "u_cmd",
            "mode",
            "beta_ref",
            "I_filt",
            "switches",
            "error",
        ] {
            assert!(names.contains(&n), "{n} missing");
        }
    }

    #[test]
    fn units_declared_and_tunables_as_specified() {
        let units: Vec<_> = Controller::info().units.iter().map(|u| u.name).collect();
        for v in Controller::variables() {
            if let VarType::Real { unit: Some(u), .. } = v.ty {
                assert!(units.contains(&u), "{}: unit {u} undeclared", v.name);
            }
            let tunable = matches!(
                v.name,
                "I_sat" | "dI_hys" | "K_p" | "K_i" | "K_d" | "omega_max"
            );
            assert_eq!(v.variability == Variability::Tunable, tunable, "{}", v.name);
            if v.causality == Causality::Output {
                assert_eq!(v.dependencies, Some(&[][..]), "{}", v.name);
            }
        }
    }

    #[test]
    fn start_values_are_the_model_defaults() {
        // Setting every start value through the table reproduces Controller::default().
        let mut m = Controller::default();
        m.params.i_sat = -1.0;
        m.params.ts = 99.0;
        m.set_strategy_value(2);
        for v in Controller::variables() {
            match (v.ty, &v.access) {
                (VarType::Real { start: Some(s), .. }, Access::Real { set: Some(f), .. }) => {
                    f(&mut m, s)
                }
                (
                    VarType::Enumeration { start: Some(s), .. },
                    Access::Integer { set: Some(f), .. },
                ) => f(&mut m, s),
                _ => {}
            }
        }
        m.initialize(0.0);
        assert_eq!(m, Controller::default());
        assert!(m.validate().is_empty());
    }

    #[test]
    fn getters_read_back_setters() {
        let mut m = Controller::default();
        for v in Controller::variables() {
            if let Access::Real {
                get,
                set: Some(set),
            } = v.access
            {
                set(&mut m, 12.5);
                assert_eq!(get(&m), 12.5, "{}", v.name);
            }
        }
        let strategy = Controller::variables()
            .iter()
            .find(|v| v.name == "strategy")
            .unwrap();
        if let Access::Integer {
            get,
            set: Some(set),
        } = strategy.access
        {
            set(&mut m, 7);
            assert_eq!(get(&m), 7);
            assert!(m.validate().iter().any(|p| p.variable == "strategy"));
            set(&mut m, 2);
            assert_eq!(get(&m), 2);
        } else {
            panic!("strategy must be a writable Integer");
        }
    }
}
