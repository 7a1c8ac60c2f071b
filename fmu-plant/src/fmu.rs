//! The FMI face of [`Plant`]: the model facts and the [`FmuModel`] glue over the
//! variable table declared with the plant (`plant/variables.rs`). Nothing but mapping;
//! the physics is in [`crate::physics`] and [`crate::plant`].

use fmu_export::instance::StepWork;
use fmu_export::{FmuModel, ModelInfo, Problem, StepError, Variable, units};

use crate::plant::Plant;
pub use crate::plant::variables::vr;
use crate::plant::variables::{VARIABLES, computed_reals};

static INFO: ModelInfo = ModelInfo {
    model_name: "BpvPlant",
    model_identifier: "BpvPlant",
    description: "Bio-photovoltaic tube array on a tilt tracker: sun position, clear-sky DNI, \
                  canyon factor, Steele biology, linkage limits, velocity servo with Stribeck \
                  friction (RK4 at mech.h), energy accounting",
    author: "BPV FMU project",
    version: env!("CARGO_PKG_VERSION"),
    default_experiment: (28800.0, 64800.0, 0.1),
    units: &[
        units::ONE,
        units::DEG_ANGLE,
        units::DEG_PER_S,
        units::W_PER_M2,
        units::W,
        units::J,
        units::S,
        units::H,
        units::MM,
        units::M2,
        units::N_M,
        units::N_M_S_PER_DEG,
        units::KG_M2,
        units::J_PER_M2,
    ],
    enumerations: &[],
};

impl FmuModel for Plant {
    /// From `Plant::update_outputs`, which computes the initial outputs from the state
    /// and the held inputs: the light on the sensor and the array follows `dni_in`
    /// (sky.source = 2) and `dhi_in`, the biological power also `bio_scale`, the drive
    /// standby power (asleep when idle, with `mech.sleep_delay = 0`) `u_cmd`. The drive
    /// power does not: the axis starts at rest and the drive's power is torque times
    /// rate. `tau_ext` acts only within a step.
    /// The tilt, sun angles and totals start from parameters alone, so the signals to
    /// the controller do not wait for its `u_cmd`: no loop at initialisation.
    fn initial_input_dependencies(v: u32) -> Option<&'static [u32]> {
        use vr::*;
        Some(match v {
            DNI => &[DNI_IN],
            I_AV | I_EFF | F_BIO => &[DNI_IN, DHI_IN],
            I_DIF_AV => &[DHI_IN],
            P_BIO => &[DNI_IN, BIO_SCALE, DHI_IN],
            P_STANDBY => &[U_CMD],
            P_NET => &[U_CMD, DNI_IN, BIO_SCALE, DHI_IN],
            _ => &[],
        })
    }

    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    fn computed_reals(&self, out: &mut [f64]) -> bool {
        computed_reals(self, out);
        true
    }

    fn validate(&self) -> Vec<Problem> {
        Plant::validate(self)
    }

    fn initialize(&mut self, start_time: f64) {
        Plant::initialize(self, start_time);
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), StepError> {
        Plant::do_step(self, t, h);
        Ok(())
    }

    fn step_work(&self, _t: f64, h: f64) -> Option<StepWork> {
        Some(StepWork {
            units: (h / self.params.mech.h).ceil(),
            unit: "RK4 substeps of mech.h",
        })
    }
}

#[cfg(test)]
mod tests;
