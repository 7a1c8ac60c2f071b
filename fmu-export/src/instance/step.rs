//! fmi2DoStep, its time checks and work limit, and the status queries.

use super::{Call, Instance, State, Status};
use crate::model::{FmuModel, MAX_WORK_PER_STEP, StepError};

/// Round-off allowed between the master's communication point and the FMU's time, in
/// units in the last place of that time: a master computing `t0 + k·h` and one adding
/// `h` step after step differ by a few.
const TIME_ULPS: f64 = 16.0;

/// Also allowed, as a fraction of the step: still far below anything a model resolves.
const TIME_STEP_FRACTION: f64 = 1e-9;

/// The distance from `x` to the next larger double.
fn ulp(x: f64) -> f64 {
    let x = x.abs();
    f64::from_bits(x.to_bits() + 1) - x
}

/// Do two times agree up to round-off? A few ulps of the times or a tiny fraction of
/// the step `h`, whichever is larger: never a tolerance that grows with |t| to seconds.
pub fn time_close(a: f64, b: f64, h: f64) -> bool {
    let tol = (TIME_ULPS * ulp(a.abs().max(b.abs()))).max(TIME_STEP_FRACTION * h.abs());
    (a - b).abs() <= tol
}

impl<M: FmuModel> Instance<M> {
    /// fmi2DoStep.
    pub fn do_step(&mut self, current: f64, h: f64) -> Result<Status, Status> {
        const F: &str = "fmi2DoStep";
        self.check(Call::DoStep, F)?;
        if !(h > 0.0 && h.is_finite()) {
            return Err(self.fail(
                F,
                &format!("communicationStepSize = {h} must be positive and finite"),
            ));
        }
        if !(current.is_finite() && time_close(current, self.s.time, h)) {
            let t = self.s.time;
            return Err(self.fail(
                F,
                &format!("currentCommunicationPoint = {current} does not match the FMU time {t}"),
            ));
        }
        // From here on the master's time is the time: it is close to ours (checked
        // above), and adding h to our own copy step after step would drift by round-off
        // (about 1e-7 s after 68,000 steps of 0.1 s), which models that snap to a grid
        // would see as a sliver step.
        let end = current + h;
        if end == current {
            return Err(self.fail(
                F,
                &format!(
                    "communicationStepSize = {h} does not advance time: {current} + {h} is \
                     {current} in double precision"
                ),
            ));
        }
        if let Some(stop) = self.s.stop_time
            && end > stop
            && !time_close(end, stop, h)
        {
            return Err(self.fail(
                F,
                &format!(
                    "a step to t = {end} goes past the stop time {stop} set in fmi2SetupExperiment"
                ),
            ));
        }
        if let Some(w) = self.s.model.step_work(current, h)
            && (w.units.is_nan() || w.units > MAX_WORK_PER_STEP)
        {
            return Err(self.fail(
                F,
                &format!(
                    "communicationStepSize = {h} would need {:e} {}, more than the limit of \
                     {MAX_WORK_PER_STEP:e} per fmi2DoStep; take shorter communication steps",
                    w.units, w.unit
                ),
            ));
        }
        self.trace(|| format!("{F}(t = {current}, h = {h})"));
        match self.s.model.do_step(current, h) {
            Ok(()) => {}
            Err(StepError::Discard {
                message,
                last_successful_time,
            }) => return Ok(self.discard(&message, last_successful_time)),
            Err(StepError::Error(message)) => return Err(self.fail(F, &message)),
        }
        // A safety net rather than physics: a non-finite output is never handed to a
        // master as if it were a result.
        if let Some(name) = self.hold_finite() {
            let t = self.s.time;
            return Ok(self.discard(&format!("output {name} is not finite after the step"), t));
        }
        self.s.time = end;
        self.s.last_successful_time = end;
        if self.enabled(Status::Ok) {
            let me = &*self;
            me.s.model.report_events(current, h, &mut |event| {
                me.log(Status::Ok, &format!("t = {end}: {event}"));
            });
        }
        Ok(Status::Ok)
    }

    fn discard(&mut self, message: &str, last_successful_time: f64) -> Status {
        self.log_with(Status::Discard, || format!("fmi2DoStep: {message}"));
        self.s.state = State::StepFailed;
        self.s.last_successful_time = last_successful_time;
        for (c, &held) in self.computed.iter().zip(&self.s.held) {
            let x = (c.get)(&self.s.model);
            if !x.is_finite() {
                self.log_with(Status::Discard, || {
                    format!(
                        "fmi2DoStep: {} is {x} after the failed step; fmi2GetReal returns its \
                         last finite value {held}",
                        c.name
                    )
                });
            }
        }
        Status::Discard
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&mut self) -> Result<f64, Status> {
        self.check(Call::GetStatus, "fmi2GetRealStatus")?;
        Ok(self.s.last_successful_time)
    }

    /// fmi2GetBooleanStatus(fmi2Terminated): true once a step has failed, since the
    /// model cannot go on from there without a reset.
    pub fn terminated(&mut self) -> Result<bool, Status> {
        self.check(Call::GetStatus, "fmi2GetBooleanStatus")?;
        Ok(self.s.state == State::StepFailed)
    }

    /// A status query this FMU cannot answer (a kind it does not have, or asked
    /// through the function of another type): fmi2Discard, and the instance stays
    /// usable, as FMI 2.0.2 section 4.2.3 says.
    pub fn status_not_available(&mut self, func: &'static str, kind: u32) -> Status {
        if let Err(s) = self.check(Call::GetStatus, func) {
            return s;
        }
        self.log_with(Status::Discard, || {
            format!(
                "{func}: status kind {kind} is not available through {func} (steps are \
                 synchronous; this FMU answers fmi2GetStatus(fmi2DoStepStatus), \
                 fmi2GetRealStatus(fmi2LastSuccessfulTime) and \
                 fmi2GetBooleanStatus(fmi2Terminated))"
            )
        });
        Status::Discard
    }
}
