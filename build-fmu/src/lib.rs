//! Packaging of the project's FMUs: which models, their archives, documentation and
//! the SSP system description. The binary (`main.rs`) builds and writes them.
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod docs;
pub mod ssp;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use model_description::ModelDescription;

/// One FMU of the project.
pub struct Fmu {
    /// The Cargo package that builds the shared library.
    pub crate_name: &'static str,
    /// The generated description.
    pub description: ModelDescription,
    /// HTML fragment with the model's equations and coupling notes.
    pub documentation: &'static str,
}

impl Fmu {
    /// BpvPlant.
    pub fn plant() -> Self {
        Self {
            crate_name: "fmu-plant",
            description: fmu_export::model_description::<fmu_plant::Plant>(),
            documentation: include_str!("../../fmu-plant/doc/model.html"),
        }
    }

    /// BpvController.
    pub fn controller() -> Self {
        Self {
            crate_name: "fmu-controller",
            description: fmu_export::model_description::<fmu_controller::Controller>(),
            documentation: include_str!("../../fmu-controller/doc/model.html"),
        }
    }

    /// BpvThermal.
    pub fn thermal() -> Self {
        Self {
            crate_name: "fmu-thermal",
            description: fmu_export::model_description::<fmu_thermal::Thermal>(),
            documentation: include_str!("../../fmu-thermal/doc/model.html"),
        }
    }

    /// BpvWeather.
    pub fn weather() -> Self {
        Self {
            crate_name: "fmu-weather",
            description: fmu_export::model_description::<fmu_weather::BpvWeather>(),
            documentation: include_str!("../../fmu-weather/doc/model.html"),
        }
    }

    /// `modelIdentifier`.
    pub fn model_identifier(&self) -> &str {
        &self.description.co_simulation.model_identifier
    }
}

/// A binary platform of FMI 2.0 that the packager builds for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform {
    /// The folder under `binaries/` (FMI 2.0 §2.3).
    pub fmi_name: &'static str,
    /// The Rust target triple; `None` is the host, built without `--target`.
    pub rust_target: Option<&'static str>,
    /// File-name prefix of a cdylib on that target.
    pub lib_prefix: &'static str,
    /// File-name extension of a shared library on that target.
    pub extension: &'static str,
    /// Extra `rustc` arguments for the final link of the cdylib.
    pub link_args: &'static [&'static str],
}

/// 64-bit GNU/Linux, the host.
pub const LINUX64: Platform = Platform {
    fmi_name: "linux64",
    rust_target: None,
    lib_prefix: "lib",
    extension: "so",
    link_args: &[],
};

/// 64-bit Windows, cross-compiled with MinGW-w64.
pub const WIN64: Platform = Platform {
    fmi_name: "win64",
    rust_target: Some(WIN64_TARGET),
    lib_prefix: "",
    extension: "dll",
    // GNU ld writes the link time into the PE header unless told not to, and the
    // same sources must give the same archive.
    link_args: &["-C", "link-arg=-Wl,--no-insert-timestamp"],
};

/// The Rust target of the win64 binaries: the GNU ABI, so that the MinGW-w64 linker
/// of a Linux distribution links them (no MSVC needed).
pub const WIN64_TARGET: &str = "x86_64-pc-windows-gnu";

/// The linker Rust uses for [`WIN64_TARGET`] when cross-compiling, unless
/// `CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER` names another.
pub const WIN64_LINKER: &str = "x86_64-w64-mingw32-gcc";

/// Written into `target/fmu/` with the reason when the FMUs carry no win64 binaries,
/// removed when they do, so that tests can skip with that reason instead of failing.
pub const WIN64_SKIP_FILE: &str = "win64-skipped.txt";

impl Platform {
    /// Path of the model's binary inside the FMU archive.
    pub fn archive_path(&self, model_identifier: &str) -> String {
        format!(
            "binaries/{}/{model_identifier}.{}",
            self.fmi_name, self.extension
        )
    }

    /// Where `cargo rustc --release [--target]` leaves the cdylib of `crate_name`.
    pub fn cargo_output(&self, target_dir: &Path, crate_name: &str) -> PathBuf {
        let mut dir = target_dir.to_path_buf();
        if let Some(triple) = self.rust_target {
            dir.push(triple);
        }
        dir.join("release").join(format!(
            "{}{}.{}",
            self.lib_prefix,
            crate_name.replace('-', "_"),
            self.extension
        ))
    }
}

/// Why the win64 binaries cannot be built here, or `None` when they can: the
/// windows-gnu standard library must be installed for this very `rustc` (rustup
/// installs the matching one; a std of another compiler version is unusable) and the
/// MinGW-w64 linker must be on `PATH`.
pub fn win64_unavailable() -> Option<String> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let libdir = Command::new(&rustc)
        .args(["--print", "target-libdir", "--target", WIN64_TARGET])
        .output();
    let libdir = match libdir {
        Ok(out) if out.status.success() => {
            PathBuf::from(String::from_utf8_lossy(&out.stdout).trim())
        }
        Ok(out) => {
            return Some(format!(
                "`{rustc}` does not know the target {WIN64_TARGET}: {}",
                String::from_utf8_lossy(&out.stderr).trim()
            ));
        }
        Err(e) => return Some(format!("cannot run `{rustc}`: {e}")),
    };
    if let Some(reason) = missing_std(&libdir) {
        return Some(reason);
    }
    let linker_var = "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER";
    let linker = std::env::var(linker_var).unwrap_or_else(|_| WIN64_LINKER.into());
    let path = std::env::var_os("PATH").unwrap_or_default();
    if find_program(&linker, &path).is_none() {
        return Some(format!(
            "the MinGW-w64 linker `{linker}` is not on PATH \
             (Debian package gcc-mingw-w64-x86-64, installed by `make deps`)"
        ));
    }
    None
}

/// `None` when `libdir` (rustc's target-libdir for [`WIN64_TARGET`]) holds the
/// standard library, else the reason, with how to get it.
pub fn missing_std(libdir: &Path) -> Option<String> {
    let has_std = std::fs::read_dir(libdir).is_ok_and(|entries| {
        entries.flatten().any(|e| {
            let name = e.file_name();
            let name = name.to_string_lossy();
            name.starts_with("libstd-") && name.ends_with(".rlib")
        })
    });
    (!has_std).then(|| {
        format!(
            "the Rust standard library for {WIN64_TARGET} is not installed for this rustc \
             (no libstd in {}; `rustup target add {WIN64_TARGET}` downloads it from the Rust \
             distribution server)",
            libdir.display()
        )
    })
}

/// The first file named `name` in the directories of `path` (a `PATH`
/// value), or `name` itself when it contains a `/`.
pub fn find_program(name: &str, path: &std::ffi::OsStr) -> Option<PathBuf> {
    let is_file = |p: &Path| p.is_file();
    if name.contains('/') {
        let p = PathBuf::from(name);
        return is_file(&p).then_some(p);
    }
    std::env::split_paths(path)
        .map(|dir| dir.join(name))
        .find(|p| is_file(p))
}

/// Write a zip archive with `/` separators, deflate, and fixed timestamps so that the
/// same inputs give the same bytes.
pub fn write_zip(path: &Path, files: &[(String, Vec<u8>)]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let file = std::fs::File::create(path).map_err(|e| err(&e))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, data) in files {
        zip.start_file(name.as_str(), options)
            .map_err(|e| err(&e))?;
        zip.write_all(data).map_err(|e| err(&e))?;
    }
    zip.finish().map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh, empty directory of this test's own.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("build-fmu-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn archive_and_cargo_paths_per_platform() {
        assert_eq!(
            LINUX64.archive_path("BpvPlant"),
            "binaries/linux64/BpvPlant.so"
        );
        assert_eq!(
            WIN64.archive_path("BpvPlant"),
            "binaries/win64/BpvPlant.dll"
        );
        let t = Path::new("/t");
        assert_eq!(
            LINUX64.cargo_output(t, "fmu-plant"),
            Path::new("/t/release/libfmu_plant.so")
        );
        assert_eq!(
            WIN64.cargo_output(t, "fmu-plant"),
            Path::new("/t/x86_64-pc-windows-gnu/release/fmu_plant.dll")
        );
    }

    #[test]
    fn a_libdir_without_std_gives_the_reason_and_the_remedy() {
        let dir = scratch("nostd");
        std::fs::write(dir.join("libcore-0123.rlib"), b"").unwrap();
        let reason = missing_std(&dir).expect("no libstd there");
        assert!(reason.contains(WIN64_TARGET), "{reason}");
        assert!(reason.contains(&dir.display().to_string()), "{reason}");
        assert!(
            reason.contains("rustup target add x86_64-pc-windows-gnu"),
            "{reason}"
        );
        assert!(!reason.contains('\n'), "one line: {reason}");
        assert!(missing_std(&dir.join("absent")).is_some());
        std::fs::write(dir.join("libstd-0123.rlib"), b"").unwrap();
        assert_eq!(missing_std(&dir), None);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn programs_are_found_on_the_given_path_only() {
        let dir = scratch("path");
        let exe = dir.join("x86_64-w64-mingw32-gcc");
        std::fs::write(&exe, b"").unwrap();
        let path = std::env::join_paths([dir.join("empty"), dir.clone()]).unwrap();
        assert_eq!(find_program(WIN64_LINKER, &path), Some(exe.clone()));
        assert_eq!(find_program("no-such-linker", &path), None);
        assert_eq!(find_program(WIN64_LINKER, std::ffi::OsStr::new("")), None);
        assert_eq!(
            find_program(exe.to_str().unwrap(), std::ffi::OsStr::new("")),
            Some(exe)
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
