//! One FMI 2.0 instance, Co-Simulation or Model Exchange: the state machines
//! and every check the standard defines, in safe Rust. `abi` only converts C arguments and calls
//! these methods. Every refusal logs a message naming the function and the
//! cause, changes nothing else and puts the instance into the Error state, as
//! fmi2Error means "this instance cannot go on" (only Reset, SetFMUstate,
//! FreeInstance and the getters remain).

use std::fmt::{self, Display};

use super::build_shared::{fnv1a64, FNV_BASIS, LOG_CATEGORIES};
use super::model::{FmuModel, Phase, StepStatus};
use super::vardef::{Causality, Initial, Kind, VarDef, Variability};

/// The interface an instance was created for (fmi2Instantiate's fmuType).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

impl Display for Interface {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Interface::ModelExchange => "Model Exchange",
            Interface::CoSimulation => "Co-Simulation",
        })
    }
}

/// The states of the FMI 2.0 state machines that this FMU can reach:
/// StepComplete and StepFailed only in Co-Simulation (no asynchronous steps,
/// so no stepInProgress/stepCanceled), EventMode and ContinuousTimeMode only
/// in Model Exchange, the others in both.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
    EventMode,
    ContinuousTimeMode,
}

impl State {
    const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::Terminated,
        State::Error,
        State::Fatal,
        State::EventMode,
        State::ContinuousTimeMode,
    ];

    /// The serialized form: the position in ALL (the Co-Simulation codes of
    /// format version 1 are unchanged), plus 0x80 for Model Exchange.
    fn code(self, interface: Interface) -> u8 {
        let code = State::ALL.iter().position(|&s| s == self).unwrap_or(0) as u8;
        match interface {
            Interface::CoSimulation => code,
            Interface::ModelExchange => code | 0x80,
        }
    }

    fn from_code(code: u8) -> Option<(State, Interface)> {
        let interface = if code & 0x80 != 0 {
            Interface::ModelExchange
        } else {
            Interface::CoSimulation
        };
        let state = State::ALL.get(usize::from(code & 0x7f)).copied()?;
        // A state of the other interface's machine is corrupt data.
        reachable(interface, state).then_some((state, interface))
    }
}

/// The states of `interface`'s state machine.
fn reachable(interface: Interface, s: State) -> bool {
    match s {
        State::StepComplete | State::StepFailed => interface == Interface::CoSimulation,
        State::EventMode | State::ContinuousTimeMode => interface == Interface::ModelExchange,
        _ => true,
    }
}

/// fmi2Status, with the standard's numeric codes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// The functions that take an instance, for messages and the state table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetEventIndicators,
    GetContinuousStates,
    GetDerivatives,
    GetNominalsOfContinuousStates,
}

impl Display for Func {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "fmi2{self:?}")
    }
}

/// The standard's tables of which function may be called in which state
/// (FMI 2.0.4, sections 3.2.3 for Model Exchange and 4.2.4 for
/// Co-Simulation), the one place these rules live. A function of one
/// interface is never allowed in an instance of the other.
pub fn allowed(f: Func, i: Interface, s: State) -> bool {
    use Func::*;
    use State::*;
    let me = i == Interface::ModelExchange;
    let cs = i == Interface::CoSimulation;
    match f {
        // Releasing memory is always possible, even after fmi2Fatal.
        FreeInstance => true,
        SetDebugLogging
        | Reset
        | GetFMUstate
        | SetFMUstate
        | FreeFMUstate
        | SerializedFMUstateSize
        | SerializeFMUstate
        | DeSerializeFMUstate => s != Fatal,
        SetupExperiment | EnterInitializationMode => s == Instantiated,
        ExitInitializationMode => s == InitializationMode,
        Terminate => matches!(
            s,
            StepComplete | StepFailed | EventMode | ContinuousTimeMode
        ),
        GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => {
            !matches!(s, Instantiated | Fatal)
        }
        SetReal => matches!(
            s,
            Instantiated | InitializationMode | StepComplete | EventMode | ContinuousTimeMode
        ),
        SetInteger | SetBoolean | SetString => {
            matches!(
                s,
                Instantiated | InitializationMode | StepComplete | EventMode
            )
        }
        // Co-Simulation only.
        SetRealInputDerivatives => {
            cs && matches!(s, Instantiated | InitializationMode | StepComplete)
        }
        GetRealOutputDerivatives => {
            cs && matches!(s, StepComplete | StepFailed | Terminated | Error)
        }
        DoStep => cs && s == StepComplete,
        // Only while an asynchronous step is pending, which never happens here.
        CancelStep => false,
        GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
            cs && matches!(s, StepComplete | StepFailed | Terminated)
        }
        // Model Exchange only.
        EnterEventMode | SetTime => me && matches!(s, EventMode | ContinuousTimeMode),
        NewDiscreteStates | EnterContinuousTimeMode => me && s == EventMode,
        CompletedIntegratorStep | SetContinuousStates => me && s == ContinuousTimeMode,
        GetEventIndicators | GetContinuousStates => {
            me && matches!(
                s,
                InitializationMode | EventMode | ContinuousTimeMode | Terminated | Error
            )
        }
        GetDerivatives => me && matches!(s, EventMode | ContinuousTimeMode | Terminated | Error),
        GetNominalsOfContinuousStates => {
            me && matches!(
                s,
                Instantiated | EventMode | ContinuousTimeMode | Terminated | Error
            )
        }
    }
}

/// May the host set `v` in state `s`? (FMI 2.0 section 3.2.3 footnotes 1-4
/// and section 4.2.4 footnotes 1-3.) In Continuous-Time Mode only continuous
/// inputs; tunable parameters between steps and in Event Mode.
fn settable(v: &VarDef, s: State) -> bool {
    match v.causality {
        Causality::Input => {
            s != State::ContinuousTimeMode || v.variability == Variability::Continuous
        }
        Causality::Parameter if v.initial == Some(Initial::Exact) => match s {
            State::Instantiated | State::InitializationMode => true,
            State::StepComplete | State::EventMode => v.variability == Variability::Tunable,
            _ => false,
        },
        _ => false,
    }
}

/// Setup before fmi2ExitInitializationMode, Stepping after.
fn phase(s: State) -> Phase {
    match s {
        State::Instantiated | State::InitializationMode => Phase::Setup,
        _ => Phase::Stepping,
    }
}

/// fmi2EventInfo of fmi2NewDiscreteStates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_of_continuous_states_changed: bool,
    pub values_of_continuous_states_changed: bool,
    pub next_event_time: Option<f64>,
}

/// The FMI scalar types that have variables here, so that getters and setters
/// exist once for both.
pub trait Scalar: Copy + Display + Default {
    const KIND: Kind;
    fn as_f64(self) -> f64;
    fn get<M: FmuModel>(model: &mut M, vr: u32) -> Result<Self, String>;
    fn set<M: FmuModel>(model: &mut M, vr: u32, value: Self, phase: Phase) -> Result<(), String>;
}

impl Scalar for f64 {
    const KIND: Kind = Kind::Real;
    fn as_f64(self) -> f64 {
        self
    }
    fn get<M: FmuModel>(model: &mut M, vr: u32) -> Result<Self, String> {
        model.get_real(vr)
    }
    fn set<M: FmuModel>(model: &mut M, vr: u32, value: Self, phase: Phase) -> Result<(), String> {
        model.set_real(vr, value, phase)
    }
}

impl Scalar for i32 {
    const KIND: Kind = Kind::Integer;
    fn as_f64(self) -> f64 {
        f64::from(self)
    }
    fn get<M: FmuModel>(model: &mut M, vr: u32) -> Result<Self, String> {
        model.get_integer(vr)
    }
    fn set<M: FmuModel>(model: &mut M, vr: u32, value: Self, phase: Phase) -> Result<(), String> {
        model.set_integer(vr, value, phase)
    }
}

/// Where log messages go: the host's logger callback (see `abi`).
pub trait LogSink {
    fn log(&self, status: Status, category: &str, message: &str);
}

/// What the host asked to see; Warning and worse are always reported.
struct Logging {
    sink: Box<dyn LogSink>,
    debug: bool,
    /// Parallel to LOG_CATEGORIES.
    enabled: Vec<bool>,
}

impl Logging {
    fn new(sink: Box<dyn LogSink>, debug: bool) -> Self {
        Logging {
            sink,
            debug,
            enabled: vec![true; LOG_CATEGORIES.len()],
        }
    }

    fn category_on(&self, name: &str) -> bool {
        LOG_CATEGORIES
            .iter()
            .zip(&self.enabled)
            .any(|((n, _), &on)| on && (*n == name || *n == "logAll"))
    }

    fn log(&self, status: Status, message: &str) {
        let category = match status {
            Status::Ok => "logEvents",
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
        };
        if status >= Status::Warning || (self.debug && self.category_on(category)) {
            self.sink.log(status, category, message);
        }
    }
}

/// The part of an instance that an FMU state captures and fmi2Reset renews
/// (the interface only to refuse a state of the other interface).
#[derive(Clone)]
pub struct Sim<M> {
    model: M,
    interface: Interface,
    state: State,
    time: f64,
    stop_time: Option<f64>,
}

impl<M: FmuModel> Sim<M> {
    fn new(interface: Interface) -> Self {
        Sim {
            model: M::new(),
            interface,
            state: State::Instantiated,
            time: 0.0,
            stop_time: None,
        }
    }
}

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

pub struct Instance<M> {
    logging: Logging,
    debug_at_instantiation: bool,
    sim: Sim<M>,
    states: States,
    /// Model Exchange: the continuous states when Event Mode was entered (or
    /// at the last fmi2NewDiscreteStates), for valuesOfContinuousStatesChanged;
    /// `None` if they could not be read.
    states_at_event: Option<Vec<f64>>,
}

/// |a - b| within a relative 1e-9: hosts compute communication points by
/// their own arithmetic (FMPy sends 0.10000000000000003).
fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

fn range(v: &VarDef) -> String {
    let bound = |x: Option<f64>, inf: &str| x.map_or(inf.to_string(), |x| x.to_string());
    format!("[{}, {}]", bound(v.min, "-inf"), bound(v.max, "inf"))
}

fn causality_name(v: &VarDef) -> &'static str {
    match v.causality {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculated parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local variable",
    }
}

/// A refusal: the status to return, after it has been logged.
pub type Refused = Status;

impl<M: FmuModel> Instance<M> {
    pub fn new(sink: Box<dyn LogSink>, debug: bool, interface: Interface) -> Self {
        Instance {
            logging: Logging::new(sink, debug),
            debug_at_instantiation: debug,
            sim: Sim::new(interface),
            states: States::of(M::VARIABLES),
            states_at_event: None,
        }
    }

    pub fn state(&self) -> State {
        self.sim.state
    }

    pub fn interface(&self) -> Interface {
        self.sim.interface
    }

    /// The number of continuous states (Model Exchange).
    pub fn n_states(&self) -> usize {
        self.states.vrs.len()
    }

    /// Logs `message` as fmi2Error from `f` and enters the Error state.
    pub fn fail(&mut self, f: Func, message: impl Display) -> Refused {
        self.logging.log(Status::Error, &format!("{f}: {message}"));
        if self.sim.state != State::Fatal {
            self.sim.state = State::Error;
        }
        Status::Error
    }

    /// A panic inside `f`: nothing about this instance can be trusted any more.
    pub fn fatal(&mut self, f: Func, message: &str) -> Status {
        self.sim.state = State::Fatal;
        self.logging
            .log(Status::Fatal, &format!("{f}: internal error: {message}"));
        Status::Fatal
    }

    /// The state-machine check that starts every function.
    pub fn enter(&mut self, f: Func) -> Result<(), Refused> {
        let (i, state) = (self.sim.interface, self.sim.state);
        if allowed(f, i, state) {
            return Ok(());
        }
        let never = !State::ALL.iter().any(|&s| allowed(f, i, s));
        let other = match i {
            Interface::ModelExchange => Interface::CoSimulation,
            Interface::CoSimulation => Interface::ModelExchange,
        };
        let message = if never && State::ALL.iter().any(|&s| allowed(f, other, s)) {
            format!(
                "not allowed in state {state:?}: a {other} function, and this is a {i} instance"
            )
        } else {
            format!("not allowed in state {state:?} ({i})")
        };
        Err(self.fail(f, message))
    }

    pub fn null_argument(&mut self, f: Func, name: &str) -> Refused {
        self.fail(f, format_args!("argument `{name}` is a null pointer"))
    }

    pub fn not_supported(&mut self, f: Func) -> Refused {
        self.fail(
            f,
            "not supported by this FMU (see its modelDescription.xml)",
        )
    }

    fn log_event(&self, message: &str) {
        self.logging.log(Status::Ok, message);
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let f = Func::SetDebugLogging;
        if let Err(s) = self.enter(f) {
            return s;
        }
        if let Some(bad) = categories
            .iter()
            .find(|c| !LOG_CATEGORIES.iter().any(|(n, _)| n == *c))
        {
            let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
            return self.fail(
                f,
                format_args!("unknown log category {bad:?}; known: {known:?}"),
            );
        }
        self.logging.debug = on;
        self.logging.enabled = LOG_CATEGORIES
            .iter()
            .map(|(n, _)| categories.is_empty() || categories.contains(n))
            .collect();
        Status::Ok
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        let f = Func::SetupExperiment;
        if let Err(s) = self.enter(f) {
            return s;
        }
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

    pub fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.enter(Func::EnterInitializationMode) {
            return s;
        }
        self.sim.state = State::InitializationMode;
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        let f = Func::ExitInitializationMode;
        if let Err(s) = self.enter(f) {
            return s;
        }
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
        for w in &warnings {
            self.logging.log(Status::Warning, &format!("{f}: {w}"));
        }
        if warnings.is_empty() {
            Status::Ok
        } else {
            Status::Warning
        }
    }

    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.enter(Func::Terminate) {
            return s;
        }
        self.sim.state = State::Terminated;
        Status::Ok
    }

    /// Back to the freshly instantiated instance, logging settings included.
    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.enter(Func::Reset) {
            return s;
        }
        self.sim = Sim::new(self.sim.interface);
        self.states_at_event = None;
        self.logging.debug = self.debug_at_instantiation;
        self.logging.enabled = vec![true; LOG_CATEGORIES.len()];
        Status::Ok
    }

    /// The table row of `vr`, if it is a variable of type `kind`.
    fn lookup(&mut self, f: Func, vr: u32, kind: Kind) -> Result<&'static VarDef, Refused> {
        match M::VARIABLES.get(vr as usize).filter(|v| v.vr == vr) {
            Some(v) if v.kind == kind => Ok(v),
            Some(v) => Err(self.fail(
                f,
                format_args!(
                    "value reference {vr} ({}) is of type {:?}, not {kind:?}",
                    v.name, v.kind
                ),
            )),
            None => Err(self.fail(
                f,
                format_args!("unknown value reference {vr} (no {kind:?} variable has it)"),
            )),
        }
    }

    pub fn get<T: Scalar>(&mut self, f: Func, vrs: &[u32], out: &mut [T]) -> Status {
        if let Err(s) = self.enter(f) {
            return s;
        }
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.lookup(f, vr, T::KIND) {
                Ok(v) => v,
                Err(s) => return s,
            };
            match T::get(&mut self.sim.model, vr) {
                Ok(x) => *slot = x,
                Err(message) => return self.fail(f, format_args!("{}: {message}", v.name)),
            }
        }
        Status::Ok
    }

    /// Getters of a type that has no variables: any value reference is unknown.
    pub fn get_none(&mut self, f: Func, vrs: &[u32], kind: &str) -> Status {
        if let Err(s) = self.enter(f) {
            return s;
        }
        match vrs.first() {
            Some(&vr) => match M::VARIABLES.get(vr as usize).filter(|v| v.vr == vr) {
                Some(v) => self.fail(
                    f,
                    format_args!(
                        "value reference {vr} is {}, of type {:?} with valid range {} \
                         (this FMU has no {kind} variables)",
                        v.name,
                        v.kind,
                        range(v)
                    ),
                ),
                None => self.fail(
                    f,
                    format_args!("unknown value reference {vr} (this FMU has no {kind} variables)"),
                ),
            },
            None => Status::Ok,
        }
    }

    /// The layer's checks of one value: type, causality/variability in this
    /// state, NaN/Inf, declared range.
    fn check<T: Scalar>(&mut self, f: Func, vr: u32, x: T) -> Result<(), Refused> {
        if let Some(v) = M::VARIABLES
            .get(vr as usize)
            .filter(|v| v.vr == vr && v.kind != T::KIND)
        {
            return Err(self.fail(
                f,
                format_args!(
                    "{} = {x} refused: {} is a {:?} variable (set it with fmi2Set{:?}), valid range {}",
                    v.name,
                    v.name,
                    v.kind,
                    v.kind,
                    range(v)
                ),
            ));
        }
        let v = self.lookup(f, vr, T::KIND)?;
        let state = self.sim.state;
        if !settable(v, state) {
            let variability = format!("{:?}", v.variability).to_lowercase();
            let hint = if self.sim.interface == Interface::ModelExchange
                && self.states.is_state[vr as usize]
            {
                "; it is a continuous state: set it with fmi2SetContinuousStates"
            } else {
                ""
            };
            return Err(self.fail(
                f,
                format_args!(
                    "{} ({}, {variability}) cannot be set in state {state:?} (value {x} refused){hint}",
                    v.name,
                    causality_name(v)
                ),
            ));
        }
        let value = x.as_f64();
        if !value.is_finite() {
            return Err(self.fail(
                f,
                format_args!(
                    "{} = {x} refused: not a finite number, valid range {}",
                    v.name,
                    range(v)
                ),
            ));
        }
        if v.min.is_some_and(|m| value < m) || v.max.is_some_and(|m| value > m) {
            return Err(self.fail(
                f,
                format_args!("{} = {x} refused: outside its range {}", v.name, range(v)),
            ));
        }
        Ok(())
    }

    /// All values are checked before any is applied; the model applies them
    /// to a copy when there are several, so a refusal changes nothing.
    pub fn set<T: Scalar>(&mut self, f: Func, vrs: &[u32], values: &[T]) -> Status {
        if let Err(s) = self.enter(f) {
            return s;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Err(s) = self.check(f, vr, x) {
                return s;
            }
        }
        let phase = phase(self.sim.state);
        let apply = |model: &mut M| {
            vrs.iter().zip(values).try_for_each(|(&vr, &x)| {
                T::set(model, vr, x, phase)
                    .map_err(|e| format!("{} = {x} refused: {e}", M::VARIABLES[vr as usize].name))
            })
        };
        let result = if vrs.len() == 1 {
            apply(&mut self.sim.model)
        } else {
            let mut model = self.sim.model.clone();
            apply(&mut model).map(|()| self.sim.model = model)
        };
        match result {
            Ok(()) => Status::Ok,
            Err(message) => self.fail(f, message),
        }
    }

    /// fmi2SetRealInputDerivatives: first derivatives of continuous Real
    /// inputs, valid from the current communication point on (the standard
    /// sets "inputs and their derivatives with respect to the beginning of a
    /// communication time step"). Same state rules as fmi2SetReal; all
    /// arguments are checked before any is applied.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Status {
        let f = Func::SetRealInputDerivatives;
        if let Err(s) = self.enter(f) {
            return s;
        }
        if !M::CAN_INTERPOLATE_INPUTS {
            return self.not_supported(f);
        }
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let v = match self.lookup(f, vr, Kind::Real) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let message =
                if v.causality != Causality::Input || v.variability != Variability::Continuous {
                    format!(
                        "{} is a {}, not a continuous input: only inputs have derivatives to set",
                        v.name,
                        causality_name(v)
                    )
                } else if order < 1 {
                    format!(
                        "{}: order = {order} refused: derivative orders start at 1",
                        v.name
                    )
                } else if order > 1 {
                    format!(
                    "{}: order = {order} refused: this FMU interpolates its inputs to first order \
                     only (u(t) = u + du/dt*(t - t_c)); set order 1",
                    v.name
                )
                } else if !x.is_finite() {
                    format!("{}: derivative = {x} refused: not a finite number", v.name)
                } else {
                    continue;
                };
            return self.fail(f, message);
        }
        let phase = phase(self.sim.state);
        let apply = |model: &mut M| {
            vrs.iter().zip(values).try_for_each(|(&vr, &x)| {
                model.set_input_derivative(vr, x, phase).map_err(|e| {
                    format!(
                        "derivative of {} = {x} refused: {e}",
                        M::VARIABLES[vr as usize].name
                    )
                })
            })
        };
        let result = if vrs.len() == 1 {
            apply(&mut self.sim.model)
        } else {
            let mut model = self.sim.model.clone();
            apply(&mut model).map(|()| self.sim.model = model)
        };
        match result {
            Ok(()) => Status::Ok,
            Err(message) => self.fail(f, message),
        }
    }

    /// fmi2GetRealOutputDerivatives: time derivatives of Real outputs at the
    /// FMU's current time (after fmi2DoStep: the end of the step).
    pub fn get_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> Status {
        let f = Func::GetRealOutputDerivatives;
        if let Err(s) = self.enter(f) {
            return s;
        }
        let max = M::MAX_OUTPUT_DERIVATIVE_ORDER;
        if max < 1 {
            return self.not_supported(f);
        }
        for ((&vr, &order), slot) in vrs.iter().zip(orders).zip(out.iter_mut()) {
            let v = match self.lookup(f, vr, Kind::Real) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if v.causality != Causality::Output {
                let what = causality_name(v);
                return self.fail(f, format_args!("{} is a {what}, not an output", v.name));
            }
            if !(1..=max).contains(&order) {
                return self.fail(
                    f,
                    format_args!(
                        "{}: order = {order} refused: this FMU gives derivative orders 1 to {max} \
                         (maxOutputDerivativeOrder)",
                        v.name
                    ),
                );
            }
            match self.sim.model.get_output_derivative(vr) {
                Ok(x) => *slot = x,
                Err(message) => return self.fail(f, format_args!("{}: {message}", v.name)),
            }
        }
        Status::Ok
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        let f = Func::DoStep;
        if let Err(s) = self.enter(f) {
            return s;
        }
        let now = self.sim.time;
        if !t.is_finite() || !same_time(t, now) {
            return self.fail(
                f,
                format_args!("currentCommunicationPoint = {t} is not the FMU's time {now}"),
            );
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                f,
                format_args!("communicationStepSize = {h} must be a finite number > 0"),
            );
        }
        if let Some(stop) = self
            .sim
            .stop_time
            .filter(|&stop| t + h > stop && !same_time(t + h, stop))
        {
            return self.fail(
                f,
                format_args!("step to t = {} goes past stopTime = {stop}", t + h),
            );
        }
        let logging = &self.logging;
        match self
            .sim
            .model
            .do_step(now, h, &mut |m| logging.log(Status::Ok, m))
        {
            Ok(StepStatus::Ok) => {
                self.sim.time = t + h;
                Status::Ok
            }
            Ok(StepStatus::Discard {
                last_successful_time,
                message,
            }) => {
                self.sim.time = last_successful_time;
                self.sim.state = State::StepFailed;
                let text = format!("{f}: step stopped at t = {last_successful_time}: {message}");
                self.logging.log(Status::Discard, &text);
                Status::Discard
            }
            Err(message) => self.fail(f, message),
        }
    }

    // -----------------------------------------------------------------------
    // Model Exchange

    /// Notes the continuous states, for valuesOfContinuousStatesChanged.
    fn remember_states(&mut self) {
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

    pub fn enter_event_mode(&mut self) -> Status {
        if let Err(s) = self.enter(Func::EnterEventMode) {
            return s;
        }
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
    pub fn new_discrete_states(&mut self, info: &mut EventInfo) -> Status {
        let f = Func::NewDiscreteStates;
        if let Err(s) = self.enter(f) {
            return s;
        }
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

    pub fn enter_continuous_time_mode(&mut self) -> Status {
        if let Err(s) = self.enter(Func::EnterContinuousTimeMode) {
            return s;
        }
        self.sim.state = State::ContinuousTimeMode;
        Status::Ok
    }

    /// No step events. When the model asks to stop (the plant left its
    /// valid range), `terminate` is set and the reason logged as a warning.
    pub fn completed_integrator_step(&mut self, terminate: &mut bool) -> Status {
        let f = Func::CompletedIntegratorStep;
        if let Err(s) = self.enter(f) {
            return s;
        }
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

    pub fn set_time(&mut self, t: f64) -> Status {
        let f = Func::SetTime;
        if let Err(s) = self.enter(f) {
            return s;
        }
        if !t.is_finite() {
            return self.fail(f, format_args!("time = {t} is not a finite number"));
        }
        self.sim.time = t;
        self.sim.model.set_time(t);
        Status::Ok
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        let f = Func::SetContinuousStates;
        if let Err(s) = self.enter(f) {
            return s;
        }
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
    pub fn get_states(&mut self, f: Func, out: &mut [f64]) -> Status {
        if let Err(s) = self.enter(f) {
            return s;
        }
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

    /// The table declares no `nominal`, so every nominal is 1.0 (the
    /// standard's default; the model is in per unit).
    pub fn get_nominals(&mut self, out: &mut [f64]) -> Status {
        let f = Func::GetNominalsOfContinuousStates;
        if let Err(s) = self.enter(f) {
            return s;
        }
        if let Err(s) = self.check_nx(f, "nx", out.len()) {
            return s;
        }
        out.fill(1.0);
        Status::Ok
    }

    /// The model's `EVENT_INDICATORS` indicators; `ni` must be that number.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Status {
        let f = Func::GetEventIndicators;
        if let Err(s) = self.enter(f) {
            return s;
        }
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

    /// fmi2GetDirectionalDerivative, Model Exchange and Co-Simulation: the
    /// unknowns must be Real derivatives, outputs or continuous states, the
    /// knowns Real continuous states or inputs, the seed finite.
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        let f = Func::GetDirectionalDerivative;
        if let Err(s) = self.enter(f) {
            return s;
        }
        if !M::DIRECTIONAL_DERIVATIVES {
            return self.not_supported(f);
        }
        for &vr in unknowns {
            let v = match self.lookup(f, vr, Kind::Real) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let ok = v.causality == Causality::Output
                || v.derivative_of.is_some()
                || self.states.is_state[vr as usize];
            if !ok {
                return self.fail(
                    f,
                    format_args!(
                        "vUnknown_ref {vr} ({}) is a {}: unknowns must be state derivatives,                          outputs or continuous states",
                        v.name,
                        causality_name(v)
                    ),
                );
            }
        }
        for (&vr, &dv) in knowns.iter().zip(seed) {
            let v = match self.lookup(f, vr, Kind::Real) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if !(v.causality == Causality::Input || self.states.is_state[vr as usize]) {
                return self.fail(
                    f,
                    format_args!(
                        "vKnown_ref {vr} ({}) is a {}: knowns must be continuous states or inputs",
                        v.name,
                        if v.derivative_of.is_some() {
                            "state derivative"
                        } else {
                            causality_name(v)
                        }
                    ),
                );
            }
            if !dv.is_finite() {
                return self.fail(
                    f,
                    format_args!("dvKnown for {} = {dv} refused: not a finite number", v.name),
                );
            }
        }
        match self
            .sim
            .model
            .directional_derivative(unknowns, knowns, seed, out)
        {
            Ok(()) => Status::Ok,
            Err(message) => self.fail(f, message),
        }
    }

    /// fmi2LastSuccessfulTime.
    pub fn last_successful_time(&mut self, f: Func) -> Result<f64, Refused> {
        self.enter(f)?;
        Ok(self.sim.time)
    }

    /// fmi2Terminated: after a Discard the model cannot go on.
    pub fn terminated(&mut self, f: Func) -> Result<bool, Refused> {
        self.enter(f)?;
        Ok(self.sim.state == State::StepFailed)
    }

    pub fn get_fmu_state(&mut self) -> Result<Sim<M>, Refused> {
        self.enter(Func::GetFMUstate)?;
        Ok(self.sim.clone())
    }

    pub fn set_fmu_state(&mut self, state: &Sim<M>) -> Status {
        let f = Func::SetFMUstate;
        if let Err(s) = self.enter(f) {
            return s;
        }
        if state.interface != self.sim.interface {
            let (theirs, ours) = (state.interface, self.sim.interface);
            return self.fail(
                f,
                format_args!("an FMU state of a {theirs} instance, and this is a {ours} instance"),
            );
        }
        self.sim = state.clone();
        self.remember_states();
        self.log_event("fmi2SetFMUstate: state restored");
        Status::Ok
    }

    pub fn serialize(&mut self, f: Func, state: &Sim<M>) -> Result<Vec<u8>, Refused> {
        self.enter(f)?;
        Ok(serialize(state))
    }

    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<Sim<M>, Refused> {
        let f = Func::DeSerializeFMUstate;
        self.enter(f)?;
        deserialize(bytes)
            .map_err(|e| self.fail(f, format_args!("refused {} bytes: {e}", bytes.len())))
    }
}

// ---------------------------------------------------------------------------
// Serialized FMU state, by value:
// magic, version, GUID, state code, time, stop time, model bytes, checksum.

const MAGIC: &[u8; 8] = b"VSHPSTAT";
/// Raised whenever the form of the bytes changes (2: the model bytes may
/// carry more of the model's state; 3: the model reads its history
/// differently, so an older one would not continue as it was saved), so an
/// older state is refused, not misread.
const VERSION: u32 = 3;

fn serialize<M: FmuModel>(sim: &Sim<M>) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(M::GUID.len() as u32).to_le_bytes());
    out.extend_from_slice(M::GUID.as_bytes());
    out.push(sim.state.code(sim.interface));
    out.extend_from_slice(&sim.time.to_le_bytes());
    out.push(u8::from(sim.stop_time.is_some()));
    out.extend_from_slice(&sim.stop_time.unwrap_or(0.0).to_le_bytes());
    let mut model = Vec::new();
    sim.model.serialize(&mut model);
    out.extend_from_slice(&(model.len() as u64).to_le_bytes());
    out.extend_from_slice(&model);
    let checksum = fnv1a64(FNV_BASIS, &out);
    out.extend_from_slice(&checksum.to_le_bytes());
    out
}

/// Reads fields front to back; running short is an error, not a panic.
struct Reader<'a>(&'a [u8]);

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.0.len() < n {
            return Err("truncated".into());
        }
        let (head, tail) = self.0.split_at(n);
        self.0 = tail;
        Ok(head)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }

    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.array::<1>()?[0])
    }

    fn u32(&mut self) -> Result<u32, String> {
        self.array().map(u32::from_le_bytes)
    }

    fn f64(&mut self) -> Result<f64, String> {
        self.array().map(f64::from_le_bytes)
    }
}

fn deserialize<M: FmuModel>(bytes: &[u8]) -> Result<Sim<M>, String> {
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err("not a serialized state of this FMU (wrong magic bytes)".into());
    }
    let (body, checksum) = bytes.split_at(bytes.len().saturating_sub(8).max(MAGIC.len()));
    let mut r = Reader(&body[MAGIC.len()..]);
    let version = r.u32()?;
    if version != VERSION {
        return Err(format!(
            "format version {version}, this FMU reads version {VERSION}"
        ));
    }
    if checksum.len() != 8 || fnv1a64(FNV_BASIS, body).to_le_bytes() != checksum {
        return Err("checksum mismatch (corrupted or truncated)".into());
    }
    let guid_len = r.u32()? as usize;
    let guid = r.take(guid_len)?;
    if guid != M::GUID.as_bytes() {
        return Err(format!(
            "state of another FMU (GUID {}), this is {}",
            String::from_utf8_lossy(guid),
            M::GUID
        ));
    }
    let (state, interface) = State::from_code(r.u8()?).ok_or("unknown state code")?;
    let time = r.f64()?;
    let stop_time = match r.u8()? {
        0 => {
            r.f64()?;
            None
        }
        1 => Some(r.f64()?),
        _ => return Err("bad stop-time flag".into()),
    };
    let model_len = u64::from_le_bytes(r.array()?);
    let model_bytes = r.take(usize::try_from(model_len).map_err(|_| "model length too large")?)?;
    if !r.0.is_empty() {
        return Err(format!("{} bytes after the model data", r.0.len()));
    }
    if !time.is_finite() {
        return Err("time is not finite".into());
    }
    let model = M::deserialize(model_bytes).map_err(|e| format!("model data: {e}"))?;
    Ok(Sim {
        model,
        interface,
        state,
        time,
        stop_time,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const CS_ONLY: &[Func] = &[
        Func::DoStep,
        Func::SetRealInputDerivatives,
        Func::GetRealOutputDerivatives,
        Func::GetStatus,
        Func::GetRealStatus,
        Func::GetIntegerStatus,
        Func::GetBooleanStatus,
        Func::GetStringStatus,
    ];
    const ME_ONLY: &[Func] = &[
        Func::EnterEventMode,
        Func::NewDiscreteStates,
        Func::EnterContinuousTimeMode,
        Func::CompletedIntegratorStep,
        Func::SetTime,
        Func::SetContinuousStates,
        Func::GetEventIndicators,
        Func::GetContinuousStates,
        Func::GetDerivatives,
        Func::GetNominalsOfContinuousStates,
    ];

    #[test]
    fn functions_of_one_interface_are_never_allowed_in_the_other() {
        for &s in &State::ALL {
            for &f in CS_ONLY {
                assert!(!allowed(f, Interface::ModelExchange, s), "{f} in ME {s:?}");
            }
            for &f in ME_ONLY {
                assert!(!allowed(f, Interface::CoSimulation, s), "{f} in CS {s:?}");
            }
        }
    }

    #[test]
    fn model_exchange_transitions() {
        use Func::*;
        use State::*;
        let me = |f, s| allowed(f, Interface::ModelExchange, s);
        assert!(me(EnterEventMode, ContinuousTimeMode) && me(EnterEventMode, EventMode));
        assert!(me(NewDiscreteStates, EventMode) && !me(NewDiscreteStates, ContinuousTimeMode));
        assert!(me(EnterContinuousTimeMode, EventMode));
        assert!(!me(EnterContinuousTimeMode, ContinuousTimeMode));
        assert!(me(CompletedIntegratorStep, ContinuousTimeMode));
        assert!(!me(CompletedIntegratorStep, EventMode));
        assert!(me(SetContinuousStates, ContinuousTimeMode) && !me(SetContinuousStates, EventMode));
        assert!(!me(GetDerivatives, InitializationMode) && me(GetDerivatives, Terminated));
        assert!(me(GetContinuousStates, InitializationMode));
        assert!(me(GetNominalsOfContinuousStates, Instantiated));
        assert!(me(Terminate, EventMode) && me(Terminate, ContinuousTimeMode));
        assert!(me(SetReal, ContinuousTimeMode) && !me(SetInteger, ContinuousTimeMode));
        assert!(me(GetDirectionalDerivative, ContinuousTimeMode));
        assert!(!me(GetDirectionalDerivative, Instantiated));
    }

    #[test]
    fn state_codes_round_trip_and_keep_the_co_simulation_codes() {
        for &s in &State::ALL {
            for i in [Interface::CoSimulation, Interface::ModelExchange] {
                let decoded = State::from_code(s.code(i));
                assert_eq!(decoded, reachable(i, s).then_some((s, i)), "{s:?} {i}");
            }
        }
        assert_eq!(State::StepComplete.code(Interface::CoSimulation), 2);
        assert_eq!(
            State::from_code(0x80 | 2),
            None,
            "StepComplete is not a ME state"
        );
        assert_eq!(State::from_code(7), None, "EventMode is not a CS state");
    }
}
