//! Typed FMI 3.0 model description (`modelDescription.xml` of an FMI 3.0 archive),
//! rendered like the FMI 2.0 one. The structs mirror `fmi3ModelDescription.xsd` and
//! the files it includes: field order is element order, `@`-prefixed names are
//! attributes. Units, log categories and the default experiment are written exactly
//! as in FMI 2.0, so their types are shared.

use serde::Serialize;

use crate::{DefaultExperiment, LogCategories, Num, UnitDefinitions, fnv1a_128};

/// `<fmiModelDescription>` of FMI 3.0.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    /// Always `"3.0"`.
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: &'static str,
    /// Model name.
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// Content-derived token (see [`ModelDescription::with_token`]), what
    /// `fmi3InstantiateCoSimulation` checks.
    #[serde(rename = "@instantiationToken")]
    pub instantiation_token: String,
    /// Description.
    #[serde(rename = "@description")]
    pub description: String,
    /// Author.
    #[serde(rename = "@author")]
    pub author: String,
    /// Model version.
    #[serde(rename = "@version")]
    pub version: String,
    /// Tool that generated the file.
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    /// `"structured"`.
    #[serde(rename = "@variableNamingConvention")]
    pub variable_naming_convention: &'static str,
    /// Co-simulation capabilities.
    #[serde(rename = "CoSimulation")]
    pub co_simulation: CoSimulation,
    /// Units.
    #[serde(rename = "UnitDefinitions")]
    pub unit_definitions: UnitDefinitions,
    /// Enumeration types.
    #[serde(
        rename = "TypeDefinitions",
        skip_serializing_if = "TypeDefinitions::is_empty"
    )]
    pub type_definitions: TypeDefinitions,
    /// Log categories.
    #[serde(rename = "LogCategories")]
    pub log_categories: LogCategories,
    /// Default experiment.
    #[serde(rename = "DefaultExperiment")]
    pub default_experiment: DefaultExperiment,
    /// Variables.
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    /// Outputs and initial unknowns.
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

/// `<CoSimulation>` of FMI 3.0: the capabilities, every one written out.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoSimulation {
    /// Shared library stem.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// `false`: self-contained.
    #[serde(rename = "@needsExecutionTool")]
    pub needs_execution_tool: bool,
    /// No global state: many instances per process.
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    pub can_be_instantiated_only_once_per_process: bool,
    /// `fmi3GetFMUState`/`fmi3SetFMUState`.
    #[serde(rename = "@canGetAndSetFMUState")]
    pub can_get_and_set_fmu_state: bool,
    /// `fmi3SerializeFMUState`/`fmi3DeserializeFMUState`.
    #[serde(rename = "@canSerializeFMUState")]
    pub can_serialize_fmu_state: bool,
    /// Directional derivatives are not provided.
    #[serde(rename = "@providesDirectionalDerivatives")]
    pub provides_directional_derivatives: bool,
    /// Adjoint derivatives are not provided.
    #[serde(rename = "@providesAdjointDerivatives")]
    pub provides_adjoint_derivatives: bool,
    /// Any communication step size works.
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub can_handle_variable_communication_step_size: bool,
    /// No output derivatives.
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: u32,
    /// No intermediate update callback is ever called.
    #[serde(rename = "@providesIntermediateUpdate")]
    pub provides_intermediate_update: bool,
    /// `fmi3DoStep` always completes the whole step.
    #[serde(rename = "@mightReturnEarlyFromDoStep")]
    pub might_return_early_from_do_step: bool,
    /// No Event Mode: the FMU has no events a master must handle.
    #[serde(rename = "@hasEventMode")]
    pub has_event_mode: bool,
}

/// `<TypeDefinitions>`.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct TypeDefinitions {
    /// Enumeration types.
    #[serde(rename = "EnumerationType")]
    pub enumeration_types: Vec<EnumerationType>,
}

impl TypeDefinitions {
    /// No types declared: the element is left out.
    pub fn is_empty(&self) -> bool {
        self.enumeration_types.is_empty()
    }
}

/// `<EnumerationType>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnumerationType {
    /// Type name.
    #[serde(rename = "@name")]
    pub name: String,
    /// Items.
    #[serde(rename = "Item")]
    pub items: Vec<crate::Item>,
}

/// `<ModelVariables>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelVariables {
    /// Variables, each element named after its type.
    #[serde(rename = "$value")]
    pub variables: Vec<Variable>,
}

/// One variable element of FMI 3.0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Variable {
    /// `<Float64>`.
    Float64(Float64),
    /// `<Int32>`.
    Int32(Int32),
    /// `<Boolean>`.
    Boolean(Boolean),
    /// `<String>`.
    String(StringVar),
    /// `<Enumeration>`.
    Enumeration(Enumeration),
}

impl Variable {
    /// The attributes every type has.
    pub fn common(&self) -> &Common {
        match self {
            Variable::Float64(v) => &v.common,
            Variable::Int32(v) => &v.common,
            Variable::Boolean(v) => &v.common,
            Variable::String(v) => &v.common,
            Variable::Enumeration(v) => &v.common,
        }
    }
}

/// The attributes of every variable (`fmi3AbstractVariable` and `initial`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Common {
    /// Structured name.
    #[serde(rename = "@name")]
    pub name: String,
    /// Value reference.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// Description.
    #[serde(rename = "@description", skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// `parameter`, `calculatedParameter`, `input`, `output`, `local`, `independent`.
    #[serde(rename = "@causality")]
    pub causality: &'static str,
    /// `constant`, `fixed`, `tunable`, `discrete`, `continuous`.
    #[serde(rename = "@variability")]
    pub variability: &'static str,
    /// `exact`, `approx`, `calculated` or absent.
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    pub initial: Option<&'static str>,
}

/// `<Float64>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Float64 {
    /// Common attributes.
    #[serde(flatten)]
    pub common: Common,
    /// Unit.
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// Display unit.
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    pub display_unit: Option<String>,
    /// Lower bound.
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<Num>,
    /// Upper bound.
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<Num>,
    /// Start value.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<Num>,
}

/// `<Int32>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Int32 {
    /// Common attributes.
    #[serde(flatten)]
    pub common: Common,
    /// Lower bound.
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// Upper bound.
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    /// Start value.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// `<Boolean>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Boolean {
    /// Common attributes.
    #[serde(flatten)]
    pub common: Common,
    /// Start value.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<bool>,
}

/// `<String>`: the start value is a `<Start value=".."/>` child in FMI 3.0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StringVar {
    /// Common attributes.
    #[serde(flatten)]
    pub common: Common,
    /// Start value.
    #[serde(rename = "Start", skip_serializing_if = "Option::is_none")]
    pub start: Option<StringStart>,
}

/// `<Start value=".."/>` of a String variable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StringStart {
    /// The value.
    #[serde(rename = "@value")]
    pub value: String,
}

/// `<Enumeration>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Enumeration {
    /// Common attributes.
    #[serde(flatten)]
    pub common: Common,
    /// The `EnumerationType` name.
    #[serde(rename = "@declaredType")]
    pub declared_type: String,
    /// Start value.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// `<ModelStructure>` of FMI 3.0: unknowns named by value reference.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelStructure {
    /// One per output.
    #[serde(rename = "Output")]
    pub outputs: Vec<Unknown>,
    /// Outputs with initial approx/calculated and calculated parameters.
    #[serde(rename = "InitialUnknown")]
    pub initial_unknowns: Vec<Unknown>,
}

/// `<Output>` / `<InitialUnknown>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unknown {
    /// The unknown's value reference.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// Space-separated value references of the knowns it depends on; `Some("")`
    /// declares none, `None` (absent) the FMI default "depends on all knowns".
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    pub dependencies: Option<String>,
}

impl ModelDescription {
    /// Render as `modelDescription.xml` text (UTF-8, two-space indent).
    pub fn to_xml(&self) -> String {
        let mut body = String::new();
        let mut ser = quick_xml::se::Serializer::new(&mut body);
        ser.indent(' ', 2);
        // The structs hold only strings, numbers and booleans: serialization cannot fail.
        self.serialize(ser)
            .expect("model description serializes to XML");
        format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
    }

    /// Set the instantiation token from the content, as the FMI 2.0 GUID is: the
    /// 128-bit FNV-1a hash of the XML rendered with an empty token, in GUID form.
    pub fn with_token(mut self) -> Self {
        self.instantiation_token.clear();
        let h = fnv1a_128(self.to_xml().as_bytes());
        self.instantiation_token = crate::guid_text(h);
        self
    }

    /// The variable with this value reference.
    pub fn variable(&self, value_reference: u32) -> Option<&Variable> {
        self.model_variables
            .variables
            .iter()
            .find(|v| v.common().value_reference == value_reference)
    }
}
