//! The coupling graph of the BPV systems ([`coupling`], no dependencies: the packager
//! writes the SSDs from it) and, with the default feature `masters`, the Rust
//! co-simulation masters that step the packaged FMUs by it through the `fmi` crate's
//! importer (rust-fmi), the way a Rust user would: the design-day pair ([`Run`]), and
//! the programs `cosim`, `year` and `bench`.
//!
//! Gauss–Seidel at a 1 s communication step (MODEL.md section 8): set the
//! controller's inputs from the plant, step the controller, set the plant's `u_cmd`,
//! step the plant (optionally in `plant_substeps` slices).
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod coupling;

#[cfg(feature = "masters")]
pub mod engine;
#[cfg(feature = "masters")]
mod fmu;
#[cfg(feature = "masters")]
mod pair;

#[cfg(feature = "masters")]
pub use fmu::{Fmu, Result, VarKind, fmi_err, fmu_dir};
#[cfg(feature = "masters")]
pub use pair::{Config, Overrides, Run, Summary};
