//! Call-sequence and pointer abuse of both packaged FMUs through their C ABI, from
//! Rust (the shared libraries loaded by the `fmi` crate's importer): every FMI 2.0
//! function in every state, NULL and foreign pointers, `fmi2Instantiate` refusals,
//! FMU-state blobs (FMI.md items 13, 14, 18, 20, 23).

mod common;

use std::ffi::c_char;

use common::*;
use fmi::fmi2::binding as b;
use fmu_export::FmuModel;
use fmu_export::codec;
use fmu_export::instance::State;

/// The 29 functions whose legality depends on the state. The other five
/// (fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate, fmi2FreeInstance,
/// fmi2Reset) are legal everywhere and tested separately.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Func {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

const FUNCS: [Func; 29] = {
    use Func::*;
    [
        SetDebugLogging,
        SetupExperiment,
        EnterInitializationMode,
        ExitInitializationMode,
        Terminate,
        GetReal,
        GetInteger,
        GetBoolean,
        GetString,
        SetReal,
        SetInteger,
        SetBoolean,
        SetString,
        GetFmuState,
        SetFmuState,
        FreeFmuState,
        SerializedFmuStateSize,
        SerializeFmuState,
        DeSerializeFmuState,
        GetDirectionalDerivative,
        SetRealInputDerivatives,
        GetRealOutputDerivatives,
        DoStep,
        CancelStep,
        GetStatus,
        GetRealStatus,
        GetIntegerStatus,
        GetBooleanStatus,
        GetStringStatus,
    ]
};

/// The states a packaged FMU can be driven into from outside (Fatal needs a panic,
/// which these models never raise; the export layer's own tests cover it).
const STATES: [State; 6] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepFailed,
    State::Terminated,
    State::Error,
];

impl Func {
    fn c_name(self) -> String {
        format!("fmi2{self:?}").replace("FmuState", "FMUstate")
    }

    /// The FMI 2.0 co-simulation state table (standard section 4.2.4), written out
    /// here independently of the export layer's table.
    fn allowed(self, s: State) -> bool {
        use Func::*;
        use State::*;
        match self {
            SetDebugLogging => s != Fatal,
            SetupExperiment | EnterInitializationMode => s == Instantiated,
            ExitInitializationMode => s == InitializationMode,
            Terminate => matches!(s, StepComplete | StepFailed),
            GetReal | GetInteger | GetBoolean | GetString => {
                matches!(
                    s,
                    InitializationMode | StepComplete | StepFailed | Terminated | Error
                )
            }
            SetReal | SetInteger | SetBoolean | SetString | SetRealInputDerivatives => {
                matches!(s, Instantiated | InitializationMode | StepComplete)
            }
            GetFmuState | SerializedFmuStateSize | SerializeFmuState | DeSerializeFmuState => {
                !matches!(s, Error | Fatal)
            }
            // Also the way back from fmi2Error (FMI 2.0.2 section 2.1.3).
            SetFmuState => s != Fatal,
            FreeFmuState => true,
            GetDirectionalDerivative => {
                matches!(
                    s,
                    InitializationMode | StepComplete | StepFailed | Terminated
                )
            }
            GetRealOutputDerivatives => matches!(s, StepComplete | StepFailed | Terminated),
            DoStep => s == StepComplete,
            CancelStep => false,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                matches!(s, StepComplete | StepFailed | Terminated)
            }
        }
    }

    /// Whether a legal call with valid arguments succeeds: the capabilities declared
    /// false are refused (fmi2Error).
    fn provided(self) -> bool {
        use Func::*;
        !matches!(
            self,
            GetDirectionalDerivative
                | SetRealInputDerivatives
                | GetRealOutputDerivatives
                | CancelStep
        )
    }

    /// The status queries of kinds that synchronous steps do not have: fmi2Discard,
    /// and the instance stays usable.
    fn unanswerable(self) -> bool {
        matches!(self, Func::GetIntegerStatus | Func::GetStringStatus)
    }
}

/// Variables used for the calls.
struct Vars {
    output: u32,
    input: u32,
    integer: u32,
    booleans: Vec<u32>,
}

fn vars(lib: &Lib) -> Vars {
    match lib.model {
        "BpvPlant" => Vars {
            output: lib.vr("beta"),
            input: lib.vr("u_cmd"),
            integer: lib.vr("site.day_of_year"),
            booleans: vec![lib.vr("at_limit"), lib.vr("mech.start_aligned")],
        },
        _ => Vars {
            output: lib.vr("u_cmd"),
            input: lib.vr("I_av"),
            integer: lib.vr("mode"),
            booleans: vec![],
        },
    }
}

/// Call `f` on component `c` of `lib` with valid arguments. An FMU state passed to `c`
/// is `own`, one `c` handed out (states belong to their instance); blobs come from
/// `aux`, an instance of the same FMU in StepComplete. Whatever `f` creates is freed
/// through `c`, or with it.
fn call(
    lib: &Lib,
    c: fmi2Component,
    f: Func,
    aux: &Comp,
    own: fmi2FMUstate,
    v: &Vars,
    t: f64,
) -> fmi2Status {
    let bd = &lib.b;
    let (out, inp, int) = ([v.output], [v.input], [v.integer]);
    // SAFETY: every pointer is valid for the count passed with it; `c` is NULL, live,
    // or (in the foreign-pointer test) a live component of the other FMU.
    unsafe {
        match f {
            Func::SetDebugLogging => bd.fmi2SetDebugLogging(c, 1, 0, std::ptr::null()),
            Func::SetupExperiment => bd.fmi2SetupExperiment(c, 0, 0.0, T0, 1, T0 + 86400.0),
            Func::EnterInitializationMode => bd.fmi2EnterInitializationMode(c),
            Func::ExitInitializationMode => bd.fmi2ExitInitializationMode(c),
            Func::Terminate => bd.fmi2Terminate(c),
            Func::GetReal => {
                let mut x = [0.0];
                bd.fmi2GetReal(c, out.as_ptr(), 1, x.as_mut_ptr())
            }
            Func::GetInteger => {
                let mut x = [0];
                bd.fmi2GetInteger(c, int.as_ptr(), 1, x.as_mut_ptr())
            }
            Func::GetBoolean => {
                let mut x = vec![0; v.booleans.len()];
                bd.fmi2GetBoolean(c, v.booleans.as_ptr(), x.len(), x.as_mut_ptr())
            }
            Func::GetString => bd.fmi2GetString(c, std::ptr::null(), 0, std::ptr::null_mut()),
            Func::SetReal => bd.fmi2SetReal(c, inp.as_ptr(), 1, [0.0].as_ptr()),
            Func::SetInteger => bd.fmi2SetInteger(c, std::ptr::null(), 0, std::ptr::null()),
            Func::SetBoolean => bd.fmi2SetBoolean(c, std::ptr::null(), 0, std::ptr::null()),
            Func::SetString => bd.fmi2SetString(c, std::ptr::null(), 0, std::ptr::null()),
            Func::GetFmuState => {
                let mut s: fmi2FMUstate = std::ptr::null_mut();
                let st = bd.fmi2GetFMUstate(c, &mut s);
                if !s.is_null() {
                    assert_eq!(bd.fmi2FreeFMUstate(c, &mut s), OK);
                }
                st
            }
            Func::SetFmuState => bd.fmi2SetFMUstate(c, own),
            Func::FreeFmuState => {
                let mut s = own;
                let st = bd.fmi2FreeFMUstate(c, &mut s);
                if !own.is_null() {
                    assert_eq!(st == OK, s.is_null(), "freed iff OK");
                }
                st
            }
            Func::SerializedFmuStateSize => {
                let mut n = 0usize;
                let st = bd.fmi2SerializedFMUstateSize(c, own, &mut n);
                assert!(st != OK || n > 0);
                st
            }
            Func::SerializeFmuState => {
                let mut n = 0usize;
                bd.fmi2SerializedFMUstateSize(c, own, &mut n);
                let mut buf = vec![0u8; n.max(1)];
                bd.fmi2SerializeFMUstate(c, own, buf.as_mut_ptr().cast(), buf.len())
            }
            Func::DeSerializeFmuState => {
                let (_, mut s) = aux.get_state();
                let (_, blob) = aux.serialize(s);
                assert_eq!(aux.free_state(&mut s), OK);
                let mut d: fmi2FMUstate = std::ptr::null_mut();
                let st = bd.fmi2DeSerializeFMUstate(c, blob.as_ptr().cast(), blob.len(), &mut d);
                assert_eq!(st == OK, !d.is_null());
                if !d.is_null() {
                    assert_eq!(bd.fmi2FreeFMUstate(c, &mut d), OK);
                }
                st
            }
            Func::GetDirectionalDerivative => {
                let mut dz = [0.0];
                bd.fmi2GetDirectionalDerivative(
                    c,
                    out.as_ptr(),
                    1,
                    inp.as_ptr(),
                    1,
                    [1.0].as_ptr(),
                    dz.as_mut_ptr(),
                )
            }
            Func::SetRealInputDerivatives => {
                bd.fmi2SetRealInputDerivatives(c, inp.as_ptr(), 1, [1].as_ptr(), [0.0].as_ptr())
            }
            Func::GetRealOutputDerivatives => {
                let mut x = [0.0];
                bd.fmi2GetRealOutputDerivatives(c, out.as_ptr(), 1, [1].as_ptr(), x.as_mut_ptr())
            }
            Func::DoStep => bd.fmi2DoStep(c, t, 1.0, 1),
            Func::CancelStep => bd.fmi2CancelStep(c),
            Func::GetStatus => {
                let mut x = 99;
                bd.fmi2GetStatus(c, b::fmi2StatusKind_fmi2DoStepStatus, &mut x)
            }
            Func::GetRealStatus => {
                let mut x = 0.0;
                bd.fmi2GetRealStatus(c, b::fmi2StatusKind_fmi2LastSuccessfulTime, &mut x)
            }
            Func::GetIntegerStatus => {
                let mut x = 0;
                bd.fmi2GetIntegerStatus(c, b::fmi2StatusKind_fmi2DoStepStatus, &mut x)
            }
            Func::GetBooleanStatus => {
                let mut x = 0;
                bd.fmi2GetBooleanStatus(c, b::fmi2StatusKind_fmi2Terminated, &mut x)
            }
            Func::GetStringStatus => {
                let mut x: *const c_char = std::ptr::null();
                bd.fmi2GetStringStatus(c, b::fmi2StatusKind_fmi2PendingStatus, &mut x)
            }
        }
    }
}

/// Rewrite the machine state recorded in a serialized FMU state of model `M`.
fn with_machine_state<M: FmuModel>(guid: &str, blob: &[u8], state: State) -> Vec<u8> {
    let mut s = codec::decode::<M>(guid, blob).unwrap_or_else(|e| {
        panic!("the packaged FMU's state does not decode with the in-tree model ({e}): rebuild the FMUs")
    });
    s.state = state;
    codec::encode(guid, &s)
}

/// Drive `c` into `state`.
fn drive(c: &Comp, state: State) {
    match state {
        State::Instantiated => {}
        State::InitializationMode => {
            assert_eq!(c.setup(T0, Some(T1)), OK);
            assert_eq!(c.enter_init(), OK);
        }
        State::StepComplete => c.init(T0, Some(T1)),
        State::Terminated => {
            c.init(T0, Some(T1));
            assert_eq!(c.do_step(T0, 1.0), OK);
            assert_eq!(c.terminate(), OK);
        }
        State::Error => {
            assert_eq!(c.do_step(T0, 1.0), ERROR, "doStep before initialization");
        }
        State::StepFailed => {
            // A step that ends in fmi2Discard cannot be provoked in these models; the
            // state is reached by restoring a (genuine-format) state recorded as such.
            c.init(T0, Some(T1));
            let (_, mut s) = c.get_state();
            let (_, blob) = c.serialize(s);
            assert_eq!(c.free_state(&mut s), OK);
            let blob = match c.lib.model {
                "BpvPlant" => with_machine_state::<fmu_plant::Plant>(&c.lib.guid, &blob, state),
                _ => with_machine_state::<fmu_controller::Controller>(&c.lib.guid, &blob, state),
            };
            let (st, mut s) = c.deserialize(&blob);
            assert_eq!(st, OK, "{:?}", c.errors());
            assert_eq!(c.set_state(s), OK);
            assert_eq!(c.free_state(&mut s), OK);
            assert_eq!(c.terminated(), (OK, true), "in StepFailed");
        }
        State::Fatal => unreachable!(),
    }
}

fn table_for(model: &'static str) {
    let lib = Lib::load(model);
    let v = vars(&lib);
    let aux = lib.instantiate(&format!("{model}-aux"));
    aux.init(T0, Some(T1));
    // A bystander steps along with every abused instance; a twin steps the same
    // without abuse around it. They must stay equal bit for bit.
    let bystander = lib.instantiate(&format!("{model}-bystander"));
    let twin = lib.instantiate(&format!("{model}-twin"));
    bystander.init(T0, Some(T1));
    twin.init(T0, Some(T1));
    let mut t = T0;
    let (mut refused, mut accepted) = (0, 0);
    for state in STATES {
        for f in FUNCS {
            let name = format!("{model}-{state:?}-{f:?}");
            let c = lib.instantiate(&name);
            // A state of this instance, taken before it is driven anywhere.
            let (_, own) = c.get_state();
            drive(&c, state);
            c.clear_log();
            let st = call(&lib, c.c, f, &aux, own, &v, T0);
            let errs = c.errors();
            let fname = f.c_name();
            if !f.allowed(state) {
                assert_eq!(st, ERROR, "{fname} in {state:?}");
                let expected = format!("illegal call sequence: not allowed in state {state:?}");
                assert!(
                    errs.iter()
                        .any(|m| m.contains(&fname) && m.contains(&expected)),
                    "{fname} in {state:?}: no log line naming the function and the state: {errs:?}"
                );
                refused += 1;
            } else if f.unanswerable() {
                assert_eq!(st, DISCARD, "{fname} in {state:?}: {errs:?}");
                assert!(errs.is_empty(), "{fname} in {state:?}: {errs:?}");
                assert_eq!(c.terminated().0, OK, "{name}: usable after fmi2Discard");
            } else if f.provided() {
                assert_eq!(st, OK, "{fname} in {state:?}: {errs:?}");
                assert!(errs.is_empty(), "{fname} in {state:?}: {errs:?}");
                accepted += 1;
            } else {
                assert_eq!(st, ERROR, "{fname} in {state:?} is not provided");
                assert!(
                    errs.iter()
                        .any(|m| m.contains(&fname) && !m.contains("illegal call sequence")),
                    "{fname} in {state:?}: {errs:?}"
                );
            }
            if st == ERROR {
                // fmi2Error leaves the instance unusable until reset (item 18)...
                assert_eq!(c.do_step(T0, 1.0), ERROR, "{name}: usable after an error");
            }
            // ...and it still answers fmi2Reset, runs again, and frees on drop.
            assert_eq!(c.reset(), OK, "{name}");
            c.init(T0, Some(T1));
            assert_eq!(c.do_step(T0, 1.0), OK, "{name}: {:?}", c.errors());
            // Other instances are unaffected.
            assert_eq!(bystander.do_step(t, 1.0), OK);
            assert_eq!(twin.do_step(t, 1.0), OK);
            t += 1.0;
            assert_eq!(bystander.output_bits(), twin.output_bits());
        }
    }
    assert!(bystander.errors().is_empty(), "{:?}", bystander.errors());
    eprintln!("{model}: {refused} illegal calls refused, {accepted} legal calls accepted");
    // 6 states x 29 functions: 73 illegal, 85 legal, 16 legal but not provided or
    // not answerable.
    assert_eq!((refused, accepted), (73, 85), "{model}");
}

fn null_state() -> fmi2FMUstate {
    std::ptr::null_mut()
}

#[test]
fn plant_every_function_in_every_state() {
    table_for("BpvPlant");
}

#[test]
fn controller_every_function_in_every_state() {
    table_for("BpvController");
}

#[test]
fn the_table_agrees_with_the_export_layers_table() {
    use fmu_export::instance::{Call, allowed};
    let map = |f: Func| -> Option<Call> {
        Some(match f {
            Func::SetDebugLogging => Call::SetDebugLogging,
            Func::SetupExperiment => Call::SetupExperiment,
            Func::EnterInitializationMode => Call::EnterInitializationMode,
            Func::ExitInitializationMode => Call::ExitInitializationMode,
            Func::Terminate => Call::Terminate,
            Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => Call::Get,
            Func::SetReal | Func::SetInteger | Func::SetBoolean | Func::SetString => Call::Set,
            Func::GetFmuState => Call::GetFmuState,
            Func::SetFmuState => Call::SetFmuState,
            Func::FreeFmuState => Call::FreeFmuState,
            Func::SerializedFmuStateSize | Func::SerializeFmuState => Call::SerializeFmuState,
            Func::DeSerializeFmuState => Call::DeserializeFmuState,
            Func::GetDirectionalDerivative => Call::GetDirectionalDerivative,
            Func::SetRealInputDerivatives => Call::SetRealInputDerivatives,
            Func::GetRealOutputDerivatives => Call::GetRealOutputDerivatives,
            Func::DoStep => Call::DoStep,
            Func::CancelStep => Call::CancelStep,
            _ => Call::GetStatus,
        })
    };
    for f in FUNCS {
        for s in STATES.iter().copied().chain([State::Fatal]) {
            let call = map(f).unwrap();
            assert_eq!(allowed(call, s), f.allowed(s), "{f:?} in {s:?}");
        }
    }
}

#[test]
fn null_and_foreign_pointers_are_refused_without_harm() {
    let plant = Lib::load("BpvPlant");
    let ctrl = Lib::load("BpvController");
    let (pv, cv) = (vars(&plant), vars(&ctrl));
    let paux = plant.instantiate("null-plant-aux");
    let caux = ctrl.instantiate("null-ctrl-aux");
    paux.init(T0, Some(T1));
    caux.init(T0, Some(T1));
    let victim = ctrl.instantiate("null-ctrl-victim");
    let twin = ctrl.instantiate("null-ctrl-twin");
    victim.init(T0, Some(T1));
    twin.init(T0, Some(T1));
    for f in FUNCS {
        // NULL component: fmi2Error (there is no instance to log through).
        assert_eq!(
            call(&plant, null_component(), f, &paux, null_state(), &pv, T0),
            ERROR,
            "{f:?}"
        );
        assert_eq!(
            call(&ctrl, null_component(), f, &caux, null_state(), &cv, T0),
            ERROR,
            "{f:?}"
        );
        // A component of the other FMU, as a master that mixed up its pointers: the
        // plant's functions refuse the controller's instance, which is unharmed.
        let (_, own) = victim.get_state();
        let st = call(&plant, victim.c, f, &paux, own, &pv, T0);
        assert_eq!(st, ERROR, "{f:?}");
    }
    // SAFETY: NULL is allowed; a foreign pointer is refused by its tag.
    unsafe {
        plant.b.fmi2FreeInstance(null_component());
        assert_eq!(plant.b.fmi2Reset(null_component()), ERROR);
        assert_eq!(plant.b.fmi2Reset(victim.c), ERROR);
        plant.b.fmi2FreeInstance(victim.c);
    }
    assert!(victim.errors().is_empty(), "{:?}", victim.errors());
    for k in 0..5 {
        let t = T0 + f64::from(k);
        assert_eq!(victim.do_step(t, 1.0), OK);
        assert_eq!(twin.do_step(t, 1.0), OK);
    }
    assert_eq!(victim.output_bits(), twin.output_bits());

    // A state of the other FMU.
    let (_, mut foreign) = caux.get_state();
    assert_eq!(paux.set_state(foreign), ERROR);
    assert!(
        paux.errors()
            .iter()
            .any(|m| m.contains("fmi2SetFMUstate") && m.contains("not a state of this instance")),
        "{:?}",
        paux.errors()
    );
    assert_eq!(paux.reset(), OK);
    assert_eq!(paux.free_state(&mut foreign), ERROR, "not ours to free");
    assert!(!foreign.is_null());
    assert_eq!(caux.free_state(&mut foreign), OK);
    assert!(foreign.is_null());
    // Freeing NULL (or a pointer to NULL) is harmless.
    assert_eq!(caux.free_state(&mut foreign), OK);
    // SAFETY: a NULL pointer-to-state.
    assert_eq!(
        unsafe { ctrl.b.fmi2FreeFMUstate(caux.c, std::ptr::null_mut()) },
        OK
    );
    // NULL array pointers with a non-zero count.
    // SAFETY: the FMU checks for NULL before reading.
    unsafe {
        assert_eq!(
            ctrl.b
                .fmi2GetReal(caux.c, std::ptr::null(), 1, std::ptr::null_mut()),
            ERROR
        );
    }
    assert!(caux.errors().iter().any(|m| m.contains("is NULL")));
}

#[test]
fn instantiate_refuses_bad_arguments_and_logs_why() {
    for model in ["BpvPlant", "BpvController"] {
        let lib = Lib::load(model);
        let cb = Lib::callbacks();
        let cs = b::fmi2Type_fmi2CoSimulation;
        // (name to watch, instance name, fmuType, GUID, expected message)
        type Case<'a> = (&'a str, Option<&'a str>, u32, Option<&'a str>, &'a str);
        let cases: [Case; 4] = [
            (
                "wrong-guid",
                Some("wrong-guid"),
                cs,
                Some("{00000000-0000-0000-0000-000000000000}"),
                "does not match",
            ),
            ("null-guid", Some("null-guid"), cs, None, "fmuGUID is NULL"),
            (
                "model-exchange",
                Some("model-exchange"),
                b::fmi2Type_fmi2ModelExchange,
                Some(lib.guid.as_str()),
                "co-simulation",
            ),
            ("", Some(""), cs, Some(lib.guid.as_str()), "instanceName"),
        ];
        for (watch_as, name, ty, guid, needle) in cases {
            watch(watch_as);
            clear(watch_as);
            let c = lib.raw_instantiate(name, ty, guid, None, Some(&cb), true);
            assert!(c.is_null(), "{model}: {needle}");
            assert!(
                errors(watch_as).iter().any(|m| m.contains(needle)),
                "{model}: {needle}: {:?}",
                messages(watch_as)
            );
        }
        // NULL instance name, NULL callbacks, NULL logger: NULL, and no crash.
        let guid = Some(lib.guid.as_str());
        assert!(
            lib.raw_instantiate(None, cs, guid, None, Some(&cb), true)
                .is_null()
        );
        assert!(
            lib.raw_instantiate(Some("x"), cs, guid, None, None, true)
                .is_null()
        );
        let mut no_logger = *cb;
        no_logger.logger = None;
        assert!(
            lib.raw_instantiate(Some("x"), cs, guid, None, Some(&no_logger), true)
                .is_null()
        );
        // A resource location with %-escapes (or none) is fine; the name is copied.
        let mut name = String::from("copied-name");
        watch(&name);
        let c = lib.raw_instantiate(
            Some(&name),
            cs,
            guid,
            Some("file:///tmp/with%20space/resources"),
            Some(&cb),
            true,
        );
        assert!(!c.is_null());
        name.clear();
        name.push_str("overwritten");
        // SAFETY: a live component of this library.
        unsafe {
            assert_eq!(lib.b.fmi2DoStep(c, 0.0, 1.0, 1), ERROR);
            lib.b.fmi2FreeInstance(c);
        }
        assert!(
            errors("copied-name")
                .iter()
                .any(|m| m.contains("fmi2DoStep")),
            "the instance logs under the name it was given"
        );
        // SAFETY: the returned strings are static.
        unsafe {
            let platform = std::ffi::CStr::from_ptr(lib.b.fmi2GetTypesPlatform());
            let version = std::ffi::CStr::from_ptr(lib.b.fmi2GetVersion());
            assert_eq!(platform.to_str(), Ok("default"));
            assert_eq!(version.to_str(), Ok("2.0"));
        }
    }
}

#[test]
fn reset_works_from_every_state() {
    for model in ["BpvPlant", "BpvController"] {
        let lib = Lib::load(model);
        let reference = lib.instantiate(&format!("{model}-reset-ref"));
        reference.init(T0, Some(T1));
        for k in 0..3 {
            assert_eq!(reference.do_step(T0 + f64::from(k), 1.0), OK);
        }
        let expected = reference.output_bits();
        for state in STATES {
            let c = lib.instantiate(&format!("{model}-reset-{state:?}"));
            drive(&c, state);
            assert_eq!(c.reset(), OK, "{state:?}");
            assert_eq!(c.reset(), OK, "twice");
            c.init(T0, Some(T1));
            for k in 0..3 {
                assert_eq!(c.do_step(T0 + f64::from(k), 1.0), OK);
            }
            assert_eq!(c.output_bits(), expected, "reset from {state:?}");
        }
    }
}

fn blob_checks<M: FmuModel>(model: &'static str, other: &'static str) {
    let lib = Lib::load(model);
    let olib = Lib::load(other);
    let a = lib.instantiate(&format!("{model}-blob"));
    a.init(T0, Some(T1));
    for k in 0..30 {
        assert_eq!(a.do_step(T0 + f64::from(k), 1.0), OK);
    }
    let (_, mut s) = a.get_state();
    let (st, blob) = a.serialize(s);
    assert_eq!(st, OK);
    assert_eq!(a.free_state(&mut s), OK);
    let o = olib.instantiate(&format!("{model}-blob-other"));
    o.init(T0, Some(T1));
    let (_, mut os) = o.get_state();
    let (_, foreign) = o.serialize(os);
    assert_eq!(o.free_state(&mut os), OK);

    let mut cases: Vec<(&str, Vec<u8>)> = vec![
        ("belongs to another FMU", foreign),
        ("truncated", blob[..blob.len() - 1].to_vec()),
        ("truncated", blob[..blob.len() / 2].to_vec()),
        ("truncated", Vec::new()),
        ("trailing", [blob.as_slice(), b"x"].concat()),
        ("bad magic", [b"NOTBPVST".as_slice(), &blob[8..]].concat()),
    ];
    let mut v = blob.clone();
    v[8] = v[8].wrapping_add(1);
    cases.push(("format version", v));
    for i in [blob.len() / 3, blob.len() / 2, blob.len() - 20] {
        let mut c = blob.clone();
        c[i] ^= 0x10;
        cases.push(("checksum", c));
    }
    for state in [State::Error, State::Fatal] {
        cases.push((
            "never saves",
            with_machine_state::<M>(&lib.guid, &blob, state),
        ));
    }
    for (needle, bytes) in cases {
        let c = lib.instantiate(&format!("{model}-blob-{needle}"));
        c.init(T0, Some(T1));
        c.clear_log();
        let (st, s) = c.deserialize(&bytes);
        assert_eq!((st, s.is_null()), (ERROR, true), "{model}: {needle}");
        assert!(
            c.errors()
                .iter()
                .any(|m| m.contains("fmi2DeSerializeFMUstate") && m.contains(needle)),
            "{model}: {needle}: {:?}",
            c.errors()
        );
    }
    // The genuine blob restores, into a fresh instance, and continues bit for bit.
    let fresh = lib.instantiate(&format!("{model}-blob-fresh"));
    let (st, mut s) = fresh.deserialize(&blob);
    assert_eq!(st, OK);
    assert_eq!(fresh.set_state(s), OK);
    assert_eq!(fresh.free_state(&mut s), OK);
    for k in 30..60 {
        let t = T0 + f64::from(k);
        assert_eq!(a.do_step(t, 1.0), OK);
        assert_eq!(fresh.do_step(t, 1.0), OK);
        assert_eq!(a.output_bits(), fresh.output_bits(), "t = {t}");
    }
}

#[test]
fn corrupted_truncated_and_foreign_blobs_are_refused() {
    blob_checks::<fmu_plant::Plant>("BpvPlant", "BpvController");
    blob_checks::<fmu_controller::Controller>("BpvController", "BpvPlant");
}
