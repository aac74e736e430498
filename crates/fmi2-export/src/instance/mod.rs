//! One FMI 2.0 instance, Co-Simulation or Model Exchange: the state
//! machines of `state_machine` applied, and every check the standard
//! defines, in safe Rust. The C entry points (`crate::fmi2`) convert the C
//! arguments, run the state-machine check once (`Instance::enter`) and call
//! these methods, which therefore assume the call is allowed in the current
//! state. Every refusal logs a message naming the function and the cause,
//! changes nothing else and puts the instance into the Error state, as
//! fmi2Error means "this instance cannot go on" (only Reset, SetFMUstate,
//! FreeInstance and the getters remain).
//!
//! Cut by the standard's groups of functions, so each file reads as one
//! section of it: this file the instance and its life cycle, `values` the
//! getters, setters and their checks, `co_simulation` stepping and the
//! input/output derivatives, `model_exchange` the continuous states and
//! events, `fmu_states` getting, setting and (de)serializing FMU states.

mod co_simulation;
mod fmu_states;
mod model_exchange;
mod values;

use std::fmt::Display;

pub(crate) use model_exchange::EventInfo;
use model_exchange::EventWatch;
pub(crate) use values::Scalar;

use crate::fmu_state::Sim;
use crate::logging::{LogSink, Logging};
use crate::model::FmuModel;
use crate::state_machine::{allowed_in, Func, Interface, State, Status};
use crate::vardef::VarDef;
pub(crate) use crate::version::Version;

/// The continuous states of Model Exchange: the states of the table's
/// derivative variables, in table order.
struct States {
    /// Value references of the states, in state-vector order.
    vrs: Vec<u32>,
    /// By value reference: is the variable a continuous state?
    is_state: Vec<bool>,
}

impl States {
    fn of(vars: &[VarDef]) -> Self {
        let mut is_state = vec![false; vars.len()];
        let vrs = vars
            .iter()
            .filter_map(|d| d.derivative_of)
            .map(|name| {
                let i = vars
                    .iter()
                    .position(|v| v.name == name)
                    .unwrap_or_else(|| panic!("derivative of `{name}`, which the table lacks"));
                is_state[i] = true;
                vars[i].vr
            })
            .collect();
        States { vrs, is_state }
    }
}

pub(crate) struct Instance<M> {
    /// The ABI that created the instance: how its messages name things.
    version: Version,
    /// FMI 3.0's earlyReturnAllowed: a step the model ends early returns
    /// fmi3OK with earlyReturn instead of fmi3Discard.
    pub(crate) early_return_allowed: bool,
    logging: Logging,
    debug_at_instantiation: bool,
    sim: Sim<M>,
    states: States,
    /// Model Exchange: the continuous states when Event Mode was entered (or
    /// at the last fmi2NewDiscreteStates), for valuesOfContinuousStatesChanged;
    /// `None` if they could not be read.
    states_at_event: Option<Vec<f64>>,
    /// Model Exchange: the state events the host may step over.
    watch: EventWatch,
}

/// A refusal: the status to return, after it has been logged.
pub(crate) type Refused = Status;

impl<M: FmuModel> Instance<M> {
    pub(crate) fn new(
        version: Version,
        sink: Box<dyn LogSink>,
        debug: bool,
        interface: Interface,
    ) -> Self {
        Instance {
            version,
            early_return_allowed: false,
            logging: Logging::new(sink, debug),
            debug_at_instantiation: debug,
            sim: Sim::new(interface),
            states: States::of(M::VARIABLES),
            states_at_event: None,
            watch: EventWatch::default(),
        }
    }

    /// The number of continuous states (Model Exchange).
    pub(crate) fn n_states(&self) -> usize {
        self.states.vrs.len()
    }

    /// The C name of `f` in the instance's FMI version.
    pub(crate) fn name(&self, f: Func) -> String {
        self.version.name(f)
    }

    /// Logs `message` as fmi2Error from `f` and enters the Error state.
    pub(crate) fn fail(&mut self, f: Func, message: impl Display) -> Refused {
        let name = self.name(f);
        self.logging
            .log(Status::Error, &format!("{name}: {message}"));
        if self.sim.state != State::Fatal {
            self.sim.state = State::Error;
        }
        Status::Error
    }

    /// A panic inside `f`: nothing about this instance can be trusted any more.
    pub(crate) fn fatal(&mut self, f: Func, message: &str) -> Status {
        self.sim.state = State::Fatal;
        let name = self.name(f);
        self.logging
            .log(Status::Fatal, &format!("{name}: internal error: {message}"));
        Status::Fatal
    }

    /// The state-machine check, run once per call where it enters
    /// (`fmi2::entry::with`), before any of the methods below.
    pub(crate) fn enter(&mut self, f: Func) -> Result<(), Refused> {
        let (i, state, version) = (self.sim.interface, self.sim.state, self.version);
        let allowed = |f, i, s| allowed_in(version, f, i, s);
        if allowed(f, i, state) {
            return Ok(());
        }
        let state = self.version.state(state);
        let never = !State::ALL.iter().any(|&s| allowed(f, i, s));
        let other = match i {
            Interface::ModelExchange => Interface::CoSimulation,
            Interface::CoSimulation => Interface::ModelExchange,
        };
        let message = if never && State::ALL.iter().any(|&s| allowed(f, other, s)) {
            format!("not allowed in state {state}: a {other} function, and this is a {i} instance")
        } else {
            format!("not allowed in state {state} ({i})")
        };
        Err(self.fail(f, message))
    }

    pub(crate) fn null_argument(&mut self, f: Func, name: &str) -> Refused {
        self.fail(f, format_args!("argument `{name}` is a null pointer"))
    }

    pub(crate) fn not_supported(&mut self, f: Func) -> Refused {
        self.fail(
            f,
            "not supported by this FMU (see its modelDescription.xml)",
        )
    }

    fn log_event(&self, message: &str) {
        self.logging.log(Status::Ok, message);
    }

    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let f = Func::SetDebugLogging;
        match self.logging.set(on, categories) {
            Ok(()) => Status::Ok,
            Err(e) => self.fail(f, e),
        }
    }

    pub(crate) fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        let f = Func::SetupExperiment;
        if !start.is_finite() {
            return self.fail(
                f,
                format_args!("startTime = {start} is not a finite number"),
            );
        }
        if let Some(t) = tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return self.fail(
                f,
                format_args!("tolerance = {t} must be a finite number > 0"),
            );
        }
        if let Some(t) = stop.filter(|t| !(t.is_finite() && *t >= start)) {
            return self.fail(
                f,
                format_args!("stopTime = {t} must be finite and >= startTime = {start}"),
            );
        }
        self.sim.model.setup_experiment(tolerance, start);
        self.sim.time = start;
        self.sim.stop_time = stop;
        Status::Ok
    }

    pub(crate) fn enter_initialization_mode(&mut self) -> Status {
        self.sim.state = State::InitializationMode;
        Status::Ok
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> Status {
        let f = Func::ExitInitializationMode;
        let me = self.sim.interface == Interface::ModelExchange;
        let logging = &self.logging;
        if me {
            let prepared = self
                .sim
                .model
                .prepare_model_exchange(&mut |m| logging.log(Status::Ok, m));
            if let Err(message) = prepared {
                return self.fail(f, format_args!("Model Exchange refused: {message}"));
            }
        }
        let logging = &self.logging;
        if let Err(message) = self
            .sim
            .model
            .exit_initialization(&mut |m| logging.log(Status::Ok, m))
        {
            return self.fail(f, message);
        }
        if me {
            self.sim.state = State::EventMode;
            self.remember_states();
        } else {
            self.sim.state = State::StepComplete;
        }
        let warnings = self.sim.model.initialization_warnings();
        let name = self.name(f);
        for w in &warnings {
            self.logging.log(Status::Warning, &format!("{name}: {w}"));
        }
        if warnings.is_empty() {
            Status::Ok
        } else {
            Status::Warning
        }
    }

    pub(crate) fn terminate(&mut self) -> Status {
        self.sim.state = State::Terminated;
        Status::Ok
    }

    /// Back to the freshly instantiated instance, logging settings included.
    pub(crate) fn reset(&mut self) -> Status {
        self.sim = Sim::new(self.sim.interface);
        self.states_at_event = None;
        self.watch = EventWatch::default();
        self.logging.reset(self.debug_at_instantiation);
        Status::Ok
    }
}
