//! `SystemStructure.ssd` (SSP 1.0) of the coupled pair: both FMUs as components,
//! the four connections of MODEL.md section 8, the controller's `beta_min`/`beta_max`
//! bound to the plant's linkage limits (an inline parameter set), and the
//! DefaultExperiment with two annotations, since SSP 1.0 has no attribute for step
//! sizes: the natural step sizes (0.1 s plant, 1 s controller) and OSP's fixed-step
//! algorithm, without which libcosim's SSP loader has no step size and crashes.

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

/// Annotation type libcosim reads (it ignores every other type).
pub const OSP_ANNOTATION: &str = "com.opensimulationplatform";

/// Namespace of the OSP annotations.
pub const OSP_NS: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// Name of the controller's parameter set: Ecos applies a set only when it is named
/// in `init`, libcosim applies a component's first set.
pub const PARAMETER_SET: &str = "linkage_limits";

/// The plant's calculated parameters `linkage.beta_min`/`linkage.beta_max` at its
/// default parameters, computed by the plant model itself, so that the binding
/// follows any change of the default linkage geometry.
pub fn linkage_limits() -> (f64, f64) {
    let plant = fmu_plant::Plant::new(fmu_plant::PlantParams::default());
    let out = plant.outputs();
    (out.beta_min, out.beta_max)
}

/// The controller's ParameterBindings: its tilt clamps equal to the plant's limits
/// (README: "copy beta_min/beta_max into the controller"). No attributes on
/// `ssv:Parameters` (nor on `osp:Algorithm` below, hence the namespace declared at
/// the root): libcosim's parser iterates their children and takes an attribute for
/// one, then fails.
fn controller_bindings(fmus: [&Fmu; 2]) -> String {
    let (lo, hi) = linkage_limits();
    format!(
        r#"        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="{PARAMETER_SET}" description="The plant's linkage.beta_min/linkage.beta_max at its default linkage geometry">
                <ssv:Parameters>
                  <ssv:Parameter name="beta_min"><ssv:Real value="{lo}" unit="deg"/></ssv:Parameter>
                  <ssv:Parameter name="beta_max"><ssv:Real value="{hi}" unit="deg"/></ssv:Parameter>
                </ssv:Parameters>
                <ssv:Units>
{units}                </ssv:Units>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
"#,
        units = units(fmus, Some("deg"), "                  "),
    )
}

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
            TypeElement::String(_) => "<ssc:String/>".into(),
        };
        s.push_str(&format!(
            "          <ssd:Connector name=\"{}\" kind=\"{}\">{ty}</ssd:Connector>\n",
            escape(&v.name),
            v.causality
        ));
    }
    s
}

/// Units of both FMUs as `ssc:Unit` elements (SSP requires every unit used to be
/// declared): all of them, or only the one named `only`.
fn units(fmus: [&Fmu; 2], only: Option<&str>, indent: &str) -> String {
    let mut seen = std::collections::BTreeMap::new();
    for f in fmus {
        for u in &f.description.unit_definitions.units {
            if only.is_none_or(|n| n == u.name) {
                seen.entry(u.name.clone())
                    .or_insert_with(|| u.base_unit.clone());
            }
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
            "{indent}<ssc:Unit name=\"{}\"><ssc:BaseUnit{attrs}/></ssc:Unit>\n",
            escape(&name)
        ));
    }
    s
}

/// The SSD document.
pub fn system_structure(plant: &Fmu, controller: &Fmu) -> String {
    let component = |name: &str, fmu: &Fmu, bindings: String| {
        format!(
            "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{id}.fmu\">\n        <ssd:Connectors>\n{connectors}        </ssd:Connectors>\n{bindings}      </ssd:Component>\n",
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
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:osp="{OSP_NS}" version="1.0" name="BpvSystem">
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
      <ssc:Annotation type="{OSP_ANNOTATION}">
        <osp:Algorithm>
          <osp:FixedStepAlgorithm baseStepSize="{comm}"/>
        </osp:Algorithm>
      </ssc:Annotation>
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
        plant = component("plant", plant, String::new()),
        controller = component(
            "controller",
            controller,
            controller_bindings([plant, controller])
        ),
        units = units([plant, controller], None, "    "),
        start = de.start_time.0,
        stop = de.stop_time.0,
        comm = step(controller),
        plant_step = step(plant),
        controller_step = step(controller),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_are_the_plants_at_default_geometry() {
        let (lo, hi) = linkage_limits();
        // MODEL.md: ±55.636° for L = 250 mm, stroke = 200 mm, e = 0.
        assert!(
            (lo + 55.636).abs() < 1e-3 && (hi - 55.636).abs() < 1e-3,
            "{lo} {hi}"
        );
    }

    #[test]
    fn ssd_carries_the_binding_and_the_osp_step() {
        let ssd = system_structure(&Fmu::plant(), &Fmu::controller());
        let (lo, hi) = linkage_limits();
        for needle in [
            format!(r#"<ssv:Parameter name="beta_min"><ssv:Real value="{lo}" unit="deg"/>"#),
            format!(r#"<ssv:Parameter name="beta_max"><ssv:Real value="{hi}" unit="deg"/>"#),
            r#"<osp:FixedStepAlgorithm baseStepSize="1"/>"#.to_owned(),
            format!(r#"xmlns:osp="{OSP_NS}""#),
        ] {
            assert!(ssd.contains(&needle), "{needle} missing in\n{ssd}");
        }
        // The binding belongs to the controller, after its connectors.
        let controller = ssd.find(r#"<ssd:Component name="controller""#).unwrap();
        let binding = ssd.find("<ssd:ParameterBindings>").unwrap();
        assert!(binding > controller);
        assert_eq!(ssd.matches("<ssd:ParameterBinding>").count(), 1);
    }
}
