//! A second, independent FMI 2.0 master: the packaged FMUs loaded and co-simulated
//! through the `fmi` crate's importer (rust-fmi), the way a Rust user would.
//!
//! Gauss–Seidel at a 1 s communication step (MODEL.md section 8): set the
//! controller's inputs from the plant, step the controller, set the plant's `u_cmd`,
//! step the plant (optionally in `plant_substeps` slices).
#![deny(missing_docs)]

use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiImport;

/// The repository's `target/fmu` directory (or `$CARGO_TARGET_DIR/fmu`).
pub fn fmu_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    target.join("fmu")
}

/// An unpacked FMU.
pub struct Fmu {
    import: Fmi2Import,
}

/// Errors are reported as text: this is a test and benchmark master.
pub type Result<T> = std::result::Result<T, String>;

fn e(what: &str) -> impl Fn(fmi::fmi2::Fmi2Error) -> String + '_ {
    move |err| format!("{what}: {err}")
}

impl Fmu {
    /// Load `target/fmu/<name>.fmu`.
    pub fn load(name: &str) -> Result<Self> {
        let path = fmu_dir().join(format!("{name}.fmu"));
        let import = fmi::import::from_path::<Fmi2Import>(&path).map_err(|err| {
            format!(
                "{}: {err} (run `cargo run --release -p build-fmu`)",
                path.display()
            )
        })?;
        Ok(Self { import })
    }

    /// Load an FMU archive from any path.
    pub fn load_path(path: &Path) -> Result<Self> {
        let import = fmi::import::from_path::<Fmi2Import>(path)
            .map_err(|err| format!("{}: {err}", path.display()))?;
        Ok(Self { import })
    }

    /// The declared type of a variable by name.
    pub fn kind(&self, name: &str) -> Result<VarKind> {
        use fmi::fmi2::schema::ScalarVariableElement as E;
        let v = self
            .import
            .model_description()
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| format!("no variable {name:?}"))?;
        Ok(match v.elem {
            E::Real(_) => VarKind::Real,
            E::Integer(_) | E::Enumeration => VarKind::Integer,
            E::Boolean(_) => VarKind::Boolean,
            E::String => VarKind::String,
        })
    }

    /// Set a variable from text, converted to its declared type; the error names the
    /// variable and the value.
    pub fn set_text(&self, inst: &mut InstanceCS, name: &str, value: &str) -> Result<()> {
        let vr = [self.vr(name)?];
        let bad = |what: &str| format!("{name} = {value:?}: not {what}");
        let status = match self.kind(name)? {
            VarKind::Real => {
                let x: f64 = value.trim().parse().map_err(|_| bad("a number"))?;
                inst.set_real(&vr, &[x]).map(|_| ())
            }
            VarKind::Integer => {
                let x: i32 = value.trim().parse().map_err(|_| bad("an integer"))?;
                inst.set_integer(&vr, &[x]).map(|_| ())
            }
            VarKind::Boolean => {
                let x = match value.trim() {
                    "true" | "1" => true,
                    "false" | "0" => false,
                    _ => return Err(bad("a Boolean")),
                };
                inst.set_boolean(&vr, &[i32::from(x)]).map(|_| ())
            }
            VarKind::String => {
                let x = std::ffi::CString::new(value).map_err(|_| bad("a string without NUL"))?;
                inst.set_string(&vr, &[x])
            }
        };
        status.map_err(|err| format!("set {name} = {value}: {err}"))
    }

    /// Value reference of a variable by name.
    pub fn vr(&self, name: &str) -> Result<u32> {
        self.import
            .model_description()
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.value_reference)
            .ok_or_else(|| format!("no variable {name:?}"))
    }

    /// The GUID in the description.
    pub fn guid(&self) -> &str {
        &self.import.model_description().guid
    }

    /// A co-simulation instance with debug logging on (every call is traced to the
    /// `log` crate: what the black-box tests want to see), not yet set up.
    pub fn instantiate(&self, name: &str) -> Result<InstanceCS> {
        self.instantiate_logging(name, true)
    }

    /// A co-simulation instance with debug logging on or off, not yet set up. Off is
    /// what a production master uses: the FMU then formats no trace message per call
    /// (errors are reported either way).
    pub fn instantiate_logging(&self, name: &str, logging_on: bool) -> Result<InstanceCS> {
        self.import
            .instantiate_cs(name, false, logging_on)
            .map_err(|err| format!("instantiate {name}: {err}"))
    }
}

/// The FMI type of a variable, for setting it from text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarKind {
    /// fmi2Real.
    Real,
    /// fmi2Integer or an enumeration.
    Integer,
    /// fmi2Boolean.
    Boolean,
    /// fmi2String.
    String,
}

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
        let (p, c) = (self.plant, self.controller);
        let mut pi = p.instantiate_logging("plant", self.debug_logging)?;
        let mut ci = c.instantiate_logging("controller", self.debug_logging)?;
        let has_controller = self.config != Config::BaselineA;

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
        if has_controller {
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
        }

        let plant_out = [
            p.vr("I_av")?,
            p.vr("beta")?,
            p.vr("sun_zenith")?,
            p.vr("I_eff")?,
            p.vr("E_net")?,
        ];
        let c_in = [c.vr("I_av")?, c.vr("beta")?, c.vr("sun_zenith")?];
        let (u_vr, mode_vr) = (c.vr("u_cmd")?, c.vr("mode")?);
        let u_in = [p.vr("u_cmd")?];
        let mut out = [0.0; 5];
        let mut summary = Summary::default();
        let n = ((self.stop - self.start) / self.step).round() as u64;
        let h = self.step / f64::from(self.plant_substeps);
        pi.get_real(&plant_out, &mut out).map_err(e("plant get"))?;
        for k in 0..n {
            let t = self.start + k as f64 * self.step;
            let mut u = [0.0];
            if has_controller {
                ci.set_real(&c_in, &out[..3]).map_err(e("controller set"))?;
                ci.do_step(t, self.step, true)
                    .map_err(e("controller step"))?;
                ci.get_real(&[u_vr], &mut u).map_err(e("controller get"))?;
                let mut mode = [0];
                ci.get_integer(&[mode_vr], &mut mode)
                    .map_err(e("controller mode"))?;
                if mode[0] == 2 {
                    summary.mode2_s += self.step;
                }
                pi.set_real(&u_in, &u).map_err(e("plant set"))?;
            }
            for j in 0..self.plant_substeps {
                let tj = t + f64::from(j) * h;
                pi.do_step(tj, h, true).map_err(e("plant step"))?;
            }
            pi.get_real(&plant_out, &mut out).map_err(e("plant get"))?;
            summary.i_eff_peak = summary.i_eff_peak.max(out[3]);
            trace(t + self.step, out[1], u[0], out[4]);
            summary.steps += 1;
        }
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
        pi.get_real(&vrs, &mut v).map_err(e("plant energies"))?;
        [
            summary.e_net,
            summary.e_bio,
            summary.e_drive,
            summary.e_standby,
            summary.t_over,
            summary.t_moving,
        ] = v;
        if has_controller {
            let mut s = [0];
            ci.get_integer(&[c.vr("switches")?], &mut s)
                .map_err(e("switches"))?;
            summary.switches = s[0];
            ci.terminate().map_err(e("controller terminate"))?;
        }
        pi.terminate().map_err(e("plant terminate"))?;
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
