//! The coupled design day through the `fmi` crate's importer, as JSON on stdout, for
//! comparison with the FMPy master (tests/test_second_importer.py):
//!
//! ```sh
//! cosim [--config A|B|dual] [--start S] [--stop S] [--every N]
//! ```
//!
//! Prints the end-of-run figures and, every N communication steps (default 1), the
//! time, the plant's `beta` and `E_net` after the step and the controller's `u_cmd`
//! held over it. Floats are printed in Rust's shortest round-trip form.

use importer_tests::{Config, Fmu, Run};

fn num(x: f64) -> String {
    assert!(x.is_finite(), "non-finite value {x}");
    format!("{x:?}")
}

fn list(xs: &[f64]) -> String {
    let items: Vec<String> = xs.iter().map(|&x| num(x)).collect();
    format!("[{}]", items.join(","))
}

fn main() {
    let mut config = Config::DualMode;
    let (mut start, mut stop, mut every) = (28800.0, 64800.0, 1usize);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| panic!("{a} needs a value"));
        match a.as_str() {
            "--config" => {
                config = match value().as_str() {
                    "A" => Config::BaselineA,
                    "B" => Config::BaselineB,
                    "dual" => Config::DualMode,
                    other => panic!("unknown configuration {other:?} (A, B or dual)"),
                }
            }
            "--start" => start = value().parse().expect("--start seconds"),
            "--stop" => stop = value().parse().expect("--stop seconds"),
            "--every" => every = value().parse().expect("--every N"),
            other => panic!("unknown argument {other:?}"),
        }
    }
    let plant = Fmu::load("BpvPlant").unwrap_or_else(|e| panic!("{e}"));
    let controller = Fmu::load("BpvController").unwrap_or_else(|e| panic!("{e}"));
    let mut run = Run::design_day(&plant, &controller, config);
    run.start = start;
    run.stop = stop;
    let (mut t, mut beta, mut u, mut e_net) = (vec![], vec![], vec![], vec![]);
    let mut k = 0usize;
    let s = run
        .simulate(|ti, b, ui, e| {
            if k.is_multiple_of(every) {
                t.push(ti);
                beta.push(b);
                u.push(ui);
                e_net.push(e);
            }
            k += 1;
        })
        .unwrap_or_else(|e| panic!("{e}"));
    println!(
        "{{\"E_net\":{},\"E_bio\":{},\"E_drive\":{},\"E_standby\":{},\"t_over\":{},\
         \"t_moving\":{},\"switches\":{},\"mode2_time\":{},\"I_eff_peak\":{},\"steps\":{},\
         \"every\":{every},\"trace\":{{\"time\":{},\"beta\":{},\"u_cmd\":{},\"E_net\":{}}}}}",
        num(s.e_net),
        num(s.e_bio),
        num(s.e_drive),
        num(s.e_standby),
        num(s.t_over),
        num(s.t_moving),
        s.switches,
        num(s.mode2_s),
        num(s.i_eff_peak),
        s.steps,
        list(&t),
        list(&beta),
        list(&u),
        list(&e_net),
    );
}
