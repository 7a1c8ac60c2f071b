//! The year master's FMUs, instantiated and initialised in the system's order (weather,
//! plant, controller, thermal), each taking its connected inputs from those before it.

use std::ffi::CString;

use cosim::engine::Coupled;
use cosim::{Fmu, Result, fmi_err as e};
use fmi::fmi2::instance::{Common, InstanceCS};

use crate::args::Args;

/// The FMU archives of a run.
pub struct Fmus {
    pub plant: Fmu,
    pub weather: Fmu,
    pub controller: Option<Fmu>,
    pub thermal: Option<Fmu>,
}

impl Fmus {
    pub fn load(a: &Args) -> Result<Self> {
        let controller = match (&a.controller, a.tracker()) {
            (Some(p), true) => Some(Fmu::load_path(p)?),
            _ => None,
        };
        Ok(Self {
            plant: Fmu::load_path(&a.plant)?,
            weather: Fmu::load_path(&a.weather)?,
            controller,
            thermal: a.thermal.as_ref().map(|p| Fmu::load_path(p)).transpose()?,
        })
    }

    /// The elements of the run, in the system's order.
    pub fn present(&self) -> Vec<&'static str> {
        let mut v = vec!["weather", "plant"];
        if self.controller.is_some() {
            v.push("controller");
        }
        if self.thermal.is_some() {
            v.push("thermal");
        }
        v
    }
}

/// The site of the weather file: latitude, longitude, UTC offset, and the elevation.
pub type Site = ([f64; 3], f64);

pub const SITE_NAMES: [&str; 3] = ["site.latitude", "site.longitude", "site.utc_offset"];

fn vrs(f: &Fmu, names: &[&str]) -> Result<Vec<u32>> {
    names.iter().map(|n| f.vr(n)).collect()
}

pub fn get1(f: &Fmu, i: &mut InstanceCS, name: &str) -> Result<f64> {
    let mut v = [0.0];
    i.get_real(&[f.vr(name)?], &mut v).map_err(e(name))?;
    Ok(v[0])
}

/// An instance set up for the run's window, debug logging off.
fn instance(fmu: &Fmu, group: &str, (start, stop): (f64, f64)) -> Result<InstanceCS> {
    let mut inst = fmu.instantiate_logging(group, false)?;
    inst.setup_experiment(None, start, Some(stop))
        .map_err(|err| format!("{group} setup: {err}"))?;
    Ok(inst)
}

/// The weather FMU, initialised with the weather file: its header gives the site.
pub fn weather<'a>(
    a: &Args,
    fmus: &'a Fmus,
    run: &mut Coupled<'a>,
    window: (f64, f64),
) -> Result<Site> {
    let weather = &fmus.weather;
    let mut wi = instance(weather, "weather", window)?;
    let file = CString::new(a.weather_file.as_str())
        .map_err(|_| format!("weather file {:?}: contains NUL", a.weather_file))?;
    wi.set_string(&[weather.vr("file")?], &[file])
        .map_err(|err| format!("weather file = {:?}: {err}", a.weather_file))?;
    for (n, v) in a.overrides("weather") {
        weather.set_text(&mut wi, n, v)?;
    }
    Common::enter_initialization_mode(&mut wi).map_err(e("weather enter init"))?;
    Common::exit_initialization_mode(&mut wi)
        .map_err(|err| format!("weather file {:?}: {err}", a.weather_file))?;
    let mut site = [0.0; 3];
    wi.get_real(&vrs(weather, &SITE_NAMES)?, &mut site)
        .map_err(e("weather site"))?;
    let elevation = get1(weather, &mut wi, "site.elevation")?;
    run.add("weather", weather, wi);
    Ok((site, elevation))
}

/// The plant, at the weather file's site, with its inputs from the weather.
pub fn plant<'a>(
    a: &Args,
    fmus: &'a Fmus,
    run: &mut Coupled<'a>,
    window: (f64, f64),
    site: &[f64; 3],
) -> Result<usize> {
    let plant = &fmus.plant;
    let mut pi = instance(plant, "plant", window)?;
    for (name, value) in SITE_NAMES.iter().zip(site) {
        pi.set_real(&[plant.vr(name)?], &[*value])
            .map_err(|err| format!("plant {name} = {value}: {err}"))?;
    }
    let mut ints = vec![("site.day_of_year", 1), ("sky.source", 2)];
    if a.tracker() {
        ints.push(("mech.standby_mode", a.standby_mode));
    } else {
        // Baseline A: tilted at |latitude|, facing the equator (MODEL.md section 9).
        ints.push(("mount.type", 2));
        let azimuth = if site[0] >= 0.0 { 180.0 } else { 0.0 };
        pi.set_real(
            &vrs(plant, &["mount.fixed_tilt", "mount.fixed_azimuth"])?,
            &[site[0].abs(), azimuth],
        )
        .map_err(e("plant fixed mount"))?;
    }
    for (name, value) in ints {
        pi.set_integer(&[plant.vr(name)?], &[value])
            .map_err(|err| format!("plant {name} = {value}: {err}"))?;
    }
    for (n, v) in a.overrides("plant") {
        check_site(a, site, n, v)?;
        plant.set_text(&mut pi, n, v)?;
    }
    Common::enter_initialization_mode(&mut pi).map_err(e("plant enter init"))?;
    let p = run.add("plant", plant, pi);
    run.set_initial_inputs(p)?;
    Common::exit_initialization_mode(run.instance(p)).map_err(e("plant exit init"))?;
    Ok(p)
}

/// A `--set plant.site.*` must agree with the weather file.
fn check_site(a: &Args, site: &[f64; 3], n: &str, v: &str) -> Result<()> {
    let Some(k) = SITE_NAMES.iter().position(|s| *s == n) else {
        return Ok(());
    };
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
    Ok(())
}

/// The controller, its tilt clamps the plant's linkage limits, its inputs the plant's
/// outputs after initialisation.
pub fn controller<'a>(
    a: &Args,
    c: &'a Fmu,
    run: &mut Coupled<'a>,
    window: (f64, f64),
    (plant, p): (&Fmu, usize),
) -> Result<usize> {
    let mut ci = instance(c, "controller", window)?;
    let pi = run.instance(p);
    let lim = [
        get1(plant, pi, "linkage.beta_min")?,
        get1(plant, pi, "linkage.beta_max")?,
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
    for (n, v) in a.overrides("controller") {
        c.set_text(&mut ci, n, v)?;
    }
    Common::enter_initialization_mode(&mut ci).map_err(e("controller enter init"))?;
    let k = run.add("controller", c, ci);
    run.set_initial_inputs(k)?;
    Common::exit_initialization_mode(run.instance(k)).map_err(e("controller exit init"))?;
    Ok(k)
}

/// The thermal model, its inputs from the plant and the weather at the start.
pub fn thermal<'a>(
    a: &Args,
    th: &'a Fmu,
    run: &mut Coupled<'a>,
    window: (f64, f64),
) -> Result<usize> {
    let mut ti = instance(th, "thermal", window)?;
    for (n, v) in a.overrides("thermal") {
        th.set_text(&mut ti, n, v)?;
    }
    Common::enter_initialization_mode(&mut ti).map_err(e("thermal enter init"))?;
    let k = run.add("thermal", th, ti);
    run.set_initial_inputs(k)?;
    Common::exit_initialization_mode(run.instance(k)).map_err(e("thermal exit init"))?;
    Ok(k)
}
