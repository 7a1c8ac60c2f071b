//! `cargo run --release -p cosim --bin bench [-- OPTIONS]`
//!
//! Performance figures of the packaged FMUs (`target/fmu/*.fmu`), loaded through the
//! `fmi` crate, so every figure includes the C ABI and the export layer:
//!
//! 1. the plant's cost per RK4 substep, with long communication steps (3600 s = 36,000
//!    substeps per `fmi2DoStep`) so the call overhead does not hide it, in several
//!    regimes (lit and stuck, moving, fixed mount, night), and the cost of the calls
//!    of one 1 s communication step;
//! 2. the controller's cost per sample (3600 samples per `fmi2DoStep`);
//! 3. the coupled design day (36,000 controller samples, 360,000 plant substeps) through
//!    this crate's master, for the three configurations, with the split between plant,
//!    controller and master;
//! 4. a year-long coupled run (365 days from 1 January, 1 s steps, night included):
//!    wall time and resident memory sampled through the year.
//!
//! Timings are the best (and the median) of several repetitions, interleaved where
//! figures are subtracted from each other so that they share the machine's phases; the
//! machine and its load are printed with them. Nothing is asserted: these are
//! figures, not tests.
//!
//! Options: `--json FILE` (also write the figures), `--quick` (fewer repetitions),
//! `--no-year`, `--coupled-only` (only the dual-mode design day, best of `--repeat N`,
//! as one JSON line: what `python -m experiments bench` runs next to the Python
//! reference, to measure the speed-up in the same run).
#![forbid(unsafe_code)]

use std::time::Instant;

use clap::Parser;
use cosim::{Config, Fmu, Overrides, Run, Summary};
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use serde_json::{Value, json};

type Res<T> = cosim::Result<T>;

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

fn time<T>(f: impl FnOnce() -> Res<T>) -> Res<(f64, T)> {
    let t0 = Instant::now();
    let r = f()?;
    Ok((t0.elapsed().as_secs_f64(), r))
}

/// Performance figures of the packaged FMUs through the fmi crate.
#[derive(Parser, Debug)]
#[command(name = "bench")]
struct Args {
    /// Also write the figures to FILE as JSON.
    #[arg(long, value_name = "FILE")]
    json: Option<String>,
    /// Fewer repetitions (3).
    #[arg(long)]
    quick: bool,
    /// Repetitions of each timing.
    #[arg(long, default_value_t = 9, value_parser = clap::value_parser!(u32).range(1..))]
    repeat: u32,
    /// Leave out the year-long run.
    #[arg(long)]
    no_year: bool,
    /// Only the dual-mode design day, best of --repeat, as one JSON line.
    #[arg(long)]
    coupled_only: bool,
}

impl Args {
    fn repetitions(&self) -> usize {
        if self.quick { 3 } else { self.repeat as usize }
    }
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
    let field = |name: &str| {
        cpuinfo
            .lines()
            .find_map(|l| l.strip_prefix(name)?.split_once(':').map(|x| x.1.trim()))
            .map(str::to_string)
    };
    let mhz = field("cpu MHz")
        .map(|s| format!(" @ {s} MHz"))
        .unwrap_or_default();
    let rustc = std::process::Command::new(std::env::var("RUSTC").unwrap_or("rustc".into()))
        .arg("--version")
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|| "unknown".into());
    Machine {
        cpu: format!("{}{mhz}", field("model name").unwrap_or("unknown".into())),
        cores: std::thread::available_parallelism().map_or(0, |n| n.get()),
        rustc,
        kernel: read("/proc/sys/kernel/osrelease").trim().to_string(),
    }
}

use cosim::fmi_err as e;

/// An initialised instance of `fmu` for [start, stop] with integer parameters `ints`,
/// debug logging off (as a production master runs).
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
/// before each (and, with `outputs`, the five outputs the master reads after each).
#[derive(Clone, Copy)]
struct Regime {
    name: &'static str,
    mount: i32,
    start: f64,
    stop: f64,
    step: f64,
    u: fn(f64) -> f64,
}

fn plant_regime(plant: &Fmu, r: &Regime, outputs: bool) -> Res<f64> {
    let mut pi = initialised(plant, r.start, r.stop, &[("mount.type", r.mount)])?;
    let u_vr = [plant.vr("u_cmd")?];
    let out_vr = master_reads(plant)?;
    let mut out = [0.0; 5];
    let n = ((r.stop - r.start) / r.step).round() as u64;
    for k in 0..n {
        let t = r.start + k as f64 * r.step;
        pi.set_real(&u_vr, &[(r.u)(t)]).map_err(e("set u_cmd"))?;
        pi.do_step(t, r.step, true).map_err(e("plant step"))?;
        if outputs {
            pi.get_real(&out_vr, &mut out).map_err(e("plant get"))?;
        }
    }
    let mut v = [0.0];
    pi.get_real(&[plant.vr("E_net")?], &mut v)
        .map_err(e("get E_net"))?;
    pi.terminate().map_err(e("terminate"))?;
    Ok(v[0])
}

/// The plant outputs the coupled master reads after each step.
fn master_reads(plant: &Fmu) -> Res<[u32; 5]> {
    Ok([
        plant.vr("I_av")?,
        plant.vr("beta")?,
        plant.vr("sun_zenith")?,
        plant.vr("I_eff")?,
        plant.vr("E_net")?,
    ])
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
    let out_vr = master_reads(plant)?;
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

fn mark(ok: bool) -> &'static str {
    if ok { "met" } else { "NOT MET" }
}

fn run() -> Res<()> {
    let a = Args::parse();
    let plant = Fmu::load("BpvPlant")?;
    let controller = Fmu::load("BpvController")?;
    let n_rep = a.repetitions();
    if a.coupled_only {
        let run = Run::design_day(&plant, &controller, Config::DualMode);
        let (s, sum) = repeat(n_rep, || run.simulate(|_, _, _, _| {}))?;
        let line = json!({
            "coupled_dual_s_best": round(s.best, 6),
            "coupled_dual_s_median": round(s.median, 6),
            "coupled_dual_E_net_J": sum.e_net,
        });
        println!("{line}");
        return Ok(());
    }

    let m = machine();
    let load0 = loadavg();
    println!("== Rust benchmarks: packaged FMUs through the fmi crate (C ABI) ==");
    println!(
        "machine: {} | {} cores | Linux {} | {}",
        m.cpu, m.cores, m.kernel, m.rustc
    );
    println!("load average at start: {load0}   (best and median of {n_rep} runs after a warm-up)");
    let plant_figures = plant_section(&plant, n_rep)?;
    let ctrl_ns = controller_section(&controller, n_rep)?;
    let day = coupled_section(&plant, &controller, n_rep)?;
    let year = if a.no_year {
        None
    } else {
        Some(year_section(&plant, &controller)?)
    };
    let load1 = loadavg();
    targets(&plant_figures, &day, year.as_ref());
    println!("load average at end: {load1}");
    if let Some(path) = &a.json {
        let exe = std::env::current_exe()
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        let figures = json!({
            "machine": {"cpu": m.cpu, "cores": m.cores, "kernel": m.kernel, "rustc": m.rustc},
            "exe": exe,
            "load_start": load0,
            "load_end": load1,
            "plant": plant_figures.json,
            "plant_call_ns_per_1s_step": round(plant_figures.call_cost, 1),
            "controller_ns_per_sample_best": round(ctrl_ns, 2),
            "coupled_dual_s_best": round(day.best, 6),
            "coupled_dual_s_median": round(day.median, 6),
            "coupled_dual_E_net_J": day.e_net,
            "coupled_dual_split_ms": {
                "plant": round(day.plant_ms, 3),
                "controller": round(day.ctrl_ms, 3),
                "master": round(day.master_ms, 3),
            },
            "year": year.as_ref().map_or(Value::Null, |y| y.json.clone()),
        });
        write_json(path, &figures)?;
    }
    Ok(())
}

/// `x` rounded to `digits` decimals, for figures that carry no more.
fn round(x: f64, digits: i32) -> f64 {
    let f = 10f64.powi(digits);
    (x * f).round() / f
}

fn write_json(path: &str, figures: &Value) -> Res<()> {
    if let Some(dir) = std::path::Path::new(path).parent() {
        std::fs::create_dir_all(dir).map_err(|err| format!("{}: {err}", dir.display()))?;
    }
    let text = serde_json::to_string_pretty(figures).map_err(|err| err.to_string())?;
    std::fs::write(path, text + "\n").map_err(|err| format!("{path}: {err}"))?;
    println!("figures written to {path}");
    Ok(())
}

/// The plant's figures: per regime, the worst lit one, the calls of a 1 s step.
struct PlantFigures {
    json: Vec<Value>,
    worst_lit: f64,
    call_cost: f64,
}

/// The plant regimes of section 1.
fn regimes() -> [Regime; 4] {
    let lit = (28_800.0, 64_800.0);
    [
        Regime {
            name: "tracker, lit day 08-18 h, stuck (u = 0), 3600 s steps",
            mount: 1,
            start: lit.0,
            stop: lit.1,
            step: 3_600.0,
            u: |_| 0.0,
        },
        Regime {
            name: "tracker, lit day, moving (u = +-1 deg/s), 40 s steps",
            mount: 1,
            start: lit.0,
            stop: lit.1,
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
            start: lit.0,
            stop: lit.1,
            step: 3_600.0,
            u: |_| 0.0,
        },
        Regime {
            name: "tracker, night 18-08 h, at rest, 3600 s steps",
            mount: 1,
            start: 64_800.0,
            stop: 115_200.0,
            step: 3_600.0,
            u: |_| 0.0,
        },
    ]
}

/// Section 1: the plant's cost per substep in each regime, and the calls of one 1 s step.
fn plant_section(plant: &Fmu, n_rep: usize) -> Res<PlantFigures> {
    println!();
    println!("-- plant: cost per RK4 substep (h = 0.1 s), long communication steps --");
    let regimes = regimes();
    // Round robin over the regimes, so that a slow phase of the machine does not
    // fall on all runs of one regime.
    let mut times = vec![Vec::with_capacity(n_rep); regimes.len()];
    let mut e_nets = vec![0.0; regimes.len()];
    for (r, e) in regimes.iter().zip(&mut e_nets) {
        *e = plant_regime(plant, r, false)?; // warm-up
    }
    for _ in 0..n_rep {
        for (r, t) in regimes.iter().zip(&mut times) {
            t.push(time(|| plant_regime(plant, r, false))?.0);
        }
    }
    let mut json = Vec::new();
    let mut worst_lit = 0.0f64;
    for ((r, t), e_net) in regimes.iter().zip(times).zip(e_nets) {
        let substeps = ((r.stop - r.start) / 0.1).round();
        let s = stats(t);
        let (best, median) = (ns(s.best, substeps), ns(s.median, substeps));
        if r.start < 64_800.0 {
            worst_lit = worst_lit.max(best);
        }
        println!(
            "  {:<56} {best:7.1} ns/substep best {median:7.1} median   ({:.0} substeps in {:6.1} ms, E_net {:8.1} kJ)",
            r.name,
            substeps,
            s.best * 1e3,
            e_net / 1e3
        );
        json.push(json!({
            "regime": r.name,
            "ns_per_substep_best": round(best, 2),
            "ns_per_substep_median": round(median, 2),
        }));
    }
    let call_cost = call_cost(plant, &regimes[3], n_rep)?;
    Ok(PlantFigures {
        json,
        worst_lit,
        call_cost,
    })
}

/// The calls of a 1 s communication step: the night at 1 s (set u_cmd, doStep, get
/// five outputs) against the same night in long steps, interleaved.
fn call_cost(plant: &Fmu, night: &Regime, n_rep: usize) -> Res<f64> {
    let night_1s = Regime {
        step: 1.0,
        ..*night
    };
    let (mut t_1s, mut t_long) = (Vec::new(), Vec::new());
    for _ in 0..n_rep.min(5) {
        t_1s.push(time(|| plant_regime(plant, &night_1s, true))?.0);
        t_long.push(time(|| plant_regime(plant, night, false))?.0);
    }
    let steps_1s = (night_1s.stop - night_1s.start) / night_1s.step;
    let call_cost = ns(stats(t_1s).best - stats(t_long).best, steps_1s);
    println!(
        "  {:<56} {call_cost:7.1} ns per 1 s step (set u_cmd, doStep, get 5 outputs; the plant's outputs included)",
        "calls of one communication step"
    );
    Ok(call_cost)
}

/// Section 2: the controller's cost per sample (ns).
fn controller_section(controller: &Fmu, n_rep: usize) -> Res<f64> {
    println!();
    println!("-- controller: cost per sample (Ts = 1 s), 3600 samples per doStep --");
    let samples = CONTROLLER_SAMPLES;
    let (cs, mode) = repeat(n_rep, || controller_samples(controller, samples))?;
    let ctrl_ns = ns(cs.best, samples as f64);
    println!(
        "  {:<56} {ctrl_ns:7.1} ns/sample  best {:7.1} median   (mode {mode})",
        "dual-mode, Mode II (held inputs)",
        ns(cs.median, samples as f64)
    );
    Ok(ctrl_ns)
}

/// Samples of the controller's figure and of the design day's split.
const CONTROLLER_SAMPLES: u64 = 36_000;

/// The coupled design day's figures: the dual-mode day (s) and its split (ms).
struct DayFigures {
    best: f64,
    median: f64,
    e_net: f64,
    plant_ms: f64,
    ctrl_ms: f64,
    master_ms: f64,
}

/// Section 3: the coupled design day for the three configurations, and the dual-mode
/// day's split between plant, controller and master.
fn coupled_section(plant: &Fmu, controller: &Fmu, n_rep: usize) -> Res<DayFigures> {
    println!();
    println!(
        "-- coupled design day through the fmi-crate master (Gauss-Seidel, 1 s steps): 36,000 samples, 360,000 substeps --"
    );
    let mut dual: Option<(Stats, Summary)> = None;
    for (label, config) in [
        ("dual-mode", Config::DualMode),
        ("Baseline B (tracking)", Config::BaselineB),
        ("Baseline A (fixed, plant only)", Config::BaselineA),
    ] {
        let run = Run::design_day(plant, controller, config);
        let (s, sum) = repeat(n_rep, || run.simulate(|_, _, _, _| {}))?;
        println!(
            "  {label:<32} {:7.1} ms best {:7.1} median   E_net {:9.3} kJ, switches {}, axis moving {:.0} s",
            s.best * 1e3,
            s.median * 1e3,
            sum.e_net / 1e3,
            sum.switches,
            sum.t_moving
        );
        if config == Config::DualMode {
            dual = Some((s, sum));
        }
    }
    let (dual_s, dual_sum) = dual.ok_or("the dual-mode day did not run")?;
    let (whole, replay, ctrl, e_replay) = split(plant, controller, n_rep)?;
    let plant_ms = replay.best * 1e3;
    let ctrl_ms = ctrl.best * 1e3;
    let master_ms = (whole.best - replay.best - ctrl.best) * 1e3;
    println!(
        "  split of the dual-mode day ({:.1} ms in these interleaved runs): plant {plant_ms:.1} ms ({:.1} ns per substep, \
         its calls included; E_net {:.3} kJ replaying the day's u_cmd), controller {ctrl_ms:.1} ms, \
         master and the controller's calls {master_ms:.1} ms",
        whole.best * 1e3,
        ns(replay.best, 360_000.0),
        e_replay / 1e3
    );
    Ok(DayFigures {
        // The day's figure: the best of all its runs.
        best: dual_s.best.min(whole.best),
        median: dual_s.median,
        e_net: dual_sum.e_net,
        plant_ms,
        ctrl_ms,
        master_ms,
    })
}

/// The split, from interleaved runs: the whole day, the plant alone replaying the
/// day's u_cmd, the controller's samples alone; and the replay's E_net.
fn split(plant: &Fmu, controller: &Fmu, n_rep: usize) -> Res<(Stats, Stats, Stats, f64)> {
    let run = Run::design_day(plant, controller, Config::DualMode);
    let mut u_seq = Vec::with_capacity(36_000);
    run.simulate(|_, _, u, _| u_seq.push(u))?;
    let (mut whole, mut replay, mut ctrl) = (Vec::new(), Vec::new(), Vec::new());
    let mut e_replay = 0.0;
    for _ in 0..n_rep {
        whole.push(time(|| run.simulate(|_, _, _, _| {}))?.0);
        let (t, e) = time(|| plant_replay(plant, &u_seq))?;
        (e_replay, _) = (e, replay.push(t));
        ctrl.push(time(|| controller_samples(controller, CONTROLLER_SAMPLES))?.0);
    }
    Ok((stats(whole), stats(replay), stats(ctrl), e_replay))
}

/// The year-long run's figures.
struct YearFigures {
    json: Value,
    wall: f64,
    spread: f64,
}

/// Section 4: a year-long coupled run: wall time and resident memory sampled through it.
fn year_section(plant: &Fmu, controller: &Fmu) -> Res<YearFigures> {
    println!();
    println!(
        "-- year-long coupled run: dual-mode, 365 days from 1 January 00:00, 23.5 N, 1 s steps, night included --"
    );
    let days = 365u32;
    let run = Run {
        start: 0.0,
        stop: f64::from(days) * 86_400.0,
        config: Config::DualMode,
        overrides: Overrides {
            plant_int: vec![("site.day_of_year".into(), 1)],
            ..Overrides::default()
        },
        ..Run::design_day(plant, controller, Config::DualMode)
    };
    let hwm_before = proc_status_kb("VmHWM");
    let mut rss = Vec::new();
    let mut next_day = 1u32;
    let t0 = Instant::now();
    let sum = run.simulate(|t, _, _, _| {
        if t >= f64::from(next_day) * 86_400.0 {
            rss.push((next_day, proc_status_kb("VmRSS")));
            next_day = if next_day == 1 { 30 } else { next_day + 30 };
        }
    })?;
    let wall = t0.elapsed().as_secs_f64();
    // The kernel folds batched RSS counters into VmHWM lazily, so the peak is the
    // larger of VmHWM and the samples taken during the run.
    let hwm_after = proc_status_kb("VmHWM").max(rss.iter().fold(0.0, |m, &(_, kb)| m.max(kb)));
    let substeps = f64::from(days) * 864_000.0;
    println!(
        "  wall time {wall:.1} s for {} steps and {substeps:.3e} substeps ({:.0} ns per communication step, all calls included)",
        sum.steps,
        ns(wall, sum.steps as f64)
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
        .map(|(d, kb)| format!("d{d} {:.2}", kb / 1024.0))
        .collect();
    let (lo, hi) = rss
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &(_, kb)| {
            (lo.min(kb), hi.max(kb))
        });
    println!(
        "  resident memory (MiB) during the run: {}",
        samples.join(", ")
    );
    println!(
        "  spread of those samples {:.0} kB; peak RSS of the process (VmHWM, as ru_maxrss) {:.2} MiB, {:.2} MiB before the run",
        hi - lo,
        hwm_after / 1024.0,
        hwm_before / 1024.0
    );
    let json = json!({
        "days": days,
        "wall_s": round(wall, 3),
        "peak_rss_kib": hwm_after,
        "rss_spread_kib": hi - lo,
        "E_net_J": sum.e_net,
    });
    Ok(YearFigures {
        json,
        wall,
        spread: hi - lo,
    })
}

/// The figures against the performance targets (Rust side).
fn targets(plant: &PlantFigures, day: &DayFigures, year: Option<&YearFigures>) {
    let worst_lit = plant.worst_lit;
    let plant_ms = day.plant_ms;
    println!();
    println!("-- against the performance targets (Rust side) --");
    println!(
        "  plant <= 250 ns per substep (worst lit regime above):        {worst_lit:6.1} ns   {}",
        mark(worst_lit <= 250.0)
    );
    println!(
        "  plant time of the design day <= 90 ms:                       {plant_ms:6.1} ms   {}",
        mark(plant_ms <= 90.0)
    );
    println!(
        "  coupled design day via the Rust importer <= 150 ms:          {:6.1} ms   {}",
        day.best * 1e3,
        mark(day.best <= 0.150)
    );
    if let Some(y) = year {
        println!(
            "  year-long run <= 60 s, flat memory:                         {:6.1} s    {} (RSS spread {:.0} kB)",
            y.wall,
            mark(y.wall <= 60.0),
            y.spread
        );
    }
    println!(
        "  (the speed-up over Python, FMPy's split and make paper: python -m experiments bench)"
    );
}
