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
//!
//! By job: this file the C types, the master's logger and the shared pointer
//! handling (`with_instance`, the slices); `lifetime` inquiry, instantiation and
//! the calls without arguments, `variables` fmi2Get*/fmi2Set*, `fmu_state` the FMU
//! states, `cosim` fmi2DoStep, the status queries and the capabilities declared
//! false. Each `unsafe fn` there keeps this contract.
#![allow(non_camel_case_types, non_snake_case, missing_docs)]

mod cosim;
mod fmu_state;
mod lifetime;
mod variables;

pub use cosim::*;
pub use fmu_state::*;
pub use lifetime::*;
pub use variables::*;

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

/// What `fmi2Component` (and `fmi3Instance`) points at. `repr(C)` puts the tag first
/// whatever `M` is, so that checking the tag of a component of another FMU, or of the
/// other standard's face (a master that mixes up its pointers), reads inside that
/// component's allocation.
#[repr(C)]
pub(crate) struct Component<M: FmuModel> {
    pub(crate) tag: u64,
    pub(crate) instance: Instance<M>,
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

pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

pub(crate) fn status(r: Result<(), Status>) -> fmi2Status {
    match r {
        Ok(()) => Status::Ok as fmi2Status,
        Err(s) => s as fmi2Status,
    }
}

/// Resolve the component pointer and run `f` on the instance, catching panics (for
/// both faces: `fmi2Status` and `fmi3Status` are the same `c_uint`, and the handles
/// the same pointer).
///
/// # Safety
/// `c` is NULL or a live component of this library (module contract).
pub(crate) unsafe fn with_instance<M: FmuModel>(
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
    // SAFETY: module contract: `c` came from fmi2Instantiate (or
    // fmi3InstantiateCoSimulation) of this library and is not used concurrently, so
    // reading its tag is sound.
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
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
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
pub(crate) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: module contract: valid for n elements and not aliased.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

pub(crate) fn null_arg(inst: &mut Instance<impl FmuModel>, func: &str, arg: &str) -> fmi2Status {
    inst.fail(func, &format!("{arg} is NULL")) as fmi2Status
}

/// A get or set call's value references as the master passed them (both faces).
pub(crate) struct Refs {
    /// The FMI function, for messages.
    pub(crate) func: &'static str,
    /// How the call's two arrays are named when one is NULL.
    pub(crate) names: &'static str,
    pub(crate) vr: *const c_uint,
    pub(crate) nvr: usize,
    /// FMI 3.0's nValues (FMI 2.0 has no such count).
    pub(crate) n_values: Option<usize>,
}

impl Refs {
    /// Every variable of these FMUs is a scalar, so an FMI 3.0 call passes one value
    /// per reference; anything else is refused before any array is read.
    fn counts_differ(&self, inst: &mut Instance<impl FmuModel>) -> Option<fmi2Status> {
        let n_values = self.n_values.filter(|&n| n != self.nvr)?;
        let message = format!(
            "nValues = {n_values} but nValueReferences = {}: every variable of this FMU is \
             a scalar, one value per reference",
            self.nvr
        );
        Some(inst.fail(self.func, &message) as fmi2Status)
    }
}

/// The shape of every getter of both faces: the instance, the counts, both arrays
/// non-NULL, then `get` on them.
///
/// # Safety
/// Module contract: `c` is NULL or live, `refs.vr` and `values` are NULL or valid for
/// `refs.nvr` elements.
pub(crate) unsafe fn get_values<M: FmuModel, T>(
    fmu: Fmu,
    c: fmi2Component,
    refs: Refs,
    values: *mut T,
    get: impl FnOnce(&mut Instance<M>, &[c_uint], &mut [T]) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: module contract, as above.
    unsafe {
        with_instance::<M>(c, refs.func, fmu, |inst| {
            if let Some(s) = refs.counts_differ(inst) {
                return s;
            }
            match (slice(refs.vr, refs.nvr), slice_mut(values, refs.nvr)) {
                (Some(vrs), Some(out)) => get(inst, vrs, out),
                _ => null_arg(inst, refs.func, refs.names),
            }
        })
    }
}

/// [`get_values`] for the setters: `set` on the references and the values.
///
/// # Safety
/// As [`get_values`].
pub(crate) unsafe fn set_values<M: FmuModel, T>(
    fmu: Fmu,
    c: fmi2Component,
    refs: Refs,
    values: *const T,
    set: impl FnOnce(&mut Instance<M>, &[c_uint], &[T]) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: module contract, as above.
    unsafe {
        with_instance::<M>(c, refs.func, fmu, |inst| {
            if let Some(s) = refs.counts_differ(inst) {
                return s;
            }
            match (slice(refs.vr, refs.nvr), slice(values, refs.nvr)) {
                (Some(vrs), Some(values)) => set(inst, vrs, values),
                _ => null_arg(inst, refs.func, refs.names),
            }
        })
    }
}

/// The strings a setter passes, borrowed for the call (the model copies them).
///
/// # Safety
/// Module contract: each pointer is NULL or a NUL-terminated string valid during the
/// call.
pub(crate) unsafe fn c_strs<'a>(ptrs: &[*const c_char]) -> Vec<Option<&'a CStr>> {
    ptrs.iter()
        // SAFETY: as above.
        .map(|&p| (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }))
        .collect()
}
