//! Typed FMI 2.0 model description (`modelDescription.xml`), rendered with serde and
//! quick-xml, with a lint for the rules the FMI 2.0 standard and its checkers impose,
//! and a GUID derived from the content; the FMI 3.0 description in [`fmi3`].
//!
//! The structs mirror the FMI 2.0 XSD (`fmi2ModelDescription.xsd`): field order is
//! element order, `@`-prefixed names are attributes.
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod fmi3;
mod lint;

pub use lint::lint;

use serde::{Serialize, Serializer};

/// A number written the shortest way that reads back to the same `f64`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        // Rust's Display for f64 is the shortest round-trip form without exponent,
        // which is a valid xs:double.
        s.collect_str(&self.0)
    }
}

/// `<fmiModelDescription>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    /// Always `"2.0"`.
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: &'static str,
    /// Model name.
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// Content-derived GUID (see [`ModelDescription::with_guid`]).
    #[serde(rename = "@guid")]
    pub guid: String,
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
    /// Always 0 for co-simulation.
    #[serde(rename = "@numberOfEventIndicators")]
    pub number_of_event_indicators: u32,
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

/// `<CoSimulation>` capability flags.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoSimulation {
    /// Shared library stem.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// `false`: self-contained.
    #[serde(rename = "@needsExecutionTool")]
    pub needs_execution_tool: bool,
    /// Any communication step size works.
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub can_handle_variable_communication_step_size: bool,
    /// Input derivatives are not used.
    #[serde(rename = "@canInterpolateInputs")]
    pub can_interpolate_inputs: bool,
    /// No output derivatives.
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: u32,
    /// Synchronous `fmi2DoStep` only.
    #[serde(rename = "@canRunAsynchronuously")]
    pub can_run_asynchronuously: bool,
    /// No global state: many instances per process.
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    pub can_be_instantiated_only_once_per_process: bool,
    /// The FMU allocates with its own allocator.
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    pub can_not_use_memory_management_functions: bool,
    /// `fmi2GetFMUstate`/`fmi2SetFMUstate`.
    #[serde(rename = "@canGetAndSetFMUstate")]
    pub can_get_and_set_fmu_state: bool,
    /// `fmi2SerializeFMUstate`/`fmi2DeSerializeFMUstate`.
    #[serde(rename = "@canSerializeFMUstate")]
    pub can_serialize_fmu_state: bool,
    /// Directional derivatives are not provided.
    #[serde(rename = "@providesDirectionalDerivative")]
    pub provides_directional_derivative: bool,
}

/// `<UnitDefinitions>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnitDefinitions {
    /// Units.
    #[serde(rename = "Unit")]
    pub units: Vec<Unit>,
}

/// `<Unit>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unit {
    /// Unit name.
    #[serde(rename = "@name")]
    pub name: String,
    /// SI base-unit exponents.
    #[serde(rename = "BaseUnit")]
    pub base_unit: BaseUnit,
    /// Display units.
    #[serde(rename = "DisplayUnit", skip_serializing_if = "Vec::is_empty")]
    pub display_units: Vec<DisplayUnit>,
}

/// `<BaseUnit>`; zero exponents, factor 1 and offset 0 are left out.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct BaseUnit {
    /// Kilogram exponent.
    #[serde(rename = "@kg", skip_serializing_if = "Option::is_none")]
    pub kg: Option<i32>,
    /// Metre exponent.
    #[serde(rename = "@m", skip_serializing_if = "Option::is_none")]
    pub m: Option<i32>,
    /// Second exponent.
    #[serde(rename = "@s", skip_serializing_if = "Option::is_none")]
    pub s: Option<i32>,
    /// Ampere exponent.
    #[serde(rename = "@A", skip_serializing_if = "Option::is_none")]
    pub a: Option<i32>,
    /// Kelvin exponent.
    #[serde(rename = "@K", skip_serializing_if = "Option::is_none")]
    pub k: Option<i32>,
    /// Mole exponent.
    #[serde(rename = "@mol", skip_serializing_if = "Option::is_none")]
    pub mol: Option<i32>,
    /// Candela exponent.
    #[serde(rename = "@cd", skip_serializing_if = "Option::is_none")]
    pub cd: Option<i32>,
    /// Radian exponent.
    #[serde(rename = "@rad", skip_serializing_if = "Option::is_none")]
    pub rad: Option<i32>,
    /// Factor to SI.
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none")]
    pub factor: Option<Num>,
    /// Offset to SI.
    #[serde(rename = "@offset", skip_serializing_if = "Option::is_none")]
    pub offset: Option<Num>,
}

/// `<DisplayUnit>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DisplayUnit {
    /// Name.
    #[serde(rename = "@name")]
    pub name: String,
    /// value_display = factor · value + offset.
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none")]
    pub factor: Option<Num>,
    /// See `factor`.
    #[serde(rename = "@offset", skip_serializing_if = "Option::is_none")]
    pub offset: Option<Num>,
}

/// `<TypeDefinitions>`.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct TypeDefinitions {
    /// Simple types (here: enumerations).
    #[serde(rename = "SimpleType")]
    pub simple_types: Vec<SimpleType>,
}

impl TypeDefinitions {
    /// No types declared: the element is left out.
    pub fn is_empty(&self) -> bool {
        self.simple_types.is_empty()
    }
}

/// `<SimpleType>` holding an `<Enumeration>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimpleType {
    /// Type name.
    #[serde(rename = "@name")]
    pub name: String,
    /// The enumeration.
    #[serde(rename = "Enumeration")]
    pub enumeration: EnumerationType,
}

/// `<Enumeration>` inside a `<SimpleType>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnumerationType {
    /// Items.
    #[serde(rename = "Item")]
    pub items: Vec<Item>,
}

/// `<Item>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Item {
    /// Item name.
    #[serde(rename = "@name")]
    pub name: String,
    /// Item value.
    #[serde(rename = "@value")]
    pub value: i32,
    /// Description.
    #[serde(rename = "@description", skip_serializing_if = "String::is_empty")]
    pub description: String,
}

/// `<LogCategories>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LogCategories {
    /// Categories.
    #[serde(rename = "Category")]
    pub categories: Vec<Category>,
}

/// `<Category>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Category {
    /// Name.
    #[serde(rename = "@name")]
    pub name: String,
    /// Description.
    #[serde(rename = "@description")]
    pub description: String,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DefaultExperiment {
    /// Start time.
    #[serde(rename = "@startTime")]
    pub start_time: Num,
    /// Stop time.
    #[serde(rename = "@stopTime")]
    pub stop_time: Num,
    /// Natural communication step.
    #[serde(rename = "@stepSize")]
    pub step_size: Num,
}

/// `<ModelVariables>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelVariables {
    /// Variables in index order (index = position + 1).
    #[serde(rename = "ScalarVariable")]
    pub variables: Vec<ScalarVariable>,
}

/// `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScalarVariable {
    /// Structured name.
    #[serde(rename = "@name")]
    pub name: String,
    /// Value reference.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// Description.
    #[serde(rename = "@description", skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// `parameter`, `calculatedParameter`, `input`, `output`, `local`.
    #[serde(rename = "@causality")]
    pub causality: &'static str,
    /// `constant`, `fixed`, `tunable`, `discrete`, `continuous`.
    #[serde(rename = "@variability")]
    pub variability: &'static str,
    /// `exact`, `approx`, `calculated` or absent.
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    pub initial: Option<&'static str>,
    /// The typed child element.
    #[serde(rename = "$value")]
    pub ty: TypeElement,
}

/// The type element of a `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum TypeElement {
    /// `<Real>`.
    Real(RealAttrs),
    /// `<Integer>`.
    Integer(IntegerAttrs),
    /// `<Boolean>`.
    Boolean(BooleanAttrs),
    /// `<Enumeration>`.
    Enumeration(EnumerationAttrs),
    /// `<String>`.
    String(StringAttrs),
}

/// Attributes of `<Real>`.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct RealAttrs {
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

/// Attributes of `<Integer>`.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct IntegerAttrs {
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

/// Attributes of `<Boolean>`.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct BooleanAttrs {
    /// Start value.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<bool>,
}

/// Attributes of `<String>`.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct StringAttrs {
    /// Start value.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

/// Attributes of `<Enumeration>` in a variable.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnumerationAttrs {
    /// The `SimpleType` name.
    #[serde(rename = "@declaredType")]
    pub declared_type: String,
    /// Start value.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// `<ModelStructure>`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelStructure {
    /// One `<Unknown>` per output.
    #[serde(rename = "Outputs")]
    pub outputs: Unknowns,
    /// Outputs with initial approx/calculated and calculated parameters.
    #[serde(rename = "InitialUnknowns")]
    pub initial_unknowns: Unknowns,
}

/// A list of `<Unknown>`s.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unknowns {
    /// Unknowns in index order.
    #[serde(rename = "Unknown")]
    pub unknowns: Vec<Unknown>,
}

/// `<Unknown index=".." dependencies="..">`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unknown {
    /// 1-based index into `ModelVariables`.
    #[serde(rename = "@index")]
    pub index: usize,
    /// Space-separated 1-based indices; `Some("")` declares no dependency,
    /// `None` (absent) the FMI default "depends on all knowns".
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    pub dependencies: Option<String>,
}

/// The log categories every FMU of this project declares (FMI.md item 10).
pub const LOG_CATEGORIES: [(&str, &str); 6] = [
    ("logEvents", "Mode switches, limits reached, initialisation"),
    ("logStatusWarning", "Messages with status fmi2Warning"),
    (
        "logStatusDiscard",
        "Messages with status fmi2Discard (failed steps)",
    ),
    (
        "logStatusError",
        "Messages with status fmi2Error (always reported)",
    ),
    (
        "logStatusFatal",
        "Messages with status fmi2Fatal (always reported)",
    ),
    ("logAll", "Every message, including a trace of every call"),
];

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

    /// Set the GUID from the content: a 128-bit FNV-1a hash of the XML rendered with
    /// an empty GUID. Deterministic across builds; any interface change changes it.
    pub fn with_guid(mut self) -> Self {
        self.guid.clear();
        self.guid = guid_text(fnv1a_128(self.to_xml().as_bytes()));
        self
    }

    /// 1-based index of the variable with this value reference.
    pub fn index_of(&self, value_reference: u32) -> Option<usize> {
        self.model_variables
            .variables
            .iter()
            .position(|v| v.value_reference == value_reference)
            .map(|i| i + 1)
    }
}

/// A 128-bit hash in GUID form, `{8-4-4-4-12}` hex digits.
fn guid_text(h: u128) -> String {
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// 128-bit FNV-1a (stable, dependency-free; collisions are irrelevant here since the
/// GUID only has to change when the description does).
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u128::from(b)).wrapping_mul(PRIME))
}

#[cfg(test)]
mod tests;
