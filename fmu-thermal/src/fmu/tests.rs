//! The variable table against INTERFACE.md and the defaults, and runs through the real
//! C boundary (the export layer's in-process harness).

use std::collections::BTreeSet;

use fmu_export::harness::Harness;
use fmu_export::{Causality, FmuModel};

use super::vr;
use crate::thermal::{Thermal, ThermalParams};

/// The names of INTERFACE.md's BpvThermal table, read from the shared specification
/// beside the repository; `None` where that file is not there.
fn interface_names() -> Option<Vec<String>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/spec/INTERFACE.md"
    );
    let text = std::fs::read_to_string(path).ok()?;
    let section = text.split("\n## ").find(|s| s.starts_with("BpvThermal"))?;
    let mut names = Vec::new();
    for row in section.lines().filter(|l| l.starts_with("| `")) {
        let first = row.split('|').nth(1).unwrap_or_default();
        names.extend(first.split('`').skip(1).step_by(2).map(str::to_owned));
    }
    Some(names)
}

#[test]
fn table_declares_exactly_the_names_of_the_interface() {
    let Some(spec) = interface_names() else {
        eprintln!("skipped: ../shared/spec/INTERFACE.md is not beside the repository");
        return;
    };
    assert_eq!(spec.len(), 32, "INTERFACE.md parsed badly: {spec:?}");
    let spec: BTreeSet<&str> = spec.iter().map(String::as_str).collect();
    let declared: BTreeSet<&str> = Thermal::variables().iter().map(|v| v.name).collect();
    assert_eq!(declared, spec);
}

#[test]
fn table_passes_the_generic_checks() {
    assert_eq!(fmu_export::check_table::<Thermal>(), Vec::<String>::new());
    let info = Thermal::info();
    assert_eq!(
        (info.model_name, info.model_identifier),
        ("BpvThermal", "BpvThermal")
    );
    assert_eq!(info.default_experiment, (28800.0, 64800.0, 1.0));
    // Value references by group: inputs 1–9, parameters 100–199, outputs 300–399.
    for v in Thermal::variables() {
        let range = match v.causality {
            Causality::Input => 1..=9,
            Causality::Parameter => 100..=199,
            Causality::Output => 300..=399,
            other => panic!("{}: unexpected causality {other:?}", v.name),
        };
        assert!(range.contains(&v.vr), "{} has vr {}", v.name, v.vr);
    }
}

#[test]
fn direct_feedthrough_is_declared_where_the_outputs_read_the_inputs() {
    let deps = |name: &str| {
        Thermal::variables()
            .iter()
            .find(|v| v.name == name)
            .and_then(|v| v.dependencies)
            .unwrap_or_else(|| panic!("{name} declares no dependencies"))
    };
    assert_eq!(deps("Q_sun"), &[vr::I_EFF]);
    assert_eq!(deps("Q_conv"), &[vr::T_AMB, vr::WIND_SPEED]);
    assert_eq!(deps("Q_rad"), &[vr::T_AMB]);
    for name in [
        "T",
        "T_peak",
        "f_T",
        "Q_cool",
        "P_cool",
        "E_cool",
        "t_above_T_max",
    ] {
        assert_eq!(deps(name), &[] as &[u32], "{name}");
    }
    // What the declaration says is what the outputs do: change each input after a
    // step and see which outputs move.
    let mut h = Harness::<Thermal>::new("thermal");
    h.init(28_800.0, None);
    assert_eq!(h.set_real(&[vr::I_EFF], &[600.0]), 0);
    assert_eq!(h.do_step(28_800.0, 600.0), 0);
    let outputs: Vec<(&str, u32)> = Thermal::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| (v.name, v.vr))
        .collect();
    let vrs: Vec<u32> = outputs.iter().map(|o| o.1).collect();
    for (input, value) in [(vr::I_EFF, 300.0), (vr::T_AMB, 31.0), (vr::WIND_SPEED, 4.0)] {
        let (_, before) = h.get_real(&vrs);
        let (_, old) = h.get_real(&[input]);
        assert_eq!(h.set_real(&[input], &[value]), 0);
        let (_, after) = h.get_real(&vrs);
        assert_eq!(h.set_real(&[input], &old), 0);
        for (((name, _), b), a) in outputs.iter().zip(&before).zip(&after) {
            assert_eq!(
                a != b,
                deps(name).contains(&input),
                "{name} after a change of input vr {input}: {b} -> {a}"
            );
        }
    }
}

#[test]
fn model_description_is_lint_clean_and_declares_deg_c() {
    let md = fmu_export::model_description::<Thermal>();
    assert_eq!(model_description::lint(&md), Vec::<String>::new());
    let xml = md.to_xml();
    for needle in [
        r#"modelIdentifier="BpvThermal""#,
        r#"<Unit name="degC">"#,
        r#"<BaseUnit K="1" offset="273.15"/>"#,
        r#"<BaseUnit kg="1" m="2" s="-3" K="-1"/>"#,
        r#"name="cool.T_set""#,
        r#"<DefaultExperiment startTime="28800" stopTime="64800" stepSize="1"/>"#,
    ] {
        assert!(xml.contains(needle), "{needle} not in\n{xml}");
    }
}

/// The 10 outputs' value references.
const OUTPUTS: [u32; 10] = [
    vr::T,
    vr::T_PEAK,
    vr::F_T,
    vr::Q_SUN,
    vr::Q_CONV,
    vr::Q_RAD,
    vr::Q_COOL,
    vr::P_COOL,
    vr::E_COOL,
    vr::T_ABOVE_T_MAX,
];

/// Inputs that change every minute (a cloudy, gusty afternoon).
fn minute_inputs(k: usize) -> [f64; 3] {
    let m = k as f64;
    [
        500.0 + 300.0 * (m * 0.37).sin(),
        28.0 + 5.0 * (m * 0.11).cos(),
        1.0 + (m * 0.05).sin().abs(),
    ]
}

#[test]
fn a_run_through_the_c_boundary_matches_the_model() {
    let mut h = Harness::<Thermal>::new("thermal");
    assert_eq!(
        h.set_boolean(&[vr::COOL_ENABLED, vr::START_AT_AMBIENT], &[true, false]),
        0
    );
    assert_eq!(h.set_real(&[vr::T_START, vr::COOL_T_SET], &[27.0, 31.0]), 0);
    h.init(28_800.0, Some(64_800.0));
    let mut direct = Thermal::new(ThermalParams {
        cool_enabled: true,
        start_at_ambient: false,
        t_start: 27.0,
        cool_t_set: 31.0,
        ..ThermalParams::default()
    });
    direct.initialize(28_800.0);
    let (s, v) = h.get_real(&[vr::T, vr::F_T]);
    assert_eq!(s, 0);
    assert_eq!(v, vec![27.0, crate::physics::f_t(27.0, 5.0, 30.0, 42.0)]);
    for k in 0..240 {
        let t = 28_800.0 + 60.0 * k as f64;
        let u = minute_inputs(k);
        assert_eq!(h.set_real(&[vr::I_EFF, vr::T_AMB, vr::WIND_SPEED], &u), 0);
        [
            direct.inputs.i_eff,
            direct.inputs.t_amb,
            direct.inputs.wind_speed,
        ] = u;
        assert_eq!(h.do_step(t, 60.0), 0);
        direct.do_step(t, 60.0).unwrap();
    }
    let (s, v) = h.get_real(&OUTPUTS);
    assert_eq!(s, 0);
    let o = direct.outputs();
    assert_eq!(
        v,
        vec![
            o.temp,
            o.t_peak,
            o.f_t,
            o.q_sun,
            o.q_conv,
            o.q_rad,
            o.q_cool,
            o.p_cool,
            o.e_cool,
            o.t_above_t_max
        ]
    );
    // The afternoon warms the culture past the set point: cooling ran.
    assert!(o.t_peak > 31.0 && o.e_cool > 0.0, "{o:?}");
}

#[test]
fn cardinal_temperatures_out_of_order_are_refused_at_exit_naming_them() {
    let mut h = Harness::<Thermal>::new("thermal");
    // Each value is fine on its own, the set is not: T_opt = 45 above T_max = 42.
    assert_eq!(h.set_real(&[vr::T_OPT], &[45.0]), 0);
    assert_eq!(h.setup(28_800.0, None), 0);
    assert_eq!(h.enter_init(), 0);
    let (s, v) = h.get_real(&OUTPUTS);
    assert_eq!(s, 0);
    assert!(v.iter().all(|x| x.is_finite()), "{v:?}");
    assert_ne!(h.exit_init(), 0);
    let log: Vec<String> = h.log().into_iter().map(|r| r.message).collect();
    assert!(
        log.iter()
            .any(|m| m.contains("T_opt = 45") && m.contains("T_max = 42")),
        "{log:#?}"
    );
    // T_min above T_opt, too.
    let mut h = Harness::<Thermal>::new("thermal");
    assert_eq!(h.set_real(&[vr::T_MIN, vr::T_OPT], &[35.0, 33.0]), 0);
    assert_eq!(h.setup(28_800.0, None), 0);
    assert_eq!(h.enter_init(), 0);
    assert_ne!(h.exit_init(), 0);
    let log: Vec<String> = h.log().into_iter().map(|r| r.message).collect();
    assert!(
        log.iter()
            .any(|m| m.contains("T_opt = 33") && m.contains("T_min = 35")),
        "{log:#?}"
    );
    // A value its declaration refuses is refused at once, naming it.
    let mut h = Harness::<Thermal>::new("thermal");
    assert_ne!(h.set_real(&[vr::ABSORPTANCE], &[0.0]), 0);
    assert!(
        h.log()
            .iter()
            .any(|r| r.message.contains("absorptance = 0")),
        "{:#?}",
        h.log()
    );
    assert_ne!(h.set_real(&[vr::WIND_SPEED], &[-3.0]), 0);
    assert_ne!(h.set_integer(&[vr::TUBES], &[0]), 0);
}

/// Outputs after every minute of a 4-hour run with `dt`-second communication steps.
fn trajectory(dt: f64, cool: bool) -> Vec<Vec<f64>> {
    let mut h = Harness::<Thermal>::new("thermal");
    assert_eq!(h.set_boolean(&[vr::COOL_ENABLED], &[cool]), 0);
    assert_eq!(h.set_real(&[vr::COOL_T_SET], &[29.0]), 0);
    h.init(28_800.0, None);
    let per_minute = (60.0 / dt).round() as usize;
    let mut out = Vec::new();
    for k in 0..240 {
        assert_eq!(
            h.set_real(&[vr::I_EFF, vr::T_AMB, vr::WIND_SPEED], &minute_inputs(k)),
            0
        );
        for j in 0..per_minute {
            let t = 28_800.0 + 60.0 * k as f64 + dt * j as f64;
            assert_eq!(h.do_step(t, dt), 0);
        }
        out.push(h.get_real(&OUTPUTS).1);
    }
    out
}

#[test]
fn one_second_and_one_minute_steps_give_the_same_trajectory() {
    for cool in [false, true] {
        let (a, b) = (trajectory(1.0, cool), trajectory(60.0, cool));
        // Both slice into the same 1 s substeps: the same bits.
        assert_eq!(a, b, "cooling {cool}");
        assert!(a[239][0] != a[0][0]);
    }
}

#[test]
fn state_round_trips_and_reset_reproduce_the_run() {
    let mut h = Harness::<Thermal>::new("thermal");
    let setup = |h: &mut Harness<Thermal>| {
        assert_eq!(h.set_boolean(&[vr::COOL_ENABLED], &[true]), 0);
        assert_eq!(h.set_real(&[vr::C, vr::COOL_T_SET], &[4.0e5, 30.0]), 0);
        h.init(28_800.0, None);
    };
    let run = |h: &mut Harness<Thermal>, from: usize, to: usize| {
        for k in from..to {
            assert_eq!(
                h.set_real(&[vr::I_EFF, vr::T_AMB, vr::WIND_SPEED], &minute_inputs(k)),
                0
            );
            assert_eq!(h.do_step(28_800.0 + 60.0 * k as f64, 60.0), 0);
        }
        h.get_real(&OUTPUTS).1
    };
    setup(&mut h);
    run(&mut h, 0, 60);
    let (s, state) = h.get_state();
    assert_eq!(s, 0);
    let state = state.unwrap();
    let (s, bytes) = h.serialize(&state);
    assert_eq!(s, 0);
    let first = run(&mut h, 60, 180);
    assert!(first[8] > 0.0, "cooling ran: {first:?}");
    // Back to the saved state, in memory and through the bytes.
    assert_eq!(h.set_state(&state), 0);
    assert_eq!(run(&mut h, 60, 180), first);
    let (s, restored) = h.deserialize(&bytes);
    assert_eq!(s, 0);
    assert_eq!(h.set_state(&restored.unwrap()), 0);
    assert_eq!(run(&mut h, 60, 180), first);
    // fmi2Reset, the same parameters again: the same run.
    assert_eq!(h.reset(), 0);
    setup(&mut h);
    run(&mut h, 0, 60);
    assert_eq!(run(&mut h, 60, 180), first);
}

#[test]
fn an_unstable_substep_is_a_discard_at_the_last_good_time() {
    // h at the validated bound, a culture hotter than the bound's 100 degC and the
    // strongest wind: the first substep would be unstable (see the model's tests).
    let mut p = ThermalParams {
        start_at_ambient: false,
        t_start: 150.0,
        c: 1e4,
        ..ThermalParams::default()
    };
    p.h = p.h_stable();
    let mut h = Harness::<Thermal>::new("thermal");
    assert_eq!(h.set_boolean(&[vr::START_AT_AMBIENT], &[false]), 0);
    assert_eq!(
        h.set_real(&[vr::T_START, vr::C, vr::H], &[150.0, 1e4, p.h]),
        0
    );
    assert_eq!(h.set_real(&[vr::WIND_SPEED], &[100.0]), 0);
    h.init(0.0, None);
    assert_eq!(h.do_step(0.0, 10.0), 2, "fmi2Discard expected");
    assert_eq!(h.last_successful_time(), (0, 0.0));
    assert!(
        h.log().iter().any(|r| r.message.contains("reduce h")),
        "{:#?}",
        h.log()
    );
}

#[test]
fn a_step_needing_more_substeps_than_the_limit_is_refused_naming_it() {
    // h = 1e-3 s: a 2e4 s step would need 2e7 substeps, beyond the export layer's
    // 1e7 per fmi2DoStep (FMI.md item 28); refused at once instead of running.
    let mut h = Harness::<Thermal>::new("thermal");
    assert_eq!(h.set_real(&[vr::H], &[1e-3]), 0);
    h.init(0.0, None);
    let t0 = std::time::Instant::now();
    assert_eq!(h.do_step(0.0, 2e4), 3, "fmi2Error expected");
    assert!(t0.elapsed().as_secs_f64() < 1.0, "{:?}", t0.elapsed());
    let m = h.last_message().unwrap();
    assert!(m.contains("RK4 substeps of h") && m.contains("1e7"), "{m}");
    // A step within the limit still runs.
    let mut h = Harness::<Thermal>::new("thermal");
    assert_eq!(h.set_real(&[vr::H], &[1e-3]), 0);
    h.init(0.0, None);
    assert_eq!(h.do_step(0.0, 10.0), 0);
}

#[test]
fn cop_and_the_tube_surface_have_physical_floors() {
    for (vr, value, name) in [
        (vr::COOL_COP, 1e-300, "cool.COP"),
        (vr::COOL_COP, 0.05, "cool.COP"),
        (vr::D, 1e-300, "D"),
        (vr::L_TUBE, 1e-6, "L_tube"),
        (vr::AREA, 1e-9, "area"),
    ] {
        let mut h = Harness::<Thermal>::new("thermal");
        assert_eq!(h.set_real(&[vr], &[value]), 3, "{name} = {value} accepted");
        let m = h.last_message().unwrap();
        assert!(m.contains(name), "{m}");
    }
}

#[test]
fn a_culture_driven_beyond_boiling_is_a_discard_not_a_result() {
    // A valid set whose tube surface is tiny against the aperture: the culture heats
    // by kelvins per second, past 100 degC within the hour.
    let mut h = Harness::<Thermal>::new("thermal");
    assert_eq!(h.set_integer(&[vr::TUBES], &[1]), 0);
    assert_eq!(
        h.set_real(
            &[vr::D, vr::L_TUBE, vr::AREA, vr::C],
            &[1.0, 0.01, 1e3, 1e5]
        ),
        0
    );
    assert_eq!(h.set_real(&[vr::I_EFF], &[1000.0]), 0);
    h.init(0.0, None);
    let mut t = 0.0;
    let status = loop {
        let s = h.do_step(t, 60.0);
        if s != 0 || t > 86_400.0 {
            break s;
        }
        t += 60.0;
    };
    assert_eq!(
        status,
        2,
        "fmi2Discard expected, log {:?}",
        h.last_message()
    );
    let (_, temps) = h.get_real(&[vr::T, vr::T_PEAK]);
    assert!(temps.iter().all(|&x| x <= 100.0), "{temps:?}");
    let m = h.last_message().unwrap();
    assert!(m.contains("boils") && m.contains("section 12"), "{m}");
}

#[test]
fn a_deserialized_state_derives_its_heat_balance_from_its_parameters() {
    // The heat balance held beside the parameters is derived data: a state carrying
    // another (here a stale one, with the old heat capacity) must not be trusted.
    let mut m = Thermal::new(ThermalParams::default());
    m.params.c = 2e6;
    let bytes = postcard::to_stdvec(&m).unwrap();
    let back: Thermal = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(*back.heat_balance(), m.params.heat_balance());
    assert!(back.validate_state().is_empty());
}
