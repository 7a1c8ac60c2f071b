//! A program for valgrind (tests/importer/tests/valgrind.rs): the coupled design day
//! through the `fmi` crate's importer, then abuse of both shared libraries through
//! their C ABI (illegal calls in every state, bad values, NULL and foreign pointers,
//! FMU states got, set, serialized, corrupted and freed), then instantiate/free
//! cycles. Exits non-zero if any call answers other than expected.
//!
//! ```sh
//! memcheck [--start S] [--stop S] [--cycles N]
//! ```

#[path = "../../tests/common/mod.rs"]
mod common;

use common::*;
use cosim::{Config, Fmu, Run};

fn expect(what: &str, got: fmi2Status, want: fmi2Status) {
    if got != want {
        eprintln!("memcheck: {what}: status {got}, expected {want}");
        std::process::exit(1);
    }
}

/// One instance through every phase, with illegal calls and bad values on the way.
fn abuse(lib: &Lib, other: &Lib, name: &str) {
    let c = lib.instantiate(name);
    let o = other.instantiate(&format!("{name}-other"));
    let (input, output) = match lib.model {
        "BpvPlant" => (lib.vr("u_cmd"), lib.vr("beta")),
        _ => (lib.vr("I_av"), lib.vr("u_cmd")),
    };
    expect("step before init", c.do_step(T0, 1.0), ERROR);
    expect("get while in error", c.get_real(&[output]).0, OK);
    expect("reset", c.reset(), OK);
    expect("NaN", c.set_real(&[input], &[f64::NAN]), ERROR);
    expect("reset", c.reset(), OK);
    expect(
        "unknown vr",
        c.set_real(&[input, 987_654], &[0.0, 0.0]),
        ERROR,
    );
    expect("reset", c.reset(), OK);
    let (_keep, cats) = c_strings(&["logAll", "%s%s%n"]);
    // SAFETY: two valid strings.
    let st = unsafe { lib.b.fmi2SetDebugLogging(c.c, 1, 2, cats.as_ptr()) };
    expect("unknown category", st, WARNING);
    expect("reset", c.reset(), OK);
    c.init(T0, Some(T1));
    expect("terminate twice (1)", c.exit_init(), ERROR);
    expect("reset", c.reset(), OK);
    c.init(T0, Some(T1));
    let mut states = Vec::new();
    for k in 0..20 {
        let t = T0 + f64::from(k);
        expect("set", c.set_real(&[input], &[f64::from(k % 3)]), OK);
        expect("step", c.do_step(t, 1.0), OK);
        if k % 5 == 0 {
            let (st, s) = c.get_state();
            expect("get state", st, OK);
            states.push(s);
        }
    }
    // Update one state in place, serialize all, restore from bytes.
    let mut reuse = states[0];
    // SAFETY: `reuse` is a live state of this instance; the FMU overwrites it in place.
    expect(
        "update state",
        unsafe { lib.b.fmi2GetFMUstate(c.c, &mut reuse) },
        OK,
    );
    for &s in &states {
        let (st, blob) = c.serialize(s);
        expect("serialize", st, OK);
        let (st, mut d) = c.deserialize(&blob);
        expect("deserialize", st, OK);
        expect("set state", c.set_state(d), OK);
        expect("free state", c.free_state(&mut d), OK);
        for bad in [&blob[..blob.len() - 3], &blob[..7], &[]] {
            let (st, d) = c.deserialize(bad);
            expect("truncated blob", st, ERROR);
            assert!(d.is_null());
            expect("reset", c.reset(), OK);
        }
        let mut flipped = blob.clone();
        flipped[blob.len() / 2] ^= 0x40;
        expect("corrupted blob", c.deserialize(&flipped).0, ERROR);
        expect("reset", c.reset(), OK);
        let (st, blob_o) = {
            o.init(T0, Some(T1));
            let (_, mut os) = o.get_state();
            let r = o.serialize(os);
            o.free_state(&mut os);
            expect("reset other", o.reset(), OK);
            r
        };
        expect("serialize other", st, OK);
        expect("foreign blob", c.deserialize(&blob_o).0, ERROR);
        expect("reset", c.reset(), OK);
        expect("foreign component", call_step(lib, o.c), ERROR);
    }
    expect("reset", c.reset(), OK);
    for mut s in states {
        expect("free state", c.free_state(&mut s), OK);
    }
    c.init(T0, Some(T1));
    expect("step", c.do_step(T0, 1.0), OK);
    expect("terminate", c.terminate(), OK);
    expect("terminate twice", c.terminate(), ERROR);
    // SAFETY: NULL is allowed.
    unsafe { lib.b.fmi2FreeInstance(null_component()) };
}

fn call_step(lib: &Lib, c: fmi2Component) -> fmi2Status {
    // SAFETY: a live component, of the other library: refused by its tag.
    unsafe { lib.b.fmi2DoStep(c, T0, 1.0, 1) }
}

fn main() {
    let (mut start, mut stop, mut cycles) = (T0, T1, 200u32);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| panic!("{a} needs a value"));
        match a.as_str() {
            "--start" => start = value().parse().expect("seconds"),
            "--stop" => stop = value().parse().expect("seconds"),
            "--cycles" => cycles = value().parse().expect("a count"),
            other => panic!("unknown argument {other:?}"),
        }
    }
    // The coupled run, as a user's master would drive it.
    {
        let plant = Fmu::load("BpvPlant").unwrap_or_else(|e| panic!("{e}"));
        let controller = Fmu::load("BpvController").unwrap_or_else(|e| panic!("{e}"));
        let mut run = Run::design_day(&plant, &controller, Config::DualMode);
        run.start = start;
        run.stop = stop;
        let s = run
            .simulate(|_, _, _, _| {})
            .unwrap_or_else(|e| panic!("{e}"));
        println!("coupled run {start}..{stop}: E_net = {} J", s.e_net);
    }
    let plant = Lib::load("BpvPlant");
    let controller = Lib::load("BpvController");
    abuse(&plant, &controller, "plant");
    abuse(&controller, &plant, "controller");
    for k in 0..cycles {
        for lib in [&plant, &controller] {
            let c = lib.instantiate(&format!("cycle{}", k % 2));
            c.init(T0, Some(T1));
            expect("cycle step", c.do_step(T0, 1.0), OK);
            let (_, mut s) = c.get_state();
            expect("cycle free state", c.free_state(&mut s), OK);
        }
    }
    drop((plant, controller));
    forget_all();
    println!("memcheck: all calls answered as expected; {cycles} instantiate/free cycles");
}
