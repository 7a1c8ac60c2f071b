//! FMI.md items 18, 19, 21 and 28–31 on the toy model, through the C functions:
//! status queries the FMU cannot answer, recovery after fmi2Error, held outputs after
//! a discard, time checks, bounded work, FMU-state pointers and their validation,
//! logging.

mod toy;

use fmu_export::codec;
use fmu_export::ffi::*;
use fmu_export::harness::{Harness, StateHandle};
use fmu_export::instance::{MAX_WORK_PER_STEP, State};
use toy::*;

const OK: u32 = 0;
const WARNING: u32 = 1;
const DISCARD: u32 = 2;
const ERROR: u32 = 3;

fn ready() -> Harness<Toy> {
    let mut h = Harness::<Toy>::new("toy");
    h.init(0.0, None);
    h
}

fn errors(h: &Harness<Toy>) -> Vec<String> {
    h.log()
        .into_iter()
        .filter(|r| r.status == ERROR)
        .map(|r| r.message)
        .collect()
}

#[test]
fn unanswerable_status_queries_discard_and_leave_the_instance_usable() {
    let mut h = ready();
    assert_eq!(h.do_step(0.0, 0.5), OK);
    assert_eq!(h.integer_status(FMI2_PENDING_STATUS).0, DISCARD);
    assert_eq!(h.integer_status(FMI2_DO_STEP_STATUS).0, DISCARD);
    assert_eq!(h.string_status(FMI2_PENDING_STATUS), DISCARD);
    assert_eq!(h.status(FMI2_PENDING_STATUS).0, DISCARD);
    assert_eq!(h.real_status(FMI2_TERMINATED).0, DISCARD);
    assert_eq!(h.boolean_status(FMI2_LAST_SUCCESSFUL_TIME).0, DISCARD);
    assert!(
        h.log()
            .iter()
            .any(|r| r.status == DISCARD && r.message.contains("fmi2GetIntegerStatus")),
        "{:?}",
        h.log()
    );
    // The answerable ones still answer, and the instance steps on.
    assert_eq!(h.status(FMI2_DO_STEP_STATUS), (OK, OK));
    assert_eq!(h.last_successful_time(), (OK, 0.5));
    assert_eq!(h.do_step(0.5, 0.5), OK, "{:?}", h.log());
    assert!(errors(&h).is_empty(), "{:?}", errors(&h));
}

#[test]
fn set_fmu_state_recovers_from_an_error() {
    let mut h = ready();
    assert_eq!(h.set_real(&[U], &[1.0]), OK);
    assert_eq!(h.do_step(0.0, 1.0), OK);
    let (_, saved) = h.get_state();
    let saved = saved.unwrap();
    let reference: Vec<u64> = (1..4)
        .map(|i| {
            assert_eq!(h.do_step(f64::from(i), 1.0), OK);
            h.get_real(&[Y]).1[0].to_bits()
        })
        .collect();
    // A refused value is fmi2Error and puts the instance in the error state...
    assert_eq!(h.set_real(&[U], &[f64::NAN]), ERROR);
    assert_eq!(h.do_step(4.0, 1.0), ERROR, "no step after an error");
    // ...where values can still be read, and a state stored before restores it.
    assert_eq!(h.get_real(&[Y]), (OK, vec![f64::from_bits(reference[2])]));
    assert_eq!(h.get_state().0, ERROR, "no new state in the error state");
    assert_eq!(h.set_state(&saved), OK, "{:?}", h.log());
    let again: Vec<u64> = (1..4)
        .map(|i| {
            assert_eq!(h.do_step(f64::from(i), 1.0), OK, "{:?}", h.log());
            h.get_real(&[Y]).1[0].to_bits()
        })
        .collect();
    assert_eq!(again, reference, "continues as from the stored state");
}

#[test]
fn after_a_discard_outputs_hold_their_last_finite_value() {
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.set_real(&[NAN_AT], &[1.0]), OK);
    assert_eq!(h.set_real(&[U], &[0.5]), OK);
    h.init(0.0, None);
    assert_eq!(h.do_step(0.0, 1.0), OK);
    let y = h.get_real(&[Y]).1[0];
    assert_eq!(y, 1.0 + 2.0 * 0.5);
    assert_eq!(h.do_step(1.0, 1.0), DISCARD);
    let (s, v) = h.get_real(&[Y, T_SEEN, K2]);
    assert_eq!(s, OK);
    assert!(v.iter().all(|x| x.is_finite()), "{v:?}");
    assert_eq!(v[0], y);
    // The held value survives a state round trip through bytes.
    let (_, st) = h.get_state();
    let (_, blob) = h.serialize(&st.unwrap());
    let mut fresh = Harness::<Toy>::new("fresh");
    let (s, restored) = fresh.deserialize(&blob);
    assert_eq!(s, OK, "{:?}", fresh.log());
    assert_eq!(fresh.set_state(&restored.unwrap()), OK);
    assert_eq!(fresh.get_real(&[Y]), (OK, vec![y]));
}

#[test]
fn the_time_tolerance_is_a_few_ulps_or_a_tiny_fraction_of_the_step() {
    let t0 = 1.7e9;
    let mut h = Harness::<Toy>::new("toy");
    h.init(t0, None);
    // One second off at t = 1.7e9 (1e-9·t would have accepted half a second more).
    assert_eq!(h.do_step(t0 + 1.0, 1.0), ERROR);
    assert!(
        errors(&h)
            .iter()
            .any(|m| m.contains("does not match the FMU time"))
    );
    // A millisecond off is still far more than round-off.
    let mut h = Harness::<Toy>::new("toy");
    h.init(t0, None);
    assert_eq!(h.do_step(t0 + 1e-3, 1.0), ERROR);
    // A few ulps are round-off.
    let mut h = Harness::<Toy>::new("toy");
    h.init(t0, None);
    let ulp = f64::from_bits(t0.to_bits() + 1) - t0;
    assert_eq!(h.do_step(t0 + 4.0 * ulp, 1.0), OK, "{:?}", h.log());
    // At t = 0 the fraction of the step is what counts.
    let mut h = ready();
    assert_eq!(h.do_step(1e-12, 0.5), OK, "{:?}", h.log());
    let mut h = ready();
    assert_eq!(h.do_step(1e-6, 0.5), ERROR);
}

#[test]
fn steps_that_cannot_advance_time_are_refused() {
    for (t, step) in [(1e17, 1.0), (1e9, 1e-9), (28800.0, 1e-13)] {
        assert_eq!(t + step, t);
        let mut h = Harness::<Toy>::new("toy");
        h.init(t, None);
        assert_eq!(h.do_step(t, step), ERROR, "({t}, {step})");
        assert!(
            errors(&h)
                .iter()
                .any(|m| m.contains("does not advance time")),
            "({t}, {step}): {:?}",
            errors(&h)
        );
    }
}

#[test]
fn a_step_needing_more_work_than_the_limit_is_refused_naming_it() {
    // The toy declares one unit per microsecond of step.
    let longest = MAX_WORK_PER_STEP * TOY_SUBSTEP;
    let mut h = ready();
    assert_eq!(h.do_step(0.0, longest), OK, "{:?}", h.log());
    for step in [longest * 1.001, 1e308] {
        let mut h = ready();
        assert_eq!(h.do_step(0.0, step), ERROR, "{step}");
        let errs = errors(&h);
        assert!(
            errs.iter().any(|m| m.contains("toy substeps of 1 us")
                && m.contains("more than the limit of 1e7 per fmi2DoStep")),
            "{errs:?}"
        );
    }
}

#[test]
fn cancel_step_explains_that_steps_are_synchronous() {
    let mut h = ready();
    assert_eq!(h.cancel_step(), ERROR);
    let errs = errors(&h);
    assert!(
        errs.iter()
            .any(|m| m.contains("fmi2CancelStep") && m.contains("steps are synchronous")),
        "{errs:?}"
    );
}

#[test]
fn foreign_stale_and_garbage_state_pointers_are_refused_without_a_crash() {
    let mut a = ready();
    let mut b = ready();
    let (_, from_b) = b.get_state();
    let from_b = from_b.unwrap();
    let (_, freed) = a.get_state();
    let freed = freed.unwrap();
    let freed_ptr = freed.as_ptr();
    assert_eq!(a.free_state(freed), OK);
    let garbage = 0x10 as fmi2FMUstate;
    for (what, p) in [
        ("0x10", garbage),
        ("another instance's", from_b.as_ptr()),
        ("a freed", freed_ptr),
    ] {
        // fmi2GetFMUstate with *FMUstate already set: it must be one of ours.
        let mut h = ready();
        let (s, out) = h.update_state_ptr(p);
        assert_eq!((s, out), (ERROR, p), "get into {what} state");
        let errs = errors(&h);
        assert!(
            errs.iter()
                .any(|m| m.contains("not a state of this instance")),
            "{what}: {errs:?}"
        );
        for (call, st) in [
            ("set", {
                let mut h = ready();
                h.set_state(&StateHandle::from_raw(p))
            }),
            ("free", {
                let mut h = ready();
                h.free_state(StateHandle::from_raw(p))
            }),
            ("serialize", {
                let mut h = ready();
                h.serialize(&StateHandle::from_raw(p)).0
            }),
        ] {
            assert_eq!(st, ERROR, "{call} {what} state");
        }
    }
    // Freeing NULL is fine; the other instance's state still works there.
    assert_eq!(
        a.free_state(StateHandle::from_raw(std::ptr::null_mut())),
        OK
    );
    assert_eq!(b.set_state(&from_b), OK);
    assert_eq!(b.do_step(0.0, 0.5), OK);
}

#[test]
fn deserialized_states_are_validated_like_a_parameter_set() {
    let guid = fmu_export::guid::<Toy>();
    let mut h = ready();
    let (_, s) = h.get_state();
    let (_, blob) = h.serialize(&s.unwrap());
    let genuine = codec::decode::<Toy>(&guid, &blob).unwrap();
    type Forge = fn(&mut fmu_export::instance::Snapshot<Toy>);
    let cases: [(&str, Forge); 7] = [
        // k·n = 120 > 50: refused by the model's validation once initialised.
        ("p.k = 40: p.k · p.n must not exceed 50", |s| {
            s.model.k = 40.0
        }),
        ("p.n = 0: below the minimum 1", |s| s.model.n = 0),
        ("p.k = NaN: the value is not finite", |s| {
            s.model.k = f64::NAN
        }),
        ("count = -1: must not be negative", |s| s.model.count = -1),
        ("time NaN is not finite", |s| s.time = f64::NAN),
        ("held output values", |s| s.held[0] = f64::INFINITY),
        ("held output values", |s| s.held.clear()),
    ];
    for (needle, forge) in cases {
        let mut forged = genuine.clone();
        forge(&mut forged);
        let (st, handle) = h.deserialize(&codec::encode(&guid, &forged));
        assert_eq!((st, handle.is_none()), (ERROR, true), "{needle}");
        let errs = errors(&h);
        assert!(
            errs.iter()
                .any(|m| m.contains("fmi2DeSerializeFMUstate") && m.contains(needle)),
            "{needle}: {errs:?}"
        );
        assert_eq!(h.reset(), OK);
        h.init(0.0, None);
    }
    // Before initialisation a parameter set may still be invalid (it is checked when
    // initialisation ends), so such a state restores.
    let mut early = genuine.clone();
    early.model.k = 40.0;
    early.state = State::Instantiated;
    let (st, handle) = h.deserialize(&codec::encode(&guid, &early));
    assert_eq!(st, OK, "{:?}", h.log());
    assert_eq!(h.set_state(&handle.unwrap()), OK);
    assert_eq!(h.enter_init(), OK);
    assert_eq!(h.exit_init(), ERROR, "and is refused there");
}

#[test]
fn tunables_set_while_stepping_pass_the_whole_set_validation() {
    let mut h = ready();
    assert_eq!(h.set_real(&[GAIN], &[5.0]), OK, "{:?}", h.log());
    // 20 breaks both rules on the gain: both are named, and nothing changes.
    assert_eq!(h.set_real(&[U, GAIN], &[1.0, 20.0]), ERROR);
    let errs = errors(&h);
    for needle in [
        "p.gain = 20: must not exceed 10·p.k = 10",
        "p.gain = 20: p.gain · p.n must not exceed 25",
        "2 invalid parameter value(s)",
    ] {
        assert!(
            errs.iter()
                .any(|m| m.contains("fmi2SetReal") && m.contains(needle)),
            "{needle}: {errs:?}"
        );
    }
    assert_eq!(h.get_real(&[GAIN, U]), (OK, vec![5.0, 0.0]), "rolled back");
}

#[test]
fn discard_messages_honour_logging_off_errors_do_not() {
    let mut h = Harness::<Toy>::try_instantiate("quiet", None, 1, false).unwrap();
    assert_eq!(h.set_real(&[NAN_AT], &[0.0]), OK);
    h.init(0.0, None);
    assert_eq!(h.do_step(0.0, 1.0), DISCARD);
    assert!(h.log().is_empty(), "{:?}", h.log());
    assert_eq!(h.do_step(1.0, 1.0), ERROR);
    assert_eq!(h.log().len(), 1, "{:?}", h.log());
    assert_eq!(h.log()[0].category, "logStatusError");
}

#[test]
fn a_non_utf8_instance_name_comes_back_byte_for_byte() {
    let name = b"M\xfcller";
    let mut h = Harness::<Toy>::try_instantiate_bytes(name, None, 1, true).unwrap();
    assert_eq!(h.do_step(0.0, 1.0), ERROR);
    let log = h.log();
    assert!(!log.is_empty());
    for r in &log {
        assert_eq!(r.instance_bytes, name, "{r:?}");
    }
}

#[test]
fn unknown_categories_warn_and_the_known_ones_apply() {
    let mut h = Harness::<Toy>::new("toy");
    h.clear_log();
    assert_eq!(
        h.set_debug_logging(
            true,
            &["logStatusDiscard", "logStatusPending", "logNothing"]
        ),
        WARNING
    );
    let log = h.log();
    assert!(
        log.iter()
            .any(|r| r.status == WARNING
                && r.message.contains("\"logStatusPending\", \"logNothing\"")),
        "{log:?}"
    );
    // Not the error state, and only discard messages (and errors) are delivered now.
    assert_eq!(h.set_real(&[NAN_AT], &[0.0]), OK);
    h.clear_log();
    h.init(0.0, None);
    assert!(h.log().is_empty(), "logEvents is off: {:?}", h.log());
    assert_eq!(h.do_step(0.0, 1.0), DISCARD);
    assert!(!h.log().is_empty());
    assert!(
        h.log().iter().all(|r| r.category == "logStatusDiscard"),
        "{:?}",
        h.log()
    );
    // The standard's names this FMU declares.
    let md = fmu_export::model_description::<Toy>().to_xml();
    for name in [
        "logEvents",
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
        "logStatusFatal",
        "logAll",
    ] {
        assert!(md.contains(&format!("<Category name=\"{name}\"")), "{name}");
    }
}

#[test]
fn logging_on_alone_logs_events_and_statuses_but_traces_no_step() {
    let mut h = ready(); // instantiated with loggingOn = true
    h.clear_log();
    assert_eq!(h.set_real(&[U], &[-1.0]), OK);
    for i in 0..4 {
        assert_eq!(h.do_step(f64::from(i) * 0.5, 0.5), OK);
    }
    let log = h.log();
    assert!(log.iter().all(|r| r.category != "logAll"), "{log:?}");
    // y = 1 falls below zero in the third step: one event.
    let events: Vec<_> = log.iter().filter(|r| r.category == "logEvents").collect();
    assert_eq!(events.len(), 1, "{log:?}");
    assert!(
        events[0].message.contains("y changed sign"),
        "{:?}",
        events[0]
    );
    // The same after fmi2SetDebugLogging(true) with no categories.
    let mut h = Harness::<Toy>::try_instantiate("toy", None, 1, false).unwrap();
    assert_eq!(h.set_debug_logging(true, &[]), OK);
    h.init(0.0, None);
    assert_eq!(h.do_step(0.0, 0.5), OK);
    assert!(h.log().iter().any(|r| r.category == "logEvents"));
    assert!(h.log().iter().all(|r| r.category != "logAll"));
}

#[test]
fn events_are_not_even_asked_for_when_logging_is_off() {
    let calls = || REPORT_CALLS.with(std::cell::Cell::get);
    let run = |h: &mut Harness<Toy>| {
        h.init(0.0, None);
        assert_eq!(h.set_real(&[U], &[-1.0]), OK);
        let before = calls();
        for i in 0..4 {
            assert_eq!(h.do_step(f64::from(i) * 0.5, 0.5), OK);
        }
        calls() - before
    };
    let mut quiet = Harness::<Toy>::try_instantiate("quiet", None, 1, false).unwrap();
    assert_eq!(run(&mut quiet), 0);
    assert!(quiet.log().is_empty());
    let mut loud = Harness::<Toy>::try_instantiate("loud", None, 1, false).unwrap();
    assert_eq!(loud.set_debug_logging(true, &["logEvents"]), OK);
    assert_eq!(run(&mut loud), 4);
    assert!(
        loud.log()
            .iter()
            .any(|r| r.category == "logEvents" && r.message.contains("y changed sign"))
    );
}
