//! The FMI 3.0 co-simulation face of the export layer, beside the FMI 2.0 one: the
//! model description ([`description`]), the C functions ([`ffi`], exported by
//! [`crate::export_fmu3!`]) and the call-sequence table ([`calls`]). Both faces drive
//! the same safe [`crate::Instance`], so a model steps, validates and saves its state
//! the same way whichever standard the master speaks.

pub mod calls;
pub mod description;
pub mod ffi;
mod macros;

pub use description::{TIME_VR, instantiation_token, model_description};
