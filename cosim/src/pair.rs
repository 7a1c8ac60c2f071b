//! The coupled design day of plant and controller (BpvSystem).

use fmi::fmi2::instance::{Common, InstanceCS};

use crate::coupling;
use crate::engine::Coupled;
use crate::fmu::e;
use crate::{Fmu, Result};

/// Parameters to set before initialisation: (variable, value).
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    /// Plant Real parameters.
    pub plant_real: Vec<(String, f64)>,
    /// Plant Integer/Enumeration parameters.
    pub plant_int: Vec<(String, i32)>,
    /// Controller Real parameters.
    pub controller_real: Vec<(String, f64)>,
    /// Controller Integer/Enumeration parameters.
    pub controller_int: Vec<(String, i32)>,
}

/// Which configuration of MODEL.md section 9.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Config {
    /// Fixed mount, no controller.
    BaselineA,
    /// Tracker with `strategy = tracking`.
    BaselineB,
    /// Tracker with `strategy = dual_mode`.
    DualMode,
}

/// End-of-run figures.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Summary {
    /// Net energy (J).
    pub e_net: f64,
    /// Biological energy (J).
    pub e_bio: f64,
    /// Driving energy (J).
    pub e_drive: f64,
    /// Standby energy (J).
    pub e_standby: f64,
    /// Time above I_sat (s).
    pub t_over: f64,
    /// Moving time (s).
    pub t_moving: f64,
    /// Mode switches.
    pub switches: i32,
    /// Time in Mode II (s).
    pub mode2_s: f64,
    /// Peak of I_eff (W/m²).
    pub i_eff_peak: f64,
    /// Communication steps taken.
    pub steps: u64,
}

/// A coupled run of the two FMUs.
pub struct Run<'a> {
    /// The plant FMU.
    pub plant: &'a Fmu,
    /// The controller FMU.
    pub controller: &'a Fmu,
    /// Start time (s).
    pub start: f64,
    /// Stop time (s).
    pub stop: f64,
    /// Communication step (s).
    pub step: f64,
    /// Plant doSteps per communication step.
    pub plant_substeps: u32,
    /// Configuration.
    pub config: Config,
    /// Parameter overrides.
    pub overrides: Overrides,
    /// Instantiate with debug logging on (`loggingOn`): the FMUs then trace every call
    /// to the master's logger, which costs about a microsecond per call (message
    /// formatting in the FMU and in the `fmi` crate's C logger shim). Off by default, as
    /// in any production master; errors are logged either way.
    pub debug_logging: bool,
}

impl<'a> Run<'a> {
    /// The nominal design day (21 June, 08:00–18:00) at 1 s.
    pub fn design_day(plant: &'a Fmu, controller: &'a Fmu, config: Config) -> Self {
        Self {
            plant,
            controller,
            start: 28800.0,
            stop: 64800.0,
            step: 1.0,
            plant_substeps: 1,
            config,
            overrides: Overrides::default(),
            debug_logging: false,
        }
    }

    /// Run it; `trace` receives (t, beta, u_cmd, E_net) after every communication step.
    pub fn simulate(&self, mut trace: impl FnMut(f64, f64, f64, f64)) -> Result<Summary> {
        let has_controller = self.config != Config::BaselineA;
        let present: &[&'static str] = if has_controller {
            &["plant", "controller"]
        } else {
            &["plant"]
        };
        let mut run = Coupled::new(&coupling::PAIR, present);
        let lim = self.setup_plant(&mut run)?;
        let ctrl = if has_controller {
            Some(self.setup_controller(&mut run, lim)?)
        } else {
            None
        };
        let p = 0;
        run.set_substeps(p, self.plant_substeps);
        // What the master reads from the plant after each step, in one call.
        let po = run.observe(p, &["I_av", "beta", "sun_zenith", "I_eff", "E_net"])?;
        run.start()?;
        let mut summary = Summary::default();
        let n = ((self.stop - self.start) / self.step).round() as u64;
        for k in 0..n {
            let t = self.start + k as f64 * self.step;
            for s in 0..run.stages().len() {
                run.set_stage_inputs(s)?;
                run.step_stage(s, t, self.step)?;
                if let Some((c, _, mode_vr)) = ctrl.filter(|(c, ..)| run.stages()[s].contains(c)) {
                    let mut mode = [0];
                    run.instance(c)
                        .get_integer(&[mode_vr], &mut mode)
                        .map_err(e("controller mode"))?;
                    if mode[0] == 2 {
                        summary.mode2_s += self.step;
                    }
                }
            }
            let u = ctrl.map_or(0.0, |(c, u, _)| run.last_outputs(c)[u]);
            let out = run.outputs(p)?;
            summary.i_eff_peak = summary.i_eff_peak.max(out[po[3]]);
            trace(t + self.step, out[po[1]], u, out[po[4]]);
            summary.steps += 1;
        }
        self.finish(&mut run, ctrl.map(|(c, ..)| c), summary)
    }

    /// The plant, initialised; returns its linkage limits (beta_min, beta_max).
    fn setup_plant(&self, run: &mut Coupled<'a>) -> Result<[f64; 2]> {
        let p = self.plant;
        let mut pi = p.instantiate_logging("plant", self.debug_logging)?;
        pi.setup_experiment(None, self.start, Some(self.stop))
            .map_err(e("plant setup"))?;
        let mut plant_int: Vec<(String, i32)> = self.overrides.plant_int.clone();
        if self.config == Config::BaselineA {
            plant_int.push(("mount.type".into(), 2));
        }
        set_all(p, &mut pi, &self.overrides.plant_real, &plant_int)?;
        Common::enter_initialization_mode(&mut pi).map_err(e("plant enter init"))?;
        Common::exit_initialization_mode(&mut pi).map_err(e("plant exit init"))?;
        let limits = [p.vr("linkage.beta_min")?, p.vr("linkage.beta_max")?];
        let mut lim = [0.0; 2];
        pi.get_real(&limits, &mut lim).map_err(e("plant limits"))?;
        run.add("plant", p, pi);
        Ok(lim)
    }

    /// The controller, initialised with the plant's limits `lim` (its inputs at their
    /// start values): (element, index of u_cmd in its outputs, mode's reference).
    fn setup_controller(
        &self,
        run: &mut Coupled<'a>,
        lim: [f64; 2],
    ) -> Result<(usize, usize, u32)> {
        let c = self.controller;
        let mut ci = c.instantiate_logging("controller", self.debug_logging)?;
        ci.setup_experiment(None, self.start, Some(self.stop))
            .map_err(e("controller setup"))?;
        let strategy = if self.config == Config::BaselineB {
            2
        } else {
            1
        };
        let mut creal = self.overrides.controller_real.clone();
        creal.push(("beta_min".into(), lim[0]));
        creal.push(("beta_max".into(), lim[1]));
        let mut cint = self.overrides.controller_int.clone();
        cint.push(("strategy".into(), strategy));
        set_all(c, &mut ci, &creal, &cint)?;
        Common::enter_initialization_mode(&mut ci).map_err(e("controller enter init"))?;
        Common::exit_initialization_mode(&mut ci).map_err(e("controller exit init"))?;
        let k = run.add("controller", c, ci);
        let u = run.observe(k, &["u_cmd"])?[0];
        Ok((k, u, c.vr("mode")?))
    }

    /// The end-of-run totals, and fmi2Terminate.
    fn finish(
        &self,
        run: &mut Coupled<'a>,
        ctrl: Option<usize>,
        mut summary: Summary,
    ) -> Result<Summary> {
        let p = self.plant;
        let names = [
            "E_net",
            "E_bio",
            "E_drive",
            "E_standby",
            "t_over",
            "t_moving",
        ];
        let vrs: Vec<u32> = names.iter().map(|n| p.vr(n)).collect::<Result<_>>()?;
        let mut v = [0.0; 6];
        run.instance(0)
            .get_real(&vrs, &mut v)
            .map_err(e("plant energies"))?;
        [
            summary.e_net,
            summary.e_bio,
            summary.e_drive,
            summary.e_standby,
            summary.t_over,
            summary.t_moving,
        ] = v;
        if let Some(c) = ctrl {
            let mut s = [0];
            run.instance(c)
                .get_integer(&[self.controller.vr("switches")?], &mut s)
                .map_err(e("switches"))?;
            summary.switches = s[0];
        }
        run.terminate()?;
        Ok(summary)
    }
}

fn set_all(
    fmu: &Fmu,
    inst: &mut InstanceCS,
    reals: &[(String, f64)],
    ints: &[(String, i32)],
) -> Result<()> {
    for (name, value) in reals {
        inst.set_real(&[fmu.vr(name)?], &[*value])
            .map_err(|err| format!("set {name} = {value}: {err}"))?;
    }
    for (name, value) in ints {
        inst.set_integer(&[fmu.vr(name)?], &[*value])
            .map_err(|err| format!("set {name} = {value}: {err}"))?;
    }
    Ok(())
}
