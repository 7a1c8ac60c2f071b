//! The year-round co-simulation master of `python -m experiments year`: BpvWeather +
//! BpvPlant (+ BpvController) (+ BpvThermal) through the `fmi` crate, Gauss–Seidel at
//! 1 s (MODEL.md sections 8, 11, 12), JSON on stdout:
//!
//! ```sh
//! year --plant P.fmu --weather W.fmu --weather-file F [--controller C.fmu]
//!      [--thermal T.fmu] [--config A|B|dual|diffopt] [--days N] [--start-day D]
//!      [--standby-mode 1|2|3] [--no-diffuse] [--set FMU.NAME=VALUE]... [--week D]...
//!      [--every N] [--progress] [--no-long-steps]
//! ```
//!
//! At each communication point t: weather outputs at t → plant `dni_in`, `dhi_in`
//! (`dhi_in` = 0 with `--no-diffuse`); [thermal `f_T` at t → plant `bio_scale`]; plant
//! outputs at t → controller `I_av`, `beta`, `sun_zenith`, `I_dif` (← `I_dif_av`); the
//! controller steps [t, t+1) and its `u_cmd` goes to the plant; [plant `I_eff`, weather
//! `t_amb`, `wind_speed` → thermal, which steps]; the plant steps; the weather steps.
//! Night: where the weather is dark (dni = dhi = 0), the plant's sensor sees nothing and
//! a tracker rests on its upper stop in Mode I (or, with a controller `deadband`, at
//! rest and commanded 0 within the deadband of it), the weather still steps every second
//! and the plant and controller take one step over the dark stretch (at most an hour,
//! never across midnight or into a recorded week). That gives the bits of 1 s steps:
//! the controller's inputs that change (sun_zenith) only enter through β_ref, which
//! stays clamped to beta_max; the others are held at what they would be anyway, and the
//! plant's results do not depend on how time is sliced. The master checks afterwards
//! that the axis did not move (else it stops with an error); `--no-long-steps` steps
//! every second, which the tests compare against.
//!
//! The plant's site is the weather file's (its calculated parameters), with
//! `site.day_of_year = 1` and `sky.source = 2`; Baseline A is tilted at |latitude|,
//! facing the equator (MODEL.md section 9). A `--set plant.site.*` that disagrees with
//! the weather file is refused with both values.
//!
//! Output: per-day aggregates (differences of the FMUs' running totals at each midnight,
//! and figures the master accumulates: Mode II time, peak I_eff, DNI and canyon-passed
//! beam sums, thermal peaks), and for each `--week D` (0-based day of the run) the
//! trajectories sampled every N communication points (default 60: one a minute).
//! `--progress` prints `day K/N` to stderr after each day. Floats are printed in Rust's
//! shortest round-trip form.

use std::ffi::CString;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use importer_tests::{Fmu, Result};

const DAY: u64 = 86_400;

struct Args {
    plant: PathBuf,
    controller: Option<PathBuf>,
    weather: PathBuf,
    thermal: Option<PathBuf>,
    weather_file: String,
    config: String,
    days: u64,
    start_day: u64,
    standby_mode: i32,
    diffuse: bool,
    sets: Vec<(String, String, String)>,
    weeks: Vec<u64>,
    every: u64,
    progress: bool,
    long_steps: bool,
}

fn parse_args() -> Result<Args> {
    let mut a = Args {
        plant: PathBuf::new(),
        controller: None,
        weather: PathBuf::new(),
        thermal: None,
        weather_file: String::new(),
        config: "dual".into(),
        days: 365,
        start_day: 0,
        standby_mode: 2,
        diffuse: true,
        sets: vec![],
        weeks: vec![],
        every: 60,
        progress: false,
        long_steps: true,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or_else(|| format!("{flag} needs a value"));
        let num = |v: String, what: &str| -> Result<u64> {
            v.parse()
                .map_err(|_| format!("{what} = {v:?}: not a whole number"))
        };
        match flag.as_str() {
            "--plant" => a.plant = value()?.into(),
            "--controller" => a.controller = Some(value()?.into()),
            "--weather" => a.weather = value()?.into(),
            "--thermal" => a.thermal = Some(value()?.into()),
            "--weather-file" => a.weather_file = value()?,
            "--config" => a.config = value()?,
            "--days" => a.days = num(value()?, "--days")?,
            "--start-day" => a.start_day = num(value()?, "--start-day")?,
            "--standby-mode" => {
                a.standby_mode = match value()?.as_str() {
                    "1" => 1,
                    "2" => 2,
                    "3" => 3,
                    v => return Err(format!("--standby-mode = {v:?}: 1, 2 or 3")),
                }
            }
            "--no-diffuse" => a.diffuse = false,
            "--set" => {
                let item = value()?;
                let (key, v) = item
                    .split_once('=')
                    .ok_or_else(|| format!("--set {item:?}: expected FMU.NAME=VALUE"))?;
                let (fmu, name) = key
                    .split_once('.')
                    .filter(|(f, _)| ["plant", "controller", "weather", "thermal"].contains(f))
                    .ok_or_else(|| {
                        format!("--set {item:?}: FMU must be plant, controller, weather or thermal")
                    })?;
                a.sets.push((fmu.into(), name.into(), v.into()));
            }
            "--week" => a.weeks.push(num(value()?, "--week")?),
            "--every" => a.every = num(value()?, "--every")?.max(1),
            "--progress" => a.progress = true,
            "--no-long-steps" => a.long_steps = false,
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    if a.plant.as_os_str().is_empty() || a.weather.as_os_str().is_empty() {
        return Err("--plant and --weather are required".into());
    }
    if a.weather_file.is_empty() {
        return Err("--weather-file is required".into());
    }
    if !["A", "B", "dual", "diffopt"].contains(&a.config.as_str()) {
        return Err(format!("--config = {:?}: A, B, dual or diffopt", a.config));
    }
    if a.config != "A" && a.controller.is_none() {
        return Err(format!("--config {} needs --controller", a.config));
    }
    if a.days == 0 {
        return Err("--days = 0: at least one day".into());
    }
    Ok(a)
}

fn e(what: &str) -> impl Fn(fmi::fmi2::Fmi2Error) -> String + '_ {
    move |err| format!("{what}: {err}")
}

fn vrs(f: &Fmu, names: &[&str]) -> Result<Vec<u32>> {
    names.iter().map(|n| f.vr(n)).collect()
}

fn overrides<'a>(a: &'a Args, fmu: &'a str) -> impl Iterator<Item = (&'a str, &'a str)> + 'a {
    a.sets
        .iter()
        .filter(move |(f, _, _)| f == fmu)
        .map(|(_, n, v)| (n.as_str(), v.as_str()))
}

fn get1(f: &Fmu, i: &mut InstanceCS, name: &str) -> Result<f64> {
    let mut v = [0.0];
    i.get_real(&[f.vr(name)?], &mut v).map_err(e(name))?;
    Ok(v[0])
}

/// The controller instance, its input references, and (u_cmd, mode, switches).
type Ctrl = (InstanceCS, Vec<u32>, (u32, u32, u32));

/// Real inputs of an FMU as last set, by bits: an fmi2SetReal of the values the FMU
/// already holds changes nothing (inputs are stored as given, and a value it accepted
/// once it accepts again), so it is skipped. Between steps a tracker at rest keeps its
/// u_cmd, and the weather often repeats (dark twilight, a constant hour): one FMI call
/// less per second each.
struct Held<const N: usize>(Option<[u64; N]>);

impl<const N: usize> Held<N> {
    /// Set `values` on `vrs` of `inst` unless they are what it was given last.
    fn set(&mut self, inst: &mut InstanceCS, vrs: &[u32], values: &[f64; N]) -> Result<()> {
        let bits = values.map(f64::to_bits);
        if self.0 != Some(bits) {
            inst.set_real(vrs, values).map_err(|err| err.to_string())?;
            self.0 = Some(bits);
        }
        Ok(())
    }
}

/// The controller's sample at `t` over `dt` (Gauss–Seidel): plant outputs `po` (I_av,
/// beta, sun_zenith, I_dif) in, its `u_cmd` (into `u`, and set on the plant as `u_in`,
/// whose last value `u_set` holds) and `mode` out. No controller: nothing.
fn sample_controller(
    ctrl: &mut Option<Ctrl>,
    (pi, u_in, u_set): (&mut InstanceCS, u32, &mut Held<1>),
    po: &[f64],
    (t, dt): (f64, f64),
    (u, mode): (&mut [f64; 1], &mut [i32; 1]),
) -> Result<()> {
    let Some((ci, c_in, (u_vr, mode_vr, _))) = ctrl else {
        return Ok(());
    };
    ci.set_real(c_in, &po[..4])
        .map_err(e("controller inputs"))?;
    ci.do_step(t, dt, true)
        .map_err(|err| format!("controller step at t = {t}: {err}"))?;
    ci.get_real(&[*u_vr], u).map_err(e("controller u_cmd"))?;
    ci.get_integer(&[*mode_vr], mode)
        .map_err(e("controller mode"))?;
    u_set
        .set(pi, &[u_in], u)
        .map_err(|err| format!("plant u_cmd: {err}"))
}

/// The thermal instance and its input, output (T, f_T) and total references.
type Therm = (InstanceCS, Vec<u32>, Vec<u32>, Vec<u32>);

/// Running totals of the FMUs, read at each midnight.
#[derive(Clone, Copy, Default)]
struct Totals {
    plant: [f64; 9],
    switches: i32,
    thermal: [f64; 2],
}

impl Totals {
    fn minus(&self, prev: &Self) -> Self {
        let mut d = *self;
        for (x, p) in d.plant.iter_mut().zip(prev.plant) {
            *x -= p;
        }
        for (x, p) in d.thermal.iter_mut().zip(prev.thermal) {
            *x -= p;
        }
        d.switches -= prev.switches;
        d
    }
}

/// Longest night step (s): an hour, so the zenith test at its start covers it.
const MAX_LONG: u64 = 3600;

/// Step the weather on, one second at a time as in an ordinary run, while it stays
/// dark (dni = 0 and, unless diffuse light is off, dhi = 0), at most `limit` seconds
/// from `t`, where it is dark. Returns the number of dark seconds from t: the weather
/// is then at their end, and `w` holds its outputs there.
fn night_step(
    wi: &mut InstanceCS,
    w_out: &[u32],
    w: &mut [f64; 4],
    t: f64,
    limit: u64,
    diffuse: bool,
) -> Result<u64> {
    let mut n = 0;
    while n < limit {
        wi.do_step(t + n as f64, 1.0, true)
            .map_err(|err| format!("weather step at t = {}: {err}", t + n as f64))?;
        // Only dni and dhi decide; the rest is read once at the end.
        wi.get_real(&w_out[..2], &mut w[..2])
            .map_err(e("weather get"))?;
        n += 1;
        if w[0] != 0.0 || (diffuse && w[1] != 0.0) {
            break;
        }
    }
    wi.get_real(w_out, w).map_err(e("weather get"))?;
    Ok(n)
}

const PLANT_TOTALS: [&str; 9] = [
    "E_bio",
    "E_drive",
    "E_standby",
    "E_net",
    "t_over",
    "t_over_band",
    "H_over",
    "t_moving",
    "t_awake",
];
const THERMAL_TOTALS: [&str; 2] = ["E_cool", "t_above_T_max"];

/// The finished days' figures and the day under way.
struct Days {
    daily: Vec<(Totals, DayAcc)>,
    /// The totals at the start of the day under way.
    prev: Totals,
    acc: DayAcc,
    total: u64,
    progress: bool,
}

impl Days {
    /// Close the day under way, given the totals at its end.
    fn close(&mut self, now: Totals) {
        self.daily.push((now.minus(&self.prev), self.acc));
        self.prev = now;
        self.acc = DayAcc::new();
        if self.progress {
            eprintln!("day {}/{}", self.daily.len(), self.total);
        }
    }
}

/// What the master accumulates over a day.
#[derive(Clone, Copy)]
struct DayAcc {
    mode2_s: f64,
    i_eff_peak: f64,
    h_dni: f64,
    h_dhi: f64,
    h_beam_av: f64,
    xi_max: f64,
    t_peak: f64,
    f_t_sum: f64,
}

impl DayAcc {
    fn new() -> Self {
        Self {
            mode2_s: 0.0,
            i_eff_peak: 0.0,
            h_dni: 0.0,
            h_dhi: 0.0,
            h_beam_av: 0.0,
            xi_max: 0.0,
            t_peak: f64::NEG_INFINITY,
            f_t_sum: 0.0,
        }
    }
}

const TRAJ: [&str; 10] = [
    "time", "beta", "mode", "u_cmd", "I_eff", "I_av", "dni", "dhi", "T", "f_T",
];

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        "null".into()
    }
}

fn list(xs: impl IntoIterator<Item = f64>) -> String {
    let items: Vec<String> = xs.into_iter().map(num).collect();
    format!("[{}]", items.join(","))
}

fn main() {
    match parse_args().and_then(|a| simulate(&a)) {
        Ok(json) => println!("{json}"),
        Err(err) => {
            eprintln!("year: {err}");
            std::process::exit(1);
        }
    }
}

fn simulate(a: &Args) -> Result<String> {
    let wall = Instant::now();
    let plant = Fmu::load_path(&a.plant)?;
    let weather = Fmu::load_path(&a.weather)?;
    let controller = match (&a.controller, a.config.as_str()) {
        (_, "A") | (None, _) => None,
        (Some(p), _) => Some(Fmu::load_path(p)?),
    };
    let thermal = a.thermal.as_ref().map(|p| Fmu::load_path(p)).transpose()?;
    let start = (a.start_day * DAY) as f64;
    let stop = ((a.start_day + a.days) * DAY) as f64;

    // Weather first: its header gives the plant's site.
    let mut wi = weather.instantiate_logging("weather", false)?;
    wi.setup_experiment(None, start, Some(stop))
        .map_err(e("weather setup"))?;
    let file = CString::new(a.weather_file.as_str())
        .map_err(|_| format!("weather file {:?}: contains NUL", a.weather_file))?;
    wi.set_string(&[weather.vr("file")?], &[file])
        .map_err(|err| format!("weather file = {:?}: {err}", a.weather_file))?;
    for (n, v) in overrides(a, "weather") {
        weather.set_text(&mut wi, n, v)?;
    }
    Common::enter_initialization_mode(&mut wi).map_err(e("weather enter init"))?;
    Common::exit_initialization_mode(&mut wi)
        .map_err(|err| format!("weather file {:?}: {err}", a.weather_file))?;
    let site_names = ["site.latitude", "site.longitude", "site.utc_offset"];
    let mut site = [0.0; 3];
    wi.get_real(&vrs(&weather, &site_names)?, &mut site)
        .map_err(e("weather site"))?;
    let elevation = get1(&weather, &mut wi, "site.elevation")?;
    let w_out = vrs(&weather, &["dni", "dhi", "t_amb", "wind_speed"])?;
    let mut w = [0.0; 4];

    // Plant.
    let tracker = a.config != "A";
    let mut pi = plant.instantiate_logging("plant", false)?;
    pi.setup_experiment(None, start, Some(stop))
        .map_err(e("plant setup"))?;
    for (name, value) in site_names.iter().zip(site) {
        pi.set_real(&[plant.vr(name)?], &[value])
            .map_err(|err| format!("plant {name} = {value}: {err}"))?;
    }
    let mut ints = vec![("site.day_of_year", 1), ("sky.source", 2)];
    if tracker {
        ints.push(("mech.standby_mode", a.standby_mode));
    } else {
        ints.push(("mount.type", 2));
        let tilt = site[0].abs();
        let azimuth = if site[0] >= 0.0 { 180.0 } else { 0.0 };
        pi.set_real(
            &vrs(&plant, &["mount.fixed_tilt", "mount.fixed_azimuth"])?,
            &[tilt, azimuth],
        )
        .map_err(e("plant fixed mount"))?;
    }
    for (name, value) in ints {
        pi.set_integer(&[plant.vr(name)?], &[value])
            .map_err(|err| format!("plant {name} = {value}: {err}"))?;
    }
    for (n, v) in overrides(a, "plant") {
        if let Some(k) = site_names.iter().position(|s| *s == n) {
            let given: f64 = v
                .trim()
                .parse()
                .map_err(|_| format!("plant.{n} = {v:?}: not a number"))?;
            if given != site[k] {
                return Err(format!(
                    "plant.{n} = {given} does not match the weather file's {n} = {} ({})",
                    site[k], a.weather_file
                ));
            }
        }
        plant.set_text(&mut pi, n, v)?;
    }
    let p_in = vrs(&plant, &["dni_in", "dhi_in"])?;
    let p_out = vrs(
        &plant,
        &[
            "I_av",
            "beta",
            "sun_zenith",
            "I_dif_av",
            "I_eff",
            "xi",
            "omega",
        ],
    )?;
    let (u_in, scale_in) = (plant.vr("u_cmd")?, plant.vr("bio_scale")?);
    let mut po = [0.0; 7];
    Common::enter_initialization_mode(&mut pi).map_err(e("plant enter init"))?;
    wi.get_real(&w_out, &mut w).map_err(e("weather get"))?;
    let dhi = |w: &[f64; 4]| if a.diffuse { w[1] } else { 0.0 };
    pi.set_real(&p_in, &[w[0], dhi(&w)])
        .map_err(e("plant weather inputs"))?;
    Common::exit_initialization_mode(&mut pi).map_err(e("plant exit init"))?;
    pi.get_real(&p_out, &mut po).map_err(e("plant get"))?;
    let p_standby = get1(&plant, &mut pi, "mech.P_standby")?;
    let p_tot = vrs(&plant, &PLANT_TOTALS)?;

    // Controller.
    let mut ctrl = None;
    if let Some(c) = &controller {
        let mut ci = c.instantiate_logging("controller", false)?;
        ci.setup_experiment(None, start, Some(stop))
            .map_err(e("controller setup"))?;
        let lim = [
            get1(&plant, &mut pi, "linkage.beta_min")?,
            get1(&plant, &mut pi, "linkage.beta_max")?,
        ];
        ci.set_real(&vrs(c, &["beta_min", "beta_max"])?, &lim)
            .map_err(e("controller limits"))?;
        // MODEL.md §9: B tracks (2), dual-mode is 1, diffuse-optimal 3.
        let strategy = match a.config.as_str() {
            "B" => 2,
            "diffopt" => 3,
            _ => 1,
        };
        ci.set_integer(&[c.vr("strategy")?], &[strategy])
            .map_err(e("controller strategy"))?;
        for (n, v) in overrides(a, "controller") {
            c.set_text(&mut ci, n, v)?;
        }
        let c_in = vrs(c, &["I_av", "beta", "sun_zenith", "I_dif"])?;
        Common::enter_initialization_mode(&mut ci).map_err(e("controller enter init"))?;
        ci.set_real(&c_in, &po[..4])
            .map_err(e("controller inputs"))?;
        Common::exit_initialization_mode(&mut ci).map_err(e("controller exit init"))?;
        let out = (c.vr("u_cmd")?, c.vr("mode")?, c.vr("switches")?);
        ctrl = Some((ci, c_in, out));
    }

    // Thermal.
    let mut therm = None;
    if let Some(th) = &thermal {
        let mut ti = th.instantiate_logging("thermal", false)?;
        ti.setup_experiment(None, start, Some(stop))
            .map_err(e("thermal setup"))?;
        for (n, v) in overrides(a, "thermal") {
            th.set_text(&mut ti, n, v)?;
        }
        let t_in = vrs(th, &["I_eff", "t_amb", "wind_speed"])?;
        Common::enter_initialization_mode(&mut ti).map_err(e("thermal enter init"))?;
        ti.set_real(&t_in, &[po[4], w[2], w[3]])
            .map_err(e("thermal inputs"))?;
        Common::exit_initialization_mode(&mut ti).map_err(e("thermal exit init"))?;
        let t_out = vrs(th, &["T", "f_T"])?;
        let t_tot = vrs(th, &THERMAL_TOTALS)?;
        therm = Some((ti, t_in, t_out, t_tot));
    }

    let read_totals = |pi: &mut InstanceCS,
                       ctrl: &mut Option<Ctrl>,
                       therm: &mut Option<Therm>|
     -> Result<Totals> {
        let mut t = Totals::default();
        pi.get_real(&p_tot, &mut t.plant)
            .map_err(e("plant totals"))?;
        if let Some((ci, _, (_, _, sw))) = ctrl {
            let mut s = [0];
            ci.get_integer(&[*sw], &mut s).map_err(e("switches"))?;
            t.switches = s[0];
        }
        if let Some((ti, _, _, tt)) = therm {
            ti.get_real(tt, &mut t.thermal)
                .map_err(e("thermal totals"))?;
        }
        Ok(t)
    };

    let mut days = Days {
        daily: Vec::with_capacity(a.days as usize),
        prev: read_totals(&mut pi, &mut ctrl, &mut therm)?,
        acc: DayAcc::new(),
        total: a.days,
        progress: a.progress,
    };
    let mut weeks: Vec<(u64, Vec<[f64; 10]>)> = a.weeks.iter().map(|&d| (d, vec![])).collect();
    let n_steps = a.days * DAY;
    let (mut u, mut mode, mut tf) = ([0.0], [1], [f64::NAN, 1.0]);
    let beta_max = get1(&plant, &mut pi, "linkage.beta_max")?;
    let deadband = match (&controller, &mut ctrl) {
        (Some(c), Some((ci, _, _))) => get1(c, ci, "deadband")?,
        _ => 0.0,
    };
    // Long night steps need a light-free sensor and no thermal model (whose inputs
    // t_amb and wind_speed change every second).
    let long_ok = a.long_steps
        && therm.is_none()
        && !a
            .sets
            .iter()
            .any(|(f, n, _)| f == "plant" && n.starts_with("sensor."));
    let (mut long_steps, mut long_s) = (0u64, 0u64);
    let in_week = |k: u64| {
        a.weeks
            .iter()
            .any(|&d| k + MAX_LONG >= d * DAY && k < (d + 7) * DAY)
    };
    // The plant's inputs dni_in, dhi_in and u_cmd as last set in the loop (the first
    // set always goes through).
    let (mut w_set, mut u_set) = (Held::<2>(None), Held::<1>(None));
    let mut k = 0u64;
    while k < n_steps {
        let t = start + k as f64;
        wi.get_real(&w_out, &mut w).map_err(e("weather get"))?;
        if long_ok && w[0] == 0.0 && dhi(&w) == 0.0 && !in_week(k) {
            pi.get_real(&p_out, &mut po).map_err(e("plant get"))?;
            // No light now; a tracker resting on its upper stop in Mode I with the sun
            // so far below that β_ref stays clamped to beta_max for the whole step
            // (the zenith moves at most 15 degrees an hour).
            // With a deadband the axis may rest short of the stop: β_ref (clamped to
            // beta_max) is then within the deadband of β, so every sample holds u = 0
            // and the integral, and the stuck axis stays where it is.
            let held = u[0] == 0.0 && po[6] == 0.0 && (beta_max - po[1]).abs() < deadband;
            let parked = po[1] == beta_max || held;
            let resting =
                !tracker || (parked && mode[0] == 1 && po[2] >= 90.0 && po[2] >= beta_max + 16.0);
            if po[0] == 0.0 && po[3] == 0.0 && resting {
                let limit = MAX_LONG.min(DAY - k % DAY).min(n_steps - k);
                let n = night_step(&mut wi, &w_out, &mut w, t, limit, a.diffuse)?;
                let (moved0, beta0) = (get1(&plant, &mut pi, "t_moving")?, po[1]);
                sample_controller(
                    &mut ctrl,
                    (&mut pi, u_in, &mut u_set),
                    &po,
                    (t, n as f64),
                    (&mut u, &mut mode),
                )?;
                pi.do_step(t, n as f64, true)
                    .map_err(|err| format!("plant step at t = {t}: {err}"))?;
                // The step is exact only if the axis never left the stop: then the
                // controller saw at every sample what it was given at t.
                if tracker
                    && (get1(&plant, &mut pi, "beta")? != beta0
                        || get1(&plant, &mut pi, "t_moving")? != moved0
                        || mode[0] != 1
                        || (held && u[0] != 0.0))
                {
                    return Err(format!(
                        "the night step [{t}, {}) is not exact: the axis moved; rerun with --no-long-steps",
                        t + n as f64
                    ));
                }
                long_steps += 1;
                long_s += n;
                k += n;
                if k.is_multiple_of(DAY) {
                    days.close(read_totals(&mut pi, &mut ctrl, &mut therm)?);
                }
                continue;
            }
        }
        w_set
            .set(&mut pi, &p_in, &[w[0], dhi(&w)])
            .map_err(|err| format!("plant weather inputs: {err}"))?;
        if let Some((ti, _, t_out, _)) = &mut therm {
            ti.get_real(t_out, &mut tf).map_err(e("thermal get"))?;
            pi.set_real(&[scale_in], &tf[1..])
                .map_err(e("plant bio_scale"))?;
        }
        pi.get_real(&p_out, &mut po).map_err(e("plant get"))?;
        sample_controller(
            &mut ctrl,
            (&mut pi, u_in, &mut u_set),
            &po,
            (t, 1.0),
            (&mut u, &mut mode),
        )?;
        if ctrl.is_some() && mode[0] == 2 {
            days.acc.mode2_s += 1.0;
        }
        if let Some((ti, t_in, _, _)) = &mut therm {
            ti.set_real(t_in, &[po[4], w[2], w[3]])
                .map_err(e("thermal inputs"))?;
            ti.do_step(t, 1.0, true)
                .map_err(|err| format!("thermal step at t = {t}: {err}"))?;
            days.acc.t_peak = days.acc.t_peak.max(tf[0]);
            days.acc.f_t_sum += tf[1];
        }
        // Values at t: the day's peak of I_eff, the light sums (J/m², 1 s each).
        days.acc.i_eff_peak = days.acc.i_eff_peak.max(po[4]);
        days.acc.h_dni += w[0];
        days.acc.h_dhi += dhi(&w);
        days.acc.h_beam_av += po[5] * w[0];
        days.acc.xi_max = days.acc.xi_max.max(po[5]);
        for (d, rows) in &mut weeks {
            let k0 = *d * DAY;
            if k >= k0 && k < k0 + 7 * DAY && (k - k0).is_multiple_of(a.every) {
                rows.push([
                    t,
                    po[1],
                    f64::from(mode[0]),
                    u[0],
                    po[4],
                    po[0],
                    w[0],
                    dhi(&w),
                    tf[0],
                    tf[1],
                ]);
            }
        }
        pi.do_step(t, 1.0, true)
            .map_err(|err| format!("plant step at t = {t}: {err}"))?;
        wi.do_step(t, 1.0, true)
            .map_err(|err| format!("weather step at t = {t}: {err}"))?;
        k += 1;
        if k.is_multiple_of(DAY) {
            days.close(read_totals(&mut pi, &mut ctrl, &mut therm)?);
        }
    }
    if let Some((mut ci, _, _)) = ctrl {
        ci.terminate().map_err(e("controller terminate"))?;
    }
    if let Some((mut ti, _, _, _)) = therm {
        ti.terminate().map_err(e("thermal terminate"))?;
    }
    pi.terminate().map_err(e("plant terminate"))?;
    wi.terminate().map_err(e("weather terminate"))?;

    let mut out = String::new();
    let col = |f: &dyn Fn(&(Totals, DayAcc)) -> f64| list(days.daily.iter().map(f));
    write!(
        out,
        "{{\"config\":\"{}\",\"long_steps\":{long_steps},\"long_step_s\":{long_s},\"days\":{},\"start_day\":{},\"standby_mode\":{},\"diffuse\":{},\
         \"thermal\":{},\"P_standby\":{},\"steps\":{},\"wall_s\":{},\
         \"site\":{{\"latitude\":{},\"longitude\":{},\"utc_offset\":{},\"elevation\":{}}},\"daily\":{{",
        a.config,
        a.days,
        a.start_day,
        if tracker { a.standby_mode } else { 0 },
        a.diffuse,
        therm_flag(a),
        num(p_standby),
        n_steps,
        num(wall.elapsed().as_secs_f64()),
        num(site[0]),
        num(site[1]),
        num(site[2]),
        num(elevation),
    )
    .map_err(|err| err.to_string())?;
    let mut fields: Vec<String> = PLANT_TOTALS
        .iter()
        .enumerate()
        .map(|(i, n)| format!("\"{n}\":{}", col(&|d| d.0.plant[i])))
        .collect();
    fields.push(format!(
        "\"switches\":{}",
        col(&|d| f64::from(d.0.switches))
    ));
    fields.push(format!("\"mode2_time\":{}", col(&|d| d.1.mode2_s)));
    fields.push(format!("\"I_eff_peak\":{}", col(&|d| d.1.i_eff_peak)));
    fields.push(format!("\"H_dni\":{}", col(&|d| d.1.h_dni)));
    fields.push(format!("\"H_dhi\":{}", col(&|d| d.1.h_dhi)));
    fields.push(format!("\"H_beam_av\":{}", col(&|d| d.1.h_beam_av)));
    fields.push(format!("\"xi_max\":{}", col(&|d| d.1.xi_max)));
    if thermal.is_some() {
        for (i, n) in THERMAL_TOTALS.iter().enumerate() {
            fields.push(format!("\"{n}\":{}", col(&|d| d.0.thermal[i])));
        }
        fields.push(format!("\"T_peak\":{}", col(&|d| d.1.t_peak)));
        fields.push(format!(
            "\"f_T_mean\":{}",
            col(&|d| d.1.f_t_sum / DAY as f64)
        ));
    }
    out.push_str(&fields.join(","));
    out.push_str("},\"weeks\":[");
    let weeks: Vec<String> = weeks
        .iter()
        .map(|(d, rows)| {
            let cols: Vec<String> = TRAJ
                .iter()
                .enumerate()
                .map(|(j, n)| format!("\"{n}\":{}", list(rows.iter().map(|r| r[j]))))
                .collect();
            format!("{{\"start_day\":{d},{}}}", cols.join(","))
        })
        .collect();
    out.push_str(&weeks.join(","));
    out.push_str("]}");
    Ok(out)
}

fn therm_flag(a: &Args) -> bool {
    a.thermal.is_some()
}
