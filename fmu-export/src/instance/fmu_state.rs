//! The FMU states handed to the master (fmi2GetFMUstate and friends), their
//! serialisation, and the checks a deserialised state passes.

use super::access::{check_integer, check_real};
use super::{Call, CallResult, Instance, Snapshot, State, Status};
use crate::codec;
use crate::model::{Access, Causality, FmuModel, Problem};

/// An opaque `fmi2FMUstate`: the address of one of the instance's own snapshots. Only
/// ever compared with the addresses of those snapshots, never dereferenced, so a
/// foreign, stale or garbage pointer is simply not found.
pub type StatePtr = *mut std::ffi::c_void;

impl<M: FmuModel> Instance<M> {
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
