//! Co-simulation: fmi2DoStep, the status queries, and the capabilities declared
//! false (exported, refusing with a message).
//!
//! # Safety
//! Every `unsafe fn` here relies on the contract in the docs of the parent module
//! ("module contract").

use super::*;

/// `fmi2GetDirectionalDerivative`, `fmi2SetRealInputDerivatives`,
/// `fmi2GetRealOutputDerivatives`, `fmi2CancelStep`: not provided.
///
/// # Safety
/// Module contract.
pub unsafe fn not_provided<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    call: Call,
    why: &'static str,
) -> fmi2Status {
    let func = call.name("");
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, func, fmu, |inst| {
            if let Err(s) = inst.check(call, func) {
                return s as fmi2Status;
            }
            inst.fail(func, why) as fmi2Status
        })
    }
}

/// `fmi2DoStep`.
///
/// # Safety
/// Module contract.
pub unsafe fn do_step<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    current: fmi2Real,
    h: fmi2Real,
    _no_set_fmu_state_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, "fmi2DoStep", fmu, |inst| {
            match inst.do_step(current, h) {
                Ok(s) | Err(s) => s as fmi2Status,
            }
        })
    }
}

/// `fmi2GetStatus`, `fmi2GetRealStatus`, `fmi2GetIntegerStatus`,
/// `fmi2GetBooleanStatus`, `fmi2GetStringStatus`.
///
/// # Safety
/// Module contract; `value` valid for one element of the kind's type.
pub unsafe fn get_status<M: FmuModel>(
    fmu: Fmu,
    c: fmi2Component,
    func: &'static str,
    kind: fmi2StatusKind,
    value: StatusOut,
) -> fmi2Status {
    // SAFETY: module contract.
    unsafe {
        with_instance::<M>(c, func, fmu, |inst| {
            if let Err(s) = inst.check(Call::GetStatus, func) {
                return s as fmi2Status;
            }
            match (kind, value) {
                (FMI2_LAST_SUCCESSFUL_TIME, StatusOut::Real(p)) if !p.is_null() => {
                    match inst.last_successful_time() {
                        Ok(t) => {
                            *p = t;
                            Status::Ok as fmi2Status
                        }
                        Err(s) => s as fmi2Status,
                    }
                }
                (FMI2_TERMINATED, StatusOut::Boolean(p)) if !p.is_null() => {
                    match inst.terminated() {
                        Ok(t) => {
                            *p = fmi2Boolean::from(t);
                            Status::Ok as fmi2Status
                        }
                        Err(s) => s as fmi2Status,
                    }
                }
                (FMI2_DO_STEP_STATUS, StatusOut::Status(p)) if !p.is_null() => {
                    // Steps are synchronous: the last one has completed.
                    *p = if inst.state() == State::StepFailed {
                        Status::Discard as fmi2Status
                    } else {
                        Status::Ok as fmi2Status
                    };
                    Status::Ok as fmi2Status
                }
                (_, v) if v.is_null() => null_arg(inst, func, "value"),
                _ => inst.status_not_available(func, kind) as fmi2Status,
            }
        })
    }
}

/// Where a status query writes its answer.
#[derive(Clone, Copy)]
pub enum StatusOut {
    Status(*mut fmi2Status),
    Real(*mut fmi2Real),
    Integer(*mut fmi2Integer),
    Boolean(*mut fmi2Boolean),
    String(*mut fmi2String),
}

impl StatusOut {
    fn is_null(self) -> bool {
        match self {
            StatusOut::Status(p) => p.is_null(),
            StatusOut::Real(p) => p.is_null(),
            StatusOut::Integer(p) => p.is_null(),
            StatusOut::Boolean(p) => p.is_null(),
            StatusOut::String(p) => p.is_null(),
        }
    }
}
