//! The FMI 3.0 model description, generated from the same variable table as the FMI
//! 2.0 one ([`crate::description`]): the same names, value references, units, bounds,
//! start values and descriptions, in FMI 3.0's elements.

use model_description as md;
use model_description::fmi3 as md3;

use crate::description::{
    causality, default_experiment, description, initial, initial_unknown_positions, items,
    log_categories_with, unit, variability,
};
use crate::model::{Causality, FmuModel, ModelInfo, VarType, Variable};

/// The value reference of `time`, the independent variable FMI 3.0 requires every
/// FMU to declare. No model table uses 0 (checked by [`model_description`]'s caller
/// through the uniqueness test of the description).
pub const TIME_VR: u32 = 0;

/// The typed FMI 3.0 description of `M`, instantiation token included.
pub fn model_description<M: FmuModel>() -> md3::ModelDescription {
    let info = M::info();
    let vars = M::variables();
    md3::ModelDescription {
        fmi_version: "3.0",
        model_name: info.model_name.into(),
        instantiation_token: String::new(),
        description: info.description.into(),
        author: info.author.into(),
        version: info.version.into(),
        generation_tool: concat!("fmu-export ", env!("CARGO_PKG_VERSION")).into(),
        variable_naming_convention: "structured",
        co_simulation: co_simulation(info),
        unit_definitions: md::UnitDefinitions { units: units(info) },
        type_definitions: md3::TypeDefinitions {
            enumeration_types: info
                .enumerations
                .iter()
                .map(|e| md3::EnumerationType {
                    name: e.name.into(),
                    items: items(e),
                })
                .collect(),
        },
        // The same categories (the instance filters by them), described with FMI 3.0's
        // status names.
        log_categories: log_categories_with(|d| d.replace("fmi2", "fmi3")),
        default_experiment: default_experiment(info),
        model_variables: md3::ModelVariables {
            variables: std::iter::once(time_variable())
                .chain(vars.iter().map(variable))
                .collect(),
        },
        model_structure: md3::ModelStructure {
            outputs: outputs(vars),
            initial_unknowns: initial_unknowns(vars),
        },
    }
    .with_token()
}

/// The capabilities: what the export layer implements, the same for every model.
fn co_simulation(info: &ModelInfo) -> md3::CoSimulation {
    md3::CoSimulation {
        model_identifier: info.model_identifier.into(),
        needs_execution_tool: false,
        can_be_instantiated_only_once_per_process: false,
        can_get_and_set_fmu_state: true,
        can_serialize_fmu_state: true,
        provides_directional_derivatives: false,
        provides_adjoint_derivatives: false,
        can_handle_variable_communication_step_size: true,
        max_output_derivative_order: 0,
        provides_intermediate_update: false,
        might_return_early_from_do_step: false,
        has_event_mode: false,
    }
}

/// The model's units, and seconds if it has none: `time` is in seconds, and every unit
/// a variable names must be defined.
fn units(info: &ModelInfo) -> Vec<md::Unit> {
    let mut units: Vec<md::Unit> = info.units.iter().map(unit).collect();
    if !info.units.iter().any(|u| u.name == "s") {
        units.push(md::Unit {
            name: "s".into(),
            base_unit: md::BaseUnit {
                s: Some(1),
                ..Default::default()
            },
            display_units: Vec::new(),
        });
    }
    units
}

fn common(
    name: &str,
    value_reference: u32,
    description: String,
    causality: &'static str,
    variability: &'static str,
    initial: Option<&'static str>,
) -> md3::Common {
    md3::Common {
        name: name.into(),
        value_reference,
        description,
        causality,
        variability,
        initial,
    }
}

/// The independent variable FMI 3.0 requires.
fn time_variable() -> md3::Variable {
    md3::Variable::Float64(md3::Float64 {
        common: common(
            "time",
            TIME_VR,
            "Simulation time".into(),
            "independent",
            "continuous",
            None,
        ),
        unit: Some("s".into()),
        display_unit: None,
        min: None,
        max: None,
        start: None,
    })
}

/// One row of the table as its FMI 3.0 element.
fn variable<M>(v: &Variable<M>) -> md3::Variable {
    let c = common(
        v.name,
        v.vr,
        description(v.description, v.ty),
        causality(v.causality),
        variability(v.variability),
        v.initial.map(initial),
    );
    match v.ty {
        VarType::Real {
            unit,
            display_unit,
            min,
            max,
            start,
            ..
        } => md3::Variable::Float64(md3::Float64 {
            common: c,
            unit: unit.map(Into::into),
            display_unit: display_unit.map(Into::into),
            min: min.map(md::Num),
            max: max.map(md::Num),
            start: start.map(md::Num),
        }),
        VarType::Integer {
            min, max, start, ..
        } => md3::Variable::Int32(md3::Int32 {
            common: c,
            min,
            max,
            start,
        }),
        VarType::Boolean { start } => md3::Variable::Boolean(md3::Boolean { common: c, start }),
        VarType::Enumeration {
            declared_type,
            start,
        } => md3::Variable::Enumeration(md3::Enumeration {
            common: c,
            declared_type: declared_type.into(),
            start,
        }),
        VarType::String { start } => md3::Variable::String(md3::StringVar {
            common: c,
            start: start.map(|s| md3::StringStart { value: s.into() }),
        }),
    }
}

fn join(vrs: impl Iterator<Item = u32>) -> String {
    vrs.map(|vr| vr.to_string()).collect::<Vec<_>>().join(" ")
}

/// `ModelStructure/Output`: every output with its declared dependencies, by value
/// reference.
fn outputs<M>(vars: &[Variable<M>]) -> Vec<md3::Unknown> {
    vars.iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| md3::Unknown {
            value_reference: v.vr,
            dependencies: v.dependencies.map(|deps| join(deps.iter().copied())),
        })
        .collect()
}

/// `ModelStructure/InitialUnknown`: as in FMI 2.0 (the declared inputs plus every
/// parameter, in table order), by value reference.
fn initial_unknowns<M: FmuModel>(vars: &[Variable<M>]) -> Vec<md3::Unknown> {
    initial_unknown_positions(vars)
        .into_iter()
        .map(|(i, deps)| md3::Unknown {
            value_reference: vars[i].vr,
            dependencies: deps.map(|known| join(known.iter().map(|&k| vars[k].vr))),
        })
        .collect()
}

/// The instantiation token of `M`'s FMI 3.0 description (what
/// `fmi3InstantiateCoSimulation` checks).
pub fn instantiation_token<M: FmuModel>() -> String {
    model_description::<M>().instantiation_token
}
