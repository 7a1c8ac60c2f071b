//! The export layer's hardening on the packaged FMUs through their C ABI (FMI.md
//! items 18, 19, 21, 30): garbage, foreign and stale FMU-state pointers, states freed
//! with their instance, tunables validated as a set while stepping, deserialized
//! states validated, the controller's mode switches under `logEvents`.

mod common;

use common::*;

/// `fmi2GetFMUstate` with `*FMUstate` already set to something not ours.
fn get_into(c: &Comp, p: fmi2FMUstate) -> (fmi2Status, fmi2FMUstate) {
    let mut s = p;
    // SAFETY: `s` is a valid out-pointer; the FMU only compares its content.
    let st = unsafe { c.lib.b.fmi2GetFMUstate(c.c, &mut s) };
    (st, s)
}

#[test]
fn garbage_foreign_and_stale_state_pointers_are_refused() {
    for model in ["BpvPlant", "BpvController"] {
        let lib = Lib::load(model);
        let a = lib.instantiate(&format!("{model}-ptr-a"));
        let b = lib.instantiate(&format!("{model}-ptr-b"));
        a.init(T0, Some(T1));
        b.init(T0, Some(T1));
        let (_, from_b) = b.get_state();
        let (_, mut freed) = a.get_state();
        let stale = freed;
        assert_eq!(a.free_state(&mut freed), OK);
        for (what, p) in [
            ("0x10", 0x10 as fmi2FMUstate),
            ("another instance's", from_b),
            ("a freed", stale),
        ] {
            assert_eq!(get_into(&a, p), (ERROR, p), "{model}: get into {what}");
            assert_eq!(a.reset(), OK);
            a.init(T0, Some(T1));
            assert_eq!(a.set_state(p), ERROR, "{model}: set {what}");
            assert_eq!(a.reset(), OK);
            a.init(T0, Some(T1));
            let mut q = p;
            assert_eq!(a.free_state(&mut q), ERROR, "{model}: free {what}");
            assert_eq!(q, p);
            assert_eq!(a.reset(), OK);
            a.init(T0, Some(T1));
        }
        assert!(
            a.errors()
                .iter()
                .any(|m| m.contains("not a state of this instance")),
            "{model}: {:?}",
            a.errors()
        );
        // Both instances are fine.
        assert_eq!(b.set_state(from_b), OK);
        assert_eq!(a.do_step(T0, 1.0), OK);
        assert_eq!(b.do_step(T0, 1.0), OK);
    }
}

fn rss_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("Linux");
    let pages: u64 = statm.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

#[test]
fn states_a_master_never_frees_are_freed_with_the_instance() {
    let lib = Lib::load("BpvController");
    let cycle = || {
        let c = lib.instantiate_quiet("rss-cycle");
        let (st, s) = c.get_state();
        assert_eq!(st, OK);
        assert!(!s.is_null());
        // Dropped: fmi2FreeInstance only.
    };
    for _ in 0..1000 {
        cycle();
    }
    let before = rss_bytes();
    for _ in 0..20_000 {
        cycle();
    }
    let grown = rss_bytes().saturating_sub(before);
    // A state that outlived its instance cost about 1.3 kB: 25 MB over these cycles.
    assert!(
        grown < 4 << 20,
        "RSS grew by {grown} bytes over 20,000 cycles"
    );
}

#[test]
fn controller_tunables_set_while_stepping_are_validated_as_a_set() {
    let lib = Lib::load("BpvController");
    let c = lib.instantiate("tunables");
    c.init(T0, Some(T1));
    assert_eq!(c.do_step(T0, 1.0), OK);
    let (w, i_sat) = (lib.vr("omega_max"), lib.vr("I_sat"));
    let (_, old) = c.get_real(&[w, i_sat]);
    c.clear_log();
    assert_eq!(c.set_real(&[w, i_sat], &[0.0, 0.0]), ERROR);
    let errs = c.errors();
    for needle in ["omega_max = 0", "I_sat = 0"] {
        assert!(
            errs.iter()
                .any(|m| m.contains("fmi2SetReal") && m.contains(needle)),
            "{needle}: {errs:?}"
        );
    }
    assert_eq!(c.get_real(&[w, i_sat]), (OK, old.clone()), "rolled back");
    // A valid change is taken.
    assert_eq!(c.reset(), OK);
    c.init(T0, Some(T1));
    assert_eq!(c.set_real(&[w], &[old[0] / 2.0]), OK, "{:?}", c.errors());
    assert_eq!(c.do_step(T0, 1.0), OK);
}

#[test]
fn a_controller_state_with_invalid_parameters_is_refused() {
    let lib = Lib::load("BpvController");
    let c = lib.instantiate("invalid-blob");
    c.init(T0, Some(T1));
    assert_eq!(c.do_step(T0, 1.0), OK);
    let (_, mut s) = c.get_state();
    let (_, blob) = c.serialize(s);
    assert_eq!(c.free_state(&mut s), OK);
    let mut snap = fmu_export::codec::decode::<fmu_controller::Controller>(&lib.guid, &blob)
        .expect("the packaged controller's state decodes with the in-tree model");
    snap.model.params.ts = 0.0;
    snap.model.params.omega_max = 0.0;
    let forged = fmu_export::codec::encode(&lib.guid, &snap);
    c.clear_log();
    let (st, d) = c.deserialize(&forged);
    assert_eq!((st, d.is_null()), (ERROR, true));
    let errs = c.errors();
    for needle in ["Ts = 0", "omega_max = 0"] {
        assert!(
            errs.iter()
                .any(|m| m.contains("fmi2DeSerializeFMUstate") && m.contains(needle)),
            "{needle}: {errs:?}"
        );
    }
}

#[test]
fn the_controller_logs_every_mode_switch_under_log_events() {
    let lib = Lib::load("BpvController");
    let c = lib.instantiate("switches");
    let (i_av, zenith) = (lib.vr("I_av"), lib.vr("sun_zenith"));
    c.init(T0, Some(T1));
    c.clear_log();
    let mut t = T0;
    // Far above I_sat, then dark: defocus, then track again once the filter decays.
    for (irradiance, steps) in [(3000.0, 10), (0.0, 200)] {
        for _ in 0..steps {
            assert_eq!(c.set_real(&[i_av, zenith], &[irradiance, 30.0]), OK);
            assert_eq!(c.do_step(t, 1.0), OK);
            t += 1.0;
        }
    }
    let (_, switches) = c.get_integer(&[lib.vr("switches")]);
    assert_eq!(switches, vec![2]);
    let events: Vec<String> = messages("switches")
        .into_iter()
        .filter(|r| r.level == log::Level::Info && r.message.contains("mode switch to"))
        .map(|r| r.message)
        .collect();
    assert_eq!(events.len(), 2, "{events:?}");
    assert!(
        events[0].contains("mode switch to 2 (Defocusing)"),
        "{events:?}"
    );
    assert!(
        events[1].contains("mode switch to 1 (Tracking)"),
        "{events:?}"
    );
    // Logging off: nothing.
    let q = lib.instantiate_quiet("switches-quiet");
    q.init(T0, Some(T1));
    assert_eq!(q.set_real(&[i_av], &[3000.0]), OK);
    assert_eq!(q.do_step(T0, 1.0), OK);
    assert!(messages("switches-quiet").is_empty());
}
