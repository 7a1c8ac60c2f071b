//! Property-based fuzzing of both models through the export layer: random call
//! sequences with random values (the engine is fmu-export's, shared by path), with
//! the plant's and the controller's own variable tables. Beyond the state machine,
//! every output must stay finite whatever was set (FMI.md item 19), and neither
//! model may ever panic or discard.

#[path = "../../../fmu-export/tests/fuzz/mod.rs"]
mod fuzz;

use fmu_controller::Controller;
use fmu_controller::fmu::vr as cvr;
use fmu_plant::Plant;
use fmu_plant::fmu::vr as pvr;
use fuzz::Target;

/// Parameters whose tiny valid values would make one step take minutes (the RK4
/// substep, the sample period) get their values from a short list.
static PLANT: Target = Target {
    restricted: &[(
        pvr::MECH_H,
        &[0.1, 0.1, 0.05, 0.2, 0.0, -1.0, f64::NAN, 50.0],
    )],
    may_fail: false,
    finite_outputs: true,
};

static CONTROLLER: Target = Target {
    restricted: &[(cvr::TS, &[1.0, 1.0, 0.5, 0.25, 2.0, 0.0, -1.0, f64::NAN])],
    may_fail: false,
    finite_outputs: true,
};

/// The counts, and that a normal run's states were all visited and that the models
/// never failed a step or panicked.
fn report(model: &str, n: u32, calls: u64) {
    let (states, statuses) = (fuzz::states_seen(), fuzz::statuses_seen());
    eprintln!(
        "{model}: {n} random sequences, {calls} FMI calls; calls per state \
         (Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error, \
         Fatal) {states:?}; statuses (OK, Warning, Discard, Error, Fatal) {statuses:?}"
    );
    for i in [0, 1, 2, 4, 5] {
        assert!(
            states[i] > 0,
            "{model}: state {i} never visited: {states:?}"
        );
    }
    assert_eq!(
        (states[3], states[6]),
        (0, 0),
        "{model}: StepFailed or Fatal reached"
    );
    // fmi2Warning only from unknown log categories and fmi2Discard only from status
    // queries the FMU cannot answer (the run checks both where they occur); never
    // fmi2Fatal.
    assert_eq!(statuses[4], 0, "{model}: {statuses:?}");
    assert!(statuses[1] > 0 && statuses[2] > 0, "{model}: {statuses:?}");
}

#[test]
fn plant_random_call_sequences() {
    let n = fuzz::cases(1000);
    let calls = fuzz::fuzz::<Plant>(&PLANT, n, 60);
    report("plant", n, calls);
}

#[test]
fn controller_random_call_sequences() {
    let n = fuzz::cases(1000);
    let calls = fuzz::fuzz::<Controller>(&CONTROLLER, n, 60);
    report("controller", n, calls);
}

mod parameter_sets {
    //! Random parameter sets, each value within its declared bounds: either
    //! fmi2ExitInitializationMode refuses the set with a reason, or the plant runs
    //! with finite outputs, the tilt within its limits and the energies accumulating.

    use fmu_export::harness::Harness;
    use fmu_export::{Causality, FmuModel, VarType};
    use fmu_plant::Plant;
    use fmu_plant::fmu::vr;
    use proptest::prelude::*;
    use proptest::test_runner::{Config, FileFailurePersistence, TestRunner};

    /// A value in the declared range: mostly within a factor 30 of the default,
    /// sometimes anywhere in a finite range, or at a bound.
    fn value(start: f64, min: Option<f64>, max: Option<f64>) -> BoxedStrategy<f64> {
        let lo = min.unwrap_or(f64::NEG_INFINITY);
        let hi = max.unwrap_or(f64::INFINITY);
        let near = (-1.5..1.5f64).prop_map(move |e| {
            let x = if start == 0.0 {
                30.0 * e
            } else {
                start * 10f64.powf(e)
            };
            x.clamp(lo, hi)
        });
        let mut edges = vec![];
        edges.extend([lo, hi].into_iter().filter(|x| x.is_finite()));
        if lo.is_finite() && hi.is_finite() {
            prop_oneof![6 => near, 2 => lo..=hi, 1 => proptest::sample::select(edges)].boxed()
        } else if !edges.is_empty() {
            prop_oneof![8 => near, 1 => proptest::sample::select(edges)].boxed()
        } else {
            near.boxed()
        }
    }

    #[derive(Debug, Clone)]
    struct Set {
        reals: Vec<(u32, f64)>,
        ints: Vec<(u32, i32)>,
        aligned: bool,
        /// u_cmd and tau_ext for each 1 s step.
        u: Vec<(f64, f64)>,
    }

    fn set() -> impl Strategy<Value = Set> {
        let mut reals = Vec::new();
        for v in Plant::variables() {
            if let (
                Causality::Parameter,
                VarType::Real {
                    min,
                    max,
                    start: Some(start),
                    ..
                },
            ) = (v.causality, v.ty)
            {
                // The RK4 substep within a range that keeps a step quick.
                let s = if v.vr == vr::MECH_H {
                    (0.01..0.5f64).boxed()
                } else {
                    // Within the declaration (an exclusive minimum refuses the edge).
                    value(start, min, max)
                        .prop_filter("refused by its declaration", move |x| {
                            v.check_real(*x).is_ok()
                        })
                        .boxed()
                };
                // Each parameter keeps its default most of the time.
                reals.push(prop::option::weighted(0.12, (Just(v.vr), s)).boxed());
            }
        }
        let ints = vec![
            prop::option::weighted(0.5, (Just(vr::SITE_DAY_OF_YEAR), 1..=366)).boxed(),
            prop::option::weighted(0.3, (Just(vr::SKY_SOURCE), 1..=2)).boxed(),
            prop::option::weighted(0.3, (Just(vr::MOUNT_TYPE), 1..=2)).boxed(),
            prop::option::weighted(0.3, (Just(vr::SENSOR_NOISE_SEED), any::<i32>())).boxed(),
        ];
        (
            reals,
            ints,
            any::<bool>(),
            proptest::collection::vec(
                (
                    prop_oneof![4 => -5.0..5.0f64, 1 => -1000.0..=1000.0f64],
                    prop_oneof![4 => Just(0.0), 1 => -1e6..=1e6f64],
                ),
                60,
            ),
        )
            .prop_map(|(r, i, aligned, u)| Set {
                reals: r.into_iter().flatten().collect(),
                ints: i.into_iter().flatten().collect(),
                aligned,
                u,
            })
    }

    fn outputs() -> Vec<u32> {
        fmu_export::harness::real_output_vrs::<Plant>()
    }

    fn check(set: &Set) -> Result<bool, TestCaseError> {
        let mut h = Harness::<Plant>::new("params");
        let start = 28800.0 + 3600.0 * f64::from(set.ints.len() as u32);
        prop_assert_eq!(h.setup(start, None), 0);
        for &(v, x) in &set.reals {
            prop_assert_eq!(h.set_real(&[v], &[x]), 0, "{} = {}", v, x);
        }
        for &(v, x) in &set.ints {
            prop_assert_eq!(h.set_integer(&[v], &[x]), 0, "{} = {}", v, x);
        }
        prop_assert_eq!(h.set_boolean(&[vr::MECH_START_ALIGNED], &[set.aligned]), 0);
        prop_assert_eq!(h.set_real(&[vr::DNI_IN], &[800.0]), 0);
        prop_assert_eq!(h.enter_init(), 0);
        let outs = outputs();
        let (s, y) = h.get_real(&outs);
        prop_assert_eq!(s, 0);
        prop_assert!(
            y.iter().all(|x| x.is_finite()),
            "in initialization: {:?}",
            y
        );
        if h.exit_init() != 0 {
            let log = h.log();
            prop_assert!(
                log.iter().any(|r| r.message.contains("invalid parameter")),
                "refused without a reason: {:?}",
                log
            );
            return Ok(false);
        }
        let (_, lim) = h.get_real(&[vr::LINKAGE_BETA_MIN, vr::LINKAGE_BETA_MAX]);
        prop_assert!(lim[0] < lim[1], "accepted an empty tilt range {:?}", lim);
        let at = |y: &[f64], v: u32| y[outs.iter().position(|&o| o == v).unwrap()];
        let mut prev = y;
        let mut t = start;
        for &(u, tau) in &set.u {
            prop_assert_eq!(h.set_real(&[vr::U_CMD, vr::TAU_EXT], &[u, tau]), 0);
            prop_assert_eq!(h.do_step(t, 1.0), 0, "{:?}", h.log());
            t += 1.0;
            let (s, y) = h.get_real(&outs);
            prop_assert_eq!(s, 0);
            prop_assert!(y.iter().all(|x| x.is_finite()));
            let beta = at(&y, vr::BETA);
            // The fixed mount (Baseline A) sits at its own tilt, off the linkage.
            let fixed = set.ints.contains(&(vr::MOUNT_TYPE, 2));
            prop_assert!(
                fixed || (beta >= lim[0] - 1e-9 && beta <= lim[1] + 1e-9),
                "beta = {} outside {:?}",
                beta,
                lim
            );
            prop_assert!((0.0..=1.0).contains(&at(&y, vr::F_BIO)));
            for v in [
                vr::E_BIO,
                vr::E_DRIVE,
                vr::E_STANDBY,
                vr::T_OVER,
                vr::T_MOVING,
            ] {
                prop_assert!(at(&y, v) >= at(&prev, v), "{} decreased at t = {}", v, t);
            }
            prev = y;
        }
        Ok(true)
    }

    #[test]
    fn random_parameter_sets_run_or_are_refused() {
        let cases = super::fuzz::cases(1000);
        let mut runner = TestRunner::new(Config {
            cases,
            failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
            ..Config::default()
        });
        let ran = std::cell::Cell::new(0u32);
        runner
            .run(&set(), |s| {
                if check(&s)? {
                    ran.set(ran.get() + 1);
                }
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{e}"));
        eprintln!(
            "plant: {cases} random parameter sets, {} accepted and run",
            ran.get()
        );
        assert!(
            ran.get() > cases / 4,
            "too few sets were valid to test anything"
        );
    }
}
