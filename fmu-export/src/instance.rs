//! One FMU instance as safe Rust: the FMI 2.0 co-simulation state machine, variable
//! access through the model's table, stepping, and FMU state snapshots. The C
//! functions in [`crate::ffi`] only convert pointers and call into this.

use serde::{Deserialize, Serialize};

use crate::model::{Access, Causality, FmuModel, StepError, VarType, Variability, Variable};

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
    /// A call returned fmi2Error: only reset, free and a few queries are allowed.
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
        Call::GetFmuState
        | Call::SetFmuState
        | Call::SerializeFmuState
        | Call::DeserializeFmuState => &[
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            Terminated,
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
        // Steps never run asynchronously, so there is never a step to cancel.
        Call::CancelStep => &[],
        Call::GetStatus => &[StepComplete, StepFailed, Terminated],
    };
    states.contains(&state)
}

/// Where log messages go (the master's callback, or a test's recorder).
pub trait Logger {
    /// Deliver one message. `category` is one of the declared log categories.
    fn log(&self, instance_name: &str, status: Status, category: &str, message: &str);
}

/// Index of each declared log category (same order as
/// `model_description::LOG_CATEGORIES`).
const LOG_EVENTS: usize = 0;
const LOG_WARNING: usize = 1;
const LOG_ERROR: usize = 2;
const LOG_FATAL: usize = 3;
const LOG_ALL: usize = 4;

/// The category a message of this status is filed under.
fn category_of(status: Status) -> usize {
    match status {
        Status::Ok | Status::Pending => LOG_EVENTS,
        Status::Warning => LOG_WARNING,
        Status::Discard | Status::Error => LOG_ERROR,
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
}

/// Result of a call: the status plus, on failure, the message already logged.
pub type CallResult = Result<(), Status>;

/// One FMU instance.
pub struct Instance<M: FmuModel> {
    name: String,
    logger: Box<dyn Logger>,
    logging_on: bool,
    categories: [bool; 5],
    s: Snapshot<M>,
    /// Position in `M::variables()` of each value reference below its length
    /// (`u16::MAX`: none), see [`Instance::lookup`].
    by_vr: Box<[u16]>,
    /// Getter and name of every Real output, for the check after each step.
    real_outputs: Box<[RealOutput<M>]>,
}

/// A Real output's getter and name.
type RealOutput<M> = (fn(&M) -> f64, &'static str);

/// Value references up to this bound are looked up in a per-instance table, larger
/// ones by binary search (the table would grow with the largest value reference).
const DENSE_VR_LIMIT: u32 = 4096;

/// Relative tolerance for comparing communication points with the FMU's own time.
const TIME_TOLERANCE: f64 = 1e-9;

fn time_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

impl<M: FmuModel> Instance<M> {
    /// A new instance with every start value applied.
    pub fn new(name: &str, logger: Box<dyn Logger>, logging_on: bool) -> Self {
        Self {
            name: name.to_owned(),
            logger,
            logging_on,
            categories: [true; 5],
            s: Self::fresh_snapshot(),
            by_vr: Self::vr_table(),
            real_outputs: M::variables()
                .iter()
                .filter_map(|v| match v.access {
                    Access::Real { get, .. } if v.causality == Causality::Output => {
                        Some((get, v.name))
                    }
                    _ => None,
                })
                .collect(),
        }
    }

    /// The table of [`Instance::lookup`]: every value reference below
    /// [`DENSE_VR_LIMIT`] mapped to its row.
    fn vr_table() -> Box<[u16]> {
        let vars = M::variables();
        if vars.len() >= usize::from(u16::MAX) {
            return Box::default(); // u16::MAX must mean "none": binary search only
        }
        let len = vars
            .iter()
            .map(|v| v.vr)
            .filter(|&vr| vr < DENSE_VR_LIMIT)
            .max()
            .map_or(0, |vr| vr as usize + 1);
        let mut table = vec![u16::MAX; len];
        for (i, v) in vars.iter().enumerate() {
            if let (Some(slot), Ok(i)) = (table.get_mut(v.vr as usize), u16::try_from(i)) {
                *slot = i;
            }
        }
        table.into_boxed_slice()
    }

    fn fresh_snapshot() -> Snapshot<M> {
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
        }
    }

    /// The instance name given to fmi2Instantiate.
    pub fn name(&self) -> &str {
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

    /// Log a message if its category is enabled; errors and fatal messages always.
    pub fn log(&self, status: Status, message: &str) {
        let cat = category_of(status);
        let always = matches!(status, Status::Error | Status::Fatal | Status::Discard);
        if always || (self.logging_on && (self.categories[cat] || self.categories[LOG_ALL])) {
            let name = model_description::LOG_CATEGORIES[cat].0;
            self.logger.log(&self.name, status, name, message);
        }
    }

    /// Trace a call in the `logAll` category; the message is only built when enabled.
    pub fn trace(&self, message: impl FnOnce() -> String) {
        if self.logging_on && self.categories[LOG_ALL] {
            let name = model_description::LOG_CATEGORIES[LOG_ALL].0;
            self.logger.log(&self.name, Status::Ok, name, &message());
        }
    }

    /// Log `message` as an error of `func`, enter the error state and return fmi2Error.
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
        if allowed(call, self.s.state) {
            Ok(())
        } else {
            let state = self.s.state;
            Err(self.fail(
                call.name(func),
                &format!("illegal call sequence: not allowed in state {state:?}"),
            ))
        }
    }

    /// fmi2SetDebugLogging. An unknown category is an error and changes nothing.
    pub fn set_debug_logging(&mut self, logging_on: bool, categories: &[&str]) -> CallResult {
        self.check(Call::SetDebugLogging, "")?;
        let mut idx = Vec::with_capacity(categories.len());
        for c in categories {
            match model_description::LOG_CATEGORIES
                .iter()
                .position(|(n, _)| n == c)
            {
                Some(i) => idx.push(i),
                None => {
                    return Err(self.fail(
                        "fmi2SetDebugLogging",
                        &format!("unknown log category {c:?}"),
                    ));
                }
            }
        }
        self.logging_on = logging_on;
        if idx.is_empty() {
            self.categories = [logging_on; 5];
        } else if logging_on {
            // "If loggingOn = fmi2True and nCategories > 0, then only debug messages
            // according to the categories argument shall be output" (FMI 2.0, 2.1.5).
            self.categories = [false; 5];
            for i in idx {
                self.categories[i] = true;
            }
        } else {
            for i in idx {
                self.categories[i] = false;
            }
        }
        Ok(())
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
        }
    }

    /// fmi2ExitInitializationMode: validate the parameter set as a whole and report
    /// every problem.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.check(Call::ExitInitializationMode, "")?;
        let problems = self.s.model.validate();
        if !problems.is_empty() {
            for p in &problems {
                self.log(
                    Status::Error,
                    &format!("fmi2ExitInitializationMode: invalid parameter {p}"),
                );
            }
            let n = problems.len();
            return Err(self.fail(
                "fmi2ExitInitializationMode",
                &format!("{n} invalid parameter value(s); see the messages above"),
            ));
        }
        self.s.dirty = true;
        self.refresh();
        self.s.state = State::StepComplete;
        self.s.last_successful_time = self.s.time;
        self.log(Status::Ok, "initialization complete");
        Ok(())
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> CallResult {
        self.check(Call::Terminate, "")?;
        self.s.state = State::Terminated;
        Ok(())
    }

    /// fmi2Reset: every start value and the time, as after fmi2Instantiate. Logging
    /// settings are the master's, not the model's, and are kept.
    pub fn reset(&mut self) {
        self.s = Self::fresh_snapshot();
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

    fn prepare_get(&mut self, func: &'static str, n_vr: usize, n_values: usize) -> CallResult {
        self.check(Call::Get, func)?;
        if n_vr != n_values {
            return Err(self.fail(func, "value and reference arrays differ in length"));
        }
        if self.s.state == State::InitializationMode {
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
        read: impl Fn(Access<M>, &M) -> Option<T>,
    ) -> CallResult {
        self.prepare_get(func, vrs.len(), values.len())?;
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            match self.lookup(vr).and_then(|v| read(v.access, &self.s.model)) {
                Some(x) => *out = x,
                None => return Err(self.unknown_vr(func, vr, ty)),
            }
        }
        Ok(())
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        self.get_values("fmi2GetReal", "Real", vrs, values, |a, m| match a {
            Access::Real { get, .. } => Some(get(m)),
            _ => None,
        })
    }

    /// fmi2GetInteger (also Enumeration variables).
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> CallResult {
        self.get_values("fmi2GetInteger", "Integer", vrs, values, |a, m| match a {
            Access::Integer { get, .. } => Some(get(m)),
            _ => None,
        })
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> CallResult {
        self.get_values("fmi2GetBoolean", "Boolean", vrs, values, |a, m| match a {
            Access::Boolean { get, .. } => Some(get(m)),
            _ => None,
        })
    }

    /// fmi2GetString: these models have no String variables.
    pub fn get_string(&mut self, vrs: &[u32]) -> CallResult {
        self.prepare_get("fmi2GetString", vrs.len(), vrs.len())?;
        match vrs.first() {
            Some(&vr) => Err(self.unknown_vr("fmi2GetString", vr, "String")),
            None => Ok(()),
        }
    }

    /// fmi2SetString: these models have no String variables.
    pub fn set_string(&mut self, vrs: &[u32]) -> CallResult {
        self.check(Call::Set, "fmi2SetString")?;
        match vrs.first() {
            Some(&vr) => Err(self.unknown_vr("fmi2SetString", vr, "String")),
            None => Ok(()),
        }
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
    /// all, so that a refused call changes nothing.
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
        for (&vr, &x) in vrs.iter().zip(values) {
            let Some(v) = self.lookup(vr) else {
                return Err(self.fail(func, &format!("unknown value reference {vr}")));
            };
            if let Err(why) = self.settable(v).and_then(|()| check(v, x)) {
                return Err(self.fail(func, &format!("refused {} = {x}: {why}", v.name)));
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Some(v) = self.lookup(vr) {
                apply(v, &mut self.s.model, x);
            }
        }
        if self.s.state != State::StepComplete {
            self.s.dirty = true;
        }
        Ok(())
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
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

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> CallResult {
        self.set_values("fmi2SetBoolean", vrs, values, check_boolean, |v, m, x| {
            if let Access::Boolean { set: Some(set), .. } = v.access {
                set(m, x)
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
        if !(current.is_finite() && time_close(current, self.s.time)) {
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
        if let Some(stop) = self.s.stop_time
            && end > stop
            && !time_close(end, stop)
        {
            return Err(self.fail(
                F,
                &format!(
                    "a step to t = {end} goes past the stop time {stop} set in fmi2SetupExperiment"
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
        if let Some(name) = self.first_non_finite_output() {
            let t = self.s.time;
            return Ok(self.discard(&format!("output {name} is not finite after the step"), t));
        }
        self.s.time = end;
        self.s.last_successful_time = end;
        Ok(Status::Ok)
    }

    fn discard(&mut self, message: &str, last_successful_time: f64) -> Status {
        self.log(Status::Discard, &format!("fmi2DoStep: {message}"));
        self.s.state = State::StepFailed;
        self.s.last_successful_time = last_successful_time;
        Status::Discard
    }

    fn first_non_finite_output(&self) -> Option<&'static str> {
        // Over the Real outputs collected at instantiation: going through the whole
        // variable table with a match per row cost about twice as much, after every
        // step.
        self.real_outputs
            .iter()
            .find_map(|&(get, name)| (!get(&self.s.model).is_finite()).then_some(name))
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

    /// fmi2GetFMUstate: a copy of everything that determines the future.
    pub fn get_state(&mut self) -> Result<Snapshot<M>, Status> {
        self.check(Call::GetFmuState, "")?;
        Ok(self.s.clone())
    }

    /// fmi2SetFMUstate.
    pub fn set_state(&mut self, snapshot: &Snapshot<M>) -> CallResult {
        self.check(Call::SetFmuState, "")?;
        self.s = snapshot.clone();
        Ok(())
    }
}

fn check_real<M: FmuModel>(v: &Variable<M>, x: f64) -> Result<(), String> {
    v.check_real(x)
}

fn check_integer<M: FmuModel>(v: &Variable<M>, x: i32) -> Result<(), String> {
    v.check_integer(x)
}

fn check_boolean<M: FmuModel>(v: &Variable<M>, x: bool) -> Result<(), String> {
    v.check_boolean(x)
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
            _ => {}
        }
    }
}
