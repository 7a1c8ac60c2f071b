//! BpvThermal's physics core (MODEL.md §12): a lumped heat balance of the culture,
//! `C·dT/dt = Q_sun − Q_conv − Q_rad − Q_cool`, integrated with RK4 on the substep
//! grid `startTime + k·h`, and the cardinal temperature factor f_T that goes to the
//! plant's `bio_scale`, as an FMI 2.0 co-simulation model.
//!
//! - [`physics`]: the equations as pure functions.
//! - [`thermal`]: [`Thermal`], which holds parameters, inputs and state, slices a
//!   communication step into substeps and computes the outputs.
//! - [`fmu`]: the variable table and the [`fmu_export::FmuModel`] implementation
//!   (nothing but mapping).
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod fmu;
pub mod physics;
pub mod thermal;

pub use thermal::{StepFailure, Thermal, ThermalInputs, ThermalOutputs, ThermalParams, validate};

// The 34 FMI 2.0 C symbols, only when the packager builds the cdylib; their `unsafe`
// lives in fmu-export.
#[cfg(feature = "export")]
fmu_export::export_fmu!(Thermal);
#[cfg(feature = "export3")]
fmu_export::export_fmu3!(Thermal);
