//! The FMI 3.0 face through its real C functions (`export_fmu3!` on the toy model):
//! the exports have the types of the official FMI 3.0 headers (fmi-sys's bindgen of
//! `fmi3FunctionTypes.h`: a mismatch fails to compile), every one of the 75
//! functions in every state answers as the FMI 3.0 table says, and the results of
//! `fmi3DoStep`, the value counts, Booleans, Strings, FMU states and the functions not
//! provided behave as documented.

mod toy;

use std::ffi::{CStr, CString, c_char, c_void};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use fmi_sys::fmi3 as h;
use fmu_export::fmi3::calls::{ALL, Function, allowed};
use fmu_export::fmi3::ffi::{fmi3Instance, fmi3Status};
use fmu_export::instance::State;
use toy::*;

fmu_export::export_fmu3!(Toy);
use fmi3_exports::*;

const OK: fmi3Status = 0;
const DISCARD: fmi3Status = 2;
const ERROR: fmi3Status = 3;
const FATAL: fmi3Status = 4;

#[test]
fn exported_functions_match_the_fmi3_headers() {
    // Each binding coerces our function item to the header's function-pointer type.
    let _: h::fmi3GetVersionTYPE = Some(fmi3GetVersion);
    let _: h::fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
    let _: h::fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
    let _: h::fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
    let _: h::fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
    let _: h::fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
    let _: h::fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
    let _: h::fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
    let _: h::fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
    let _: h::fmi3TerminateTYPE = Some(fmi3Terminate);
    let _: h::fmi3ResetTYPE = Some(fmi3Reset);
    let _: h::fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
    let _: h::fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
    let _: h::fmi3GetInt8TYPE = Some(fmi3GetInt8);
    let _: h::fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
    let _: h::fmi3GetInt16TYPE = Some(fmi3GetInt16);
    let _: h::fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
    let _: h::fmi3GetInt32TYPE = Some(fmi3GetInt32);
    let _: h::fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
    let _: h::fmi3GetInt64TYPE = Some(fmi3GetInt64);
    let _: h::fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
    let _: h::fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
    let _: h::fmi3GetStringTYPE = Some(fmi3GetString);
    let _: h::fmi3GetBinaryTYPE = Some(fmi3GetBinary);
    let _: h::fmi3GetClockTYPE = Some(fmi3GetClock);
    let _: h::fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
    let _: h::fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
    let _: h::fmi3SetInt8TYPE = Some(fmi3SetInt8);
    let _: h::fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
    let _: h::fmi3SetInt16TYPE = Some(fmi3SetInt16);
    let _: h::fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
    let _: h::fmi3SetInt32TYPE = Some(fmi3SetInt32);
    let _: h::fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
    let _: h::fmi3SetInt64TYPE = Some(fmi3SetInt64);
    let _: h::fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
    let _: h::fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
    let _: h::fmi3SetStringTYPE = Some(fmi3SetString);
    let _: h::fmi3SetBinaryTYPE = Some(fmi3SetBinary);
    let _: h::fmi3SetClockTYPE = Some(fmi3SetClock);
    let _: h::fmi3GetNumberOfVariableDependenciesTYPE = Some(fmi3GetNumberOfVariableDependencies);
    let _: h::fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
    let _: h::fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
    let _: h::fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
    let _: h::fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
    let _: h::fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
    let _: h::fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
    let _: h::fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
    let _: h::fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
    let _: h::fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
    let _: h::fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
    let _: h::fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
    let _: h::fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
    let _: h::fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
    let _: h::fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
    let _: h::fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
    let _: h::fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
    let _: h::fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
    let _: h::fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
    let _: h::fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
    let _: h::fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
    let _: h::fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
    let _: h::fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
    let _: h::fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
    let _: h::fmi3SetTimeTYPE = Some(fmi3SetTime);
    let _: h::fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
    let _: h::fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
    let _: h::fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
    let _: h::fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
    let _: h::fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
    let _: h::fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
    let _: h::fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
    let _: h::fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
    let _: h::fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
    let _: h::fmi3DoStepTYPE = Some(fmi3DoStep);
    let _: h::fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);
    assert_eq!(ALL.len(), 75);
    assert_eq!(unsafe { CStr::from_ptr(fmi3GetVersion()) }, c"3.0");
}

// ---- a small driver with a recording logger ---------------------------------------------

#[derive(Debug, Clone)]
struct Rec {
    status: fmi3Status,
    category: String,
    message: String,
}

unsafe extern "C" fn record(
    env: *mut c_void,
    status: fmi3Status,
    cat: *const c_char,
    msg: *const c_char,
) {
    // SAFETY: env is the Box<Mutex<..>> of the Fmu3 that instantiated; both strings are
    // NUL-terminated, as the export layer guarantees.
    unsafe {
        let log = &*(env as *const Mutex<Vec<Rec>>);
        log.lock().unwrap().push(Rec {
            status,
            category: CStr::from_ptr(cat).to_string_lossy().into_owned(),
            message: CStr::from_ptr(msg).to_string_lossy().into_owned(),
        });
    }
}

struct Fmu3 {
    c: fmi3Instance,
    log: Box<Mutex<Vec<Rec>>>,
}

fn token() -> CString {
    CString::new(fmu_export::fmi3::instantiation_token::<Toy>()).unwrap()
}

impl Fmu3 {
    fn new() -> Self {
        Self::with(&token(), 0).expect("instantiates")
    }

    fn with(token: &CStr, n_required: usize) -> Result<Self, Vec<Rec>> {
        let log = Box::new(Mutex::new(Vec::new()));
        let required = [U];
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                c"toy3".as_ptr(),
                token.as_ptr(),
                c"/nonexistent/resources/".as_ptr(),
                false,
                false,
                false,
                false,
                required.as_ptr(),
                n_required,
                &*log as *const Mutex<Vec<Rec>> as *mut c_void,
                Some(record),
                None,
            )
        };
        if c.is_null() {
            Err(log.lock().unwrap().clone())
        } else {
            Ok(Self { c, log })
        }
    }

    fn last(&self) -> Rec {
        self.log
            .lock()
            .unwrap()
            .last()
            .cloned()
            .expect("a log line")
    }

    fn clear(&self) {
        self.log.lock().unwrap().clear();
    }

    fn enter(&self, start: f64, stop: Option<f64>) -> fmi3Status {
        unsafe {
            fmi3EnterInitializationMode(
                self.c,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }

    fn init(&self) {
        assert_eq!(self.enter(0.0, Some(100.0)), OK);
        assert_eq!(unsafe { fmi3ExitInitializationMode(self.c) }, OK);
    }

    fn set_f64(&self, vrs: &[u32], values: &[f64]) -> fmi3Status {
        unsafe {
            fmi3SetFloat64(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    fn get_f64(&self, vrs: &[u32]) -> (fmi3Status, Vec<f64>) {
        let mut v = vec![0.0; vrs.len()];
        let s = unsafe { fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len()) };
        (s, v)
    }

    /// fmi3DoStep with its four results.
    fn step(&self, t: f64, h: f64) -> (fmi3Status, [bool; 3], f64) {
        let (mut e, mut term, mut early, mut last) = (true, true, true, -1.0);
        let s = unsafe {
            fmi3DoStep(
                self.c, t, h, false, &mut e, &mut term, &mut early, &mut last,
            )
        };
        (s, [e, term, early], last)
    }

    fn state(&self) -> *mut c_void {
        let mut s = null_mut();
        assert_eq!(unsafe { fmi3GetFMUState(self.c, &mut s) }, OK);
        s
    }

    fn serialize(&self, s: *mut c_void) -> Vec<u8> {
        let mut n = 0;
        assert_eq!(unsafe { fmi3SerializedFMUStateSize(self.c, s, &mut n) }, OK);
        let mut bytes = vec![0u8; n];
        assert_eq!(
            unsafe { fmi3SerializeFMUState(self.c, s, bytes.as_mut_ptr(), n) },
            OK
        );
        bytes
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        unsafe { fmi3FreeInstance(self.c) }
    }
}

/// The instance in `state`, reached by legal calls (Error by an illegal one, Fatal by
/// the toy's panic), with an FMU state and its bytes taken while instantiated.
fn in_state(state: State) -> (Fmu3, *mut c_void, Vec<u8>) {
    let f = Fmu3::new();
    let s = f.state();
    let blob = f.serialize(s);
    match state {
        State::Instantiated => {}
        State::InitializationMode => assert_eq!(f.enter(0.0, None), OK),
        State::StepComplete => f.init(),
        State::StepFailed => {
            assert_eq!(f.set_f64(&[NAN_AT], &[0.0]), OK);
            f.init();
            assert_eq!(f.step(0.0, 1.0).0, DISCARD);
        }
        State::Terminated => {
            f.init();
            assert_eq!(unsafe { fmi3Terminate(f.c) }, OK);
        }
        State::Error => assert_eq!(f.step(0.0, 1.0).0, ERROR),
        State::Fatal => {
            assert_eq!(f.set_f64(&[PANIC_AT], &[0.0]), OK);
            f.init();
            assert_eq!(f.step(0.0, 1.0).0, FATAL);
        }
    }
    f.clear();
    (f, s, blob)
}

/// Call `func` with arguments it accepts wherever it is allowed.
fn call(func: Function, f: &Fmu3, s: *mut c_void, blob: &[u8]) -> fmi3Status {
    let c = f.c;
    let vr = [U];
    let (mut x, mut i, mut b, mut n) = ([0.0f64], [0i32], [false], 0usize);
    let mut st = null::<c_char>();
    let (mut f32v, mut i8v, mut u8v, mut i16v, mut u16v, mut u32v, mut i64v, mut u64v) =
        ([0f32], [0i8], [0u8], [0i16], [0u16], [0u32], [0i64], [0u64]);
    let (mut b1, mut b2, mut b3, mut b4, mut b5) = (false, false, false, false, false);
    let mut t = 0.0;
    let mut bin = null::<u8>();
    let mut kind = 0u32;
    let mut q = 0u32;
    let mut state = s;
    use Function as F;
    unsafe {
        match func {
            F::GetVersion | F::InstantiateCoSimulation | F::FreeInstance => OK,
            F::InstantiateModelExchange | F::InstantiateScheduledExecution => OK,
            F::SetDebugLogging => fmi3SetDebugLogging(c, true, 0, null()),
            F::EnterInitializationMode => f.enter(0.0, None),
            F::ExitInitializationMode => fmi3ExitInitializationMode(c),
            F::EnterEventMode => fmi3EnterEventMode(c),
            F::Terminate => fmi3Terminate(c),
            F::Reset => fmi3Reset(c),
            F::GetFloat32 => fmi3GetFloat32(c, vr.as_ptr(), 1, f32v.as_mut_ptr(), 1),
            F::GetFloat64 => fmi3GetFloat64(c, [Y].as_ptr(), 1, x.as_mut_ptr(), 1),
            F::GetInt8 => fmi3GetInt8(c, vr.as_ptr(), 1, i8v.as_mut_ptr(), 1),
            F::GetUInt8 => fmi3GetUInt8(c, vr.as_ptr(), 1, u8v.as_mut_ptr(), 1),
            F::GetInt16 => fmi3GetInt16(c, vr.as_ptr(), 1, i16v.as_mut_ptr(), 1),
            F::GetUInt16 => fmi3GetUInt16(c, vr.as_ptr(), 1, u16v.as_mut_ptr(), 1),
            F::GetInt32 => fmi3GetInt32(c, [COUNT].as_ptr(), 1, i.as_mut_ptr(), 1),
            F::GetUInt32 => fmi3GetUInt32(c, vr.as_ptr(), 1, u32v.as_mut_ptr(), 1),
            F::GetInt64 => fmi3GetInt64(c, vr.as_ptr(), 1, i64v.as_mut_ptr(), 1),
            F::GetUInt64 => fmi3GetUInt64(c, vr.as_ptr(), 1, u64v.as_mut_ptr(), 1),
            F::GetBoolean => fmi3GetBoolean(c, [POSITIVE].as_ptr(), 1, b.as_mut_ptr(), 1),
            F::GetString => fmi3GetString(c, [FILE].as_ptr(), 1, &mut st, 1),
            F::GetBinary => fmi3GetBinary(c, vr.as_ptr(), 1, &mut n, &mut bin, 1),
            F::GetClock => fmi3GetClock(c, vr.as_ptr(), 1, &mut b1),
            F::SetFloat32 => fmi3SetFloat32(c, vr.as_ptr(), 1, [0f32].as_ptr(), 1),
            F::SetFloat64 => f.set_f64(&[U], &[0.5]),
            F::SetInt8 => fmi3SetInt8(c, vr.as_ptr(), 1, [0i8].as_ptr(), 1),
            F::SetUInt8 => fmi3SetUInt8(c, vr.as_ptr(), 1, [0u8].as_ptr(), 1),
            F::SetInt16 => fmi3SetInt16(c, vr.as_ptr(), 1, [0i16].as_ptr(), 1),
            F::SetUInt16 => fmi3SetUInt16(c, vr.as_ptr(), 1, [0u16].as_ptr(), 1),
            F::SetInt32 => fmi3SetInt32(c, [N].as_ptr(), 0, [3].as_ptr(), 0),
            F::SetUInt32 => fmi3SetUInt32(c, vr.as_ptr(), 1, [0u32].as_ptr(), 1),
            F::SetInt64 => fmi3SetInt64(c, vr.as_ptr(), 1, [0i64].as_ptr(), 1),
            F::SetUInt64 => fmi3SetUInt64(c, vr.as_ptr(), 1, [0u64].as_ptr(), 1),
            // The toy's Int32, Boolean and String are fixed parameters, which Step Mode refuses
            // whatever the table says; no value at all tests the table alone.
            F::SetBoolean => fmi3SetBoolean(c, [FLAG].as_ptr(), 0, [true].as_ptr(), 0),
            F::SetString => fmi3SetString(c, [FILE].as_ptr(), 0, [c"x.csv".as_ptr()].as_ptr(), 0),
            F::SetBinary => {
                fmi3SetBinary(c, vr.as_ptr(), 1, [0usize].as_ptr(), [null()].as_ptr(), 1)
            }
            F::SetClock => fmi3SetClock(c, vr.as_ptr(), 1, [false].as_ptr()),
            F::GetNumberOfVariableDependencies => fmi3GetNumberOfVariableDependencies(c, Y, &mut n),
            F::GetVariableDependencies => {
                let (mut e1, mut ind, mut e2) = (0usize, 0u32, 0usize);
                fmi3GetVariableDependencies(c, Y, &mut e1, &mut ind, &mut e2, &mut kind, 1)
            }
            F::GetFMUState => fmi3GetFMUState(c, &mut state),
            F::SetFMUState => fmi3SetFMUState(c, s),
            F::FreeFMUState => fmi3FreeFMUState(c, &mut state),
            F::SerializedFMUStateSize => fmi3SerializedFMUStateSize(c, s, &mut n),
            F::SerializeFMUState => {
                let mut buf = vec![0u8; blob.len()];
                fmi3SerializeFMUState(c, s, buf.as_mut_ptr(), buf.len())
            }
            F::DeserializeFMUState => {
                let mut out = null_mut();
                fmi3DeserializeFMUState(c, blob.as_ptr(), blob.len(), &mut out)
            }
            F::GetDirectionalDerivative => fmi3GetDirectionalDerivative(
                c,
                [Y].as_ptr(),
                1,
                [U].as_ptr(),
                1,
                [1.0].as_ptr(),
                1,
                x.as_mut_ptr(),
                1,
            ),
            F::GetAdjointDerivative => fmi3GetAdjointDerivative(
                c,
                [Y].as_ptr(),
                1,
                [U].as_ptr(),
                1,
                [1.0].as_ptr(),
                1,
                x.as_mut_ptr(),
                1,
            ),
            F::EnterConfigurationMode => fmi3EnterConfigurationMode(c),
            F::ExitConfigurationMode => fmi3ExitConfigurationMode(c),
            F::GetIntervalDecimal => {
                fmi3GetIntervalDecimal(c, vr.as_ptr(), 1, x.as_mut_ptr(), &mut q)
            }
            F::GetIntervalFraction => fmi3GetIntervalFraction(
                c,
                vr.as_ptr(),
                1,
                u64v.as_mut_ptr(),
                u64v.as_mut_ptr(),
                &mut q,
            ),
            F::GetShiftDecimal => fmi3GetShiftDecimal(c, vr.as_ptr(), 1, x.as_mut_ptr()),
            F::GetShiftFraction => {
                fmi3GetShiftFraction(c, vr.as_ptr(), 1, u64v.as_mut_ptr(), u64v.as_mut_ptr())
            }
            F::SetIntervalDecimal => fmi3SetIntervalDecimal(c, vr.as_ptr(), 1, [1.0].as_ptr()),
            F::SetIntervalFraction => {
                fmi3SetIntervalFraction(c, vr.as_ptr(), 1, [1u64].as_ptr(), [1u64].as_ptr())
            }
            F::SetShiftDecimal => fmi3SetShiftDecimal(c, vr.as_ptr(), 1, [1.0].as_ptr()),
            F::SetShiftFraction => {
                fmi3SetShiftFraction(c, vr.as_ptr(), 1, [1u64].as_ptr(), [1u64].as_ptr())
            }
            F::EvaluateDiscreteStates => fmi3EvaluateDiscreteStates(c),
            F::UpdateDiscreteStates => {
                fmi3UpdateDiscreteStates(c, &mut b1, &mut b2, &mut b3, &mut b4, &mut b5, &mut t)
            }
            F::EnterContinuousTimeMode => fmi3EnterContinuousTimeMode(c),
            F::CompletedIntegratorStep => fmi3CompletedIntegratorStep(c, false, &mut b1, &mut b2),
            F::SetTime => fmi3SetTime(c, 1.0),
            F::SetContinuousStates => fmi3SetContinuousStates(c, x.as_ptr(), 1),
            F::GetContinuousStateDerivatives => {
                fmi3GetContinuousStateDerivatives(c, x.as_mut_ptr(), 1)
            }
            F::GetEventIndicators => fmi3GetEventIndicators(c, x.as_mut_ptr(), 1),
            F::GetContinuousStates => fmi3GetContinuousStates(c, x.as_mut_ptr(), 1),
            F::GetNominalsOfContinuousStates => {
                fmi3GetNominalsOfContinuousStates(c, x.as_mut_ptr(), 1)
            }
            F::GetNumberOfEventIndicators => fmi3GetNumberOfEventIndicators(c, &mut n),
            F::GetNumberOfContinuousStates => fmi3GetNumberOfContinuousStates(c, &mut n),
            F::EnterStepMode => fmi3EnterStepMode(c),
            F::GetOutputDerivatives => {
                fmi3GetOutputDerivatives(c, [Y].as_ptr(), 1, [1].as_ptr(), x.as_mut_ptr(), 1)
            }
            F::DoStep => f.step(0.0, 0.5).0,
            F::ActivateModelPartition => fmi3ActivateModelPartition(c, 1, 0.0),
        }
    }
}

const STATES: [State; 7] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepFailed,
    State::Terminated,
    State::Error,
    State::Fatal,
];

/// Needs no instance or is checked apart: not in the table walk.
fn outside_the_table(f: Function) -> bool {
    matches!(
        f,
        Function::GetVersion
            | Function::InstantiateCoSimulation
            | Function::InstantiateModelExchange
            | Function::InstantiateScheduledExecution
            | Function::FreeInstance
    )
}

#[test]
fn every_function_in_every_state_answers_as_the_table_says() {
    let (mut accepted, mut refused) = (0, 0);
    for state in STATES {
        for func in ALL.into_iter().filter(|&f| !outside_the_table(f)) {
            let (f, s, blob) = in_state(state);
            let status = call(func, &f, s, &blob);
            let name = func.name();
            if allowed(func, state) {
                assert!(
                    status == OK || status == 1,
                    "{name} in {state:?}: status {status}, log {:?}",
                    f.log.lock().unwrap()
                );
                accepted += 1;
            } else {
                assert_eq!(status, ERROR, "{name} in {state:?}");
                let last = f.last();
                assert_eq!(
                    (last.status, last.category.as_str()),
                    (ERROR, "logStatusError")
                );
                assert!(
                    last.message.starts_with(&format!("{name}:")),
                    "{name} in {state:?}: {last:?}"
                );
                assert!(!last.message.contains("fmi2"), "{last:?}");
                if func.provided() {
                    assert!(last.message.contains("illegal call sequence"), "{last:?}");
                } else {
                    assert!(last.message.contains(func.why()), "{last:?}");
                }
                // fmi3Reset recovers the instance from every state.
                assert_eq!(call(Function::Reset, &f, s, &blob), OK);
                f.init();
                assert_eq!(f.step(0.0, 0.5).0, OK, "after reset from {state:?}");
                refused += 1;
            }
        }
    }
    // Every provided function is accepted somewhere, every other one nowhere.
    for func in ALL.into_iter().filter(|&f| !outside_the_table(f)) {
        assert_eq!(
            STATES.iter().any(|&s| allowed(func, s)),
            func.provided(),
            "{}",
            func.name()
        );
    }
    assert!(
        accepted >= 60 && refused >= 350,
        "{accepted} accepted, {refused} refused"
    );
}

#[test]
fn free_instance_and_reset_work_in_every_state() {
    for state in STATES {
        let (f, _, _) = in_state(state);
        assert_eq!(unsafe { fmi3Reset(f.c) }, OK, "{state:?}");
        let (f, _, _) = in_state(state);
        drop(f); // fmi3FreeInstance: every state, also after a caught panic
    }
    unsafe { fmi3FreeInstance(null_mut()) };
}

#[test]
fn instantiation_checks_token_name_and_intermediate_variables() {
    let wrong = CString::new(fmu_export::guid::<Toy>()).unwrap();
    let log = Fmu3::with(&wrong, 0)
        .err()
        .expect("the FMI 2.0 GUID is refused");
    assert!(log[0].message.contains("instantiationToken"), "{log:?}");
    let log = Fmu3::with(&token(), 1)
        .err()
        .expect("intermediate variables refused");
    assert!(
        log[0].message.contains("providesIntermediateUpdate"),
        "{log:?}"
    );
    let none = unsafe {
        fmi3InstantiateCoSimulation(
            null(),
            token().as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            null(),
            0,
            null_mut(),
            None,
            None,
        )
    };
    assert!(
        none.is_null(),
        "a NULL name is refused, also without a logger"
    );
    let log: Box<Mutex<Vec<Rec>>> = Box::default();
    let env = &*log as *const Mutex<Vec<Rec>> as *mut c_void;
    let me = unsafe {
        fmi3InstantiateModelExchange(
            c"m".as_ptr(),
            token().as_ptr(),
            null(),
            false,
            false,
            env,
            Some(record),
        )
    };
    let se = unsafe {
        fmi3InstantiateScheduledExecution(
            c"s".as_ptr(),
            token().as_ptr(),
            null(),
            false,
            false,
            env,
            Some(record),
            None,
            None,
            None,
        )
    };
    assert!(me.is_null() && se.is_null());
    let log = log.lock().unwrap();
    assert_eq!(log.len(), 2);
    assert!(
        log[0]
            .message
            .starts_with("fmi3InstantiateModelExchange: this FMU implements co-simulation only")
    );
    assert!(
        log[1]
            .message
            .starts_with("fmi3InstantiateScheduledExecution:")
    );
}

#[test]
fn do_step_reports_its_results() {
    let f = Fmu3::new();
    f.init();
    assert_eq!(f.set_f64(&[U], &[1.0]), OK);
    assert_eq!(f.step(0.0, 0.5), (OK, [false, false, false], 0.5));
    assert_eq!(f.get_f64(&[0, T_SEEN]), (OK, vec![0.5, 0.0]));
    // A non-finite output discards the step: terminateSimulation, and the time it
    // reached is the start of the step.
    let f = Fmu3::new();
    assert_eq!(f.set_f64(&[NAN_AT], &[1.0]), OK);
    f.init();
    assert_eq!(f.step(0.0, 1.0).0, OK);
    assert_eq!(f.step(1.0, 1.0), (DISCARD, [false, true, false], 1.0));
    assert_eq!(unsafe { fmi3Terminate(f.c) }, OK);
    // A NULL result pointer is named.
    let f = Fmu3::new();
    f.init();
    let (mut b, mut last) = (false, 0.0);
    let s = unsafe { fmi3DoStep(f.c, 0.0, 1.0, false, &mut b, null_mut(), &mut b, &mut last) };
    assert_eq!(s, ERROR);
    assert!(
        f.last().message.contains("terminateSimulation is NULL"),
        "{:?}",
        f.last()
    );
    // A wrong communication point is refused in FMI 3.0's words.
    let f = Fmu3::new();
    f.init();
    assert_eq!(f.step(3.0, 1.0).0, ERROR);
    let m = f.last().message;
    assert!(
        m.starts_with("fmi3DoStep: currentCommunicationPoint = 3"),
        "{m}"
    );
}

#[test]
fn value_counts_time_booleans_and_bad_input_are_named() {
    let f = Fmu3::new();
    let mut x = [0.0; 2];
    let s = unsafe { fmi3GetFloat64(f.c, [U, K].as_ptr(), 2, x.as_mut_ptr(), 1) };
    assert_eq!(s, ERROR);
    assert!(
        f.last()
            .message
            .contains("nValues = 1 but nValueReferences = 2")
    );

    let f = Fmu3::new();
    assert_eq!(f.set_f64(&[0], &[1.0]), ERROR);
    assert!(f.last().message.contains("time, the independent variable"));

    let f = Fmu3::new();
    assert_eq!(f.set_f64(&[K], &[1000.0]), ERROR);
    let m = f.last().message;
    assert!(m.starts_with("fmi3SetFloat64:") && m.contains("p.k"), "{m}");

    let f = Fmu3::new();
    let s = unsafe { fmi3GetFloat32(f.c, [K].as_ptr(), 1, [0f32].as_mut_ptr(), 1) };
    assert_eq!(s, ERROR);
    let m = f.last().message;
    assert!(
        m.contains("no Float32 variables") && m.contains("p.k, a Float64"),
        "{m}"
    );

    let f = Fmu3::new();
    assert_eq!(f.enter(0.0, None), OK);
    assert_eq!(
        unsafe { fmi3GetInt32(f.c, [U].as_ptr(), 1, [0].as_mut_ptr(), 1) },
        ERROR
    );
    assert!(
        f.last().message.contains("is not an Int32 variable"),
        "{:?}",
        f.last()
    );

    // A C bool holding 2 is true, read as a byte.
    let f = Fmu3::new();
    let two: u8 = 2;
    let s = unsafe { fmi3SetBoolean(f.c, [FLAG].as_ptr(), 1, (&two as *const u8).cast(), 1) };
    assert_eq!(s, OK);
    assert_eq!(f.enter(0.0, None), OK);
    let mut b = [false];
    assert_eq!(
        unsafe { fmi3GetBoolean(f.c, [FLAG].as_ptr(), 1, b.as_mut_ptr(), 1) },
        OK
    );
    assert!(b[0]);

    // Time in Initialization Mode is the start time, and reads with other values.
    let f = Fmu3::new();
    assert_eq!(f.enter(7.0, None), OK);
    assert_eq!(f.get_f64(&[K, 0, K2]), (OK, vec![1.0, 7.0, 2.0]));
}

#[test]
fn strings_live_until_the_next_get_string_and_set_string_copies() {
    let f = Fmu3::new();
    assert_eq!(f.enter(0.0, None), OK);
    let mut p = [null::<c_char>()];
    assert_eq!(
        unsafe { fmi3GetString(f.c, [FILE].as_ptr(), 1, p.as_mut_ptr(), 1) },
        OK
    );
    let first = p[0];
    // Other calls in between leave it valid.
    assert_eq!(f.get_f64(&[K]).0, OK);
    assert_eq!(
        unsafe { CStr::from_ptr(first) }.to_str().unwrap(),
        FILE_START
    );
    let mut text = CString::new("new.csv").unwrap().into_bytes_with_nul();
    let s = unsafe { fmi3SetString(f.c, [FILE].as_ptr(), 1, [text.as_ptr().cast()].as_ptr(), 1) };
    assert_eq!(s, OK);
    text.fill(b'X'); // the FMU kept its own copy
    assert_eq!(
        unsafe { fmi3GetString(f.c, [FILE].as_ptr(), 1, p.as_mut_ptr(), 1) },
        OK
    );
    assert_eq!(unsafe { CStr::from_ptr(p[0]) }, c"new.csv");
    let s = unsafe { fmi3SetString(f.c, [FILE].as_ptr(), 1, [null()].as_ptr(), 1) };
    assert_eq!(s, ERROR);
    assert!(f.last().message.contains("the value is NULL"));
}

#[test]
fn fmu_states_round_trip_and_a_corrupted_or_foreign_blob_is_refused() {
    let f = Fmu3::new();
    f.init();
    assert_eq!(f.set_f64(&[U], &[1.0]), OK);
    assert_eq!(f.step(0.0, 1.0).0, OK);
    let s = f.state();
    let blob = f.serialize(s);
    for t in 1..5 {
        assert_eq!(f.step(f64::from(t), 1.0).0, OK);
    }
    let after = f.get_f64(&[Y, 0]);
    assert_eq!(unsafe { fmi3SetFMUState(f.c, s) }, OK);
    assert_eq!(f.get_f64(&[0]).1, vec![1.0]);
    for t in 1..5 {
        assert_eq!(f.step(f64::from(t), 1.0).0, OK);
    }
    assert_eq!(f.get_f64(&[Y, 0]), after);
    // Into another instance through the bytes.
    let g = Fmu3::new();
    let mut restored = null_mut();
    assert_eq!(
        unsafe { fmi3DeserializeFMUState(g.c, blob.as_ptr(), blob.len(), &mut restored) },
        OK
    );
    assert_eq!(unsafe { fmi3SetFMUState(g.c, restored) }, OK);
    for t in 1..5 {
        assert_eq!(g.step(f64::from(t), 1.0).0, OK);
    }
    assert_eq!(g.get_f64(&[Y, 0]), after);
    assert_eq!(unsafe { fmi3FreeFMUState(g.c, &mut restored) }, OK);
    assert!(restored.is_null());
    // One flipped bit is refused, and the instance goes back to a stored state.
    let mut bad = blob.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 1;
    let mut out = null_mut();
    assert_eq!(
        unsafe { fmi3DeserializeFMUState(f.c, bad.as_ptr(), bad.len(), &mut out) },
        ERROR
    );
    assert!(
        f.last()
            .message
            .starts_with("fmi3DeserializeFMUState: refused"),
        "{:?}",
        f.last()
    );
    assert_eq!(unsafe { fmi3SetFMUState(f.c, s) }, OK);
    assert_eq!(f.step(1.0, 1.0).0, OK);
    // A state of the FMI 2.0 face carries its GUID, not this token: refused.
    let fmi2_blob = fmu_export::codec::encode(
        &fmu_export::guid::<Toy>(),
        &fmu_export::instance::Snapshot {
            model: Toy::default(),
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            dirty: true,
            held: Vec::new(),
        },
    );
    let mut out = null_mut();
    let s2 = unsafe { fmi3DeserializeFMUState(g.c, fmi2_blob.as_ptr(), fmi2_blob.len(), &mut out) };
    assert_eq!(s2, ERROR);
    // A pointer that is not one of ours is refused, never dereferenced.
    let g = Fmu3::new();
    let bogus = 0x1234usize as *mut c_void;
    assert_eq!(unsafe { fmi3SetFMUState(g.c, bogus) }, ERROR);
    assert!(g.last().message.contains("FMUState"), "{:?}", g.last());
}

#[test]
fn a_panic_becomes_fatal_and_never_unwinds_into_the_importer() {
    let f = Fmu3::new();
    assert_eq!(f.set_f64(&[PANIC_AT], &[0.0]), OK);
    f.init();
    assert_eq!(f.step(0.0, 1.0).0, FATAL);
    let last = f.last();
    assert_eq!(last.status, FATAL);
    assert!(
        last.message
            .starts_with("fmi3DoStep: internal error (panic: toy panics"),
        "{last:?}"
    );
    assert_eq!(unsafe { fmi3Reset(f.c) }, OK);
    f.init();
    assert_eq!(f.step(0.0, 1.0).0, OK);
}
