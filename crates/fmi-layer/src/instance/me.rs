//! Model Exchange: Event and Continuous-Time Mode, time, continuous states, their
//! derivatives and nominals, event indicators (FMI 2.0 and 3.0).

use super::Instance;
use crate::state::{FmiState, Interface};
use crate::status::{FmiError, FmiResult};
use crate::Model;

impl<M: Model> Instance<M> {
    // ---- Model Exchange -------------------------------------------------------------

    fn check_state_count(what: &str, n: usize) -> FmiResult {
        let expected = M::info().continuous_states.len();
        if n != expected {
            return Err(FmiError::error(format!(
                "{what}: {n} values passed, the FMU has {expected} continuous states"
            )));
        }
        Ok(())
    }

    /// `fmi2EnterEventMode` / `fmi3EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> FmiResult {
        // FMI 3.0 section 4.2: a Co-Simulation instance enters Event Mode only when the
        // importer instantiated it with eventModeUsed = true.
        if self.iface == Interface::Fmi3Cs && !self.event_mode_used {
            return Err(FmiError::error(
                "the instance was created with eventModeUsed = false, so it has no Event Mode",
            ));
        }
        self.layer.state = FmiState::EventMode;
        self.layer.event_time = self.layer.time;
        Ok(())
    }

    /// `fmi2CompletedIntegratorStep` / `fmi3CompletedIntegratorStep`: the model never asks for
    /// an event or for the simulation to end; the time is kept for [`Instance::set_time`].
    pub fn completed_integrator_step(&mut self) -> FmiResult {
        self.layer.completed = [self.layer.completed[1], self.layer.time];
        Ok(())
    }

    /// `fmi2NewDiscreteStates` / `fmi3UpdateDiscreteStates`: the model has no discrete states
    /// and no time events, so nothing changes and no further event iteration is needed.
    pub fn new_discrete_states(&mut self) -> FmiResult {
        Ok(())
    }

    /// `fmi2EnterContinuousTimeMode` / `fmi3EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> FmiResult {
        self.layer.state = FmiState::ContinuousTimeMode;
        Ok(())
    }

    /// `fmi3EnterStepMode`: from Event Mode (FMI 3.0 Co-Simulation with `eventModeUsed`).
    pub fn enter_step_mode(&mut self) -> FmiResult {
        self.layer.state = FmiState::StepComplete;
        Ok(())
    }

    /// `fmi2SetTime` / `fmi3SetTime`: a finite time. FMI 2.0 allows any (an integrator may step
    /// back after rejecting a step). FMI 3.0 (`fmi3SetTime`, section 3.2.1) allows no time below
    /// startTime, the time of the second-last `fmi3CompletedIntegratorStep` or that of the last
    /// `fmi3EnterEventMode`: a rejected step goes back no further than the last completed one.
    pub fn set_time(&mut self, t: f64) -> FmiResult {
        if !t.is_finite() {
            return Err(FmiError::error(format!("time = {t} s is not finite")));
        }
        if self.iface.is_fmi3() {
            let l = &self.layer;
            for (floor, what) in [
                (l.start_time, "startTime"),
                (
                    l.completed[0],
                    "the time of the second-last fmi3CompletedIntegratorStep",
                ),
                (l.event_time, "the time of the last fmi3EnterEventMode"),
            ] {
                if t < floor {
                    return Err(FmiError::error(format!(
                        "time = {t:e} s is below {what} = {floor:e} s (FMI 3.0 fmi3SetTime)"
                    )));
                }
            }
        }
        self.model.set_time(t)?;
        self.layer.time = t;
        Ok(())
    }

    /// `fmi2SetContinuousStates`: every value finite, as many as the FMU has states.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> FmiResult {
        Self::check_state_count("continuous states", x.len())?;
        let states = M::info().continuous_states;
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            let name = self.lookup(states[k].state).map_or("?", |v| v.name);
            return Err(FmiError::error(format!(
                "state {name} = {} is not finite",
                x[k]
            )));
        }
        self.model.set_continuous_states(x)?;
        Ok(())
    }

    /// `fmi2GetContinuousStates`.
    pub fn get_continuous_states(&self, x: &mut [f64]) -> FmiResult {
        Self::check_state_count("continuous states", x.len())?;
        self.model.get_continuous_states(x)?;
        Ok(())
    }

    /// `fmi2GetDerivatives`: dx/dt at the present states, inputs and time.
    pub fn get_derivatives(&self, dx: &mut [f64]) -> FmiResult {
        Self::check_state_count("state derivatives", dx.len())?;
        self.model.get_derivatives(dx)?;
        Ok(())
    }

    /// `fmi2GetNominalsOfContinuousStates`.
    pub fn get_nominals(&self, out: &mut [f64]) -> FmiResult {
        Self::check_state_count("nominals", out.len())?;
        for (o, s) in out.iter_mut().zip(M::info().continuous_states) {
            *o = s.nominal;
        }
        Ok(())
    }

    /// `fmi2GetEventIndicators`: the FMU has none, so only an empty array is accepted.
    pub fn get_event_indicators(&self, n: usize) -> FmiResult {
        if n != 0 {
            return Err(FmiError::error(format!(
                "{n} event indicators asked for, the FMU has none (numberOfEventIndicators = 0)"
            )));
        }
        Ok(())
    }
}
