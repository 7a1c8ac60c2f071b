//! Getting and setting variables: fmi2Get* and fmi2Set*.
//!
//! # Safety
//! Every `unsafe fn` here relies on the contract in the docs of the parent module
//! ("module contract").

use super::*;

/// `fmi2GetReal`.
///
/// # Safety
/// Module contract.
pub unsafe fn get_real<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetReal";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            match (slice(vr, nvr), slice_mut(value, nvr)) {
                (Some(vrs), Some(out)) => status(inst.get_real(vrs, out)),
                _ => null_arg(inst, F, "vr or value"),
            }
        })
    }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// Module contract.
pub unsafe fn get_integer<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2GetInteger";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            match (slice(vr, nvr), slice_mut(value, nvr)) {
                (Some(vrs), Some(out)) => status(inst.get_integer(vrs, out)),
                _ => null_arg(inst, F, "vr or value"),
            }
        })
    }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// Module contract.
pub unsafe fn get_boolean<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2GetBoolean";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            match (slice(vr, nvr), slice_mut(value, nvr)) {
                (Some(vrs), Some(out)) => status(inst.get_boolean(vrs, out)),
                _ => null_arg(inst, F, "vr or value"),
            }
        })
    }
}

/// `fmi2GetString`.
///
/// # Safety
/// Module contract.
pub unsafe fn get_string<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetString";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            match (slice(vr, nvr), slice_mut(value, nvr)) {
                (Some(vrs), Some(out)) => status(inst.get_string(vrs, out)),
                _ => null_arg(inst, F, "vr or value"),
            }
        })
    }
}

/// `fmi2SetReal`.
///
/// # Safety
/// Module contract.
pub unsafe fn set_real<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetReal";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            match (slice(vr, nvr), slice(value, nvr)) {
                (Some(vrs), Some(values)) => status(inst.set_real(vrs, values)),
                _ => null_arg(inst, F, "vr or value"),
            }
        })
    }
}

/// `fmi2SetInteger`.
///
/// # Safety
/// Module contract.
pub unsafe fn set_integer<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2SetInteger";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            match (slice(vr, nvr), slice(value, nvr)) {
                (Some(vrs), Some(values)) => status(inst.set_integer(vrs, values)),
                _ => null_arg(inst, F, "vr or value"),
            }
        })
    }
}

/// `fmi2SetBoolean`.
///
/// # Safety
/// Module contract.
pub unsafe fn set_boolean<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2SetBoolean";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            match (slice(vr, nvr), slice(value, nvr)) {
                (Some(vrs), Some(values)) => status(inst.set_boolean(vrs, values)),
                _ => null_arg(inst, F, "vr or value"),
            }
        })
    }
}

/// `fmi2SetString`.
///
/// # Safety
/// Module contract.
pub unsafe fn set_string<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetString";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            match (slice(vr, nvr), slice(value, nvr)) {
                (Some(vrs), Some(values)) => {
                    let texts: Vec<Option<&CStr>> = values
                        .iter()
                        // SAFETY: module contract: each pointer is NULL or a
                        // NUL-terminated string valid for the duration of the call;
                        // the borrows end before it returns (the model copies).
                        .map(|&p| (!p.is_null()).then(|| CStr::from_ptr(p)))
                        .collect();
                    status(inst.set_string(vrs, &texts))
                }
                _ => null_arg(inst, F, "vr or value"),
            }
        })
    }
}
