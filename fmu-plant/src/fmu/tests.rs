//! The variable table against INTERFACE.md and the defaults, and a few runs through
//! the real C boundary (the export layer's in-process harness).

use std::collections::HashSet;

use fmu_export::harness::Harness;
use fmu_export::{Access, Causality, FmuModel, VarType};

use super::vr;
use crate::plant::{MountType, Plant, PlantParams};

/// Every name of INTERFACE.md's BpvPlant table.
const INTERFACE: &[&str] = &[
    "u_cmd",
    "dni_in",
    "tau_ext",
    "bio_scale",
    "site.latitude",
    "site.longitude",
    "site.utc_offset",
    "site.day_of_year",
    "sky.source",
    "sky.I_peak",
    "sky.I_sc",
    "array.D",
    "array.P",
    "array.area",
    "linkage.L",
    "linkage.stroke",
    "linkage.e",
    "linkage.beta_offset",
    "linkage.beta_hw",
    "linkage.beta_min",
    "linkage.beta_max",
    "mount.type",
    "mount.fixed_tilt",
    "mount.fixed_azimuth",
    "bio.I_sat",
    "bio.P_max",
    "mech.J",
    "mech.K_v",
    "mech.tau_s",
    "mech.tau_c",
    "mech.omega_s",
    "mech.b",
    "mech.eta_drive",
    "mech.P_standby",
    "mech.h",
    "mech.start_aligned",
    "mech.beta_start",
    "sensor.noise_sigma",
    "sensor.noise_seed",
    "sensor.noise_start",
    "sensor.noise_stop",
    "sensor.noise_period",
    "beta",
    "omega",
    "s_actuator",
    "at_limit",
    "sun_zenith",
    "sun_azimuth",
    "sun_altitude",
    "dni",
    "xi",
    "I_av",
    "I_eff",
    "f_bio",
    "P_bio",
    "P_drive",
    "P_standby",
    "P_net",
    "E_bio",
    "E_drive",
    "E_standby",
    "E_net",
    "t_over",
    "t_moving",
];

#[test]
fn table_matches_interface() {
    let vars = Plant::variables();
    let names: Vec<&str> = vars.iter().map(|v| v.name).collect();
    for n in INTERFACE {
        assert!(names.contains(n), "missing {n}");
    }
    assert_eq!(
        vars.len(),
        INTERFACE.len(),
        "variables beyond INTERFACE.md: update the list"
    );
    assert!(
        vars.windows(2).all(|w| w[0].vr < w[1].vr),
        "not sorted by value reference"
    );
    let unique: HashSet<&str> = names.iter().copied().collect();
    assert_eq!(unique.len(), names.len());
    assert!(vars.iter().all(|v| !v.description.is_empty()));
}

#[test]
fn units_are_declared_and_outputs_have_no_direct_dependencies() {
    let declared: HashSet<&str> = Plant::info().units.iter().map(|u| u.name).collect();
    for v in Plant::variables() {
        if let VarType::Real { unit, .. } = v.ty {
            let u = unit.unwrap_or_else(|| panic!("{} has no unit", v.name));
            assert!(declared.contains(u), "{}: unit {u} not declared", v.name);
        }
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
fn start_values_are_the_defaults() {
    // The export layer applies the table's start values on instantiate and reset;
    // they must leave a default plant unchanged.
    let reference = Plant::default();
    let mut applied = Plant::default();
    applied.params = PlantParams {
        site_latitude: -1.0,
        sky_source: 2,
        mech_start_aligned: false,
        sensor_noise_seed: 0,
        ..PlantParams::default()
    };
    applied.inputs.bio_scale = 0.0;
    for v in Plant::variables() {
        match (v.ty, v.access) {
            (
                VarType::Real { start: Some(x), .. },
                Access::Real {
                    set: Some(set),
                    get,
                },
            ) => {
                set(&mut applied, x);
                assert_eq!(get(&reference), x, "{}", v.name);
            }
            (
                VarType::Integer { start: Some(x), .. }
                | VarType::Enumeration { start: Some(x), .. },
                Access::Integer {
                    set: Some(set),
                    get,
                },
            ) => {
                set(&mut applied, x);
                assert_eq!(get(&reference), x, "{}", v.name);
            }
            (
                VarType::Boolean { start: Some(x) },
                Access::Boolean {
                    set: Some(set),
                    get,
                },
            ) => {
                set(&mut applied, x);
                assert_eq!(get(&reference), x, "{}", v.name);
            }
            _ => assert!(
                matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter
                ),
                "{} has no start value or setter",
                v.name
            ),
        }
    }
    assert_eq!(applied.params, reference.params);
    assert_eq!(applied.inputs, reference.inputs);
}

#[test]
fn model_description_renders() {
    let xml = fmu_export::model_description::<Plant>().to_xml();
    for n in [
        "BpvPlant",
        "site.latitude",
        "MountType",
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
    let mut direct = Plant::new(PlantParams {
        mount_type: MountType::Fixed as i32,
        ..PlantParams::default()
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
    assert_eq!(v, vec![o.E_net, o.beta, o.I_eff, o.beta_max]);
    assert_eq!(v[1], 23.5);
    assert!(v[0] > 0.0);
}

#[test]
fn invalid_parameters_are_all_reported() {
    let mut h = Harness::<Plant>::new("plant");
    assert_eq!(
        h.set_real(
            &[vr::ARRAY_P, vr::MECH_ETA_DRIVE, vr::LINKAGE_L],
            &[40.0, 0.0, 100.0]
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
    for name in ["array.P = 40", "mech.eta_drive = 0", "linkage.stroke = 280"] {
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
