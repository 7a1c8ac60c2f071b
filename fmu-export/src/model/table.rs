//! The generic checks of a whole variable table, which every model's tests run.

use super::{Access, Causality, FmuModel, ModelInfo, VarType, Variable};

/// The checks every variable table must pass, whatever the model: what the lint of the
/// rendered description cannot see (getters, setters, defaults) and what it can, in
/// the terms of the table. Each model's tests run this once; an empty list is a pass.
pub fn check_table<M: FmuModel>() -> Vec<String> {
    let mut bad = Vec::new();
    let vars = M::variables();
    let info = M::info();
    check_identity(vars, &mut bad);
    check_computed_reals::<M>(&mut bad);
    // A default model, and one whose every settable value was changed, then given the
    // start values: every getter must agree (the defaults are the start values).
    let reference = M::default();
    let mut applied = M::default();
    scramble(&mut applied);
    for v in vars {
        if v.description.is_empty() {
            bad.push(format!("{} has no description", v.name));
        }
        check_units(v, info, &mut bad);
        check_choices(v, &mut bad);
        check_setter(v, &mut bad);
        check_start(v, &reference, &mut applied, &mut bad);
    }
    for v in vars.iter().filter(|v| v.causality != Causality::Output) {
        if v.dependencies.is_some() {
            bad.push(format!("{}: dependencies on a non-output", v.name));
        }
    }
    check_restored(vars, &reference, &applied, &mut bad);
    bad
}

/// Value references strictly increasing, names unique.
fn check_identity<M>(vars: &[Variable<M>], bad: &mut Vec<String>) {
    if !vars.windows(2).all(|w| w[0].vr < w[1].vr) {
        bad.push("value references are not strictly increasing".to_owned());
    }
    let mut names: Vec<&str> = vars.iter().map(|v| v.name).collect();
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        bad.push(format!("{} is declared twice", w[0]));
    }
}

/// `computed_reals`, where the model provides it, is the getters of the computed
/// Reals in table order, on a model whose every settable value differs from its
/// default.
fn check_computed_reals<M: FmuModel>(bad: &mut Vec<String>) {
    let mut scrambled = M::default();
    scramble(&mut scrambled);
    let computed: Vec<&Variable<M>> = M::variables()
        .iter()
        .filter(|v| v.is_computed_real())
        .collect();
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
}

/// A Real's unit and display unit are declared in the model's unit table.
fn check_units<M>(v: &Variable<M>, info: &ModelInfo, bad: &mut Vec<String>) {
    let VarType::Real {
        unit, display_unit, ..
    } = v.ty
    else {
        return;
    };
    let unit_declared = |u: &str| info.units.iter().any(|d| d.name == u);
    let display_declared = |u: &str| {
        info.units
            .iter()
            .any(|d| d.display_units.iter().any(|&(n, _, _)| n == u))
    };
    match unit {
        Some(u) if !unit_declared(u) => bad.push(format!("{}: unit {u} undeclared", v.name)),
        None => bad.push(format!("{} has no unit", v.name)),
        _ => {}
    }
    if let Some(u) = display_unit.filter(|u| !display_declared(u)) {
        bad.push(format!("{}: display unit {u} undeclared", v.name));
    }
}

/// No value listed twice among an Integer's choices.
fn check_choices<M>(v: &Variable<M>, bad: &mut Vec<String>) {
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
}

/// A setter exactly on what a master may set (parameters and inputs).
fn check_setter<M>(v: &Variable<M>, bad: &mut Vec<String>) {
    let settable = settable_now(v);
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
}

/// A start value exactly on what a master may set, one its own checks accept and the
/// model's default; applied to `applied` for [`check_restored`].
fn check_start<M: FmuModel>(
    v: &Variable<M>,
    reference: &M,
    applied: &mut M,
    bad: &mut Vec<String>,
) {
    let settable = settable_now(v);
    let start = match (v.ty, v.access) {
        (VarType::Real { start: Some(x), .. }, Access::Real { get, set }) => {
            if let Some(set) = set {
                set(applied, x);
            }
            Some((v.check_real(x), get(reference).to_bits() == x.to_bits()))
        }
        (
            VarType::Integer { start: Some(x), .. } | VarType::Enumeration { start: Some(x), .. },
            Access::Integer { get, set },
        ) => {
            if let Some(set) = set {
                set(applied, x);
            }
            Some((v.check_integer(x), get(reference) == x))
        }
        (VarType::Boolean { start: Some(x) }, Access::Boolean { get, set }) => {
            if let Some(set) = set {
                set(applied, x);
            }
            Some((v.check_boolean(x), get(reference) == x))
        }
        (VarType::String { start: Some(x) }, Access::String { get, set }) => {
            if let Some(set) = set {
                set(applied, x);
            }
            Some((v.check_string(x), get(reference) == x))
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

/// Every settable value of the scrambled model, after the start values were applied,
/// is its default again.
fn check_restored<M: FmuModel>(
    vars: &[Variable<M>],
    reference: &M,
    applied: &M,
    bad: &mut Vec<String>,
) {
    for v in vars.iter().filter(|v| settable_now(v)) {
        let same = match v.access {
            Access::Real { get, .. } => get(applied).to_bits() == get(reference).to_bits(),
            Access::Integer { get, .. } => get(applied) == get(reference),
            Access::Boolean { get, .. } => get(applied) == get(reference),
            Access::String { get, .. } => get(applied) == get(reference),
        };
        if !same {
            bad.push(format!(
                "{}: the start value does not restore the default",
                v.name
            ));
        }
    }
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
