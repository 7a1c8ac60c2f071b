//! Packaging of the project's FMUs: which models, their archives, documentation and
//! the SSP system description. The binary (`main.rs`) builds and writes them.
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod docs;
pub mod reference;
pub mod ssp;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use model_description::ModelDescription;

/// Escape text for XML and HTML (attribute values and content).
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// One FMU of the project.
pub struct Fmu {
    /// The Cargo package that builds the shared library.
    pub crate_name: &'static str,
    /// The generated description.
    pub description: ModelDescription,
    /// The FMI 3.0 description of the same model, for its FMI 3.0 archive.
    pub description3: model_description::fmi3::ModelDescription,
    /// HTML fragment with the model's equations and coupling notes.
    pub documentation: &'static str,
}

impl Fmu {
    /// BpvPlant.
    pub fn plant() -> Self {
        Self {
            crate_name: "fmu-plant",
            description: fmu_export::model_description::<fmu_plant::Plant>(),
            description3: fmu_export::fmi3::model_description::<fmu_plant::Plant>(),
            documentation: include_str!("../../fmu-plant/doc/model.html"),
        }
    }

    /// BpvController.
    pub fn controller() -> Self {
        Self {
            crate_name: "fmu-controller",
            description: fmu_export::model_description::<fmu_controller::Controller>(),
            description3: fmu_export::fmi3::model_description::<fmu_controller::Controller>(),
            documentation: include_str!("../../fmu-controller/doc/model.html"),
        }
    }

    /// BpvThermal.
    pub fn thermal() -> Self {
        Self {
            crate_name: "fmu-thermal",
            description: fmu_export::model_description::<fmu_thermal::Thermal>(),
            description3: fmu_export::fmi3::model_description::<fmu_thermal::Thermal>(),
            documentation: include_str!("../../fmu-thermal/doc/model.html"),
        }
    }

    /// BpvWeather.
    pub fn weather() -> Self {
        Self {
            crate_name: "fmu-weather",
            description: fmu_export::model_description::<fmu_weather::BpvWeather>(),
            description3: fmu_export::fmi3::model_description::<fmu_weather::BpvWeather>(),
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
    /// The folder under `binaries/` (FMI 2.0 §2.3; `aarch64-linux` from FMI 2.0.4).
    pub fmi_name: &'static str,
    /// The Rust target triple; `None` is the host, built without `--target`.
    pub rust_target: Option<&'static str>,
    /// File-name prefix of a cdylib on that target.
    pub lib_prefix: &'static str,
    /// File-name extension of a shared library on that target.
    pub extension: &'static str,
    /// Extra `rustc` arguments for the final link of the cdylib.
    pub link_args: &'static [&'static str],
    /// The glibc version to link against with cargo-zigbuild (zig ships the symbol
    /// tables of every glibc), `None` for the target's own linker.
    pub glibc: Option<&'static str>,
}

/// The oldest glibc the Linux binaries need: manylinux2014 (RHEL 7, Debian 9, Ubuntu
/// 18.04 and later), also the oldest Rust's std supports. Linked against the build
/// machine's glibc instead they need its newest symbol versions (2.33 on Debian 12:
/// `stat64`, `fstat64`; 2.29: `exp`, `log`) and do not load on Debian 11, Ubuntu 20.04
/// or RHEL 8.
pub const GLIBC: &str = "2.17";

/// 64-bit GNU/Linux, linked against glibc [`GLIBC`] with cargo-zigbuild.
pub const LINUX64: Platform = Platform {
    fmi_name: "linux64",
    rust_target: Some("x86_64-unknown-linux-gnu"),
    lib_prefix: "lib",
    extension: "so",
    link_args: &[],
    glibc: Some(GLIBC),
};

/// 64-bit GNU/Linux linked by the host's own linker against the host's glibc: what
/// the packager falls back to, saying why, where cargo-zigbuild is missing.
pub const LINUX64_HOST: Platform = Platform {
    rust_target: None,
    glibc: None,
    ..LINUX64
};

/// 64-bit ARM GNU/Linux (FMI 2.0.4's `aarch64-linux` folder), cross-linked by zig
/// against glibc [`GLIBC`], so no cross gcc is needed to build it.
pub const AARCH64: Platform = Platform {
    fmi_name: "aarch64-linux",
    rust_target: Some(AARCH64_TARGET),
    lib_prefix: "lib",
    extension: "so",
    link_args: &[],
    glibc: Some(GLIBC),
};

/// The Rust target of the aarch64-linux binaries.
pub const AARCH64_TARGET: &str = "aarch64-unknown-linux-gnu";

/// 64-bit Windows, cross-compiled with MinGW-w64.
pub const WIN64: Platform = Platform {
    fmi_name: "win64",
    rust_target: Some(WIN64_TARGET),
    lib_prefix: "",
    extension: "dll",
    // GNU ld writes the link time into the PE header unless told not to, and the
    // same sources must give the same archive.
    link_args: &["-C", "link-arg=-Wl,--no-insert-timestamp"],
    glibc: None,
};

/// FMI 3.0's name for [`LINUX64`]'s binaries (`binaries/x86_64-linux/`), the same
/// build otherwise.
pub const X86_64_LINUX: Platform = Platform {
    fmi_name: "x86_64-linux",
    ..LINUX64
};

/// [`X86_64_LINUX`] linked like [`LINUX64_HOST`], where cargo-zigbuild is missing.
pub const X86_64_LINUX_HOST: Platform = Platform {
    fmi_name: "x86_64-linux",
    ..LINUX64_HOST
};

/// FMI 3.0's name for [`WIN64`]'s binaries (`binaries/x86_64-windows/`).
pub const X86_64_WINDOWS: Platform = Platform {
    fmi_name: "x86_64-windows",
    ..WIN64
};

/// The folder under `target/fmu/` that holds the FMI 3.0 archives, beside the FMI
/// 2.0 ones of the same names.
pub const FMI3_DIR: &str = "fmi3";

/// The Rust target of the win64 binaries: the GNU ABI, so that the MinGW-w64 linker
/// of a Linux distribution links them (no MSVC needed).
pub const WIN64_TARGET: &str = "x86_64-pc-windows-gnu";

/// The linker Rust uses for [`WIN64_TARGET`] when cross-compiling, unless
/// `CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER` names another.
pub const WIN64_LINKER: &str = "x86_64-w64-mingw32-gcc";

/// Written into `target/fmu/` with the reason when the FMUs carry no win64 binaries,
/// removed when they do, so that tests can skip with that reason instead of failing.
pub const WIN64_SKIP_FILE: &str = "win64-skipped.txt";

/// Like [`WIN64_SKIP_FILE`], for the aarch64-linux binaries.
pub const AARCH64_SKIP_FILE: &str = "aarch64-skipped.txt";

/// Written into `target/fmu/` with the reason when linux64 was linked against the
/// host's glibc (no cargo-zigbuild), removed when it was not.
pub const GLIBC_SKIP_FILE: &str = "linux64-host-glibc.txt";

/// The cargo-zigbuild program: on `PATH`, or in the project's virtual environment
/// (`requirements.txt` installs it with the `ziglang` package, which holds zig), or
/// why there is none.
pub fn zigbuild(workspace: &Path) -> Result<PathBuf, String> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    find_program("cargo-zigbuild", &path)
        .or_else(|| {
            let p = workspace.join(".venv/bin/cargo-zigbuild");
            p.is_file().then_some(p)
        })
        .ok_or_else(|| {
            "cargo-zigbuild is neither on PATH nor in .venv/bin (requirements.txt installs it \
             and zig, from the PyPI packages cargo-zigbuild and ziglang: `make venv`)"
                .to_owned()
        })
}

/// Why the aarch64-linux binaries cannot be built here, or `None`: they need zig
/// (through cargo-zigbuild, `zig` is the result of [`zigbuild`]) and Rust's standard
/// library for [`AARCH64_TARGET`].
pub fn aarch64_unavailable(zig: &Result<PathBuf, String>) -> Option<String> {
    if let Err(e) = zig {
        return Some(e.clone());
    }
    std_unavailable(AARCH64_TARGET)
}

impl Platform {
    /// Path of the model's binary inside the FMU archive.
    pub fn archive_path(&self, model_identifier: &str) -> String {
        format!(
            "binaries/{}/{model_identifier}.{}",
            self.fmi_name, self.extension
        )
    }

    /// The `--target` argument: the triple, for cargo-zigbuild with `.<glibc>`.
    pub fn cargo_target(&self) -> Option<String> {
        self.rust_target.map(|t| match self.glibc {
            Some(v) => format!("{t}.{v}"),
            None => t.to_owned(),
        })
    }

    /// Where `cargo rustc --release [--target]` leaves the cdylib of `crate_name`
    /// (cargo-zigbuild's too: the glibc suffix is not part of the folder).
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
    if let Some(reason) = std_unavailable(WIN64_TARGET) {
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

/// Why this `rustc` has no standard library for `triple`, or `None`.
fn std_unavailable(triple: &str) -> Option<String> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let libdir = Command::new(&rustc)
        .args(["--print", "target-libdir", "--target", triple])
        .output();
    match libdir {
        Ok(out) if out.status.success() => missing_std_for(
            &PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()),
            triple,
        ),
        Ok(out) => Some(format!(
            "`{rustc}` does not know the target {triple}: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        )),
        Err(e) => Some(format!("cannot run `{rustc}`: {e}")),
    }
}

/// `None` when `libdir` (rustc's target-libdir for [`WIN64_TARGET`]) holds the
/// standard library, else the reason, with how to get it.
pub fn missing_std(libdir: &Path) -> Option<String> {
    missing_std_for(libdir, WIN64_TARGET)
}

/// [`missing_std`] for the target `triple`.
pub fn missing_std_for(libdir: &Path, triple: &str) -> Option<String> {
    let has_std = std::fs::read_dir(libdir).is_ok_and(|entries| {
        entries.flatten().any(|e| {
            let name = e.file_name();
            let name = name.to_string_lossy();
            name.starts_with("libstd-") && name.ends_with(".rlib")
        })
    });
    (!has_std).then(|| {
        format!(
            "the Rust standard library for {triple} is not installed for this rustc \
             (no libstd in {}; `rustup target add {triple}` downloads it from the Rust \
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
            WIN64.cargo_output(t, "fmu-plant"),
            Path::new("/t/x86_64-pc-windows-gnu/release/fmu_plant.dll")
        );
        assert_eq!(
            LINUX64.cargo_output(t, "fmu-plant"),
            Path::new("/t/x86_64-unknown-linux-gnu/release/libfmu_plant.so")
        );
        assert_eq!(
            LINUX64_HOST.cargo_output(t, "fmu-plant"),
            Path::new("/t/release/libfmu_plant.so")
        );
        assert_eq!(
            AARCH64.archive_path("BpvPlant"),
            "binaries/aarch64-linux/BpvPlant.so"
        );
        assert_eq!(
            LINUX64.cargo_target().as_deref(),
            Some("x86_64-unknown-linux-gnu.2.17")
        );
        assert_eq!(
            AARCH64.cargo_target().as_deref(),
            Some("aarch64-unknown-linux-gnu.2.17")
        );
        assert_eq!(WIN64.cargo_target().as_deref(), Some(WIN64_TARGET));
        assert_eq!(
            X86_64_LINUX.archive_path("BpvPlant"),
            "binaries/x86_64-linux/BpvPlant.so"
        );
        assert_eq!(
            X86_64_WINDOWS.archive_path("BpvPlant"),
            "binaries/x86_64-windows/BpvPlant.dll"
        );
        assert_eq!(X86_64_LINUX.cargo_target(), LINUX64.cargo_target());
        assert_eq!(X86_64_LINUX_HOST.cargo_target(), None);
        assert_eq!(LINUX64_HOST.cargo_target(), None);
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
        let arm = missing_std_for(&dir, AARCH64_TARGET).expect("no libstd there");
        assert!(
            arm.contains("rustup target add aarch64-unknown-linux-gnu"),
            "{arm}"
        );
        std::fs::write(dir.join("libstd-0123.rlib"), b"").unwrap();
        assert_eq!(missing_std(&dir), None);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn zigbuild_is_found_in_the_venv_or_named_as_missing() {
        let dir = scratch("zig");
        // Only when it is not installed on PATH on this machine can the absence be seen.
        let on_path = find_program(
            "cargo-zigbuild",
            &std::env::var_os("PATH").unwrap_or_default(),
        );
        if on_path.is_none() {
            let reason = zigbuild(&dir).unwrap_err();
            assert!(
                reason.contains("ziglang") && reason.contains("make venv"),
                "{reason}"
            );
            assert!(aarch64_unavailable(&Err(reason.clone())) == Some(reason));
        }
        std::fs::create_dir_all(dir.join(".venv/bin")).unwrap();
        std::fs::write(dir.join(".venv/bin/cargo-zigbuild"), b"").unwrap();
        let found = zigbuild(&dir).unwrap();
        assert!(found.ends_with("cargo-zigbuild"));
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
