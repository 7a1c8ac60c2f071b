//! FMU states: get, set, free, serialise and deserialise.
//!
//! # Safety
//! Every `unsafe fn` here relies on the contract in the docs of the parent module
//! ("module contract").

use super::*;

/// `fmi2GetFMUstate`: a new state if `*out` is NULL, else `*out` must be a state of
/// this instance and is overwritten.
///
/// # Safety
/// Module contract.
pub unsafe fn get_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    out: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    // SAFETY: module contract; `out` is checked for NULL before it is read or written.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if out.is_null() {
                return null_arg(inst, F, "FMUstate");
            }
            match inst.get_state(*out) {
                Ok(p) => {
                    *out = p;
                    Status::Ok as fmi2Status
                }
                Err(s) => s as fmi2Status,
            }
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// Module contract; `state` is only compared, never dereferenced.
pub unsafe fn set_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    state: fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    // SAFETY: module contract.
    unsafe { with_instance::<M>(c, F, fmu, |inst| status(inst.set_state(state))) }
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to NULL; NULL is ignored.
///
/// # Safety
/// Module contract; `state` is NULL or valid for reading and writing one pointer.
pub unsafe fn free_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    // SAFETY: module contract; `state` is checked for NULL before it is read.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            let p = if state.is_null() {
                std::ptr::null_mut()
            } else {
                *state
            };
            let r = inst.free_state(p);
            if r.is_ok() && !state.is_null() {
                *state = std::ptr::null_mut();
            }
            status(r)
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// Module contract.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    // SAFETY: module contract; `size` is checked for NULL before it is written.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if size.is_null() {
                return null_arg(inst, F, "size");
            }
            match inst.serialize_state(F, fmu.guid, state) {
                Ok(data) => {
                    *size = data.len();
                    Status::Ok as fmi2Status
                }
                Err(s) => s as fmi2Status,
            }
        })
    }
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// Module contract; `bytes` valid for `size` bytes.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    // SAFETY: module contract; the copy stays within the `size` bytes checked first.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            let data = match inst.serialize_state(F, fmu.guid, state) {
                Ok(data) => data,
                Err(s) => return s as fmi2Status,
            };
            if size < data.len() || bytes.is_null() {
                let n = data.len();
                return inst.fail(F, &format!("buffer of {size} bytes, the state needs {n}"))
                    as fmi2Status;
            }
            std::ptr::copy_nonoverlapping(data.as_ptr(), bytes.cast::<u8>(), data.len());
            Status::Ok as fmi2Status
        })
    }
}

/// `fmi2DeSerializeFMUstate`: always a new state (whatever `*out` holds), validated
/// like a parameter set before it is accepted.
///
/// # Safety
/// Module contract; `bytes` valid for `size` bytes.
pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    out: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    // SAFETY: module contract; `out` is checked for NULL before it is written.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if let Err(s) = inst.check(Call::DeserializeFmuState, F) {
                return s as fmi2Status;
            }
            let (Some(data), false) = (slice(bytes.cast::<u8>(), size), out.is_null()) else {
                return null_arg(inst, F, "serializedState or FMUstate");
            };
            match inst.deserialize_state(fmu.guid, data) {
                Ok(p) => {
                    *out = p;
                    Status::Ok as fmi2Status
                }
                Err(s) => s as fmi2Status,
            }
        })
    }
}
