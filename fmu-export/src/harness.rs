//! A safe, in-process driver of the C functions of [`crate::ffi`] for one model, with
//! a logger that records every message as a master would see it. The model crates'
//! tests use it to walk legal and illegal call sequences through the real C
//! boundary without loading a shared library.

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::sync::{Arc, Mutex};

use crate::ffi::{self, *};
use crate::instance::Call;
use crate::model::FmuModel;

/// Value references of every Real output and calculated parameter of `M`: what a
/// test reads to check that all of a model's results are finite.
pub fn real_output_vrs<M: FmuModel>() -> Vec<u32> {
    M::variables()
        .iter()
        .filter(|v| {
            matches!(v.access, crate::model::Access::Real { .. })
                && matches!(
                    v.causality,
                    crate::model::Causality::Output | crate::model::Causality::CalculatedParameter
                )
        })
        .map(|v| v.vr)
        .collect()
}

/// One message received by the logger.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRecord {
    /// `instanceName` as passed to the logger (lossy UTF-8).
    pub instance: String,
    /// `instanceName` byte for byte.
    pub instance_bytes: Vec<u8>,
    /// Status of the message.
    pub status: fmi2Status,
    /// Category.
    pub category: String,
    /// The formatted message.
    pub message: String,
}

type Sink = Mutex<Vec<LogRecord>>;

#[repr(C)]
struct HarnessEnv {
    record:
        unsafe extern "C" fn(*mut c_void, *const c_char, fmi2Status, *const c_char, *const c_char),
    sink: *mut c_void,
}

unsafe extern "C" {
    fn fmu_export_harness_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: fmi2Status,
        category: *const c_char,
        message: *const c_char,
        ...
    );
}

/// Called by the C shim with the formatted message.
///
/// # Safety
/// `sink` is the `Arc<Sink>` pointer of a live harness; strings are NUL-terminated.
unsafe extern "C" fn record(
    sink: *mut c_void,
    instance: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: see the function's contract; the shim passes non-NULL strings.
    let (sink, text) = unsafe {
        (&*(sink as *const Sink), |p: *const c_char| {
            CStr::from_ptr(p).to_string_lossy().into_owned()
        })
    };
    // SAFETY: as above.
    let instance_bytes = unsafe { CStr::from_ptr(instance) }.to_bytes().to_vec();
    let rec = LogRecord {
        instance: text(instance),
        instance_bytes,
        status,
        category: text(category),
        message: text(message),
    };
    if let Ok(mut v) = sink.lock() {
        v.push(rec);
    }
}

/// An owned FMU state returned by [`Harness::get_state`]; free it with
/// [`Harness::free_state`] (or let the harness free it on drop).
#[derive(Debug)]
pub struct StateHandle(fmi2FMUstate);

impl StateHandle {
    /// Any pointer as a state, for tests of foreign and stale states: the FMU only
    /// compares state pointers with its own, so passing one is safe.
    pub fn from_raw(p: fmi2FMUstate) -> Self {
        Self(p)
    }

    /// The `fmi2FMUstate` pointer.
    pub fn as_ptr(&self) -> fmi2FMUstate {
        self.0
    }
}

/// One FMU instance driven through the C functions.
pub struct Harness<M: FmuModel> {
    c: fmi2Component,
    fmu: Fmu,
    log: Arc<Sink>,
    // Boxed so their addresses stay fixed while the instance holds them.
    _env: Box<HarnessEnv>,
    _callbacks: Box<fmi2CallbackFunctions>,
    states: Vec<fmi2FMUstate>,
    _m: std::marker::PhantomData<M>,
}

fn leak_guid<M: FmuModel>() -> &'static str {
    // One small leak per model type keeps the API free of lifetimes (and leak tests
    // free of the harness's own allocations); tests only.
    static GUIDS: Mutex<Vec<(std::any::TypeId, &'static str)>> = Mutex::new(Vec::new());
    let id = std::any::TypeId::of::<M>();
    let mut guids = GUIDS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(&(_, g)) = guids.iter().find(|(t, _)| *t == id) {
        return g;
    }
    let g: &'static str = Box::leak(crate::guid::<M>().into_boxed_str());
    guids.push((id, g));
    g
}

impl<M: FmuModel> Harness<M> {
    /// Callbacks and environment for a new harness.
    fn callbacks(log: &Arc<Sink>) -> (Box<HarnessEnv>, Box<fmi2CallbackFunctions>) {
        let mut env = Box::new(HarnessEnv {
            record,
            sink: Arc::as_ptr(log) as *mut c_void,
        });
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(fmu_export_harness_logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: (&mut *env as *mut HarnessEnv).cast(),
        });
        (env, callbacks)
    }

    /// `fmi2Instantiate` with this model's GUID (or `guid` if given), as
    /// co-simulation unless `fmu_type` says otherwise. `Err` holds the log of a refusal.
    pub fn try_instantiate(
        name: &str,
        guid: Option<&str>,
        fmu_type: fmi2Type,
        logging_on: bool,
    ) -> Result<Self, Vec<LogRecord>> {
        Self::try_instantiate_bytes(name.as_bytes(), guid, fmu_type, logging_on)
    }

    /// [`Harness::try_instantiate`] with an instance name of any bytes (not UTF-8).
    pub fn try_instantiate_bytes(
        name: &[u8],
        guid: Option<&str>,
        fmu_type: fmi2Type,
        logging_on: bool,
    ) -> Result<Self, Vec<LogRecord>> {
        Self::try_instantiate_with(name, guid, fmu_type, logging_on, None)
    }

    /// A co-simulation instance with logging on and this `fmuResourceLocation`.
    pub fn with_resources(name: &str, resource_location: &str) -> Self {
        let name = name.as_bytes();
        Self::try_instantiate_with(
            name,
            None,
            FMI2_CO_SIMULATION,
            true,
            Some(resource_location),
        )
        .unwrap_or_else(|log| panic!("fmi2Instantiate refused: {log:?}"))
    }

    fn try_instantiate_with(
        name: &[u8],
        guid: Option<&str>,
        fmu_type: fmi2Type,
        logging_on: bool,
        resource_location: Option<&str>,
    ) -> Result<Self, Vec<LogRecord>> {
        let resources_c =
            resource_location.map(|r| CString::new(r).expect("no NUL in resource locations"));
        let real_guid = leak_guid::<M>();
        let log = Arc::new(Sink::default());
        let (env, callbacks) = Self::callbacks(&log);
        let name_c = CString::new(name).expect("no NUL in test names");
        let guid_c = CString::new(guid.unwrap_or(real_guid)).expect("no NUL in GUIDs");
        // SAFETY: all pointers are valid NUL-terminated strings or our boxed callback
        // struct, which outlives the instance (it is dropped after fmi2FreeInstance).
        let c = unsafe {
            ffi::instantiate::<M>(
                Fmu::new(real_guid),
                if name.is_empty() {
                    std::ptr::null()
                } else {
                    name_c.as_ptr()
                },
                fmu_type,
                guid_c.as_ptr(),
                resources_c
                    .as_ref()
                    .map_or(std::ptr::null(), |c| c.as_ptr()),
                &*callbacks,
                0,
                c_int::from(logging_on),
            )
        };
        if c.is_null() {
            return Err(log.lock().map(|v| v.clone()).unwrap_or_default());
        }
        Ok(Self {
            c,
            fmu: Fmu::new(real_guid),
            log,
            _env: env,
            _callbacks: callbacks,
            states: Vec::new(),
            _m: std::marker::PhantomData,
        })
    }

    /// A co-simulation instance with logging on.
    pub fn new(name: &str) -> Self {
        Self::try_instantiate(name, None, FMI2_CO_SIMULATION, true)
            .unwrap_or_else(|log| panic!("fmi2Instantiate refused: {log:?}"))
    }

    /// The messages logged so far.
    pub fn log(&self) -> Vec<LogRecord> {
        self.log.lock().map(|v| v.clone()).unwrap_or_default()
    }

    /// Forget the messages logged so far.
    pub fn clear_log(&self) {
        if let Ok(mut v) = self.log.lock() {
            v.clear();
        }
    }

    /// The last message, if any.
    pub fn last_message(&self) -> Option<String> {
        self.log().last().map(|r| r.message.clone())
    }

    /// `fmi2SetupExperiment` without tolerance.
    pub fn setup(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: `self.c` is live until drop.
        unsafe {
            ffi::setup_experiment::<M>(
                self.fmu,
                self.c,
                0,
                0.0,
                start,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    fn simple(&mut self, call: SimpleCall) -> fmi2Status {
        // SAFETY: `self.c` is live until drop.
        unsafe { ffi::simple::<M>(self.fmu, self.c, call) }
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_init(&mut self) -> fmi2Status {
        self.simple(SimpleCall::EnterInitializationMode)
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_init(&mut self) -> fmi2Status {
        self.simple(SimpleCall::ExitInitializationMode)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> fmi2Status {
        self.simple(SimpleCall::Terminate)
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> fmi2Status {
        self.simple(SimpleCall::Reset)
    }

    /// Setup, enter and exit initialisation; panics with the log on failure.
    pub fn init(&mut self, start: f64, stop: Option<f64>) {
        for (what, s) in [
            ("fmi2SetupExperiment", self.setup(start, stop)),
            ("fmi2EnterInitializationMode", self.enter_init()),
            ("fmi2ExitInitializationMode", self.exit_init()),
        ] {
            assert_eq!(s, 0, "{what} returned {s}: {:?}", self.log());
        }
    }

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: `self.c` is live until drop.
        unsafe { ffi::do_step::<M>(self.fmu, self.c, t, h, 0) }
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: both arrays hold `vrs.len()` elements.
        let s = unsafe {
            ffi::get_real::<M>(self.fmu, self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (s, out)
    }

    /// `fmi2GetReal` into `out` (as many values as `vrs`), without allocating: for
    /// loops that must show the FMU allocates nothing ([`CountingAlloc`]).
    pub fn get_real_into(&mut self, vrs: &[u32], out: &mut [f64]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: both arrays hold `vrs.len()` elements.
        unsafe { ffi::get_real::<M>(self.fmu, self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    /// `fmi2GetInteger` into `out`, without allocating (see [`Harness::get_real_into`]).
    pub fn get_integer_into(&mut self, vrs: &[u32], out: &mut [i32]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: both arrays hold `vrs.len()` elements.
        unsafe {
            ffi::get_integer::<M>(self.fmu, self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        }
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![0; vrs.len()];
        // SAFETY: both arrays hold `vrs.len()` elements.
        let s = unsafe {
            ffi::get_integer::<M>(self.fmu, self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (s, out)
    }

    /// `fmi2GetBoolean` into `out`, without allocating (see [`Harness::get_real_into`]).
    pub fn get_boolean_into(&mut self, vrs: &[u32], out: &mut [fmi2Boolean]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: both arrays hold `vrs.len()` elements.
        unsafe {
            ffi::get_boolean::<M>(self.fmu, self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        }
    }

    /// `fmi2SetBoolean` from FMI Booleans, without allocating.
    pub fn set_boolean_raw(&mut self, vrs: &[u32], values: &[fmi2Boolean]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: both arrays hold `vrs.len()` elements.
        unsafe { ffi::set_boolean::<M>(self.fmu, self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<bool>) {
        let mut out = vec![0; vrs.len()];
        // SAFETY: both arrays hold `vrs.len()` elements.
        let s = unsafe {
            ffi::get_boolean::<M>(self.fmu, self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (s, out.into_iter().map(|b| b != 0).collect())
    }

    /// `fmi2GetString`, the values not read (for status checks).
    pub fn get_string(&mut self, vrs: &[u32]) -> fmi2Status {
        self.get_string_ptrs(vrs).0
    }

    /// `fmi2GetString`: the pointers as returned (NULL where nothing was written).
    /// They are the FMU's and valid until the next call into the instance.
    pub fn get_string_ptrs(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<fmi2String>) {
        let mut out = vec![std::ptr::null(); vrs.len()];
        // SAFETY: both arrays hold `vrs.len()` elements.
        let s = unsafe {
            ffi::get_string::<M>(self.fmu, self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (s, out)
    }

    /// `fmi2GetString`, each value copied out (`None` where nothing was written).
    pub fn get_strings(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<Option<String>>) {
        let (s, ptrs) = self.get_string_ptrs(vrs);
        let texts = ptrs
            .into_iter()
            .map(|p| {
                // SAFETY: NULL, or a NUL-terminated string the FMU keeps until the next
                // call into the instance; it is copied before any such call.
                (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
            })
            .collect();
        (s, texts)
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: both arrays hold `vrs.len()` elements.
        unsafe { ffi::set_real::<M>(self.fmu, self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: both arrays hold `vrs.len()` elements.
        unsafe { ffi::set_integer::<M>(self.fmu, self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> fmi2Status {
        let v: Vec<c_int> = values.iter().map(|&b| c_int::from(b)).collect();
        self.set_boolean_raw(vrs, &v)
    }

    /// `fmi2SetString` with empty strings.
    pub fn set_string(&mut self, vrs: &[u32]) -> fmi2Status {
        let v = vec![c"".as_ptr(); vrs.len()];
        // SAFETY: every pointer is a static C string.
        unsafe { self.set_string_raw(vrs, &v) }
    }

    /// `fmi2SetString` of these texts (each must be free of NUL bytes).
    pub fn set_strings(&mut self, vrs: &[u32], values: &[&str]) -> fmi2Status {
        let owned: Vec<CString> = values
            .iter()
            .map(|t| CString::new(*t).expect("no NUL in test strings"))
            .collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: every pointer is one of `owned`, alive until this returns.
        unsafe { self.set_string_raw(vrs, &ptrs) }
    }

    /// `fmi2SetString` of raw pointers (NULL, or bytes that are not UTF-8).
    ///
    /// # Safety
    /// Each pointer is NULL or a NUL-terminated string that lives until this returns.
    pub unsafe fn set_string_raw(&mut self, vrs: &[u32], values: &[fmi2String]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: both arrays hold `vrs.len()` elements; each string pointer is NULL or
        // valid for the call (the caller's contract).
        unsafe { ffi::set_string::<M>(self.fmu, self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> fmi2Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).expect("no NUL"))
            .collect();
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `ptrs` holds `categories.len()` valid strings.
        unsafe {
            ffi::set_debug_logging::<M>(
                self.fmu,
                self.c,
                c_int::from(on),
                ptrs.len(),
                ptrs.as_ptr(),
            )
        }
    }

    /// `fmi2GetFMUstate` into a new state.
    pub fn get_state(&mut self) -> (fmi2Status, Option<StateHandle>) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: `s` is a valid out-pointer holding NULL.
        let st = unsafe { ffi::get_fmu_state::<M>(self.fmu, self.c, &mut s) };
        if s.is_null() {
            (st, None)
        } else {
            self.states.push(s);
            (st, Some(StateHandle(s)))
        }
    }

    /// `fmi2GetFMUstate` overwriting an existing state (or, for tests of foreign
    /// pointers, whatever `state` holds); returns the status and `*FMUstate` after it.
    pub fn update_state(&mut self, state: &StateHandle) -> fmi2Status {
        self.update_state_ptr(state.0).0
    }

    /// `fmi2GetFMUstate` with `*FMUstate = p` on entry: the status and `*FMUstate`
    /// after the call.
    pub fn update_state_ptr(&mut self, p: fmi2FMUstate) -> (fmi2Status, fmi2FMUstate) {
        let mut s = p;
        // SAFETY: `s` is a valid out-pointer; the FMU only compares its content.
        let st = unsafe { ffi::get_fmu_state::<M>(self.fmu, self.c, &mut s) };
        (st, s)
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&mut self, state: &StateHandle) -> fmi2Status {
        // SAFETY: the FMU only compares the pointer with its own states.
        unsafe { ffi::set_fmu_state::<M>(self.fmu, self.c, state.0) }
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_state(&mut self, state: StateHandle) -> fmi2Status {
        let mut s = state.0;
        self.states.retain(|&p| p != s);
        // SAFETY: `s` is a valid pointer-to-state; the FMU only compares its content.
        unsafe { ffi::free_fmu_state::<M>(self.fmu, self.c, &mut s) }
    }

    /// Stop tracking the states handed out so far: on drop only fmi2FreeInstance is
    /// called, as by a master that never frees its states.
    pub fn forget_states(&mut self) {
        self.states.clear();
    }

    /// `fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate`.
    pub fn serialize(&mut self, state: &StateHandle) -> (fmi2Status, Vec<u8>) {
        let mut n = 0usize;
        // SAFETY: a live state; `n` is a valid out-pointer.
        let s = unsafe { ffi::serialized_fmu_state_size::<M>(self.fmu, self.c, state.0, &mut n) };
        if s != 0 {
            return (s, Vec::new());
        }
        let mut buf = vec![0u8; n];
        // SAFETY: `buf` holds `n` bytes.
        let s = unsafe {
            ffi::serialize_fmu_state::<M>(self.fmu, self.c, state.0, buf.as_mut_ptr().cast(), n)
        };
        (s, buf)
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize(&mut self, bytes: &[u8]) -> (fmi2Status, Option<StateHandle>) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: `bytes` is valid for its length; `s` a valid out-pointer.
        let st = unsafe {
            ffi::deserialize_fmu_state::<M>(
                self.fmu,
                self.c,
                bytes.as_ptr().cast(),
                bytes.len(),
                &mut s,
            )
        };
        if s.is_null() {
            (st, None)
        } else {
            self.states.push(s);
            (st, Some(StateHandle(s)))
        }
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&mut self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        // SAFETY: `t` is a valid out-pointer.
        let s = unsafe {
            ffi::get_status::<M>(
                self.fmu,
                self.c,
                "fmi2GetRealStatus",
                FMI2_LAST_SUCCESSFUL_TIME,
                StatusOut::Real(&mut t),
            )
        };
        (s, t)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`.
    pub fn terminated(&mut self) -> (fmi2Status, bool) {
        let mut b = 0;
        // SAFETY: `b` is a valid out-pointer.
        let s = unsafe {
            ffi::get_status::<M>(
                self.fmu,
                self.c,
                "fmi2GetBooleanStatus",
                FMI2_TERMINATED,
                StatusOut::Boolean(&mut b),
            )
        };
        (s, b != 0)
    }

    /// `fmi2GetIntegerStatus(kind)`.
    pub fn integer_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, i32) {
        let mut x = 0;
        // SAFETY: `x` is a valid out-pointer.
        let s = unsafe {
            ffi::get_status::<M>(
                self.fmu,
                self.c,
                "fmi2GetIntegerStatus",
                kind,
                StatusOut::Integer(&mut x),
            )
        };
        (s, x)
    }

    /// `fmi2GetStringStatus(kind)`.
    pub fn string_status(&mut self, kind: fmi2StatusKind) -> fmi2Status {
        let mut x: fmi2String = std::ptr::null();
        // SAFETY: `x` is a valid out-pointer.
        unsafe {
            ffi::get_status::<M>(
                self.fmu,
                self.c,
                "fmi2GetStringStatus",
                kind,
                StatusOut::String(&mut x),
            )
        }
    }

    /// `fmi2GetRealStatus(kind)`.
    pub fn real_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, f64) {
        let mut x = f64::NAN;
        // SAFETY: `x` is a valid out-pointer.
        let s = unsafe {
            ffi::get_status::<M>(
                self.fmu,
                self.c,
                "fmi2GetRealStatus",
                kind,
                StatusOut::Real(&mut x),
            )
        };
        (s, x)
    }

    /// `fmi2GetBooleanStatus(kind)`.
    pub fn boolean_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, bool) {
        let mut x = 0;
        // SAFETY: `x` is a valid out-pointer.
        let s = unsafe {
            ffi::get_status::<M>(
                self.fmu,
                self.c,
                "fmi2GetBooleanStatus",
                kind,
                StatusOut::Boolean(&mut x),
            )
        };
        (s, x != 0)
    }

    /// `fmi2GetStatus(kind)`.
    pub fn status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Status) {
        let mut x = 99;
        // SAFETY: `x` is a valid out-pointer.
        let s = unsafe {
            ffi::get_status::<M>(
                self.fmu,
                self.c,
                "fmi2GetStatus",
                kind,
                StatusOut::Status(&mut x),
            )
        };
        (s, x)
    }

    /// `fmi2CancelStep`, with the message the exported symbol passes.
    pub fn cancel_step(&mut self) -> fmi2Status {
        // SAFETY: `self.c` is live until drop.
        unsafe {
            ffi::not_provided::<M>(
                self.fmu,
                self.c,
                Call::CancelStep,
                "steps are synchronous, there is no step to cancel",
            )
        }
    }

    /// One of the functions this FMU does not provide (directional derivatives, input
    /// or output derivatives, cancel step).
    pub fn not_provided(&mut self, call: Call) -> fmi2Status {
        // SAFETY: `self.c` is live until drop.
        unsafe { ffi::not_provided::<M>(self.fmu, self.c, call, "not provided") }
    }
}

impl<M: FmuModel> Drop for Harness<M> {
    fn drop(&mut self) {
        for mut s in std::mem::take(&mut self.states) {
            // SAFETY: states still owned by this harness, freed once.
            unsafe { ffi::free_fmu_state::<M>(self.fmu, self.c, &mut s) };
        }
        // SAFETY: the component was created by this harness and is freed once.
        unsafe { ffi::free_instance::<M>(self.fmu, self.c) };
    }
}

/// A global allocator that counts the allocations of each thread, for tests that show a
/// call path allocates nothing (fmi2DoStep, fmi2Get/SetReal in a co-simulation loop).
/// A test binary installs it with
/// `#[global_allocator] static ALLOC: CountingAlloc = CountingAlloc;` (safe code), then
/// compares [`CountingAlloc::count`] before and after the loop. Allocation itself is
/// the system allocator's.
pub struct CountingAlloc;

thread_local! {
    // `const`-initialised and without a destructor: reading it never allocates, so it
    // can be used from inside the allocator.
    static ALLOCATIONS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
    // Bytes allocated minus bytes freed by this thread.
    static LIVE_BYTES: std::cell::Cell<i64> = const { std::cell::Cell::new(0) };
}

impl CountingAlloc {
    /// Allocations (`alloc`, `alloc_zeroed`, `realloc`) made by the calling thread so far.
    pub fn count() -> u64 {
        ALLOCATIONS.with(|n| n.get())
    }

    /// Bytes allocated minus bytes freed by the calling thread so far: stays flat over
    /// a loop that leaks nothing (blocks freed by another thread count there).
    pub fn live_bytes() -> i64 {
        LIVE_BYTES.with(|n| n.get())
    }

    fn bump() {
        // `try_with`: during thread teardown the slot may be gone; do not count then.
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
    }

    fn live(delta: i64) {
        let _ = LIVE_BYTES.try_with(|n| n.set(n.get() + delta));
    }
}

// SAFETY: every call is forwarded unchanged to the system allocator, which upholds the
// `GlobalAlloc` contract; the counter neither allocates nor unwinds.
unsafe impl std::alloc::GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        Self::bump();
        Self::live(layout.size() as i64);
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { std::alloc::GlobalAlloc::alloc(&std::alloc::System, layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: std::alloc::Layout) -> *mut u8 {
        Self::bump();
        Self::live(layout.size() as i64);
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { std::alloc::GlobalAlloc::alloc_zeroed(&std::alloc::System, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, new: usize) -> *mut u8 {
        Self::bump();
        Self::live(new as i64 - layout.size() as i64);
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { std::alloc::GlobalAlloc::realloc(&std::alloc::System, ptr, layout, new) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        Self::live(-(layout.size() as i64));
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { std::alloc::GlobalAlloc::dealloc(&std::alloc::System, ptr, layout) }
    }
}
