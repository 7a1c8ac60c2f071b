//! Property-based fuzzing of the export layer: random sequences of FMI calls with
//! random arguments (legal and illegal states, unknown references, wrong types,
//! NaN/inf, out-of-range values, corrupted FMU-state blobs) driven through the C
//! functions by the in-process harness, against a shadow of the FMI 2.0 state
//! machine written independently of the layer's own table.
//!
//! Used by `fmu-export/tests/fuzz_sequences.rs` (toy model, which can panic and
//! discard) and by `tests/importer/tests/fuzz_models.rs` (BpvPlant, BpvController).
#![allow(dead_code)]

use fmu_export::harness::{Harness, StateHandle};
use fmu_export::instance::{Call, State};
use fmu_export::{Access, Causality, FmuModel, VarType, Variability};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, TestRunner};

pub const OK: u32 = 0;
pub const WARNING: u32 = 1;
pub const DISCARD: u32 = 2;
pub const ERROR: u32 = 3;
pub const FATAL: u32 = 4;

/// What one model allows the fuzzer to do.
pub struct Target {
    /// Values drawn for these references come only from the given list (parameters
    /// such as an RK4 step whose tiny values would make a step take minutes).
    pub restricted: &'static [(u32, &'static [f64])],
    /// The model may legitimately panic (fmi2Fatal) or discard (the toy does).
    pub may_fail: bool,
    /// Outputs must be finite whenever a get succeeds (FMI.md item 19).
    pub finite_outputs: bool,
}

/// One FMI call.
#[derive(Debug, Clone)]
pub enum Op {
    /// The next legal step of a normal run from wherever the shadow is: setup, enter
    /// and exit initialization, a step by the given size, reset after an end state.
    /// Keeps random sequences from spending all their calls in the error state.
    Advance(f64),
    Setup(f64, Option<f64>),
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    /// Step from the FMU's time plus an offset (usually 0) by h.
    DoStep(f64, f64),
    SetReal(Vec<(u32, f64)>),
    SetInteger(Vec<(u32, i32)>),
    SetBoolean(Vec<(u32, bool)>),
    SetString(Vec<u32>),
    GetReal(Vec<u32>),
    GetInteger(Vec<u32>),
    GetBoolean(Vec<u32>),
    GetString(Vec<u32>),
    GetState,
    UpdateState(usize),
    SetState(usize),
    FreeState(usize),
    Serialize(usize),
    /// Deserialize blob `i`, damaged as `Damage`.
    Deserialize(usize, Damage),
    SetDebugLogging(bool, Vec<&'static str>),
    LastSuccessfulTime,
    Terminated,
    /// A status query the FMU cannot answer (fmi2GetIntegerStatus, say): fmi2Discard.
    UnavailableStatus(u8),
    NotProvided(u8),
}

#[derive(Debug, Clone, Copy)]
pub enum Damage {
    None,
    Flip(usize, u8),
    Truncate(usize),
    Append(u8),
}

/// The shadow of an instance: machine state and the times the layer keeps.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Shadow {
    state: State,
    time: f64,
    start: f64,
    stop: Option<f64>,
}

impl Shadow {
    fn fresh() -> Self {
        Self {
            state: State::Instantiated,
            time: 0.0,
            start: 0.0,
            stop: None,
        }
    }
}

/// The FMI 2.0 co-simulation table (standard section 4.2.4) as this project
/// implements it, written independently of `fmu_export::instance::allowed`.
fn legal(op: &Op, s: State) -> bool {
    use State::*;
    let get = matches!(
        s,
        InitializationMode | StepComplete | StepFailed | Terminated | Error
    );
    let set = matches!(s, Instantiated | InitializationMode | StepComplete);
    let state_fns = !matches!(s, Error | Fatal);
    match op {
        Op::Advance(_) => true,
        Op::Setup(..) | Op::EnterInit => s == Instantiated,
        Op::ExitInit => s == InitializationMode,
        Op::Terminate => matches!(s, StepComplete | StepFailed),
        Op::Reset => true,
        Op::DoStep(..) => s == StepComplete,
        Op::SetReal(_) | Op::SetInteger(_) | Op::SetBoolean(_) | Op::SetString(_) => set,
        Op::GetReal(_) | Op::GetInteger(_) | Op::GetBoolean(_) | Op::GetString(_) => get,
        Op::GetState | Op::UpdateState(_) | Op::Serialize(_) => state_fns,
        // The way back from fmi2Error (FMI 2.0.2 section 2.1.3).
        Op::SetState(_) => s != Fatal,
        Op::Deserialize(..) => state_fns,
        Op::FreeState(_) => true,
        Op::SetDebugLogging(..) => s != Fatal,
        Op::LastSuccessfulTime | Op::Terminated | Op::UnavailableStatus(_) => {
            matches!(s, StepComplete | StepFailed | Terminated)
        }
        Op::NotProvided(k) => match k % 4 {
            0 => matches!(
                s,
                InitializationMode | StepComplete | StepFailed | Terminated
            ),
            1 => set,
            2 => matches!(s, StepComplete | StepFailed | Terminated),
            _ => false,
        },
    }
}

fn c_name(op: &Op) -> &'static str {
    match op {
        Op::Advance(_) => "(advance)",
        Op::Setup(..) => "fmi2SetupExperiment",
        Op::EnterInit => "fmi2EnterInitializationMode",
        Op::ExitInit => "fmi2ExitInitializationMode",
        Op::Terminate => "fmi2Terminate",
        Op::Reset => "fmi2Reset",
        Op::DoStep(..) => "fmi2DoStep",
        Op::SetReal(_) => "fmi2SetReal",
        Op::SetInteger(_) => "fmi2SetInteger",
        Op::SetBoolean(_) => "fmi2SetBoolean",
        Op::SetString(_) => "fmi2SetString",
        Op::GetReal(_) => "fmi2GetReal",
        Op::GetInteger(_) => "fmi2GetInteger",
        Op::GetBoolean(_) => "fmi2GetBoolean",
        Op::GetString(_) => "fmi2GetString",
        Op::GetState | Op::UpdateState(_) => "fmi2GetFMUstate",
        Op::SetState(_) => "fmi2SetFMUstate",
        Op::FreeState(_) => "fmi2FreeFMUstate",
        Op::Serialize(_) => "fmi2SerializedFMUstateSize",
        Op::Deserialize(..) => "fmi2DeSerializeFMUstate",
        Op::SetDebugLogging(..) => "fmi2SetDebugLogging",
        Op::LastSuccessfulTime => "fmi2GetRealStatus",
        Op::Terminated => "fmi2GetBooleanStatus",
        Op::UnavailableStatus(k) => unavailable_status(*k).0,
        Op::NotProvided(k) => match k % 4 {
            0 => "fmi2GetDirectionalDerivative",
            1 => "fmi2SetRealInputDerivatives",
            2 => "fmi2GetRealOutputDerivatives",
            _ => "fmi2CancelStep",
        },
    }
}

/// The status queries the FMU cannot answer: function and kind.
fn unavailable_status(k: u8) -> (&'static str, u32) {
    use fmu_export::ffi::*;
    [
        ("fmi2GetIntegerStatus", FMI2_DO_STEP_STATUS),
        ("fmi2GetIntegerStatus", FMI2_PENDING_STATUS),
        ("fmi2GetStringStatus", FMI2_PENDING_STATUS),
        ("fmi2GetStatus", FMI2_PENDING_STATUS),
        ("fmi2GetRealStatus", FMI2_TERMINATED),
        ("fmi2GetBooleanStatus", FMI2_LAST_SUCCESSFUL_TIME),
    ][usize::from(k) % 6]
}

/// The categories this FMU declares.
const KNOWN_CATEGORIES: [&str; 6] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

// ---------------------------------------------------------------------------------
// Strategies

fn reals_of<M: FmuModel>(t: &Target) -> Vec<(u32, Vec<f64>)> {
    M::variables()
        .iter()
        .filter(|v| matches!(v.access, Access::Real { .. }))
        .map(|v| {
            if let Some((_, list)) = t.restricted.iter().find(|(vr, _)| *vr == v.vr) {
                return (v.vr, list.to_vec());
            }
            let mut xs = vec![
                0.0,
                1.0,
                -1.0,
                f64::NAN,
                f64::INFINITY,
                -f64::INFINITY,
                1e300,
            ];
            if let VarType::Real {
                min, max, start, ..
            } = v.ty
            {
                // The start value (a valid one) as often as all the others together.
                xs.extend(start.map(|s| vec![s; 12]).unwrap_or_default());
                for b in [min, max].into_iter().flatten().filter(|b| b.is_finite()) {
                    xs.extend([b, b - 1.0, b + 1.0, b - 1e-9]);
                }
            }
            (v.vr, xs)
        })
        .collect()
}

fn ints_of<M: FmuModel>() -> Vec<(u32, Vec<i32>)> {
    M::variables()
        .iter()
        .filter(|v| matches!(v.access, Access::Integer { .. }))
        .map(|v| {
            let mut xs = vec![0, 1, 2, 3, -1, i32::MAX, i32::MIN];
            if let VarType::Integer {
                min, max, start, ..
            } = v.ty
            {
                xs.extend(start);
                for b in [min, max].into_iter().flatten() {
                    xs.extend([b, b.saturating_sub(1), b.saturating_add(1)]);
                }
            }
            (v.vr, xs)
        })
        .collect()
}

fn any_vr<M: FmuModel>() -> BoxedStrategy<u32> {
    let known: Vec<u32> = M::variables().iter().map(|v| v.vr).collect();
    prop_oneof![
        40 => proptest::sample::select(known),
        1 => any::<u32>(),
        1 => proptest::sample::select(vec![0u32, 9999, u32::MAX]),
    ]
    .boxed()
}

fn real_pair(table: Vec<(u32, Vec<f64>)>) -> BoxedStrategy<(u32, f64)> {
    proptest::sample::select(table)
        .prop_flat_map(|(vr, xs)| {
            (
                Just(vr),
                prop_oneof![3 => proptest::sample::select(xs), 1 => -2000.0..2000.0f64],
            )
        })
        .boxed()
}

fn int_pair(table: Vec<(u32, Vec<i32>)>) -> BoxedStrategy<(u32, i32)> {
    proptest::sample::select(table)
        .prop_flat_map(|(vr, xs)| (Just(vr), proptest::sample::select(xs)))
        .boxed()
}

fn time() -> BoxedStrategy<f64> {
    proptest::sample::select(vec![
        0.0,
        28800.0,
        43200.0,
        64800.0,
        86400.0 * 3.0 + 100.0,
        -3600.0,
        1e7,
        f64::NAN,
        f64::INFINITY,
    ])
    .boxed()
}

pub fn op<M: FmuModel>(t: &Target) -> BoxedStrategy<Op> {
    let reals = reals_of::<M>(t);
    let ints = ints_of::<M>();
    let real = real_pair(reals);
    let int: BoxedStrategy<(u32, i32)> = if ints.is_empty() {
        (any::<u32>(), any::<i32>()).boxed()
    } else {
        prop_oneof![4 => int_pair(ints), 1 => (any_vr::<M>(), any::<i32>())].boxed()
    };
    let unknown_real = (any_vr::<M>(), -10.0..10.0f64);
    let reals_vec = proptest::collection::vec(prop_oneof![20 => real, 1 => unknown_real], 0..4);
    let h = proptest::sample::select(vec![
        0.1,
        0.5,
        1.0,
        2.5,
        7.3,
        0.05,
        1e-3,
        0.0,
        -1.0,
        f64::NAN,
        f64::INFINITY,
    ]);
    let offset = prop_oneof![8 => Just(0.0), 1 => Just(1.0), 1 => Just(1e-12)];
    let cats = proptest::collection::vec(
        proptest::sample::select(vec![
            "logEvents",
            "logStatusWarning",
            "logStatusDiscard",
            "logStatusError",
            "logStatusFatal",
            "logAll",
            "logStatusPending",
            "logNothing",
            "%s%n",
        ]),
        0..3,
    );
    let stop = prop_oneof![
        2 => Just(None),
        2 => proptest::sample::select(vec![3600.0, 86400.0, 0.5]).prop_map(Some),
        1 => Just(Some(-1.0)),
    ];
    let damage = prop_oneof![
        3 => Just(Damage::None),
        2 => (any::<usize>(), 1..=255u8).prop_map(|(i, b)| Damage::Flip(i, b)),
        1 => any::<usize>().prop_map(Damage::Truncate),
        1 => any::<u8>().prop_map(Damage::Append),
    ];
    // 0 stands for "terminate".
    let advance =
        proptest::sample::select(vec![1.0, 0.5, 0.1, 2.5, 0.3, 1.0, 0.0]).prop_map(Op::Advance);
    prop_oneof![
        60 => advance,
        3 => (time(), stop).prop_map(|(s, d)| Op::Setup(s, d.map(|d| s + d))),
        3 => Just(Op::EnterInit),
        3 => Just(Op::ExitInit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        10 => (offset, h).prop_map(|(o, h)| Op::DoStep(o, h)),
        8 => reals_vec.prop_map(Op::SetReal),
        3 => proptest::collection::vec(int, 0..3).prop_map(Op::SetInteger),
        2 => proptest::collection::vec((any_vr::<M>(), any::<bool>()), 0..3)
            .prop_map(Op::SetBoolean),
        1 => proptest::collection::vec(any_vr::<M>(), 0..2).prop_map(Op::SetString),
        4 => proptest::collection::vec(any_vr::<M>(), 0..6).prop_map(Op::GetReal),
        2 => proptest::collection::vec(any_vr::<M>(), 0..3).prop_map(Op::GetInteger),
        2 => proptest::collection::vec(any_vr::<M>(), 0..3).prop_map(Op::GetBoolean),
        1 => proptest::collection::vec(any_vr::<M>(), 0..2).prop_map(Op::GetString),
        3 => Just(Op::GetState),
        1 => (0..4usize).prop_map(Op::UpdateState),
        3 => (0..4usize).prop_map(Op::SetState),
        1 => (0..4usize).prop_map(Op::FreeState),
        2 => (0..4usize).prop_map(Op::Serialize),
        3 => ((0..4usize), damage).prop_map(|(i, d)| Op::Deserialize(i, d)),
        1 => (any::<bool>(), cats).prop_map(|(on, c)| Op::SetDebugLogging(on, c)),
        1 => Just(Op::LastSuccessfulTime),
        1 => Just(Op::Terminated),
        1 => any::<u8>().prop_map(Op::UnavailableStatus),
        1 => any::<u8>().prop_map(Op::NotProvided),
    ]
    .boxed()
}

// ---------------------------------------------------------------------------------
// Running a sequence against the shadow

/// What the setters must decide, predicted from the variable table.
/// A value to set: reference and exactly one of Real, Integer, Boolean.
type SetItem = (u32, Option<f64>, Option<i32>, Option<bool>);

/// `None`: the values are acceptable one by one, but tunables set while stepping must
/// also pass the model's whole-set validation, which the shadow does not predict.
fn set_verdict<M: FmuModel>(s: State, items: &[SetItem]) -> Option<bool> {
    let each = set_each_ok::<M>(s, items);
    let tunes = items.iter().any(|&(vr, ..)| {
        M::variables()
            .iter()
            .any(|v| v.vr == vr && v.causality == Causality::Parameter)
    });
    if each && tunes && s == State::StepComplete {
        None
    } else {
        Some(each)
    }
}

fn set_each_ok<M: FmuModel>(s: State, items: &[SetItem]) -> bool {
    items.iter().all(|&(vr, real, int, boolean)| {
        let Some(v) = M::variables().iter().find(|v| v.vr == vr) else {
            return false;
        };
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            return false;
        }
        if s == State::StepComplete
            && v.causality == Causality::Parameter
            && v.variability != Variability::Tunable
        {
            return false;
        }
        // The declaration decides (range, exclusive minimum, choices, items).
        match (v.ty, real, int, boolean) {
            (VarType::Real { .. }, Some(x), None, None) => v.check_real(x).is_ok(),
            (VarType::Integer { .. } | VarType::Enumeration { .. }, None, Some(x), None) => {
                v.check_integer(x).is_ok()
            }
            (VarType::Boolean { .. }, None, None, Some(x)) => v.check_boolean(x).is_ok(),
            _ => false,
        }
    })
}

/// As [`set_verdict`], for fmi2SetString of empty strings.
fn string_set_verdict<M: FmuModel>(s: State, vrs: &[u32]) -> Option<bool> {
    let each = vrs.iter().all(|&vr| {
        M::variables().iter().any(|v| {
            v.vr == vr
                && matches!(v.access, Access::String { .. })
                && matches!(v.causality, Causality::Parameter | Causality::Input)
                && !(s == State::StepComplete
                    && v.causality == Causality::Parameter
                    && v.variability != Variability::Tunable)
        })
    });
    let tunes = vrs.iter().any(|&vr| {
        M::variables()
            .iter()
            .any(|v| v.vr == vr && v.causality == Causality::Parameter)
    });
    // A tunable change while stepping also passes through `validate`.
    (!(each && tunes && s == State::StepComplete)).then_some(each)
}

fn get_verdict<M: FmuModel>(vrs: &[u32], kind: u8) -> bool {
    vrs.iter().all(|vr| {
        M::variables().iter().any(|v| {
            v.vr == *vr
                && matches!(
                    (kind, v.access),
                    (0, Access::Real { .. })
                        | (1, Access::Integer { .. })
                        | (2, Access::Boolean { .. })
                        | (3, Access::String { .. })
                )
        })
    })
}

fn damage(blob: &[u8], d: Damage) -> (Vec<u8>, bool) {
    let mut b = blob.to_vec();
    match d {
        Damage::None => (b, false),
        Damage::Flip(i, x) => {
            let i = i % b.len();
            b[i] ^= x;
            (b, true)
        }
        Damage::Truncate(n) => {
            b.truncate(n % b.len());
            (b, true)
        }
        Damage::Append(x) => {
            b.push(x);
            (b, true)
        }
    }
}

thread_local! {
    /// How often each machine state was the state a call was made in, and how often
    /// each status came back, on this thread (coverage of the fuzzing itself).
    static STATES_SEEN: std::cell::Cell<[u64; 7]> = const { std::cell::Cell::new([0; 7]) };
    static STATUSES_SEEN: std::cell::Cell<[u64; 5]> = const { std::cell::Cell::new([0; 5]) };
}

fn state_index(s: State) -> usize {
    match s {
        State::Instantiated => 0,
        State::InitializationMode => 1,
        State::StepComplete => 2,
        State::StepFailed => 3,
        State::Terminated => 4,
        State::Error => 5,
        State::Fatal => 6,
    }
}

/// Run `ops` on a fresh instance and check every answer against the shadow.
pub fn run<M: FmuModel>(t: &Target, ops: &[Op]) -> Result<(), TestCaseError> {
    let mut h = Harness::<M>::new("fuzz");
    let mut sh = Shadow::fresh();
    let mut slots: Vec<Option<(StateHandle, Shadow)>> = (0..4).map(|_| None).collect();
    let mut blobs: Vec<Vec<u8>> = Vec::new();
    let real_outputs = fmu_export::harness::real_output_vrs::<M>();
    for (i, op) in ops.iter().enumerate() {
        let resolved;
        let op = match op {
            Op::Advance(step) => {
                resolved = match sh.state {
                    State::Instantiated if sh.start == 0.0 => Op::Setup(28800.0, None),
                    State::Instantiated => Op::EnterInit,
                    State::InitializationMode => Op::ExitInit,
                    State::StepComplete => {
                        // Not past a stop time: then terminate instead.
                        if *step == 0.0 || sh.stop.is_some_and(|stop| sh.time + step > stop) {
                            Op::Terminate
                        } else {
                            Op::DoStep(0.0, *step)
                        }
                    }
                    _ => Op::Reset,
                };
                &resolved
            }
            op => op,
        };
        let before = h.log().len();
        let s0 = sh.state;
        let is_legal = legal(op, s0);
        // `None`: the shadow does not predict the outcome (validation, the model).
        let mut expect_ok: Option<bool> = None;
        let status = match op {
            Op::Advance(_) => unreachable!("resolved above"),
            Op::Setup(start, stop) => {
                let ok = start.is_finite() && stop.is_none_or(|s| s.is_finite() && s >= *start);
                expect_ok = Some(ok);
                let st = h.setup(*start, *stop);
                if st == OK {
                    sh.start = *start;
                    sh.stop = *stop;
                    sh.time = *start;
                }
                st
            }
            Op::EnterInit => {
                expect_ok = Some(true);
                let st = h.enter_init();
                if st == OK {
                    sh.state = State::InitializationMode;
                    sh.time = sh.start;
                }
                st
            }
            Op::ExitInit => {
                let st = h.exit_init();
                if st == OK {
                    sh.state = State::StepComplete;
                } else if is_legal {
                    let msgs: Vec<_> = h.log()[before..].to_vec();
                    prop_assert!(
                        msgs.iter().any(|r| r.message.contains("invalid parameter")),
                        "refused exit without naming a parameter: {msgs:?}"
                    );
                }
                st
            }
            Op::Terminate => {
                expect_ok = Some(true);
                let st = h.terminate();
                if st == OK {
                    sh.state = State::Terminated;
                }
                st
            }
            Op::Reset => {
                let st = h.reset();
                prop_assert_eq!(st, OK, "fmi2Reset must always work");
                sh = Shadow::fresh();
                st
            }
            Op::DoStep(offset, step) => {
                let tc = sh.time + offset;
                // The layer continues from the master's time once it is close to its own:
                // within 16 ulps of the time or 1e-9 of the step.
                let end = tc + step;
                let close = |a: f64, b: f64| {
                    let m = a.abs().max(b.abs());
                    let ulp = f64::from_bits(m.to_bits() + 1) - m;
                    (a - b).abs() <= (16.0 * ulp).max(1e-9 * step)
                };
                let plausible = *step > 0.0
                    && step.is_finite()
                    && close(tc, sh.time)
                    && end != tc
                    && sh.stop.is_none_or(|stop| end <= stop || close(end, stop));
                if !plausible {
                    expect_ok = Some(false);
                } else if !t.may_fail {
                    expect_ok = Some(true);
                }
                let st = h.do_step(tc, *step);
                match st {
                    OK => sh.time = end,
                    DISCARD => sh.state = State::StepFailed,
                    FATAL => sh.state = State::Fatal,
                    _ => {}
                }
                if st == DISCARD || st == FATAL {
                    prop_assert!(t.may_fail && is_legal, "status {} from fmi2DoStep", st);
                }
                st
            }
            Op::SetReal(items) => {
                let vrs: Vec<u32> = items.iter().map(|x| x.0).collect();
                let xs: Vec<f64> = items.iter().map(|x| x.1).collect();
                let spec: Vec<_> = items
                    .iter()
                    .map(|&(v, x)| (v, Some(x), None, None))
                    .collect();
                expect_ok = set_verdict::<M>(s0, &spec);
                h.set_real(&vrs, &xs)
            }
            Op::SetInteger(items) => {
                let vrs: Vec<u32> = items.iter().map(|x| x.0).collect();
                let xs: Vec<i32> = items.iter().map(|x| x.1).collect();
                let spec: Vec<_> = items
                    .iter()
                    .map(|&(v, x)| (v, None, Some(x), None))
                    .collect();
                expect_ok = set_verdict::<M>(s0, &spec);
                h.set_integer(&vrs, &xs)
            }
            Op::SetBoolean(items) => {
                let vrs: Vec<u32> = items.iter().map(|x| x.0).collect();
                let xs: Vec<bool> = items.iter().map(|x| x.1).collect();
                let spec: Vec<_> = items
                    .iter()
                    .map(|&(v, x)| (v, None, None, Some(x)))
                    .collect();
                expect_ok = set_verdict::<M>(s0, &spec);
                h.set_boolean(&vrs, &xs)
            }
            Op::SetString(vrs) => {
                // Empty strings: legal for a String variable, refused by the toy's
                // validation later, which fmi2ExitInitializationMode must then name.
                expect_ok = string_set_verdict::<M>(s0, vrs);
                h.set_string(vrs)
            }
            Op::GetReal(vrs) => {
                expect_ok = Some(get_verdict::<M>(vrs, 0));
                let (st, values) = h.get_real(vrs);
                if st == OK && t.finite_outputs {
                    prop_assert!(values.iter().all(|x| x.is_finite()), "{:?}", values);
                }
                st
            }
            Op::GetInteger(vrs) => {
                expect_ok = Some(get_verdict::<M>(vrs, 1));
                h.get_integer(vrs).0
            }
            Op::GetBoolean(vrs) => {
                expect_ok = Some(get_verdict::<M>(vrs, 2));
                h.get_boolean(vrs).0
            }
            Op::GetString(vrs) => {
                expect_ok = Some(get_verdict::<M>(vrs, 3));
                let (st, texts) = h.get_strings(vrs);
                if st == OK {
                    prop_assert!(texts.iter().all(Option::is_some), "{:?}", texts);
                }
                st
            }
            Op::GetState => {
                expect_ok = Some(true);
                let (st, handle) = h.get_state();
                prop_assert_eq!(st == OK, handle.is_some());
                if let Some(handle) = handle {
                    // Into the first free slot, else replace slot 0.
                    let k = slots.iter().position(Option::is_none).unwrap_or(0);
                    if let Some((old, _)) = slots[k].take() {
                        prop_assert_eq!(h.free_state(old), OK);
                    }
                    slots[k] = Some((handle, sh));
                }
                st
            }
            Op::UpdateState(k) => match &mut slots[*k] {
                Some((handle, saved)) => {
                    expect_ok = Some(true);
                    let st = h.update_state(handle);
                    if st == OK {
                        *saved = sh;
                    }
                    st
                }
                None => continue,
            },
            Op::SetState(k) => match &slots[*k] {
                Some((handle, saved)) => {
                    expect_ok = Some(true);
                    let saved = *saved;
                    let st = h.set_state(handle);
                    if st == OK {
                        sh = saved;
                        // Bit for bit: the restored instance saves the same bytes.
                        let (_, want) = h.serialize(handle);
                        let (_, now) = h.get_state();
                        let now = now.expect("a restored state can be saved");
                        let (_, got) = h.serialize(&now);
                        prop_assert_eq!(h.free_state(now), OK);
                        prop_assert!(got == want, "fmi2SetFMUstate is not bit for bit");
                    }
                    st
                }
                None => continue,
            },
            Op::FreeState(k) => match slots[*k].take() {
                Some((handle, _)) => {
                    expect_ok = Some(true);
                    h.free_state(handle)
                }
                None => continue,
            },
            Op::Serialize(k) => match &slots[*k] {
                Some((handle, _)) => {
                    expect_ok = Some(true);
                    let (st, bytes) = h.serialize(handle);
                    if st == OK {
                        blobs.push(bytes);
                    }
                    st
                }
                None => continue,
            },
            Op::Deserialize(k, d) => {
                if blobs.is_empty() {
                    continue;
                }
                let (bytes, damaged) = damage(&blobs[k % blobs.len()], *d);
                expect_ok = Some(!damaged || bytes == blobs[k % blobs.len()]);
                let (st, handle) = h.deserialize(&bytes);
                prop_assert_eq!(st == OK, handle.is_some());
                if let Some(handle) = handle {
                    prop_assert_eq!(h.free_state(handle), OK);
                }
                st
            }
            Op::SetDebugLogging(on, cats) => {
                let st = h.set_debug_logging(*on, cats);
                if is_legal {
                    // Unknown categories: fmi2Warning, and the instance goes on.
                    let all_known = cats.iter().all(|c| KNOWN_CATEGORIES.contains(c));
                    prop_assert_eq!(st, if all_known { OK } else { WARNING });
                }
                st
            }
            Op::UnavailableStatus(k) => {
                let (func, kind) = unavailable_status(*k);
                let st = match func {
                    "fmi2GetIntegerStatus" => h.integer_status(kind).0,
                    "fmi2GetStringStatus" => h.string_status(kind),
                    "fmi2GetStatus" => h.status(kind).0,
                    "fmi2GetRealStatus" => h.real_status(kind).0,
                    _ => h.boolean_status(kind).0,
                };
                if is_legal {
                    prop_assert_eq!(st, DISCARD, "{} of kind {}", func, kind);
                }
                st
            }
            Op::LastSuccessfulTime => {
                expect_ok = Some(true);
                let (st, time) = h.last_successful_time();
                if st == OK {
                    prop_assert!(time.is_finite());
                }
                st
            }
            Op::Terminated => {
                expect_ok = Some(true);
                let (st, term) = h.terminated();
                if st == OK {
                    prop_assert_eq!(term, sh.state == State::StepFailed);
                }
                st
            }
            Op::NotProvided(k) => {
                expect_ok = Some(false);
                let call = [
                    Call::GetDirectionalDerivative,
                    Call::SetRealInputDerivatives,
                    Call::GetRealOutputDerivatives,
                    Call::CancelStep,
                ][usize::from(k % 4)];
                h.not_provided(call)
            }
        };
        STATES_SEEN.with(|c| {
            let mut a = c.get();
            a[state_index(s0)] += 1;
            c.set(a);
        });
        STATUSES_SEEN.with(|c| {
            let mut a = c.get();
            if let Some(x) = a.get_mut(status as usize) {
                *x += 1;
            }
            c.set(a);
        });
        let log = h.log();
        let new = &log[before..];
        let ctx = || format!("op {i} {op:?} in {s0:?} -> {status}; log {new:?}");
        prop_assert!(
            status != WARNING || matches!(op, Op::SetDebugLogging(..)),
            "fmi2Warning only for an unknown log category: {}",
            ctx()
        );
        for r in new {
            prop_assert!(
                !r.category.is_empty() && !r.instance.is_empty(),
                "{}",
                ctx()
            );
            let cat = match r.status {
                OK => "logEvents|logAll",
                WARNING => "logStatusWarning",
                DISCARD => "logStatusDiscard",
                ERROR => "logStatusError",
                _ => "logStatusFatal",
            };
            prop_assert!(cat.split('|').any(|c| c == r.category), "{}", ctx());
        }
        if !is_legal {
            prop_assert_eq!(status, ERROR, "illegal call accepted: {}", ctx());
            prop_assert!(
                new.iter()
                    .any(|r| r.status == ERROR && r.message.contains("illegal call sequence")),
                "no illegal-call-sequence line: {}",
                ctx()
            );
        } else if let Some(ok) = expect_ok {
            if ok {
                prop_assert!(
                    status == OK || (t.may_fail && matches!(status, DISCARD | FATAL)),
                    "legal call refused: {}",
                    ctx()
                );
            } else {
                prop_assert_eq!(status, ERROR, "bad call accepted: {}", ctx());
            }
        }
        if status == ERROR {
            let name = c_name(op);
            prop_assert!(
                new.iter()
                    .any(|r| r.status == ERROR && r.message.contains(name)),
                "an error without a line naming {}: {}",
                name,
                ctx()
            );
            if sh.state != State::Fatal {
                sh.state = State::Error;
            }
        }
        if status == FATAL {
            prop_assert!(new.iter().any(|r| r.status == FATAL), "{}", ctx());
        }
        // Outputs are finite in every state that may read them.
        if t.finite_outputs && legal(&Op::GetReal(vec![]), sh.state) {
            let (st, values) = h.get_real(&real_outputs);
            prop_assert_eq!(st, OK, "{}", ctx());
            prop_assert!(
                values.iter().all(|x| x.is_finite()),
                "{}: {:?}",
                ctx(),
                values
            );
        }
    }
    // Whatever happened, the instance resets and runs again.
    prop_assert_eq!(h.reset(), OK);
    h.init(28800.0, None);
    for slot in &mut slots {
        if let Some((handle, _)) = slot.take() {
            prop_assert_eq!(h.free_state(handle), OK);
        }
    }
    Ok(())
}

/// Cases per model: `PROPTEST_CASES` or `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// Fuzz `M` with `n` random sequences of up to `len` calls; returns the number of
/// calls made.
pub fn fuzz<M: FmuModel>(t: &'static Target, n: u32, len: usize) -> u64 {
    let config = Config {
        cases: n,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let calls = std::sync::atomic::AtomicU64::new(0);
    let strategy = proptest::collection::vec(op::<M>(t), 1..len);
    let result = runner.run(&strategy, |ops| {
        calls.fetch_add(ops.len() as u64, std::sync::atomic::Ordering::Relaxed);
        run::<M>(t, &ops)
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    calls.into_inner()
}

/// Calls made on this thread per machine state: Instantiated, InitializationMode,
/// StepComplete, StepFailed, Terminated, Error, Fatal.
pub fn states_seen() -> [u64; 7] {
    STATES_SEEN.with(std::cell::Cell::get)
}

/// Statuses returned on this thread: OK, Warning, Discard, Error, Fatal.
pub fn statuses_seen() -> [u64; 5] {
    STATUSES_SEEN.with(std::cell::Cell::get)
}
