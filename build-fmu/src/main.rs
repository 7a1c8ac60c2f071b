//! `cargo run --release -p build-fmu`: builds the FMUs' shared libraries and
//! packages `target/fmu/BpvPlant.fmu`, `target/fmu/BpvController.fmu`,
//! `target/fmu/BpvThermal.fmu` and the SSP system `target/fmu/BpvSystem.ssp`.
//!
//! The model descriptions come from the model crates, used as libraries; nothing is
//! loaded at run time. The lint runs first, so an illegal description never ships.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use build_fmu::{Fmu, docs, ssp, write_zip};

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

    let fmus = [Fmu::plant(), Fmu::controller(), Fmu::thermal()];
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
    for fmu in &fmus {
        let so = build_shared_library(&root, &target, fmu.crate_name)?;
        let binary = std::fs::read(&so).map_err(|e| format!("{}: {e}", so.display()))?;
        let id = fmu.model_identifier();
        let path = out.join(format!("{id}.fmu"));
        let files = vec![
            (
                "modelDescription.xml".to_owned(),
                fmu.description.to_xml().into_bytes(),
            ),
            (format!("binaries/linux64/{id}.so"), binary),
            (
                "documentation/index.html".to_owned(),
                docs::index_html(fmu).into_bytes(),
            ),
        ];
        write_zip(&path, &files)?;
        println!("wrote {} (GUID {})", path.display(), fmu.description.guid);
    }
    let plant = std::fs::read(out.join("BpvPlant.fmu")).map_err(|e| e.to_string())?;
    let controller = std::fs::read(out.join("BpvController.fmu")).map_err(|e| e.to_string())?;
    let ssp_path = out.join("BpvSystem.ssp");
    let files = vec![
        (
            "SystemStructure.ssd".to_owned(),
            ssp::system_structure(&fmus[0], &fmus[1]).into_bytes(),
        ),
        ("resources/BpvPlant.fmu".to_owned(), plant),
        ("resources/BpvController.fmu".to_owned(), controller),
    ];
    write_zip(&ssp_path, &files)?;
    println!("wrote {}", ssp_path.display());
    Ok(())
}

/// `cargo rustc --release -p <crate> --features export --crate-type cdylib`: the model
/// crates are plain rlibs otherwise, so both can be linked into one test binary.
fn build_shared_library(root: &Path, target: &Path, crate_name: &str) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["rustc", "--release", "--lib", "-p", crate_name])
        .args(["--features", "export", "--crate-type", "cdylib"])
        .env("CARGO_TARGET_DIR", target)
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!("building {crate_name} failed ({status})"));
    }
    let so = target
        .join("release")
        .join(format!("lib{}.so", crate_name.replace('-', "_")));
    if so.is_file() {
        Ok(so)
    } else {
        Err(format!("{} was not produced", so.display()))
    }
}
