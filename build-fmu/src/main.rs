//! `cargo run --release -p build-fmu`: builds the FMUs' shared libraries and
//! packages `target/fmu/BpvPlant.fmu`, `target/fmu/BpvController.fmu`,
//! `target/fmu/BpvThermal.fmu`, `target/fmu/BpvWeather.fmu` (with the weather file
//! of `fmu-weather/resources/` in its `resources/`) and the SSP systems
//! `target/fmu/BpvSystem.ssp`, `BpvSystemWeather.ssp` and `BpvSystemThermal.ssp`, and
//! the FMI 3.0 twins of the four FMUs in `target/fmu/fmi3/`.
//!
//! The model descriptions come from the model crates, used as libraries; nothing is
//! loaded at run time. The lint runs first, so an illegal description never ships.
//! Every FMU carries `binaries/linux64` (linked by cargo-zigbuild against glibc 2.17,
//! so it loads on every Linux since RHEL 7), when the windows-gnu std and MinGW-w64
//! are installed `binaries/win64`, and when zig and the aarch64 std are there
//! `binaries/aarch64-linux`, all from the same sources; for each one missing the
//! packager says why in one line and records it in `target/fmu/` for the tests.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use build_fmu::{
    AARCH64, AARCH64_SKIP_FILE, FMI3_DIR, Fmu, GLIBC_SKIP_FILE, LINUX64, LINUX64_HOST, Platform,
    WIN64, WIN64_SKIP_FILE, X86_64_LINUX, X86_64_LINUX_HOST, X86_64_WINDOWS, aarch64_unavailable,
    docs, reference, ssp, win64_unavailable, write_zip, zigbuild,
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
    // The FMI 3.0 cdylibs differ from the FMI 2.0 ones only by a feature; a cdylib's file
    // name has no feature hash, so in one target directory each `make` would rebuild
    // every model twice. Their own target directory keeps both builds cached.
    let target3 = target.join("fmi3-build");
    let out3 = out.join(FMI3_DIR);
    std::fs::create_dir_all(&out3).map_err(|e| format!("{}: {e}", out3.display()))?;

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
    let zig = zigbuild(&root);
    let (platforms, platforms3) = platforms(&out, &zig)?;
    for fmu in &fmus {
        let files = package_fmu(fmu, &platforms, (&root, &target, &out), &zig)?;
        package_fmu3(fmu, &files, &platforms3, (&root, &target3, &out3), &zig)?;
    }
    package_systems(&fmus, &out)
}

/// The platforms to build for, FMI 2.0's and FMI 3.0's; each one left out says why, in
/// one line and in its skip file.
type Platforms = (Vec<Platform>, Vec<Platform>);
fn platforms(out: &Path, zig: &Result<PathBuf, String>) -> Result<Platforms, String> {
    let linux64 = match zig {
        Ok(_) => LINUX64,
        Err(reason) => {
            println!(
                "build-fmu: linux64 linked against this machine's glibc, not {}: {reason}",
                build_fmu::GLIBC
            );
            LINUX64_HOST
        }
    };
    record(&out.join(GLIBC_SKIP_FILE), zig.as_ref().err().cloned())?;
    let mut platforms = vec![linux64];
    // FMI 3.0's platform tuples for the same two builds; no aarch64-linux there yet.
    let mut platforms3 = vec![if zig.is_ok() {
        X86_64_LINUX
    } else {
        X86_64_LINUX_HOST
    }];
    let win64 = win64_unavailable();
    if win64.is_none() {
        platforms.push(WIN64);
        platforms3.push(X86_64_WINDOWS);
    } else if let Some(reason) = &win64 {
        println!("build-fmu: no win64 binaries: {reason}");
    }
    record(&out.join(WIN64_SKIP_FILE), win64)?;
    let aarch64 = aarch64_unavailable(zig);
    if aarch64.is_none() {
        platforms.push(AARCH64);
    } else if let Some(reason) = &aarch64 {
        println!("build-fmu: no aarch64-linux binaries: {reason}");
    }
    record(&out.join(AARCH64_SKIP_FILE), aarch64)?;
    Ok((platforms, platforms3))
}

/// A file of an archive: its path in the zip and its bytes.
type Entry = (String, Vec<u8>);

/// `out/<modelIdentifier>.fmu`: description, binaries, documentation, reference
/// results, and the weather FMU's weather file; returns the archive's entries.
fn package_fmu(
    fmu: &Fmu,
    platforms: &[Platform],
    (root, target, out): (&Path, &Path, &Path),
    zig: &Result<PathBuf, String>,
) -> Result<Vec<Entry>, String> {
    let id = fmu.model_identifier();
    let mut files = vec![(
        "modelDescription.xml".to_owned(),
        fmu.description.to_xml().into_bytes(),
    )];
    for platform in platforms {
        let lib = build_shared_library(root, target, fmu.crate_name, platform, zig, "export")?;
        let binary = std::fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
        files.push((platform.archive_path(id), binary));
    }
    files.push((
        "documentation/index.html".to_owned(),
        docs::index_html(fmu).into_bytes(),
    ));
    // The default run reads the weather FMU's file from the folder the packager
    // ships as its resources/, so the reference is what the shipped FMU gives.
    let resources = format!("file://{}/", ssp::weather_resources().display());
    let resources = (fmu.crate_name == "fmu-weather").then_some(resources.as_str());
    let csv = reference::reference_csv(fmu, resources)
        .map_err(|e| format!("{id}: reference results: {e}"))?;
    files.push((format!("documentation/{id}_ref.csv"), csv.into_bytes()));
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
    Ok(files)
}

/// The FMI 3.0 twin `out3/<modelIdentifier>.fmu`: the same model built with the FMI 3.0
/// C API, beside the FMI 2.0 archive's documentation (naming its standard), reference
/// results and resources (`files2`).
fn package_fmu3(
    fmu: &Fmu,
    files2: &[Entry],
    platforms3: &[Platform],
    (root, target3, out3): (&Path, &Path, &Path),
    zig: &Result<PathBuf, String>,
) -> Result<(), String> {
    let id = fmu.model_identifier();
    let mut files3 = vec![(
        "modelDescription.xml".to_owned(),
        fmu.description3.to_xml().into_bytes(),
    )];
    for platform in platforms3 {
        let lib = build_shared_library(root, target3, fmu.crate_name, platform, zig, "export3")?;
        let binary = std::fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
        files3.push((platform.archive_path(id), binary));
    }
    for (name, data) in files2 {
        if name == "documentation/index.html" {
            files3.push((name.clone(), docs::index_html_fmi3(fmu).into_bytes()));
        } else if !name.starts_with("binaries/") && name != "modelDescription.xml" {
            files3.push((name.clone(), data.clone()));
        }
    }
    let path = out3.join(format!("{id}.fmu"));
    write_zip(&path, &files3)?;
    let names: Vec<_> = platforms3.iter().map(|p| p.fmi_name).collect();
    println!(
        "wrote {} ({}; instantiationToken {})",
        path.display(),
        names.join(", "),
        fmu.description3.instantiation_token
    );
    Ok(())
}

/// The SSP systems, from the packaged FMUs (`fmus`: plant, controller, thermal,
/// weather).
fn package_systems(fmus: &[Fmu; 4], out: &Path) -> Result<(), String> {
    let read = |name: &str| std::fs::read(out.join(name)).map_err(|e| format!("{name}: {e}"));
    let plant = read("BpvPlant.fmu")?;
    let controller = read("BpvController.fmu")?;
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
    let weather = read("BpvWeather.fmu")?;
    let thermal = read("BpvThermal.fmu")?;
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

/// `cargo rustc --release -p <crate> --features <export|export3> --crate-type cdylib
/// [--target]`:
/// the model crates are plain rlibs otherwise, so both can be linked into one test
/// binary. Only the one cdylib is built per target, none of the workspace's tests.
fn build_shared_library(
    root: &Path,
    target: &Path,
    crate_name: &str,
    platform: &Platform,
    zig: &Result<PathBuf, String>,
    feature: &str,
) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut command = match (platform.glibc, zig) {
        (Some(_), Ok(zigbuild)) => {
            let mut c = Command::new(zigbuild);
            // cargo-zigbuild runs zig as `python3 -m ziglang` when no `zig` is on PATH:
            // the python3 of its own virtual environment, the one that has ziglang.
            if let Some(dir) = zigbuild.parent() {
                let path = std::env::var_os("PATH").unwrap_or_default();
                let paths = std::iter::once(dir.to_path_buf()).chain(std::env::split_paths(&path));
                c.env(
                    "PATH",
                    std::env::join_paths(paths).map_err(|e| e.to_string())?,
                );
            }
            c
        }
        (Some(_), Err(reason)) => return Err(reason.clone()),
        (None, _) => Command::new(cargo),
    };
    command
        .current_dir(root)
        .args(["rustc", "--release", "--lib", "-p", crate_name])
        .args(["--features", feature, "--crate-type", "cdylib"])
        .env("CARGO_TARGET_DIR", target);
    if let Some(triple) = platform.cargo_target() {
        command.args(["--target", &triple]);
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

/// Write `reason` into the skip file `path`, or remove it when there is none, so the
/// tests skip with the packager's reason, and only while it holds.
fn record(path: &Path, reason: Option<String>) -> Result<(), String> {
    match reason {
        Some(r) => {
            std::fs::write(path, format!("{r}\n")).map_err(|e| format!("{}: {e}", path.display()))
        }
        None => remove_if_present(path),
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
