//! The FMI 2.0 state machines of both interfaces: their states, the
//! functions, and the standard's tables of which function may be called in
//! which state; and where FMI 3.0's state machines differ for the functions
//! and states this FMU has (`allowed3`). The one place these rules live;
//! `instance` applies them.

use std::fmt::{self, Display};

use crate::model::Phase;
use crate::vardef::{Causality, Initial, VarDef, Variability};
use crate::version::Version;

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
    pub(super) const ALL: [State; 9] = [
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
    pub(super) fn code(self, interface: Interface) -> u8 {
        let code = State::ALL.iter().position(|&s| s == self).unwrap_or(0) as u8;
        match interface {
            Interface::CoSimulation => code,
            Interface::ModelExchange => code | 0x80,
        }
    }

    pub(super) fn from_code(code: u8) -> Option<(State, Interface)> {
        let interface = if code & 0x80 != 0 {
            Interface::ModelExchange
        } else {
            Interface::CoSimulation
        };
        let state = State::ALL.get(usize::from(code & 0x7f)).copied()?;
        // A state of the other interface's machine is corrupt data, and so
        // is Fatal: fmi2GetFMUstate is refused there, and an instance set to
        // it could no longer free its FMU states.
        (reachable(interface, state) && state != State::Fatal).then_some((state, interface))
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
    /// FMI 3.0's inquiries of Model Exchange's sizes.
    GetNumberOfContinuousStates,
    GetNumberOfEventIndicators,
    /// FMI 3.0: the getter and setter of a type without variables here
    /// (the type's name, e.g. "Float32"), allowed where Boolean ones are.
    GetOther(&'static str),
    SetOther(&'static str),
    /// FMI 3.0: a function of a feature this FMU does not offer (its name
    /// without the prefix); refused in every state but Fatal by its body.
    Unsupported(&'static str),
}

impl Display for Func {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&Version::Fmi2.name(*self))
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
        | DeSerializeFMUstate
        | Unsupported(_) => s != Fatal,
        SetupExperiment | EnterInitializationMode => s == Instantiated,
        ExitInitializationMode => s == InitializationMode,
        Terminate => matches!(
            s,
            StepComplete | StepFailed | EventMode | ContinuousTimeMode
        ),
        GetReal | GetInteger | GetBoolean | GetString | GetOther(_) | GetDirectionalDerivative => {
            !matches!(s, Instantiated | Fatal)
        }
        SetReal => matches!(
            s,
            Instantiated | InitializationMode | StepComplete | EventMode | ContinuousTimeMode
        ),
        SetInteger | SetBoolean | SetString | SetOther(_) => {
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
        GetNumberOfContinuousStates | GetNumberOfEventIndicators => me && s != Fatal,
        GetNominalsOfContinuousStates => {
            me && matches!(
                s,
                Instantiated | EventMode | ContinuousTimeMode | Terminated | Error
            )
        }
    }
}

/// FMI 3.0's state machines (FMI 3.0 sections 2.3, 3.2 and 4.2) for an FMU
/// without Event Mode in Co-Simulation, clocks or Configuration Mode: FMI
/// 2.0's table but where FMI 3.0 allows or forbids otherwise. The states map
/// one to one (StepComplete is Step Mode; StepFailed is Step Mode after
/// terminateSimulation, where only fmi3Terminate goes on; Error is FMI 3.0's
/// Terminated after fmi3Error, which allows what Terminated allows).
pub fn allowed3(f: Func, i: Interface, s: State) -> bool {
    use Func::*;
    use State::*;
    let me = i == Interface::ModelExchange;
    match f {
        // Instantiated: the start values (`instance` refuses a variable
        // without one).
        GetReal | GetInteger | GetOther(_) => s == Instantiated || allowed(f, i, s),
        // Only from Continuous-Time Mode (Co-Simulation's Step Mode needs
        // eventModeUsed, which this FMU refuses), so not again in Event Mode.
        EnterEventMode => me && s == ContinuousTimeMode,
        // Continuous-Time Mode only: Event Mode keeps the time of the event.
        SetTime => me && s == ContinuousTimeMode,
        // Initialization Mode too, as the continuous states.
        GetDerivatives => me && (s == InitializationMode || allowed(f, i, s)),
        // From Initialization Mode on, not before (the states are not known).
        GetNominalsOfContinuousStates => {
            me && matches!(
                s,
                InitializationMode | EventMode | ContinuousTimeMode | Terminated | Error
            )
        }
        _ => allowed(f, i, s),
    }
}

/// The table of `version`.
pub(crate) fn allowed_in(version: Version, f: Func, i: Interface, s: State) -> bool {
    match version {
        Version::Fmi2 => allowed(f, i, s),
        Version::Fmi3 => allowed3(f, i, s),
    }
}

/// May the host set `v` in state `s`? (FMI 2.0 section 3.2.3 footnotes 1-4
/// and section 4.2.4 footnotes 1-3.) In Continuous-Time Mode only continuous
/// inputs; tunable parameters between steps and in Event Mode.
pub(super) fn settable(v: &VarDef, s: State) -> bool {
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
pub(super) fn phase(s: State) -> Phase {
    match s {
        State::Instantiated | State::InitializationMode => Phase::Setup,
        _ => Phase::Stepping,
    }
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
        Func::GetNumberOfContinuousStates,
        Func::GetNumberOfEventIndicators,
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

    /// Each call where FMI 3.0 differs from FMI 2.0, both ways, and that
    /// everything else is FMI 2.0's table.
    #[test]
    fn fmi3_differs_from_fmi2_only_where_its_standard_does() {
        use Func::*;
        use Interface::*;
        use State::*;
        let mut differences = vec![
            (EnterEventMode, ModelExchange, EventMode, false),
            (SetTime, ModelExchange, EventMode, false),
            (GetDerivatives, ModelExchange, InitializationMode, true),
            (
                GetNominalsOfContinuousStates,
                ModelExchange,
                InitializationMode,
                true,
            ),
            (
                GetNominalsOfContinuousStates,
                ModelExchange,
                Instantiated,
                false,
            ),
        ];
        for f in [GetReal, GetInteger, GetOther("Boolean")] {
            for i in [CoSimulation, ModelExchange] {
                differences.push((f, i, Instantiated, true));
            }
        }
        for &(f, i, s, fmi3) in &differences {
            assert_eq!(allowed3(f, i, s), fmi3, "{f} {i} {s:?} in FMI 3.0");
            assert_eq!(allowed(f, i, s), !fmi3, "{f} {i} {s:?} in FMI 2.0");
        }
        // The common functions, and each interface's own.
        let common = [
            Reset,
            SetupExperiment,
            SetDebugLogging,
            ExitInitializationMode,
            FreeInstance,
            Terminate,
            SetReal,
            GetInteger,
            GetReal,
            SetInteger,
            GetDirectionalDerivative,
            SetFMUstate,
            GetOther("Boolean"),
            Unsupported("EnterStepMode"),
        ];
        let all: Vec<Func> = common
            .iter()
            .chain(CS_ONLY)
            .chain(ME_ONLY)
            .copied()
            .collect();
        let mut n = 0;
        for &f in &all {
            for i in [CoSimulation, ModelExchange] {
                for s in State::ALL {
                    let listed = differences.iter().any(|d| (d.0, d.1, d.2) == (f, i, s));
                    if !listed {
                        assert_eq!(allowed3(f, i, s), allowed(f, i, s), "{f} {i} {s:?}");
                        n += 1;
                    }
                }
            }
        }
        assert_eq!(n, all.len() * 2 * State::ALL.len() - differences.len());
    }

    #[test]
    fn state_codes_round_trip_and_keep_the_co_simulation_codes() {
        for &s in &State::ALL {
            for i in [Interface::CoSimulation, Interface::ModelExchange] {
                let decoded = State::from_code(s.code(i));
                let valid = reachable(i, s) && s != State::Fatal;
                assert_eq!(decoded, valid.then_some((s, i)), "{s:?} {i}");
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
