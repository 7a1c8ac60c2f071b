//! Memory checks of the packaged FMUs under valgrind's memcheck: the coupled design
//! day, C-ABI abuse of both libraries and instantiate/free cycles (the `memcheck`
//! program) must show no invalid access, no use of uninitialised memory and no leak
//! from the FMUs, whose libraries are loaded and unloaded twice on the way.
//!
//! valgrind is installed by `make test` (`make deps`); set `SKIP_VALGRIND=1` to run
//! the other tests on a machine without it.

use std::process::Command;

#[test]
fn coupled_design_day_and_abuse_are_clean_under_valgrind() {
    if std::env::var_os("SKIP_VALGRIND").is_some() {
        eprintln!("SKIP_VALGRIND set: not running valgrind");
        return;
    }
    let found = Command::new("valgrind").arg("--version").output();
    let version = match found {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).trim().to_owned(),
        _ => panic!("valgrind is not installed: `make deps` installs it (or set SKIP_VALGRIND=1)"),
    };
    let started = std::time::Instant::now();
    let out = Command::new("valgrind")
        .args([
            "--tool=memcheck",
            "--leak-check=full",
            "--show-leak-kinds=definite,indirect,possible",
            "--errors-for-leak-kinds=definite,indirect",
            "--track-origins=no",
            "--keep-debuginfo=yes",
            "--num-callers=40",
            "--error-exitcode=99",
        ])
        .arg(env!("CARGO_BIN_EXE_memcheck"))
        // The whole design day at 1 s (the plant substeps at 0.1 s): about 15 s.
        .args(["--start", "28800", "--stop", "64800", "--cycles", "200"])
        .output()
        .expect("run valgrind");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let summary: Vec<&str> = stderr
        .lines()
        .filter(|l| {
            [
                "ERROR SUMMARY",
                "definitely lost:",
                "indirectly lost:",
                "possibly lost:",
                "in use at exit",
            ]
            .iter()
            .any(|k| l.contains(k))
        })
        .collect();
    eprintln!(
        "{version}, {:.1} s:\n{}\n{}",
        started.elapsed().as_secs_f64(),
        stdout.trim(),
        summary.join("\n")
    );
    assert!(
        out.status.success(),
        "valgrind or memcheck failed ({}):\n{stdout}\n{stderr}",
        out.status
    );
    assert!(
        stdout.contains("all calls answered as expected"),
        "{stdout}"
    );
    assert!(
        stderr.contains("ERROR SUMMARY: 0 errors"),
        "memory errors:\n{stderr}"
    );
    // No loss record of any kind may involve code of the FMUs; what is left is the
    // test program's own runtime (its main thread's handle).
    for record in stderr.split("are possibly lost in").skip(1) {
        let record = record.split("\n==").take(45).collect::<Vec<_>>().join("\n");
        assert!(
            !record.contains("BpvPlant.so") && !record.contains("BpvController.so"),
            "a possible leak from an FMU:\n{record}"
        );
    }
    if !stderr.contains("All heap blocks were freed") {
        for kind in ["definitely lost:", "indirectly lost:"] {
            let line = summary
                .iter()
                .find(|l| l.contains(kind))
                .unwrap_or_else(|| panic!("no {kind:?} line:\n{stderr}"));
            assert!(line.contains(" 0 bytes in 0 blocks"), "{line}");
        }
    }
}
