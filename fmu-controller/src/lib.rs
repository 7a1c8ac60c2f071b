//! BpvController: the dual-mode tilt controller of a bio-photovoltaic tube array
//! (MODEL.md section 8) as an FMI 2.0 co-simulation model.
//!
//! - [`controller`]: the control law as plain Rust (filter, hysteresis, target tilt,
//!   PID with anti-windup, dead zone, sampling), unit-tested on its own.
//! - [`fmu`]: the variable table and the [`fmu_export::FmuModel`] implementation.
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod controller;
pub mod fmu;

pub use controller::{
    Controller, ControllerInputs, ControllerParams, ControllerState, Mode, Optimum, Strategy,
};

// The 34 FMI 2.0 C symbols, only in the cdylib the packager builds; their `unsafe`
// lives in fmu-export.
#[cfg(feature = "export")]
fmu_export::export_fmu!(Controller);
#[cfg(feature = "export3")]
fmu_export::export_fmu3!(Controller);
