//! The C side of FMI 3.0 co-simulation: C types and one generic function per FMI 3.0
//! function that applies here. [`crate::export_fmu3!`] instantiates them for a model
//! under the `fmi3*` symbol names, and answers every other function of
//! `fmi3Functions.h` through [`not_provided`].
//!
//! Every function here, as on the FMI 2.0 side ([`crate::ffi`]):
//! - checks pointers for NULL before use and reports it through the logger;
//! - runs its body inside `catch_unwind`, so a panic becomes fmi3Fatal and never
//!   unwinds into the master;
//! - delegates all logic to the safe [`Instance`], the FMI 2.0 face's own, whose
//!   messages this face renames to FMI 3.0's functions on their way to the master
//!   ([`fmi3_message`]).
//!
//! # Safety (common to every `unsafe fn` here)
//! The caller is an FMI 3.0 importer and keeps the standard's contract: an instance
//! pointer is one returned by `fmi3InstantiateCoSimulation` of this library and not
//! yet freed, it is used by one thread at a time, and every array pointer is valid
//! for the count passed with it (`nValueReferences` references, `nValues` values).
//! Under that contract each dereference below is sound; NULL checks and a tag on
//! our instances turn common importer bugs into fmi3Error instead of undefined
//! behaviour. FMU-state pointers are only compared, never dereferenced.
#![allow(non_camel_case_types, non_snake_case, missing_docs)]

use std::ffi::{CStr, CString, c_char, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::calls::Function;
use super::description::TIME_VR;
use crate::ffi::Fmu;
use crate::instance::{Call, Instance, Logger, Status};
use crate::model::{FmuModel, VarType};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;
pub type fmi3Status = c_uint;
pub type fmi3DependencyKind = c_uint;
pub type fmi3IntervalQualifier = c_uint;

pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

const OK: fmi3Status = Status::Ok as fmi3Status;

/// What `fmi3Instance` points at; `repr(C)` puts the tag first, as on the FMI 2.0
/// side, so an instance of another FMU (or of the FMI 2.0 face) is refused.
#[repr(C)]
struct Component<M: FmuModel> {
    tag: u64,
    instance: Instance<M>,
}

/// The FMI 2.0 names the shared instance uses in its messages, and what an FMI 3.0
/// master called instead; the first matching entry wins, `fmi2` → `fmi3` last.
const RENAMES: &[(&str, &str)] = &[
    ("fmi2SetupExperiment", "fmi3EnterInitializationMode"),
    ("fmi2GetReal", "fmi3GetFloat64"),
    ("fmi2SetReal", "fmi3SetFloat64"),
    ("fmi2GetInteger", "fmi3GetInt32"),
    ("fmi2SetInteger", "fmi3SetInt32"),
    ("fmi2GetFMUstate", "fmi3GetFMUState"),
    ("fmi2SetFMUstate", "fmi3SetFMUState"),
    ("fmi2FreeFMUstate", "fmi3FreeFMUState"),
    ("fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize"),
    ("fmi2SerializeFMUstate", "fmi3SerializeFMUState"),
    ("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"),
    ("fmi2Instantiate", "fmi3InstantiateCoSimulation"),
    ("fmuResourceLocation", "resourcePath"),
    ("FMUstate", "FMUState"),
    ("a Real variable", "a Float64 variable"),
    ("a Integer variable", "an Int32 variable"),
    ("state StepComplete", "state StepMode"),
    (
        "state StepFailed",
        "state StepMode after a discarded step (terminateSimulation)",
    ),
    ("fmi2", "fmi3"),
];

/// `message` with the FMI 2.0 names of functions, statuses and arguments replaced by
/// FMI 3.0's, in one pass from left to right.
pub fn fmi3_message(message: &str) -> String {
    let mut out = String::with_capacity(message.len() + 16);
    let mut rest = message;
    'scan: while !rest.is_empty() {
        for (from, to) in RENAMES {
            if let Some(tail) = rest.strip_prefix(from) {
                out.push_str(to);
                rest = tail;
                continue 'scan;
            }
        }
        let mut chars = rest.chars();
        if let Some(ch) = chars.next() {
            out.push(ch);
        }
        rest = chars.as_str();
    }
    out
}

/// The importer's `logMessage` (none: nothing is logged). Messages go out as plain
/// text: FMI 3.0's logger takes no format string.
struct C3Logger {
    callback: fmi3LogMessageCallback,
    env: fmi3InstanceEnvironment,
}

fn c_string(s: &str) -> CString {
    // Interior NULs cannot cross the boundary; replace rather than drop the message.
    CString::new(s.replace('\0', "?")).unwrap_or_default()
}

impl Logger for C3Logger {
    fn log(&self, _name: &CStr, status: Status, category: &str, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        let (cat, msg) = (c_string(category), c_string(&fmi3_message(message)));
        // SAFETY: the importer gave us this callback and environment in
        // fmi3InstantiateCoSimulation and keeps them valid for the instance's
        // lifetime; both strings are NUL-terminated and outlive the call.
        unsafe { callback(self.env, status as fmi3Status, cat.as_ptr(), msg.as_ptr()) }
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

fn status(r: Result<(), Status>) -> fmi3Status {
    match r {
        Ok(()) => OK,
        Err(s) => s as fmi3Status,
    }
}

/// Resolve the instance pointer and run `f` on it, catching panics.
///
/// # Safety
/// `c` is NULL or a live instance of this library (module contract).
unsafe fn with_instance<M: FmuModel>(
    c: fmi3Instance,
    func: &'static str,
    fmu: Fmu,
    f: impl FnOnce(&mut Instance<M>) -> fmi3Status,
) -> fmi3Status {
    if c.is_null() {
        // No instance, so no logger to report through.
        return Status::Error as fmi3Status;
    }
    let comp = c.cast::<Component<M>>();
    // SAFETY: module contract: `c` came from fmi3InstantiateCoSimulation of this
    // library and is not used concurrently, so reading its tag is sound.
    if unsafe { (*comp).tag } != fmu.tag {
        return Status::Error as fmi3Status;
    }
    // SAFETY: as above; the exclusive borrow ends with the closure.
    let result = catch_unwind(AssertUnwindSafe(|| f(unsafe { &mut (*comp).instance })));
    match result {
        Ok(s) => s,
        Err(payload) => {
            let msg = panic_message(&*payload);
            // SAFETY: the borrow taken inside the closure ended with the unwind.
            unsafe { (*comp).instance.fatal(func, &msg) as fmi3Status }
        }
    }
}

/// A slice from a C array; NULL is fine for an empty array.
///
/// # Safety
/// `ptr` is valid for `n` elements or NULL (module contract).
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: module contract: valid for n elements.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// A mutable slice from a C array; NULL is fine for an empty array.
///
/// # Safety
/// `ptr` is valid for `n` elements or NULL (module contract).
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: module contract: valid for n elements and not aliased.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

fn null_arg(inst: &mut Instance<impl FmuModel>, func: &str, arg: &str) -> fmi3Status {
    inst.fail(func, &format!("{arg} is NULL")) as fmi3Status
}

/// Every variable of these FMUs is a scalar, so a call passes one value per
/// reference; anything else is refused before any array is read.
fn counts_differ(
    inst: &mut Instance<impl FmuModel>,
    func: &str,
    n_refs: usize,
    n_values: usize,
) -> fmi3Status {
    inst.fail(
        func,
        &format!(
            "nValues = {n_values} but nValueReferences = {n_refs}: every variable of this FMU \
             is a scalar, one value per reference"
        ),
    ) as fmi3Status
}

// ------------------------------------------------------------------------------
// Inquiry and instance lifetime

/// `fmi3GetVersion`.
pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3InstantiateCoSimulation`.
///
/// # Safety
/// Strings are NULL or NUL-terminated; `logMessage` with `instanceEnvironment` stays
/// valid for the instance's lifetime (module contract).
#[allow(clippy::too_many_arguments)] // the signature of fmi3InstantiateCoSimulation
pub unsafe fn instantiate_co_simulation<M: FmuModel>(
    fmu: Fmu,
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    _event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let body = || -> fmi3Instance {
        let clog = C3Logger {
            callback: log_message,
            env: instance_environment,
        };
        let string = |p: fmi3String| {
            // SAFETY: NULL or a NUL-terminated string (module contract).
            (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
        };
        let name: CString = string(instance_name)
            .map(CStr::to_owned)
            .unwrap_or_default();
        let refuse = |why: String| {
            clog.log(
                &name,
                Status::Error,
                "logStatusError",
                &format!("fmi3InstantiateCoSimulation: {why}"),
            );
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        match string(instantiation_token) {
            Some(g) if g.to_bytes() == fmu.guid.as_bytes() => {}
            Some(g) => {
                let g = g.to_string_lossy();
                return refuse(format!(
                    "instantiationToken {g} does not match this FMU's {}",
                    fmu.guid
                ));
            }
            None => return refuse("instantiationToken is NULL".into()),
        }
        if n_required_intermediate_variables > 0 {
            return refuse(format!(
                "{n_required_intermediate_variables} requiredIntermediateVariables: this FMU \
                 provides no intermediate update (providesIntermediateUpdate=\"false\")"
            ));
        }
        // eventModeUsed needs no refusal: the FMU never asks for event handling
        // (eventHandlingNeeded is always false), so Event Mode is never entered.
        let resources = string(resource_path).map(CStr::to_bytes);
        let instance =
            Instance::<M>::new(&name, Box::new(clog), logging_on).with_resource_location(resources);
        let comp = Box::new(Component {
            tag: fmu.tag,
            instance,
        });
        Box::into_raw(comp).cast()
    };
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`: this FMU
/// implements neither interface, so no instance, and the importer's logger says why.
///
/// # Safety
/// As [`instantiate_co_simulation`].
pub unsafe fn instantiate_other(
    func: &'static str,
    instance_name: fmi3String,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(|| {
        let clog = C3Logger {
            callback: log_message,
            env: instance_environment,
        };
        let name = if instance_name.is_null() {
            CString::default()
        } else {
            // SAFETY: a NUL-terminated string (module contract).
            unsafe { CStr::from_ptr(instance_name) }.to_owned()
        };
        clog.log(
            &name,
            Status::Error,
            "logStatusError",
            &format!(
                "{func}: this FMU implements co-simulation only (its description has no \
                 ModelExchange or ScheduledExecution element); use fmi3InstantiateCoSimulation"
            ),
        );
    });
    std::ptr::null_mut()
}

/// `fmi3FreeInstance`: NULL is ignored.
///
/// # Safety
/// `c` is NULL or a live instance (module contract); it is dangling afterwards.
pub unsafe fn free_instance<M: FmuModel>(fmu: Fmu, c: fmi3Instance) {
    if c.is_null() {
        return;
    }
    let comp = c.cast::<Component<M>>();
    // SAFETY: module contract.
    if unsafe { (*comp).tag } != fmu.tag {
        return;
    }
    // SAFETY: the box was created by `instantiate_co_simulation` and the importer
    // frees it once; the tag is cleared first so a double free is likely caught.
    let _ = catch_unwind(AssertUnwindSafe(|| unsafe {
        (*comp).tag = 0;
        drop(Box::from_raw(comp));
    }));
}

/// `fmi3SetDebugLogging`.
///
/// # Safety
/// Module contract; `categories` valid for `n` strings.
pub unsafe fn set_debug_logging<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    logging_on: fmi3Boolean,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    const F: &str = "fmi3SetDebugLogging";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            let Some(cats) = slice(categories, n) else {
                return null_arg(inst, F, "categories");
            };
            let mut names = Vec::with_capacity(n);
            for &p in cats {
                if p.is_null() {
                    return null_arg(inst, F, "a category");
                }
                names.push(CStr::from_ptr(p).to_string_lossy().into_owned());
            }
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            match inst.set_debug_logging(logging_on, &refs) {
                Ok(s) | Err(s) => s as fmi3Status,
            }
        })
    }
}

/// `fmi3EnterInitializationMode`: FMI 2.0's fmi2SetupExperiment and
/// fmi2EnterInitializationMode in one call (the tolerance is not used: the
/// integrators are fixed-step).
///
/// # Safety
/// Module contract.
pub unsafe fn enter_initialization_mode<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3EnterInitializationMode";
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            if let Err(s) =
                inst.setup_experiment(start_time, stop_time_defined.then_some(stop_time))
            {
                return s as fmi3Status;
            }
            status(inst.enter_initialization_mode())
        })
    }
}

/// `fmi3ExitInitializationMode`, `fmi3Terminate`, `fmi3Reset`.
///
/// # Safety
/// Module contract.
pub unsafe fn simple<M: FmuModel>(fmu: Fmu, c: fmi3Instance, f: Function) -> fmi3Status {
    let func = f.name();
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, func, fmu, |inst| match f {
            Function::ExitInitializationMode => match inst.exit_initialization_mode() {
                Ok(s) | Err(s) => s as fmi3Status,
            },
            Function::Terminate => status(inst.terminate()),
            Function::Reset => {
                inst.reset();
                OK
            }
            _ => inst.fail(func, "is not a function without arguments") as fmi3Status,
        })
    }
}

// ------------------------------------------------------------------------------
// Getting and setting variables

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

// ------------------------------------------------------------------------------
// FMU state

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

// ------------------------------------------------------------------------------
// Co-simulation

/// `fmi3DoStep`. Steps are never cut short and there are no events, so
/// `earlyReturn` and `eventHandlingNeeded` are false; a discarded step (the model
/// cannot go on from it) sets `terminateSimulation`, and `lastSuccessfulTime` is the
/// time up to which the step succeeded.
///
/// # Safety
/// Module contract; the four results are NULL or valid for writing one value.
#[allow(clippy::too_many_arguments)] // the signature of fmi3DoStep
pub unsafe fn do_step<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    current: fmi3Float64,
    h: fmi3Float64,
    _no_set_fmu_state_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3DoStep";
    // SAFETY: module contract; every result pointer is checked for NULL before the
    // step and written only afterwards.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            let results = [
                ("eventHandlingNeeded", event_handling_needed.is_null()),
                ("terminateSimulation", terminate_simulation.is_null()),
                ("earlyReturn", early_return.is_null()),
            ];
            if let Some((name, _)) = results.iter().find(|(_, null)| *null) {
                return null_arg(inst, F, name);
            }
            if last_successful_time.is_null() {
                return null_arg(inst, F, "lastSuccessfulTime");
            }
            let s = match inst.do_step(current, h) {
                Ok(s) | Err(s) => s,
            };
            match s {
                Status::Ok | Status::Warning => {
                    *event_handling_needed = false;
                    *terminate_simulation = false;
                    *early_return = false;
                    *last_successful_time = inst.time();
                }
                Status::Discard => {
                    *event_handling_needed = false;
                    *terminate_simulation = true;
                    *early_return = false;
                    *last_successful_time = inst.last_successful_time().unwrap_or(current);
                }
                _ => {}
            }
            s as fmi3Status
        })
    }
}

/// Every function this FMU does not provide: fmi3Error, saying why
/// ([`Function::why`]); the instance is then in the error state, as after any
/// fmi3Error.
///
/// # Safety
/// Module contract.
pub unsafe fn not_provided<M: FmuModel>(fmu: Fmu, c: fmi3Instance, f: Function) -> fmi3Status {
    let func = f.name();
    // SAFETY: module contract.
    unsafe { with_instance::<M>(c, func, fmu, |inst| inst.fail(func, f.why()) as fmi3Status) }
}
