//! FMU states: get, set, free, (de)serialize. Each `unsafe fn` keeps the contract of
//! [`super`].

use super::*;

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
    const F: &str = "fmi3GetFMUState";
    // SAFETY: module contract; `out` is checked for NULL before it is read or written.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if out.is_null() {
                return null_arg(inst, F, "FMUState");
            }
            match inst.get_state(*out) {
                Ok(p) => {
                    *out = p;
                    OK
                }
                Err(s) => s as fmi3Status,
            }
        })
    }
}

/// `fmi3SetFMUState`.
///
/// # Safety
/// Module contract; `state` is only compared, never dereferenced.
pub unsafe fn set_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    state: fmi3FMUState,
) -> fmi3Status {
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, "fmi3SetFMUState", fmu, |inst| {
            status(inst.set_state(state))
        })
    }
}

/// `fmi3FreeFMUState`: frees `*state` and sets it to NULL; NULL is ignored.
///
/// # Safety
/// Module contract; `state` is NULL or valid for reading and writing one pointer.
pub unsafe fn free_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: module contract; `state` is checked for NULL before it is read.
    unsafe {
        with_instance::<M>(c, "fmi3FreeFMUState", fmu, |inst| {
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
    const F: &str = "fmi3SerializedFMUStateSize";
    // SAFETY: module contract; `size` is checked for NULL before it is written.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if size.is_null() {
                return null_arg(inst, F, "size");
            }
            match inst.serialize_state(F, fmu.guid, state) {
                Ok(data) => {
                    *size = data.len();
                    OK
                }
                Err(s) => s as fmi3Status,
            }
        })
    }
}

/// `fmi3SerializeFMUState`: the frame carries the instantiation token, so a state of
/// another FMU, or of this model's FMI 2.0 archive, is refused when read back.
///
/// # Safety
/// Module contract; `bytes` valid for `size` bytes.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    const F: &str = "fmi3SerializeFMUState";
    // SAFETY: module contract; the copy stays within the `size` bytes checked first.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            let data = match inst.serialize_state(F, fmu.guid, state) {
                Ok(data) => data,
                Err(s) => return s as fmi3Status,
            };
            if size < data.len() || bytes.is_null() {
                let n = data.len();
                return inst.fail(F, &format!("buffer of {size} bytes, the state needs {n}"))
                    as fmi3Status;
            }
            std::ptr::copy_nonoverlapping(data.as_ptr(), bytes, data.len());
            OK
        })
    }
}

/// `fmi3DeserializeFMUState`: always a new state, validated like a parameter set
/// before it is accepted.
///
/// # Safety
/// Module contract; `bytes` valid for `size` bytes.
pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    out: *mut fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3DeserializeFMUState";
    // SAFETY: module contract; `out` is checked for NULL before it is written.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if let Err(s) = inst.check(Call::DeserializeFmuState, F) {
                return s as fmi3Status;
            }
            let (Some(data), false) = (slice(bytes, size), out.is_null()) else {
                return null_arg(inst, F, "serializedState or FMUState");
            };
            match inst.deserialize_state(fmu.guid, data) {
                Ok(p) => {
                    *out = p;
                    OK
                }
                Err(s) => s as fmi3Status,
            }
        })
    }
}
