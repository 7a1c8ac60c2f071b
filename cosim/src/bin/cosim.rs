//! The coupled design day through the `fmi` crate's importer, as JSON on stdout, for
//! comparison with the FMPy master (tests/test_second_importer.py):
//!
//! ```sh
//! cosim [--config A|B|dual] [--start S] [--stop S] [--every N]
//! ```
//!
//! Prints the end-of-run figures and, every N communication steps (default 1), the
//! time, the plant's `beta` and `E_net` after the step and the controller's `u_cmd`
//! held over it. Floats are printed in their shortest round-trip form.
#![forbid(unsafe_code)]

use clap::Parser;
use cosim::{Config, Fmu, Run};
use serde_json::json;

/// The coupled design day of the packaged plant and controller (target/fmu).
#[derive(Parser, Debug)]
#[command(name = "cosim")]
struct Args {
    /// A (fixed mount), B (tracking) or dual (dual-mode).
    #[arg(long, default_value = "dual", value_parser = ["A", "B", "dual"])]
    config: String,
    /// Start time (s).
    #[arg(long, default_value_t = 28800.0)]
    start: f64,
    /// Stop time (s).
    #[arg(long, default_value_t = 64800.0)]
    stop: f64,
    /// Trace every N communication steps.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    every: u64,
}

fn main() {
    let a = Args::parse();
    if let Err(err) = run(&a) {
        eprintln!("cosim: {err}");
        std::process::exit(1);
    }
}

fn run(a: &Args) -> cosim::Result<()> {
    let config = match a.config.as_str() {
        "A" => Config::BaselineA,
        "B" => Config::BaselineB,
        _ => Config::DualMode,
    };
    let plant = Fmu::load("BpvPlant")?;
    let controller = Fmu::load("BpvController")?;
    let mut run = Run::design_day(&plant, &controller, config);
    run.start = a.start;
    run.stop = a.stop;
    let (mut t, mut beta, mut u, mut e_net) = (vec![], vec![], vec![], vec![]);
    let mut k = 0u64;
    let s = run.simulate(|ti, b, ui, e| {
        if k.is_multiple_of(a.every) {
            t.push(ti);
            beta.push(b);
            u.push(ui);
            e_net.push(e);
        }
        k += 1;
    })?;
    let out = json!({
        "E_net": s.e_net,
        "E_bio": s.e_bio,
        "E_drive": s.e_drive,
        "E_standby": s.e_standby,
        "t_over": s.t_over,
        "t_moving": s.t_moving,
        "switches": s.switches,
        "mode2_time": s.mode2_s,
        "I_eff_peak": s.i_eff_peak,
        "steps": s.steps,
        "every": a.every,
        "trace": {"time": t, "beta": beta, "u_cmd": u, "E_net": e_net},
    });
    println!("{out}");
    Ok(())
}
