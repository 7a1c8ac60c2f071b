//! The `const` builder of a [`Variable`]: tables are `static`s.

use super::{Access, Causality, Choice, Initial, VarType, Variability, Variable};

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
