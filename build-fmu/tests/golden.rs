//! The generated `modelDescription.xml` of each FMU equals the golden file kept in
//! the repository, so an interface change shows up in review as a diff. After an
//! intended change: `UPDATE_GOLDEN=1 cargo test -p build-fmu --test golden`.

use build_fmu::Fmu;
use std::path::Path;

fn check(fmu: &Fmu, golden: &str) {
    compare(&fmu.description.to_xml(), golden);
}

fn compare(xml: &str, golden: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(golden);
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, xml).expect("write golden file");
    }
    let expected = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (set UPDATE_GOLDEN=1 to create it)", path.display()));
    if xml != expected {
        let line = xml
            .lines()
            .zip(expected.lines())
            .position(|(a, b)| a != b)
            .map_or(xml.lines().count().min(expected.lines().count()), |i| i);
        panic!(
            "{golden} differs from the generated description at line {}:\n  generated: {:?}\n  golden:    {:?}\n\
             If the change is intended, run UPDATE_GOLDEN=1 cargo test -p build-fmu --test golden",
            line + 1,
            xml.lines().nth(line),
            expected.lines().nth(line)
        );
    }
}

#[test]
fn plant_description_matches_golden_file() {
    check(&Fmu::plant(), "fmu-plant/modelDescription.xml");
}

#[test]
fn controller_description_matches_golden_file() {
    check(&Fmu::controller(), "fmu-controller/modelDescription.xml");
}

#[test]
fn thermal_description_matches_golden_file() {
    check(&Fmu::thermal(), "fmu-thermal/modelDescription.xml");
}

#[test]
fn weather_description_matches_golden_file() {
    check(&Fmu::weather(), "fmu-weather/modelDescription.xml");
}

#[test]
fn fmi3_descriptions_match_golden_files() {
    for (fmu, dir) in [
        (Fmu::plant(), "fmu-plant"),
        (Fmu::controller(), "fmu-controller"),
        (Fmu::thermal(), "fmu-thermal"),
        (Fmu::weather(), "fmu-weather"),
    ] {
        compare(
            &fmu.description3.to_xml(),
            &format!("{dir}/fmi3/modelDescription.xml"),
        );
    }
}

#[test]
fn descriptions_are_lint_clean_and_deterministic() {
    for (a, b) in [
        (Fmu::plant(), Fmu::plant()),
        (Fmu::controller(), Fmu::controller()),
        (Fmu::thermal(), Fmu::thermal()),
        (Fmu::weather(), Fmu::weather()),
    ] {
        assert_eq!(
            model_description::lint(&a.description),
            Vec::<String>::new()
        );
        assert_eq!(a.description.guid, b.description.guid);
        assert_eq!(a.description.to_xml(), b.description.to_xml());
    }
    let guids = [
        Fmu::plant(),
        Fmu::controller(),
        Fmu::thermal(),
        Fmu::weather(),
    ]
    .map(|f| f.description.guid);
    for (i, a) in guids.iter().enumerate() {
        assert!(!guids[i + 1..].contains(a), "{guids:?}");
    }
}

#[test]
fn ssd_names_existing_connectors_with_the_right_causality() {
    let fmus = [
        ("plant", Fmu::plant()),
        ("controller", Fmu::controller()),
        ("weather", Fmu::weather()),
        ("thermal", Fmu::thermal()),
    ];
    let causality = |element: &str, name: &str| {
        let fmu = &fmus.iter().find(|(e, _)| *e == element).expect(element).1;
        fmu.description
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.causality)
    };
    for c in cosim::coupling::SYSTEMS
        .iter()
        .flat_map(|s| s.connections())
    {
        assert_eq!(causality(c.from, c.output), Some("output"), "{c:?}");
        assert_eq!(causality(c.to, c.input), Some("input"), "{c:?}");
    }
}
