//! The plant's physics as plain Rust, free of FMI types, one module per section of
//! MODEL.md. Angles are degrees at every function boundary (as in the paper), SI
//! otherwise, tube and linkage geometry in mm.

pub mod biology;
pub mod dynamics;
pub mod irradiance;
pub mod linkage;
pub mod noise;
pub mod sun;

/// `x.clamp(lo, hi)` that never panics: `f64::clamp` panics when `lo > hi` or a bound
/// is NaN, which an invalid parameter set can produce. A NaN `x` comes back as `lo`.
#[inline]
pub(crate) fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    x.max(lo).min(hi)
}
