//! The controller through the real FMI C functions (fmu-export's in-process harness):
//! the variable table, validation at fmi2ExitInitializationMode, tunables, FMU state.

use fmu_controller::fmu::vr;
use fmu_controller::{Controller, ControllerInputs, ControllerParams};
use fmu_export::harness::Harness;

const OK: u32 = 0;
const ERROR: u32 = 3;
const T0: f64 = 28800.0;

const OUT_REAL: [u32; 4] = [vr::U_CMD, vr::BETA_REF, vr::I_FILT, vr::ERROR];
const OUT_INT: [u32; 2] = [vr::MODE, vr::SWITCHES];

/// Toy plant: irradiance rising through the band, the zenith falling, and the tilt
/// integrating the held command exactly over each communication step.
struct ToyPlant {
    beta: f64,
}

impl ToyPlant {
    fn outputs(&self, t: f64) -> [f64; 3] {
        let s = t - T0;
        [200.0 + 3.0 * s, self.beta, 50.0 - 0.1 * s]
    }
}

/// Gauss–Seidel with step `h` through the C API; returns outputs after every step.
fn run_fmi(h: f64, steps: usize) -> Vec<(Vec<f64>, Vec<i32>)> {
    let mut fmu = Harness::<Controller>::new("ctrl");
    fmu.init(T0, None);
    let mut plant = ToyPlant { beta: 30.0 };
    let mut out = Vec::new();
    for i in 0..steps {
        let t = T0 + i as f64 * h;
        assert_eq!(
            fmu.set_real(&[vr::I_AV, vr::BETA, vr::SUN_ZENITH], &plant.outputs(t)),
            OK
        );
        assert_eq!(fmu.do_step(t, h), OK, "{:?}", fmu.log());
        let (s1, reals) = fmu.get_real(&OUT_REAL);
        let (s2, ints) = fmu.get_integer(&OUT_INT);
        assert_eq!((s1, s2), (OK, OK));
        plant.beta += reals[0] * h;
        out.push((reals, ints));
    }
    out
}

/// The same loop on the plain-Rust controller.
fn run_direct(h: f64, steps: usize) -> Vec<(Vec<f64>, Vec<i32>)> {
    let mut c = Controller::new(ControllerParams::default(), T0);
    let mut plant = ToyPlant { beta: 30.0 };
    let mut out = Vec::new();
    for i in 0..steps {
        let t = T0 + i as f64 * h;
        let [i_av, beta, sun_zenith] = plant.outputs(t);
        c.inputs = ControllerInputs {
            i_av,
            beta,
            sun_zenith,
            i_dif: 0.0,
        };
        c.do_step(t, h).unwrap();
        plant.beta += c.u_cmd() * h;
        out.push((
            vec![c.u_cmd(), c.beta_ref(), c.i_filt(), c.error()],
            vec![c.mode().value(), c.switches() as i32],
        ));
    }
    out
}

#[test]
fn fmi_boundary_matches_the_plain_controller() {
    let fmi = run_fmi(1.0, 300);
    assert_eq!(fmi, run_direct(1.0, 300));
    // The irradiance ramp crosses I_sat + ΔI: one switch to Mode II.
    assert_eq!(fmi.last().unwrap().1, vec![2, 1]);
    assert_eq!(run_fmi(0.25, 400), run_direct(0.25, 400));
}

#[test]
fn initial_outputs_are_neutral() {
    let mut fmu = Harness::<Controller>::new("ctrl");
    assert_eq!(fmu.setup(T0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.set_real(&[vr::I_AV, vr::BETA], &[900.0, 10.0]), OK);
    assert_eq!(fmu.get_real(&OUT_REAL), (OK, vec![0.0; 4]));
    assert_eq!(fmu.get_integer(&OUT_INT), (OK, vec![1, 0]));
}

#[test]
fn exit_initialization_reports_every_invalid_parameter() {
    let mut fmu = Harness::<Controller>::new("ctrl");
    assert_eq!(fmu.setup(T0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    // A value its own declaration refuses (Ts must exceed 0) is refused at once.
    assert_eq!(fmu.set_real(&[vr::TS], &[0.0]), ERROR);
    assert!(fmu.log().iter().any(|r| r.message.contains("Ts = 0")));
    fmu.reset();
    assert_eq!(fmu.setup(T0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    // Each value passes its declaration; only the set as a whole is wrong.
    assert_eq!(
        fmu.set_real(
            &[vr::BETA_MIN, vr::BETA_MAX, vr::BETA_HW],
            &[75.0, 80.0, 70.0]
        ),
        OK
    );
    assert_eq!(fmu.exit_init(), ERROR);
    let log: String = fmu
        .log()
        .iter()
        .map(|r| r.message.clone())
        .collect::<Vec<_>>()
        .join("\n");
    for needle in ["beta_min = 75", "beta_max = 80"] {
        assert!(log.contains(needle), "{needle:?} not in\n{log}");
    }
}

#[test]
fn tunables_change_between_steps_fixed_parameters_do_not() {
    let mut fmu = Harness::<Controller>::new("ctrl");
    fmu.init(T0, None);
    assert_eq!(
        fmu.set_real(&[vr::I_AV, vr::BETA, vr::SUN_ZENITH], &[0.0, 0.0, 0.4]),
        OK
    );
    assert_eq!(fmu.do_step(T0, 1.0), OK);
    let (_, u) = fmu.get_real(&[vr::U_CMD]);
    assert!((u[0] - (1.25 * 0.4 + 0.05 * 0.4)).abs() < 1e-12);
    assert_eq!(fmu.set_real(&[vr::K_P], &[2.0]), OK);
    assert_eq!(fmu.do_step(T0 + 1.0, 1.0), OK);
    let (_, u) = fmu.get_real(&[vr::U_CMD]);
    assert!((u[0] - (2.0 * 0.4 + 0.05 * 0.8)).abs() < 1e-12);
    assert_eq!(fmu.set_real(&[vr::TS], &[2.0]), ERROR);
    assert_eq!(fmu.set_integer(&[vr::STRATEGY], &[2]), ERROR);
}

#[test]
fn fmu_state_round_trip_reproduces_the_run() {
    let mut fmu = Harness::<Controller>::new("ctrl");
    fmu.init(T0, None);
    let drive = |fmu: &mut Harness<Controller>, from: usize, to: usize| {
        let mut out = Vec::new();
        for i in from..to {
            let t = T0 + i as f64 * 0.5;
            let inputs = [400.0 + i as f64, 5.0, 30.0 - 0.01 * i as f64];
            assert_eq!(
                fmu.set_real(&[vr::I_AV, vr::BETA, vr::SUN_ZENITH], &inputs),
                OK
            );
            assert_eq!(fmu.do_step(t, 0.5), OK);
            out.push((fmu.get_real(&OUT_REAL), fmu.get_integer(&OUT_INT)));
        }
        out
    };
    drive(&mut fmu, 0, 41);
    let (s, state) = fmu.get_state();
    assert_eq!(s, OK);
    let state = state.unwrap();
    let (s, bytes) = fmu.serialize(&state);
    assert_eq!(s, OK);
    let first = drive(&mut fmu, 41, 200);

    assert_eq!(fmu.set_state(&state), OK);
    assert_eq!(drive(&mut fmu, 41, 200), first);

    // Into a fresh instance through the serialized bytes.
    let mut other = Harness::<Controller>::new("other");
    other.init(T0, None);
    let (s, restored) = other.deserialize(&bytes);
    assert_eq!(s, OK);
    assert_eq!(other.set_state(&restored.unwrap()), OK);
    assert_eq!(drive(&mut other, 41, 200), first);
}

#[test]
fn a_vanishing_sample_period_is_refused_and_a_huge_step_too() {
    // Ts = 1e-300 passed validation and the next step never returned.
    for ts in [1e-300, 5e-324, 1e-9] {
        let mut fmu = Harness::<Controller>::new("ctrl");
        assert_eq!(fmu.set_real(&[vr::TS], &[ts]), ERROR, "Ts = {ts}");
        assert!(
            fmu.log()
                .iter()
                .any(|r| r.message.contains(&format!("Ts = {ts}"))),
            "{:?}",
            fmu.log()
        );
    }
    let mut fmu = Harness::<Controller>::new("ctrl");
    fmu.init(T0, None);
    assert_eq!(fmu.do_step(T0, 1e308), ERROR);
    assert!(
        fmu.log()
            .iter()
            .any(|r| r.message.contains("samples of Ts")),
        "{:?}",
        fmu.log()
    );
}

/// FMI.md item 36: before the first sample the controller's initial unknowns are
/// constants, so no input changes them in Initialization Mode (they declare none).
#[test]
fn initial_unknowns_depend_on_no_input() {
    use fmu_controller::Controller;
    use fmu_controller::fmu::vr;
    use fmu_export::FmuModel;
    use fmu_export::harness::{Harness, real_output_vrs};
    let reals = real_output_vrs::<Controller>();
    let ints = [vr::MODE, vr::SWITCHES];
    let initial = |inputs: [f64; 4]| {
        let mut h = Harness::<Controller>::new("deps");
        assert_eq!(h.setup(28_800.0, None), 0);
        assert_eq!(h.enter_init(), 0);
        assert_eq!(h.set_integer(&[vr::STRATEGY], &[3]), 0);
        assert_eq!(
            h.set_real(&[vr::I_AV, vr::BETA, vr::SUN_ZENITH, vr::I_DIF], &inputs),
            0
        );
        let (st, r) = h.get_real(&reals);
        let (st2, i) = h.get_integer(&ints);
        assert_eq!((st, st2), (0, 0));
        (r.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), i)
    };
    let base = initial([0.0, 0.0, 0.0, 0.0]);
    assert_eq!(initial([900.0, 30.0, 40.0, 120.0]), base);
    for &u in reals.iter().chain(&ints) {
        assert_eq!(Controller::initial_input_dependencies(u), Some(&[][..]));
    }
}
