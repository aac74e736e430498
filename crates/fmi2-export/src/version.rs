//! The FMI version an instance was created through, which decides how its
//! messages name functions, states and types, which of the two standards'
//! state tables applies (`state_machine::allowed_in`: the states are the
//! same, an FMI 3.0 Co-Simulation instance without Event Mode having FMI
//! 2.0's, StepMode being StepComplete) and whether FMI 3.0's variables
//! beyond the table (`time`, the event indicators) exist; the instance and
//! its checks are otherwise one, so `fmi2` and `fmi3` are thin ABIs over one
//! core.

use crate::state_machine::{Func, State};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    /// The C name of `f` in this version.
    pub(crate) fn name(self, f: Func) -> String {
        match self {
            Version::Fmi2 => format!("fmi2{}", fmi2_name(f)),
            Version::Fmi3 => format!("fmi3{}", fmi3_name(f)),
        }
    }

    /// The standard's name of state `s` in this version.
    pub(crate) fn state(self, s: State) -> String {
        match (self, s) {
            (Version::Fmi3, State::StepComplete) => "StepMode".into(),
            (Version::Fmi3, State::StepFailed) => "StepMode (after terminateSimulation)".into(),
            (Version::Fmi3, State::Error) => "Terminated (after fmi3Error)".into(),
            _ => format!("{s:?}"),
        }
    }
}

fn fmi2_name(f: Func) -> String {
    match f {
        Func::GetOther(t) => format!("Get{t}"),
        Func::SetOther(t) => format!("Set{t}"),
        Func::Unsupported(name) => name.into(),
        _ => format!("{f:?}"),
    }
}

fn fmi3_name(f: Func) -> String {
    let renamed = match f {
        Func::SetupExperiment => "EnterInitializationMode",
        Func::GetReal => "GetFloat64",
        Func::SetReal => "SetFloat64",
        Func::GetInteger => "GetInt32",
        Func::SetInteger => "SetInt32",
        Func::GetFMUstate => "GetFMUState",
        Func::SetFMUstate => "SetFMUState",
        Func::FreeFMUstate => "FreeFMUState",
        Func::SerializedFMUstateSize => "SerializedFMUStateSize",
        Func::SerializeFMUstate => "SerializeFMUState",
        Func::DeSerializeFMUstate => "DeserializeFMUState",
        Func::GetRealOutputDerivatives => "GetOutputDerivatives",
        Func::GetDerivatives => "GetContinuousStateDerivatives",
        Func::NewDiscreteStates => "UpdateDiscreteStates",
        _ => return fmi2_name(f),
    };
    renamed.into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_each_standard() {
        assert_eq!(Version::Fmi2.name(Func::GetReal), "fmi2GetReal");
        assert_eq!(Version::Fmi3.name(Func::GetReal), "fmi3GetFloat64");
        assert_eq!(
            Version::Fmi3.name(Func::DeSerializeFMUstate),
            "fmi3DeserializeFMUState"
        );
        assert_eq!(Version::Fmi3.name(Func::GetOther("UInt8")), "fmi3GetUInt8");
        assert_eq!(Version::Fmi3.name(Func::DoStep), "fmi3DoStep");
        assert_eq!(Version::Fmi3.state(State::StepComplete), "StepMode");
        assert_eq!(Version::Fmi2.state(State::StepComplete), "StepComplete");
    }
}
