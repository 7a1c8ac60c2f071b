//! What an instance saves and restores: its machine state and snapshot, shared by
//! the instance and the FMU-state codec.

use serde::{Deserialize, Serialize};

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
