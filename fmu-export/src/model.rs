//! What a model implements to become an FMU: the [`FmuModel`] trait and its
//! variable table ([`Variable`]). Nothing here is `unsafe`; the C boundary lives in
//! the `ffi` module.
//!
//! By job: this file the trait and the table's types, `builder` the `const`
//! builder of a [`Variable`], `checks` the single-variable checks a declaration
//! implies ([`declared_problems`]), `table` the checks of a whole table
//! ([`check_table`]).

mod builder;
mod checks;
mod table;

pub use checks::{choice_list, declared_problems};
pub use table::check_table;

use serde::{Serialize, de::DeserializeOwned};

/// FMI 2.0 causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// A value the user sets before or during initialisation (or while stepping, if tunable).
    Parameter,
    /// A value computed from parameters during initialisation.
    CalculatedParameter,
    /// Set by the master at communication points.
    Input,
    /// Read by the master at communication points.
    Output,
    /// Visible, but not meant for connections.
    Local,
}

/// FMI 2.0 variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Changes only before the end of initialisation.
    Fixed,
    /// May be changed by the master between steps (parameters only).
    Tunable,
    /// Changes only at discrete instants (Integer/Boolean outputs, sampled signals).
    Discrete,
    /// May change at any time (Real only).
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    /// The start value is the value.
    Exact,
    /// The start value is a guess the model may change during initialisation.
    Approx,
    /// Computed by the model; no start value.
    Calculated,
}

/// The type of a variable, with its type-specific attributes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VarType {
    /// `<Real>`: unit as declared in the unit table, optional display unit, bounds.
    Real {
        /// Unit name, e.g. `"deg"`; must be declared by [`ModelInfo::units`].
        unit: Option<&'static str>,
        /// Display unit, e.g. `"kJ"` for a `J` variable.
        display_unit: Option<&'static str>,
        /// Lower bound, checked by `fmi2SetReal` (inclusive unless `min_exclusive`).
        min: Option<f64>,
        /// Upper bound (inclusive), checked by `fmi2SetReal`.
        max: Option<f64>,
        /// The lower bound itself is refused (a physical quantity that must be > 0).
        /// FMI has no exclusive bound, so the description still says `min`.
        min_exclusive: bool,
        /// Start value (`None` for calculated variables).
        start: Option<f64>,
    },
    /// `<Integer>`.
    Integer {
        /// Lower bound (inclusive).
        min: Option<i32>,
        /// Upper bound (inclusive).
        max: Option<i32>,
        /// A choice: the only legal values, with their names and meanings. Rendered
        /// into the description, refused when set otherwise. A choice is an Integer, not
        /// an FMI Enumeration, because OSP libcosim and Ecos ignore Enumerations.
        choices: Option<&'static [Choice]>,
        /// Start value.
        start: Option<i32>,
    },
    /// `<Boolean>`.
    Boolean {
        /// Start value.
        start: Option<bool>,
    },
    /// `<Enumeration declaredType=..>`: accessed as Integer; legal values are the items.
    Enumeration {
        /// Name of the enumeration in [`ModelInfo::enumerations`].
        declared_type: &'static str,
        /// Start value (an item value).
        start: Option<i32>,
    },
    /// `<String>`: text (a file name), never continuous.
    String {
        /// Start value.
        start: Option<&'static str>,
    },
}

/// One legal value of a choice parameter: value, name, meaning.
pub type Choice = (i32, &'static str, &'static str);

/// How the export layer reads and writes one variable on the model.
///
/// Plain function pointers (non-capturing closures coerce to them), so a table is a
/// `static` and lookups cost nothing at run time.
pub enum Access<M> {
    /// Real-valued variable.
    Real {
        /// Read the current value.
        get: fn(&M) -> f64,
        /// Write a value (`None`: read-only, e.g. outputs).
        set: Option<fn(&mut M, f64)>,
    },
    /// Integer or Enumeration variable.
    Integer {
        /// Read the current value.
        get: fn(&M) -> i32,
        /// Write a value (`None`: read-only).
        set: Option<fn(&mut M, i32)>,
    },
    /// Boolean variable.
    Boolean {
        /// Read the current value.
        get: fn(&M) -> bool,
        /// Write a value (`None`: read-only).
        set: Option<fn(&mut M, bool)>,
    },
    /// String variable. The setter gets a borrowed string and keeps its own copy, so
    /// the master's buffer may be reused as soon as fmi2SetString returns.
    String {
        /// Read the current value.
        get: fn(&M) -> &str,
        /// Write a value (`None`: read-only).
        set: Option<fn(&mut M, &str)>,
    },
}

/// One row of the variable table: everything the FMI layer and the model description
/// need to know about a variable, declared once.
pub struct Variable<M> {
    /// Explicit value reference (never derived from position).
    pub vr: u32,
    /// Structured name, e.g. `"site.latitude"`.
    pub name: &'static str,
    /// Human-readable description.
    pub description: &'static str,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial` attribute, `None` where FMI forbids or defaults it.
    pub initial: Option<Initial>,
    /// Type with start value, unit and bounds.
    pub ty: VarType,
    /// Getter and setter.
    pub access: Access<M>,
    /// Value references of the inputs this output depends on directly (within a step).
    /// `None`: not declared (the FMI default: depends on everything).
    pub dependencies: Option<&'static [u32]>,
}

// Function pointers are Copy whatever M is; a derive would demand `M: Copy`.
impl<M> Clone for Access<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Access<M> {}
impl<M> Clone for Variable<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Variable<M> {}

/// A unit definition with its SI base-unit exponents (FMI 2.0 `<BaseUnit>`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDef {
    /// Unit name as used in variables (`"deg"`, `"W/m2"`, ...).
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub base: BaseUnit,
    /// Display units: name, factor, offset (value_display = factor·value + offset).
    pub display_units: &'static [(&'static str, f64, f64)],
}

/// SI base-unit exponents, factor and offset of a unit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BaseUnit {
    /// Kilogram exponent.
    pub kg: i32,
    /// Metre exponent.
    pub m: i32,
    /// Second exponent.
    pub s: i32,
    /// Ampere exponent.
    pub a: i32,
    /// Kelvin exponent.
    pub k: i32,
    /// Mole exponent.
    pub mol: i32,
    /// Candela exponent.
    pub cd: i32,
    /// Radian exponent.
    pub rad: i32,
    /// value_SI = factor · value + offset.
    pub factor: f64,
    /// See `factor`.
    pub offset: f64,
}

/// An enumeration type: name and `(item name, value, description)` triples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnumDef {
    /// Type name, referenced by [`VarType::Enumeration::declared_type`].
    pub name: &'static str,
    /// Items: name, value, description.
    pub items: &'static [(&'static str, i32, &'static str)],
}

/// Static facts about a model that go into `modelDescription.xml`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelInfo {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier` (also the shared library's file stem).
    pub model_identifier: &'static str,
    /// `description`.
    pub description: &'static str,
    /// `author`.
    pub author: &'static str,
    /// `version`.
    pub version: &'static str,
    /// `DefaultExperiment`: start, stop, step size.
    pub default_experiment: (f64, f64, f64),
    /// Declared units.
    pub units: &'static [UnitDef],
    /// Declared enumerations.
    pub enumerations: &'static [EnumDef],
}

/// A parameter problem found by validation: which variable, its value, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// The FMI variable name, e.g. `"array.P"`.
    pub variable: &'static str,
    /// The offending value as text (e.g. `"40"`).
    pub value: String,
    /// What is wrong, e.g. `"must exceed array.D = 50 mm"`.
    pub reason: String,
}

impl Problem {
    /// Convenience constructor.
    pub fn new(variable: &'static str, value: impl ToString, reason: impl Into<String>) -> Self {
        Self {
            variable,
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {}: {}", self.variable, self.value, self.reason)
    }
}

/// Why a step could not be completed.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// A numerical failure the master may recover from (fmi2Discard): the model state
    /// is that of `last_successful_time`.
    Discard {
        /// Message for the log.
        message: String,
        /// Time up to which the step succeeded.
        last_successful_time: f64,
    },
    /// The model cannot continue (fmi2Error).
    Error(String),
}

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

/// A model that can be exported as an FMI 2.0 co-simulation FMU.
///
/// The export layer owns time, the FMI state machine, logging and the variable
/// plumbing; the model owns physics. The whole value (parameters and state) is cloned
/// for `fmi2GetFMUstate` and serialized with serde for `fmi2SerializeFMUstate`, so
/// everything that determines the future must live inside it.
pub trait FmuModel: Clone + Default + Serialize + DeserializeOwned + Send + 'static {
    /// Static model facts.
    fn info() -> &'static ModelInfo;

    /// The variable table, sorted by value reference.
    fn variables() -> &'static [Variable<Self>];

    /// The value of every Real the model computes (its outputs, calculated parameters
    /// and locals, [`Variable::is_computed_real`]), in the order of
    /// [`FmuModel::variables`], into `out` (one slot each), or `false` if the model
    /// does not provide them (the default). [`declare_variables!`](crate::declare_variables)
    /// generates the function (`computed_reals(self, out); true`): after each step the
    /// export layer then holds them from one call instead of one getter call each. It
    /// must give exactly the getters' values; the instance checks that once when it is
    /// created and [`check_table`] checks it on a scrambled model.
    fn computed_reals(&self, _out: &mut [f64]) -> bool {
        false
    }

    /// Validate the complete parameter set (called by `fmi2ExitInitializationMode`).
    /// Return every problem, not just the first.
    fn validate(&self) -> Vec<Problem>;

    /// Read the data the parameters name (a weather file, say), on which the initial
    /// values depend. Called by `fmi2ExitInitializationMode` once [`FmuModel::validate`]
    /// passed, and in Initialization Mode before a `fmi2Get*` that follows a
    /// `fmi2Set*` (the initial unknowns a master reads there are the data's), so it
    /// must be cheap when nothing changed (keep what was read). `resources` is the
    /// FMU's resources folder, or why there is none. `Ok` holds warnings about the
    /// data, which `fmi2ExitInitializationMode` delivers even with logging off and
    /// answers with fmi2Warning; `Err` fails the call with fmi2Error. The default
    /// reads nothing.
    fn load(&mut self, _resources: Result<&std::path::Path, &str>) -> Result<Vec<String>, String> {
        Ok(Vec::new())
    }

    /// Checks that may fail and end initialisation, called by
    /// `fmi2ExitInitializationMode` after [`FmuModel::load`] and before the last
    /// [`FmuModel::initialize`] (a start time outside the data read, say); `Err` fails
    /// the call with fmi2Error. The default has none.
    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), String> {
        Ok(())
    }

    /// The inputs on which the value of the initial unknown `vr` (an output or a
    /// calculated parameter) depends in Initialization Mode, for its `InitialUnknowns`
    /// `dependencies` (which then also list every parameter, a superset of what it
    /// depends on, so that only the inputs need declaring). `None`, the default: not
    /// declared, and importers must assume it depends on every known, which makes any
    /// feedback coupling an algebraic loop at initialisation.
    fn initial_input_dependencies(_vr: u32) -> Option<&'static [u32]> {
        None
    }

    /// Compute the initial state and outputs at `start_time` from parameters and inputs.
    ///
    /// Called on entering initialisation mode, before any `fmi2Get*` during
    /// initialisation that follows a `fmi2Set*`, and at `fmi2ExitInitializationMode`
    /// after a successful [`FmuModel::validate`]. Must be idempotent and must not panic
    /// on an invalid parameter set (outputs may then be meaningless but finite).
    fn initialize(&mut self, start_time: f64);

    /// Advance from `t` to `t + h` (h > 0, already checked). On return every output
    /// reflects time `t + h`.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), StepError>;

    /// The work `do_step(t, h)` would do with the current parameters (substeps,
    /// samples), so that the export layer refuses a step needing more than
    /// [`MAX_WORK_PER_STEP`] units with fmi2Error instead of running
    /// unbounded. `None` (the default): not declared, every step is taken.
    fn step_work(&self, _t: f64, _h: f64) -> Option<StepWork> {
        None
    }

    /// Problems with the model's own state (not its parameters) in a deserialized FMU
    /// state, e.g. a counter beyond what its parameters allow; the parameters are
    /// checked by the export layer ([`FmuModel::validate`] and the declared bounds).
    fn validate_state(&self) -> Vec<Problem> {
        Vec::new()
    }

    /// Report what happened in the step from `t` to `t + h` just taken (a mode
    /// switch, a limit reached), one `report` call per event. Called only when
    /// `logEvents` is enabled, so a model need not record anything it does not
    /// already keep; it should not allocate itself (`format_args!`).
    fn report_events(&self, _t: f64, _h: f64, _report: &mut dyn FnMut(std::fmt::Arguments<'_>)) {}
}
