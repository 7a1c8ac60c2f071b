//! An FMU archive loaded through the `fmi` crate, and its variables by name.

use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{Common, InstanceCS};
use fmi::traits::FmiImport;

/// The repository's `target/fmu` directory (or `$CARGO_TARGET_DIR/fmu`).
pub fn fmu_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"));
    target.join("fmu")
}

/// An unpacked FMU.
pub struct Fmu {
    import: Fmi2Import,
}

/// Errors are reported as text: this is a test and benchmark master.
pub type Result<T> = std::result::Result<T, String>;

/// An FMI error as text, prefixed with what was being done.
pub fn fmi_err(what: &str) -> impl Fn(fmi::fmi2::Fmi2Error) -> String + '_ {
    move |err| format!("{what}: {err}")
}

pub(crate) use fmi_err as e;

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
