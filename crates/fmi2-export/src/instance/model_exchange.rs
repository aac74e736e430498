//! Model Exchange: the continuous states, their derivatives and nominals,
//! the event indicators and the modes of the host's integration.

use super::{Instance, Refused};
use crate::build_shared::event_indicator_name;
use crate::model::FmuModel;
use crate::state_machine::{Func, Interface, State, Status};
use crate::version::Version;

/// fmi2EventInfo of fmi2NewDiscreteStates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_of_continuous_states_changed: bool,
    pub values_of_continuous_states_changed: bool,
    pub next_event_time: Option<f64>,
}

/// Watches for the state events a host steps over: a sign change of an
/// event indicator that the host does not follow with fmi2EnterEventMode
/// (fmi3EnterEventMode: the warning names the instance's own functions).
/// The model's discrete state is then never updated, so its results are
/// silently wrong; the first such change is logged as a warning.
///
/// Signs are compared only at fmi2CompletedIntegratorStep, the host's word
/// that a step is accepted (the XML does not declare
/// completedIntegratorStepNotNeeded, so every host calls it). The states set
/// by fmi2SetContinuousStates are trial points: an implicit solver's Newton
/// iterates, a Runge-Kutta stage, or the bisection of a host locating the
/// event, which goes back and forth across it before entering Event Mode.
/// A change seen at one completed step is only pending: a host that handles
/// events completes that step, locates the event (going back in time) and
/// enters Event Mode. It is missed when the host completes a later step, past
/// the time the change was seen, with no fmi2EnterEventMode in between.
#[derive(Debug, Default)]
pub(super) struct EventWatch {
    /// Time and signs (z > 0) at the last completed step, or on entering
    /// Continuous-Time Mode; `None` while unknown (after an FMU state was
    /// set or when the model could not compute its indicators).
    last: Option<(f64, Vec<bool>)>,
    /// The first sign change since Event Mode, not yet followed by it.
    pending: Option<SignChange>,
    /// The warning has been logged (once per instance).
    warned: bool,
}

/// Event indicator `k` changed sign between the completed steps at `from`
/// and `to`.
#[derive(Clone, Copy, Debug)]
struct SignChange {
    k: usize,
    from: f64,
    to: f64,
}

impl EventWatch {
    /// The host restored an FMU state: its signs say nothing about the
    /// steps before (the warning, once given, stays given).
    pub(super) fn forget(&mut self) {
        self.last = None;
        self.pending = None;
    }
}

impl<M: FmuModel> Instance<M> {
    /// The signs of the event indicators now; `None` without indicators or
    /// when the model cannot compute them (the watch then waits).
    fn indicator_signs(&mut self) -> Option<Vec<bool>> {
        if M::EVENT_INDICATORS == 0 {
            return None;
        }
        let mut z = vec![0.0; M::EVENT_INDICATORS];
        self.sim.model.get_event_indicators(&mut z).ok()?;
        Some(z.iter().map(|&z| z > 0.0).collect())
    }

    /// Starts watching from the current time and states: Event Mode is
    /// done, so a change pending before it was handled.
    fn watch_from_here(&mut self) {
        self.watch.pending = None;
        self.watch.last = self.indicator_signs().map(|s| (self.sim.time, s));
    }

    /// At a completed step (see `EventWatch`).
    fn watch_completed_step(&mut self) {
        if self.watch.warned {
            return;
        }
        let t = self.sim.time;
        if let Some(c) = self.watch.pending.filter(|c| t > c.to) {
            self.watch.warned = true;
            self.warn_missed_event(c, t);
            return;
        }
        let now = self.indicator_signs();
        if let (Some((from, before)), Some(now), None) =
            (&self.watch.last, &now, self.watch.pending)
        {
            if let Some(k) = before.iter().zip(now).position(|(b, n)| b != n) {
                self.watch.pending = Some(SignChange {
                    k,
                    from: *from,
                    to: t,
                });
            }
        }
        self.watch.last = now.map(|s| (t, s));
    }

    /// The warning: fmi2Warning in the log, while the call itself returns
    /// fmi2OK. The standard makes fmi2Warning the status of a call whose own
    /// computation is "not quite right"; this step was computed correctly,
    /// and what went wrong is the host's earlier sequence of calls, which the
    /// message explains. A warning status would also stop hosts that treat
    /// anything but fmi2OK as failure, on a message they may not show.
    fn warn_missed_event(&self, c: SignChange, t: f64) {
        let f = self.name(Func::CompletedIntegratorStep);
        let enter = self.name(Func::EnterEventMode);
        let update = self.name(Func::NewDiscreteStates);
        let SignChange { k, from, to } = c;
        // As each version names it: FMI 2.0 by its place in the array
        // fmi2GetEventIndicators fills, FMI 3.0 by its variable.
        let which = match self.version {
            Version::Fmi2 => format!("event indicator z[{k}]"),
            Version::Fmi3 => format!("event indicator {}", event_indicator_name(k)),
        };
        let what = match self.sim.model.event_indicator_meaning(k) {
            Some(meaning) => format!("{which} ({meaning})"),
            None => which,
        };
        self.logging.log(
            Status::Warning,
            &format!(
                "{f}: {what} changed sign between t = {from} s and t = {to} s, and the step to \
                 t = {t} s was completed without {enter}: this host does not handle state \
                 events. The model's switches at them are not made (neither this one nor any \
                 later one, which is not reported again), so its results can be wrong from here \
                 on. Locate each sign change and call {enter} and {update} there, as a host with \
                 event handling does, or use the FMU's Co-Simulation, which handles its events \
                 itself."
            ),
        );
    }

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
        self.watch_from_here();
        Status::Ok
    }

    /// No step events. When the model asks to stop (it left its
    /// valid range), `terminate` is set and the reason logged as a warning.
    /// A state event the host stepped over is warned of (`EventWatch`).
    pub(crate) fn completed_integrator_step(&mut self, terminate: &mut bool) -> Status {
        let f = Func::CompletedIntegratorStep;
        self.watch_completed_step();
        match self.sim.model.completed_integrator_step() {
            Ok(None) => {
                *terminate = false;
                Status::Ok
            }
            Ok(Some(reason)) => {
                *terminate = true;
                let t = self.sim.time;
                let name = self.name(f);
                self.logging.log(
                    Status::Warning,
                    &format!("{name}: terminateSimulation at t = {t}: {reason}"),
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
