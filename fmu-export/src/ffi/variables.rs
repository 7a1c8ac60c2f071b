//! Getting and setting variables: fmi2Get* and fmi2Set*, each one call of
//! [`get_values`]/[`set_values`] on the instance's accessor of its type.
//!
//! # Safety
//! Every `unsafe fn` here relies on the contract in the docs of the parent module
//! ("module contract").

use super::*;

/// An FMI 2.0 call's references (no separate count of values).
fn refs(func: &'static str, vr: *const fmi2ValueReference, nvr: usize) -> Refs {
    Refs {
        func,
        names: "vr or value",
        vr,
        nvr,
        n_values: None,
    }
}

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
    // SAFETY: module contract.
    unsafe {
        get_values::<M, _>(
            fmu,
            c,
            refs("fmi2GetReal", vr, nvr),
            value,
            |inst, vrs, out| status(inst.get_real(vrs, out)),
        )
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
    // SAFETY: module contract.
    unsafe {
        get_values::<M, _>(
            fmu,
            c,
            refs("fmi2GetInteger", vr, nvr),
            value,
            |inst, vrs, out| status(inst.get_integer(vrs, out)),
        )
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
    // SAFETY: module contract.
    unsafe {
        get_values::<M, _>(
            fmu,
            c,
            refs("fmi2GetBoolean", vr, nvr),
            value,
            |inst, vrs, out| status(inst.get_boolean(vrs, out)),
        )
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
    // SAFETY: module contract.
    unsafe {
        get_values::<M, _>(
            fmu,
            c,
            refs("fmi2GetString", vr, nvr),
            value,
            |inst, vrs, out| status(inst.get_string(vrs, out)),
        )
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
    // SAFETY: module contract.
    unsafe {
        set_values::<M, _>(
            fmu,
            c,
            refs("fmi2SetReal", vr, nvr),
            value,
            |inst, vrs, values| status(inst.set_real(vrs, values)),
        )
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
    // SAFETY: module contract.
    unsafe {
        set_values::<M, _>(
            fmu,
            c,
            refs("fmi2SetInteger", vr, nvr),
            value,
            |inst, vrs, values| status(inst.set_integer(vrs, values)),
        )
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
    // SAFETY: module contract.
    unsafe {
        set_values::<M, _>(
            fmu,
            c,
            refs("fmi2SetBoolean", vr, nvr),
            value,
            |inst, vrs, values| status(inst.set_boolean(vrs, values)),
        )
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
    // SAFETY: module contract.
    unsafe {
        set_values::<M, _>(
            fmu,
            c,
            refs("fmi2SetString", vr, nvr),
            value,
            |inst, vrs, values| status(inst.set_string(vrs, &c_strs(values))),
        )
    }
}
