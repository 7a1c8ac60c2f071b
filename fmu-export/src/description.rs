//! The model description generated from the same variable table that serves
//! `fmi2Get*`/`fmi2Set*`, so the XML and the binary cannot disagree.

use model_description as md;

use crate::model::{
    Causality, EnumDef, FmuModel, Initial, ModelInfo, UnitDef, VarType, Variability, Variable,
};

/// The typed model description of `M`, GUID included.
pub fn model_description<M: FmuModel>() -> md::ModelDescription {
    let info = M::info();
    let vars = M::variables();
    md::ModelDescription {
        fmi_version: "2.0",
        model_name: info.model_name.into(),
        guid: String::new(),
        description: info.description.into(),
        author: info.author.into(),
        version: info.version.into(),
        generation_tool: concat!("fmu-export ", env!("CARGO_PKG_VERSION")).into(),
        variable_naming_convention: "structured",
        number_of_event_indicators: 0,
        co_simulation: co_simulation(info),
        unit_definitions: md::UnitDefinitions {
            units: info.units.iter().map(unit).collect(),
        },
        type_definitions: type_definitions(info),
        log_categories: log_categories(),
        default_experiment: default_experiment(info),
        model_variables: md::ModelVariables {
            variables: vars.iter().map(scalar_variable).collect(),
        },
        model_structure: md::ModelStructure {
            outputs: md::Unknowns {
                unknowns: outputs(vars),
            },
            initial_unknowns: md::Unknowns {
                unknowns: initial_unknowns(vars),
            },
        },
    }
    .with_guid()
}

/// The capabilities: what the export layer implements, the same for every model.
fn co_simulation(info: &ModelInfo) -> md::CoSimulation {
    md::CoSimulation {
        model_identifier: info.model_identifier.into(),
        needs_execution_tool: false,
        can_handle_variable_communication_step_size: true,
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        can_run_asynchronuously: false,
        can_be_instantiated_only_once_per_process: false,
        can_not_use_memory_management_functions: true,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivative: false,
    }
}

fn type_definitions(info: &ModelInfo) -> md::TypeDefinitions {
    md::TypeDefinitions {
        simple_types: info
            .enumerations
            .iter()
            .map(|e| md::SimpleType {
                name: e.name.into(),
                enumeration: md::EnumerationType { items: items(e) },
            })
            .collect(),
    }
}

/// An enumeration's items, the same in both standards.
pub(crate) fn items(e: &EnumDef) -> Vec<md::Item> {
    e.items
        .iter()
        .map(|&(name, value, description)| md::Item {
            name: name.into(),
            value,
            description: description.into(),
        })
        .collect()
}

/// The log categories the instance filters by, their descriptions passed through
/// `describe` (FMI 3.0 names its statuses `fmi3*`).
pub(crate) fn log_categories_with(describe: impl Fn(&str) -> String) -> md::LogCategories {
    md::LogCategories {
        categories: md::LOG_CATEGORIES
            .iter()
            .map(|(name, description)| md::Category {
                name: (*name).into(),
                description: describe(description),
            })
            .collect(),
    }
}

fn log_categories() -> md::LogCategories {
    log_categories_with(str::to_owned)
}

/// `DefaultExperiment` from the model's (start, stop, step).
pub(crate) fn default_experiment(info: &ModelInfo) -> md::DefaultExperiment {
    md::DefaultExperiment {
        start_time: md::Num(info.default_experiment.0),
        stop_time: md::Num(info.default_experiment.1),
        step_size: md::Num(info.default_experiment.2),
    }
}

fn scalar_variable<M>(v: &Variable<M>) -> md::ScalarVariable {
    md::ScalarVariable {
        name: v.name.into(),
        value_reference: v.vr,
        description: description(v.description, v.ty),
        causality: causality(v.causality),
        variability: variability(v.variability),
        initial: v.initial.map(initial),
        ty: type_element(v.ty),
    }
}

/// The 1-based index in `ModelVariables` of value reference `vr`.
fn index_of<M>(vars: &[Variable<M>], vr: u32) -> Option<usize> {
    vars.iter().position(|v| v.vr == vr).map(|i| i + 1)
}

/// `ModelStructure/Outputs`: every output with its declared dependencies.
fn outputs<M>(vars: &[Variable<M>]) -> Vec<md::Unknown> {
    vars.iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| md::Unknown {
            index: i + 1,
            dependencies: v.dependencies.map(|deps| {
                deps.iter()
                    .map(|&vr| {
                        // An unknown reference is left as is; the lint reports it.
                        index_of(vars, vr).map_or_else(|| format!("vr{vr}"), |i| i.to_string())
                    })
                    .collect::<Vec<_>>()
                    .join(" ")
            }),
        })
        .collect()
}

/// `ModelStructure/InitialUnknowns`: the calculated outputs and calculated
/// parameters, each depending on the inputs the model names and on every parameter.
fn initial_unknowns<M: FmuModel>(vars: &[Variable<M>]) -> Vec<md::Unknown> {
    initial_unknown_positions(vars)
        .into_iter()
        .map(|(i, deps)| md::Unknown {
            index: i + 1,
            dependencies: deps.map(|known| {
                known
                    .iter()
                    .map(|k| (k + 1).to_string())
                    .collect::<Vec<_>>()
                    .join(" ")
            }),
        })
        .collect()
}

/// The initial unknowns as positions in the table, each with the positions it depends
/// on (sorted) when the model names its inputs: the FMI 2.0 and 3.0 descriptions
/// write the same structure, by index and by value reference.
pub(crate) fn initial_unknown_positions<M: FmuModel>(
    vars: &[Variable<M>],
) -> Vec<(usize, Option<Vec<usize>>)> {
    // The knowns of Initialization Mode other than inputs (FMI 2.0: "variables with
    // initial = exact"): the parameters.
    let parameters: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Parameter)
        .map(|(i, _)| i)
        .collect();
    vars.iter()
        .enumerate()
        .filter(|(_, v)| {
            let calculated = matches!(
                v.initial,
                None | Some(Initial::Approx | Initial::Calculated)
            );
            (v.causality == Causality::Output && calculated)
                || v.causality == Causality::CalculatedParameter
        })
        .map(|(i, v)| {
            let deps = M::initial_input_dependencies(v.vr).map(|inputs| {
                let mut known: Vec<usize> = inputs
                    .iter()
                    .filter_map(|&vr| vars.iter().position(|v| v.vr == vr))
                    .collect();
                known.extend(parameters.iter().copied());
                known.sort_unstable();
                known.dedup();
                known
            });
            (i, deps)
        })
        .collect()
}

/// The GUID of `M`'s description (what `fmi2Instantiate` checks).
pub fn guid<M: FmuModel>() -> String {
    model_description::<M>().guid
}

pub(crate) fn unit(u: &UnitDef) -> md::Unit {
    let nz = |x: i32| (x != 0).then_some(x);
    let b = &u.base;
    md::Unit {
        name: u.name.into(),
        base_unit: md::BaseUnit {
            kg: nz(b.kg),
            m: nz(b.m),
            s: nz(b.s),
            a: nz(b.a),
            k: nz(b.k),
            mol: nz(b.mol),
            cd: nz(b.cd),
            rad: nz(b.rad),
            factor: (b.factor != 1.0 && b.factor != 0.0).then_some(md::Num(b.factor)),
            offset: (b.offset != 0.0).then_some(md::Num(b.offset)),
        },
        display_units: u
            .display_units
            .iter()
            .map(|&(name, factor, offset)| md::DisplayUnit {
                name: name.into(),
                factor: (factor != 1.0).then_some(md::Num(factor)),
                offset: (offset != 0.0).then_some(md::Num(offset)),
            })
            .collect(),
    }
}

/// The description as written, and for a choice its values with their meanings:
/// `"Where the DNI comes from. 1 = clear_sky: …; 2 = input: …"`.
pub(crate) fn description(text: &str, ty: VarType) -> String {
    match ty {
        VarType::Integer {
            choices: Some(list),
            ..
        } => {
            let items: Vec<String> = list
                .iter()
                .map(|(value, name, meaning)| format!("{value} = {name}: {meaning}"))
                .collect();
            let sep = if text.is_empty() || text.ends_with('.') {
                " "
            } else {
                ". "
            };
            format!("{text}{sep}{}", items.join("; ")).trim().into()
        }
        _ => text.into(),
    }
}

pub(crate) fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

pub(crate) fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

pub(crate) fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

fn type_element(ty: VarType) -> md::TypeElement {
    match ty {
        VarType::Real {
            unit,
            display_unit,
            min,
            max,
            start,
            ..
        } => md::TypeElement::Real(md::RealAttrs {
            unit: unit.map(Into::into),
            display_unit: display_unit.map(Into::into),
            min: min.map(md::Num),
            max: max.map(md::Num),
            start: start.map(md::Num),
        }),
        VarType::Integer {
            min, max, start, ..
        } => md::TypeElement::Integer(md::IntegerAttrs { min, max, start }),
        VarType::Boolean { start } => md::TypeElement::Boolean(md::BooleanAttrs { start }),
        VarType::Enumeration {
            declared_type,
            start,
        } => md::TypeElement::Enumeration(md::EnumerationAttrs {
            declared_type: declared_type.into(),
            start,
        }),
        VarType::String { start } => md::TypeElement::String(md::StringAttrs {
            start: start.map(Into::into),
        }),
    }
}
