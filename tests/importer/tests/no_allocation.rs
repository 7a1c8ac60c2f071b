//! No allocation in a co-simulation step: both models coupled in process through the
//! export layer's real C functions (fmu-export's harness), Gauss–Seidel at 1 s as the
//! masters do, over a lit afternoon, the sunset, part of a night and with 0.1 s and
//! 3600 s plant steps; a counting global allocator shows that fmi2DoStep,
//! fmi2GetReal, fmi2GetInteger, fmi2GetBoolean and fmi2SetReal of both FMUs (and
//! fmi2SetBoolean, before initialisation) allocate nothing (with
//! debug logging off, as production masters run; logging formats messages).
//!
//! Its own test binary: the allocator is global. It counts per thread, so other tests
//! running in parallel would not disturb it anyway.

use fmu_controller::Controller;
use fmu_controller::fmu::vr as cvr;
use fmu_export::ffi::FMI2_CO_SIMULATION;
use fmu_export::harness::{CountingAlloc, Harness};
use fmu_plant::Plant;
use fmu_plant::fmu::vr as pvr;

#[global_allocator]
static ALLOC: CountingAlloc = CountingAlloc;

#[test]
fn co_simulation_steps_do_not_allocate() {
    let (start, stop) = (50_400.0, 50_400.0 + 10.0 * 3600.0); // 14:00 to 00:00
    let mut plant = Harness::<Plant>::try_instantiate("plant", None, FMI2_CO_SIMULATION, false)
        .expect("plant instantiates");
    let mut ctrl =
        Harness::<Controller>::try_instantiate("controller", None, FMI2_CO_SIMULATION, false)
            .expect("controller instantiates");
    plant.init(start, Some(stop + 2.0 * 3600.0));
    ctrl.init(start, Some(stop));

    let coupled = [pvr::I_AV, pvr::BETA, pvr::SUN_ZENITH];
    let c_in = [cvr::I_AV, cvr::BETA, cvr::SUN_ZENITH];
    let mut y = [0.0; 3];
    let mut u = [0.0];
    let mut mode = [0];
    let mut energies = [0.0; 2];
    let mut at_limit = [0];

    // One step of each before counting: anything a first call sets up lazily is not
    // a per-step cost.
    let mut t = start;
    let mut step = |plant: &mut Harness<Plant>, ctrl: &mut Harness<Controller>, t: f64| {
        let mut s = plant.get_real_into(&coupled, &mut y);
        s |= ctrl.set_real(&c_in, &y);
        s |= ctrl.do_step(t, 1.0);
        s |= ctrl.get_real_into(&[cvr::U_CMD], &mut u);
        s |= ctrl.get_integer_into(&[cvr::MODE], &mut mode);
        s |= plant.set_real(&[pvr::U_CMD], &u);
        s |= plant.do_step(t, 1.0);
        s |= plant.get_real_into(&[pvr::E_NET, pvr::I_EFF], &mut energies);
        s |= plant.get_boolean_into(&[pvr::AT_LIMIT], &mut at_limit);
        assert_eq!(s, 0, "a call failed at t = {t}");
    };
    step(&mut plant, &mut ctrl, t);
    t += 1.0;

    let before = CountingAlloc::count();
    let n = ((stop - t) / 1.0).round() as u64;
    for k in 0..n {
        step(&mut plant, &mut ctrl, t + k as f64);
    }
    let t_end = t + n as f64;
    // The plant alone: 0.1 s steps (one substep per call), then one 3600 s step.
    for k in 0..600u32 {
        let tk = t_end + f64::from(k) * 0.1;
        assert_eq!(plant.do_step(tk, t_end + f64::from(k + 1) * 0.1 - tk), 0);
    }
    assert_eq!(plant.do_step(t_end + 60.0, 3600.0), 0);
    let allocations = CountingAlloc::count() - before;

    assert_eq!(
        allocations, 0,
        "{allocations} allocations in {n} coupled steps and the plant-only steps"
    );
    // The run did something: the afternoon earned energy.
    assert!(energies[0] > 0.0, "E_net = {}", energies[0]);

    // fmi2SetBoolean: the plant's Boolean parameter, before initialisation.
    let mut fresh = Harness::<Plant>::try_instantiate("fresh", None, FMI2_CO_SIMULATION, false)
        .expect("plant instantiates");
    let before = CountingAlloc::count();
    assert_eq!(fresh.set_boolean_raw(&[pvr::MECH_START_ALIGNED], &[1]), 0);
    assert_eq!(fresh.set_boolean_raw(&[pvr::MECH_START_ALIGNED], &[0]), 0);
    assert_eq!(
        CountingAlloc::count() - before,
        0,
        "fmi2SetBoolean allocates"
    );

    // And the count is sensitive: with the logAll trace on, the FMU formats a message
    // per call, which allocates.
    let mut logged = Harness::<Plant>::new("logged");
    assert_eq!(logged.set_debug_logging(true, &["logAll"]), 0);
    logged.init(start, None);
    let probe = CountingAlloc::count();
    assert_eq!(logged.do_step(start, 1.0), 0);
    assert!(CountingAlloc::count() > probe);
}
