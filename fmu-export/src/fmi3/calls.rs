//! Every function of FMI 3.0's `fmi3Functions.h` and the states in which this FMU
//! accepts it: the FMI 3.0 call-sequence table. Where FMI 3.0 co-simulation has the
//! semantics of an FMI 2.0 call (without Event Mode, Step Mode is FMI 2.0's
//! stepping state), the FMI 2.0 table ([`crate::instance::allowed`]) decides, since
//! the same instance answers; the functions this FMU does not provide are refused in
//! every state, each with its reason.

use crate::instance::{Call, State, allowed as allowed2};

/// One function of `fmi3Functions.h`.
#[allow(missing_docs)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    ActivateModelPartition,
    CompletedIntegratorStep,
    DeserializeFMUState,
    DoStep,
    EnterConfigurationMode,
    EnterContinuousTimeMode,
    EnterEventMode,
    EnterInitializationMode,
    EnterStepMode,
    EvaluateDiscreteStates,
    ExitConfigurationMode,
    ExitInitializationMode,
    FreeFMUState,
    FreeInstance,
    GetAdjointDerivative,
    GetBinary,
    GetBoolean,
    GetClock,
    GetContinuousStateDerivatives,
    GetContinuousStates,
    GetDirectionalDerivative,
    GetEventIndicators,
    GetFMUState,
    GetFloat32,
    GetFloat64,
    GetInt16,
    GetInt32,
    GetInt64,
    GetInt8,
    GetIntervalDecimal,
    GetIntervalFraction,
    GetNominalsOfContinuousStates,
    GetNumberOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfVariableDependencies,
    GetOutputDerivatives,
    GetShiftDecimal,
    GetShiftFraction,
    GetString,
    GetUInt16,
    GetUInt32,
    GetUInt64,
    GetUInt8,
    GetVariableDependencies,
    GetVersion,
    InstantiateCoSimulation,
    InstantiateModelExchange,
    InstantiateScheduledExecution,
    Reset,
    SerializeFMUState,
    SerializedFMUStateSize,
    SetBinary,
    SetBoolean,
    SetClock,
    SetContinuousStates,
    SetDebugLogging,
    SetFMUState,
    SetFloat32,
    SetFloat64,
    SetInt16,
    SetInt32,
    SetInt64,
    SetInt8,
    SetIntervalDecimal,
    SetIntervalFraction,
    SetShiftDecimal,
    SetShiftFraction,
    SetString,
    SetTime,
    SetUInt16,
    SetUInt32,
    SetUInt64,
    SetUInt8,
    Terminate,
    UpdateDiscreteStates,
}

/// All 75 functions, for tables and tests.
pub const ALL: [Function; 75] = [
    Function::ActivateModelPartition,
    Function::CompletedIntegratorStep,
    Function::DeserializeFMUState,
    Function::DoStep,
    Function::EnterConfigurationMode,
    Function::EnterContinuousTimeMode,
    Function::EnterEventMode,
    Function::EnterInitializationMode,
    Function::EnterStepMode,
    Function::EvaluateDiscreteStates,
    Function::ExitConfigurationMode,
    Function::ExitInitializationMode,
    Function::FreeFMUState,
    Function::FreeInstance,
    Function::GetAdjointDerivative,
    Function::GetBinary,
    Function::GetBoolean,
    Function::GetClock,
    Function::GetContinuousStateDerivatives,
    Function::GetContinuousStates,
    Function::GetDirectionalDerivative,
    Function::GetEventIndicators,
    Function::GetFMUState,
    Function::GetFloat32,
    Function::GetFloat64,
    Function::GetInt16,
    Function::GetInt32,
    Function::GetInt64,
    Function::GetInt8,
    Function::GetIntervalDecimal,
    Function::GetIntervalFraction,
    Function::GetNominalsOfContinuousStates,
    Function::GetNumberOfContinuousStates,
    Function::GetNumberOfEventIndicators,
    Function::GetNumberOfVariableDependencies,
    Function::GetOutputDerivatives,
    Function::GetShiftDecimal,
    Function::GetShiftFraction,
    Function::GetString,
    Function::GetUInt16,
    Function::GetUInt32,
    Function::GetUInt64,
    Function::GetUInt8,
    Function::GetVariableDependencies,
    Function::GetVersion,
    Function::InstantiateCoSimulation,
    Function::InstantiateModelExchange,
    Function::InstantiateScheduledExecution,
    Function::Reset,
    Function::SerializeFMUState,
    Function::SerializedFMUStateSize,
    Function::SetBinary,
    Function::SetBoolean,
    Function::SetClock,
    Function::SetContinuousStates,
    Function::SetDebugLogging,
    Function::SetFMUState,
    Function::SetFloat32,
    Function::SetFloat64,
    Function::SetInt16,
    Function::SetInt32,
    Function::SetInt64,
    Function::SetInt8,
    Function::SetIntervalDecimal,
    Function::SetIntervalFraction,
    Function::SetShiftDecimal,
    Function::SetShiftFraction,
    Function::SetString,
    Function::SetTime,
    Function::SetUInt16,
    Function::SetUInt32,
    Function::SetUInt64,
    Function::SetUInt8,
    Function::Terminate,
    Function::UpdateDiscreteStates,
];

impl Function {
    /// The C function name.
    pub fn name(self) -> &'static str {
        match self {
            Function::ActivateModelPartition => "fmi3ActivateModelPartition",
            Function::CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            Function::DeserializeFMUState => "fmi3DeserializeFMUState",
            Function::DoStep => "fmi3DoStep",
            Function::EnterConfigurationMode => "fmi3EnterConfigurationMode",
            Function::EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
            Function::EnterEventMode => "fmi3EnterEventMode",
            Function::EnterInitializationMode => "fmi3EnterInitializationMode",
            Function::EnterStepMode => "fmi3EnterStepMode",
            Function::EvaluateDiscreteStates => "fmi3EvaluateDiscreteStates",
            Function::ExitConfigurationMode => "fmi3ExitConfigurationMode",
            Function::ExitInitializationMode => "fmi3ExitInitializationMode",
            Function::FreeFMUState => "fmi3FreeFMUState",
            Function::FreeInstance => "fmi3FreeInstance",
            Function::GetAdjointDerivative => "fmi3GetAdjointDerivative",
            Function::GetBinary => "fmi3GetBinary",
            Function::GetBoolean => "fmi3GetBoolean",
            Function::GetClock => "fmi3GetClock",
            Function::GetContinuousStateDerivatives => "fmi3GetContinuousStateDerivatives",
            Function::GetContinuousStates => "fmi3GetContinuousStates",
            Function::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            Function::GetEventIndicators => "fmi3GetEventIndicators",
            Function::GetFMUState => "fmi3GetFMUState",
            Function::GetFloat32 => "fmi3GetFloat32",
            Function::GetFloat64 => "fmi3GetFloat64",
            Function::GetInt16 => "fmi3GetInt16",
            Function::GetInt32 => "fmi3GetInt32",
            Function::GetInt64 => "fmi3GetInt64",
            Function::GetInt8 => "fmi3GetInt8",
            Function::GetIntervalDecimal => "fmi3GetIntervalDecimal",
            Function::GetIntervalFraction => "fmi3GetIntervalFraction",
            Function::GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates",
            Function::GetNumberOfContinuousStates => "fmi3GetNumberOfContinuousStates",
            Function::GetNumberOfEventIndicators => "fmi3GetNumberOfEventIndicators",
            Function::GetNumberOfVariableDependencies => "fmi3GetNumberOfVariableDependencies",
            Function::GetOutputDerivatives => "fmi3GetOutputDerivatives",
            Function::GetShiftDecimal => "fmi3GetShiftDecimal",
            Function::GetShiftFraction => "fmi3GetShiftFraction",
            Function::GetString => "fmi3GetString",
            Function::GetUInt16 => "fmi3GetUInt16",
            Function::GetUInt32 => "fmi3GetUInt32",
            Function::GetUInt64 => "fmi3GetUInt64",
            Function::GetUInt8 => "fmi3GetUInt8",
            Function::GetVariableDependencies => "fmi3GetVariableDependencies",
            Function::GetVersion => "fmi3GetVersion",
            Function::InstantiateCoSimulation => "fmi3InstantiateCoSimulation",
            Function::InstantiateModelExchange => "fmi3InstantiateModelExchange",
            Function::InstantiateScheduledExecution => "fmi3InstantiateScheduledExecution",
            Function::Reset => "fmi3Reset",
            Function::SerializeFMUState => "fmi3SerializeFMUState",
            Function::SerializedFMUStateSize => "fmi3SerializedFMUStateSize",
            Function::SetBinary => "fmi3SetBinary",
            Function::SetBoolean => "fmi3SetBoolean",
            Function::SetClock => "fmi3SetClock",
            Function::SetContinuousStates => "fmi3SetContinuousStates",
            Function::SetDebugLogging => "fmi3SetDebugLogging",
            Function::SetFMUState => "fmi3SetFMUState",
            Function::SetFloat32 => "fmi3SetFloat32",
            Function::SetFloat64 => "fmi3SetFloat64",
            Function::SetInt16 => "fmi3SetInt16",
            Function::SetInt32 => "fmi3SetInt32",
            Function::SetInt64 => "fmi3SetInt64",
            Function::SetInt8 => "fmi3SetInt8",
            Function::SetIntervalDecimal => "fmi3SetIntervalDecimal",
            Function::SetIntervalFraction => "fmi3SetIntervalFraction",
            Function::SetShiftDecimal => "fmi3SetShiftDecimal",
            Function::SetShiftFraction => "fmi3SetShiftFraction",
            Function::SetString => "fmi3SetString",
            Function::SetTime => "fmi3SetTime",
            Function::SetUInt16 => "fmi3SetUInt16",
            Function::SetUInt32 => "fmi3SetUInt32",
            Function::SetUInt64 => "fmi3SetUInt64",
            Function::SetUInt8 => "fmi3SetUInt8",
            Function::Terminate => "fmi3Terminate",
            Function::UpdateDiscreteStates => "fmi3UpdateDiscreteStates",
        }
    }

    /// The FMI 2.0 call with the same legality, for the functions the shared
    /// instance serves (`None`: none).
    pub fn fmi2_call(self) -> Option<Call> {
        match self {
            Function::DeserializeFMUState => Some(Call::DeserializeFmuState),
            Function::DoStep => Some(Call::DoStep),
            Function::EnterInitializationMode => Some(Call::EnterInitializationMode),
            Function::ExitInitializationMode => Some(Call::ExitInitializationMode),
            Function::FreeFMUState => Some(Call::FreeFmuState),
            Function::GetBoolean => Some(Call::Get),
            Function::GetFMUState => Some(Call::GetFmuState),
            Function::GetFloat64 => Some(Call::Get),
            Function::GetInt32 => Some(Call::Get),
            Function::GetString => Some(Call::Get),
            Function::SerializeFMUState => Some(Call::SerializeFmuState),
            Function::SerializedFMUStateSize => Some(Call::SerializeFmuState),
            Function::SetBoolean => Some(Call::Set),
            Function::SetDebugLogging => Some(Call::SetDebugLogging),
            Function::SetFMUState => Some(Call::SetFmuState),
            Function::SetFloat64 => Some(Call::Set),
            Function::SetInt32 => Some(Call::Set),
            Function::SetString => Some(Call::Set),
            Function::Terminate => Some(Call::Terminate),
            _ => None,
        }
    }

    /// Why this FMU does not provide the function, or `""` if it does.
    pub fn why(self) -> &'static str {
        match self {
            Function::ActivateModelPartition => "this FMU has no clocks",
            Function::CompletedIntegratorStep => {
                "is a Model Exchange function, and this FMU implements co-simulation only"
            }
            Function::EnterConfigurationMode => {
                "this FMU has no structural parameters, so there is no Configuration Mode to enter or leave"
            }
            Function::EnterContinuousTimeMode => {
                "is a Model Exchange function, and this FMU implements co-simulation only"
            }
            Function::EnterEventMode => {
                "this FMU has no Event Mode (hasEventMode=\"false\"): fmi3DoStep never sets eventHandlingNeeded"
            }
            Function::EnterStepMode => {
                "this FMU has no Event Mode (hasEventMode=\"false\"): fmi3DoStep never sets eventHandlingNeeded"
            }
            Function::EvaluateDiscreteStates => {
                "this FMU has no Event Mode (hasEventMode=\"false\"): fmi3DoStep never sets eventHandlingNeeded"
            }
            Function::ExitConfigurationMode => {
                "this FMU has no structural parameters, so there is no Configuration Mode to enter or leave"
            }
            Function::GetAdjointDerivative => {
                "adjoint derivatives are not provided (providesAdjointDerivatives=\"false\")"
            }
            Function::GetBinary => {
                "this FMU has no Binary variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::GetClock => "this FMU has no clocks",
            Function::GetContinuousStateDerivatives => {
                "is a Model Exchange function, and this FMU implements co-simulation only"
            }
            Function::GetContinuousStates => {
                "is a Model Exchange function, and this FMU implements co-simulation only"
            }
            Function::GetDirectionalDerivative => {
                "directional derivatives are not provided (providesDirectionalDerivatives=\"false\")"
            }
            Function::GetEventIndicators => {
                "is a Model Exchange function, and this FMU implements co-simulation only"
            }
            Function::GetFloat32 => {
                "this FMU has no Float32 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::GetInt16 => {
                "this FMU has no Int16 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::GetInt64 => {
                "this FMU has no Int64 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::GetInt8 => {
                "this FMU has no Int8 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::GetIntervalDecimal => "this FMU has no clocks",
            Function::GetIntervalFraction => "this FMU has no clocks",
            Function::GetNominalsOfContinuousStates => {
                "is a Model Exchange function, and this FMU implements co-simulation only"
            }
            Function::GetNumberOfContinuousStates => {
                "is a Model Exchange function, and this FMU implements co-simulation only"
            }
            Function::GetNumberOfEventIndicators => {
                "is a Model Exchange function, and this FMU implements co-simulation only"
            }
            Function::GetNumberOfVariableDependencies => {
                "per-element dependencies are not provided (providesPerElementDependencies=\"false\"); the ModelStructure of modelDescription.xml lists them"
            }
            Function::GetOutputDerivatives => {
                "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")"
            }
            Function::GetShiftDecimal => "this FMU has no clocks",
            Function::GetShiftFraction => "this FMU has no clocks",
            Function::GetUInt16 => {
                "this FMU has no UInt16 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::GetUInt32 => {
                "this FMU has no UInt32 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::GetUInt64 => {
                "this FMU has no UInt64 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::GetUInt8 => {
                "this FMU has no UInt8 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::GetVariableDependencies => {
                "per-element dependencies are not provided (providesPerElementDependencies=\"false\"); the ModelStructure of modelDescription.xml lists them"
            }
            Function::InstantiateModelExchange => {
                "this FMU implements co-simulation only (no ModelExchange or ScheduledExecution element in its description)"
            }
            Function::InstantiateScheduledExecution => {
                "this FMU implements co-simulation only (no ModelExchange or ScheduledExecution element in its description)"
            }
            Function::SetBinary => {
                "this FMU has no Binary variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::SetClock => "this FMU has no clocks",
            Function::SetContinuousStates => {
                "is a Model Exchange function, and this FMU implements co-simulation only"
            }
            Function::SetFloat32 => {
                "this FMU has no Float32 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::SetInt16 => {
                "this FMU has no Int16 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::SetInt64 => {
                "this FMU has no Int64 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::SetInt8 => {
                "this FMU has no Int8 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::SetIntervalDecimal => "this FMU has no clocks",
            Function::SetIntervalFraction => "this FMU has no clocks",
            Function::SetShiftDecimal => "this FMU has no clocks",
            Function::SetShiftFraction => "this FMU has no clocks",
            Function::SetTime => {
                "is a Model Exchange function, and this FMU implements co-simulation only"
            }
            Function::SetUInt16 => {
                "this FMU has no UInt16 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::SetUInt32 => {
                "this FMU has no UInt32 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::SetUInt64 => {
                "this FMU has no UInt64 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::SetUInt8 => {
                "this FMU has no UInt8 variables (its variables are Float64, Int32, Boolean and String)"
            }
            Function::UpdateDiscreteStates => {
                "this FMU has no Event Mode (hasEventMode=\"false\"): fmi3DoStep never sets eventHandlingNeeded"
            }
            _ => "",
        }
    }

    /// Does this FMU provide the function?
    pub fn provided(self) -> bool {
        self.why().is_empty()
    }
}

/// Is `f` accepted in `state`? fmi3GetVersion and fmi3InstantiateCoSimulation need
/// no instance, fmi3FreeInstance and fmi3Reset are accepted in every state (also
/// after a caught panic), the functions not provided in none.
pub fn allowed(f: Function, state: State) -> bool {
    match f.fmi2_call() {
        Some(call) => allowed2(call, state),
        None => matches!(
            f,
            Function::GetVersion
                | Function::InstantiateCoSimulation
                | Function::FreeInstance
                | Function::Reset
        ),
    }
}
