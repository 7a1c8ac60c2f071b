//! The C side of the FMI 2.0 co-simulation interface: C types and one generic
//! function per FMI function. [`crate::export_fmu!`] instantiates them for a model
//! under the `fmi2*` symbol names.
//!
//! Every function here:
//! - checks pointers for NULL before use and reports it through the logger;
//! - runs its body inside `catch_unwind`, so a panic becomes fmi2Fatal and never
//!   unwinds into the master;
//! - delegates all logic to the safe [`Instance`].
//!
//! # Safety (common to every `unsafe fn` here)
//! The caller is an FMI 2.0 master and keeps the standard's contract: a component
//! pointer is one returned by `fmi2Instantiate` of this library and not yet freed,
//! it is used by one thread at a time, and every array pointer is valid for the
//! count passed with it. Under that contract each dereference below is sound; the
//! remaining checks (NULL, a magic tag on our components) turn common master bugs
//! into fmi2Error instead of undefined behaviour. FMU-state pointers are never
//! dereferenced at all: an instance only compares them with the addresses of the
//! states it handed out (see [`Instance::set_state`]).
#![allow(non_camel_case_types, non_snake_case, missing_docs)]

use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::instance::{Call, Instance, Logger, State, Status};
use crate::model::FmuModel;

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;
pub type fmi2Status = c_uint;
pub type fmi2Type = c_uint;
pub type fmi2StatusKind = c_uint;

/// `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: fmi2Type = 1;
/// `fmi2DoStepStatus`, `fmi2PendingStatus`, `fmi2LastSuccessfulTime`, `fmi2Terminated`.
pub const FMI2_DO_STEP_STATUS: fmi2StatusKind = 0;
pub const FMI2_PENDING_STATUS: fmi2StatusKind = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
pub const FMI2_TERMINATED: fmi2StatusKind = 3;

pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// What the C functions know about their model: its GUID and the tag derived from it.
/// Built once per library by [`crate::export_fmu!`] (and once per test harness), so no
/// call hashes anything.
#[derive(Debug, Clone, Copy)]
pub struct Fmu {
    /// The GUID of the model description.
    pub guid: &'static str,
    /// Our components start with this tag, so that a component of another FMU is
    /// refused.
    pub tag: u64,
}

impl Fmu {
    /// The GUID and its tag.
    pub fn new(guid: &'static str) -> Self {
        Self {
            guid,
            tag: model_description::fnv1a_128(guid.as_bytes()) as u64,
        }
    }
}

/// What `fmi2Component` points at. `repr(C)` puts the tag first whatever `M` is, so
/// that checking the tag of a component of the other FMU (a master that mixes up its
/// pointers) reads inside that component's allocation.
#[repr(C)]
struct Component<M: FmuModel> {
    tag: u64,
    instance: Instance<M>,
}

/// The master's logger. Messages always go out as `"%s"` plus the text, never as a
/// format string.
struct CLogger {
    logger: unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
    env: fmi2ComponentEnvironment,
}

fn c_string(s: &str) -> CString {
    // Interior NULs cannot cross the boundary; replace rather than drop the message.
    CString::new(s.replace('\0', "?")).unwrap_or_default()
}

impl Logger for CLogger {
    fn log(&self, name: &CStr, status: Status, category: &str, message: &str) {
        let (cat, msg) = (c_string(category), c_string(message));
        // SAFETY: the master gave us this logger and environment in fmi2Instantiate and
        // keeps them valid for the instance's lifetime; all strings are NUL-terminated
        // and outlive the call.
        unsafe {
            (self.logger)(
                self.env,
                name.as_ptr(),
                status as fmi2Status,
                cat.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            )
        }
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

fn status(r: Result<(), Status>) -> fmi2Status {
    match r {
        Ok(()) => Status::Ok as fmi2Status,
        Err(s) => s as fmi2Status,
    }
}

/// Resolve the component pointer and run `f` on the instance, catching panics.
///
/// # Safety
/// `c` is NULL or a live component of this library (module contract).
unsafe fn with_instance<M: FmuModel>(
    c: fmi2Component,
    func: &'static str,
    fmu: Fmu,
    f: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi2Status {
    if c.is_null() {
        // No instance, so no logger to report through.
        return Status::Error as fmi2Status;
    }
    let comp = c.cast::<Component<M>>();
    // SAFETY: module contract: `c` came from fmi2Instantiate of this library and is
    // not used concurrently, so reading its tag is sound.
    if unsafe { (*comp).tag } != fmu.tag {
        return Status::Error as fmi2Status;
    }
    // SAFETY: as above; the exclusive borrow ends with the closure.
    let result = catch_unwind(AssertUnwindSafe(|| f(unsafe { &mut (*comp).instance })));
    match result {
        Ok(s) => s,
        Err(payload) => {
            let msg = panic_message(&*payload);
            // SAFETY: the borrow taken inside the closure ended with the unwind.
            unsafe { (*comp).instance.fatal(func, &msg) as fmi2Status }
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

fn null_arg(inst: &mut Instance<impl FmuModel>, func: &str, arg: &str) -> fmi2Status {
    inst.fail(func, &format!("{arg} is NULL")) as fmi2Status
}

// ------------------------------------------------------------------------------
// Inquiry and instance lifetime

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`.
///
/// # Safety
/// Pointers are NULL or valid NUL-terminated strings / a valid callback struct that
/// outlives the instance (module contract).
#[allow(clippy::too_many_arguments)] // the signature of fmi2Instantiate, plus the GUID
pub unsafe fn instantiate<M: FmuModel>(
    fmu: Fmu,
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let body = || -> fmi2Component {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: checked non-NULL; module contract says it is valid.
        let functions = unsafe { &*functions };
        let Some(logger) = functions.logger else {
            return std::ptr::null_mut();
        };
        let clog = CLogger {
            logger,
            env: functions.componentEnvironment,
        };
        let string = |p: fmi2String| {
            // SAFETY: NULL or a NUL-terminated string (module contract).
            (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
        };
        // Kept byte for byte: a name need not be UTF-8, and the master gets it back
        // in every log message as it gave it.
        let name: CString = string(instance_name)
            .map(CStr::to_owned)
            .unwrap_or_default();
        let refuse = |why: String| {
            clog.log(
                &name,
                Status::Error,
                "logStatusError",
                &format!("fmi2Instantiate: {why}"),
            );
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return refuse(format!(
                "fmuType = {fmu_type}: this FMU supports co-simulation (fmi2CoSimulation = 1) only"
            ));
        }
        match string(fmu_guid) {
            Some(g) if g.to_bytes() == fmu.guid.as_bytes() => {}
            Some(g) => {
                let g = g.to_string_lossy();
                return refuse(format!("GUID {g} does not match this FMU's {}", fmu.guid));
            }
            None => return refuse("fmuGUID is NULL".into()),
        }
        // Decoded now, kept with the reason if there is no folder: only a model that
        // needs one fails, and its message then says what is wrong.
        let resources = string(resource_location).map(CStr::to_bytes);
        let instance = Instance::<M>::new(&name, Box::new(clog), logging_on != 0)
            .with_resource_location(resources);
        let comp = Box::new(Component {
            tag: fmu.tag,
            instance,
        });
        Box::into_raw(comp).cast()
    };
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`: NULL is ignored.
///
/// # Safety
/// `c` is NULL or a live component (module contract); it is dangling afterwards.
pub unsafe fn free_instance<M: FmuModel>(fmu: Fmu, c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let comp = c.cast::<Component<M>>();
    // SAFETY: module contract.
    if unsafe { (*comp).tag } != fmu.tag {
        return;
    }
    // SAFETY: the box was created by `instantiate` and the master frees it once.
    // Clear the tag first so that a double free of the same pointer is more likely
    // to be caught by the tag check than to corrupt memory. Dropping the instance
    // frees every FMU state it still holds for the master.
    let _ = catch_unwind(AssertUnwindSafe(|| unsafe {
        (*comp).tag = 0;
        drop(Box::from_raw(comp));
    }));
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// Module contract; `categories` valid for `n` strings.
pub unsafe fn set_debug_logging<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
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
            match inst.set_debug_logging(logging_on != 0, &refs) {
                Ok(s) | Err(s) => s as fmi2Status,
            }
        })
    }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// Module contract.
pub unsafe fn setup_experiment<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, "fmi2SetupExperiment", fmu, |inst| {
            status(inst.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time)))
        })
    }
}

/// `fmi2EnterInitializationMode`, `fmi2ExitInitializationMode`, `fmi2Terminate`,
/// `fmi2Reset`: no arguments beyond the component.
///
/// # Safety
/// Module contract.
pub unsafe fn simple<M: FmuModel>(fmu: Fmu, c: fmi2Component, call: SimpleCall) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, call.name(), fmu, |inst| match call {
            SimpleCall::EnterInitializationMode => status(inst.enter_initialization_mode()),
            SimpleCall::ExitInitializationMode => match inst.exit_initialization_mode() {
                Ok(s) | Err(s) => s as fmi2Status,
            },
            SimpleCall::Terminate => status(inst.terminate()),
            SimpleCall::Reset => {
                inst.reset();
                Status::Ok as fmi2Status
            }
        })
    }
}

/// The calls served by [`simple`].
#[derive(Debug, Clone, Copy)]
pub enum SimpleCall {
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
}

impl SimpleCall {
    fn name(self) -> &'static str {
        match self {
            SimpleCall::EnterInitializationMode => "fmi2EnterInitializationMode",
            SimpleCall::ExitInitializationMode => "fmi2ExitInitializationMode",
            SimpleCall::Terminate => "fmi2Terminate",
            SimpleCall::Reset => "fmi2Reset",
        }
    }
}

// ------------------------------------------------------------------------------
// Getting and setting variables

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

// ------------------------------------------------------------------------------
// FMU state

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

// ------------------------------------------------------------------------------
// Capabilities declared false: exported, refuse with a message

/// `fmi2GetDirectionalDerivative`, `fmi2SetRealInputDerivatives`,
/// `fmi2GetRealOutputDerivatives`, `fmi2CancelStep`: not provided.
///
/// # Safety
/// Module contract.
pub unsafe fn not_provided<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    call: Call,
    why: &'static str,
) -> fmi2Status {
    let func = call.name("");
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, func, fmu, |inst| {
            if let Err(s) = inst.check(call, func) {
                return s as fmi2Status;
            }
            inst.fail(func, why) as fmi2Status
        })
    }
}

// ------------------------------------------------------------------------------
// Co-simulation

/// `fmi2DoStep`.
///
/// # Safety
/// Module contract.
pub unsafe fn do_step<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    current: fmi2Real,
    h: fmi2Real,
    _no_set_fmu_state_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, "fmi2DoStep", fmu, |inst| {
            match inst.do_step(current, h) {
                Ok(s) | Err(s) => s as fmi2Status,
            }
        })
    }
}

/// `fmi2GetStatus`, `fmi2GetRealStatus`, `fmi2GetIntegerStatus`,
/// `fmi2GetBooleanStatus`, `fmi2GetStringStatus`.
///
/// # Safety
/// Module contract; `value` valid for one element of the kind's type.
pub unsafe fn get_status<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    func: &'static str,
    kind: fmi2StatusKind,
    value: StatusOut,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, func, fmu, |inst| {
            if let Err(s) = inst.check(Call::GetStatus, func) {
                return s as fmi2Status;
            }
            match (kind, value) {
                (FMI2_LAST_SUCCESSFUL_TIME, StatusOut::Real(p)) if !p.is_null() => {
                    match inst.last_successful_time() {
                        Ok(t) => {
                            *p = t;
                            Status::Ok as fmi2Status
                        }
                        Err(s) => s as fmi2Status,
                    }
                }
                (FMI2_TERMINATED, StatusOut::Boolean(p)) if !p.is_null() => {
                    match inst.terminated() {
                        Ok(t) => {
                            *p = fmi2Boolean::from(t);
                            Status::Ok as fmi2Status
                        }
                        Err(s) => s as fmi2Status,
                    }
                }
                (FMI2_DO_STEP_STATUS, StatusOut::Status(p)) if !p.is_null() => {
                    // Steps are synchronous: the last one has completed.
                    *p = if inst.state() == State::StepFailed {
                        Status::Discard as fmi2Status
                    } else {
                        Status::Ok as fmi2Status
                    };
                    Status::Ok as fmi2Status
                }
                (_, v) if v.is_null() => null_arg(inst, func, "value"),
                _ => inst.status_not_available(func, kind) as fmi2Status,
            }
        })
    }
}

/// Where a status query writes its answer.
#[derive(Clone, Copy)]
pub enum StatusOut {
    Status(*mut fmi2Status),
    Real(*mut fmi2Real),
    Integer(*mut fmi2Integer),
    Boolean(*mut fmi2Boolean),
    String(*mut fmi2String),
}

impl StatusOut {
    fn is_null(self) -> bool {
        match self {
            StatusOut::Status(p) => p.is_null(),
            StatusOut::Real(p) => p.is_null(),
            StatusOut::Integer(p) => p.is_null(),
            StatusOut::Boolean(p) => p.is_null(),
            StatusOut::String(p) => p.is_null(),
        }
    }
}
