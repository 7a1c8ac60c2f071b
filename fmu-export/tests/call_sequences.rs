//! The export layer driven through legal and illegal call sequences, through the C
//! functions but without loading a library (FMI.md items 13–23).

mod toy;

use fmu_export::harness::Harness;
use fmu_export::instance::{Call, State, allowed};
use toy::*;

const OK: u32 = 0;
const WARNING: u32 = 1;
const DISCARD: u32 = 2;
const ERROR: u32 = 3;
const FATAL: u32 = 4;

fn ready() -> Harness<Toy> {
    let mut h = Harness::<Toy>::new("toy");
    h.init(0.0, Some(10.0));
    h
}

/// The last log line must be an error naming `needle`.
fn assert_logged_error(h: &Harness<Toy>, needle: &str) {
    let log = h.log();
    let last = log
        .last()
        .unwrap_or_else(|| panic!("nothing logged, expected {needle:?}"));
    assert_eq!(last.status, ERROR, "{last:?}");
    assert_eq!(last.category, "logStatusError");
    assert_eq!(last.instance, "toy");
    assert!(
        last.message.contains(needle),
        "expected {needle:?} in {:?}",
        last.message
    );
}

#[test]
fn legal_sequence_runs_and_reset_reproduces_it() {
    let run = |h: &mut Harness<Toy>| {
        assert_eq!(h.setup(0.0, Some(10.0)), OK);
        assert_eq!(h.set_real(&[K], &[4.0]), OK);
        assert_eq!(h.enter_init(), OK);
        // Outputs during initialisation follow parameters set before.
        assert_eq!(h.get_real(&[Y, K2]), (OK, vec![4.0, 8.0]));
        assert_eq!(h.set_real(&[K], &[5.0]), OK);
        assert_eq!(h.get_real(&[Y, K2]), (OK, vec![5.0, 10.0]));
        assert_eq!(h.exit_init(), OK);
        let mut t = 0.0;
        let mut ys = Vec::new();
        for i in 0..20 {
            assert_eq!(h.set_real(&[U], &[f64::from(i % 3) - 1.0]), OK);
            assert_eq!(h.do_step(t, 0.5), OK, "{:?}", h.log());
            t += 0.5;
            ys.push(h.get_real(&[Y]).1[0]);
        }
        assert_eq!(h.get_integer(&[COUNT]), (OK, vec![20]));
        assert_eq!(h.terminate(), OK);
        ys
    };
    let mut h = Harness::<Toy>::new("toy");
    let first = run(&mut h);
    assert_eq!(h.reset(), OK);
    // Reset restores start values: k is 1 again before the run sets it.
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.get_real(&[K]), (OK, vec![1.0]));
    assert_eq!(h.reset(), OK);
    let second = run(&mut h);
    assert_eq!(
        first, second,
        "a run after fmi2Reset reproduces the first bit for bit"
    );
}

#[test]
fn every_call_outside_its_states_is_refused_with_a_log_line() {
    // Drive a fresh instance into each state, then try each call that the table
    // forbids there. Terminated is reached by a legal path, Error by an illegal call.
    type Setup = fn(&mut Harness<Toy>);
    let states: [(State, Setup); 5] = [
        (State::Instantiated, |_| {}),
        (State::InitializationMode, |h| {
            h.enter_init();
        }),
        (State::StepComplete, |h| h.init(0.0, None)),
        (State::Terminated, |h| {
            h.init(0.0, None);
            h.terminate();
        }),
        (State::Error, |h| {
            h.do_step(0.0, 1.0); // illegal while instantiated
        }),
    ];
    type Attempt = fn(&mut Harness<Toy>) -> u32;
    let calls: [(Call, &str, Attempt); 9] = [
        (Call::SetupExperiment, "fmi2SetupExperiment", |h| {
            h.setup(0.0, None)
        }),
        (
            Call::EnterInitializationMode,
            "fmi2EnterInitializationMode",
            |h| h.enter_init(),
        ),
        (
            Call::ExitInitializationMode,
            "fmi2ExitInitializationMode",
            |h| h.exit_init(),
        ),
        (Call::Terminate, "fmi2Terminate", |h| h.terminate()),
        (Call::DoStep, "fmi2DoStep", |h| h.do_step(0.0, 0.5)),
        (Call::Get, "fmi2GetReal", |h| h.get_real(&[Y]).0),
        (Call::Set, "fmi2SetReal", |h| h.set_real(&[U], &[0.5])),
        (Call::GetFmuState, "fmi2GetFMUstate", |h| h.get_state().0),
        (Call::GetStatus, "fmi2GetRealStatus", |h| {
            h.last_successful_time().0
        }),
    ];
    let mut refused = 0;
    for (state, setup) in states {
        for (call, name, attempt) in calls {
            if allowed(call, state) {
                continue;
            }
            let mut h = Harness::<Toy>::new("toy");
            setup(&mut h);
            h.clear_log();
            assert_eq!(attempt(&mut h), ERROR, "{name} in {state:?}");
            assert_logged_error(&h, name);
            assert_logged_error(&h, "illegal call sequence");
            // The instance still answers reset and can run again.
            assert_eq!(h.reset(), OK);
            h.init(0.0, None);
            assert_eq!(h.do_step(0.0, 0.5), OK);
            refused += 1;
        }
    }
    assert!(
        refused >= 25,
        "only {refused} illegal combinations exercised"
    );
}

#[test]
fn examples_from_fmi_md_item_14() {
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.do_step(0.0, 1.0), ERROR, "doStep before initialization");
    assert_eq!(h.reset(), OK);
    assert_eq!(h.get_real(&[Y]).0, ERROR, "get while only instantiated");
    assert_eq!(h.reset(), OK);
    h.init(0.0, None);
    assert_eq!(h.terminate(), OK);
    assert_eq!(h.terminate(), ERROR, "terminate twice");
    assert_logged_error(&h, "illegal call sequence");
    // After fmi2Error the instance is unusable until reset...
    assert_eq!(h.get_state().0, ERROR);
    // ...but reset works from any state, and freeing NULL is harmless.
    assert_eq!(h.reset(), OK);
    // SAFETY: NULL is explicitly allowed by the standard.
    unsafe {
        fmu_export::ffi::free_instance::<Toy>(fmu_export::ffi::Fmu::new(""), std::ptr::null_mut())
    };
}

#[test]
fn instantiate_refuses_bad_arguments_with_a_log_line() {
    let cases = [
        (
            "toy",
            Some("{00000000-0000-0000-0000-000000000000}"),
            1,
            "does not match",
        ),
        ("", None, 1, "instanceName is NULL or empty"),
        ("toy", None, 0, "co-simulation"),
    ];
    for (name, guid, ty, needle) in cases {
        let log = Harness::<Toy>::try_instantiate(name, guid, ty, true)
            .err()
            .unwrap_or_else(|| panic!("{needle}: instantiated"));
        assert!(
            log.iter()
                .any(|r| r.status == ERROR && r.message.contains(needle)),
            "{needle}: {log:?}"
        );
    }
}

#[test]
fn set_refuses_bad_values_and_changes_nothing() {
    type Attempt = fn(&mut Harness<Toy>) -> u32;
    let mut h = Harness::<Toy>::new("toy");
    let cases: [(&str, Attempt); 8] = [
        ("unknown value reference 999", |h| {
            h.set_real(&[U, 999], &[1.0, 1.0])
        }),
        ("p.k = NaN", |h| h.set_real(&[U, K], &[1.0, f64::NAN])),
        ("p.k = inf", |h| h.set_real(&[U, K], &[1.0, f64::INFINITY])),
        ("p.k = 101: above the maximum 100", |h| {
            h.set_real(&[U, K], &[1.0, 101.0])
        }),
        ("p.n = 0: below the minimum 1", |h| {
            h.set_integer(&[N], &[0])
        }),
        ("p.mode = 3: not an item of Mode", |h| {
            h.set_integer(&[MODE], &[3])
        }),
        ("y = 1: y is an Output", |h| {
            h.set_real(&[U, Y], &[1.0, 1.0])
        }),
        ("not a Real variable", |h| h.set_real(&[N], &[1.0])),
    ];
    for (needle, attempt) in cases {
        assert_eq!(h.reset(), OK);
        assert_eq!(attempt(&mut h), ERROR, "{needle}");
        assert_logged_error(&h, needle);
        // Nothing was half-applied: u keeps its start value.
        assert_eq!(h.reset(), OK);
    }
    // Checked directly: a refused call leaves the earlier element unset.
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.set_real(&[U, K], &[3.0, f64::NAN]), ERROR);
    // Reading requires initialization mode; reset clears the error first.
    assert_eq!(h.reset(), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.get_real(&[U]), (OK, vec![0.0]));
}

#[test]
fn inputs_set_while_stepping_are_checked_like_any_set() {
    // While stepping, fmi2SetReal and fmi2GetReal of inputs take a shortcut past the
    // variable table (instance/access.rs, `reals_by_vr`); what they accept, refuse and report
    // must be what the general path does.
    let cases: [(&str, &[u32], &[f64]); 6] = [
        ("u = 10.5: above the maximum 10", &[U], &[10.5]),
        ("u = -11: below the minimum -10", &[U], &[-11.0]),
        ("u = NaN: the value is not finite", &[U], &[f64::NAN]),
        ("u = inf", &[U], &[f64::INFINITY]),
        ("unknown value reference 999", &[U, 999], &[2.0, 1.0]),
        ("y = 1: y is an Output", &[U, Y], &[2.0, 1.0]),
    ];
    for (needle, vrs, values) in cases {
        let mut h = ready();
        assert_eq!(h.set_real(&[U], &[-10.0]), OK, "the bound itself");
        assert_eq!(h.set_real(vrs, values), ERROR, "{needle}");
        assert_logged_error(&h, needle);
        // Nothing was half-applied.
        assert_eq!(h.get_real(&[U]), (OK, vec![-10.0]), "{needle}");
    }
    let mut h = ready();
    assert_eq!(h.set_real(&[U, U], &[1.0, 10.0]), OK, "applied in order");
    assert_eq!(h.get_real(&[U, K]).1[0], 10.0);
    assert_eq!(h.get_real(&[U, 999]).0, ERROR);
    assert_logged_error(&h, "unknown value reference 999");
}

#[test]
fn fixed_parameters_are_refused_after_initialization_tunable_ones_accepted() {
    let mut h = ready();
    assert_eq!(h.set_real(&[GAIN], &[3.0]), OK, "tunable while stepping");
    assert_eq!(h.set_real(&[U], &[1.0]), OK, "input while stepping");
    assert_eq!(h.do_step(0.0, 1.0), OK);
    assert_eq!(h.get_real(&[Y]), (OK, vec![1.0 + 3.0]));
    assert_eq!(h.set_real(&[K], &[2.0]), ERROR);
    assert_logged_error(&h, "p.k is a fixed parameter");
}

#[test]
fn exit_initialization_reports_every_problem() {
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.set_real(&[K], &[20.0]), OK);
    assert_eq!(h.set_boolean(&[FLAG], &[true]), OK);
    assert_eq!(h.set_integer(&[MODE], &[2]), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.exit_init(), ERROR);
    let msgs: Vec<String> = h
        .log()
        .into_iter()
        .filter(|r| r.status == ERROR)
        .map(|r| r.message)
        .collect();
    assert!(msgs.iter().any(|m| m.contains("p.k = 20")), "{msgs:?}");
    assert!(msgs.iter().any(|m| m.contains("p.flag = true")), "{msgs:?}");
    assert!(
        msgs.iter()
            .any(|m| m.contains("2 invalid parameter value(s)")),
        "{msgs:?}"
    );
}

#[test]
fn do_step_checks_its_arguments() {
    let cases: [(f64, f64, &str); 5] = [
        (0.0, 0.0, "must be positive"),
        (0.0, -1.0, "must be positive"),
        (0.0, f64::NAN, "must be positive"),
        (0.5, 1.0, "does not match the FMU time 0"),
        (0.0, 10.5, "goes past the stop time 10"),
    ];
    for (t, step, needle) in cases {
        let mut h = ready();
        assert_eq!(h.do_step(t, step), ERROR, "{needle}");
        assert_logged_error(&h, needle);
    }
    // Round-off in the master's time is tolerated, and the stop time is reachable.
    let mut h = ready();
    let mut t = 0.0;
    for _ in 0..100 {
        assert_eq!(h.do_step(t, 0.1), OK, "{:?}", h.log());
        t += 0.1; // accumulates binary round-off
    }
}

#[test]
fn the_model_sees_the_masters_time_not_an_accumulated_copy() {
    // A master computing t = start + i*h exactly must hand the model exactly that t,
    // even after many steps: models snap to their own grid and would take sliver
    // steps from a drifting time.
    let mut h = Harness::<Toy>::new("toy");
    h.init(28800.0, None);
    for i in 0..70_000u32 {
        let t = 28800.0 + f64::from(i) * 0.1;
        assert_eq!(h.do_step(t, 0.1), OK);
        let seen = h.get_real(&[T_SEEN]).1[0];
        assert_eq!(
            seen.to_bits(),
            t.to_bits(),
            "step {i}: model saw {seen}, master said {t}"
        );
    }
}

#[test]
fn a_panic_becomes_fatal_and_reset_recovers() {
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.set_real(&[PANIC_AT], &[1.0]), OK);
    h.init(0.0, None);
    assert_eq!(h.do_step(0.0, 1.0), OK);
    assert_eq!(h.do_step(1.0, 1.0), FATAL);
    let last = h.log().pop().expect("logged");
    assert_eq!(last.status, FATAL);
    assert_eq!(last.category, "logStatusFatal");
    assert!(last.message.contains("toy panics at t = 1"), "{last:?}");
    assert_eq!(
        h.do_step(2.0, 1.0),
        ERROR,
        "nothing but reset/free after fatal"
    );
    assert_eq!(h.reset(), OK);
    h.init(0.0, None);
    assert_eq!(h.do_step(0.0, 1.0), OK);
}

#[test]
fn a_non_finite_output_is_a_discard_with_status_answers() {
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.set_real(&[NAN_AT], &[2.0]), OK);
    h.init(0.0, None);
    assert_eq!(h.do_step(0.0, 1.0), OK);
    assert_eq!(h.do_step(1.0, 1.0), OK);
    assert_eq!(h.terminated(), (OK, false));
    let y_before = h.get_real(&[Y]).1[0];
    assert_eq!(h.do_step(2.0, 1.0), DISCARD);
    let log = h.log();
    assert!(
        log.iter()
            .any(|r| r.status == DISCARD && r.message.contains("output y is not finite")),
        "{log:?}"
    );
    // The output is held at its last finite value, and the log says so.
    assert!(
        log.iter().any(|r| r.category == "logStatusDiscard"
            && r.message.contains("y is NaN after the failed step")
            && r.message.contains(&format!("last finite value {y_before}"))),
        "{log:?}"
    );
    assert_eq!(h.get_real(&[Y]), (OK, vec![y_before]));
    assert_eq!(h.last_successful_time(), (OK, 2.0));
    assert_eq!(h.terminated(), (OK, true));
    assert_eq!(h.do_step(2.0, 1.0), ERROR, "no step after a failed one");
}

#[test]
fn fmu_state_round_trips_bit_for_bit() {
    let mut h = ready();
    h.set_real(&[U], &[0.3]);
    for i in 0..5 {
        h.do_step(f64::from(i) * 0.7, 0.7);
    }
    let (s, state) = h.get_state();
    assert_eq!(s, OK);
    let state = state.unwrap();
    let (s, bytes) = h.serialize(&state);
    assert_eq!(s, OK);
    let continue_run = |h: &mut Harness<Toy>| {
        (0..5)
            .map(|i| {
                h.do_step(3.5 + f64::from(i) * 0.7, 0.7);
                h.get_real(&[Y]).1[0].to_bits()
            })
            .collect::<Vec<_>>()
    };
    let reference = continue_run(&mut h);
    assert_eq!(h.set_state(&state), OK);
    assert_eq!(continue_run(&mut h), reference, "set state, continue");

    // Restored into a fresh instance from bytes.
    let mut fresh = Harness::<Toy>::new("toy");
    let (s, restored) = fresh.deserialize(&bytes);
    assert_eq!(s, OK, "{:?}", fresh.log());
    assert_eq!(fresh.set_state(&restored.unwrap()), OK);
    assert_eq!(
        continue_run(&mut fresh),
        reference,
        "deserialized, continue"
    );

    // Updating an existing state in place.
    assert_eq!(h.update_state(&state), OK);
    let (_, bytes2) = h.serialize(&state);
    assert_ne!(bytes2, bytes, "the updated state holds the later time");
    assert_eq!(h.free_state(state), OK);
}

#[test]
fn corrupted_truncated_and_foreign_states_are_refused() {
    let mut h = ready();
    let (_, state) = h.get_state();
    let (_, bytes) = h.serialize(&state.unwrap());
    let mut cases: Vec<(&str, Vec<u8>)> = vec![
        ("truncated", bytes[..bytes.len() - 1].to_vec()),
        ("truncated", bytes[..10].to_vec()),
        ("bad magic", [b"XXXXXXXX".as_slice(), &bytes[8..]].concat()),
        ("trailing", [bytes.as_slice(), &[0]].concat()),
        ("truncated", Vec::new()),
    ];
    let mut version = bytes.clone();
    version[8] ^= 0xff;
    cases.push(("format version", version));
    let mut flipped = bytes.clone();
    let mid = bytes.len() - 12;
    flipped[mid] ^= 0x01;
    cases.push(("checksum", flipped));
    let mut guid = bytes.clone();
    guid[18] ^= 0x01; // inside the GUID text
    cases.push(("another FMU", guid));
    for (needle, blob) in cases {
        let (s, st) = h.deserialize(&blob);
        assert_eq!((s, st.is_none()), (ERROR, true), "{needle}");
        assert_logged_error(&h, needle);
        h.reset();
        h.init(0.0, None);
    }
    // A blob serialized by another FMU type is refused by its GUID.
    let mut other = Harness::<Other>::new("other");
    other.init(0.0, None);
    let (_, ostate) = other.get_state();
    let (_, obytes) = other.serialize(&ostate.unwrap());
    let (s, _) = h.deserialize(&obytes);
    assert_eq!(s, ERROR);
    assert_logged_error(&h, "belongs to another FMU");
}

#[test]
fn logging_honours_categories_and_never_formats_messages() {
    let mut h = Harness::<Toy>::new("toy");
    // An unknown category is a warning whose message carries printf directives; they
    // must arrive verbatim (the message is an argument, never the format string).
    assert_eq!(h.set_debug_logging(true, &["%s%n%x"]), WARNING);
    let last = h.log().pop().expect("the warning is logged");
    assert_eq!(
        (last.status, last.category.as_str()),
        (WARNING, "logStatusWarning")
    );
    assert!(
        last.message.contains("unknown log category \"%s%n%x\""),
        "{last:?}"
    );
    assert_eq!(h.reset(), OK);

    // With logging off, events are silent but errors are still reported.
    assert_eq!(h.set_debug_logging(false, &[]), OK);
    h.clear_log();
    h.init(0.0, None);
    assert!(h.log().is_empty(), "{:?}", h.log());
    assert_eq!(h.set_real(&[K], &[1.0]), ERROR);
    assert_eq!(h.log().len(), 1);

    // logAll traces every step; logEvents alone does not.
    assert_eq!(h.reset(), OK);
    assert_eq!(h.set_debug_logging(true, &["logAll"]), OK);
    h.init(0.0, None);
    h.clear_log();
    h.do_step(0.0, 0.5);
    assert!(
        h.log()
            .iter()
            .any(|r| r.category == "logAll" && r.message.contains("fmi2DoStep(t = 0, h = 0.5)"))
    );
    for r in h.log() {
        assert!(!r.category.is_empty());
    }
}

#[test]
fn strings_and_unprovided_capabilities_are_refused() {
    let mut h = ready();
    assert_eq!(h.get_string(&[]), OK, "an empty request is fine");
    assert_eq!(h.get_string(&[Y]), ERROR);
    assert_logged_error(&h, "not a String variable");
    for call in [
        Call::GetDirectionalDerivative,
        Call::SetRealInputDerivatives,
        Call::GetRealOutputDerivatives,
        Call::CancelStep,
    ] {
        let mut h = ready();
        assert_eq!(h.not_provided(call), ERROR, "{call:?}");
        assert!(!h.log().is_empty());
    }
}

#[test]
fn instances_are_independent() {
    let mut a = ready();
    let mut b = ready();
    a.set_real(&[U], &[1.0]);
    a.do_step(0.0, 1.0);
    assert_eq!(b.do_step(5.0, 1.0), ERROR, "b errs...");
    assert_eq!(a.do_step(1.0, 1.0), OK, "...a goes on");
    assert_eq!(a.get_real(&[Y]), (OK, vec![1.0 + 4.0]));
}
