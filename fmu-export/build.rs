//! Compiles the test harness's C logger shim, only when the `harness` feature is on,
//! so the exported shared libraries contain no C code.
fn main() {
    println!("cargo:rerun-if-changed=csrc/harness_logger.c");
    if std::env::var_os("CARGO_FEATURE_HARNESS").is_some() {
        cc::Build::new()
            .file("csrc/harness_logger.c")
            .compile("fmu_export_harness_logger");
    }
}
