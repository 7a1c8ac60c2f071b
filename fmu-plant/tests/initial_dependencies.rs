//! `InitialUnknowns` dependencies (FMI.md item 36): the plant declares which inputs
//! each initial unknown depends on (`FmuModel::initial_input_dependencies`), and a
//! change of any other input in Initialization Mode leaves it unchanged, bit for bit, in
//! every configuration that can make an input matter (sky source, mount, standby mode).
//! Each declared dependency shows up in at least one of them, so none is declared idly.

use std::collections::{BTreeMap, BTreeSet};

use fmu_export::FmuModel;
use fmu_export::harness::Harness;
use fmu_plant::Plant;
use fmu_plant::fmu::vr;

const OK: u32 = 0;

/// Inputs and a changed value for each, within their ranges.
const INPUTS: [(u32, f64); 5] = [
    (vr::U_CMD, 0.75),
    (vr::DNI_IN, 812.5),
    (vr::TAU_EXT, 40.0),
    (vr::BIO_SCALE, 0.6),
    (vr::DHI_IN, 95.0),
];

/// (sky.source, mount.type, mech.standby_mode): clear sky and the input; tracker and
/// fixed mount; each standby mode on the tracker (mode 3 with mech.sleep_delay = 0,
/// so that only a command keeps the tracker awake at the start).
const CONFIGS: [(i32, i32, i32); 7] = [
    (1, 1, 1),
    (2, 1, 1),
    (1, 1, 2),
    (2, 1, 2),
    (2, 1, 3),
    (1, 1, 3),
    (2, 2, 1),
];

/// The Real initial unknowns: every Real output and calculated parameter.
fn unknowns() -> Vec<u32> {
    fmu_export::harness::real_output_vrs::<Plant>()
}

/// The initial unknowns at noon of the default day in `config`, with `input` changed.
fn initial(config: (i32, i32, i32), input: Option<(u32, f64)>, vrs: &[u32]) -> Vec<f64> {
    let mut h = Harness::<Plant>::new("deps");
    assert_eq!(h.setup(43200.0, None), OK, "{:?}", h.log());
    assert_eq!(h.enter_init(), OK);
    let (source, mount, standby) = config;
    assert_eq!(
        h.set_integer(
            &[vr::SKY_SOURCE, vr::MOUNT_TYPE, vr::MECH_STANDBY_MODE],
            &[source, mount, standby]
        ),
        OK,
        "{:?}",
        h.log()
    );
    // A bright external sky, so that dni_in is not the clamp's 0 either way.
    assert_eq!(h.set_real(&[vr::DNI_IN, vr::DHI_IN], &[600.0, 50.0]), OK);
    if standby == 3 {
        assert_eq!(h.set_real(&[vr::MECH_SLEEP_DELAY], &[0.0]), OK);
    }
    if let Some((v, x)) = input {
        assert_eq!(h.set_real(&[v], &[x]), OK);
    }
    let (st, values) = h.get_real(vrs);
    assert_eq!(st, OK, "{:?}", h.log());
    values
}

#[test]
fn unlisted_inputs_leave_the_initial_unknowns_unchanged() {
    let vrs = unknowns();
    assert!(vrs.len() > 20);
    let mut seen: BTreeMap<u32, BTreeSet<u32>> = BTreeMap::new();
    for config in CONFIGS {
        let base = initial(config, None, &vrs);
        for (input, x) in INPUTS {
            let changed = initial(config, Some((input, x)), &vrs);
            for ((&u, a), b) in vrs.iter().zip(&base).zip(&changed) {
                let declared = Plant::initial_input_dependencies(u).expect("declared");
                if a.to_bits() != b.to_bits() {
                    assert!(
                        declared.contains(&input),
                        "initial unknown vr {u} changed with input vr {input} in {config:?} \
                         ({a} -> {b}) but does not list it"
                    );
                    seen.entry(u).or_default().insert(input);
                }
            }
        }
    }
    // The declarations are not vacuous: each is a real dependency in some configuration.
    for (u, input) in [
        (vr::I_AV, vr::DNI_IN),
        (vr::I_AV, vr::DHI_IN),
        (vr::I_DIF_AV, vr::DHI_IN),
        (vr::DNI, vr::DNI_IN),
        (vr::P_BIO, vr::BIO_SCALE),
        (vr::P_STANDBY, vr::U_CMD),
        (vr::P_NET, vr::U_CMD),
        (vr::P_NET, vr::BIO_SCALE),
    ] {
        assert!(
            seen.get(&u).is_some_and(|s| s.contains(&input)),
            "vr {u} never changed with input vr {input}: {seen:?}"
        );
    }
}

#[test]
fn the_coupling_signals_start_independent_of_u_cmd() {
    // What breaks the initialisation loop plant <-> controller: the plant's initial
    // I_av, beta, sun_zenith and I_dif_av do not depend on the controller's u_cmd.
    for u in [vr::I_AV, vr::BETA, vr::SUN_ZENITH, vr::I_DIF_AV, vr::I_EFF] {
        let deps = Plant::initial_input_dependencies(u).unwrap();
        assert!(!deps.contains(&vr::U_CMD), "vr {u}: {deps:?}");
    }
    let md = fmu_export::model_description::<Plant>();
    let xml = md.to_xml();
    let index = |vr: u32| {
        1 + md
            .model_variables
            .variables
            .iter()
            .position(|v| v.value_reference == vr)
            .unwrap()
    };
    let i_av = md
        .model_structure
        .initial_unknowns
        .unknowns
        .iter()
        .find(|u| u.index == index(vr::I_AV))
        .unwrap();
    let deps: Vec<usize> = i_av
        .dependencies
        .as_deref()
        .expect("I_av lists its dependencies")
        .split_whitespace()
        .map(|s| s.parse().unwrap())
        .collect();
    assert!(deps.contains(&index(vr::DNI_IN)) && deps.contains(&index(vr::DHI_IN)));
    assert!(!deps.contains(&index(vr::U_CMD)) && !deps.contains(&index(vr::BIO_SCALE)));
    // Every parameter is a known it may depend on (listed in full, conservatively).
    assert!(deps.contains(&index(vr::SKY_SOURCE)));
    let mut sorted = deps.clone();
    sorted.sort();
    assert_eq!(deps, sorted, "FMI: indices ordered by size");
    assert!(xml.contains(&format!(
        r#"<Unknown index="{}" dependencies=""#,
        index(vr::I_AV)
    )));
}
