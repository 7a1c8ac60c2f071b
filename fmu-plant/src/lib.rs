//! BpvPlant: the tilt-tracked bio-photovoltaic tube array of MODEL.md (sun, clear-sky
//! irradiance, canyon factor, Steele biology, linkage, servo with Stribeck friction,
//! energy accounting) as an FMI 2.0 co-simulation model.
//!
//! - [`physics`]: the equations as plain Rust, one module per MODEL.md section, each
//!   unit-tested on its own.
//! - [`plant`]: [`Plant`], which composes them: parameters, inputs, state, time
//!   slicing into RK4 substeps, outputs.
//! - [`fmu`]: the variable table and the [`fmu_export::FmuModel`] implementation
//!   (nothing but mapping).
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod fmu;
pub mod physics;
pub mod plant;

pub use plant::{MountType, Plant, PlantInputs, PlantOutputs, PlantParams, SkySource};

// The 34 FMI 2.0 C symbols, only when the packager builds the cdylib; their `unsafe`
// lives in fmu-export.
#[cfg(feature = "export")]
fmu_export::export_fmu!(Plant);
#[cfg(feature = "export3")]
fmu_export::export_fmu3!(Plant);
