//! What a model implements to become an FMU: the [`FmuModel`] trait and its
//! variable table ([`Variable`]). Nothing here is `unsafe`; the C boundary lives in
//! [`crate::ffi`].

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
    /// [`crate::instance::MAX_WORK_PER_STEP`] units with fmi2Error instead of running
    /// unbounded. `None` (the default): not declared, every step is taken.
    fn step_work(&self, _t: f64, _h: f64) -> Option<crate::instance::StepWork> {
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

// ---------------------------------------------------------------------------------
// Builder: tables are `static`s, so these are `const fn`s. A misuse (a unit on an
// Integer, say) panics during constant evaluation, i.e. fails the build.

impl<M> Variable<M> {
    const fn base(vr: u32, name: &'static str, ty: VarType, access: Access<M>) -> Self {
        Self {
            vr,
            name,
            description: "",
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: None,
            ty,
            access,
            dependencies: None,
        }
    }

    /// A Real variable read by `get` (local and continuous until told otherwise).
    pub const fn real(vr: u32, name: &'static str, get: fn(&M) -> f64) -> Self {
        let ty = VarType::Real {
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            min_exclusive: false,
            start: None,
        };
        Self::base(vr, name, ty, Access::Real { get, set: None })
    }

    /// An Integer variable read by `get` (discrete).
    pub const fn integer(vr: u32, name: &'static str, get: fn(&M) -> i32) -> Self {
        let ty = VarType::Integer {
            min: None,
            max: None,
            choices: None,
            start: None,
        };
        let mut v = Self::base(vr, name, ty, Access::Integer { get, set: None });
        v.variability = Variability::Discrete;
        v
    }

    /// A Boolean variable read by `get` (discrete).
    pub const fn boolean(vr: u32, name: &'static str, get: fn(&M) -> bool) -> Self {
        let ty = VarType::Boolean { start: None };
        let mut v = Self::base(vr, name, ty, Access::Boolean { get, set: None });
        v.variability = Variability::Discrete;
        v
    }

    /// A String variable read by `get` (discrete: FMI allows only Reals to be
    /// continuous).
    pub const fn string(vr: u32, name: &'static str, get: fn(&M) -> &str) -> Self {
        let ty = VarType::String { start: None };
        let mut v = Self::base(vr, name, ty, Access::String { get, set: None });
        v.variability = Variability::Discrete;
        v
    }

    /// An Enumeration variable of type `declared_type`, accessed as Integer.
    pub const fn enumeration(
        vr: u32,
        name: &'static str,
        declared_type: &'static str,
        get: fn(&M) -> i32,
    ) -> Self {
        let ty = VarType::Enumeration {
            declared_type,
            start: None,
        };
        let mut v = Self::base(vr, name, ty, Access::Integer { get, set: None });
        v.variability = Variability::Discrete;
        v
    }

    /// Set the description (surrounding white space dropped: a description built from
    /// doc comments starts with their space).
    pub const fn describe(mut self, description: &'static str) -> Self {
        self.description = description.trim_ascii();
        self
    }

    /// Set the unit of a Real.
    pub const fn unit(mut self, name: &'static str) -> Self {
        match &mut self.ty {
            VarType::Real { unit, .. } => *unit = Some(name),
            _ => panic!("unit() on a non-Real variable"),
        }
        self
    }

    /// Set the display unit of a Real.
    pub const fn display_unit(mut self, name: &'static str) -> Self {
        match &mut self.ty {
            VarType::Real { display_unit, .. } => *display_unit = Some(name),
            _ => panic!("display_unit() on a non-Real variable"),
        }
        self
    }

    /// Set inclusive bounds of a Real (use `f64::NEG_INFINITY`/`INFINITY` for one side:
    /// an infinite bound is not written).
    pub const fn range(mut self, lo: f64, hi: f64) -> Self {
        match &mut self.ty {
            VarType::Real { min, max, .. } => {
                *min = if lo.is_finite() { Some(lo) } else { None };
                *max = if hi.is_finite() { Some(hi) } else { None };
            }
            _ => panic!("range() on a non-Real variable"),
        }
        self
    }

    /// Make the lower bound of a Real exclusive: the value must exceed it.
    pub const fn above(mut self, lo: f64) -> Self {
        match &mut self.ty {
            VarType::Real {
                min, min_exclusive, ..
            } => {
                *min = Some(lo);
                *min_exclusive = true;
            }
            _ => panic!("above() on a non-Real variable"),
        }
        self
    }

    /// Make an Integer a choice among `choices` (its bounds become their range).
    pub const fn choices(mut self, list: &'static [Choice]) -> Self {
        match &mut self.ty {
            VarType::Integer {
                min, max, choices, ..
            } => {
                assert!(!list.is_empty(), "choices() needs at least one value");
                let (mut lo, mut hi) = (list[0].0, list[0].0);
                let mut i = 1;
                while i < list.len() {
                    lo = if list[i].0 < lo { list[i].0 } else { lo };
                    hi = if list[i].0 > hi { list[i].0 } else { hi };
                    i += 1;
                }
                *min = Some(lo);
                *max = Some(hi);
                *choices = Some(list);
            }
            _ => panic!("choices() on a non-Integer variable"),
        }
        self
    }

    /// Set inclusive bounds of an Integer.
    pub const fn int_range(mut self, lo: i32, hi: i32) -> Self {
        match &mut self.ty {
            VarType::Integer { min, max, .. } => {
                *min = Some(lo);
                *max = Some(hi);
            }
            _ => panic!("int_range() on a non-Integer variable"),
        }
        self
    }

    /// Set the start value of a Real.
    pub const fn start(mut self, value: f64) -> Self {
        match &mut self.ty {
            VarType::Real { start, .. } => *start = Some(value),
            _ => panic!("start() on a non-Real variable"),
        }
        self
    }

    /// Set the start value of an Integer or Enumeration.
    pub const fn start_int(mut self, value: i32) -> Self {
        match &mut self.ty {
            VarType::Integer { start, .. } | VarType::Enumeration { start, .. } => {
                *start = Some(value)
            }
            _ => panic!("start_int() on a non-Integer variable"),
        }
        self
    }

    /// Set the start value of a Boolean.
    pub const fn start_bool(mut self, value: bool) -> Self {
        match &mut self.ty {
            VarType::Boolean { start } => *start = Some(value),
            _ => panic!("start_bool() on a non-Boolean variable"),
        }
        self
    }

    /// Set the start value of a String.
    pub const fn start_str(mut self, value: &'static str) -> Self {
        match &mut self.ty {
            VarType::String { start } => *start = Some(value),
            _ => panic!("start_str() on a non-String variable"),
        }
        self
    }

    /// Make a Real writable.
    pub const fn set_real(mut self, set: fn(&mut M, f64)) -> Self {
        match self.access {
            Access::Real { get, .. } => {
                self.access = Access::Real {
                    get,
                    set: Some(set),
                }
            }
            _ => panic!("set_real() on a non-Real variable"),
        }
        self
    }

    /// Make an Integer or Enumeration writable.
    pub const fn set_int(mut self, set: fn(&mut M, i32)) -> Self {
        match self.access {
            Access::Integer { get, .. } => {
                self.access = Access::Integer {
                    get,
                    set: Some(set),
                }
            }
            _ => panic!("set_int() on a non-Integer variable"),
        }
        self
    }

    /// Make a Boolean writable.
    pub const fn set_bool(mut self, set: fn(&mut M, bool)) -> Self {
        match self.access {
            Access::Boolean { get, .. } => {
                self.access = Access::Boolean {
                    get,
                    set: Some(set),
                }
            }
            _ => panic!("set_bool() on a non-Boolean variable"),
        }
        self
    }

    /// Make a String writable.
    pub const fn set_str(mut self, set: fn(&mut M, &str)) -> Self {
        match self.access {
            Access::String { get, .. } => {
                self.access = Access::String {
                    get,
                    set: Some(set),
                }
            }
            _ => panic!("set_str() on a non-String variable"),
        }
        self
    }

    /// A fixed parameter (`initial="exact"`); needs a start value and a setter.
    pub const fn parameter(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Exact);
        self
    }

    /// A tunable parameter: may be set between steps.
    pub const fn tunable(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Tunable;
        self.initial = Some(Initial::Exact);
        self
    }

    /// A calculated parameter (computed during initialisation, read-only).
    pub const fn calculated_parameter(mut self) -> Self {
        self = self.read_only();
        self.causality = Causality::CalculatedParameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Calculated);
        self
    }

    /// An input; needs a start value and a setter.
    pub const fn input(mut self) -> Self {
        self.causality = Causality::Input;
        self
    }

    /// Discrete variability: the value changes only at instants (a sampled output).
    pub const fn discrete(mut self) -> Self {
        self.variability = Variability::Discrete;
        self
    }

    /// An output (`initial="calculated"`).
    pub const fn output(mut self) -> Self {
        self = self.read_only();
        self.causality = Causality::Output;
        self.initial = Some(Initial::Calculated);
        self
    }

    /// Drop the setter: [`crate::declare_variables!`] gives every field one, and
    /// outputs and calculated parameters are not for the master to write.
    const fn read_only(mut self) -> Self {
        self.access = match self.access {
            Access::Real { get, .. } => Access::Real { get, set: None },
            Access::Integer { get, .. } => Access::Integer { get, set: None },
            Access::Boolean { get, .. } => Access::Boolean { get, set: None },
            Access::String { get, .. } => Access::String { get, set: None },
        };
        self
    }

    /// Declare the inputs (by value reference) this output depends on directly;
    /// `&[]` means none: the output changes only in `fmi2DoStep`.
    pub const fn depends_on(mut self, vrs: &'static [u32]) -> Self {
        self.dependencies = Some(vrs);
        self
    }
}

// ---------------------------------------------------------------------------------
// The single-variable checks a declaration implies: `fmi2Set*` runs them on every
// value it is given, and [`declared_problems`] on a whole model (a parameter set built
// in Rust, or restored from a state), so neither a model's `validate` nor a test
// repeats them.

impl<M: FmuModel> Variable<M> {
    /// A Real the model computes: an output, a calculated parameter or a local, which
    /// the export layer holds at its last finite value after each step.
    pub const fn is_computed_real(&self) -> bool {
        matches!(self.access, Access::Real { .. })
            && matches!(
                self.causality,
                Causality::Output | Causality::CalculatedParameter | Causality::Local
            )
    }

    /// May `x` be given to this Real variable? `Err(reason)` if not.
    pub fn check_real(&self, x: f64) -> Result<(), String> {
        if !x.is_finite() {
            return Err("the value is not finite".into());
        }
        match self.ty {
            VarType::Real {
                min,
                max,
                min_exclusive,
                ..
            } => match min {
                Some(lo) if min_exclusive && x <= lo => Err(format!("must exceed {lo}")),
                _ => check_bounds(x, min, max),
            },
            _ => Err("it is not a Real variable".into()),
        }
    }

    /// May `x` be given to this Integer (or Enumeration) variable? `Err(reason)` if not.
    pub fn check_integer(&self, x: i32) -> Result<(), String> {
        match self.ty {
            VarType::Integer {
                choices: Some(list),
                ..
            } => {
                if list.iter().any(|&(value, _, _)| value == x) {
                    Ok(())
                } else {
                    Err(format!("allowed values: {}", choice_list(list)))
                }
            }
            VarType::Integer { min, max, .. } => {
                check_bounds(f64::from(x), min.map(f64::from), max.map(f64::from))
            }
            VarType::Enumeration { declared_type, .. } => {
                let items = M::info()
                    .enumerations
                    .iter()
                    .find(|e| e.name == declared_type)
                    .map_or(&[][..], |e| e.items);
                if items.iter().any(|&(_, value, _)| value == x) {
                    Ok(())
                } else {
                    let legal: Vec<String> =
                        items.iter().map(|(n, v, _)| format!("{v} ({n})")).collect();
                    Err(format!(
                        "not an item of {declared_type}: {}",
                        legal.join(", ")
                    ))
                }
            }
            _ => Err("it is not an Integer or Enumeration variable".into()),
        }
    }

    /// May `x` be given to this Boolean variable? `Err(reason)` if not.
    pub fn check_boolean(&self, _x: bool) -> Result<(), String> {
        match self.ty {
            VarType::Boolean { .. } => Ok(()),
            _ => Err("it is not a Boolean variable".into()),
        }
    }

    /// May `x` be given to this String variable? `Err(reason)` if not. A NUL byte is
    /// refused: fmi2GetString could not hand the value back whole.
    pub fn check_string(&self, x: &str) -> Result<(), String> {
        match self.ty {
            VarType::String { .. } if x.contains('\0') => {
                Err("it contains a NUL character, which a C string cannot hold".into())
            }
            VarType::String { .. } => Ok(()),
            _ => Err("it is not a String variable".into()),
        }
    }
}

/// `1 (clear_sky), 2 (input)`: the legal values of a choice, for messages.
pub fn choice_list(list: &[Choice]) -> String {
    let items: Vec<String> = list.iter().map(|(v, n, _)| format!("{v} ({n})")).collect();
    items.join(", ")
}

fn check_bounds(x: f64, min: Option<f64>, max: Option<f64>) -> Result<(), String> {
    match (min, max) {
        (Some(lo), _) if x < lo => Err(format!("below the minimum {lo}")),
        (_, Some(hi)) if x > hi => Err(format!("above the maximum {hi}")),
        _ => Ok(()),
    }
}

/// Every settable variable (parameter or input) of `model` whose current value its own
/// declaration refuses: out of range, not finite, not one of its choices. A model's
/// `validate` starts with this and adds the rules that relate several variables.
pub fn declared_problems<M: FmuModel>(model: &M) -> Vec<Problem> {
    let mut problems = Vec::new();
    for v in M::variables() {
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        let (value, verdict) = match v.access {
            Access::Real { get, .. } => {
                let x = get(model);
                (x.to_string(), v.check_real(x))
            }
            Access::Integer { get, .. } => {
                let x = get(model);
                (x.to_string(), v.check_integer(x))
            }
            Access::Boolean { get, .. } => {
                let x = get(model);
                (x.to_string(), v.check_boolean(x))
            }
            Access::String { get, .. } => {
                let x = get(model);
                (format!("{x:?}"), v.check_string(x))
            }
        };
        if let Err(reason) = verdict {
            problems.push(Problem {
                variable: v.name,
                value,
                reason,
            });
        }
    }
    problems
}

/// The checks every variable table must pass, whatever the model: what the lint of the
/// rendered description cannot see (getters, setters, defaults) and what it can, in
/// the terms of the table. Each model's tests run this once; an empty list is a pass.
pub fn check_table<M: FmuModel>() -> Vec<String> {
    let mut bad = Vec::new();
    let vars = M::variables();
    let info = M::info();
    if !vars.windows(2).all(|w| w[0].vr < w[1].vr) {
        bad.push("value references are not strictly increasing".to_owned());
    }
    let mut names: Vec<&str> = vars.iter().map(|v| v.name).collect();
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        bad.push(format!("{} is declared twice", w[0]));
    }
    let unit_declared = |u: &str| info.units.iter().any(|d| d.name == u);
    let display_declared = |u: &str| {
        info.units
            .iter()
            .any(|d| d.display_units.iter().any(|&(n, _, _)| n == u))
    };
    // `computed_reals`, where the model provides it, is the getters of the computed
    // Reals in table order, on a model whose every settable value differs from its
    // default.
    let mut scrambled = M::default();
    scramble(&mut scrambled);
    let computed: Vec<&Variable<M>> = vars.iter().filter(|v| v.is_computed_real()).collect();
    let mut batch = vec![f64::NAN; computed.len()];
    if scrambled.computed_reals(&mut batch) {
        for (v, x) in computed.iter().zip(&batch) {
            let Access::Real { get, .. } = v.access else {
                continue;
            };
            let (name, y) = (v.name, get(&scrambled));
            if y.to_bits() != x.to_bits() {
                bad.push(format!("computed_reals gives {name} = {x}, its getter {y}"));
            }
        }
    }
    // A default model, and one whose every settable value was changed, then given the
    // start values: every getter must agree (the defaults are the start values).
    let reference = M::default();
    let mut applied = M::default();
    scramble(&mut applied);
    for v in vars {
        if v.description.is_empty() {
            bad.push(format!("{} has no description", v.name));
        }
        if let VarType::Real {
            unit, display_unit, ..
        } = v.ty
        {
            match unit {
                Some(u) if !unit_declared(u) => {
                    bad.push(format!("{}: unit {u} undeclared", v.name))
                }
                None => bad.push(format!("{} has no unit", v.name)),
                _ => {}
            }
            if let Some(u) = display_unit.filter(|u| !display_declared(u)) {
                bad.push(format!("{}: display unit {u} undeclared", v.name));
            }
        }
        if let VarType::Integer {
            choices: Some(list),
            ..
        } = v.ty
        {
            let mut values: Vec<i32> = list.iter().map(|c| c.0).collect();
            values.sort_unstable();
            values.dedup();
            if values.len() != list.len() {
                bad.push(format!("{}: a choice value is listed twice", v.name));
            }
        }
        let settable = matches!(v.causality, Causality::Parameter | Causality::Input);
        let has_setter = match v.access {
            Access::Real { set, .. } => set.is_some(),
            Access::Integer { set, .. } => set.is_some(),
            Access::Boolean { set, .. } => set.is_some(),
            Access::String { set, .. } => set.is_some(),
        };
        if settable != has_setter {
            bad.push(format!(
                "{}: a {:?} {} a setter",
                v.name,
                v.causality,
                if has_setter { "with" } else { "without" }
            ));
        }
        let start = match (v.ty, v.access) {
            (VarType::Real { start: Some(x), .. }, Access::Real { get, set }) => {
                if let Some(set) = set {
                    set(&mut applied, x);
                }
                Some((v.check_real(x), get(&reference).to_bits() == x.to_bits()))
            }
            (
                VarType::Integer { start: Some(x), .. }
                | VarType::Enumeration { start: Some(x), .. },
                Access::Integer { get, set },
            ) => {
                if let Some(set) = set {
                    set(&mut applied, x);
                }
                Some((v.check_integer(x), get(&reference) == x))
            }
            (VarType::Boolean { start: Some(x) }, Access::Boolean { get, set }) => {
                if let Some(set) = set {
                    set(&mut applied, x);
                }
                Some((v.check_boolean(x), get(&reference) == x))
            }
            (VarType::String { start: Some(x) }, Access::String { get, set }) => {
                if let Some(set) = set {
                    set(&mut applied, x);
                }
                Some((v.check_string(x), get(&reference) == x))
            }
            _ => None,
        };
        match start {
            None if settable => bad.push(format!("{} has no start value", v.name)),
            Some(_) if !settable => bad.push(format!("{} must not have a start value", v.name)),
            Some((Err(why), _)) => bad.push(format!("{}: start value refused: {why}", v.name)),
            Some((Ok(()), false)) => bad.push(format!(
                "{}: the model's default is not the start value",
                v.name
            )),
            _ => {}
        }
    }
    for v in vars.iter().filter(|v| v.causality != Causality::Output) {
        if v.dependencies.is_some() {
            bad.push(format!("{}: dependencies on a non-output", v.name));
        }
    }
    for v in vars.iter().filter(|v| settable_now(v)) {
        let same = match v.access {
            Access::Real { get, .. } => get(&applied).to_bits() == get(&reference).to_bits(),
            Access::Integer { get, .. } => get(&applied) == get(&reference),
            Access::Boolean { get, .. } => get(&applied) == get(&reference),
            Access::String { get, .. } => get(&applied) == get(&reference),
        };
        if !same {
            bad.push(format!(
                "{}: the start value does not restore the default",
                v.name
            ));
        }
    }
    bad
}

fn settable_now<M>(v: &Variable<M>) -> bool {
    matches!(v.causality, Causality::Parameter | Causality::Input)
}

/// Change every settable value of `m` (so that restoring the start values is a test).
fn scramble<M: FmuModel>(m: &mut M) {
    for v in M::variables().iter().filter(|v| settable_now(v)) {
        match v.access {
            Access::Real {
                get,
                set: Some(set),
            } => {
                let x = get(m);
                set(m, if x == 0.0 { 1.0 } else { -x });
            }
            Access::Integer {
                get,
                set: Some(set),
            } => {
                let x = get(m);
                set(m, x.wrapping_add(1));
            }
            Access::Boolean {
                get,
                set: Some(set),
            } => {
                let x = get(m);
                set(m, !x);
            }
            Access::String {
                get,
                set: Some(set),
            } => {
                let x = format!("{}~", get(m));
                set(m, &x);
            }
            _ => {}
        }
    }
}
