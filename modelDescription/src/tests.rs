use super::*;

fn var(name: &str, vr: u32, causality: &'static str, variability: &'static str) -> ScalarVariable {
    ScalarVariable {
        name: name.into(),
        value_reference: vr,
        description: String::new(),
        causality,
        variability,
        initial: None,
        ty: TypeElement::Real(RealAttrs {
            unit: Some("deg".into()),
            ..Default::default()
        }),
    }
}

fn real_start(mut v: ScalarVariable, start: f64) -> ScalarVariable {
    if let TypeElement::Real(r) = &mut v.ty {
        r.start = Some(Num(start));
    }
    v
}

/// A small but complete description: one input, one parameter, one output.
fn sample() -> ModelDescription {
    let mut p = real_start(var("site.latitude", 100, "parameter", "fixed"), 23.5);
    p.initial = Some("exact");
    ModelDescription {
        fmi_version: "2.0",
        model_name: "M".into(),
        guid: String::new(),
        description: "d".into(),
        author: "a".into(),
        version: "1".into(),
        generation_tool: "t".into(),
        variable_naming_convention: "structured",
        number_of_event_indicators: 0,
        co_simulation: CoSimulation {
            model_identifier: "M".into(),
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
        },
        unit_definitions: UnitDefinitions {
            units: vec![Unit {
                name: "deg".into(),
                base_unit: BaseUnit {
                    rad: Some(1),
                    factor: Some(Num(std::f64::consts::PI / 180.0)),
                    ..Default::default()
                },
                display_units: vec![],
            }],
        },
        type_definitions: TypeDefinitions::default(),
        log_categories: LogCategories {
            categories: LOG_CATEGORIES
                .iter()
                .map(|(n, d)| Category {
                    name: (*n).into(),
                    description: (*d).into(),
                })
                .collect(),
        },
        default_experiment: DefaultExperiment {
            start_time: Num(28800.0),
            stop_time: Num(64800.0),
            step_size: Num(0.1),
        },
        model_variables: ModelVariables {
            variables: vec![
                real_start(var("u", 1, "input", "continuous"), 0.0),
                p,
                var("y", 300, "output", "continuous"),
            ],
        },
        model_structure: ModelStructure {
            outputs: Unknowns {
                unknowns: vec![Unknown {
                    index: 3,
                    dependencies: Some(String::new()),
                }],
            },
            initial_unknowns: Unknowns {
                unknowns: vec![Unknown {
                    index: 3,
                    dependencies: None,
                }],
            },
        },
    }
    .with_guid()
}

#[test]
fn renders_attributes_children_and_numbers() {
    let xml = sample().to_xml();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription "));
    for needle in [
        r#"fmiVersion="2.0""#,
        r#"variableNamingConvention="structured""#,
        r#"canHandleVariableCommunicationStepSize="true""#,
        r#"canBeInstantiatedOnlyOncePerProcess="false""#,
        r#"<BaseUnit rad="1" factor="0.017453292519943295"/>"#,
        r#"<DefaultExperiment startTime="28800" stopTime="64800" stepSize="0.1"/>"#,
        r#"<ScalarVariable name="site.latitude" valueReference="100" causality="parameter" variability="fixed" initial="exact">"#,
        r#"<Real unit="deg" start="23.5"/>"#,
        r#"<Unknown index="3" dependencies=""/>"#,
        r#"<Category name="logStatusError""#,
    ] {
        assert!(xml.contains(needle), "missing {needle} in\n{xml}");
    }
    // Empty TypeDefinitions are left out rather than written as an empty element,
    // which the XSD forbids (it requires at least one SimpleType).
    assert!(!xml.contains("TypeDefinitions"));
}

#[test]
fn renders_a_string_start_escaped() {
    let mut md = sample();
    md.model_variables.variables[1].ty = TypeElement::String(StringAttrs {
        start: Some("a<b>&\"c\".csv".into()),
    });
    let xml = md.to_xml();
    assert!(
        xml.contains(r#"<String start="a&lt;b&gt;&amp;&quot;c&quot;.csv"/>"#),
        "{xml}"
    );
    assert_eq!(lint(&md), Vec::<String>::new());
}

#[test]
fn sample_is_lint_clean() {
    assert_eq!(lint(&sample()), Vec::<String>::new());
}

#[test]
fn guid_is_deterministic_and_follows_content() {
    let a = sample();
    let b = sample();
    assert_eq!(a.guid, b.guid);
    assert_eq!(a.guid.len(), 38, "{{8-4-4-4-12}} form: {}", a.guid);
    let mut c = sample();
    c.model_variables.variables[2].name = "z".into();
    assert_ne!(c.with_guid().guid, a.guid);
}

#[test]
fn fnv_matches_published_vector() {
    // FNV-1a 128 of the empty string is the offset basis; of "a" a published vector.
    assert_eq!(fnv1a_128(b""), 0x6c62272e07bb014262b821756295c58d);
    assert_eq!(fnv1a_128(b"a"), 0xd228cb696f1a8caf78912b704e4a8964);
}

/// Each case breaks one rule; the lint must name it.
#[test]
fn lint_catches_each_rule() {
    type Breaker = fn(&mut ModelDescription);
    let cases: &[(&str, Breaker)] = &[
        ("duplicate variable name", |md| {
            md.model_variables.variables[2].name = "u".into()
        }),
        ("duplicate value reference", |md| {
            md.model_variables.variables[2].value_reference = 1
        }),
        ("not a legal structured name", |md| {
            md.model_variables.variables[2].name = "1y".into()
        }),
        ("is not allowed", |md| {
            md.model_variables.variables[0].variability = "fixed"
        }),
        ("a start value is required", |md| {
            md.model_variables.variables[0].ty = TypeElement::Real(RealAttrs::default())
        }),
        ("a start value is not allowed", |md| {
            let y = md.model_variables.variables[2].clone();
            md.model_variables.variables[2] = real_start(y, 1.0)
        }),
        ("initial \"calculated\" is not allowed", |md| {
            md.model_variables.variables[1].initial = Some("calculated")
        }),
        ("only Real variables can be continuous", |md| {
            md.model_variables.variables[0].ty = TypeElement::Integer(IntegerAttrs {
                start: Some(0),
                ..Default::default()
            })
        }),
        ("is not declared", |md| {
            md.model_variables.variables[2].ty = TypeElement::Real(RealAttrs {
                unit: Some("furlong".into()),
                ..Default::default()
            })
        }),
        ("start 23.5 is above max 10", |md| {
            if let TypeElement::Real(r) = &mut md.model_variables.variables[1].ty {
                r.max = Some(Num(10.0));
            }
        }),
        ("enumeration type", |md| {
            md.model_variables.variables[1].ty = TypeElement::Enumeration(EnumerationAttrs {
                declared_type: "Nope".into(),
                start: Some(1),
            })
        }),
        ("the start value contains a NUL character", |md| {
            md.model_variables.variables[1].ty = TypeElement::String(StringAttrs {
                start: Some("a\0b".into()),
            })
        }),
        ("Outputs must list", |md| {
            md.model_structure.outputs.unknowns.clear()
        }),
        ("InitialUnknowns must list", |md| {
            md.model_structure.initial_unknowns.unknowns.clear()
        }),
        ("which is not an input", |md| {
            md.model_structure.outputs.unknowns[0].dependencies = Some("2".into())
        }),
    ];
    for (expected, breaker) in cases {
        let mut md = sample();
        breaker(&mut md);
        let problems = lint(&md);
        assert!(
            problems.iter().any(|p| p.contains(expected)),
            "expected a problem containing {expected:?}, got {problems:?}"
        );
    }
}

#[test]
fn structured_names() {
    for ok in ["u_cmd", "site.latitude", "_x.y2", "sensor.noise_sigma"] {
        assert!(lint::structured_name_for_tests(ok), "{ok}");
    }
    for bad in ["", "a..b", ".a", "a.", "2a", "a-b", "a b"] {
        assert!(!lint::structured_name_for_tests(bad), "{bad}");
    }
}
