//! The packaged FMUs through the `fmi` crate's importer: each FMU alone, then the
//! coupled design day against MODEL.md section 10.

use cosim::{Config, Fmu, Run};
use fmi::fmi2::instance::{CoSimulation, Common};

#[test]
fn each_fmu_instantiates_initialises_and_steps() {
    for (name, step) in [("BpvPlant", 0.1), ("BpvController", 1.0)] {
        let fmu = Fmu::load(name).unwrap();
        let mut inst = fmu.instantiate("alone").unwrap();
        assert_eq!(inst.get_version(), "2.0");
        assert_eq!(inst.get_types_platform(), "default");
        inst.setup_experiment(None, 28800.0, Some(64800.0)).unwrap();
        Common::enter_initialization_mode(&mut inst).unwrap();
        Common::exit_initialization_mode(&mut inst).unwrap();
        let outputs: Vec<u32> = match name {
            "BpvPlant" => ["beta", "sun_zenith", "I_av", "E_net"]
                .iter()
                .map(|n| fmu.vr(n).unwrap())
                .collect(),
            _ => ["u_cmd", "beta_ref", "I_filt"]
                .iter()
                .map(|n| fmu.vr(n).unwrap())
                .collect(),
        };
        let mut values = vec![0.0; outputs.len()];
        for k in 0..100 {
            inst.do_step(28800.0 + f64::from(k) * step, step, true)
                .unwrap();
            inst.get_real(&outputs, &mut values).unwrap();
            assert!(values.iter().all(|v| v.is_finite()), "{name}: {values:?}");
        }
        inst.terminate().unwrap();
    }
}

#[test]
fn guid_in_description_is_accepted_by_the_binary() {
    let plant = Fmu::load("BpvPlant").unwrap();
    let controller = Fmu::load("BpvController").unwrap();
    assert_ne!(plant.guid(), controller.guid());
    assert!(plant.instantiate("ok").is_ok());
}

#[test]
fn coupled_design_day_meets_model_md_section_10() {
    let plant = Fmu::load("BpvPlant").unwrap();
    let controller = Fmu::load("BpvController").unwrap();
    let run = |c| {
        Run::design_day(&plant, &controller, c)
            .simulate(|_, _, _, _| {})
            .unwrap()
    };
    let (a, b, dual) = (
        run(Config::BaselineA),
        run(Config::BaselineB),
        run(Config::DualMode),
    );
    eprintln!("A: {a:?}\nB: {b:?}\ndual: {dual:?}");
    // Tolerances of MODEL.md section 10.
    assert!(
        (dual.e_net / 1e3 - 1482.6).abs() <= 0.01 * 1482.6,
        "dual E_net {}",
        dual.e_net
    );
    assert!(
        (a.e_net / 1e3 - 1393.7).abs() <= 0.005 * 1393.7,
        "A E_net {}",
        a.e_net
    );
    assert_eq!(dual.switches, 2);
    assert_eq!(b.switches, 0);
    assert!(
        (dual.mode2_s / 3600.0 - 5.28).abs() <= 0.2,
        "Mode II {} h",
        dual.mode2_s / 3600.0
    );
    assert!(
        (b.t_over / 3600.0 - 5.28).abs() <= 0.15,
        "B exposure {} h",
        b.t_over / 3600.0
    );
    assert!(
        (dual.t_over / 3600.0 - 3.08).abs() <= 0.2,
        "dual exposure {} h",
        dual.t_over / 3600.0
    );
    assert!((dual.e_standby / 1e3 - 126.0).abs() <= 0.5);
    assert_eq!(a.e_standby, 0.0);
    let gain_a = 100.0 * (dual.e_net / a.e_net - 1.0);
    assert!((gain_a - 6.3).abs() <= 1.0, "gain over A {gain_a} %");
}
