//! The variable table against INTERFACE.md and the defaults, and a few runs through
//! the real C boundary (the export layer's in-process harness).

use std::collections::HashSet;

use fmu_export::harness::Harness;
use fmu_export::{Causality, FmuModel};

use super::vr;
use crate::plant::{MountType, Plant, PlantParams};

/// The names of INTERFACE.md's BpvPlant table, read from the shared specification
/// beside the repository; `None` where that file is not there.
fn interface_names() -> Option<Vec<String>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/spec/INTERFACE.md"
    );
    let text = std::fs::read_to_string(path).ok()?;
    let section = text.split("\n## ").find(|s| s.starts_with("BpvPlant"))?;
    let mut names = Vec::new();
    for row in section.lines().filter(|l| l.starts_with("| `")) {
        let first = row.split('|').nth(1).unwrap_or_default();
        names.extend(first.split('`').skip(1).step_by(2).map(str::to_owned));
    }
    Some(names)
}

/// Variables INTERFACE.md names that this version does not declare yet.
const NOT_YET: &[&str] = &[];

#[test]
fn table_has_every_name_of_the_interface() {
    let Some(spec) = interface_names() else {
        eprintln!("skipped: ../shared/spec/INTERFACE.md is not beside the repository");
        return;
    };
    assert!(spec.len() > 60, "INTERFACE.md parsed badly: {spec:?}");
    let declared: HashSet<&str> = Plant::variables().iter().map(|v| v.name).collect();
    let missing: Vec<&str> = spec
        .iter()
        .map(String::as_str)
        .filter(|n| !declared.contains(n))
        .collect();
    assert_eq!(missing, NOT_YET, "declared vs INTERFACE.md");
}

#[test]
fn table_passes_the_generic_checks() {
    assert_eq!(fmu_export::check_table::<Plant>(), Vec::<String>::new());
    // Outputs are cached at the end of each step: no direct dependency on any input.
    for v in Plant::variables() {
        if v.causality == Causality::Output {
            assert_eq!(v.dependencies, Some(&[][..]), "{}", v.name);
        }
    }
    let info = Plant::info();
    assert_eq!(
        (info.model_name, info.model_identifier),
        ("BpvPlant", "BpvPlant")
    );
    assert_eq!(info.default_experiment, (28800.0, 64800.0, 0.1));
}

#[test]
fn model_description_renders() {
    let xml = fmu_export::model_description::<Plant>().to_xml();
    for n in [
        "BpvPlant",
        "site.latitude",
        "mount.type",
        "2 = fixed: fixed plane",
        "kJ",
        "linkage.beta_max",
    ] {
        assert!(xml.contains(n), "{n} missing from the XML");
    }
}

#[test]
fn baseline_a_through_the_c_boundary_matches_the_plant() {
    let mut h = Harness::<Plant>::new("plant");
    assert_eq!(
        h.set_integer(&[vr::MOUNT_TYPE], &[MountType::Fixed as i32]),
        0
    );
    h.init(28_800.0, Some(64_800.0));
    let mut direct = Plant::new({
        let mut p = PlantParams::default();
        p.mount.kind = MountType::Fixed as i32;
        p
    });
    direct.initialize(28_800.0);
    for i in 0..600 {
        let t = 28_800.0 + f64::from(i);
        assert_eq!(h.do_step(t, 1.0), 0);
        direct.do_step(t, 1.0);
    }
    let (s, v) = h.get_real(&[vr::E_NET, vr::BETA, vr::I_EFF, vr::LINKAGE_BETA_MAX]);
    assert_eq!(s, 0);
    let o = direct.outputs();
    assert_eq!(v, vec![o.e_net, o.beta, o.i_eff, o.beta_max]);
    assert_eq!(v[1], 23.5);
    assert!(v[0] > 0.0);
}

#[test]
fn invalid_parameters_are_all_reported() {
    let mut h = Harness::<Plant>::new("plant");
    // A value its own declaration refuses is refused at once, naming it.
    assert_ne!(h.set_real(&[vr::MECH_ETA_DRIVE], &[0.0]), 0);
    assert!(
        h.log()
            .iter()
            .any(|r| r.message.contains("mech.eta_drive = 0"))
    );
    h.reset();
    // Values that are fine one by one but not together: every problem at exit.
    assert_eq!(
        h.set_real(
            &[vr::ARRAY_P, vr::LINKAGE_L, vr::SENSOR_NOISE_STOP],
            &[40.0, 100.0, 0.0]
        ),
        0
    );
    assert_eq!(h.setup(28_800.0, None), 0);
    assert_eq!(h.enter_init(), 0);
    // In initialisation mode the outputs are finite even for this invalid set.
    let (s, v) = h.get_real(&[vr::BETA, vr::XI, vr::I_EFF, vr::S_ACTUATOR]);
    assert_eq!(s, 0);
    assert!(v.iter().all(|x| x.is_finite()), "{v:?}");
    assert_ne!(h.exit_init(), 0);
    let log: Vec<String> = h.log().into_iter().map(|r| r.message).collect();
    for name in [
        "array.P = 40",
        "linkage.stroke = 280",
        "sensor.noise_stop = 0",
    ] {
        assert!(
            log.iter().any(|m| m.contains(name)),
            "{name} not reported: {log:#?}"
        );
    }
}

#[test]
fn tracker_through_the_c_boundary() {
    let mut h = Harness::<Plant>::new("plant");
    h.init(28_800.0, None);
    let (_, b) = h.get_boolean(&[vr::AT_LIMIT]);
    assert_eq!(b, vec![false]);
    // Drive the tilt to the upper stop.
    assert_eq!(h.set_real(&[vr::U_CMD], &[1.4]), 0);
    let mut t = 28_800.0;
    for _ in 0..120 {
        assert_eq!(h.do_step(t, 1.0), 0);
        t += 1.0;
    }
    let (_, b) = h.get_boolean(&[vr::AT_LIMIT]);
    let (_, v) = h.get_real(&[vr::BETA, vr::LINKAGE_BETA_MAX, vr::E_STANDBY, vr::P_STANDBY]);
    assert_eq!(b, vec![true]);
    assert_eq!(v[0], v[1]);
    assert!((v[2] - 3.5 * 120.0).abs() < 1e-9 && v[3] == 3.5);
    // Out-of-range input is refused by the export layer.
    assert_ne!(h.set_real(&[vr::U_CMD], &[5000.0]), 0);
}

/// What integrators tripped on: values that passed validation and then overflowed, hung
/// or named the wrong cause. Each is now refused at fmi2SetReal naming the variable.
#[test]
fn values_that_overflowed_or_hung_are_refused_naming_the_variable() {
    for (vr, name, x) in [
        (vr::SENSOR_NOISE_SIGMA, "sensor.noise_sigma", 1e308),
        (vr::BIO_I_SAT, "bio.I_sat", 1e-310),
        (vr::DNI_IN, "dni_in", 1e308),
        (vr::SENSOR_NOISE_PERIOD, "sensor.noise_period", 1e-300),
        (vr::MECH_H, "mech.h", 1e-6),
        // 2 linkage.L overflowed and was reported as an empty tilt range.
        (vr::LINKAGE_L, "linkage.L", 1e308),
        (vr::LINKAGE_STROKE, "linkage.stroke", 1e308),
    ] {
        let mut h = Harness::<Plant>::new("plant");
        assert_ne!(h.set_real(&[vr], &[x]), 0, "{name} = {x} accepted");
        let log: Vec<String> = h.log().into_iter().map(|r| r.message).collect();
        assert!(
            log.iter().any(|m| m.contains(&format!("{name} = {x}"))),
            "{name}: {log:?}"
        );
    }
}

#[test]
fn the_work_of_one_step_is_bounded() {
    // A step of 1e308 s (or one needing more than the layer's limit of substeps) is
    // refused at once, naming the limit, instead of running for good.
    let mut h = Harness::<Plant>::new("plant");
    h.init(28_800.0, None);
    assert_ne!(h.do_step(28_800.0, 1e308), 0);
    let log: Vec<String> = h.log().into_iter().map(|r| r.message).collect();
    assert!(
        log.iter().any(|m| m.contains("RK4 substeps of mech.h")),
        "{log:?}"
    );
    // A long but affordable step still runs.
    let mut h = Harness::<Plant>::new("plant");
    h.init(28_800.0, None);
    assert_eq!(h.do_step(28_800.0, 3_600.0), 0);
}
