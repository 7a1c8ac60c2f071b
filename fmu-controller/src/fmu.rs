//! The FMI face of [`Controller`]: model facts and the [`FmuModel`] glue over the
//! variable table declared with the controller (`controller/variables.rs`). No physics
//! here.

use fmu_export::instance::StepWork;
use fmu_export::{FmuModel, ModelInfo, Problem, StepError, Variable, units};

pub use crate::controller::variables::vr;
use crate::controller::variables::{VARIABLES, computed_reals};
use crate::controller::{Controller, SAMPLE_TOLERANCE};

static INFO: ModelInfo = ModelInfo {
    model_name: "BpvController",
    model_identifier: "BpvController",
    description: "Dual-mode tilt controller of a bio-photovoltaic tube array: \
                  sampled PID on the tilt with irradiance-triggered defocusing (hysteresis), \
                  anti-windup, slew-rate limit and rigid dead zone",
    author: "BPV FMU project",
    version: env!("CARGO_PKG_VERSION"),
    default_experiment: (28800.0, 64800.0, 1.0),
    units: &[
        units::ONE,
        units::PER_S,
        units::PER_S2,
        units::W_PER_M2,
        units::DEG_ANGLE,
        units::DEG_PER_S,
        units::S,
    ],
    enumerations: &[],
};

impl FmuModel for Controller {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    /// Before the first sample every output is a constant (`Controller::initialize`):
    /// no initial unknown depends on an input.
    fn initial_input_dependencies(_vr: u32) -> Option<&'static [u32]> {
        Some(&[])
    }

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    fn computed_reals(&self, out: &mut [f64]) -> bool {
        computed_reals(self, out);
        true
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

    fn step_work(&self, _t: f64, h: f64) -> Option<StepWork> {
        Some(StepWork {
            units: (h / self.params.ts).ceil() + 1.0,
            unit: "samples of Ts",
        })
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
    use fmu_export::{Access, Causality, Variability};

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
            "2 = tracking: continuous sun tracking",
            r#"name="deg""#,
        ] {
            assert!(xml.contains(needle), "{needle} not in\n{xml}");
        }
    }

    #[test]
    fn table_passes_the_generic_checks_and_tunables_are_as_specified() {
        assert_eq!(
            fmu_export::check_table::<Controller>(),
            Vec::<String>::new()
        );
        for v in Controller::variables() {
            let tunable = matches!(
                v.name,
                "I_sat" | "dI_hys" | "K_p" | "K_i" | "K_d" | "omega_max" | "deadband"
            );
            assert_eq!(v.variability == Variability::Tunable, tunable, "{}", v.name);
            if v.causality == Causality::Output {
                assert_eq!(v.dependencies, Some(&[][..]), "{}", v.name);
                assert_eq!(v.variability, Variability::Discrete, "{}", v.name);
            }
        }
    }

    #[test]
    fn an_invalid_strategy_is_reported_by_validation() {
        let mut m = Controller::default();
        let strategy = Controller::variables()
            .iter()
            .find(|v| v.name == "strategy")
            .unwrap();
        let Access::Integer {
            get,
            set: Some(set),
        } = strategy.access
        else {
            panic!("strategy must be a writable Integer");
        };
        set(&mut m, 7);
        assert_eq!(get(&m), 7);
        let problems = m.validate();
        assert!(
            problems
                .iter()
                .any(|p| p.variable == "strategy"
                    && p.reason.contains("1 (dual_mode), 2 (tracking)")),
            "{problems:?}"
        );
        set(&mut m, 2);
        assert_eq!(m.params.strategy(), crate::Strategy::Tracking);
    }
}
