//! `cargo run --release -p importer-tests --bin bench [-- --json FILE] [--quick] [--no-year]`
//!
//! Performance figures of the packaged FMUs (`target/fmu/*.fmu`), loaded through the
//! `fmi` crate, so every figure includes the C ABI and the export layer:
//!
//! 1. the plant's cost per RK4 substep, with long communication steps (3600 s = 36,000
//!    substeps per `fmi2DoStep`) so the call overhead does not hide it, in several
//!    regimes (lit and stuck, moving, fixed mount, night);
//! 2. the controller's cost per sample (3600 samples per `fmi2DoStep`);
//! 3. the coupled design day (36,000 controller samples, 360,000 plant substeps) through
//!    this crate's master, for the three configurations, with the split between plant,
//!    controller and master overhead;
//! 4. a year-long coupled run (365 days from 1 January, 1 s steps, night included):
//!    wall time and resident memory sampled through the year.
//!
//! Timings are the best (and the median) of several repetitions; the machine and its
//! load are printed with them. Nothing is asserted: these are figures, not tests.

use std::time::Instant;

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use importer_tests::{Config, Fmu, Overrides, Run, Summary};

type Res<T> = importer_tests::Result<T>;

fn main() {
    if let Err(err) = run() {
        eprintln!("bench: {err}");
        std::process::exit(1);
    }
}

/// Best and median of a set of timings (s).
#[derive(Clone, Copy, Debug)]
struct Stats {
    best: f64,
    median: f64,
}

fn stats(mut v: Vec<f64>) -> Stats {
    v.sort_by(f64::total_cmp);
    Stats {
        best: v[0],
        median: v[v.len() / 2],
    }
}

/// Time `f` `n` times (after one warm-up run); returns the stats and the last result.
fn repeat<T>(n: usize, mut f: impl FnMut() -> Res<T>) -> Res<(Stats, T)> {
    let mut last = f()?;
    let mut times = Vec::with_capacity(n);
    for _ in 0..n {
        let t0 = Instant::now();
        last = f()?;
        times.push(t0.elapsed().as_secs_f64());
    }
    Ok((stats(times), last))
}

struct Args {
    json: Option<String>,
    quick: bool,
    year: bool,
}

fn args() -> Args {
    let mut a = Args {
        json: None,
        quick: false,
        year: true,
    };
    let mut it = std::env::args().skip(1);
    while let Some(s) = it.next() {
        match s.as_str() {
            "--json" => a.json = it.next(),
            "--quick" => a.quick = true,
            "--no-year" => a.year = false,
            other => {
                eprintln!("bench: unknown argument {other:?} (--json FILE, --quick, --no-year)");
                std::process::exit(2);
            }
        }
    }
    a
}

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_default()
}

/// A `/proc/self/status` field in kB (VmRSS: resident now, VmHWM: peak resident, the
/// same figure as getrusage's ru_maxrss).
fn proc_status_kb(field: &str) -> f64 {
    read("/proc/self/status")
        .lines()
        .find_map(|l| l.strip_prefix(field)?.strip_prefix(':'))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap_or(f64::NAN)
}

fn loadavg() -> String {
    read("/proc/loadavg")
        .split_whitespace()
        .take(3)
        .collect::<Vec<_>>()
        .join(" ")
}

struct Machine {
    cpu: String,
    cores: usize,
    rustc: String,
    kernel: String,
}

fn machine() -> Machine {
    let cpuinfo = read("/proc/cpuinfo");
    let cpu = cpuinfo
        .lines()
        .find_map(|l| l.strip_prefix("model name")?.split_once(':').map(|x| x.1))
        .unwrap_or("unknown")
        .trim()
        .to_string();
    let mhz = cpuinfo
        .lines()
        .find_map(|l| l.strip_prefix("cpu MHz")?.split_once(':').map(|x| x.1))
        .map(|s| format!(" @ {} MHz", s.trim()))
        .unwrap_or_default();
    let rustc = std::process::Command::new(std::env::var("RUSTC").unwrap_or("rustc".into()))
        .arg("--version")
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|| "unknown".into());
    Machine {
        cpu: format!("{cpu}{mhz}"),
        cores: std::thread::available_parallelism().map_or(0, |n| n.get()),
        rustc,
        kernel: read("/proc/sys/kernel/osrelease").trim().to_string(),
    }
}

fn e<'a>(what: &'a str) -> impl Fn(fmi::fmi2::Fmi2Error) -> String + 'a {
    move |err| format!("{what}: {err}")
}

/// An initialised instance of `fmu` for [start, stop] with integer parameters `ints`.
fn initialised(fmu: &Fmu, start: f64, stop: f64, ints: &[(&str, i32)]) -> Res<InstanceCS> {
    let mut inst = fmu.instantiate_logging("bench", false)?;
    inst.setup_experiment(None, start, Some(stop))
        .map_err(e("setup"))?;
    for (name, v) in ints {
        inst.set_integer(&[fmu.vr(name)?], &[*v])
            .map_err(e("set integer"))?;
    }
    Common::enter_initialization_mode(&mut inst).map_err(e("enter init"))?;
    Common::exit_initialization_mode(&mut inst).map_err(e("exit init"))?;
    Ok(inst)
}

/// One plant regime: a window stepped in `step`-second doSteps with `u_cmd(t)` set
/// before each; returns E_net.
struct Regime {
    name: &'static str,
    mount: i32,
    start: f64,
    stop: f64,
    step: f64,
    u: fn(f64) -> f64,
}

fn plant_regime(plant: &Fmu, r: &Regime) -> Res<f64> {
    let mut pi = initialised(plant, r.start, r.stop, &[("mount.type", r.mount)])?;
    let u_vr = [plant.vr("u_cmd")?];
    let n = ((r.stop - r.start) / r.step).round() as u64;
    for k in 0..n {
        let t = r.start + k as f64 * r.step;
        pi.set_real(&u_vr, &[(r.u)(t)]).map_err(e("set u_cmd"))?;
        pi.do_step(t, r.step, true).map_err(e("plant step"))?;
    }
    let mut v = [0.0];
    pi.get_real(&[plant.vr("E_net")?], &mut v)
        .map_err(e("get E_net"))?;
    pi.terminate().map_err(e("terminate"))?;
    Ok(v[0])
}

/// The controller alone: `samples` samples in doSteps of 3600 s with held inputs that
/// keep it in Mode II (the branch with the inverse cosine).
fn controller_samples(controller: &Fmu, samples: u64) -> Res<i32> {
    let (start, per) = (28_800.0, 3_600u64);
    let stop = start + samples as f64;
    let mut ci = initialised(controller, start, stop, &[])?;
    let vr = [
        controller.vr("I_av")?,
        controller.vr("beta")?,
        controller.vr("sun_zenith")?,
    ];
    ci.set_real(&vr, &[700.0, 20.0, 30.0])
        .map_err(e("set inputs"))?;
    for k in 0..samples / per {
        ci.do_step(start + (k * per) as f64, per as f64, true)
            .map_err(e("controller step"))?;
    }
    let mut m = [0];
    ci.get_integer(&[controller.vr("mode")?], &mut m)
        .map_err(e("get mode"))?;
    ci.terminate().map_err(e("terminate"))?;
    Ok(m[0])
}

/// The plant of the coupled design day on its own: the dual-mode run's u_cmd sequence
/// replayed at 1 s steps (the same substeps and the same calls the master makes on the
/// plant, minus the controller).
fn plant_replay(plant: &Fmu, u: &[f64]) -> Res<f64> {
    let (start, stop) = (28_800.0, 64_800.0);
    let mut pi = initialised(plant, start, stop, &[])?;
    let u_vr = [plant.vr("u_cmd")?];
    let out_vr = [
        plant.vr("I_av")?,
        plant.vr("beta")?,
        plant.vr("sun_zenith")?,
        plant.vr("I_eff")?,
        plant.vr("E_net")?,
    ];
    let mut out = [0.0; 5];
    for (k, &uk) in u.iter().enumerate() {
        let t = start + k as f64;
        pi.set_real(&u_vr, &[uk]).map_err(e("set u_cmd"))?;
        pi.do_step(t, 1.0, true).map_err(e("plant step"))?;
        pi.get_real(&out_vr, &mut out).map_err(e("plant get"))?;
    }
    pi.terminate().map_err(e("terminate"))?;
    Ok(out[4])
}

fn ns(seconds: f64, n: f64) -> f64 {
    seconds / n * 1e9
}

fn run() -> Res<()> {
    let a = args();
    let m = machine();
    let load0 = loadavg();
    let n_rep = if a.quick { 3 } else { 9 };
    println!("== Rust benchmarks: packaged FMUs through the fmi crate (C ABI) ==");
    println!(
        "machine: {} | {} cores | Linux {} | {}",
        m.cpu, m.cores, m.kernel, m.rustc
    );
    println!("load average at start: {load0}   (best and median of {n_rep} runs after a warm-up)");

    let plant = Fmu::load("BpvPlant")?;
    let controller = Fmu::load("BpvController")?;

    // ---------------------------------------------------------------- 1. plant
    println!();
    println!("-- plant: cost per RK4 substep (h = 0.1 s), long communication steps --");
    let regimes = [
        Regime {
            name: "tracker, lit day 08-18 h, stuck (u = 0), 3600 s steps",
            mount: 1,
            start: 28_800.0,
            stop: 64_800.0,
            step: 3_600.0,
            u: |_| 0.0,
        },
        Regime {
            name: "tracker, lit day, moving (u = +-1 deg/s), 40 s steps",
            mount: 1,
            start: 28_800.0,
            stop: 64_800.0,
            step: 40.0,
            u: |t| {
                if (t / 40.0) as i64 % 2 == 0 {
                    1.0
                } else {
                    -1.0
                }
            },
        },
        Regime {
            name: "fixed mount (Baseline A), 08-18 h, 3600 s steps",
            mount: 2,
            start: 28_800.0,
            stop: 64_800.0,
            step: 3_600.0,
            u: |_| 0.0,
        },
        Regime {
            name: "tracker, night 18-08 h, stuck, 3600 s steps",
            mount: 1,
            start: 64_800.0,
            stop: 115_200.0,
            step: 3_600.0,
            u: |_| 0.0,
        },
    ];
    let mut plant_json = Vec::new();
    for r in &regimes {
        let substeps = ((r.stop - r.start) / 0.1).round();
        let (s, e_net) = repeat(n_rep, || plant_regime(&plant, r))?;
        println!(
            "  {:<56} {:7.1} ns/substep best {:7.1} median   ({:.0} substeps in {:6.1} ms, E_net {:8.1} kJ)",
            r.name,
            ns(s.best, substeps),
            ns(s.median, substeps),
            substeps,
            s.best * 1e3,
            e_net / 1e3
        );
        plant_json.push(format!(
            "{{\"regime\": \"{}\", \"ns_per_substep_best\": {:.2}, \"ns_per_substep_median\": {:.2}}}",
            r.name,
            ns(s.best, substeps),
            ns(s.median, substeps)
        ));
    }

    // ---------------------------------------------------------------- 2. controller
    println!();
    println!("-- controller: cost per sample (Ts = 1 s), 3600 samples per doStep --");
    let samples = 36_000u64;
    let (cs, mode) = repeat(n_rep, || controller_samples(&controller, samples))?;
    println!(
        "  {:<56} {:7.1} ns/sample  best {:7.1} median   (mode {mode})",
        "dual-mode, Mode II (held inputs)",
        ns(cs.best, samples as f64),
        ns(cs.median, samples as f64)
    );

    // ---------------------------------------------------------------- 3. coupled day
    println!();
    println!(
        "-- coupled design day through the fmi-crate master (Gauss-Seidel, 1 s steps): 36,000 samples, 360,000 substeps --"
    );
    let mut dual: Option<(Stats, Summary)> = None;
    let mut u_seq = Vec::with_capacity(36_000);
    for (label, config) in [
        ("dual-mode", Config::DualMode),
        ("Baseline B (tracking)", Config::BaselineB),
        ("Baseline A (fixed, plant only)", Config::BaselineA),
    ] {
        let run = Run::design_day(&plant, &controller, config);
        let (s, sum) = repeat(n_rep, || run.simulate(|_, _, _, _| {}))?;
        println!(
            "  {label:<32} {:7.1} ms best {:7.1} median   E_net {:9.3} kJ, switches {}",
            s.best * 1e3,
            s.median * 1e3,
            sum.e_net / 1e3,
            sum.switches
        );
        if config == Config::DualMode {
            u_seq.clear();
            run.simulate(|_, _, u, _| u_seq.push(u))?;
            dual = Some((s, sum));
        }
    }
    let (dual_s, dual_sum) = dual.expect("dual-mode ran");
    let (replay, e_replay) = repeat(n_rep, || plant_replay(&plant, &u_seq))?;
    let plant_ms = replay.best * 1e3;
    let ctrl_ms = cs.best * 1e3;
    let overhead_ms = (dual_s.best - replay.best - cs.best) * 1e3;
    println!(
        "  split of the dual-mode day: plant {plant_ms:.1} ms (its u_cmd replayed, 1 s steps: {:.1} ns/substep incl. \
         its calls, E_net {:.3} kJ), controller {ctrl_ms:.1} ms, master and remaining calls {overhead_ms:.1} ms",
        ns(replay.best, 360_000.0),
        e_replay / 1e3
    );

    // ---------------------------------------------------------------- 4. year
    let mut year_json = String::from("null");
    if a.year {
        println!();
        println!(
            "-- year-long coupled run: dual-mode, 365 days from 1 January 00:00, 23.5 N, 1 s steps, night included --"
        );
        let days = 365u32;
        let run = Run {
            start: 0.0,
            stop: f64::from(days) * 86_400.0,
            step: 1.0,
            plant_substeps: 1,
            config: Config::DualMode,
            overrides: Overrides {
                plant_int: vec![("site.day_of_year".into(), 1)],
                ..Overrides::default()
            },
            ..Run::design_day(&plant, &controller, Config::DualMode)
        };
        let rss0 = proc_status_kb("VmRSS");
        let mut rss = vec![(0u32, rss0)];
        let mut next_day = 30u32;
        let t0 = Instant::now();
        let sum = run.simulate(|t, _, _, _| {
            if t >= f64::from(next_day) * 86_400.0 {
                rss.push((next_day, proc_status_kb("VmRSS")));
                next_day += 30;
            }
        })?;
        let wall = t0.elapsed().as_secs_f64();
        rss.push((days, proc_status_kb("VmRSS")));
        let peak = proc_status_kb("VmHWM");
        let substeps = f64::from(days) * 864_000.0;
        println!(
            "  wall time {wall:.1} s for {} steps and {substeps:.3e} substeps ({:.1} ns per substep, all calls included)",
            sum.steps,
            ns(wall, substeps)
        );
        println!(
            "  E_net over the year {:.1} MJ ({:.1} kJ/day), E_bio {:.1} MJ, mode switches {}",
            sum.e_net / 1e6,
            sum.e_net / 1e3 / f64::from(days),
            sum.e_bio / 1e6,
            sum.switches
        );
        let samples: Vec<String> = rss
            .iter()
            .map(|(d, kb)| format!("d{d} {:.1}", kb / 1024.0))
            .collect();
        let (lo, hi) = rss
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), &(_, kb)| {
                (lo.min(kb), hi.max(kb))
            });
        println!(
            "  resident memory (MiB) through the year: {}",
            samples.join(", ")
        );
        println!(
            "  peak RSS (VmHWM = ru_maxrss) {:.1} MiB; spread of the samples {:.2} MiB (flat)",
            peak / 1024.0,
            (hi - lo) / 1024.0
        );
        year_json = format!(
            "{{\"days\": {days}, \"wall_s\": {wall:.3}, \"peak_rss_kib\": {peak}, \"rss_spread_kib\": {}, \"E_net_J\": {}}}",
            hi - lo,
            sum.e_net
        );
    }

    let load1 = loadavg();
    println!();
    println!("load average at end: {load1}");

    if let Some(path) = a.json {
        let json = format!(
            "{{\n \"machine\": {{\"cpu\": \"{}\", \"cores\": {}, \"kernel\": \"{}\", \"rustc\": \"{}\"}},\n \
             \"load_start\": \"{load0}\", \"load_end\": \"{load1}\",\n \
             \"plant\": [{}],\n \
             \"controller_ns_per_sample_best\": {:.2},\n \
             \"coupled_dual_s_best\": {:.6}, \"coupled_dual_s_median\": {:.6}, \"coupled_dual_E_net_J\": {},\n \
             \"coupled_dual_split_ms\": {{\"plant\": {plant_ms:.3}, \"controller\": {ctrl_ms:.3}, \"master\": {overhead_ms:.3}}},\n \
             \"year\": {year_json}\n}}\n",
            m.cpu.replace('"', "'"),
            m.cores,
            m.kernel,
            m.rustc,
            plant_json.join(", "),
            ns(cs.best, samples as f64),
            dual_s.best,
            dual_s.median,
            dual_sum.e_net,
        );
        if let Some(dir) = std::path::Path::new(&path).parent() {
            std::fs::create_dir_all(dir).map_err(|err| format!("{}: {err}", dir.display()))?;
        }
        std::fs::write(&path, json).map_err(|err| format!("{path}: {err}"))?;
        println!("figures written to {path}");
    }
    Ok(())
}
