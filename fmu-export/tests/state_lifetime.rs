//! FMI.md item 30: FMU states a master never frees are freed with their instance.
//! Its own test binary: the counting allocator is global.

mod toy;

use fmu_export::harness::{CountingAlloc, Harness};
use toy::*;

#[global_allocator]
static ALLOC: CountingAlloc = CountingAlloc;

/// Instantiate, take `states` FMU states (one deserialized), free the instance only.
fn cycle(states: usize) {
    let mut h = Harness::<Toy>::try_instantiate("cycle", None, 1, false).unwrap();
    h.init(0.0, None);
    assert_eq!(h.do_step(0.0, 0.5), 0);
    let mut blob = Vec::new();
    for _ in 0..states {
        let (s, st) = h.get_state();
        assert_eq!(s, 0);
        blob = h.serialize(&st.unwrap()).1;
    }
    let (s, _) = h.deserialize(&blob);
    assert_eq!(s, 0);
    h.forget_states();
}

#[test]
fn states_never_freed_by_the_master_are_freed_with_the_instance() {
    cycle(3); // anything set up lazily on first use is not a leak
    let before = CountingAlloc::live_bytes();
    for _ in 0..2_000 {
        cycle(3);
    }
    let leaked = CountingAlloc::live_bytes() - before;
    assert_eq!(
        leaked, 0,
        "{leaked} bytes still allocated after 2,000 cycles"
    );
}
