//! fmi3Get*/fmi3Set* of the four types these FMUs have, time, and the types they do
//! not have. Each `unsafe fn` keeps the contract of [`super`].

use super::*;

/// An FMI 3.0 call's references and its count of values.
fn refs(func: &'static str, vr: *const fmi3ValueReference, nvr: usize, n_values: usize) -> Refs {
    Refs {
        func,
        names: "valueReferences or values",
        vr,
        nvr,
        n_values: Some(n_values),
    }
}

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
        get_values::<M, _>(
            fmu,
            c,
            refs(F, vr, nvr, n_values),
            values,
            |inst, vrs, out| {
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
            },
        )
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
        set_values::<M, _>(
            fmu,
            c,
            refs(F, vr, nvr, n_values),
            values,
            |inst, vrs, values| {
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
            },
        )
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
    let refs = refs("fmi3GetInt32", vr, nvr, n_values);
    // SAFETY: module contract.
    unsafe {
        get_values::<M, _>(fmu, c, refs, values, |inst, vrs, out| {
            status(inst.get_integer(vrs, out))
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
    let refs = refs("fmi3SetInt32", vr, nvr, n_values);
    // SAFETY: module contract.
    unsafe {
        set_values::<M, _>(fmu, c, refs, values, |inst, vrs, values| {
            status(inst.set_integer(vrs, values))
        })
    }
}

/// The Booleans one call converts on the stack; a longer call converts on the heap.
const BOOL_BATCH: usize = 64;

/// `f` on `n` zeroed FMI 2.0 Booleans (the instance's representation), on the stack
/// for a short call.
fn with_ints(n: usize, f: impl FnOnce(&mut [i32]) -> fmi3Status) -> fmi3Status {
    let mut stack = [0i32; BOOL_BATCH];
    let mut heap = Vec::new();
    f(if n <= BOOL_BATCH {
        &mut stack[..n]
    } else {
        heap.resize(n, 0);
        &mut heap[..]
    })
}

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
    let refs = refs("fmi3GetBoolean", vr, nvr, n_values);
    // SAFETY: module contract.
    unsafe {
        get_values::<M, _>(fmu, c, refs, values, |inst, vrs, out| {
            with_ints(nvr, |ints| {
                let r = inst.get_boolean(vrs, ints);
                if r.is_ok() {
                    for (o, &i) in out.iter_mut().zip(ints.iter()) {
                        *o = i != 0;
                    }
                }
                status(r)
            })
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
    let refs = refs("fmi3SetBoolean", vr, nvr, n_values);
    // SAFETY: module contract; `bool` and `u8` have the same size and alignment.
    unsafe {
        set_values::<M, _>(fmu, c, refs, values.cast::<u8>(), |inst, vrs, bytes| {
            with_ints(nvr, |ints| {
                for (i, &b) in ints.iter_mut().zip(bytes) {
                    *i = i32::from(b != 0);
                }
                status(inst.set_boolean(vrs, ints))
            })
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
    let refs = refs("fmi3GetString", vr, nvr, n_values);
    // SAFETY: module contract.
    unsafe {
        get_values::<M, _>(fmu, c, refs, values, |inst, vrs, out| {
            status(inst.get_string(vrs, out))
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
    let refs = refs("fmi3SetString", vr, nvr, n_values);
    // SAFETY: module contract.
    unsafe {
        set_values::<M, _>(fmu, c, refs, values, |inst, vrs, values| {
            status(inst.set_string(vrs, &c_strs(values)))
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
