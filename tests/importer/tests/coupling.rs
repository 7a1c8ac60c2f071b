//! The design-day master, stepped by the coupling table (`cosim::engine`), against the
//! Gauss–Seidel loop of MODEL.md section 8 written out by hand: set the controller's
//! inputs from the plant, step it, set the plant's u_cmd, step the plant. Same bits.

use cosim::{Config, Fmu, Run};
use fmi::fmi2::instance::{CoSimulation, Common};

const START: f64 = 28_800.0;
const STOP: f64 = 28_800.0 + 1_800.0;

/// (beta, u_cmd, E_net) after each step of the hand-written loop.
fn by_hand(plant: &Fmu, controller: &Fmu, substeps: u32) -> Vec<[f64; 3]> {
    let mut pi = plant.instantiate_logging("plant", false).unwrap();
    let mut ci = controller.instantiate_logging("controller", false).unwrap();
    pi.setup_experiment(None, START, Some(STOP)).unwrap();
    Common::enter_initialization_mode(&mut pi).unwrap();
    Common::exit_initialization_mode(&mut pi).unwrap();
    let vr =
        |f: &Fmu, names: &[&str]| -> Vec<u32> { names.iter().map(|n| f.vr(n).unwrap()).collect() };
    let mut lim = [0.0; 2];
    pi.get_real(
        &vr(plant, &["linkage.beta_min", "linkage.beta_max"]),
        &mut lim,
    )
    .unwrap();
    ci.setup_experiment(None, START, Some(STOP)).unwrap();
    ci.set_real(&vr(controller, &["beta_min", "beta_max"]), &lim)
        .unwrap();
    ci.set_integer(&vr(controller, &["strategy"]), &[1])
        .unwrap();
    Common::enter_initialization_mode(&mut ci).unwrap();
    Common::exit_initialization_mode(&mut ci).unwrap();
    let p_out = vr(plant, &["I_av", "beta", "sun_zenith", "E_net"]);
    let c_in = vr(controller, &["I_av", "beta", "sun_zenith"]);
    let (u_c, u_p) = (vr(controller, &["u_cmd"]), vr(plant, &["u_cmd"]));
    let (mut out, mut u) = ([0.0; 4], [0.0]);
    let h = 1.0 / f64::from(substeps);
    let mut rows = vec![];
    pi.get_real(&p_out, &mut out).unwrap();
    for k in 0..((STOP - START) as u32) {
        let t = START + f64::from(k);
        ci.set_real(&c_in, &out[..3]).unwrap();
        ci.do_step(t, 1.0, true).unwrap();
        ci.get_real(&u_c, &mut u).unwrap();
        pi.set_real(&u_p, &u).unwrap();
        for j in 0..substeps {
            pi.do_step(t + f64::from(j) * h, h, true).unwrap();
        }
        pi.get_real(&p_out, &mut out).unwrap();
        rows.push([out[1], u[0], out[3]]);
    }
    rows
}

#[test]
fn the_table_steps_as_the_hand_written_loop() {
    let plant = Fmu::load("BpvPlant").unwrap();
    let controller = Fmu::load("BpvController").unwrap();
    for substeps in [1, 10] {
        let run = Run {
            start: START,
            stop: STOP,
            plant_substeps: substeps,
            ..Run::design_day(&plant, &controller, Config::DualMode)
        };
        let mut rows = vec![];
        run.simulate(|_, beta, u, e_net| rows.push([beta, u, e_net]))
            .unwrap();
        let want = by_hand(&plant, &controller, substeps);
        assert_eq!(rows.len(), want.len());
        // The first half hour moves the axis: a plant stepped before the controller, or
        // with the command of the step before, would differ.
        assert!(want.iter().any(|r| r[1] != 0.0), "the axis never moved");
        for (k, (got, want)) in rows.iter().zip(&want).enumerate() {
            let bits = |r: &[f64; 3]| r.map(f64::to_bits);
            assert_eq!(
                bits(got),
                bits(want),
                "step {k} ({substeps} substeps): {got:?} {want:?}"
            );
        }
    }
}
