//! The FMI face of [`Thermal`]: the model facts and the [`FmuModel`] glue over the
//! variable table declared with the model (`thermal/variables.rs`). Nothing but
//! mapping; the physics is in [`crate::physics`] and [`crate::thermal`].

use fmu_export::instance::StepWork;
use fmu_export::{FmuModel, ModelInfo, Problem, StepError, Variable, units};

pub use crate::thermal::variables::vr;
use crate::thermal::variables::{VARIABLES, computed_reals};
use crate::thermal::{StepFailure, Thermal};

static INFO: ModelInfo = ModelInfo {
    model_name: "BpvThermal",
    model_identifier: "BpvThermal",
    description: "Lumped heat balance of a bio-photovoltaic array's culture: absorbed \
                  sunlight, McAdams convection, Swinbank sky radiation, optional proportional \
                  cooling (RK4 at h), and the cardinal temperature factor f_T for the plant's \
                  bio_scale",
    author: "BPV FMU project",
    version: env!("CARGO_PKG_VERSION"),
    default_experiment: (28800.0, 64800.0, 1.0),
    units: &[
        units::ONE,
        units::DEG_C,
        units::W_PER_M2,
        units::M_PER_S,
        units::W,
        units::W_PER_K,
        units::J,
        units::J_PER_K,
        units::S,
        units::M,
        units::MM,
        units::M2,
    ],
    enumerations: &[],
};

impl FmuModel for Thermal {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    /// From `Thermal::initialize` and `Thermal::outputs`: the culture starts at `t_amb`
    /// (with `start_at_ambient`), so T and everything that follows from T alone depend
    /// on it; Q_sun on I_eff; Q_conv and Q_rad also on the air they exchange with; the
    /// totals start at 0.
    fn initial_input_dependencies(v: u32) -> Option<&'static [u32]> {
        use vr::*;
        Some(match v {
            T | T_PEAK | F_T | Q_COOL | P_COOL | Q_RAD => &[T_AMB],
            Q_SUN => &[I_EFF],
            Q_CONV => &[T_AMB, WIND_SPEED],
            _ => &[],
        })
    }

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    fn computed_reals(&self, out: &mut [f64]) -> bool {
        computed_reals(self, out);
        true
    }

    fn validate(&self) -> Vec<Problem> {
        Thermal::validate(self)
    }

    fn initialize(&mut self, start_time: f64) {
        Thermal::initialize(self, start_time);
    }

    fn step_work(&self, _t: f64, h: f64) -> Option<StepWork> {
        // One more for the shorter substep of a step that ends off the grid.
        Some(StepWork {
            units: (h / self.params.h).ceil() + 1.0,
            unit: "RK4 substeps of h",
        })
    }

    fn validate_state(&self) -> Vec<Problem> {
        Thermal::validate_state(self)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), StepError> {
        Thermal::do_step(self, t, h).map_err(|e| match e {
            // fmi2SetReal refuses these inputs before they arrive: this is the model's
            // own guard. An error, not a discard: a shorter step would not help.
            StepFailure::Input(_) => StepError::Error(e.to_string()),
            StepFailure::Numerical {
                message,
                last_successful_time,
            } => StepError::Discard {
                message,
                last_successful_time,
            },
        })
    }
}

#[cfg(test)]
mod tests;
