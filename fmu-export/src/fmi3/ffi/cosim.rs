//! fmi3DoStep and the functions not provided. Each `unsafe fn` keeps the contract of
//! [`super`].

use super::*;

/// `fmi3DoStep`. Steps are never cut short and there are no events, so
/// `earlyReturn` and `eventHandlingNeeded` are false; a discarded step (the model
/// cannot go on from it) sets `terminateSimulation`, and `lastSuccessfulTime` is the
/// time up to which the step succeeded.
///
/// # Safety
/// Module contract; the four results are NULL or valid for writing one value.
#[allow(clippy::too_many_arguments)] // the signature of fmi3DoStep
pub unsafe fn do_step<M: FmuModel>(
    fmu: Fmu,
    c: fmi3Instance,
    current: fmi3Float64,
    h: fmi3Float64,
    _no_set_fmu_state_prior: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3DoStep";
    // SAFETY: module contract; every result pointer is checked for NULL before the
    // step and written only afterwards.
    unsafe {
        with_instance::<M>(c, F, fmu, |inst| {
            let results = [
                ("eventHandlingNeeded", event_handling_needed.is_null()),
                ("terminateSimulation", terminate_simulation.is_null()),
                ("earlyReturn", early_return.is_null()),
            ];
            if let Some((name, _)) = results.iter().find(|(_, null)| *null) {
                return null_arg(inst, F, name);
            }
            if last_successful_time.is_null() {
                return null_arg(inst, F, "lastSuccessfulTime");
            }
            let s = match inst.do_step(current, h) {
                Ok(s) | Err(s) => s,
            };
            match s {
                Status::Ok | Status::Warning => {
                    *event_handling_needed = false;
                    *terminate_simulation = false;
                    *early_return = false;
                    *last_successful_time = inst.time();
                }
                Status::Discard => {
                    *event_handling_needed = false;
                    *terminate_simulation = true;
                    *early_return = false;
                    *last_successful_time = inst.last_successful_time().unwrap_or(current);
                }
                _ => {}
            }
            s as fmi3Status
        })
    }
}

/// Every function this FMU does not provide: fmi3Error, saying why
/// ([`Function::why`]); the instance is then in the error state, as after any
/// fmi3Error.
///
/// # Safety
/// Module contract.
pub unsafe fn not_provided<M: FmuModel>(fmu: Fmu, c: fmi3Instance, f: Function) -> fmi3Status {
    let func = f.name();
    // SAFETY: module contract.
    unsafe { with_instance::<M>(c, func, fmu, |inst| inst.fail(func, f.why()) as fmi3Status) }
}
