//! Model Exchange: the continuous states, their derivatives and nominals,
//! the event indicators and the modes of the host's integration.

use super::{Instance, Refused};
use crate::model::FmuModel;
use crate::state_machine::{Func, Interface, State, Status};

/// fmi2EventInfo of fmi2NewDiscreteStates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_of_continuous_states_changed: bool,
    pub values_of_continuous_states_changed: bool,
    pub next_event_time: Option<f64>,
}

impl<M: FmuModel> Instance<M> {
    /// Notes the continuous states, for valuesOfContinuousStatesChanged.
    pub(super) fn remember_states(&mut self) {
        if self.sim.interface != Interface::ModelExchange {
            return;
        }
        let mut x = self.states_at_event.take().unwrap_or_default();
        x.resize(self.n_states(), 0.0);
        self.states_at_event = self
            .sim
            .model
            .get_continuous_states(&mut x)
            .ok()
            .map(|()| x);
    }

    /// `n` (argument `name`) must be the number of continuous states.
    fn check_nx(&mut self, f: Func, name: &str, n: usize) -> Result<(), Refused> {
        let nx = self.n_states();
        if n == nx {
            Ok(())
        } else {
            Err(self.fail(
                f,
                format_args!("{name} = {n} refused: this FMU has {nx} continuous states"),
            ))
        }
    }

    pub(crate) fn enter_event_mode(&mut self) -> Status {
        if self.sim.state == State::ContinuousTimeMode {
            self.sim.state = State::EventMode;
            self.remember_states();
        }
        Status::Ok
    }

    /// Updates the model's discrete state at a state event; the event
    /// iteration then ends (no time events). The continuous states changed
    /// if the update or a setter in Event Mode (a tunable parameter, say)
    /// changed them.
    pub(crate) fn new_discrete_states(&mut self, info: &mut EventInfo) -> Status {
        let f = Func::NewDiscreteStates;
        if let Err(message) = self.sim.model.update_discrete_states() {
            return self.fail(f, message);
        }
        let before = self.states_at_event.clone();
        self.remember_states();
        let changed = match (&before, &self.states_at_event) {
            (Some(a), Some(b)) => a != b,
            _ => true,
        };
        *info = EventInfo {
            values_of_continuous_states_changed: changed,
            ..EventInfo::default()
        };
        Status::Ok
    }

    pub(crate) fn enter_continuous_time_mode(&mut self) -> Status {
        self.sim.state = State::ContinuousTimeMode;
        Status::Ok
    }

    /// No step events. When the model asks to stop (it left its
    /// valid range), `terminate` is set and the reason logged as a warning.
    pub(crate) fn completed_integrator_step(&mut self, terminate: &mut bool) -> Status {
        let f = Func::CompletedIntegratorStep;
        match self.sim.model.completed_integrator_step() {
            Ok(None) => {
                *terminate = false;
                Status::Ok
            }
            Ok(Some(reason)) => {
                *terminate = true;
                let t = self.sim.time;
                self.logging.log(
                    Status::Warning,
                    &format!("{f}: terminateSimulation at t = {t}: {reason}"),
                );
                Status::Warning
            }
            Err(message) => self.fail(f, message),
        }
    }

    pub(crate) fn set_time(&mut self, t: f64) -> Status {
        let f = Func::SetTime;
        if !t.is_finite() {
            return self.fail(f, format_args!("time = {t} is not a finite number"));
        }
        self.sim.time = t;
        self.sim.model.set_time(t);
        Status::Ok
    }

    pub(crate) fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        let f = Func::SetContinuousStates;
        if let Err(s) = self.check_nx(f, "nx", x.len()) {
            return s;
        }
        if let Some((i, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            let name = M::VARIABLES[self.states.vrs[i] as usize].name;
            return self.fail(
                f,
                format_args!("x[{i}] ({name}) = {v} refused: not a finite number"),
            );
        }
        match self.sim.model.set_continuous_states(x) {
            Ok(()) => Status::Ok,
            Err(message) => self.fail(f, message),
        }
    }

    /// fmi2GetContinuousStates or fmi2GetDerivatives.
    pub(crate) fn get_states(&mut self, f: Func, out: &mut [f64]) -> Status {
        if let Err(s) = self.check_nx(f, "nx", out.len()) {
            return s;
        }
        let result = match f {
            Func::GetDerivatives => self.sim.model.get_derivatives(out),
            _ => self.sim.model.get_continuous_states(out),
        };
        match result {
            Ok(()) => Status::Ok,
            Err(message) => self.fail(f, message),
        }
    }

    /// The model's nominals (the table declares none: 1.0 in the XML).
    pub(crate) fn get_nominals(&mut self, out: &mut [f64]) -> Status {
        let f = Func::GetNominalsOfContinuousStates;
        if let Err(s) = self.check_nx(f, "nx", out.len()) {
            return s;
        }
        self.sim.model.nominals(out);
        Status::Ok
    }

    /// The model's `EVENT_INDICATORS` indicators; `ni` must be that number.
    pub(crate) fn get_event_indicators(&mut self, z: &mut [f64]) -> Status {
        let f = Func::GetEventIndicators;
        let ni = M::EVENT_INDICATORS;
        if z.len() != ni {
            return self.fail(
                f,
                format_args!(
                    "ni = {} refused: this FMU has {ni} event indicators (numberOfEventIndicators)",
                    z.len()
                ),
            );
        }
        if ni == 0 {
            return Status::Ok;
        }
        match self.sim.model.get_event_indicators(z) {
            Ok(()) => Status::Ok,
            Err(message) => self.fail(f, message),
        }
    }
}
