//! FMI.md items 21 and 23 details found by abuse testing, on the toy
//! model: fmi2SetDebugLogging with categories enables only those; FMU states can be
//! freed after a caught panic; a serialized state claiming the error or fatal state
//! (which fmi2GetFMUstate never saves) is refused.

mod toy;

use fmu_export::codec;
use fmu_export::harness::Harness;
use fmu_export::instance::State;
use toy::*;

const OK: u32 = 0;
const ERROR: u32 = 3;
const FATAL: u32 = 4;

#[test]
fn listed_categories_are_the_only_ones_logged() {
    let mut h = Harness::<Toy>::try_instantiate("toy", None, 1, false).unwrap();
    assert_eq!(h.set_debug_logging(true, &["logEvents"]), OK);
    h.init(0.0, None);
    assert!(h.log().iter().any(|r| r.category == "logEvents"));
    h.clear_log();
    assert_eq!(h.do_step(0.0, 0.5), OK);
    assert!(
        h.log().is_empty(),
        "logEvents only, but the step was traced: {:?}",
        h.log()
    );
    // logAll then traces; switching logging off keeps only the errors.
    assert_eq!(h.set_debug_logging(true, &["logAll"]), OK);
    assert_eq!(h.do_step(0.5, 0.5), OK);
    assert!(h.log().iter().any(|r| r.category == "logAll"));
    assert_eq!(h.set_debug_logging(false, &[]), OK);
    h.clear_log();
    assert_eq!(h.do_step(1.0, 0.5), OK);
    assert_eq!(h.do_step(9.0, 0.5), ERROR);
    assert_eq!(h.log().len(), 1, "{:?}", h.log());
    assert_eq!(h.log()[0].category, "logStatusError");
}

#[test]
fn states_can_be_freed_after_a_caught_panic() {
    let mut h = Harness::<Toy>::new("toy");
    assert_eq!(h.set_real(&[PANIC_AT], &[1.0]), OK);
    h.init(0.0, None);
    let (_, a) = h.get_state();
    let (_, b) = h.get_state();
    assert_eq!(h.do_step(0.0, 1.0), OK);
    assert_eq!(h.do_step(1.0, 1.0), FATAL);
    // The master still owns its states and gives them back.
    assert_eq!(h.free_state(a.unwrap()), OK);
    assert_eq!(h.free_state(b.unwrap()), OK);
    assert_eq!(h.do_step(2.0, 1.0), ERROR, "nothing else after fatal");
    assert_eq!(h.reset(), OK);
}

#[test]
fn a_blob_recording_the_error_or_fatal_state_is_refused() {
    let mut h = Harness::<Toy>::new("toy");
    h.init(0.0, None);
    let (_, s) = h.get_state();
    let (_, blob) = h.serialize(&s.unwrap());
    let guid = fmu_export::guid::<Toy>();
    let mut snapshot = codec::decode::<Toy>(&guid, &blob).unwrap();
    for state in [State::Error, State::Fatal] {
        snapshot.state = state;
        let forged = codec::encode(&guid, &snapshot);
        let (st, handle) = h.deserialize(&forged);
        assert_eq!((st, handle.is_none()), (ERROR, true), "{state:?}");
        assert!(
            h.last_message().unwrap().contains("never saves"),
            "{:?}",
            h.log()
        );
        assert_eq!(h.reset(), OK);
        h.init(0.0, None);
    }
    // Every state fmi2GetFMUstate can save restores.
    for state in [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::Terminated,
    ] {
        snapshot.state = state;
        let (st, handle) = h.deserialize(&codec::encode(&guid, &snapshot));
        assert_eq!(st, OK, "{state:?}");
        assert_eq!(h.set_state(&handle.unwrap()), OK);
        assert_eq!(h.reset(), OK);
        h.init(0.0, None);
    }
}
