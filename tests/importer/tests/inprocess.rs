//! Both models through the export layer's C functions, in process (fmu-export's
//! harness): value abuse driven by the variable tables, inconsistent parameter sets,
//! absurd inputs, FMU state, reset, and many instances on several threads
//! (FMI.md items 15, 16, 19, 22, 23, 24).

use fmu_controller::Controller;
use fmu_controller::fmu::vr as cvr;
use fmu_export::harness::Harness;
use fmu_export::{Access, Causality, FmuModel, VarType, Variability, Variable};
use fmu_plant::Plant;
use fmu_plant::fmu::vr as pvr;

const OK: u32 = 0;
const ERROR: u32 = 3;
const T0: f64 = 28800.0;

fn settable<M>(v: &Variable<M>) -> bool {
    matches!(v.causality, Causality::Parameter | Causality::Input)
}

use fmu_export::harness::real_output_vrs as real_outputs;

/// A Real input with a start value, to witness that a refused call changed nothing.
fn witness<M: FmuModel>() -> (u32, f64) {
    M::variables()
        .iter()
        .find_map(|v| match v.ty {
            VarType::Real {
                start: Some(s),
                min,
                max,
                ..
            } if v.causality == Causality::Input => {
                let x = s + 0.5;
                assert!(min.is_none_or(|lo| x >= lo) && max.is_none_or(|hi| x <= hi));
                Some((v.vr, s))
            }
            _ => None,
        })
        .expect("a Real input")
}

/// The last error line must name the instance, the variable and the value.
fn assert_refusal<M: FmuModel>(h: &Harness<M>, what: &str, needles: &[&str]) {
    let log = h.log();
    let last = log
        .iter()
        .rev()
        .find(|r| r.status == ERROR)
        .unwrap_or_else(|| panic!("{what}: no error logged"));
    assert_eq!(last.instance, "abuse", "{what}: {last:?}");
    assert_eq!(last.category, "logStatusError");
    for n in needles {
        assert!(
            last.message.contains(n),
            "{what}: {n:?} not in {:?}",
            last.message
        );
    }
}

/// Put a fresh (reset) instance into `state`: 0 instantiated, 1 initialization
/// mode, 2 stepping.
fn prepare<M: FmuModel>(h: &mut Harness<M>, state: u8) {
    assert_eq!(h.reset(), OK);
    if state >= 1 {
        assert_eq!(h.setup(T0, None), OK);
        assert_eq!(h.enter_init(), OK);
    }
    if state >= 2 {
        assert_eq!(h.exit_init(), OK, "{:?}", h.log());
    }
    h.clear_log();
}

/// Every settable Real gets NaN, ±inf and values just outside its declared bounds;
/// every Integer and Enumeration values outside its range or items; each is refused
/// with a message, and the witness input set in the same call is not applied.
fn bad_values_are_refused<M: FmuModel>() -> usize {
    let mut h = Harness::<M>::new("abuse");
    let (wvr, w0) = witness::<M>();
    let mut cases = 0;
    for v in M::variables().iter().filter(|v| settable(v) && v.vr != wvr) {
        // While stepping only inputs and tunable parameters may be set at all.
        let states: &[u8] =
            if v.causality == Causality::Input || v.variability == Variability::Tunable {
                &[0, 1, 2]
            } else {
                &[0, 1]
            };
        for &state in states {
            match v.ty {
                VarType::Real { min, max, .. } => {
                    let mut bad = vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
                    bad.extend(min.filter(|x| x.is_finite()).map(|lo| lo - 1.0));
                    bad.extend(max.filter(|x| x.is_finite()).map(|hi| hi + 1.0));
                    for x in bad {
                        prepare(&mut h, state);
                        let s = h.set_real(&[wvr, v.vr], &[w0 + 0.5, x]);
                        let what = format!("{} = {x} in state {state}", v.name);
                        assert_eq!(s, ERROR, "{what}");
                        assert_refusal(&h, &what, &["fmi2SetReal", v.name, &format!("{x}")]);
                        // Nothing half-applied (fmi2GetReal is allowed in the error state).
                        assert_eq!(h.get_real(&[wvr]), (OK, vec![w0]), "{what}");
                        cases += 1;
                    }
                }
                VarType::Integer { min, max, .. } => {
                    let mut bad = vec![];
                    bad.extend(min.and_then(|lo| lo.checked_sub(1)));
                    bad.extend(max.and_then(|hi| hi.checked_add(1)));
                    for x in bad {
                        prepare(&mut h, state);
                        h.set_real(&[wvr], &[w0 + 0.5]);
                        let s = h.set_integer(&[v.vr, v.vr], &[min.unwrap_or(0), x]);
                        let what = format!("{} = {x}", v.name);
                        assert_eq!(s, ERROR, "{what}");
                        assert_refusal(&h, &what, &["fmi2SetInteger", v.name, &format!("{x}")]);
                        cases += 1;
                    }
                }
                VarType::Enumeration { declared_type, .. } => {
                    let items = M::info()
                        .enumerations
                        .iter()
                        .find(|e| e.name == declared_type)
                        .expect("declared enumeration")
                        .items;
                    let lo = items.iter().map(|i| i.1).min().unwrap();
                    let hi = items.iter().map(|i| i.1).max().unwrap();
                    for x in [lo - 1, hi + 1, i32::MIN, i32::MAX] {
                        prepare(&mut h, state);
                        let s = h.set_integer(&[v.vr], &[x]);
                        let what = format!("{} = {x}", v.name);
                        assert_eq!(s, ERROR, "{what}");
                        assert_refusal(&h, &what, &[v.name, &format!("{x}"), "not an item"]);
                        cases += 1;
                    }
                }
                VarType::Boolean { .. } | VarType::String { .. } => {}
            }
        }
    }
    cases
}

/// Wrong types, unknown references, non-settable variables and fixed parameters
/// while stepping.
fn misuse_is_refused<M: FmuModel>() {
    let mut h = Harness::<M>::new("abuse");
    let vars = M::variables();
    let unknown: Vec<u32> = [0, 5, 99, 250, 999, 9999, u32::MAX]
        .into_iter()
        .filter(|vr| vars.iter().all(|v| v.vr != *vr))
        .collect();
    assert!(unknown.len() >= 4);
    for &vr in &unknown {
        let needle = format!("unknown value reference {vr}");
        for state in [0u8, 1, 2] {
            prepare(&mut h, state);
            assert_eq!(h.set_real(&[vr], &[0.0]), ERROR);
            assert_refusal(&h, &needle, &["fmi2SetReal", &needle]);
            prepare(&mut h, state);
            assert_eq!(h.set_integer(&[vr], &[0]), ERROR);
            assert_refusal(&h, &needle, &["fmi2SetInteger", &needle]);
            prepare(&mut h, state);
            assert_eq!(h.set_boolean(&[vr], &[true]), ERROR);
            assert_refusal(&h, &needle, &["fmi2SetBoolean", &needle]);
            prepare(&mut h, state);
            assert_eq!(h.set_string(&[vr]), ERROR);
            if state >= 1 {
                prepare(&mut h, state);
                assert_eq!(h.get_real(&[vr]).0, ERROR);
                assert_refusal(&h, &needle, &["fmi2GetReal", &needle]);
                prepare(&mut h, state);
                assert_eq!(h.get_integer(&[vr]).0, ERROR);
                prepare(&mut h, state);
                assert_eq!(h.get_boolean(&[vr]).0, ERROR);
                prepare(&mut h, state);
                assert_eq!(h.get_string(&[vr]), ERROR);
            }
        }
    }
    for v in vars {
        let is_real = matches!(v.access, Access::Real { .. });
        let is_int = matches!(v.access, Access::Integer { .. });
        let is_bool = matches!(v.access, Access::Boolean { .. });
        let is_str = matches!(v.access, Access::String { .. });
        // Getters of the wrong type.
        for (wrong, get) in [
            (!is_real, 0usize),
            (!is_int, 1),
            (!is_bool, 2),
            (!is_str, 3),
        ] {
            if !wrong {
                continue;
            }
            prepare(&mut h, 1);
            let s = match get {
                0 => h.get_real(&[v.vr]).0,
                1 => h.get_integer(&[v.vr]).0,
                2 => h.get_boolean(&[v.vr]).0,
                _ => h.get_string(&[v.vr]),
            };
            assert_eq!(s, ERROR, "get {} as the wrong type {get}", v.name);
            assert_refusal(&h, v.name, &[v.name, "is not a"]);
        }
        // Setters of the wrong type, and setters of what cannot be set.
        for (wrong, set) in [
            (!is_real, 0usize),
            (!is_int, 1),
            (!is_bool, 2),
            (!is_str, 3),
        ] {
            if !wrong && settable(v) {
                continue;
            }
            prepare(&mut h, 1);
            let s = match set {
                0 => h.set_real(&[v.vr], &[0.0]),
                1 => h.set_integer(&[v.vr], &[1]),
                2 => h.set_boolean(&[v.vr], &[true]),
                _ => h.set_string(&[v.vr]),
            };
            assert_eq!(s, ERROR, "set {} as type {set}", v.name);
            assert_refusal(&h, v.name, &[v.name]);
        }
        // Fixed parameters are refused while stepping, tunable ones and inputs are not.
        if settable(v) {
            prepare(&mut h, 2);
            let s = match v.ty {
                VarType::Real { start: Some(x), .. } => h.set_real(&[v.vr], &[x]),
                VarType::Integer { start: Some(x), .. }
                | VarType::Enumeration { start: Some(x), .. } => h.set_integer(&[v.vr], &[x]),
                VarType::Boolean { start: Some(x) } => h.set_boolean(&[v.vr], &[x]),
                VarType::String { start: Some(x) } => h.set_strings(&[v.vr], &[x]),
                _ => panic!("{} has no start value", v.name),
            };
            let may = v.causality == Causality::Input || v.variability == Variability::Tunable;
            if may {
                assert_eq!(s, OK, "{} while stepping: {:?}", v.name, h.log());
            } else {
                assert_eq!(s, ERROR, "{} while stepping", v.name);
                assert_refusal(&h, v.name, &[v.name, "fixed parameter"]);
            }
        }
    }
}

#[test]
fn plant_refuses_bad_values_and_applies_nothing() {
    let n = bad_values_are_refused::<Plant>();
    eprintln!("plant: {n} bad values refused");
    assert!(n > 150, "{n}");
    misuse_is_refused::<Plant>();
}

#[test]
fn controller_refuses_bad_values_and_applies_nothing() {
    let n = bad_values_are_refused::<Controller>();
    eprintln!("controller: {n} bad values refused");
    assert!(n > 40, "{n}");
    misuse_is_refused::<Controller>();
}

/// An inconsistent parameter set (each value within its declared bounds) is refused
/// at fmi2ExitInitializationMode with every problem named, while the outputs stay
/// finite during initialization; after a reset the defaults initialize fine.
fn inconsistent<M: FmuModel>(reals: &[(u32, f64)], bools: &[(u32, bool)], names: &[&str]) {
    let mut h = Harness::<M>::new("abuse");
    assert_eq!(h.setup(T0, None), OK);
    for &(vr, x) in reals {
        assert_eq!(h.set_real(&[vr], &[x]), OK, "{vr} = {x}: {:?}", h.log());
    }
    for &(vr, x) in bools {
        assert_eq!(h.set_boolean(&[vr], &[x]), OK);
    }
    assert_eq!(h.enter_init(), OK);
    let (s, out) = h.get_real(&real_outputs::<M>());
    assert_eq!(s, OK);
    assert!(out.iter().all(|x| x.is_finite()), "{out:?}");
    assert_eq!(h.exit_init(), ERROR);
    let errors: Vec<String> = h
        .log()
        .into_iter()
        .filter(|r| r.status == ERROR)
        .map(|r| r.message)
        .collect();
    for n in names {
        assert!(
            errors
                .iter()
                .any(|m| m.contains(&format!("invalid parameter {n} = "))),
            "{n} not reported: {errors:#?}"
        );
    }
    assert!(
        errors
            .iter()
            .any(|m| m.contains(&format!("{} invalid parameter value(s)", names.len()))),
        "{errors:#?}"
    );
    assert_eq!(h.do_step(T0, 1.0), ERROR, "not initialized");
    assert_eq!(h.reset(), OK);
    h.init(T0, None);
    assert_eq!(h.do_step(T0, 1.0), OK);
}

#[test]
fn plant_reports_every_inconsistent_parameter() {
    inconsistent::<Plant>(
        &[
            (pvr::ARRAY_P, 40.0),         // < array.D
            (pvr::LINKAGE_STROKE, 700.0), // > 2 linkage.L
            (pvr::MECH_TAU_S, 10.0),      // < mech.tau_c
            (pvr::MECH_H, 50.0),          // beyond RK4's stability limit
            (pvr::SENSOR_NOISE_STOP, 0.0),
            (pvr::MECH_BETA_START, 80.0), // outside the linkage limits
        ],
        &[(pvr::MECH_START_ALIGNED, false)],
        &[
            "array.P",
            "linkage.stroke",
            "mech.tau_s",
            "mech.h",
            "sensor.noise_stop",
            "mech.beta_start",
        ],
    );
    inconsistent::<Plant>(&[(pvr::LINKAGE_E, 400.0)], &[], &["linkage.e"]);
}

#[test]
fn controller_reports_every_inconsistent_parameter() {
    inconsistent::<Controller>(
        &[
            (cvr::BETA_MIN, 20.0),
            (cvr::BETA_MAX, 80.0), // beyond beta_hw = 70
        ],
        &[],
        &["beta_max"],
    );
    inconsistent::<Controller>(
        &[(cvr::BETA_MIN, 10.0), (cvr::BETA_MAX, -10.0)],
        &[],
        &["beta_min"],
    );
}

/// Inputs beyond any physics are refused; inputs at the edge of what the model
/// takes give finite, physically bounded outputs.
#[test]
fn plant_takes_absurd_inputs_within_its_bounds() {
    let mut h = Harness::<Plant>::new("abuse");
    h.init(T0, None);
    for (vr, x, name) in [
        (pvr::U_CMD, 1e9, "u_cmd"),
        (pvr::TAU_EXT, 1e12, "tau_ext"),
        (pvr::TAU_EXT, -1e12, "tau_ext"),
        (pvr::BIO_SCALE, -1.0, "bio_scale"),
    ] {
        assert_eq!(h.set_real(&[vr], &[x]), ERROR, "{name} = {x}");
        assert_refusal(&h, name, &[name, &format!("{x}"), "the m"]);
        assert_eq!(h.reset(), OK);
        h.init(T0, None);
    }
    // The edges of the declared ranges, switching every few seconds, with external
    // DNI from -5 (read as 0) to its ceiling of 1e4 W/m2.
    assert_eq!(h.reset(), OK);
    assert_eq!(h.set_integer(&[pvr::SKY_SOURCE], &[2]), OK);
    h.init(T0, None);
    let outs = real_outputs::<Plant>();
    let idx = |vr: u32| outs.iter().position(|&v| v == vr).unwrap();
    let (s, first) = h.get_real(&outs);
    assert_eq!(s, OK);
    let (lo, hi) = (
        first[idx(pvr::LINKAGE_BETA_MIN)],
        first[idx(pvr::LINKAGE_BETA_MAX)],
    );
    let mut prev = first;
    let mut t = T0;
    for k in 0..1200u32 {
        let phase = k / 7 % 4;
        let u = [1000.0, -1000.0, 0.0, 1000.0][phase as usize];
        let tau = [1e6, -1e6, 1e6, 0.0][(k / 11 % 4) as usize];
        let dni = [-5.0, 1e4, 0.0, 900.0][(k / 13 % 4) as usize];
        let bio = [1000.0, 0.0, 1.0, 1000.0][(k / 17 % 4) as usize];
        assert_eq!(
            h.set_real(
                &[pvr::U_CMD, pvr::TAU_EXT, pvr::DNI_IN, pvr::BIO_SCALE],
                &[u, tau, dni, bio]
            ),
            OK
        );
        let step = [1.0, 0.1, 3.7, 0.05][(k % 4) as usize];
        assert_eq!(h.do_step(t, step), OK, "{:?}", h.log());
        t += step;
        let (s, o) = h.get_real(&outs);
        assert_eq!(s, OK);
        assert!(o.iter().all(|x| x.is_finite()), "t = {t}: {o:?}");
        let at = |vr| o[idx(vr)];
        let beta = at(pvr::BETA);
        assert!(
            beta >= lo - 1e-9 && beta <= hi + 1e-9,
            "t = {t}: beta = {beta}"
        );
        assert!(
            at(pvr::DNI) >= 0.0,
            "dni_in = {dni} read as {}",
            at(pvr::DNI)
        );
        if dni <= 0.0 {
            assert_eq!(at(pvr::DNI), 0.0);
        }
        assert!((0.0..=1.0).contains(&at(pvr::F_BIO)));
        assert!(at(pvr::P_DRIVE) >= 0.0 && at(pvr::P_BIO) >= 0.0);
        // Energies and times only accumulate.
        for vr in [
            pvr::E_BIO,
            pvr::E_DRIVE,
            pvr::E_STANDBY,
            pvr::T_OVER,
            pvr::T_MOVING,
        ] {
            assert!(at(vr) >= prev[idx(vr)], "t = {t}: {vr} decreased");
        }
        prev = o;
    }
}

#[test]
fn controller_takes_absurd_inputs() {
    let mut h = Harness::<Controller>::new("abuse");
    h.init(T0, None);
    let outs = [cvr::U_CMD, cvr::BETA_REF, cvr::I_FILT, cvr::ERROR];
    let extremes = [
        0.0,
        -5.0,
        1e9,
        -1e9,
        1e300,
        -1e300,
        f64::MAX,
        f64::MIN,
        f64::MIN_POSITIVE,
        5e-324,
    ];
    let mut t = T0;
    let mut k = 0usize;
    for &i_av in &extremes {
        for &beta in &extremes {
            for &zenith in &extremes[..6] {
                assert_eq!(
                    h.set_real(
                        &[cvr::I_AV, cvr::BETA, cvr::SUN_ZENITH],
                        &[i_av, beta, zenith]
                    ),
                    OK
                );
                let step = [1.0, 0.5, 2.5][k % 3];
                k += 1;
                assert_eq!(
                    h.do_step(t, step),
                    OK,
                    "I_av {i_av} beta {beta}: {:?}",
                    h.log()
                );
                t += step;
                let (s, o) = h.get_real(&outs);
                assert_eq!(s, OK);
                assert!(o.iter().all(|x| x.is_finite()), "{o:?}");
                assert!(o[0].abs() <= 1.4, "u_cmd {} beyond omega_max", o[0]);
                let (s, m) = h.get_integer(&[cvr::MODE, cvr::SWITCHES]);
                assert_eq!(s, OK);
                assert!(matches!(m[0], 1 | 2) && m[1] >= 0);
            }
        }
    }
    // Inputs that are not numbers are refused.
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(h.set_real(&[cvr::BETA], &[x]), ERROR);
        assert_eq!(h.reset(), OK);
        h.init(T0, None);
    }
}

// ---------------------------------------------------------------------------------
// Coupled runs in process

/// Run plant and controller coupled (Gauss–Seidel, 1 s) from `T0` for `n` s after
/// `setup`; returns every plant and controller output after every step, as bits.
fn coupled(
    p: &mut Harness<Plant>,
    c: &mut Harness<Controller>,
    n: u32,
    setup: impl Fn(&mut Harness<Plant>, &mut Harness<Controller>),
) -> Vec<u64> {
    assert_eq!(p.setup(T0, Some(T0 + f64::from(n))), OK);
    assert_eq!(c.setup(T0, Some(T0 + f64::from(n))), OK);
    setup(p, c);
    for s in [p.enter_init(), p.exit_init(), c.enter_init(), c.exit_init()] {
        assert_eq!(s, OK, "{:?} {:?}", p.log(), c.log());
    }
    let pouts = real_outputs::<Plant>();
    let couts = real_outputs::<Controller>();
    let mut bits = Vec::new();
    for k in 0..n {
        let t = T0 + f64::from(k);
        let (_, y) = p.get_real(&[pvr::I_AV, pvr::BETA, pvr::SUN_ZENITH]);
        assert_eq!(c.set_real(&[cvr::I_AV, cvr::BETA, cvr::SUN_ZENITH], &y), OK);
        assert_eq!(c.do_step(t, 1.0), OK);
        let (_, u) = c.get_real(&[cvr::U_CMD]);
        assert_eq!(p.set_real(&[pvr::U_CMD], &u), OK);
        assert_eq!(p.do_step(t, 1.0), OK);
        let (s1, a) = p.get_real(&pouts);
        let (s2, b) = c.get_real(&couts);
        let (s3, m) = c.get_integer(&[cvr::MODE, cvr::SWITCHES]);
        assert_eq!((s1, s2, s3), (OK, OK, OK));
        bits.extend(a.iter().chain(&b).map(|x| x.to_bits()));
        bits.extend(m.iter().map(|&i| u64::from(i as u32)));
    }
    bits
}

fn defaults(_: &mut Harness<Plant>, _: &mut Harness<Controller>) {}

fn tweaked(p: &mut Harness<Plant>, c: &mut Harness<Controller>) {
    assert_eq!(p.set_real(&[pvr::ARRAY_P, pvr::MECH_J], &[75.0, 900.0]), OK);
    assert_eq!(p.set_integer(&[pvr::SITE_DAY_OF_YEAR], &[100]), OK);
    assert_eq!(p.set_real(&[pvr::SENSOR_NOISE_SIGMA], &[20.0]), OK);
    assert_eq!(c.set_real(&[cvr::K_P, cvr::I_SAT], &[2.0, 300.0]), OK);
}

fn pair(name: &str) -> (Harness<Plant>, Harness<Controller>) {
    (
        Harness::<Plant>::new(&format!("{name}-plant")),
        Harness::<Controller>::new(&format!("{name}-controller")),
    )
}

#[test]
fn reset_then_a_second_run_reproduces_the_first() {
    let n = 900;
    let (mut p0, mut c0) = pair("fresh");
    let fresh = coupled(&mut p0, &mut c0, n, defaults);
    let (mut p, mut c) = pair("reused");
    let first = coupled(&mut p, &mut c, n, tweaked);
    assert_ne!(first, fresh, "the tweaks change the run");
    assert_eq!(p.reset(), OK);
    assert_eq!(c.reset(), OK);
    // Every start value is back: a default run equals a fresh instance's.
    let second = coupled(&mut p, &mut c, n, defaults);
    assert!(second == fresh, "after fmi2Reset the defaults run differs");
    assert_eq!(p.reset(), OK);
    assert_eq!(c.reset(), OK);
    let third = coupled(&mut p, &mut c, n, tweaked);
    assert!(third == first, "after fmi2Reset the tweaked run differs");
}

#[test]
fn many_instances_on_several_threads_equal_one_alone() {
    let n = 600;
    let (mut p, mut c) = pair("alone");
    let alone = coupled(&mut p, &mut c, n, tweaked);
    let results: Vec<Vec<Vec<u64>>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4)
            .map(|i| {
                s.spawn(move || {
                    // Two pairs per thread, stepped in lockstep: 16 instances in all.
                    let (mut pa, mut ca) = pair(&format!("t{i}a"));
                    let (mut pb, mut cb) = pair(&format!("t{i}b"));
                    let a = coupled(&mut pa, &mut ca, n, tweaked);
                    let b = coupled(&mut pb, &mut cb, n, tweaked);
                    vec![a, b]
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (i, r) in results.iter().enumerate() {
        for run in r {
            assert!(*run == alone, "thread {i} differs from the instance alone");
        }
    }
}

#[test]
fn fmu_state_round_trips_bit_for_bit_in_every_phase() {
    let mut p = Harness::<Plant>::new("state");
    assert_eq!(p.setup(T0, None), OK);
    assert_eq!(p.set_real(&[pvr::SENSOR_NOISE_SIGMA], &[15.0]), OK);
    // A state taken while only instantiated restores parameters set so far.
    let (s, instantiated) = p.get_state();
    assert_eq!(s, OK);
    let instantiated = instantiated.unwrap();
    assert_eq!(p.enter_init(), OK);
    let (_, init_state) = p.get_state();
    let init_state = init_state.unwrap();
    assert_eq!(p.exit_init(), OK);
    let outs = real_outputs::<Plant>();
    let run = |p: &mut Harness<Plant>, from: u32, n: u32| -> Vec<u64> {
        let mut bits = Vec::new();
        for k in from..from + n {
            let t = T0 + f64::from(k) * 0.5;
            assert_eq!(p.set_real(&[pvr::U_CMD], &[f64::from(k % 5) - 2.0]), OK);
            assert_eq!(p.do_step(t, 0.5), OK);
            bits.extend(p.get_real(&outs).1.into_iter().map(f64::to_bits));
        }
        bits
    };
    let head = run(&mut p, 0, 100);
    let (_, mid) = p.get_state();
    let mid = mid.unwrap();
    let (_, bytes) = p.serialize(&mid);
    let tail = run(&mut p, 100, 200);
    // Back to the middle, and on.
    assert_eq!(p.set_state(&mid), OK);
    assert!(run(&mut p, 100, 200) == tail);
    // Back to initialization mode, and the whole run again.
    assert_eq!(p.set_state(&init_state), OK);
    assert_eq!(p.exit_init(), OK);
    assert!(run(&mut p, 0, 100) == head);
    // Back to instantiated: the parameter set there is kept.
    assert_eq!(p.set_state(&instantiated), OK);
    assert_eq!(p.enter_init(), OK);
    assert_eq!(p.get_real(&[pvr::SENSOR_NOISE_SIGMA]), (OK, vec![15.0]));
    // The serialized middle in a fresh instance, never initialized.
    let mut q = Harness::<Plant>::new("fresh");
    let (s, restored) = q.deserialize(&bytes);
    assert_eq!(s, OK);
    assert_eq!(q.set_state(&restored.unwrap()), OK);
    assert!(run(&mut q, 100, 200) == tail);
    // A state re-serializes to the same bytes, and a state updated in place changes.
    let (_, again) = p.serialize(&mid);
    assert_eq!(again, bytes);
    for s in [mid, init_state, instantiated] {
        assert_eq!(p.free_state(s), OK);
    }
}

/// Parameters within their declared bounds but so large that the plant's powers or
/// energies overflow must be refused at fmi2ExitInitializationMode, or the step must
/// report it (fmi2Discard); they must not come out as plausible-looking zeros.
#[test]
fn plant_refuses_or_reports_parameters_that_overflow() {
    for (vr, x, name) in [
        (pvr::ARRAY_AREA, 1e308, "array.area"),
        (pvr::BIO_P_MAX, 1e308, "bio.P_max"),
        (pvr::MECH_P_STANDBY, 1e308, "mech.P_standby"),
    ] {
        let mut h = Harness::<Plant>::new("abuse");
        assert_eq!(h.setup(NOON, None), OK);
        if h.set_real(&[vr], &[x]) == ERROR {
            // Refused at set time: the message names the variable and the value.
            let msg = h.last_message().unwrap_or_default();
            assert!(
                msg.contains(name) && msg.contains("above the maximum"),
                "{msg}"
            );
            continue;
        }
        assert_eq!(h.enter_init(), OK);
        if h.exit_init() == ERROR {
            continue; // refused with a reason: fine
        }
        let outs = [pvr::P_BIO, pvr::E_BIO, pvr::E_STANDBY, pvr::P_STANDBY];
        let mut prev = h.get_real(&outs).1;
        for k in 0..3 {
            let s = h.do_step(NOON + f64::from(k), 1.0);
            if s == 2 {
                break; // fmi2Discard: reported
            }
            assert_eq!(s, OK);
            let y = h.get_real(&outs).1;
            assert!(y[0] > 0.0, "{name} = {x:e}: P_bio = {} at noon", y[0]);
            assert!(
                y[1] >= prev[1] && y[2] >= prev[2],
                "{name} = {x}: {prev:?} -> {y:?}"
            );
            assert!(
                (y[2] - y[3] * f64::from(k + 1)).abs() <= 1e-9 * y[2].abs(),
                "{name} = {x:e}: E_standby {} for P_standby {} after {} s",
                y[2],
                y[3],
                k + 1
            );
            prev = y;
        }
    }
}

/// Solar noon of the design day (local clock), where the sun is up for sure.
const NOON: f64 = 43200.0;

/// A rolling-back master: step, restore the state, redo the step in halves (or
/// again whole). The plant substeps on its own grid and the controller samples on
/// its own, so the redone step ends bit for bit where the first one did.
fn rollback<M: FmuModel>(inputs: &[(u32, f64)]) {
    let mut h = Harness::<M>::new("rollback");
    h.init(NOON, None);
    let outs = real_outputs::<M>();
    let mut t = NOON;
    for k in 0..40 {
        let (vrs, xs): (Vec<u32>, Vec<f64>) = inputs
            .iter()
            .map(|&(v, x)| (v, x * f64::from(k % 7) / 7.0))
            .unzip();
        assert_eq!(h.set_real(&vrs, &xs), OK);
        let (_, s) = h.get_state();
        let s = s.unwrap();
        assert_eq!(h.do_step(t, 2.0), OK);
        let whole = h.get_real(&outs).1;
        assert_eq!(h.set_state(&s), OK);
        assert_eq!(h.do_step(t, 1.0), OK);
        assert_eq!(h.do_step(t + 1.0, 1.0), OK);
        let halves = h.get_real(&outs).1;
        assert_eq!(h.set_state(&s), OK);
        assert_eq!(h.do_step(t, 2.0), OK);
        let again = h.get_real(&outs).1;
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&again), bits(&whole), "redo at t = {t}");
        assert_eq!(bits(&halves), bits(&whole), "halves at t = {t}");
        assert_eq!(h.free_state(s), OK);
        t += 2.0;
    }
}

#[test]
fn rolling_back_and_redoing_a_step_is_exact() {
    rollback::<Plant>(&[(pvr::U_CMD, 1.2), (pvr::TAU_EXT, 300.0)]);
    rollback::<Controller>(&[
        (cvr::I_AV, 700.0),
        (cvr::BETA, 30.0),
        (cvr::SUN_ZENITH, 25.0),
    ]);
}
