//! `SystemStructure.ssd` (SSP 1.0) of the coupled systems:
//!
//! - `BpvSystem.ssp`: plant + controller, the four connections of MODEL.md section 8,
//!   the controller's `beta_min`/`beta_max` bound to the plant's linkage limits (an
//!   inline parameter set), the plant's design-day DefaultExperiment;
//! - `BpvSystemWeather.ssp`: + BpvWeather, with the connections of sections 8 and 11
//!   (`I_dif_av` → `I_dif`, `dni` → `dni_in`, `dhi` → `dhi_in`), the weather FMU's
//!   `file` bound to the TMY3 file that ships in its `resources/`, the plant's site
//!   bound to that file's header with `site.day_of_year = 1` and `sky.source = 2`, and
//!   the weather FMU's year-long DefaultExperiment;
//! - `BpvSystemThermal.ssp`: + BpvThermal (`I_eff` → thermal, `t_amb`, `wind_speed` →
//!   thermal, `f_T` → plant `bio_scale`).
//!
//! SSP 1.0 has no attribute for step sizes, so the DefaultExperiment carries two
//! annotations: the natural step size of each component and OSP's fixed-step
//! algorithm, without which libcosim's SSP loader has no step size and crashes. The
//! root system carries a third with the same communication step, OpenModelica's
//! (`oms:FixedStepMaster`): OMSimulator reads neither of the others and, without it,
//! cannot create the system at all.

use std::path::PathBuf;

use cosim::coupling::{self, Connection};
use model_description::{ModelDescription, TypeElement};

use crate::{Fmu, escape};

/// The weather file that ships in BpvWeather's `resources/` (pvlib's copy of the NREL
/// TMY3 file of Greensboro, NC), to which the systems with weather bind `file`.
/// It is also the FMU's default of `file` (so the binding only repeats it, for
/// importers that apply no String binding).
pub const DEFAULT_WEATHER_FILE: &str = fmu_weather::DEFAULT_FILE;

/// Annotation type for the step-size hints.
pub const STEP_ANNOTATION: &str = "org.bpv-fmu.StepSizes";

/// Annotation type for the stepping order: per communication step the stages run in
/// order; at the start of a stage every connected input of the stage's elements is set
/// from the outputs as they are at that moment, then the stage's elements step in the
/// listed order (`cosim::coupling`).
pub const STEPPING_ANNOTATION: &str = "org.bpv-fmu.Stepping";

/// Namespace of the stepping annotation's `Stepping` element.
pub const STEPPING_NS: &str = "urn:bpv-fmu:stepping";

/// Annotation type libcosim reads (it ignores every other type).
pub const OSP_ANNOTATION: &str = "com.opensimulationplatform";

/// Namespace of the OSP annotations.
pub const OSP_NS: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// Annotation type OpenModelica's OMSimulator reads; it takes the system type (a
/// fixed-step master, "weakly coupled") and the step only from this annotation on the
/// root `ssd:System` and ignores the OSP one, without which it cannot add the system.
pub const OMS_ANNOTATION: &str = "org.openmodelica";

/// Namespace of the OMSimulator annotations (its schema's URL, as OMSimulator writes it).
pub const OMS_NS: &str =
    "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";

/// Name of the controller's parameter set: Ecos applies a set only when it is named
/// in `init`, libcosim applies a component's first set.
pub const PARAMETER_SET: &str = "linkage_limits";

/// Name of the plant's parameter set in the systems with weather.
pub const SITE_SET: &str = "weather_site";

/// Name of the weather FMU's parameter set.
pub const WEATHER_SET: &str = "weather_file";

/// The plant's calculated parameters `linkage.beta_min`/`linkage.beta_max` at its
/// default parameters, computed by the plant model itself, so that the binding
/// follows any change of the default linkage geometry.
pub fn linkage_limits() -> (f64, f64) {
    let plant = fmu_plant::Plant::new(fmu_plant::PlantParams::default());
    let out = plant.outputs();
    (out.beta_min, out.beta_max)
}

/// The folder whose files the packager puts into BpvWeather's `resources/`.
pub fn weather_resources() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fmu-weather/resources")
}

/// The site in the header of [`DEFAULT_WEATHER_FILE`], read by the weather model
/// itself, so that the plant's binding is what the weather FMU reports.
pub fn default_weather_site() -> Result<fmu_weather::Site, String> {
    let path = weather_resources().join(DEFAULT_WEATHER_FILE);
    let (weather, _) =
        fmu_weather::Weather::load(&path, fmu_weather::Format::Tmy3).map_err(|e| e.to_string())?;
    weather
        .site()
        .ok_or_else(|| format!("{}: no site in the header", path.display()))
}

/// A bound parameter value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A Real with its unit.
    Real(f64, Option<&'static str>),
    /// An Integer (also an Integer choice).
    Integer(i64),
    /// A String.
    String(String),
}

/// One inline parameter set of a component: (set name, description, parameters).
pub struct ParameterSet {
    /// The set's name.
    pub name: &'static str,
    /// What the values are.
    pub description: String,
    /// Parameter name → value.
    pub parameters: Vec<(&'static str, Value)>,
}

/// One element of a system.
pub struct Component<'a> {
    /// Element name (the connections use it).
    pub name: &'static str,
    /// The FMU.
    pub fmu: &'a Fmu,
    /// Its parameter binding, if any.
    pub parameters: Option<ParameterSet>,
}

/// A system: its elements, coupling and DefaultExperiment.
pub struct System<'a> {
    /// Name of the SSD and of its system.
    pub name: &'static str,
    /// The system's description.
    pub description: &'static str,
    /// The elements, in the order of the coupling table (the order masters
    /// instantiate them).
    pub components: Vec<Component<'a>>,
    /// The connections and stages.
    pub coupling: &'static coupling::System,
    /// DefaultExperiment (startTime, stopTime).
    pub experiment: (f64, f64),
    /// The communication step (OSP's base step).
    pub communication_step: f64,
}

/// The controller's parameter set: its tilt clamps equal to the plant's limits
/// (README: "copy beta_min/beta_max into the controller").
pub fn linkage_limits_set() -> ParameterSet {
    let (lo, hi) = linkage_limits();
    ParameterSet {
        name: PARAMETER_SET,
        description:
            "The plant's linkage.beta_min/linkage.beta_max at its default linkage geometry".into(),
        parameters: vec![
            ("beta_min", Value::Real(lo, Some("deg"))),
            ("beta_max", Value::Real(hi, Some("deg"))),
        ],
    }
}

/// The plant's parameter set in a system with weather: the weather file's site, the
/// year-round time origin (day_of_year = 1) and the DNI from the input (sky.source = 2).
pub fn weather_site_set(site: &fmu_weather::Site) -> ParameterSet {
    ParameterSet {
        name: SITE_SET,
        description: format!(
            "The site in the header of the weather file {DEFAULT_WEATHER_FILE}; t = 0 is 1 January 00:00 local standard time; DNI from dni_in"
        ),
        parameters: vec![
            ("site.latitude", Value::Real(site.latitude, Some("deg"))),
            ("site.longitude", Value::Real(site.longitude, Some("deg"))),
            ("site.utc_offset", Value::Real(site.utc_offset, Some("h"))),
            ("site.day_of_year", Value::Integer(1)),
            ("sky.source", Value::Integer(2)),
        ],
    }
}

/// The weather FMU's parameter set: the weather file in its resources.
pub fn weather_file_set() -> ParameterSet {
    ParameterSet {
        name: WEATHER_SET,
        description: "The weather file that ships in the FMU's resources folder".into(),
        parameters: vec![("file", Value::String(DEFAULT_WEATHER_FILE.into()))],
    }
}

/// A component's ParameterBindings. No attributes on `ssv:Parameters` (nor on
/// `osp:Algorithm` below, hence the namespace declared at the root): libcosim's parser
/// iterates their children and takes an attribute for one, then fails.
fn bindings(set: &ParameterSet, fmus: &[&Fmu]) -> String {
    let mut params = String::new();
    let mut used = Vec::new();
    for (name, value) in &set.parameters {
        let v = match value {
            Value::Real(x, Some(u)) => {
                used.push(*u);
                format!(r#"<ssv:Real value="{x}" unit="{}"/>"#, escape(u))
            }
            Value::Real(x, None) => format!(r#"<ssv:Real value="{x}"/>"#),
            Value::Integer(i) => format!(r#"<ssv:Integer value="{i}"/>"#),
            Value::String(s) => format!(r#"<ssv:String value="{}"/>"#, escape(s)),
        };
        params.push_str(&format!(
            "                  <ssv:Parameter name=\"{}\">{v}</ssv:Parameter>\n",
            escape(name)
        ));
    }
    let units = if used.is_empty() {
        String::new()
    } else {
        format!(
            "                <ssv:Units>\n{}                </ssv:Units>\n",
            units(fmus, Some(&used), "                  ")
        )
    };
    format!(
        r#"        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="{name}" description="{description}">
                <ssv:Parameters>
{params}                </ssv:Parameters>
{units}              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
"#,
        name = set.name,
        description = escape(&set.description),
    )
}

/// Connectors of one component: the inputs that are connected, and every output
/// (so that masters can record them). Unconnected inputs are left out on purpose:
/// some masters (fmpy.ssp) set every input connector each step, starting from 0,
/// which would override start values such as `bio_scale = 1`.
fn connectors(element: &str, md: &ModelDescription, coupling: &coupling::System) -> String {
    let connected = |name: &str| coupling.inputs_of(element).any(|c| c.input == name);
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

/// Units of the FMUs as `ssc:Unit` elements (SSP requires every unit used to be
/// declared): all of them, or only those named in `only`.
fn units(fmus: &[&Fmu], only: Option<&[&str]>, indent: &str) -> String {
    let mut seen = std::collections::BTreeMap::new();
    for f in fmus {
        for u in &f.description.unit_definitions.units {
            if only.is_none_or(|n| n.contains(&u.name.as_str())) {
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

/// The elements of `coupling` as components: each element's FMU and parameter set.
fn components<'a>(
    coupling: &coupling::System,
    mut element: impl FnMut(&str) -> (&'a Fmu, Option<ParameterSet>),
) -> Vec<Component<'a>> {
    coupling
        .elements
        .iter()
        .map(|&name| {
            let (fmu, parameters) = element(name);
            Component {
                name,
                fmu,
                parameters,
            }
        })
        .collect()
}

/// The SSD document of the pair (`BpvSystem.ssp`).
pub fn system_structure(plant: &Fmu, controller: &Fmu) -> String {
    let de = &plant.description.default_experiment;
    let coupling = &coupling::PAIR;
    ssd(&System {
        name: coupling.name,
        description: "BPV array (0.1 s plant) coupled with the dual-mode controller (1 s), Gauss-Seidel: controller before plant",
        components: components(coupling, |name| match name {
            "controller" => (controller, Some(linkage_limits_set())),
            _ => (plant, None),
        }),
        coupling,
        experiment: (de.start_time.0, de.stop_time.0),
        communication_step: controller.description.default_experiment.step_size.0,
    })
}

/// The system of weather, plant and controller (`BpvSystemWeather.ssp`), and with
/// `thermal` also the thermal FMU (`BpvSystemThermal.ssp`): the weather FMU's
/// year-long DefaultExperiment, the controller's sample period as communication step.
pub fn weather_system<'a>(
    weather: &'a Fmu,
    plant: &'a Fmu,
    controller: &'a Fmu,
    thermal: Option<&'a Fmu>,
    site: &fmu_weather::Site,
) -> System<'a> {
    let de = &weather.description.default_experiment;
    let (coupling, description) = match thermal {
        None => (
            &coupling::WEATHER,
            "BPV array with the dual-mode controller, fed by a TMY3/EPW weather file (t = 0: 1 January 00:00 local standard time)",
        ),
        Some(_) => (
            &coupling::THERMAL,
            "BPV array with the dual-mode controller and the culture's heat balance (thermal f_T -> plant bio_scale), fed by a TMY3/EPW weather file (t = 0: 1 January 00:00 local standard time)",
        ),
    };
    let components = components(coupling, |name| match (name, thermal) {
        ("weather", _) => (weather, Some(weather_file_set())),
        ("plant", _) => (plant, Some(weather_site_set(site))),
        ("thermal", Some(fmu)) => (fmu, None),
        _ => (controller, Some(linkage_limits_set())),
    });
    System {
        name: coupling.name,
        description,
        components,
        coupling,
        experiment: (de.start_time.0, de.stop_time.0),
        communication_step: controller.description.default_experiment.step_size.0,
    }
}

/// The `ssd:Connection` elements of a coupling.
fn connections(coupling: &coupling::System) -> String {
    coupling
        .connections()
        .map(|Connection { from, output, to, input }| {
            format!(
                "      <ssd:Connection startElement=\"{from}\" startConnector=\"{output}\" endElement=\"{to}\" endConnector=\"{input}\"/>\n"
            )
        })
        .collect()
}

/// The stepping annotation of a coupling (see [`STEPPING_ANNOTATION`]).
fn stepping(coupling: &coupling::System) -> String {
    let stages: String = coupling
        .stages()
        .iter()
        .map(|stage| {
            let elements: String = stage
                .iter()
                .map(|e| format!("<Element name=\"{e}\"/>"))
                .collect();
            format!("          <Stage>{elements}</Stage>\n")
        })
        .collect();
    format!(
        "      <ssc:Annotation type=\"{STEPPING_ANNOTATION}\">\n        <Stepping xmlns=\"{STEPPING_NS}\">\n{stages}        </Stepping>\n      </ssc:Annotation>\n"
    )
}

/// The SSD document of a system.
pub fn ssd(system: &System) -> String {
    let fmus: Vec<&Fmu> = system.components.iter().map(|c| c.fmu).collect();
    let elements: String = system
        .components
        .iter()
        .map(|c| {
            format!(
                "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{id}.fmu\">\n        <ssd:Connectors>\n{connectors}        </ssd:Connectors>\n{bindings}      </ssd:Component>\n",
                name = c.name,
                id = c.fmu.model_identifier(),
                connectors = connectors(c.name, &c.fmu.description, system.coupling),
                bindings = c
                    .parameters
                    .as_ref()
                    .map(|p| bindings(p, &fmus))
                    .unwrap_or_default(),
            )
        })
        .collect();
    let steps: String = system
        .components
        .iter()
        .map(|c| {
            format!(
                "          <Component name=\"{}\" stepSize=\"{}\"/>\n",
                c.name, c.fmu.description.default_experiment.step_size.0
            )
        })
        .collect();
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:osp="{OSP_NS}" xmlns:oms="{OMS_NS}" version="1.0" name="{name}">
  <ssd:System name="{name}" description="{description}">
    <ssd:Elements>
{elements}    </ssd:Elements>
    <ssd:Connections>
{connections}    </ssd:Connections>
    <ssd:Annotations>
      <ssc:Annotation type="{OMS_ANNOTATION}">
        <oms:Annotations>
          <oms:SimulationInformation>
            <oms:FixedStepMaster description="oms-ma" stepSize="{comm}"/>
          </oms:SimulationInformation>
        </oms:Annotations>
      </ssc:Annotation>
    </ssd:Annotations>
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
{steps}        </StepSizes>
      </ssc:Annotation>
{stepping}    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"#,
        name = system.name,
        description = escape(system.description),
        units = units(&fmus, None, "    "),
        connections = connections(system.coupling),
        stepping = stepping(system.coupling),
        start = system.experiment.0,
        stop = system.experiment.1,
        comm = system.communication_step,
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
            format!(r#"xmlns:oms="{OMS_NS}""#),
            r#"<oms:FixedStepMaster description="oms-ma" stepSize="1"/>"#.to_owned(),
        ] {
            assert!(ssd.contains(&needle), "{needle} missing in\n{ssd}");
        }
        // The binding belongs to the controller, after its connectors.
        let controller = ssd.find(r#"<ssd:Component name="controller""#).unwrap();
        let binding = ssd.find("<ssd:ParameterBindings>").unwrap();
        assert!(binding > controller);
        assert_eq!(ssd.matches("<ssd:ParameterBinding>").count(), 1);
        // OMSimulator reads its annotation on the root system only, not on the
        // DefaultExperiment where the OSP one is.
        let oms = ssd
            .find(r#"<ssc:Annotation type="org.openmodelica">"#)
            .unwrap();
        assert!(oms > ssd.find("</ssd:Connections>").unwrap());
        assert!(oms < ssd.find("</ssd:System>").unwrap());
    }

    #[test]
    fn weather_systems_bind_the_shipped_file_and_its_site() {
        let (w, p, c, t) = (
            Fmu::weather(),
            Fmu::plant(),
            Fmu::controller(),
            Fmu::thermal(),
        );
        let site = default_weather_site().expect("the shipped weather file reads");
        // pvlib's 723170TYA.CSV: Greensboro, NC.
        assert_eq!(
            (site.latitude, site.longitude, site.utc_offset),
            (36.1, -79.95, -5.0)
        );
        for thermal in [None, Some(&t)] {
            let system = weather_system(&w, &p, &c, thermal, &site);
            let ssd = ssd(&system);
            for needle in [
                format!(
                    r#"<ssv:Parameter name="file"><ssv:String value="{DEFAULT_WEATHER_FILE}"/>"#
                ),
                r#"<ssv:Parameter name="site.latitude"><ssv:Real value="36.1" unit="deg"/>"#.into(),
                r#"<ssv:Parameter name="site.utc_offset"><ssv:Real value="-5" unit="h"/>"#.into(),
                r#"<ssv:Parameter name="site.day_of_year"><ssv:Integer value="1"/>"#.into(),
                r#"<ssv:Parameter name="sky.source"><ssv:Integer value="2"/>"#.into(),
                r#"<ssd:DefaultExperiment startTime="0" stopTime="31536000">"#.into(),
                r#"<osp:FixedStepAlgorithm baseStepSize="1"/>"#.into(),
                r#"<oms:FixedStepMaster description="oms-ma" stepSize="1"/>"#.into(),
            ] {
                assert!(ssd.contains(&needle), "{needle} missing in\n{ssd}");
            }
            // One set per component that has one (libcosim applies a component's first).
            assert_eq!(ssd.matches("<ssd:ParameterBinding>").count(), 3);
            let n = 4 + 3 + thermal.map_or(0, |_| 4);
            assert_eq!(ssd.matches("<ssd:Connection ").count(), n);
            // The stages, each element once, the stepping annotation beside the step
            // sizes in the DefaultExperiment.
            let stage2 = if thermal.is_some() {
                r#"<Stage><Element name="thermal"/><Element name="plant"/><Element name="weather"/></Stage>"#
            } else {
                r#"<Stage><Element name="plant"/><Element name="weather"/></Stage>"#
            };
            let stepping = format!(
                "<Stepping xmlns=\"{STEPPING_NS}\">\n          <Stage><Element name=\"controller\"/></Stage>\n          {stage2}\n        </Stepping>"
            );
            let at = ssd
                .find(&stepping)
                .unwrap_or_else(|| panic!("{stepping} missing in\n{ssd}"));
            assert!(at > ssd.find("<ssd:DefaultExperiment").unwrap());
            assert!(at > ssd.find(STEP_ANNOTATION).unwrap());
            assert_eq!(
                system.name,
                if thermal.is_some() {
                    "BpvSystemThermal"
                } else {
                    "BpvSystemWeather"
                }
            );
            // sky.source = 2 is the plant's "input" choice.
            let source = p
                .description
                .model_variables
                .variables
                .iter()
                .find(|v| v.name == "sky.source")
                .map(|v| v.description.clone())
                .unwrap_or_default();
            assert!(source.contains("2 = input"), "{source}");
        }
    }
}
