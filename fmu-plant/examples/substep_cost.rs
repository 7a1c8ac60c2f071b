//! Cost of one RK4 substep of the plant, in release:
//! `cargo run --release -p fmu-plant --example substep_cost`.
//!
//! Runs the design day (08:00–18:00, h = 0.1 s, 360 000 substeps) in a few regimes
//! and prints the wall time per substep, outputs update included (best of 9 runs; the
//! machine's other load shows up as noise). An argument selects the regimes whose name
//! contains it.

use std::hint::black_box;
use std::time::Instant;

use fmu_plant::{MountType, Plant, PlantOutputs, PlantParams};

/// A sampled P controller toward the clamped zenith (stick–slip tracking).
fn track(o: &PlantOutputs) -> f64 {
    let target = o.sun_zenith.max(o.beta_min).min(o.beta_max);
    (1.25 * (target - o.beta)).clamp(-1.4, 1.4)
}

fn run(name: &str, params: PlantParams, dt: f64, command: impl Fn(f64, &PlantOutputs) -> f64) {
    if let Some(filter) = std::env::args().nth(1)
        && !name.contains(&filter)
    {
        return;
    }
    let (start, stop) = (28_800.0, 64_800.0);
    let mut best = f64::INFINITY;
    let mut e_net = 0.0;
    for _ in 0..9 {
        let mut p = Plant::new(params.clone());
        p.initialize(start);
        let n = ((stop - start) / dt).round() as i64;
        let per = (1.0 / dt).round().max(1.0) as i64;
        let t0 = Instant::now();
        for i in 0..n {
            let t = start + i as f64 * dt;
            if i % per == 0 {
                p.inputs.u_cmd = command(t, p.outputs());
            }
            p.do_step(black_box(t), start + (i + 1) as f64 * dt - t);
        }
        let elapsed = t0.elapsed().as_secs_f64();
        best = best.min(elapsed);
        e_net = black_box(p.outputs().e_net);
    }
    let substeps = (stop - start) / 0.1;
    println!(
        "{name:<44} {:>7.1} ns/substep   (E_net {:.1} kJ)",
        best / substeps * 1e9,
        e_net / 1000.0
    );
}

fn main() {
    let tracker = PlantParams::default();
    let fixed = {
        let mut p = PlantParams::default();
        p.mount.kind = MountType::Fixed as i32;
        p
    };
    run(
        "tracker, P tracking, 1 s steps",
        tracker.clone(),
        1.0,
        |_, o| track(o),
    );
    run(
        "tracker, P tracking, 0.1 s steps",
        tracker.clone(),
        0.1,
        |_, o| track(o),
    );
    run(
        "tracker, always moving (+-1 deg/s), 1 s",
        tracker.clone(),
        1.0,
        |t, _| {
            if (t / 40.0).floor() as i64 % 2 == 0 {
                1.0
            } else {
                -1.0
            }
        },
    );
    run("tracker, stuck (u = 0), 1 s steps", tracker, 1.0, |_, _| {
        0.0
    });
    run("fixed mount, 1 s steps", fixed, 1.0, |_, _| 0.0);
}
