//! The FMI 2.0 co-simulation export layer, written once for every model of this
//! project and the only crate with `unsafe`.
//!
//! A model implements [`FmuModel`] (a variable table, validation, initialisation and a
//! step) and invokes [`export_fmu!`] once; this crate supplies the 34 C functions, the
//! state machine ([`instance::allowed`]), GUID check, logging, panic containment and
//! FMU-state serialization. [`export_fmu3!`] exports the same model through the FMI 3.0
//! co-simulation API instead ([`fmi3`]), over the same instance.
#![deny(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]

mod choices;
pub mod codec;
mod declare;
pub mod description;
pub mod ffi;
pub mod fmi3;
#[cfg(feature = "harness")]
pub mod harness;
pub mod instance;
mod macros;
pub mod model;
pub mod resources;
mod snapshot;
pub mod substeps;
pub mod units;

pub use choices::UnknownChoice;
pub use description::{guid, model_description};
pub use instance::{Instance, Status};
pub use model::*;
