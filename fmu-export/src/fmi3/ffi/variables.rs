//! fmi3Get*/fmi3Set* of the four types these FMUs have, time, and the types they do
//! not have. Each `unsafe fn` keeps the contract of [`super`].

use super::*;

/// `fmi3GetFloat64`; value reference [`TIME_VR`] is `time`.
///
/// # Safety
/// Module contract.
pub unsafe fn get_float64<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetFloat64";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if n_values != nvr {
                return counts_differ(inst, F, nvr, n_values);
            }
            let (Some(vrs), Some(out)) = (slice(vr, nvr), slice_mut(values, nvr)) else {
                return null_arg(inst, F, "valueReferences or values");
            };
            if !vrs.contains(&TIME_VR) {
                return status(inst.get_real(vrs, out));
            }
            // Time is the layer's, not in the model's table: one value at a time.
            for (i, &r) in vrs.iter().enumerate() {
                let result = if r == TIME_VR {
                    inst.check(Call::Get, F).map(|()| out[i] = inst.time())
                } else {
                    inst.get_real(&vrs[i..=i], &mut out[i..=i])
                };
                if let Err(s) = result {
                    return s as fmi3Status;
                }
            }
            OK
        })
    }
}

/// `fmi3SetFloat64`.
///
/// # Safety
/// Module contract.
pub unsafe fn set_float64<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetFloat64";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if n_values != nvr {
                return counts_differ(inst, F, nvr, n_values);
            }
            let (Some(vrs), Some(values)) = (slice(vr, nvr), slice(values, nvr)) else {
                return null_arg(inst, F, "valueReferences or values");
            };
            if vrs.contains(&TIME_VR) {
                return inst.fail(
                    F,
                    &format!(
                        "value reference {TIME_VR} is time, the independent variable, which \
                         the master advances with fmi3DoStep and cannot set"
                    ),
                ) as fmi3Status;
            }
            status(inst.set_real(vrs, values))
        })
    }
}

/// `fmi3GetInt32` (also Enumeration variables).
///
/// # Safety
/// Module contract.
pub unsafe fn get_int32<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetInt32";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if n_values != nvr {
                return counts_differ(inst, F, nvr, n_values);
            }
            match (slice(vr, nvr), slice_mut(values, nvr)) {
                (Some(vrs), Some(out)) => status(inst.get_integer(vrs, out)),
                _ => null_arg(inst, F, "valueReferences or values"),
            }
        })
    }
}

/// `fmi3SetInt32`.
///
/// # Safety
/// Module contract.
pub unsafe fn set_int32<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetInt32";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if n_values != nvr {
                return counts_differ(inst, F, nvr, n_values);
            }
            match (slice(vr, nvr), slice(values, nvr)) {
                (Some(vrs), Some(values)) => status(inst.set_integer(vrs, values)),
                _ => null_arg(inst, F, "valueReferences or values"),
            }
        })
    }
}

/// The Booleans one call converts on the stack; a longer call converts on the heap.
const BOOL_BATCH: usize = 64;

/// `fmi3GetBoolean`: the instance reads FMI 2.0 Booleans (0 or 1), converted here.
///
/// # Safety
/// Module contract.
pub unsafe fn get_boolean<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetBoolean";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if n_values != nvr {
                return counts_differ(inst, F, nvr, n_values);
            }
            let (Some(vrs), Some(out)) = (slice(vr, nvr), slice_mut(values, nvr)) else {
                return null_arg(inst, F, "valueReferences or values");
            };
            let mut stack = [0i32; BOOL_BATCH];
            let mut heap = Vec::new();
            let ints = if nvr <= BOOL_BATCH {
                &mut stack[..nvr]
            } else {
                heap.resize(nvr, 0);
                &mut heap[..]
            };
            let r = inst.get_boolean(vrs, ints);
            if r.is_ok() {
                for (o, &i) in out.iter_mut().zip(ints.iter()) {
                    *o = i != 0;
                }
            }
            status(r)
        })
    }
}

/// `fmi3SetBoolean`. The values are read as bytes: a C `bool` holding another value
/// than 0 or 1 would be undefined behaviour as a Rust `bool`; non-zero is true.
///
/// # Safety
/// Module contract.
pub unsafe fn set_boolean<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetBoolean";
    // SAFETY: module contract; `bool` and `u8` have the same size and alignment.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if n_values != nvr {
                return counts_differ(inst, F, nvr, n_values);
            }
            let (Some(vrs), Some(bytes)) = (slice(vr, nvr), slice(values.cast::<u8>(), nvr)) else {
                return null_arg(inst, F, "valueReferences or values");
            };
            let mut stack = [0i32; BOOL_BATCH];
            let mut heap = Vec::new();
            let ints = if nvr <= BOOL_BATCH {
                &mut stack[..nvr]
            } else {
                heap.resize(nvr, 0);
                &mut heap[..]
            };
            for (i, &b) in ints.iter_mut().zip(bytes) {
                *i = i32::from(b != 0);
            }
            status(inst.set_boolean(vrs, ints))
        })
    }
}

/// `fmi3GetString`: the strings stay valid until the next fmi3GetString or
/// fmi3FreeInstance, as on the FMI 2.0 side.
///
/// # Safety
/// Module contract.
pub unsafe fn get_string<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3String,
    n_values: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetString";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if n_values != nvr {
                return counts_differ(inst, F, nvr, n_values);
            }
            match (slice(vr, nvr), slice_mut(values, nvr)) {
                (Some(vrs), Some(out)) => status(inst.get_string(vrs, out)),
                _ => null_arg(inst, F, "valueReferences or values"),
            }
        })
    }
}

/// `fmi3SetString`: the model keeps its own copies.
///
/// # Safety
/// Module contract.
pub unsafe fn set_string<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3String,
    n_values: usize,
) -> fmi3Status {
    const F: &str = "fmi3SetString";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if n_values != nvr {
                return counts_differ(inst, F, nvr, n_values);
            }
            match (slice(vr, nvr), slice(values, nvr)) {
                (Some(vrs), Some(values)) => {
                    let texts: Vec<Option<&CStr>> = values
                        .iter()
                        // SAFETY: module contract: each pointer is NULL or a
                        // NUL-terminated string valid during the call; the model copies.
                        .map(|&p| (!p.is_null()).then(|| CStr::from_ptr(p)))
                        .collect();
                    status(inst.set_string(vrs, &texts))
                }
                _ => null_arg(inst, F, "valueReferences or values"),
            }
        })
    }
}

/// What a value reference names, for the message of a call of a type this FMU does
/// not have: `"site.latitude, a Float64"`, `"time"`, or `"unknown"`.
fn what_is<M: FmuModel>(vr: u32) -> String {
    if vr == TIME_VR {
        return "time, a Float64".into();
    }
    let vars = M::variables();
    match vars.binary_search_by_key(&vr, |v| v.vr) {
        Ok(i) => {
            let v = &vars[i];
            let ty = match v.ty {
                VarType::Real { .. } => "a Float64",
                VarType::Integer { .. } => "an Int32",
                VarType::Enumeration { .. } => "an Enumeration",
                VarType::Boolean { .. } => "a Boolean",
                VarType::String { .. } => "a String",
            };
            format!("{}, {ty}", v.name)
        }
        Err(_) => "not a variable of this FMU".into(),
    }
}

/// `fmi3Get*`/`fmi3Set*` of a type no variable of this FMU has (Float32, the other
/// integer types, Binary, Clock): fmi3Error, naming what the first reference is.
///
/// # Safety
/// Module contract; `vr` valid for `nvr` references or NULL.
pub unsafe fn absent_type<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    f: Function,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3Status {
    let func = f.name();
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, func, fmu, |inst| {
            let first = slice(vr, nvr).and_then(|v| v.first().copied());
            let detail = match first {
                Some(r) => format!(" (value reference {r} is {})", what_is::<M>(r)),
                None => String::new(),
            };
            inst.fail(func, &format!("{}{detail}", f.why())) as fmi3Status
        })
    }
}
