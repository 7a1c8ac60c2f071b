//! The single-variable checks a declaration implies.

use super::{Access, Causality, Choice, FmuModel, Problem, VarType, Variable};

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
