//! Raw access to the packaged FMUs' C functions, for the abuse tests: the shared
//! library loaded through the `fmi` crate's importer (its bindgen bindings of the
//! official headers), instances driven call by call with any arguments, and the
//! FMUs' log messages captured per instance name (the `fmi` crate's C logger shim
//! formats them and forwards them to the `log` crate).
#![allow(dead_code)] // each test binary uses a different part

use std::collections::{HashMap, HashSet};
use std::ffi::{CString, c_char, c_void};
use std::sync::{Mutex, Once};

use fmi::fmi2::binding as b;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::traits::FmiImport;

pub use b::{fmi2Component, fmi2FMUstate, fmi2Status};

pub const OK: fmi2Status = 0;
pub const WARNING: fmi2Status = 1;
pub const DISCARD: fmi2Status = 2;
pub const ERROR: fmi2Status = 3;
pub const FATAL: fmi2Status = 4;

pub const T0: f64 = 28800.0;
pub const T1: f64 = 64800.0;

// ---------------------------------------------------------------------------------
// Log capture

/// One message as the master's logger received it.
#[derive(Debug, Clone)]
pub struct Record {
    /// `log::Level::Error` for fmi2Error and fmi2Fatal, `Trace` for fmi2Discard,
    /// `Warn` for fmi2Warning, `Info` for fmi2OK (the fmi crate's mapping).
    pub level: log::Level,
    pub message: String,
}

struct Capture;

/// Messages per watched instance name. Unwatched instances (the long runs of the
/// `fmi` crate master, which log every step in `logAll`) are not kept.
static RECORDS: Mutex<Option<HashMap<String, Vec<Record>>>> = Mutex::new(None);
static WATCHED: Mutex<Option<HashSet<String>>> = Mutex::new(None);

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, r: &log::Record) {
        let target = r.target();
        let watched = WATCHED
            .lock()
            .unwrap()
            .as_ref()
            .is_some_and(|w| w.contains(target));
        if watched {
            RECORDS
                .lock()
                .unwrap()
                .get_or_insert_with(HashMap::new)
                .entry(target.to_owned())
                .or_default()
                .push(Record {
                    level: r.level(),
                    message: r.args().to_string(),
                });
        }
    }

    fn flush(&self) {}
}

fn install_logger() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        log::set_logger(&Capture).expect("no other logger in the test binary");
        log::set_max_level(log::LevelFilter::Trace);
    });
}

/// Keep the messages of instance `name` from now on.
pub fn watch(name: &str) {
    install_logger();
    WATCHED
        .lock()
        .unwrap()
        .get_or_insert_with(HashSet::new)
        .insert(name.to_owned());
}

/// The messages instance `name` has logged since it was watched or last cleared.
pub fn messages(name: &str) -> Vec<Record> {
    RECORDS
        .lock()
        .unwrap()
        .as_ref()
        .and_then(|m| m.get(name).cloned())
        .unwrap_or_default()
}

/// Forget the messages of instance `name`.
pub fn clear(name: &str) {
    if let Some(m) = RECORDS.lock().unwrap().as_mut() {
        m.remove(name);
    }
}

/// Drop every captured message and watched name (so that a leak checker sees the
/// capture's own memory freed).
pub fn forget_all() {
    *RECORDS.lock().unwrap() = None;
    *WATCHED.lock().unwrap() = None;
}

/// The error messages of instance `name`.
pub fn errors(name: &str) -> Vec<String> {
    messages(name)
        .into_iter()
        .filter(|r| r.level == log::Level::Error)
        .map(|r| r.message)
        .collect()
}

// ---------------------------------------------------------------------------------
// The library

/// A packaged FMU, unpacked, with its shared library loaded.
pub struct Lib {
    _import: Fmi2Import,
    pub b: b::Fmi2Binding,
    pub model: &'static str,
    pub guid: String,
    guid_c: CString,
    vrs: HashMap<String, u32>,
    /// Value references of every Real output, in description order.
    pub real_outputs: Vec<u32>,
    /// Names of `real_outputs`.
    pub real_output_names: Vec<String>,
}

// SAFETY: the binding is a table of function pointers into a library that stays
// loaded for the `Lib`'s lifetime; the FMUs have no global mutable state (FMI.md
// item 24), and every instance is used by one thread at a time.
unsafe impl Sync for Lib {}
unsafe impl Send for Lib {}

impl Lib {
    /// Load `target/fmu/<model>.fmu`.
    pub fn load(model: &'static str) -> Self {
        install_logger();
        let path = cosim::fmu_dir().join(format!("{model}.fmu"));
        let import = fmi::import::from_path::<Fmi2Import>(&path).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (run `cargo run --release -p build-fmu`)",
                path.display()
            )
        });
        let binding = import.binding(model).expect("load the shared library");
        let md = import.model_description();
        let guid = md.guid.clone();
        let mut vrs = HashMap::new();
        let (mut real_outputs, mut real_output_names) = (Vec::new(), Vec::new());
        for v in &md.model_variables.variables {
            vrs.insert(v.name.clone(), v.value_reference);
            if v.causality == Causality::Output && matches!(v.elem, ScalarVariableElement::Real(_))
            {
                real_outputs.push(v.value_reference);
                real_output_names.push(v.name.clone());
            }
        }
        Self {
            _import: import,
            b: binding,
            model,
            guid_c: CString::new(guid.clone()).unwrap(),
            guid,
            vrs,
            real_outputs,
            real_output_names,
        }
    }

    /// Value reference of a variable by name.
    pub fn vr(&self, name: &str) -> u32 {
        *self
            .vrs
            .get(name)
            .unwrap_or_else(|| panic!("{}: no variable {name:?}", self.model))
    }

    /// The callbacks every instance of these tests uses: the `fmi` crate's C logger
    /// shim, no memory functions (canNotUseMemoryManagementFunctions).
    pub fn callbacks() -> Box<b::fmi2CallbackFunctions> {
        Box::new(b::fmi2CallbackFunctions {
            logger: Some(b::logger::callback_logger_handler),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        })
    }

    /// `fmi2Instantiate` with arbitrary arguments (`None` passes NULL).
    pub fn raw_instantiate(
        &self,
        name: Option<&str>,
        fmu_type: b::fmi2Type,
        guid: Option<&str>,
        resource: Option<&str>,
        callbacks: Option<&b::fmi2CallbackFunctions>,
        logging_on: bool,
    ) -> fmi2Component {
        let name = name.map(|n| CString::new(n).unwrap());
        let guid = guid.map(|g| CString::new(g).unwrap());
        let resource = resource.map(|r| CString::new(r).unwrap());
        let p = |s: &Option<CString>| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr());
        // SAFETY: every pointer is NULL or valid for the call; the callbacks outlive
        // the instance (the caller keeps them).
        unsafe {
            self.b.fmi2Instantiate(
                p(&name),
                fmu_type,
                p(&guid),
                p(&resource),
                callbacks.map_or(std::ptr::null(), |c| c as *const _),
                0,
                i32::from(logging_on),
            )
        }
    }

    /// A co-simulation instance named `name`, logging on; its messages are captured.
    pub fn instantiate(&self, name: &str) -> Comp<'_> {
        self.instantiate_with(name, true)
    }

    /// A co-simulation instance with logging off (errors are still reported), for
    /// long runs: with logging on the FMU traces every step.
    pub fn instantiate_quiet(&self, name: &str) -> Comp<'_> {
        self.instantiate_with(name, false)
    }

    fn instantiate_with(&self, name: &str, logging_on: bool) -> Comp<'_> {
        watch(name);
        clear(name);
        let callbacks = Self::callbacks();
        let c = self.raw_instantiate(
            Some(name),
            b::fmi2Type_fmi2CoSimulation,
            Some(&self.guid),
            None,
            Some(&callbacks),
            logging_on,
        );
        assert!(
            !c.is_null(),
            "{name}: fmi2Instantiate refused: {:?}",
            messages(name)
        );
        Comp {
            lib: self,
            c,
            name: name.to_owned(),
            _callbacks: callbacks,
        }
    }

    pub fn guid_ptr(&self) -> *const c_char {
        self.guid_c.as_ptr()
    }
}

/// One instance, freed on drop.
pub struct Comp<'a> {
    pub lib: &'a Lib,
    pub c: fmi2Component,
    pub name: String,
    _callbacks: Box<b::fmi2CallbackFunctions>,
}

impl Drop for Comp<'_> {
    fn drop(&mut self) {
        // SAFETY: created by this library's fmi2Instantiate, freed once.
        unsafe { self.lib.b.fmi2FreeInstance(self.c) }
    }
}

// The wrappers below pass valid pointers for the given lengths; the component is
// live until drop. That is the whole safety argument of every `unsafe` block.
impl Comp<'_> {
    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            self.lib.b.fmi2SetupExperiment(
                self.c,
                0,
                0.0,
                start,
                i32::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter_init(&self) -> fmi2Status {
        unsafe { self.lib.b.fmi2EnterInitializationMode(self.c) }
    }
    pub fn exit_init(&self) -> fmi2Status {
        unsafe { self.lib.b.fmi2ExitInitializationMode(self.c) }
    }
    pub fn terminate(&self) -> fmi2Status {
        unsafe { self.lib.b.fmi2Terminate(self.c) }
    }
    pub fn reset(&self) -> fmi2Status {
        unsafe { self.lib.b.fmi2Reset(self.c) }
    }
    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { self.lib.b.fmi2DoStep(self.c, t, h, 1) }
    }
    /// Setup (with stop time), enter and exit initialization; panics on failure.
    pub fn init(&self, start: f64, stop: Option<f64>) {
        for (what, s) in [
            ("setup", self.setup(start, stop)),
            ("enter", self.enter_init()),
            ("exit", self.exit_init()),
        ] {
            assert_eq!(s, OK, "{}: {what}: {:?}", self.name, messages(&self.name));
        }
    }
    pub fn get_real(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        let s = unsafe {
            self.lib
                .b
                .fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        (s, v)
    }
    pub fn get_integer(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut v = vec![i32::MIN; vrs.len()];
        let s = unsafe {
            self.lib
                .b
                .fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        (s, v)
    }
    pub fn get_boolean(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut v = vec![-1; vrs.len()];
        let s = unsafe {
            self.lib
                .b
                .fmi2GetBoolean(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        (s, v)
    }
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe {
            self.lib
                .b
                .fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }
    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe {
            self.lib
                .b
                .fmi2SetInteger(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }
    pub fn get_state(&self) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe { self.lib.b.fmi2GetFMUstate(self.c, &mut s) };
        (st, s)
    }
    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        unsafe { self.lib.b.fmi2SetFMUstate(self.c, s) }
    }
    pub fn free_state(&self, s: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { self.lib.b.fmi2FreeFMUstate(self.c, s) }
    }
    pub fn serialize(&self, s: fmi2FMUstate) -> (fmi2Status, Vec<u8>) {
        let mut n = 0usize;
        let st = unsafe { self.lib.b.fmi2SerializedFMUstateSize(self.c, s, &mut n) };
        if st != OK {
            return (st, Vec::new());
        }
        let mut buf = vec![0u8; n];
        let st = unsafe {
            self.lib
                .b
                .fmi2SerializeFMUstate(self.c, s, buf.as_mut_ptr().cast(), n)
        };
        (st, buf)
    }
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe {
            self.lib
                .b
                .fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        };
        (st, s)
    }
    pub fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        let s = unsafe {
            self.lib
                .b
                .fmi2GetRealStatus(self.c, b::fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
        };
        (s, t)
    }
    pub fn terminated(&self) -> (fmi2Status, bool) {
        let mut v = -1;
        let s = unsafe {
            self.lib
                .b
                .fmi2GetBooleanStatus(self.c, b::fmi2StatusKind_fmi2Terminated, &mut v)
        };
        (s, v != 0)
    }
    /// Every Real output, as bits (for bit-for-bit comparisons).
    pub fn output_bits(&self) -> Vec<u64> {
        let (s, v) = self.get_real(&self.lib.real_outputs);
        assert_eq!(s, OK, "{}: {:?}", self.name, messages(&self.name));
        v.into_iter().map(f64::to_bits).collect()
    }
    pub fn errors(&self) -> Vec<String> {
        errors(&self.name)
    }
    pub fn clear_log(&self) {
        clear(&self.name)
    }
}

/// Opaque pointer helper for `fmi2SetDebugLogging` category arrays.
pub fn c_strings(items: &[&str]) -> (Vec<CString>, Vec<*const c_char>) {
    let owned: Vec<CString> = items.iter().map(|s| CString::new(*s).unwrap()).collect();
    let ptrs = owned.iter().map(|s| s.as_ptr()).collect();
    (owned, ptrs)
}

/// A NULL component, for the functions that must refuse it.
pub fn null_component() -> fmi2Component {
    std::ptr::null_mut::<c_void>()
}

/// VmRSS of this process in KiB.
pub fn rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("VmRSS in /proc/self/status")
}
