//! `cargo run --release -p build-fmu`: builds the FMUs' shared libraries and
//! packages `target/fmu/BpvPlant.fmu`, `target/fmu/BpvController.fmu`,
//! `target/fmu/BpvThermal.fmu`, `target/fmu/BpvWeather.fmu` (with the weather file
//! of `fmu-weather/resources/` in its `resources/`) and the SSP systems
//! `target/fmu/BpvSystem.ssp`, `BpvSystemWeather.ssp` and `BpvSystemThermal.ssp`.
//!
//! The model descriptions come from the model crates, used as libraries; nothing is
//! loaded at run time. The lint runs first, so an illegal description never ships.
//! Every FMU carries `binaries/linux64` and, when the windows-gnu std and MinGW-w64
//! are installed, `binaries/win64`, cross-compiled from the same sources; otherwise
//! the packager says why in one line and packages linux64 only.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use build_fmu::{
    Fmu, LINUX64, Platform, WIN64, WIN64_SKIP_FILE, docs, ssp, win64_unavailable, write_zip,
};

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("build-fmu: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .ok_or("no workspace root")?
        .to_path_buf();
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let out = target.join("fmu");
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;

    let fmus = [
        Fmu::plant(),
        Fmu::controller(),
        Fmu::thermal(),
        Fmu::weather(),
    ];
    for fmu in &fmus {
        let problems = model_description::lint(&fmu.description);
        if !problems.is_empty() {
            return Err(format!(
                "{}: the model description breaks FMI 2.0 rules:\n  {}",
                fmu.model_identifier(),
                problems.join("\n  ")
            ));
        }
    }
    let mut platforms = vec![LINUX64];
    let skip_file = out.join(WIN64_SKIP_FILE);
    match win64_unavailable() {
        None => {
            platforms.push(WIN64);
            remove_if_present(&skip_file)?;
        }
        Some(reason) => {
            println!("build-fmu: no win64 binaries, packaging linux64 only: {reason}");
            std::fs::write(&skip_file, format!("{reason}\n"))
                .map_err(|e| format!("{}: {e}", skip_file.display()))?;
        }
    }
    for fmu in &fmus {
        let id = fmu.model_identifier();
        let mut files = vec![(
            "modelDescription.xml".to_owned(),
            fmu.description.to_xml().into_bytes(),
        )];
        for platform in &platforms {
            let lib = build_shared_library(&root, &target, fmu.crate_name, platform)?;
            let binary = std::fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
            files.push((platform.archive_path(id), binary));
        }
        files.push((
            "documentation/index.html".to_owned(),
            docs::index_html(fmu).into_bytes(),
        ));
        if fmu.crate_name == "fmu-weather" {
            let name = ssp::DEFAULT_WEATHER_FILE;
            let src = ssp::weather_resources().join(name);
            let data = std::fs::read(&src).map_err(|e| format!("{}: {e}", src.display()))?;
            files.push((format!("resources/{name}"), data));
        }
        let path = out.join(format!("{id}.fmu"));
        write_zip(&path, &files)?;
        let names: Vec<_> = platforms.iter().map(|p| p.fmi_name).collect();
        println!(
            "wrote {} ({}; GUID {})",
            path.display(),
            names.join(", "),
            fmu.description.guid
        );
    }
    let plant = std::fs::read(out.join("BpvPlant.fmu")).map_err(|e| e.to_string())?;
    let controller = std::fs::read(out.join("BpvController.fmu")).map_err(|e| e.to_string())?;
    let ssp_path = out.join("BpvSystem.ssp");
    let files = vec![
        (
            "SystemStructure.ssd".to_owned(),
            ssp::system_structure(&fmus[0], &fmus[1]).into_bytes(),
        ),
        ("resources/BpvPlant.fmu".to_owned(), plant.clone()),
        ("resources/BpvController.fmu".to_owned(), controller.clone()),
    ];
    write_zip(&ssp_path, &files)?;
    println!("wrote {}", ssp_path.display());
    let site = ssp::default_weather_site()?;
    let weather = std::fs::read(out.join("BpvWeather.fmu")).map_err(|e| e.to_string())?;
    let thermal = std::fs::read(out.join("BpvThermal.fmu")).map_err(|e| e.to_string())?;
    for with_thermal in [false, true] {
        let system = ssp::weather_system(
            &fmus[3],
            &fmus[0],
            &fmus[1],
            with_thermal.then_some(&fmus[2]),
            &site,
        );
        let mut files = vec![
            (
                "SystemStructure.ssd".to_owned(),
                ssp::ssd(&system).into_bytes(),
            ),
            ("resources/BpvWeather.fmu".to_owned(), weather.clone()),
            ("resources/BpvPlant.fmu".to_owned(), plant.clone()),
            ("resources/BpvController.fmu".to_owned(), controller.clone()),
        ];
        if with_thermal {
            files.push(("resources/BpvThermal.fmu".to_owned(), thermal.clone()));
        }
        let path = out.join(format!("{}.ssp", system.name));
        write_zip(&path, &files)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// `cargo rustc --release -p <crate> --features export --crate-type cdylib [--target]`:
/// the model crates are plain rlibs otherwise, so both can be linked into one test
/// binary. Only the one cdylib is built per target, none of the workspace's tests.
fn build_shared_library(
    root: &Path,
    target: &Path,
    crate_name: &str,
    platform: &Platform,
) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut command = Command::new(cargo);
    command
        .current_dir(root)
        .args(["rustc", "--release", "--lib", "-p", crate_name])
        .args(["--features", "export", "--crate-type", "cdylib"])
        .env("CARGO_TARGET_DIR", target);
    if let Some(triple) = platform.rust_target {
        command.args(["--target", triple]);
    }
    if !platform.link_args.is_empty() {
        // After `--`: for the cdylib's own rustc only, so dependencies are not rebuilt.
        command.arg("--").args(platform.link_args);
    }
    let status = command
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!(
            "building {crate_name} for {} failed ({status})",
            platform.fmi_name
        ));
    }
    let lib = platform.cargo_output(target, crate_name);
    if lib.is_file() {
        Ok(lib)
    } else {
        Err(format!("{} was not produced", lib.display()))
    }
}

fn remove_if_present(path: &Path) -> Result<(), String> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(format!("{}: {e}", path.display()))
        }
        _ => Ok(()),
    }
}
