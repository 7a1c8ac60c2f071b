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
//! Each second steps the system by the coupling table (`cosim::coupling`,
//! `BpvSystemWeather` or with `--thermal` `BpvSystemThermal`, without the controller
//! for Baseline A): the controller takes the plant's outputs at t (`I_av`, `beta`,
//! `sun_zenith`, `I_dif` ← `I_dif_av`) and steps [t, t+1); then the plant takes the
//! weather at t (`dni_in`, `dhi_in`; `dhi_in` = 0 with `--no-diffuse`), [thermal `f_T`
//! at t → `bio_scale`] and the new `u_cmd`, [the thermal model takes the plant's
//! `I_eff` and the weather's `t_amb`, `wind_speed` at t]; thermal, plant and weather
//! step.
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
//! `--progress` prints `day K/N` to stderr after each day. Floats are printed in their
//! shortest round-trip form, a non-finite one as `null`.
#![forbid(unsafe_code)]

mod args;
mod output;
mod setup;

use std::time::Instant;

use cosim::engine::Coupled;
use cosim::{Result, coupling, fmi_err as e};
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};

use args::Args;
use setup::{Fmus, get1};

const DAY: u64 = 86_400;

/// Longest night step (s): an hour, so the zenith test at its start covers it.
const MAX_LONG: u64 = 3600;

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

/// The plant outputs the master reads, in this order.
const PLANT_READS: [&str; 7] = [
    "I_av",
    "beta",
    "sun_zenith",
    "I_dif_av",
    "I_eff",
    "xi",
    "omega",
];

fn main() {
    match Args::parse_checked().and_then(|a| simulate(&a)) {
        Ok(json) => println!("{json}"),
        Err(err) => {
            eprintln!("year: {err}");
            std::process::exit(1);
        }
    }
}

fn simulate(a: &Args) -> Result<String> {
    let wall = Instant::now();
    let fmus = Fmus::load(a)?;
    let mut year = Year::new(a, &fmus)?;
    let mut k = 0;
    while k < year.n_steps {
        k += year.step(k)?;
        if k.is_multiple_of(DAY) {
            let now = year.totals()?;
            year.days.close(now);
        }
    }
    year.run.terminate()?;
    Ok(output::json(&year, wall.elapsed().as_secs_f64()))
}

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
    fn new(a: &Args) -> Self {
        Self {
            daily: Vec::with_capacity(a.days as usize),
            prev: Totals::default(),
            acc: DayAcc::new(),
            total: a.days,
            progress: a.progress,
        }
    }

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

/// The controller's element, the index of u_cmd in its outputs, and the references of
/// mode and switches.
#[derive(Clone, Copy)]
struct Ctrl {
    k: usize,
    u: usize,
    mode: u32,
    switches: u32,
}

impl Ctrl {
    fn new(run: &mut Coupled, c: &cosim::Fmu, k: usize) -> Result<Self> {
        Ok(Self {
            k,
            u: run.observe(k, &["u_cmd"])?[0],
            mode: c.vr("mode")?,
            switches: c.vr("switches")?,
        })
    }
}

/// The thermal model's element and the indices of T and f_T in its outputs.
#[derive(Clone, Copy)]
struct Therm {
    k: usize,
    t: usize,
    f_t: usize,
}

/// A year run under way.
struct Year<'a> {
    a: &'a Args,
    run: Coupled<'a>,
    start: f64,
    n_steps: u64,
    /// Elements: weather and plant, and the indices of what the master reads.
    w: usize,
    w_out: [usize; 2],
    /// References of the weather's dni and dhi, and of the plant's t_moving.
    w_vrs: [u32; 2],
    t_moving_vr: u32,
    p: usize,
    p_out: [usize; 7],
    ctrl: Option<Ctrl>,
    therm: Option<Therm>,
    p_tot: Vec<u32>,
    t_tot: Vec<u32>,
    /// The controller's u_cmd and mode as last sampled (0 and Mode I before the first).
    u: f64,
    mode: i32,
    site: setup::Site,
    p_standby: f64,
    beta_max: f64,
    deadband: f64,
    /// Long night steps are allowed.
    long_ok: bool,
    long_steps: u64,
    long_s: u64,
    days: Days,
    weeks: Vec<(u64, Vec<[f64; 10]>)>,
}

impl<'a> Year<'a> {
    /// Every FMU initialised, in the system's order, each with its inputs from those
    /// before it (the coupling table), and the references the master reads.
    fn new(a: &'a Args, fmus: &'a Fmus) -> Result<Self> {
        let start = (a.start_day * DAY) as f64;
        let window = (start, ((a.start_day + a.days) * DAY) as f64);
        let system = if fmus.thermal.is_some() {
            &coupling::THERMAL
        } else {
            &coupling::WEATHER
        };
        let mut run = Coupled::new(system, &fmus.present());
        let site = setup::weather(a, fmus, &mut run, window)?;
        let w = 0;
        let w_out = run.observe(w, &["dni", "dhi"])?;
        if a.no_diffuse {
            run.pin(w, "dhi", 0.0)?;
        }
        let p = setup::plant(a, fmus, &mut run, window, &site.0)?;
        let p_out = run.observe(p, &PLANT_READS)?;
        let p_standby = get1(&fmus.plant, run.instance(p), "mech.P_standby")?;
        let beta_max = get1(&fmus.plant, run.instance(p), "linkage.beta_max")?;
        let (mut ctrl, mut deadband) = (None, 0.0);
        if let Some(c) = &fmus.controller {
            let k = setup::controller(a, c, &mut run, window, (&fmus.plant, p))?;
            deadband = get1(c, run.instance(k), "deadband")?;
            ctrl = Some(Ctrl::new(&mut run, c, k)?);
        }
        let mut therm = None;
        if let Some(th) = &fmus.thermal {
            let k = setup::thermal(a, th, &mut run, window)?;
            let out = run.observe(k, &["T", "f_T"])?;
            therm = Some(Therm {
                k,
                t: out[0],
                f_t: out[1],
            });
        }
        run.start()?;
        let vrs = |f: &cosim::Fmu, names: &[&str]| -> Result<Vec<u32>> {
            names.iter().map(|n| f.vr(n)).collect()
        };
        // Long night steps need a light-free sensor and no thermal model (whose inputs
        // t_amb and wind_speed change every second).
        let long_ok = !a.no_long_steps
            && therm.is_none()
            && !a.overrides("plant").any(|(n, _)| n.starts_with("sensor."));
        let mut year = Self {
            a,
            run,
            start,
            n_steps: a.days * DAY,
            w,
            w_out: [w_out[0], w_out[1]],
            w_vrs: [fmus.weather.vr("dni")?, fmus.weather.vr("dhi")?],
            t_moving_vr: fmus.plant.vr("t_moving")?,
            p,
            p_out: p_out.try_into().map_err(|_| "seven plant reads")?,
            ctrl,
            therm,
            p_tot: vrs(&fmus.plant, &PLANT_TOTALS)?,
            t_tot: fmus
                .thermal
                .as_ref()
                .map_or(Ok(vec![]), |th| vrs(th, &THERMAL_TOTALS))?,
            u: 0.0,
            mode: 1,
            site,
            p_standby,
            beta_max,
            deadband,
            long_ok,
            long_steps: 0,
            long_s: 0,
            days: Days::new(a),
            weeks: a.weeks.iter().map(|&d| (d, vec![])).collect(),
        };
        year.days.prev = year.totals()?;
        Ok(year)
    }

    /// The running totals now.
    fn totals(&mut self) -> Result<Totals> {
        let mut t = Totals::default();
        self.run
            .instance(self.p)
            .get_real(&self.p_tot, &mut t.plant)
            .map_err(e("plant totals"))?;
        if let Some(c) = self.ctrl {
            let mut s = [0];
            self.run
                .instance(c.k)
                .get_integer(&[c.switches], &mut s)
                .map_err(e("switches"))?;
            t.switches = s[0];
        }
        if let Some(th) = self.therm {
            self.run
                .instance(th.k)
                .get_real(&self.t_tot, &mut t.thermal)
                .map_err(e("thermal totals"))?;
        }
        Ok(t)
    }

    /// The step from second `k`: one second, or a long night step; returns its length.
    fn step(&mut self, k: u64) -> Result<u64> {
        let t = self.start + k as f64;
        let w = self.run.outputs(self.w)?;
        let dark = w[self.w_out[0]] == 0.0 && w[self.w_out[1]] == 0.0;
        if self.long_ok
            && dark
            && !self.in_week(k)
            && let Some(held) = self.resting()?
        {
            let limit = MAX_LONG.min(DAY - k % DAY).min(self.n_steps - k);
            return self.night(t, limit, held);
        }
        self.second(k, t)?;
        Ok(1)
    }

    /// Whether a night step from `k` could reach a recorded week.
    fn in_week(&self, k: u64) -> bool {
        self.a
            .weeks
            .iter()
            .any(|&d| k + MAX_LONG >= d * DAY && k < (d + 7) * DAY)
    }

    /// With no light on the sensor now: whether the plant rests for a night step, and
    /// if so whether a tracker is held by its deadband short of the stop.
    fn resting(&mut self) -> Result<Option<bool>> {
        let [i_av, beta, zenith, i_dif, _, _, omega] = self.p_out;
        let po = self.run.outputs(self.p)?;
        // A tracker resting on its upper stop in Mode I with the sun so far below that
        // β_ref stays clamped to beta_max for the whole step (the zenith moves at most
        // 15 degrees an hour). With a deadband the axis may rest short of the stop:
        // β_ref (clamped to beta_max) is then within the deadband of β, so every sample
        // holds u = 0 and the integral, and the stuck axis stays where it is.
        let held =
            self.u == 0.0 && po[omega] == 0.0 && (self.beta_max - po[beta]).abs() < self.deadband;
        let parked = po[beta] == self.beta_max || held;
        let tracker = self.a.tracker();
        let resting = !tracker
            || (parked
                && self.mode == 1
                && po[zenith] >= 90.0
                && po[zenith] >= self.beta_max + 16.0);
        Ok((po[i_av] == 0.0 && po[i_dif] == 0.0 && resting).then_some(held))
    }

    /// A long night step from t: the weather steps on each second while it stays dark,
    /// then the controller and the plant take one step over those seconds (the plant's
    /// weather inputs held as they were).
    fn night(&mut self, t: f64, limit: u64, held: bool) -> Result<u64> {
        let (w, p, beta) = (self.w, self.p, self.p_out[1]);
        let n = dark_seconds(
            self.run.instance(w),
            self.w_vrs,
            t,
            limit,
            !self.a.no_diffuse,
        )?;
        self.run.stepped(w);
        let dt = n as f64;
        let (moved0, beta0) = (self.t_moving()?, self.run.outputs(p)?[beta]);
        if let Some(c) = self.ctrl {
            self.run.set_inputs(c.k, None)?;
            self.run.step(c.k, t, dt)?;
            self.sampled(c)?;
            self.run.set_inputs(p, Some(c.k))?;
        }
        self.run.step(p, t, dt)?;
        // The step is exact only if the axis never left the stop: then the controller
        // saw at every sample what it was given at t.
        if self.a.tracker()
            && (self.run.outputs(p)?[beta] != beta0
                || self.t_moving()? != moved0
                || self.mode != 1
                || (held && self.u != 0.0))
        {
            return Err(format!(
                "the night step [{t}, {}) is not exact: the axis moved; rerun with --no-long-steps",
                t + dt
            ));
        }
        self.long_steps += 1;
        self.long_s += n;
        Ok(n)
    }

    fn t_moving(&mut self) -> Result<f64> {
        let mut v = [0.0];
        self.run
            .instance(self.p)
            .get_real(&[self.t_moving_vr], &mut v)
            .map_err(e("t_moving"))?;
        Ok(v[0])
    }

    /// The controller's u_cmd and mode after its sample.
    fn sampled(&mut self, c: Ctrl) -> Result<()> {
        let mut mode = [0];
        self.run
            .instance(c.k)
            .get_integer(&[c.mode], &mut mode)
            .map_err(e("controller mode"))?;
        self.mode = mode[0];
        self.u = self.run.outputs(c.k)?[c.u];
        Ok(())
    }

    /// One second from t, stage by stage, recording the values at t before the last
    /// stage steps.
    fn second(&mut self, k: u64, t: f64) -> Result<()> {
        let n = self.run.stages().len();
        for s in 0..n {
            self.run.set_stage_inputs(s)?;
            if s + 1 == n {
                self.record(k, t)?;
            }
            self.run.step_stage(s, t, 1.0)?;
            if let Some(c) = self.ctrl.filter(|c| self.run.stages()[s].contains(&c.k)) {
                self.sampled(c)?;
                if self.mode == 2 {
                    self.days.acc.mode2_s += 1.0;
                }
            }
        }
        Ok(())
    }

    /// The day's figures and the week rows from the values at t.
    fn record(&mut self, k: u64, t: f64) -> Result<()> {
        let w = self.run.outputs(self.w)?;
        let (dni, dhi) = (w[self.w_out[0]], w[self.w_out[1]]);
        let tf = match self.therm {
            Some(th) => {
                let out = self.run.outputs(th.k)?;
                [out[th.t], out[th.f_t]]
            }
            None => [f64::NAN, 1.0],
        };
        let [i_av, beta, _, _, i_eff, xi, _] = self.p_out;
        let po = self.run.outputs(self.p)?;
        let (i_av, beta, i_eff, xi) = (po[i_av], po[beta], po[i_eff], po[xi]);
        let acc = &mut self.days.acc;
        if self.therm.is_some() {
            acc.t_peak = acc.t_peak.max(tf[0]);
            acc.f_t_sum += tf[1];
        }
        // Values at t: the day's peak of I_eff, the light sums (J/m², 1 s each).
        acc.i_eff_peak = acc.i_eff_peak.max(i_eff);
        acc.h_dni += dni;
        acc.h_dhi += dhi;
        acc.h_beam_av += xi * dni;
        acc.xi_max = acc.xi_max.max(xi);
        let (u, mode) = (self.u, f64::from(self.mode));
        for (d, rows) in &mut self.weeks {
            let k0 = *d * DAY;
            if k >= k0 && k < k0 + 7 * DAY && (k - k0).is_multiple_of(self.a.every) {
                rows.push([t, beta, mode, u, i_eff, i_av, dni, dhi, tf[0], tf[1]]);
            }
        }
        Ok(())
    }
}

/// Step the weather on, one second at a time as in an ordinary run, while it stays
/// dark (dni = 0 and, unless diffuse light is off, dhi = 0), at most `limit` seconds
/// from `t`, where it is dark. Returns the number of dark seconds from t: the weather
/// is then at their end.
fn dark_seconds(
    wi: &mut InstanceCS,
    dni_dhi: [u32; 2],
    t: f64,
    limit: u64,
    diffuse: bool,
) -> Result<u64> {
    let (mut n, mut w) = (0, [0.0; 2]);
    while n < limit {
        wi.do_step(t + n as f64, 1.0, true)
            .map_err(|err| format!("weather step at t = {}: {err}", t + n as f64))?;
        wi.get_real(&dni_dhi, &mut w).map_err(e("weather get"))?;
        n += 1;
        if w[0] != 0.0 || (diffuse && w[1] != 0.0) {
            break;
        }
    }
    Ok(n)
}
