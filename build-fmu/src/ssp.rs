//! `SystemStructure.ssd` (SSP 1.0) of the coupled pair: both FMUs as components,
//! the four connections of MODEL.md section 8, and the natural step sizes (0.1 s
//! plant, 1 s controller) as an annotation, since SSP 1.0 has no attribute for them.

use model_description::{ModelDescription, TypeElement};

use crate::Fmu;
use crate::docs::escape;

/// The connections: (from element, connector) → (to element, connector).
pub const CONNECTIONS: [(&str, &str, &str, &str); 4] = [
    ("plant", "I_av", "controller", "I_av"),
    ("plant", "beta", "controller", "beta"),
    ("plant", "sun_zenith", "controller", "sun_zenith"),
    ("controller", "u_cmd", "plant", "u_cmd"),
];

/// Annotation type for the step-size hints.
pub const STEP_ANNOTATION: &str = "org.bpv-fmu.StepSizes";

/// Connectors of one component: the inputs that are connected, and every output
/// (so that masters can record them). Unconnected inputs are left out on purpose:
/// some masters (fmpy.ssp) set every input connector each step, starting from 0,
/// which would override start values such as `bio_scale = 1`.
fn connectors(element: &str, md: &ModelDescription) -> String {
    let connected = |name: &str| CONNECTIONS.iter().any(|c| c.2 == element && c.3 == name);
    let mut s = String::new();
    for v in &md.model_variables.variables {
        let listed = match v.causality {
            "output" => true,
            "input" => connected(&v.name),
            _ => false,
        };
        if !listed {
            continue;
        }
        let ty = match &v.ty {
            TypeElement::Real(r) => match &r.unit {
                Some(u) => format!("<ssc:Real unit=\"{}\"/>", escape(u)),
                None => "<ssc:Real/>".into(),
            },
            TypeElement::Integer(_) | TypeElement::Enumeration(_) => "<ssc:Integer/>".into(),
            TypeElement::Boolean(_) => "<ssc:Boolean/>".into(),
        };
        s.push_str(&format!(
            "          <ssd:Connector name=\"{}\" kind=\"{}\">{ty}</ssd:Connector>\n",
            escape(&v.name),
            v.causality
        ));
    }
    s
}

/// Units used by the connectors, declared at the root (SSP requires it).
fn units(fmus: [&Fmu; 2]) -> String {
    let mut seen = std::collections::BTreeMap::new();
    for f in fmus {
        for u in &f.description.unit_definitions.units {
            seen.entry(u.name.clone())
                .or_insert_with(|| u.base_unit.clone());
        }
    }
    let mut s = String::new();
    for (name, b) in seen {
        let mut attrs = String::new();
        for (k, v) in [
            ("kg", b.kg),
            ("m", b.m),
            ("s", b.s),
            ("A", b.a),
            ("K", b.k),
            ("mol", b.mol),
            ("cd", b.cd),
            ("rad", b.rad),
        ] {
            if let Some(v) = v {
                attrs.push_str(&format!(" {k}=\"{v}\""));
            }
        }
        if let Some(f) = b.factor {
            attrs.push_str(&format!(" factor=\"{}\"", f.0));
        }
        if let Some(o) = b.offset {
            attrs.push_str(&format!(" offset=\"{}\"", o.0));
        }
        s.push_str(&format!(
            "    <ssc:Unit name=\"{}\"><ssc:BaseUnit{attrs}/></ssc:Unit>\n",
            escape(&name)
        ));
    }
    s
}

/// The SSD document.
pub fn system_structure(plant: &Fmu, controller: &Fmu) -> String {
    let component = |name: &str, fmu: &Fmu| {
        format!(
            "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{id}.fmu\">\n        <ssd:Connectors>\n{connectors}        </ssd:Connectors>\n      </ssd:Component>\n",
            id = fmu.model_identifier(),
            connectors = connectors(name, &fmu.description),
        )
    };
    let connections: String = CONNECTIONS
        .iter()
        .map(|(a, ac, b, bc)| {
            format!(
                "      <ssd:Connection startElement=\"{a}\" startConnector=\"{ac}\" endElement=\"{b}\" endConnector=\"{bc}\"/>\n"
            )
        })
        .collect();
    let de = &plant.description.default_experiment;
    let step = |f: &Fmu| f.description.default_experiment.step_size.0;
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="BpvSystem">
  <ssd:System name="BpvSystem" description="BPV array (0.1 s plant) coupled with the dual-mode controller (1 s), Gauss-Seidel: controller before plant">
    <ssd:Elements>
{plant}{controller}    </ssd:Elements>
    <ssd:Connections>
{connections}    </ssd:Connections>
  </ssd:System>
  <ssd:Units>
{units}  </ssd:Units>
  <ssd:DefaultExperiment startTime="{start}" stopTime="{stop}">
    <ssd:Annotations>
      <ssc:Annotation type="{STEP_ANNOTATION}">
        <StepSizes xmlns="urn:bpv-fmu:step-sizes" communicationStepSize="{comm}">
          <Component name="plant" stepSize="{plant_step}"/>
          <Component name="controller" stepSize="{controller_step}"/>
        </StepSizes>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"#,
        plant = component("plant", plant),
        controller = component("controller", controller),
        units = units([plant, controller]),
        start = de.start_time.0,
        stop = de.stop_time.0,
        comm = step(controller),
        plant_step = step(plant),
        controller_step = step(controller),
    )
}
