//! Co-Simulation stepping (`fmi2DoStep` / `fmi3DoStep`) and FMI 2.0's status queries.

use super::Instance;
use crate::state::FmiState;
use crate::status::{FmiError, FmiResult, Status, StatusKind};
use crate::table::{Causality, VarType};
use crate::Model;

impl<M: Model> Instance<M> {
    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> FmiResult {
        let now = self.layer.time;
        if !t.is_finite() || (t - now).abs() > time_tolerance(now) {
            return Err(FmiError::error(format!(
                "currentCommunicationPoint = {t:e} s differs from the current time {now:e} s"
            )));
        }
        if !h.is_finite() || h <= 0.0 {
            return Err(FmiError::error(format!(
                "communicationStepSize = {h:e} s must be finite and > 0"
            )));
        }
        if let Some(stop) = self.layer.stop_time {
            if t + h > stop + time_tolerance(stop) {
                return Err(FmiError::error(format!(
                    "step from {t:e} s by {h:e} s ends after stopTime = {stop:e} s"
                )));
            }
        }
        // The model leaves itself unchanged when it refuses a step (the contract of
        // `Model::do_step`), so no copy is needed on this hot path.
        match self.model.do_step(t, h) {
            Ok(()) => {
                self.layer.time = t + h;
                self.layer.last_step = Status::Ok;
                Ok(())
            }
            Err(e) => {
                let e = FmiError::from(e);
                // A refused step (fmi2Error) leaves the model at the last communication point
                // and the boundary puts the instance in its error state; a step the model could
                // not complete (fmi2Discard) ends in StepFailed, as the standard says.
                if e.status == Status::Discard {
                    self.layer.last_step = e.status;
                    // FMI 3.0 has no StepFailed state: the instance stays in Step Mode at the
                    // last communication point.
                    if !self.iface.is_fmi3() {
                        self.layer.state = FmiState::StepFailed;
                    }
                }
                Err(e)
            }
        }
    }

    /// The first Real output of `model` that is not finite, with its value: a step that
    /// overflows is refused rather than handing NaN or infinity to the importer.
    pub(super) fn non_finite_output(model: &M) -> Option<(&'static str, f64)> {
        M::variables()
            .iter()
            .filter(|v| v.causality == Causality::Output && v.kind.var_type() == VarType::Real)
            .find_map(|v| match model.get_real(v.value_reference) {
                Ok(y) if !y.is_finite() => Some((v.name, y)),
                _ => None,
            })
    }

    /// `fmi2GetStatus`: only `fmi2DoStepStatus` is answered (with the status of the last
    /// step); every other kind returns `fmi2Discard`.
    pub fn get_status(&self, kind: StatusKind) -> FmiResult<Status> {
        match kind {
            StatusKind::DoStepStatus => Ok(self.layer.last_step),
            other => Err(FmiError::discard(format!(
                "status kind {other:?} is not an fmi2Status"
            ))),
        }
    }

    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the time of the last communication point.
    pub fn get_real_status(&self, kind: StatusKind) -> FmiResult<f64> {
        match kind {
            StatusKind::LastSuccessfulTime => Ok(self.layer.time),
            other => Err(FmiError::discard(format!(
                "status kind {other:?} is not a Real status"
            ))),
        }
    }

    /// `fmi2GetIntegerStatus`: no Integer status exists.
    pub fn get_integer_status(&self, kind: StatusKind) -> FmiResult<i32> {
        Err(FmiError::discard(format!(
            "status kind {kind:?} is not an Integer status"
        )))
    }

    /// `fmi2GetBooleanStatus`: `fmi2Terminated` is always false (the FMU never asks to stop).
    pub fn get_boolean_status(&self, kind: StatusKind) -> FmiResult<bool> {
        match kind {
            StatusKind::Terminated => Ok(false),
            other => Err(FmiError::discard(format!(
                "status kind {other:?} is not a Boolean status"
            ))),
        }
    }

    /// `fmi2GetStringStatus`: `fmi2PendingStatus` is not available (steps are synchronous).
    pub fn get_string_status(&self, kind: StatusKind) -> FmiResult<()> {
        Err(FmiError::discard(format!(
            "status kind {kind:?} is not available: steps are synchronous, nothing is pending"
        )))
    }
}

/// The tolerance within which two times are taken as equal: `1e-12 * max(1, |t|)` seconds.
pub fn time_tolerance(t: f64) -> f64 {
    1e-12 * t.abs().max(1.0)
}
