//! Getting and setting values, with the layer's checks of each value
//! reference (type, causality and variability in this state, NaN/Inf,
//! declared range), and the directional derivatives, whose knowns and
//! unknowns are checked the same way. An FMI 3.0 instance also serves the
//! variables its modelDescription declares beyond the table (`Beyond`).

use std::fmt::Display;

use super::{Instance, Refused, Version};
use crate::build_shared::{event_indicator_name, INDEPENDENT};
use crate::model::{FmuModel, Phase};
use crate::state_machine::{phase, settable, Func, Interface, State, Status};
use crate::vardef::{Causality, Kind, VarDef};

/// The FMI scalar types that have variables here, so that getters and setters
/// exist once for both.
pub trait Scalar: Copy + Display + Default {
    const KIND: Kind;
    fn as_f64(self) -> f64;
    /// A Real as this type: `None` for a type that is not Real.
    fn from_real(x: f64) -> Option<Self>;
    fn get<M: FmuModel>(model: &mut M, vr: u32) -> Result<Self, String>;
    fn set<M: FmuModel>(model: &mut M, vr: u32, value: Self, phase: Phase) -> Result<(), String>;
}

impl Scalar for f64 {
    const KIND: Kind = Kind::Real;
    fn as_f64(self) -> f64 {
        self
    }
    fn from_real(x: f64) -> Option<Self> {
        Some(x)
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
    fn from_real(_: f64) -> Option<Self> {
        None
    }
    fn get<M: FmuModel>(model: &mut M, vr: u32) -> Result<Self, String> {
        model.get_integer(vr)
    }
    fn set<M: FmuModel>(model: &mut M, vr: u32, value: Self, phase: Phase) -> Result<(), String> {
        model.set_integer(vr, value, phase)
    }
}

pub(super) fn range(v: &VarDef) -> String {
    let bound = |x: Option<f64>, inf: &str| x.map_or(inf.to_string(), |x| x.to_string());
    format!("[{}, {}]", bound(v.min, "-inf"), bound(v.max, "inf"))
}

pub(super) fn causality_name(v: &VarDef) -> &'static str {
    match v.causality {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculated parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local variable",
    }
}

/// FMI 3.0's variables beyond the table, which its modelDescription
/// declares (fmu-pack's `xml3`): the independent variable at the value
/// reference after the table's, then, for a model that offers Model
/// Exchange, its event indicators. Real, and never settable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Beyond {
    Time,
    /// Event indicator `k` (0-based).
    EventIndicator(usize),
}

impl Beyond {
    fn name(self) -> String {
        match self {
            Beyond::Time => INDEPENDENT.into(),
            Beyond::EventIndicator(k) => event_indicator_name(k),
        }
    }
}

impl<M: FmuModel> Instance<M> {
    /// The variable beyond the table that `vr` is, in an FMI 3.0 instance.
    pub(super) fn beyond(&self, vr: u32) -> Option<Beyond> {
        if self.version != Version::Fmi3 {
            return None;
        }
        let k = (vr as usize).checked_sub(M::VARIABLES.len())?;
        let indicators = if M::MODEL_EXCHANGE {
            M::EVENT_INDICATORS
        } else {
            0
        };
        match k {
            0 => Some(Beyond::Time),
            k if k <= indicators => Some(Beyond::EventIndicator(k - 1)),
            _ => None,
        }
    }

    /// The value of `b` now: the instance's time (as the Reference-FMUs
    /// give it), or the event indicator at the current time and states, as
    /// fmi3GetEventIndicators computes it; refused as a `T` that is not Real.
    fn get_beyond<T: Scalar>(&mut self, f: Func, vr: u32, b: Beyond) -> Result<T, Refused> {
        let name = b.name();
        if self.sim.state == State::Instantiated {
            return Err(self.no_start_value(f, &name));
        }
        let value = match b {
            Beyond::Time => Ok(self.sim.time),
            Beyond::EventIndicator(k) => {
                let mut z = vec![0.0; M::EVENT_INDICATORS];
                self.sim.model.get_event_indicators(&mut z).map(|()| z[k])
            }
        };
        match value.map(T::from_real) {
            Ok(Some(x)) => Ok(x),
            Ok(None) => Err(self.fail(
                f,
                format_args!(
                    "value reference {vr} ({name}) is of type Real, not {:?}",
                    T::KIND
                ),
            )),
            Err(message) => Err(self.fail(f, format_args!("{name}: {message}"))),
        }
    }

    /// FMI 3.0 lets a host get start values before initialisation, so only
    /// those of variables that have one.
    fn no_start_value(&mut self, f: Func, name: &str) -> Refused {
        let enter = self.name(Func::SetupExperiment);
        self.fail(
            f,
            format_args!(
                "{name} refused in state Instantiated: before {enter} only variables with a \
                 start value can be got, and {name} has none"
            ),
        )
    }

    /// Setting a variable beyond the table, which is never allowed.
    fn refuse_beyond(&mut self, f: Func, b: Beyond, x: impl Display) -> Refused {
        let why = match b {
            Beyond::Time => format!(
                "time is the independent variable: its value comes from {}'s startTime, {} \
                 (Co-Simulation) and {} (Model Exchange), not from a setter",
                self.name(Func::SetupExperiment),
                self.name(Func::DoStep),
                self.name(Func::SetTime)
            ),
            Beyond::EventIndicator(k) => format!(
                "{} is a local variable that the FMU computes (event indicator {} at the current \
                 time and states, as {} gives it), so it cannot be set",
                b.name(),
                k + 1,
                self.name(Func::GetEventIndicators)
            ),
        };
        self.fail(f, format_args!("{} = {x} refused: {why}", b.name()))
    }

    /// The table row of `vr`, if it is a variable of type `kind`.
    pub(super) fn lookup(
        &mut self,
        f: Func,
        vr: u32,
        kind: Kind,
    ) -> Result<&'static VarDef, Refused> {
        match M::VARIABLES.get(vr as usize).filter(|v| v.vr == vr) {
            Some(v) if v.kind == kind => Ok(v),
            Some(v) => Err(self.fail(
                f,
                format_args!(
                    "value reference {vr} ({}) is of type {:?}, not {kind:?}",
                    v.name, v.kind
                ),
            )),
            None => {
                let message = match self.beyond(vr) {
                    Some(b) => format!(
                        "value reference {vr} is {}, which this call does not take",
                        b.name()
                    ),
                    None => format!("unknown value reference {vr} (no {kind:?} variable has it)"),
                };
                Err(self.fail(f, message))
            }
        }
    }

    pub(crate) fn get<T: Scalar>(&mut self, f: Func, vrs: &[u32], out: &mut [T]) -> Status {
        for (&vr, slot) in vrs.iter().zip(out.iter_mut()) {
            if let Some(b) = self.beyond(vr) {
                match self.get_beyond(f, vr, b) {
                    Ok(x) => *slot = x,
                    Err(s) => return s,
                }
                continue;
            }
            let v = match self.lookup(f, vr, T::KIND) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if self.sim.state == State::Instantiated && v.start.is_none() {
                return self.no_start_value(f, v.name);
            }
            match T::get(&mut self.sim.model, vr) {
                Ok(x) => *slot = x,
                Err(message) => return self.fail(f, format_args!("{}: {message}", v.name)),
            }
        }
        Status::Ok
    }

    /// Getters of a type that has no variables: any value reference is unknown.
    pub(crate) fn get_none(&mut self, f: Func, vrs: &[u32], kind: &str) -> Status {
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
                None => {
                    let what = match self.beyond(vr) {
                        Some(b) => format!("value reference {vr} is {}, of type Real", b.name()),
                        None => format!("unknown value reference {vr}"),
                    };
                    self.fail(f, format_args!("{what} (this FMU has no {kind} variables)"))
                }
            },
            None => Status::Ok,
        }
    }

    /// The layer's checks of one value: type, causality/variability in this
    /// state, NaN/Inf, declared range.
    fn check<T: Scalar>(&mut self, f: Func, vr: u32, x: T) -> Result<(), Refused> {
        if let Some(b) = self.beyond(vr) {
            return Err(self.refuse_beyond(f, b, x));
        }
        if let Some(v) = M::VARIABLES
            .get(vr as usize)
            .filter(|v| v.vr == vr && v.kind != T::KIND)
        {
            return Err(self.fail(
                f,
                format_args!(
                    "{} = {x} refused: {} is a {:?} variable (set it with {}), valid range {}",
                    v.name,
                    v.name,
                    v.kind,
                    self.name(match v.kind {
                        Kind::Real => Func::SetReal,
                        Kind::Integer => Func::SetInteger,
                    }),
                    range(v)
                ),
            ));
        }
        let v = self.lookup(f, vr, T::KIND)?;
        let state = self.sim.state;
        if !settable(v, state) && self.state_index_to_set(vr).is_none() {
            let variability = format!("{:?}", v.variability).to_lowercase();
            let state = self.version.state(state);
            let hint = if self.sim.interface == Interface::ModelExchange
                && self.states.is_state[vr as usize]
            {
                format!(
                    "; it is a continuous state: set it with {}",
                    self.name(Func::SetContinuousStates)
                )
            } else {
                String::new()
            };
            return Err(self.fail(
                f,
                format_args!(
                    "{} ({}, {variability}) cannot be set in state {state} (value {x} refused){hint}",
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

    /// FMI 3.0's Continuous-Time Mode lets fmi3SetFloat64 set continuous
    /// states one by one (FMI 2.0 only through fmi2SetContinuousStates): the
    /// position of `vr` in the state vector, if it is one that may be set so.
    fn state_index_to_set(&self, vr: u32) -> Option<usize> {
        let now = self.version == Version::Fmi3 && self.sim.state == State::ContinuousTimeMode;
        now.then(|| self.states.vrs.iter().position(|&s| s == vr))
            .flatten()
    }

    /// All values are checked before any is applied; the model applies them
    /// to a copy when there are several, so a refusal changes nothing. A
    /// continuous state (`state_index_to_set`) goes in through the model's
    /// state vector, as fmi3SetContinuousStates would set it.
    pub(crate) fn set<T: Scalar>(&mut self, f: Func, vrs: &[u32], values: &[T]) -> Status {
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Err(s) = self.check(f, vr, x) {
                return s;
            }
        }
        let phase = phase(self.sim.state);
        let states: Vec<Option<usize>> =
            vrs.iter().map(|&vr| self.state_index_to_set(vr)).collect();
        let nx = self.n_states();
        self.apply_all(f, vrs.len(), |model: &mut M| {
            vrs.iter()
                .zip(values)
                .zip(&states)
                .try_for_each(|((&vr, &x), state)| {
                    match state {
                        Some(i) => {
                            let mut states = vec![0.0; nx];
                            model.get_continuous_states(&mut states).and_then(|()| {
                                states[*i] = x.as_f64();
                                model.set_continuous_states(&states)
                            })
                        }
                        None => T::set(model, vr, x, phase),
                    }
                    .map_err(|e| format!("{} = {x} refused: {e}", M::VARIABLES[vr as usize].name))
                })
        })
    }

    /// Applies `n` checked values: to a copy of the model when there are
    /// several, so that a refusal by the model changes nothing.
    pub(super) fn apply_all(
        &mut self,
        f: Func,
        n: usize,
        apply: impl Fn(&mut M) -> Result<(), String>,
    ) -> Status {
        let result = if n == 1 {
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

    /// fmi2GetDirectionalDerivative, Model Exchange and Co-Simulation: the
    /// unknowns must be Real derivatives, outputs or continuous states, the
    /// knowns Real continuous states or inputs, the seed finite.
    pub(crate) fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        let f = Func::GetDirectionalDerivative;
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
}
