//! One FMU instance as safe Rust: the FMI 2.0 co-simulation state machine, variable
//! access through the model's table, stepping, and FMU state snapshots. The C
//! functions in [`crate::ffi`] only convert pointers and call into this.

use std::ffi::{CStr, CString, c_char};
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::codec;
use crate::model::{
    Access, Causality, FmuModel, Problem, StepError, VarType, Variability, Variable,
};

/// fmi2Status, as returned to the master.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[repr(i32)]
pub enum Status {
    /// fmi2OK.
    Ok = 0,
    /// fmi2Warning.
    Warning = 1,
    /// fmi2Discard.
    Discard = 2,
    /// fmi2Error.
    Error = 3,
    /// fmi2Fatal.
    Fatal = 4,
    /// fmi2Pending (never returned: steps are synchronous).
    Pending = 5,
}

/// The states of the FMI 2.0 co-simulation state machine (standard, section 4.2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Ready for fmi2DoStep.
    StepComplete,
    /// fmi2DoStep returned fmi2Discard.
    StepFailed,
    /// After fmi2Terminate.
    Terminated,
    /// A call returned fmi2Error: only fmi2Get*, fmi2SetFMUstate, reset and free are
    /// allowed.
    Error,
    /// A panic was caught: only reset and free are allowed.
    Fatal,
}

/// The FMI functions whose legality depends on the state, for the call-sequence table.
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Get,
    Set,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializeFmuState,
    DeserializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

impl Call {
    /// The C function name, for messages.
    pub fn name(self, variant: &'static str) -> &'static str {
        if !variant.is_empty() {
            return variant;
        }
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Get => "fmi2Get*",
            Call::Set => "fmi2Set*",
            Call::GetFmuState => "fmi2GetFMUstate",
            Call::SetFmuState => "fmi2SetFMUstate",
            Call::FreeFmuState => "fmi2FreeFMUstate",
            Call::SerializeFmuState => "fmi2SerializeFMUstate",
            Call::DeserializeFmuState => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2Get*Status",
        }
    }
}

/// The call-sequence table: in which states each call is allowed (FMI 2.0, section
/// 4.2.4, co-simulation). fmi2GetVersion/GetTypesPlatform, fmi2Instantiate,
/// fmi2FreeInstance and fmi2Reset are allowed everywhere and are not listed.
///
/// After fmi2Error (FMI 2.0.2, section 2.1.3) the master may still read values
/// (fmi2Get*), go back to a state it stored before the error (fmi2SetFMUstate), reset
/// or free the instance; nothing else.
pub fn allowed(call: Call, state: State) -> bool {
    use State::*;
    let states: &[State] = match call {
        Call::SetDebugLogging => &[
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            Terminated,
            Error,
        ],
        Call::SetupExperiment | Call::EnterInitializationMode => &[Instantiated],
        Call::ExitInitializationMode => &[InitializationMode],
        Call::Terminate => &[StepComplete, StepFailed],
        Call::Get => &[
            InitializationMode,
            StepComplete,
            StepFailed,
            Terminated,
            Error,
        ],
        Call::Set => &[Instantiated, InitializationMode, StepComplete],
        Call::GetFmuState | Call::SerializeFmuState | Call::DeserializeFmuState => &[
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            Terminated,
        ],
        // The master's way back from fmi2Error: a state stored before the error.
        Call::SetFmuState => &[
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            Terminated,
            Error,
        ],
        // The master owns its FMU states: it can always give them back, also after a
        // caught panic, or they would leak.
        Call::FreeFmuState => &[
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            Terminated,
            Error,
            Fatal,
        ],
        Call::GetDirectionalDerivative => {
            &[InitializationMode, StepComplete, StepFailed, Terminated]
        }
        Call::SetRealInputDerivatives => &[Instantiated, InitializationMode, StepComplete],
        Call::GetRealOutputDerivatives => &[StepComplete, StepFailed, Terminated],
        Call::DoStep => &[StepComplete],
        // Legal only while a step is in progress (fmi2DoStep returned fmi2Pending),
        // which never happens: steps are synchronous.
        Call::CancelStep => &[],
        Call::GetStatus => &[StepComplete, StepFailed, Terminated],
    };
    states.contains(&state)
}

/// Where log messages go (the master's callback, or a test's recorder).
pub trait Logger {
    /// Deliver one message. `instance_name` is the name given to fmi2Instantiate,
    /// byte for byte; `category` is one of the declared log categories.
    fn log(&self, instance_name: &CStr, status: Status, category: &str, message: &str);
}

/// Bit of each declared log category in [`Instance`]'s category mask, by its position
/// in `model_description::LOG_CATEGORIES` (checked at compile time below).
const LOG_EVENTS: usize = 0;
const LOG_WARNING: usize = 1;
const LOG_DISCARD: usize = 2;
const LOG_ERROR: usize = 3;
const LOG_FATAL: usize = 4;
const LOG_ALL: usize = 5;

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

// The indices above name these categories; a reordered list fails the build.
const _: () = {
    let cats = model_description::LOG_CATEGORIES;
    assert!(cats.len() == 6);
    assert!(same(cats[LOG_EVENTS].0, "logEvents"));
    assert!(same(cats[LOG_WARNING].0, "logStatusWarning"));
    assert!(same(cats[LOG_DISCARD].0, "logStatusDiscard"));
    assert!(same(cats[LOG_ERROR].0, "logStatusError"));
    assert!(same(cats[LOG_FATAL].0, "logStatusFatal"));
    assert!(same(cats[LOG_ALL].0, "logAll"));
};

/// What `loggingOn = true` without categories enables: events and every status, but
/// not the per-call traces of `logAll`, which a master must ask for by name.
const DEFAULT_CATEGORIES: u8 = (1 << LOG_EVENTS)
    | (1 << LOG_WARNING)
    | (1 << LOG_DISCARD)
    | (1 << LOG_ERROR)
    | (1 << LOG_FATAL);

/// The category a message of this status is filed under.
fn category_of(status: Status) -> usize {
    match status {
        Status::Ok | Status::Pending => LOG_EVENTS,
        Status::Warning => LOG_WARNING,
        Status::Discard => LOG_DISCARD,
        Status::Error => LOG_ERROR,
        Status::Fatal => LOG_FATAL,
    }
}

/// Everything of an instance that a snapshot saves and restores.
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot<M> {
    /// The model (parameters and state).
    pub model: M,
    /// Machine state at the time of the snapshot.
    pub state: State,
    /// Current communication time.
    pub time: f64,
    /// From fmi2SetupExperiment.
    pub start_time: f64,
    /// From fmi2SetupExperiment (`None`: not defined).
    pub stop_time: Option<f64>,
    /// For fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub last_successful_time: f64,
    /// A step in initialization mode must re-run `initialize` before a get.
    pub dirty: bool,
    /// The last finite value of each computed Real (outputs, calculated parameters,
    /// locals, in table order): what fmi2GetReal returns for one that is not finite.
    pub held: Vec<f64>,
}

/// The longest message handed to the master's logger, bytes; a longer one is cut at a
/// character boundary and says how much was cut.
pub const MAX_MESSAGE: usize = 4096;

/// `message` cut to [`MAX_MESSAGE`] bytes.
pub fn capped(message: &str) -> std::borrow::Cow<'_, str> {
    if message.len() <= MAX_MESSAGE {
        return message.into();
    }
    let mut end = MAX_MESSAGE;
    while !message.is_char_boundary(end) {
        end -= 1;
    }
    format!(
        "{}... ({} more bytes not shown)",
        &message[..end],
        message.len() - end
    )
    .into()
}

/// Result of a call: the status plus, on failure, the message already logged.
pub type CallResult = Result<(), Status>;

/// The work one step would do, as a model declares it ([`FmuModel::step_work`]), so
/// that no fmi2DoStep runs unbounded (FMI.md item 28).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepWork {
    /// How many units the step needs (substeps, samples). A float, since a step of
    /// 1e308 s needs more than any integer holds.
    pub units: f64,
    /// What one unit is, plural, naming the parameter that sets it, e.g.
    /// `"RK4 substeps of integration.dt"`.
    pub unit: &'static str,
}

/// The most [`StepWork::units`] one fmi2DoStep may need; a longer step is refused with
/// fmi2Error naming this limit, and the master splits it into shorter ones.
pub const MAX_WORK_PER_STEP: f64 = 1e7;

/// An opaque `fmi2FMUstate`: the address of one of the instance's own snapshots. Only
/// ever compared with the addresses of those snapshots, never dereferenced, so a
/// foreign, stale or garbage pointer is simply not found.
pub type StatePtr = *mut std::ffi::c_void;

/// One FMU instance.
pub struct Instance<M: FmuModel> {
    /// As given to fmi2Instantiate, byte for byte (it need not be UTF-8).
    name: CString,
    logger: Box<dyn Logger>,
    logging_on: bool,
    /// Enabled categories, one bit per position in `LOG_CATEGORIES`.
    categories: u8,
    s: Snapshot<M>,
    /// Position in `M::variables()` of each value reference below its length
    /// (`u16::MAX`: none), see [`Instance::lookup`].
    by_vr: Box<[u16]>,
    /// The Real variables by value reference (dense like `by_vr`): the getter, and for
    /// an input its setter and bounds. fmi2GetReal and fmi2SetReal while stepping read
    /// only these few bytes per value instead of the variable's table row (168 bytes
    /// over three cache lines, which the physics between two calls has evicted); any
    /// other case, and any value to refuse, takes the general path.
    reals_by_vr: Box<[RealSlot<M>]>,
    /// Every Real the model computes, in table order: the outputs are checked after
    /// each step, and all are held at their last finite value.
    computed: Box<[Computed<M>]>,
    /// The computed Reals' values (one per `computed` entry), filled by
    /// [`FmuModel::computed_reals`] after each step; empty where the model does not
    /// provide them (or they failed the check at creation), and then each is read
    /// through its getter.
    reals: Box<[f64]>,
    /// The FMU states this instance handed out and the master has not freed. Boxed,
    /// so each keeps its address (the `fmi2FMUstate`) while the vector grows; dropped
    /// with the instance, so fmi2FreeInstance frees them all.
    states: Vec<Box<Snapshot<M>>>,
    /// The strings the last fmi2GetString returned: the FMU owns them, and they stay
    /// valid until the next fmi2GetString or fmi2FreeInstance (FMI 2.0 only promises
    /// until the next call into the instance).
    strings_out: Vec<CString>,
    /// The resources folder decoded from `fmuResourceLocation` (fmi2Instantiate), or
    /// why there is none, for [`FmuModel::load`]; kept over fmi2Reset like the logger.
    resources: Result<PathBuf, String>,
    /// Whether [`FmuModel::load`] may see other parameters than when it last ran:
    /// set by every fmi2Set*, fmi2SetFMUstate and fmi2Reset.
    load_pending: bool,
}

/// A Real variable as fmi2GetReal and fmi2SetReal need it while stepping.
struct RealSlot<M> {
    get: Option<fn(&M) -> f64>,
    /// Inputs only: settable while stepping with no validation of the whole set.
    input: Option<RealInput<M>>,
}

impl<M> Clone for RealSlot<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for RealSlot<M> {}

/// A Real input's setter and bounds, as [`Variable::check_real`] reads them: a value is
/// taken if finite, at least `lo` (more than `lo` if `lo_exclusive`) and at most `hi`.
struct RealInput<M> {
    set: fn(&mut M, f64),
    lo: f64,
    hi: f64,
    lo_exclusive: bool,
}

impl<M> Clone for RealInput<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for RealInput<M> {}

impl<M> RealInput<M> {
    /// What [`Variable::check_real`] accepts (no bound: ±∞ and not exclusive).
    #[inline]
    fn accepts(&self, x: f64) -> bool {
        let above_lo = if self.lo_exclusive {
            x > self.lo
        } else {
            x >= self.lo
        };
        x.is_finite() && above_lo && x <= self.hi
    }
}

/// A computed Real: value reference, getter, name, and whether it is an output.
#[derive(Clone, Copy)]
struct Computed<M> {
    vr: u32,
    get: fn(&M) -> f64,
    name: &'static str,
    output: bool,
}

/// Value references up to this bound are looked up in a per-instance table, larger
/// ones by binary search (the table would grow with the largest value reference).
const DENSE_VR_LIMIT: u32 = 4096;

/// Round-off allowed between the master's communication point and the FMU's time, in
/// units in the last place of that time: a master computing `t0 + k·h` and one adding
/// `h` step after step differ by a few.
const TIME_ULPS: f64 = 16.0;

/// Also allowed, as a fraction of the step: still far below anything a model resolves.
const TIME_STEP_FRACTION: f64 = 1e-9;

/// The distance from `x` to the next larger double.
fn ulp(x: f64) -> f64 {
    let x = x.abs();
    f64::from_bits(x.to_bits() + 1) - x
}

/// Do two times agree up to round-off? A few ulps of the times or a tiny fraction of
/// the step `h`, whichever is larger: never a tolerance that grows with |t| to seconds.
pub fn time_close(a: f64, b: f64, h: f64) -> bool {
    let tol = (TIME_ULPS * ulp(a.abs().max(b.abs()))).max(TIME_STEP_FRACTION * h.abs());
    (a - b).abs() <= tol
}

impl<M: FmuModel> Instance<M> {
    /// A new instance with every start value applied.
    pub fn new(name: &CStr, logger: Box<dyn Logger>, logging_on: bool) -> Self {
        let computed: Box<[Computed<M>]> = M::variables()
            .iter()
            .filter_map(|v| match v.access {
                Access::Real { get, .. }
                    if matches!(
                        v.causality,
                        Causality::Output | Causality::CalculatedParameter | Causality::Local
                    ) =>
                {
                    Some(Computed {
                        vr: v.vr,
                        get,
                        name: v.name,
                        output: v.causality == Causality::Output,
                    })
                }
                _ => None,
            })
            .collect();
        let s = Self::fresh_snapshot(computed.len());
        let reals = Self::batch_buffer(&s.model, &computed);
        Self {
            name: name.to_owned(),
            logger,
            logging_on,
            categories: if logging_on { DEFAULT_CATEGORIES } else { 0 },
            s,
            by_vr: Self::vr_table(),
            reals_by_vr: Self::real_slots(),
            computed,
            reals,
            states: Vec::new(),
            strings_out: Vec::new(),
            resources: Err("fmuResourceLocation is NULL".to_owned()),
            load_pending: true,
        }
    }

    /// The buffer for [`FmuModel::computed_reals`], if the model provides them and they
    /// are its getters' values here, in the order of `computed` (a safety net: a model
    /// whose batch disagrees with its table keeps working through the getters); else
    /// empty.
    fn batch_buffer(model: &M, computed: &[Computed<M>]) -> Box<[f64]> {
        let mut reals = vec![f64::NAN; computed.len()].into_boxed_slice();
        let agrees = model.computed_reals(&mut reals)
            && computed
                .iter()
                .zip(&reals)
                .all(|(c, x)| (c.get)(model).to_bits() == x.to_bits());
        if agrees { reals } else { Box::default() }
    }

    fn real_slots() -> Box<[RealSlot<M>]> {
        let none = RealSlot {
            get: None,
            input: None,
        };
        let vars = M::variables();
        let mut table = vec![none; Self::dense_len()];
        for v in vars {
            let (Some(slot), Access::Real { get, set }) = (table.get_mut(v.vr as usize), v.access)
            else {
                continue;
            };
            slot.get = Some(get);
            if let (
                Causality::Input,
                Some(set),
                VarType::Real {
                    min,
                    max,
                    min_exclusive,
                    ..
                },
            ) = (v.causality, set, v.ty)
            {
                slot.input = Some(RealInput {
                    set,
                    lo: min.unwrap_or(f64::NEG_INFINITY),
                    hi: max.unwrap_or(f64::INFINITY),
                    lo_exclusive: min_exclusive && min.is_some(),
                });
            }
        }
        table.into_boxed_slice()
    }

    /// Length of a table indexed by value reference: one past the largest below
    /// `DENSE_VR_LIMIT`.
    fn dense_len() -> usize {
        M::variables()
            .iter()
            .map(|v| v.vr)
            .filter(|&vr| vr < DENSE_VR_LIMIT)
            .max()
            .map_or(0, |vr| vr as usize + 1)
    }

    fn vr_table() -> Box<[u16]> {
        let vars = M::variables();
        if vars.len() >= usize::from(u16::MAX) {
            return Box::default(); // u16::MAX must mean "none": binary search only
        }
        let mut table = vec![u16::MAX; Self::dense_len()];
        for (i, v) in vars.iter().enumerate() {
            if let (Some(slot), Ok(i)) = (table.get_mut(v.vr as usize), u16::try_from(i)) {
                *slot = i;
            }
        }
        table.into_boxed_slice()
    }

    fn fresh_snapshot(n_computed: usize) -> Snapshot<M> {
        let mut model = M::default();
        apply_start_values(&mut model);
        Snapshot {
            model,
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            dirty: true,
            held: vec![0.0; n_computed],
        }
    }

    /// Remember the folder of `fmuResourceLocation` as fmi2Instantiate got it (`None`:
    /// NULL), decoded by [`crate::resources::resources_dir`].
    pub fn with_resource_location(mut self, location: Option<&[u8]>) -> Self {
        self.resources = crate::resources::resources_dir(location);
        self
    }

    /// The instance name given to fmi2Instantiate.
    pub fn name(&self) -> &CStr {
        &self.name
    }

    /// Current machine state.
    pub fn state(&self) -> State {
        self.s.state
    }

    /// Current communication time.
    pub fn time(&self) -> f64 {
        self.s.time
    }

    /// The model (for tests and benchmarks in the model crates).
    pub fn model(&self) -> &M {
        &self.s.model
    }

    /// How many FMU states this instance holds for the master.
    pub fn states_held(&self) -> usize {
        self.states.len()
    }

    /// Is a message of this status delivered? Errors and fatal messages always are
    /// ("always reports errors"); everything else only with logging on and its
    /// category (or `logAll`) enabled.
    fn enabled(&self, status: Status) -> bool {
        let bits = (1 << category_of(status)) | (1 << LOG_ALL);
        matches!(status, Status::Error | Status::Fatal)
            || (self.logging_on && self.categories & bits != 0)
    }

    /// Log a message if its category is enabled; errors and fatal messages always.
    pub fn log(&self, status: Status, message: &str) {
        if self.enabled(status) {
            self.log_always(status, message);
        }
    }

    /// Log a message whatever the settings, cut to [`MAX_MESSAGE`] bytes: a message may
    /// quote a model's data, and no data may flood the master's log.
    fn log_always(&self, status: Status, message: &str) {
        let name = model_description::LOG_CATEGORIES[category_of(status)].0;
        self.logger.log(&self.name, status, name, &capped(message));
    }

    /// [`Instance::log`] with a message that is only built when it is delivered.
    fn log_with(&self, status: Status, message: impl FnOnce() -> String) {
        if self.enabled(status) {
            self.log(status, &message());
        }
    }

    /// Trace a call in the `logAll` category; the message is only built when enabled.
    pub fn trace(&self, message: impl FnOnce() -> String) {
        if self.logging_on && self.categories & (1 << LOG_ALL) != 0 {
            let name = model_description::LOG_CATEGORIES[LOG_ALL].0;
            self.logger.log(&self.name, Status::Ok, name, &message());
        }
    }

    /// Log `message` as an error of `func`, enter the error state and return fmi2Error.
    ///
    /// Every fmi2Error enters the error state, a refused value included: FMI 2.0.2
    /// section 2.1.3 says the simulation cannot go on with the instance after
    /// fmi2Error. What it allows then (fmi2Get*, fmi2SetFMUstate to a state stored
    /// before, fmi2Reset, fmi2FreeInstance) works; see [`allowed`].
    pub fn fail(&mut self, func: &str, message: &str) -> Status {
        self.log(Status::Error, &format!("{func}: {message}"));
        if self.s.state != State::Fatal {
            self.s.state = State::Error;
        }
        Status::Error
    }

    /// A caught panic: log it and enter the fatal state.
    pub fn fatal(&mut self, func: &str, message: &str) -> Status {
        self.log(
            Status::Fatal,
            &format!("{func}: internal error (panic: {message}); reset or free the instance"),
        );
        self.s.state = State::Fatal;
        Status::Fatal
    }

    /// Check the call-sequence table; on an illegal call log and return the error.
    pub fn check(&mut self, call: Call, func: &'static str) -> CallResult {
        // The calls of every communication step, while stepping: allowed (see the
        // table), answered without searching it.
        let stepping_call = matches!(call, Call::Get | Call::Set | Call::DoStep);
        if (stepping_call && self.s.state == State::StepComplete) || allowed(call, self.s.state) {
            Ok(())
        } else {
            let state = self.s.state;
            let why = if call == Call::CancelStep {
                " (steps are synchronous: fmi2DoStep never returns fmi2Pending, so there \
                 is never a step in progress to cancel)"
            } else {
                ""
            };
            Err(self.fail(
                call.name(func),
                &format!("illegal call sequence: not allowed in state {state:?}{why}"),
            ))
        }
    }

    /// fmi2SetDebugLogging. The known categories are applied; an unknown one gives
    /// fmi2Warning naming it (masters ask for names of the standard this FMU does not
    /// declare) and changes nothing else.
    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<Status, Status> {
        self.check(Call::SetDebugLogging, "")?;
        let cats = &model_description::LOG_CATEGORIES;
        let mut bits = 0u8;
        let mut unknown = Vec::new();
        for c in categories {
            match cats.iter().position(|(n, _)| n == c) {
                Some(i) => bits |= 1 << i,
                None => unknown.push(*c),
            }
        }
        self.logging_on = logging_on;
        if categories.is_empty() {
            self.categories = if logging_on { DEFAULT_CATEGORIES } else { 0 };
        } else if logging_on {
            // "If loggingOn = fmi2True and nCategories > 0, then only debug messages
            // according to the categories argument shall be output" (FMI 2.0, 2.1.5).
            self.categories = bits;
        } else {
            self.categories &= !bits;
        }
        if unknown.is_empty() {
            return Ok(Status::Ok);
        }
        // Delivered whenever logging is on, whatever the categories: it is about the
        // categories themselves.
        if logging_on {
            let known: Vec<&str> = cats.iter().map(|(n, _)| *n).collect();
            let msg = format!(
                "fmi2SetDebugLogging: unknown log category {} ignored (this FMU declares {}); \
                 the others are applied",
                unknown
                    .iter()
                    .map(|c| format!("{c:?}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                known.join(", ")
            );
            let name = cats[LOG_WARNING].0;
            self.logger.log(&self.name, Status::Warning, name, &msg);
        }
        Ok(Status::Warning)
    }

    /// fmi2SetupExperiment (the tolerance is not used: the integrators are fixed-step).
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult {
        self.check(Call::SetupExperiment, "")?;
        if !start_time.is_finite() {
            return Err(self.fail(
                "fmi2SetupExperiment",
                &format!("startTime = {start_time} is not finite"),
            ));
        }
        if let Some(stop) = stop_time
            && !(stop.is_finite() && stop >= start_time)
        {
            return Err(self.fail(
                "fmi2SetupExperiment",
                &format!(
                    "stopTime = {stop} must be finite and not before startTime = {start_time}"
                ),
            ));
        }
        self.s.start_time = start_time;
        self.s.stop_time = stop_time;
        self.s.time = start_time;
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.check(Call::EnterInitializationMode, "")?;
        self.s.state = State::InitializationMode;
        self.s.time = self.s.start_time;
        self.refresh();
        self.log(Status::Ok, "entered initialization mode");
        Ok(())
    }

    /// Recompute initial outputs if anything was set since the last computation.
    fn refresh(&mut self) {
        if self.s.dirty {
            self.s.model.initialize(self.s.start_time);
            self.s.dirty = false;
            // Only a step is refused for a non-finite output; here it is just not held.
            let _ = self.hold_finite();
        }
    }

    /// Remember the value of every computed Real that is finite now, and name the first
    /// output that is not. One pass, since it runs after every step. Holding the finite
    /// values even when some output is not changes nothing a master can read: fmi2GetReal
    /// returns a finite value itself, and the held value only of one that is not.
    fn hold_finite(&mut self) -> Option<&'static str> {
        let mut non_finite_output = None;
        let batched = !self.reals.is_empty() && self.s.model.computed_reals(&mut self.reals);
        for (i, (c, held)) in self.computed.iter().zip(self.s.held.iter_mut()).enumerate() {
            let x = if batched {
                self.reals[i]
            } else {
                (c.get)(&self.s.model)
            };
            if x.is_finite() {
                *held = x;
            } else if c.output && non_finite_output.is_none() {
                non_finite_output = Some(c.name);
            }
        }
        non_finite_output
    }

    /// fmi2ExitInitializationMode: validate the parameter set as a whole and report
    /// every problem, then load the model's data ([`FmuModel::load`]) and end
    /// initialisation. Warnings about the data are delivered whatever the logging
    /// settings (masters run with logging off and would never learn that values were
    /// invented), and make the call return fmi2Warning.
    pub fn exit_initialization_mode(&mut self) -> Result<Status, Status> {
        const F: &str = "fmi2ExitInitializationMode";
        self.check(Call::ExitInitializationMode, "")?;
        let problems = self.s.model.validate();
        if !problems.is_empty() {
            return Err(self.refuse_problems(F, &problems));
        }
        let warnings = match self
            .s
            .model
            .load(self.resources.as_deref().map_err(|e| e.as_str()))
        {
            Ok(w) => w,
            Err(message) => return Err(self.fail(F, &message)),
        };
        let start = self.s.start_time;
        if let Err(message) = self.s.model.exit_initialization(start) {
            return Err(self.fail(F, &message));
        }
        for w in &warnings {
            self.log_always(Status::Warning, &format!("{F}: {w}"));
        }
        self.s.dirty = true;
        self.refresh();
        self.s.state = State::StepComplete;
        self.s.last_successful_time = self.s.time;
        self.log(Status::Ok, "initialization complete");
        Ok(if warnings.is_empty() {
            Status::Ok
        } else {
            Status::Warning
        })
    }

    /// Log every problem, then fail with their count.
    fn refuse_problems(&mut self, func: &str, problems: &[Problem]) -> Status {
        for p in problems {
            self.log(Status::Error, &format!("{func}: invalid parameter {p}"));
        }
        let n = problems.len();
        self.fail(
            func,
            &format!("{n} invalid parameter value(s); see the messages above"),
        )
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> CallResult {
        self.check(Call::Terminate, "")?;
        self.s.state = State::Terminated;
        Ok(())
    }

    /// fmi2Reset: every start value and the time, as after fmi2Instantiate. Logging
    /// settings are the master's, not the model's, and are kept; so are the FMU states
    /// the master holds.
    pub fn reset(&mut self) {
        self.s = Self::fresh_snapshot(self.computed.len());
        self.load_pending = true;
        self.log(Status::Ok, "reset");
    }

    /// The variable of value reference `vr`. Every fmi2Get/fmi2Set looks up each of
    /// its value references, about ten per coupled communication step, so the common
    /// case is a table index (about 1 ns) rather than a binary search over the
    /// variable table (about 5 ns).
    fn lookup(&self, vr: u32) -> Option<&'static Variable<M>> {
        let vars = M::variables();
        match self.by_vr.get(vr as usize) {
            Some(&i) => vars.get(usize::from(i)),
            None => vars
                .binary_search_by_key(&vr, |v| v.vr)
                .ok()
                .map(|i| &vars[i]),
        }
    }

    fn prepare_get(&mut self, func: &'static str, vrs: &[u32], n_values: usize) -> CallResult {
        self.check(Call::Get, func)?;
        if vrs.len() != n_values {
            return Err(self.fail(func, "value and reference arrays differ in length"));
        }
        if self.s.state == State::InitializationMode {
            // The initial unknowns a master reads now must be those of the data the
            // parameters name (a weather file's site and first values), not defaults;
            // reading a parameter back needs no data.
            let computed = |v: &Variable<M>| {
                matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter | Causality::Local
                )
            };
            if self.load_pending && vrs.iter().any(|&vr| self.lookup(vr).is_some_and(computed)) {
                let resources = self.resources.as_deref().map_err(|e| e.as_str());
                if let Err(message) = self.s.model.load(resources) {
                    return Err(self.fail(func, &message));
                }
                self.load_pending = false;
                self.s.dirty = true;
            }
            self.refresh();
        }
        Ok(())
    }

    /// Shared body of the typed getters: `read` picks the getter of the matching
    /// type out of a variable's access, `None` for a variable of another type.
    fn get_values<T>(
        &mut self,
        func: &'static str,
        ty: &str,
        vrs: &[u32],
        values: &mut [T],
        read: impl Fn(&Self, Access<M>, u32) -> Option<T>,
    ) -> CallResult {
        self.prepare_get(func, vrs, values.len())?;
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            match self.lookup(vr).and_then(|v| read(self, v.access, vr)) {
                Some(x) => *out = x,
                None => return Err(self.unknown_vr(func, vr, ty)),
            }
        }
        Ok(())
    }

    /// The held value of computed Real `vr` (the rare path: its value is not finite).
    fn held(&self, vr: u32) -> Option<f64> {
        let i = self.computed.iter().position(|c| c.vr == vr)?;
        self.s.held.get(i).copied()
    }

    /// fmi2GetReal. A computed value that is not finite (after a failed step) is
    /// returned as its last finite value, as the log said when it happened.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        if self.s.state == State::StepComplete && vrs.len() == values.len() {
            // While stepping: the same values (getter, or the held value of one that is
            // not finite) from the compact table; an unknown or non-Real reference takes
            // the general path, which reports it.
            let all_real = vrs.iter().zip(values.iter_mut()).all(|(&vr, out)| {
                match self.reals_by_vr.get(vr as usize).and_then(|r| r.get) {
                    Some(get) => {
                        let x = get(&self.s.model);
                        *out = if x.is_finite() {
                            x
                        } else {
                            self.held(vr).unwrap_or(x)
                        };
                        true
                    }
                    None => false,
                }
            });
            if all_real {
                return Ok(());
            }
        }
        self.get_values("fmi2GetReal", "Real", vrs, values, |me, a, vr| match a {
            Access::Real { get, .. } => {
                let x = get(&me.s.model);
                Some(if x.is_finite() {
                    x
                } else {
                    me.held(vr).unwrap_or(x)
                })
            }
            _ => None,
        })
    }

    /// fmi2GetInteger (also Enumeration variables).
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> CallResult {
        self.get_values(
            "fmi2GetInteger",
            "Integer",
            vrs,
            values,
            |me, a, _| match a {
                Access::Integer { get, .. } => Some(get(&me.s.model)),
                _ => None,
            },
        )
    }

    /// fmi2GetBoolean, into FMI Booleans (1 or 0) so that the C boundary needs no
    /// buffer of its own.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [i32]) -> CallResult {
        self.get_values(
            "fmi2GetBoolean",
            "Boolean",
            vrs,
            values,
            |me, a, _| match a {
                Access::Boolean { get, .. } => Some(i32::from(get(&me.s.model))),
                _ => None,
            },
        )
    }

    /// fmi2GetString: each value as a pointer to a NUL-terminated copy that this
    /// instance owns (see `strings_out`). The previous call's copies are dropped
    /// first; a refused call leaves `values` unwritten.
    pub fn get_string(&mut self, vrs: &[u32], values: &mut [*const c_char]) -> CallResult {
        const F: &str = "fmi2GetString";
        self.prepare_get(F, vrs, values.len())?;
        self.strings_out.clear();
        for &vr in vrs {
            let Some((v, get)) = self.lookup(vr).and_then(|v| match v.access {
                Access::String { get, .. } => Some((v, get)),
                _ => None,
            }) else {
                self.strings_out.clear();
                return Err(self.unknown_vr(F, vr, "String"));
            };
            match CString::new(get(&self.s.model)) {
                Ok(c) => self.strings_out.push(c),
                Err(_) => {
                    self.strings_out.clear();
                    let msg = format!(
                        "{} holds a NUL character, which a C string cannot hold",
                        v.name
                    );
                    return Err(self.fail(F, &msg));
                }
            }
        }
        for (out, c) in values.iter_mut().zip(&self.strings_out) {
            *out = c.as_ptr();
        }
        Ok(())
    }

    /// fmi2SetString, from the master's C strings (`None`: a NULL pointer). Every
    /// string is checked (not NULL, UTF-8, settable now) before any is applied; the
    /// model keeps its own copy.
    pub fn set_string(&mut self, vrs: &[u32], values: &[Option<&CStr>]) -> CallResult {
        const F: &str = "fmi2SetString";
        self.check(Call::Set, F)?;
        if vrs.len() != values.len() {
            return Err(self.fail(F, "value and reference arrays differ in length"));
        }
        let mut texts = Vec::with_capacity(values.len());
        for (&vr, value) in vrs.iter().zip(values) {
            let Some(v) = self.lookup(vr) else {
                return Err(self.fail(F, &format!("unknown value reference {vr}")));
            };
            let text = match value.map(|c| c.to_str()) {
                Some(Ok(text)) => text,
                Some(Err(e)) => {
                    let msg = format!(
                        "refused {} = {:?}: not UTF-8 ({e})",
                        v.name,
                        value.map(|c| c.to_string_lossy()).unwrap_or_default()
                    );
                    return Err(self.fail(F, &msg));
                }
                None => {
                    return Err(self.fail(F, &format!("refused {}: the value is NULL", v.name)));
                }
            };
            texts.push(Quoted(text));
        }
        self.set_values(
            F,
            vrs,
            &texts,
            |v, x| v.check_string(x.0),
            |v, m, x| {
                if let Access::String { set: Some(set), .. } = v.access {
                    set(m, x.0)
                }
            },
        )
    }

    fn unknown_vr(&mut self, func: &str, vr: u32, ty: &str) -> Status {
        let msg = match self.lookup(vr) {
            Some(v) => format!("value reference {vr} ({}) is not a {ty} variable", v.name),
            None => format!("unknown value reference {vr}"),
        };
        self.fail(func, &msg)
    }

    /// May this variable be set in the current state? `Err(reason)` if not.
    fn settable(&self, v: &Variable<M>) -> Result<(), String> {
        let is_input_or_param = matches!(v.causality, Causality::Input | Causality::Parameter);
        if !is_input_or_param {
            return Err(format!(
                "{} is a{} {:?}, which cannot be set",
                v.name,
                if v.causality == Causality::Output {
                    "n"
                } else {
                    ""
                },
                v.causality
            ));
        }
        if self.s.state == State::StepComplete
            && v.causality == Causality::Parameter
            && v.variability != Variability::Tunable
        {
            return Err(format!(
                "{} is a fixed parameter and cannot be changed after initialization",
                v.name
            ));
        }
        Ok(())
    }

    /// Shared body of the typed setters: check every value first, then apply them
    /// all, so that a refused call changes nothing. Tunable parameters set while
    /// stepping are applied tentatively: the whole parameter set must then pass the
    /// validation of fmi2ExitInitializationMode, or everything is rolled back.
    fn set_values<T: Copy + std::fmt::Display>(
        &mut self,
        func: &'static str,
        vrs: &[u32],
        values: &[T],
        check: impl Fn(&Variable<M>, T) -> Result<(), String>,
        apply: impl Fn(&Variable<M>, &mut M, T),
    ) -> CallResult {
        self.check(Call::Set, func)?;
        if vrs.len() != values.len() {
            return Err(self.fail(func, "value and reference arrays differ in length"));
        }
        // All or nothing: check every value first, then apply them. The second pass
        // looks the variables up again (cheap, see `lookup`) rather than collecting
        // them in a Vec, so that a set does not allocate: it sits in every
        // communication step of a co-simulation.
        let mut tunes = false;
        // Every refused value of the call is named (a String allocates only then).
        let mut refused = String::new();
        for (&vr, &x) in vrs.iter().zip(values) {
            let Some(v) = self.lookup(vr) else {
                return Err(self.fail(func, &format!("unknown value reference {vr}")));
            };
            if let Err(why) = self.settable(v).and_then(|()| check(v, x)) {
                if !refused.is_empty() {
                    refused.push_str("; ");
                }
                refused.push_str(&format!("{} = {x}: {why}", v.name));
            }
            tunes |= v.causality == Causality::Parameter;
        }
        if !refused.is_empty() {
            return Err(self.fail(func, &format!("refused {refused}")));
        }
        let stepping = self.s.state == State::StepComplete;
        // Only a tunable changed between steps needs the copy: inputs, the common
        // case, are set without it.
        let before = (stepping && tunes).then(|| self.s.model.clone());
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Some(v) = self.lookup(vr) {
                apply(v, &mut self.s.model, x);
            }
        }
        if let Some(before) = before {
            let problems = self.s.model.validate();
            if !problems.is_empty() {
                self.s.model = before;
                return Err(self.refuse_problems(func, &problems));
            }
        }
        if !stepping {
            self.s.dirty = true;
            self.load_pending = true;
        }
        Ok(())
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        // While stepping, inputs that all pass their bounds are applied in order from
        // the compact table: what the general path does then (no parameter among them,
        // so no validation of the set, and nothing to mark dirty). Anything else, a
        // value to refuse included, takes the general path with its messages.
        if self.s.state == State::StepComplete && vrs.len() == values.len() {
            let input = |vr: u32| self.reals_by_vr.get(vr as usize).and_then(|r| r.input);
            let fine = vrs
                .iter()
                .zip(values)
                .all(|(&vr, &x)| input(vr).is_some_and(|i| i.accepts(x)));
            if fine {
                for (&vr, &x) in vrs.iter().zip(values) {
                    if let Some(i) = self.reals_by_vr.get(vr as usize).and_then(|r| r.input) {
                        (i.set)(&mut self.s.model, x);
                    }
                }
                return Ok(());
            }
        }
        self.set_values("fmi2SetReal", vrs, values, check_real, |v, m, x| {
            if let Access::Real { set: Some(set), .. } = v.access {
                set(m, x)
            }
        })
    }

    /// fmi2SetInteger (also Enumeration variables).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        self.set_values("fmi2SetInteger", vrs, values, check_integer, |v, m, x| {
            if let Access::Integer { set: Some(set), .. } = v.access {
                set(m, x)
            }
        })
    }

    /// fmi2SetBoolean, from FMI Booleans (0 is false, anything else true).
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        self.set_values("fmi2SetBoolean", vrs, values, check_boolean, |v, m, x| {
            if let Access::Boolean { set: Some(set), .. } = v.access {
                set(m, x != 0)
            }
        })
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, current: f64, h: f64) -> Result<Status, Status> {
        const F: &str = "fmi2DoStep";
        self.check(Call::DoStep, F)?;
        if !(h > 0.0 && h.is_finite()) {
            return Err(self.fail(
                F,
                &format!("communicationStepSize = {h} must be positive and finite"),
            ));
        }
        if !(current.is_finite() && time_close(current, self.s.time, h)) {
            let t = self.s.time;
            return Err(self.fail(
                F,
                &format!("currentCommunicationPoint = {current} does not match the FMU time {t}"),
            ));
        }
        // From here on the master's time is the time: it is close to ours (checked
        // above), and adding h to our own copy step after step would drift by round-off
        // (about 1e-7 s after 68,000 steps of 0.1 s), which models that snap to a grid
        // would see as a sliver step.
        let end = current + h;
        if end == current {
            return Err(self.fail(
                F,
                &format!(
                    "communicationStepSize = {h} does not advance time: {current} + {h} is \
                     {current} in double precision"
                ),
            ));
        }
        if let Some(stop) = self.s.stop_time
            && end > stop
            && !time_close(end, stop, h)
        {
            return Err(self.fail(
                F,
                &format!(
                    "a step to t = {end} goes past the stop time {stop} set in fmi2SetupExperiment"
                ),
            ));
        }
        if let Some(w) = self.s.model.step_work(current, h)
            && (w.units.is_nan() || w.units > MAX_WORK_PER_STEP)
        {
            return Err(self.fail(
                F,
                &format!(
                    "communicationStepSize = {h} would need {:e} {}, more than the limit of \
                     {MAX_WORK_PER_STEP:e} per fmi2DoStep; take shorter communication steps",
                    w.units, w.unit
                ),
            ));
        }
        self.trace(|| format!("{F}(t = {current}, h = {h})"));
        match self.s.model.do_step(current, h) {
            Ok(()) => {}
            Err(StepError::Discard {
                message,
                last_successful_time,
            }) => return Ok(self.discard(&message, last_successful_time)),
            Err(StepError::Error(message)) => return Err(self.fail(F, &message)),
        }
        // A safety net rather than physics: a non-finite output is never handed to a
        // master as if it were a result.
        if let Some(name) = self.hold_finite() {
            let t = self.s.time;
            return Ok(self.discard(&format!("output {name} is not finite after the step"), t));
        }
        self.s.time = end;
        self.s.last_successful_time = end;
        if self.enabled(Status::Ok) {
            let me = &*self;
            me.s.model.report_events(current, h, &mut |event| {
                me.log(Status::Ok, &format!("t = {end}: {event}"));
            });
        }
        Ok(Status::Ok)
    }

    fn discard(&mut self, message: &str, last_successful_time: f64) -> Status {
        self.log_with(Status::Discard, || format!("fmi2DoStep: {message}"));
        self.s.state = State::StepFailed;
        self.s.last_successful_time = last_successful_time;
        for (c, &held) in self.computed.iter().zip(&self.s.held) {
            let x = (c.get)(&self.s.model);
            if !x.is_finite() {
                self.log_with(Status::Discard, || {
                    format!(
                        "fmi2DoStep: {} is {x} after the failed step; fmi2GetReal returns its \
                         last finite value {held}",
                        c.name
                    )
                });
            }
        }
        Status::Discard
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&mut self) -> Result<f64, Status> {
        self.check(Call::GetStatus, "fmi2GetRealStatus")?;
        Ok(self.s.last_successful_time)
    }

    /// fmi2GetBooleanStatus(fmi2Terminated): true once a step has failed, since the
    /// model cannot go on from there without a reset.
    pub fn terminated(&mut self) -> Result<bool, Status> {
        self.check(Call::GetStatus, "fmi2GetBooleanStatus")?;
        Ok(self.s.state == State::StepFailed)
    }

    /// A status query this FMU cannot answer (a kind it does not have, or asked
    /// through the function of another type): fmi2Discard, and the instance stays
    /// usable, as FMI 2.0.2 section 4.2.3 says.
    pub fn status_not_available(&mut self, func: &'static str, kind: u32) -> Status {
        if let Err(s) = self.check(Call::GetStatus, func) {
            return s;
        }
        self.log_with(Status::Discard, || {
            format!(
                "{func}: status kind {kind} is not available through {func} (steps are \
                 synchronous; this FMU answers fmi2GetStatus(fmi2DoStepStatus), \
                 fmi2GetRealStatus(fmi2LastSuccessfulTime) and \
                 fmi2GetBooleanStatus(fmi2Terminated))"
            )
        });
        Status::Discard
    }

    /// Where `p` is among this instance's states, comparing addresses only.
    fn find_state(&self, p: StatePtr) -> Option<usize> {
        self.states
            .iter()
            .position(|b| std::ptr::eq(&**b, p.cast::<Snapshot<M>>()))
    }

    fn not_a_state(&mut self, func: &str, p: StatePtr) -> Status {
        self.fail(
            func,
            &format!(
                "FMUstate {p:p} is not a state of this instance (not handed out by it, or \
                 already freed)"
            ),
        )
    }

    /// Hand out a new state holding `snapshot`.
    fn keep_state(&mut self, snapshot: Snapshot<M>) -> StatePtr {
        let mut b = Box::new(snapshot);
        let p: StatePtr = (&mut *b as *mut Snapshot<M>).cast();
        self.states.push(b);
        p
    }

    /// fmi2GetFMUstate: `existing` NULL asks for a new state, else it must be one of
    /// ours, which is overwritten. Returns the state.
    pub fn get_state(&mut self, existing: StatePtr) -> Result<StatePtr, Status> {
        const F: &str = "fmi2GetFMUstate";
        self.check(Call::GetFmuState, F)?;
        if existing.is_null() {
            return Ok(self.keep_state(self.s.clone()));
        }
        match self.find_state(existing) {
            Some(i) => {
                (*self.states[i]).clone_from(&self.s);
                Ok(existing)
            }
            None => Err(self.not_a_state(F, existing)),
        }
    }

    /// fmi2SetFMUstate: afterwards the instance is as it was when the state was taken,
    /// also when it was in the error state before.
    pub fn set_state(&mut self, p: StatePtr) -> CallResult {
        const F: &str = "fmi2SetFMUstate";
        self.check(Call::SetFmuState, F)?;
        match self.find_state(p) {
            Some(i) => {
                self.s.clone_from(&self.states[i]);
                self.load_pending = true;
                Ok(())
            }
            None => Err(self.not_a_state(F, p)),
        }
    }

    /// fmi2FreeFMUstate; NULL is fine.
    pub fn free_state(&mut self, p: StatePtr) -> CallResult {
        const F: &str = "fmi2FreeFMUstate";
        self.check(Call::FreeFmuState, F)?;
        if p.is_null() {
            return Ok(());
        }
        match self.find_state(p) {
            Some(i) => {
                self.states.swap_remove(i);
                Ok(())
            }
            None => Err(self.not_a_state(F, p)),
        }
    }

    /// fmi2SerializedFMUstateSize and fmi2SerializeFMUstate: the bytes of state `p`.
    pub fn serialize_state(
        &mut self,
        func: &'static str,
        guid: &str,
        p: StatePtr,
    ) -> Result<Vec<u8>, Status> {
        self.check(Call::SerializeFmuState, func)?;
        match self.find_state(p) {
            Some(i) => Ok(codec::encode(guid, &self.states[i])),
            None => Err(self.not_a_state(func, p)),
        }
    }

    /// fmi2DeSerializeFMUstate: a new state from bytes, refused unless the frame is
    /// intact and its content could have been saved by this FMU (see
    /// [`Instance::snapshot_problems`]).
    pub fn deserialize_state(&mut self, guid: &str, bytes: &[u8]) -> Result<StatePtr, Status> {
        const F: &str = "fmi2DeSerializeFMUstate";
        self.check(Call::DeserializeFmuState, F)?;
        let snapshot = match codec::decode::<M>(guid, bytes) {
            Ok(s) => s,
            Err(why) => return Err(self.fail(F, &format!("refused: {why}"))),
        };
        let problems = self.snapshot_problems(&snapshot);
        if !problems.is_empty() {
            for p in &problems {
                self.log(Status::Error, &format!("{F}: refused: {p}"));
            }
            let n = problems.len();
            return Err(self.fail(
                F,
                &format!("refused: the state has {n} problem(s); see the messages above"),
            ));
        }
        Ok(self.keep_state(snapshot))
    }

    /// Everything wrong with a decoded snapshot, as a master would be told about a
    /// parameter set: settable variables within their declared bounds, the whole
    /// parameter set valid once initialised (as fmi2ExitInitializationMode and
    /// every tunable change since guaranteed), the model's own state consistent
    /// ([`FmuModel::validate_state`]), and the layer's times and held values sane.
    pub fn snapshot_problems(&self, s: &Snapshot<M>) -> Vec<String> {
        let mut out = Vec::new();
        for v in M::variables() {
            if !matches!(v.causality, Causality::Input | Causality::Parameter) {
                continue;
            }
            let verdict = match v.access {
                Access::Real { get, .. } => {
                    let x = get(&s.model);
                    check_real(v, x).map_err(|why| format!("{} = {x}: {why}", v.name))
                }
                Access::Integer { get, .. } => {
                    let x = get(&s.model);
                    check_integer(v, x).map_err(|why| format!("{} = {x}: {why}", v.name))
                }
                Access::Boolean { .. } => Ok(()),
                Access::String { get, .. } => {
                    let x = get(&s.model);
                    v.check_string(x)
                        .map_err(|why| format!("{} = {x:?}: {why}", v.name))
                }
            };
            out.extend(verdict.err());
        }
        if matches!(
            s.state,
            State::StepComplete | State::StepFailed | State::Terminated
        ) {
            out.extend(s.model.validate().iter().map(Problem::to_string));
        }
        out.extend(s.model.validate_state().iter().map(Problem::to_string));
        let times = [
            ("time", s.time),
            ("start time", s.start_time),
            ("last successful time", s.last_successful_time),
        ];
        for (what, t) in times {
            if !t.is_finite() {
                out.push(format!("its {what} {t} is not finite"));
            }
        }
        if s.time < s.start_time {
            out.push(format!(
                "its time {} is before its start time {}",
                s.time, s.start_time
            ));
        }
        if let Some(stop) = s.stop_time
            && !(stop.is_finite() && stop >= s.start_time)
        {
            out.push(format!(
                "its stop time {stop} is not finite or before its start time {}",
                s.start_time
            ));
        }
        if s.held.len() != self.computed.len() || s.held.iter().any(|x| !x.is_finite()) {
            out.push(format!(
                "its {} held output values are not the {} finite values this FMU keeps",
                s.held.len(),
                self.computed.len()
            ));
        }
        out
    }
}

/// A string value in messages: quoted, so that an empty or padded value shows.
#[derive(Clone, Copy)]
struct Quoted<'a>(&'a str);

impl std::fmt::Display for Quoted<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}", self.0)
    }
}

fn check_real<M: FmuModel>(v: &Variable<M>, x: f64) -> Result<(), String> {
    v.check_real(x)
}

fn check_integer<M: FmuModel>(v: &Variable<M>, x: i32) -> Result<(), String> {
    v.check_integer(x)
}

fn check_boolean<M: FmuModel>(v: &Variable<M>, x: i32) -> Result<(), String> {
    // fmi2Boolean: any non-zero value is true.
    v.check_boolean(x != 0)
}

/// Apply every start value of the table (instantiate and reset).
fn apply_start_values<M: FmuModel>(model: &mut M) {
    for v in M::variables() {
        match (v.ty, v.access) {
            (VarType::Real { start: Some(x), .. }, Access::Real { set: Some(set), .. }) => {
                set(model, x)
            }
            (
                VarType::Integer { start: Some(x), .. }
                | VarType::Enumeration { start: Some(x), .. },
                Access::Integer { set: Some(set), .. },
            ) => set(model, x),
            (VarType::Boolean { start: Some(x) }, Access::Boolean { set: Some(set), .. }) => {
                set(model, x)
            }
            (VarType::String { start: Some(x) }, Access::String { set: Some(set), .. }) => {
                set(model, x)
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod message_tests {
    use super::*;

    #[test]
    fn long_messages_are_cut_at_a_character_boundary_saying_so() {
        assert_eq!(capped("short"), "short");
        let long = "é".repeat(MAX_MESSAGE); // 2 bytes each
        let c = capped(&long);
        assert!(c.len() < MAX_MESSAGE + 64, "{}", c.len());
        assert!(
            c.ends_with(&format!("({} more bytes not shown)", MAX_MESSAGE)),
            "{c}"
        );
    }
}
