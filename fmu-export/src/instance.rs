//! One FMU instance as safe Rust: the FMI 2.0 co-simulation state machine, variable
//! access through the model's table, stepping, and FMU state snapshots. The C
//! functions of the `ffi` module only convert pointers and call into this.
//!
//! By job: `calls` the call-sequence table, `logging` the categories and messages,
//! `access` fmi2Get*/fmi2Set* with their checks, `step` fmi2DoStep and the status
//! queries, `fmu_state` the FMU states handed to the master and their serialisation;
//! this file holds the instance itself, its lifetime and initialisation.

mod access;
mod calls;
mod fmu_state;
mod logging;
mod step;

use std::ffi::{CStr, CString};
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::model::{Access, Causality, FmuModel, Problem, VarType};
pub use crate::model::{MAX_WORK_PER_STEP, StepWork};
pub use crate::snapshot::{Snapshot, State};
use access::RealSlot;
pub use calls::{Call, allowed};
pub use fmu_state::StatePtr;
use logging::DEFAULT_CATEGORIES;
pub use logging::{Logger, MAX_MESSAGE, capped};
pub use step::time_close;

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

/// Result of a call: the status plus, on failure, the message already logged.
pub type CallResult = Result<(), Status>;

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

/// A computed Real: value reference, getter, name, and whether it is an output.
#[derive(Clone, Copy)]
struct Computed<M> {
    vr: u32,
    get: fn(&M) -> f64,
    name: &'static str,
    output: bool,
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
