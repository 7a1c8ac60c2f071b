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
//!
//! By job, as on the FMI 2.0 side: this file the C types, the message renaming, the
//! importer's logger and the pointer handling; `lifetime`, `variables`, `fmu_state`
//! and `cosim` the functions.
#![allow(non_camel_case_types, non_snake_case, missing_docs)]

mod cosim;
mod fmu_state;
mod lifetime;
mod variables;

pub use cosim::*;
pub use fmu_state::*;
pub use lifetime::*;
pub use variables::*;

use std::ffi::{CStr, CString, c_char, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::calls::Function;
use super::description::TIME_VR;
// One component layout, pointer check, panic guard and C-array views for both faces.
use crate::ffi::{
    Component, Fmu, Refs, c_strs, get_values, null_arg, set_values, slice, status, with_instance,
};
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
