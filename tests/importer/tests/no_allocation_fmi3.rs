//! No allocation in an FMI 3.0 co-simulation step, as `no_allocation.rs` shows for
//! FMI 2.0: both models coupled in process through the FMI 3.0 face's real C
//! functions (fmu-export's `fmi3::ffi`, the functions `export_fmu3!` forwards to),
//! Gauss–Seidel at 1 s over a lit afternoon, the sunset and part of a night, then
//! 0.1 s and 3600 s plant steps; a counting global allocator shows that fmi3DoStep,
//! fmi3GetFloat64 (time included), fmi3GetInt32, fmi3GetBoolean, fmi3SetFloat64 and
//! fmi3SetBoolean allocate nothing with logging off.
//!
//! Its own test binary: the allocator is global (it counts per thread).

use std::ffi::{CString, c_void};
use std::ptr::{null, null_mut};

use fmu_controller::Controller;
use fmu_controller::fmu::vr as cvr;
use fmu_export::FmuModel;
use fmu_export::ffi::Fmu;
use fmu_export::fmi3::ffi::{self as f3, fmi3Instance};
use fmu_export::harness::CountingAlloc;
use fmu_plant::Plant;
use fmu_plant::fmu::vr as pvr;

#[global_allocator]
static ALLOC: CountingAlloc = CountingAlloc;

/// An initialised FMI 3.0 instance of `M` over [start, stop].
struct Slave<M: FmuModel> {
    fmu: Fmu,
    c: fmi3Instance,
    _m: std::marker::PhantomData<M>,
}

impl<M: FmuModel> Slave<M> {
    fn new(start: f64, stop: f64) -> Self {
        // The token lives as long as the test, as the export macro's static does.
        let token: &'static str = Box::leak(fmu_export::fmi3::instantiation_token::<M>().into());
        let fmu = Fmu::new(token);
        let token = CString::new(token).unwrap();
        // SAFETY: valid NUL-terminated strings, no logger, no intermediate variables.
        let c = unsafe {
            f3::instantiate_co_simulation::<M>(
                fmu,
                c"m".as_ptr(),
                token.as_ptr(),
                null(),
                false,
                false,
                false,
                false,
                null(),
                0,
                null_mut(),
                None,
                None,
            )
        };
        assert!(!c.is_null());
        let s = Self {
            fmu,
            c,
            _m: std::marker::PhantomData,
        };
        // SAFETY: `c` is a live instance of this model.
        unsafe {
            assert_eq!(
                f3::enter_initialization_mode::<M>(fmu, c, false, 0.0, start, true, stop),
                0
            );
            let f = fmu_export::fmi3::calls::Function::ExitInitializationMode;
            assert_eq!(f3::simple::<M>(fmu, c, f), 0);
        }
        s
    }

    fn get(&self, vr: &[u32], out: &mut [f64]) -> u32 {
        // SAFETY: arrays valid for their lengths.
        unsafe {
            f3::get_float64::<M>(
                self.fmu,
                self.c,
                vr.as_ptr(),
                vr.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        }
    }

    fn set(&self, vr: &[u32], v: &[f64]) -> u32 {
        // SAFETY: arrays valid for their lengths.
        unsafe {
            f3::set_float64::<M>(self.fmu, self.c, vr.as_ptr(), vr.len(), v.as_ptr(), v.len())
        }
    }

    fn step(&self, t: f64, h: f64) -> u32 {
        let (mut a, mut b, mut c, mut last) = (false, false, false, 0.0);
        // SAFETY: the four results are valid for writing.
        unsafe {
            f3::do_step::<M>(
                self.fmu, self.c, t, h, true, &mut a, &mut b, &mut c, &mut last,
            )
        }
    }
}

impl<M: FmuModel> Drop for Slave<M> {
    fn drop(&mut self) {
        // SAFETY: freed once.
        unsafe { f3::free_instance::<M>(self.fmu, self.c) }
    }
}

#[test]
fn fmi3_co_simulation_steps_do_not_allocate() {
    let (start, stop) = (50_400.0, 50_400.0 + 10.0 * 3600.0); // 14:00 to 00:00
    let plant = Slave::<Plant>::new(start, stop + 2.0 * 3600.0);
    let ctrl = Slave::<Controller>::new(start, stop);
    let coupled = [pvr::I_AV, pvr::BETA, pvr::SUN_ZENITH];
    let c_in = [cvr::I_AV, cvr::BETA, cvr::SUN_ZENITH];
    let (mut y, mut u, mut mode) = ([0.0; 3], [0.0], [0i32]);
    let (mut energies, mut at_limit) = ([0.0; 3], [false]);
    let step = |t: f64,
                y: &mut [f64; 3],
                u: &mut [f64; 1],
                mode: &mut [i32; 1],
                energies: &mut [f64; 3],
                at_limit: &mut [bool; 1]| {
        let mut s = plant.get(&coupled, y);
        s |= ctrl.set(&c_in, y);
        s |= ctrl.step(t, 1.0);
        s |= ctrl.get(&[cvr::U_CMD], u);
        // SAFETY: arrays valid for their lengths.
        s |= unsafe {
            f3::get_int32::<Controller>(
                ctrl.fmu,
                ctrl.c,
                [cvr::MODE].as_ptr(),
                1,
                mode.as_mut_ptr(),
                1,
            )
        };
        s |= plant.set(&[pvr::U_CMD], u);
        s |= plant.step(t, 1.0);
        s |= plant.get(
            &[pvr::E_NET, pvr::I_EFF, fmu_export::fmi3::TIME_VR],
            energies,
        );
        // SAFETY: arrays valid for their lengths.
        s |= unsafe {
            f3::get_boolean::<Plant>(
                plant.fmu,
                plant.c,
                [pvr::AT_LIMIT].as_ptr(),
                1,
                at_limit.as_mut_ptr(),
                1,
            )
        };
        assert_eq!(s, 0, "a call failed at t = {t}");
    };
    // One step first: anything set up lazily is not a per-step cost.
    step(
        start,
        &mut y,
        &mut u,
        &mut mode,
        &mut energies,
        &mut at_limit,
    );
    let t = start + 1.0;
    let before = CountingAlloc::count();
    let n = ((stop - t) / 1.0).round() as u64;
    for k in 0..n {
        step(
            t + k as f64,
            &mut y,
            &mut u,
            &mut mode,
            &mut energies,
            &mut at_limit,
        );
    }
    let t_end = t + n as f64;
    for k in 0..600u32 {
        let tk = t_end + f64::from(k) * 0.1;
        assert_eq!(plant.step(tk, t_end + f64::from(k + 1) * 0.1 - tk), 0);
    }
    assert_eq!(plant.step(t_end + 60.0, 3600.0), 0);
    let allocations = CountingAlloc::count() - before;
    assert_eq!(
        allocations, 0,
        "{allocations} allocations in {n} coupled FMI 3.0 steps"
    );
    assert!(energies[0] > 0.0, "E_net = {}", energies[0]);
    assert_eq!(energies[2], t_end, "time read through fmi3GetFloat64");

    // fmi3SetBoolean: the plant's Boolean parameter, before initialisation.
    let token: &'static str = Box::leak(fmu_export::fmi3::instantiation_token::<Plant>().into());
    let fmu = Fmu::new(token);
    let token = CString::new(token).unwrap();
    // SAFETY: as in Slave::new; the instance is freed below.
    unsafe {
        let c = f3::instantiate_co_simulation::<Plant>(
            fmu,
            c"fresh".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            null(),
            0,
            null_mut::<c_void>(),
            None,
            None,
        );
        let before = CountingAlloc::count();
        for v in [true, false] {
            let s = f3::set_boolean::<Plant>(
                fmu,
                c,
                [pvr::MECH_START_ALIGNED].as_ptr(),
                1,
                [v].as_ptr(),
                1,
            );
            assert_eq!(s, 0);
        }
        assert_eq!(
            CountingAlloc::count() - before,
            0,
            "fmi3SetBoolean allocates"
        );
        // The count is sensitive: an error formats its message, which allocates.
        let probe = CountingAlloc::count();
        assert_eq!(
            f3::set_float64::<Plant>(fmu, c, [0].as_ptr(), 1, [1.0].as_ptr(), 1),
            3
        );
        assert!(CountingAlloc::count() > probe);
        f3::free_instance::<Plant>(fmu, c);
    }
}
