//! The FMI 2.0 co-simulation export layer.
#![deny(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]

pub mod model;
pub use model::*;
