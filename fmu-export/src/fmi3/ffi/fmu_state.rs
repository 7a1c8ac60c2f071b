//! FMU states: get, set, free, (de)serialize. Each `unsafe fn` keeps the contract of
//! [`super`].
//!
//! The FMI 2.0 functions do the work: the handles are the same `void*`, the statuses
//! the same `c_uint`, and `fmi3Byte` (`u8`) has the layout of `fmi2Byte` (`c_char`).
//! Their messages name the FMI 2.0 functions; this face's logger renames them
//! (`fmi2SerializeFMUstate` → `fmi3SerializeFMUState`, …). The frame a state is
//! serialized in carries the instantiation token, so a state of another FMU, or of
//! this model's FMI 2.0 archive, is refused when read back.

use super::*;
use crate::ffi as fmi2;

/// `fmi3GetFMUState`: a new state if `*out` is NULL, else `*out` must be a state of
/// this instance and is overwritten.
///
/// # Safety
/// Module contract.
pub unsafe fn get_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    out: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: the same contract as fmi2GetFMUstate (same pointer types).
    unsafe { fmi2::get_fmu_state::<M>(fmu, c, out) }
}

/// `fmi3SetFMUState`.
///
/// # Safety
/// Module contract.
pub unsafe fn set_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    state: fmi3FMUState,
) -> fmi3Status {
    // SAFETY: the same contract as fmi2SetFMUstate.
    unsafe { fmi2::set_fmu_state::<M>(fmu, c, state) }
}

/// `fmi3FreeFMUState`.
///
/// # Safety
/// Module contract.
pub unsafe fn free_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: the same contract as fmi2FreeFMUstate.
    unsafe { fmi2::free_fmu_state::<M>(fmu, c, state) }
}

/// `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// Module contract.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: the same contract as fmi2SerializedFMUstateSize.
    unsafe { fmi2::serialized_fmu_state_size::<M>(fmu, c, state, size) }
}

/// `fmi3SerializeFMUState`.
///
/// # Safety
/// Module contract.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: the same contract as fmi2SerializeFMUstate; u8 and c_char have one
    // size and alignment, so the cast views the same `size` bytes.
    unsafe { fmi2::serialize_fmu_state::<M>(fmu, c, state, bytes.cast(), size) }
}

/// `fmi3DeserializeFMUState`: always a new state, validated like a parameter set
/// before it is accepted.
///
/// # Safety
/// Module contract.
pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    out: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: as for serialize_fmu_state.
    unsafe { fmi2::deserialize_fmu_state::<M>(fmu, c, bytes.cast(), size, out) }
}
