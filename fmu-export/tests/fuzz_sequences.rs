//! Property-based fuzzing of the export layer with the toy model, which can also
//! panic (fmi2Fatal) and produce a non-finite output (fmi2Discard), so that every
//! state of the machine is visited. See `fuzz/mod.rs`.

mod fuzz;
mod toy;

use fuzz::Target;
use toy::*;

static TOY: Target = Target {
    // Panics and non-finite outputs at times the runs reach, now and then.
    restricted: &[
        (PANIC_AT, &[-1.0, -1.0, -1.0, -1.0, 0.0, 28805.0, 43210.0]),
        (NAN_AT, &[-1.0, -1.0, 0.0, 28803.0]),
    ],
    may_fail: true,
    finite_outputs: false,
};

#[test]
fn random_call_sequences_never_crash_and_follow_the_state_machine() {
    // The toy's panics are caught by the layer; keep them out of the test output.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !info.to_string().contains("toy panics") {
            default_hook(info);
        }
    }));
    let n = fuzz::cases(2000);
    let calls = fuzz::fuzz::<Toy>(&TOY, n, 80);
    let (states, statuses) = (fuzz::states_seen(), fuzz::statuses_seen());
    eprintln!(
        "toy: {n} random sequences, {calls} FMI calls; calls per state (Instantiated .. Fatal) {states:?}, statuses (OK .. Fatal) {statuses:?}"
    );
    // Every state was visited and every status came back (fmi2Warning only from
    // unknown log categories, which the run checks).
    assert!(states.iter().all(|&c| c > 0), "{states:?}");
    assert!(statuses.iter().all(|&c| c > 0), "{statuses:?}");
}
