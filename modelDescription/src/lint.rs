//! Rules of the FMI 2.0 standard (section 2.2.7 and the causality/variability/initial
//! table) that a schema alone does not check, and which FMPy's validation, fmusim and
//! the Compliance Checker enforce.

use std::collections::{BTreeSet, HashSet};

use crate::{ModelDescription, ScalarVariable, TypeElement};

/// Every rule violation found, as sentences naming the variable; empty when clean.
pub fn lint(md: &ModelDescription) -> Vec<String> {
    let mut problems = Vec::new();
    let vars = &md.model_variables.variables;
    let units: HashSet<&str> = md
        .unit_definitions
        .units
        .iter()
        .map(|u| u.name.as_str())
        .collect();
    let display_units: HashSet<(&str, &str)> = md
        .unit_definitions
        .units
        .iter()
        .flat_map(|u| {
            u.display_units
                .iter()
                .map(move |d| (u.name.as_str(), d.name.as_str()))
        })
        .collect();

    let mut names = HashSet::new();
    let mut vrs = HashSet::new();
    for v in vars {
        if !names.insert(v.name.as_str()) {
            problems.push(format!("duplicate variable name {:?}", v.name));
        }
        // Stricter than FMI 2.0 (which allows a value reference per base type): one
        // number, one variable, so a mis-typed get can never alias another variable.
        if !vrs.insert(v.value_reference) {
            problems.push(format!(
                "{}: duplicate value reference {}",
                v.name, v.value_reference
            ));
        }
        if !is_structured_name(&v.name) {
            problems.push(format!(
                "{:?} is not a legal structured name (FMI 2.0 section 2.2.9)",
                v.name
            ));
        }
        problems.extend(combination_problems(v));
        problems.extend(type_problems(md, v, &units, &display_units));
    }

    problems.extend(structure_problems(md));
    if md.guid.is_empty() {
        problems.push("the guid is empty".into());
    }
    problems
}

/// The FMI 2.0 table of legal causality × variability × initial combinations, and the
/// start-value rules that follow from `initial`.
fn combination_problems(v: &ScalarVariable) -> Vec<String> {
    let mut p = Vec::new();
    let (c, var) = (v.causality, v.variability);
    // (allowed initial values, default initial) per legal combination; None = no initial.
    let rule: Option<(&[&str], Option<&str>)> = match (c, var) {
        ("parameter", "fixed" | "tunable") => Some((&["exact"], Some("exact"))),
        ("calculatedParameter", "fixed" | "tunable") => {
            Some((&["approx", "calculated"], Some("calculated")))
        }
        ("input", "discrete" | "continuous") => Some((&[], None)),
        ("output", "constant") => Some((&["exact"], Some("exact"))),
        ("output", "discrete" | "continuous") => {
            Some((&["exact", "approx", "calculated"], Some("calculated")))
        }
        ("local", "constant") => Some((&["exact"], Some("exact"))),
        ("local", "fixed" | "tunable") => Some((&["approx", "calculated"], Some("calculated"))),
        ("local", "discrete" | "continuous") => {
            Some((&["exact", "approx", "calculated"], Some("calculated")))
        }
        ("independent", "continuous") => Some((&[], None)),
        _ => None,
    };
    let Some((allowed, default)) = rule else {
        p.push(format!(
            "{}: causality {c:?} with variability {var:?} is not allowed",
            v.name
        ));
        return p;
    };
    if let Some(i) = v.initial
        && !allowed.contains(&i)
    {
        p.push(format!(
            "{}: initial {i:?} is not allowed for causality {c:?}, variability {var:?}",
            v.name
        ));
    }
    let initial = v.initial.or(default);
    let has_start = start_present(&v.ty);
    let needs_start = c == "input" || matches!(initial, Some("exact" | "approx"));
    if needs_start && !has_start {
        p.push(format!("{}: a start value is required", v.name));
    }
    if !needs_start && has_start {
        p.push(format!(
            "{}: a start value is not allowed (initial {:?})",
            v.name,
            initial.unwrap_or("none")
        ));
    }
    if var == "continuous" && !matches!(v.ty, TypeElement::Real(_)) {
        p.push(format!("{}: only Real variables can be continuous", v.name));
    }
    p
}

fn start_present(ty: &TypeElement) -> bool {
    match ty {
        TypeElement::Real(r) => r.start.is_some(),
        TypeElement::Integer(i) => i.start.is_some(),
        TypeElement::Boolean(b) => b.start.is_some(),
        TypeElement::Enumeration(e) => e.start.is_some(),
        TypeElement::String(s) => s.start.is_some(),
    }
}

/// Units declared, bounds ordered and finite, start inside bounds, enumeration types
/// declared and start an item.
fn type_problems(
    md: &ModelDescription,
    v: &ScalarVariable,
    units: &HashSet<&str>,
    display_units: &HashSet<(&str, &str)>,
) -> Vec<String> {
    let mut p = Vec::new();
    match &v.ty {
        TypeElement::Real(r) => {
            if let Some(u) = &r.unit
                && !units.contains(u.as_str())
            {
                p.push(format!("{}: unit {u:?} is not declared", v.name));
            }
            if let Some(d) = &r.display_unit {
                match &r.unit {
                    Some(u) if display_units.contains(&(u.as_str(), d.as_str())) => {}
                    _ => p.push(format!(
                        "{}: display unit {d:?} is not declared for its unit",
                        v.name
                    )),
                }
            }
            for (what, x) in [("min", r.min), ("max", r.max), ("start", r.start)] {
                if let Some(x) = x
                    && !x.0.is_finite()
                {
                    p.push(format!("{}: {what} {} is not finite", v.name, x.0));
                }
            }
            p.extend(bound_problems(
                &v.name,
                r.min.map(|x| x.0),
                r.max.map(|x| x.0),
                r.start.map(|x| x.0),
            ));
        }
        TypeElement::Integer(i) => p.extend(bound_problems(
            &v.name,
            i.min.map(f64::from),
            i.max.map(f64::from),
            i.start.map(f64::from),
        )),
        TypeElement::Boolean(_) => {}
        TypeElement::String(s) => {
            if s.start.as_deref().is_some_and(|x| x.contains('\0')) {
                p.push(format!(
                    "{}: the start value contains a NUL character",
                    v.name
                ));
            }
        }
        TypeElement::Enumeration(e) => {
            let ty = md
                .type_definitions
                .simple_types
                .iter()
                .find(|t| t.name == e.declared_type);
            match ty {
                None => p.push(format!(
                    "{}: enumeration type {:?} is not declared",
                    v.name, e.declared_type
                )),
                Some(t) => {
                    if let Some(s) = e.start
                        && !t.enumeration.items.iter().any(|it| it.value == s)
                    {
                        p.push(format!(
                            "{}: start {s} is not an item of {}",
                            v.name, e.declared_type
                        ));
                    }
                }
            }
        }
    }
    p
}

fn bound_problems(
    name: &str,
    min: Option<f64>,
    max: Option<f64>,
    start: Option<f64>,
) -> Vec<String> {
    let mut p = Vec::new();
    if let (Some(lo), Some(hi)) = (min, max)
        && lo > hi
    {
        p.push(format!("{name}: min {lo} exceeds max {hi}"));
    }
    if let (Some(lo), Some(s)) = (min, start)
        && s < lo
    {
        p.push(format!("{name}: start {s} is below min {lo}"));
    }
    if let (Some(hi), Some(s)) = (max, start)
        && s > hi
    {
        p.push(format!("{name}: start {s} is above max {hi}"));
    }
    p
}

/// `Outputs` lists exactly the outputs, `InitialUnknowns` exactly the outputs with
/// initial approx/calculated and the calculated parameters, both in index order, and
/// every dependency index points at an input or parameter-like known.
fn structure_problems(md: &ModelDescription) -> Vec<String> {
    let mut p = Vec::new();
    let vars = &md.model_variables.variables;
    let outputs: Vec<usize> = (1..=vars.len())
        .filter(|&i| vars[i - 1].causality == "output")
        .collect();
    let initial_unknowns: Vec<usize> = (1..=vars.len())
        .filter(|&i| {
            let v = &vars[i - 1];
            let initial = v.initial.unwrap_or("calculated");
            (v.causality == "output" && matches!(initial, "approx" | "calculated"))
                || v.causality == "calculatedParameter"
        })
        .collect();
    let listed = |u: &crate::Unknowns| u.unknowns.iter().map(|u| u.index).collect::<Vec<_>>();
    if listed(&md.model_structure.outputs) != outputs {
        p.push(format!(
            "ModelStructure/Outputs must list the outputs {outputs:?} in order"
        ));
    }
    if listed(&md.model_structure.initial_unknowns) != initial_unknowns {
        p.push(format!(
            "ModelStructure/InitialUnknowns must list {initial_unknowns:?} in order"
        ));
    }
    let inputs: BTreeSet<usize> = (1..=vars.len())
        .filter(|&i| vars[i - 1].causality == "input")
        .collect();
    for u in &md.model_structure.outputs.unknowns {
        for dep in u.dependencies.iter().flat_map(|d| d.split_whitespace()) {
            match dep.parse::<usize>() {
                Ok(i) if inputs.contains(&i) => {}
                _ => p.push(format!(
                    "ModelStructure/Outputs: unknown {} depends on {dep:?}, which is not an input",
                    u.index
                )),
            }
        }
    }
    p
}

/// FMI 2.0 structured names (section 2.2.9), without array subscripts, which this
/// project does not use: `identifier ("." identifier)*` with identifiers
/// `[A-Za-z_][A-Za-z0-9_]*`.
fn is_structured_name(name: &str) -> bool {
    !name.is_empty()
        && name.split('.').all(|id| {
            let mut chars = id.chars();
            matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
                && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        })
}

#[cfg(test)]
pub(crate) fn structured_name_for_tests(name: &str) -> bool {
    is_structured_name(name)
}
