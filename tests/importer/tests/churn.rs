//! Instantiate and free both FMUs 10,000 times each, through their shared libraries,
//! with a little of everything in between (initialization, steps, FMU states, a
//! refused call and its log message): the resident memory must not grow. Its own
//! test binary, so that no other test allocates meanwhile.

mod common;

use common::*;

fn cycle(lib: &Lib, cb: &fmi::fmi2::binding::fmi2CallbackFunctions, k: u32) {
    let c = lib.raw_instantiate(
        Some(if k.is_multiple_of(2) {
            "churn-a"
        } else {
            "churn-b"
        }),
        fmi::fmi2::binding::fmi2Type_fmi2CoSimulation,
        Some(&lib.guid),
        None,
        Some(cb),
        k.is_multiple_of(3),
    );
    assert!(!c.is_null());
    let b = &lib.b;
    // SAFETY: a live component of this library; every pointer is valid.
    unsafe {
        assert_eq!(b.fmi2SetupExperiment(c, 0, 0.0, T0, 1, T1), OK);
        assert_eq!(b.fmi2EnterInitializationMode(c), OK);
        assert_eq!(b.fmi2ExitInitializationMode(c), OK);
        for i in 0..(k % 4) {
            assert_eq!(b.fmi2DoStep(c, T0 + f64::from(i), 1.0, 1), OK);
        }
        if k.is_multiple_of(5) {
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(b.fmi2GetFMUstate(c, &mut s), OK);
            let mut n = 0;
            assert_eq!(b.fmi2SerializedFMUstateSize(c, s, &mut n), OK);
            let mut buf = vec![0u8; n];
            assert_eq!(
                b.fmi2SerializeFMUstate(c, s, buf.as_mut_ptr().cast(), n),
                OK
            );
            let mut d: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(
                b.fmi2DeSerializeFMUstate(c, buf.as_ptr().cast(), n, &mut d),
                OK
            );
            assert_eq!(b.fmi2SetFMUstate(c, d), OK);
            assert_eq!(b.fmi2FreeFMUstate(c, &mut d), OK);
            if k.is_multiple_of(10) {
                // A refused call and its log message; the state is then freed in
                // the error state.
                assert_eq!(b.fmi2Terminate(c), OK);
                assert_eq!(b.fmi2Terminate(c), ERROR);
            }
            assert_eq!(b.fmi2FreeFMUstate(c, &mut s), OK);
        }
        if k.is_multiple_of(7) {
            assert_eq!(b.fmi2Reset(c), OK);
        }
        b.fmi2FreeInstance(c);
    }
}

#[test]
fn ten_thousand_instantiations_do_not_grow_the_process() {
    let plant = Lib::load("BpvPlant");
    let ctrl = Lib::load("BpvController");
    let cb = Lib::callbacks();
    // Warm up: allocator pools, lazily initialized statics (the GUID), log capture.
    for k in 0..500 {
        cycle(&plant, &cb, k);
        cycle(&ctrl, &cb, k);
    }
    let before = rss_kib();
    let started = std::time::Instant::now();
    let n = 10_000;
    let mut mid = 0;
    for k in 0..n {
        cycle(&plant, &cb, k);
        cycle(&ctrl, &cb, k);
        if k == n / 2 {
            mid = rss_kib();
        }
    }
    let after = rss_kib();
    eprintln!(
        "{n} instantiate/free cycles of each FMU in {:.2} s: VmRSS {before} KiB before, \
         {mid} KiB half-way, {after} KiB after",
        started.elapsed().as_secs_f64()
    );
    // One leaked instance per cycle would be megabytes; allow allocator noise only.
    assert!(
        after <= before + 512,
        "VmRSS grew from {before} KiB to {after} KiB over {n} cycles"
    );
}
