//! The call-sequence table: which FMI call is legal in which state.

use super::State;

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
