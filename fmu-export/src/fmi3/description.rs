//! The FMI 3.0 model description, generated from the same variable table as the FMI
//! 2.0 one ([`crate::description`]): the same names, value references, units, bounds,
//! start values and descriptions, in FMI 3.0's elements.

use model_description as md;
use model_description::fmi3 as md3;

use crate::description::{causality, description, initial, unit, variability};
use crate::model::{Causality, FmuModel, Initial, VarType};

/// The value reference of `time`, the independent variable FMI 3.0 requires every
/// FMU to declare. No model table uses 0 (checked by [`model_description`]'s caller
/// through the uniqueness test of the description).
pub const TIME_VR: u32 = 0;

/// The typed FMI 3.0 description of `M`, instantiation token included.
pub fn model_description<M: FmuModel>() -> md3::ModelDescription {
    let info = M::info();
    let vars = M::variables();
    let common = |name: &str,
                  value_reference: u32,
                  description: String,
                  causality: &'static str,
                  variability: &'static str,
                  initial: Option<&'static str>| md3::Common {
        name: name.into(),
        value_reference,
        description,
        causality,
        variability,
        initial,
    };
    let has_seconds = info.units.iter().any(|u| u.name == "s");
    let time = md3::Variable::Float64(md3::Float64 {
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
    });
    let variables = std::iter::once(time)
        .chain(vars.iter().map(|v| {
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
                VarType::Boolean { start } => {
                    md3::Variable::Boolean(md3::Boolean { common: c, start })
                }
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
        }))
        .collect();

    let join = |vrs: &mut dyn Iterator<Item = u32>| {
        vrs.map(|vr| vr.to_string()).collect::<Vec<_>>().join(" ")
    };
    let outputs = vars
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| md3::Unknown {
            value_reference: v.vr,
            dependencies: v.dependencies.map(|deps| join(&mut deps.iter().copied())),
        })
        .collect();
    // As in FMI 2.0: the declared inputs plus every parameter, in table order.
    let position = |vr: u32| vars.iter().position(|v| v.vr == vr);
    let parameters: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Parameter)
        .map(|(i, _)| i)
        .collect();
    let initial_unknowns = vars
        .iter()
        .filter(|v| {
            let calculated = matches!(
                v.initial,
                None | Some(Initial::Approx | Initial::Calculated)
            );
            (v.causality == Causality::Output && calculated)
                || v.causality == Causality::CalculatedParameter
        })
        .map(|v| md3::Unknown {
            value_reference: v.vr,
            dependencies: M::initial_input_dependencies(v.vr).map(|inputs| {
                let mut known: Vec<usize> = inputs.iter().filter_map(|&vr| position(vr)).collect();
                known.extend(parameters.iter().copied());
                known.sort_unstable();
                known.dedup();
                join(&mut known.iter().map(|&i| vars[i].vr))
            }),
        })
        .collect();

    let mut units: Vec<md::Unit> = info.units.iter().map(unit).collect();
    if !has_seconds {
        // `time` is in seconds, and every unit a variable names must be defined.
        units.push(md::Unit {
            name: "s".into(),
            base_unit: md::BaseUnit {
                s: Some(1),
                ..Default::default()
            },
            display_units: Vec::new(),
        });
    }

    md3::ModelDescription {
        fmi_version: "3.0",
        model_name: info.model_name.into(),
        instantiation_token: String::new(),
        description: info.description.into(),
        author: info.author.into(),
        version: info.version.into(),
        generation_tool: concat!("fmu-export ", env!("CARGO_PKG_VERSION")).into(),
        variable_naming_convention: "structured",
        co_simulation: md3::CoSimulation {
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
        },
        unit_definitions: md::UnitDefinitions { units },
        type_definitions: md3::TypeDefinitions {
            enumeration_types: info
                .enumerations
                .iter()
                .map(|e| md3::EnumerationType {
                    name: e.name.into(),
                    items: e
                        .items
                        .iter()
                        .map(|&(name, value, description)| md::Item {
                            name: name.into(),
                            value,
                            description: description.into(),
                        })
                        .collect(),
                })
                .collect(),
        },
        log_categories: md::LogCategories {
            // The same categories (the instance filters by them), described with
            // FMI 3.0's status names.
            categories: md::LOG_CATEGORIES
                .iter()
                .map(|(name, description)| md::Category {
                    name: (*name).into(),
                    description: description.replace("fmi2", "fmi3"),
                })
                .collect(),
        },
        default_experiment: md::DefaultExperiment {
            start_time: md::Num(info.default_experiment.0),
            stop_time: md::Num(info.default_experiment.1),
            step_size: md::Num(info.default_experiment.2),
        },
        model_variables: md3::ModelVariables { variables },
        model_structure: md3::ModelStructure {
            outputs,
            initial_unknowns,
        },
    }
    .with_token()
}

/// The instantiation token of `M`'s FMI 3.0 description (what
/// `fmi3InstantiateCoSimulation` checks).
pub fn instantiation_token<M: FmuModel>() -> String {
    model_description::<M>().instantiation_token
}
