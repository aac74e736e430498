//! The Model Exchange functions: modes, time, continuous states and their
//! derivatives, nominals and event indicators.

use super::entry::{slice, slice_mut, with};
use super::types::*;
use crate::instance::{EventInfo, Instance};
use crate::model::FmuModel;
use crate::state_machine::{Func, Status};

pub unsafe extern "C" fn fmi2EnterEventMode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the crate's contract: `c` an instance.
    unsafe { with::<M>(c, Func::EnterEventMode, Instance::<M>::enter_event_mode) }
}

pub unsafe extern "C" fn fmi2NewDiscreteStates<M: FmuModel>(
    c: fmi2Component,
    fmi2eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    let f = Func::NewDiscreteStates;
    // SAFETY: the crate's contract: `c` an instance, `fmi2eventInfo` null or writable.
    unsafe {
        with::<M>(c, f, |i| {
            let Some(out) = fmi2eventInfo.as_mut() else {
                return i.null_argument(f, "fmi2eventInfo");
            };
            let mut info = EventInfo::default();
            let status = i.new_discrete_states(&mut info);
            if status <= Status::Warning {
                *out = fmi2EventInfo {
                    newDiscreteStatesNeeded: info.new_discrete_states_needed.into(),
                    terminateSimulation: info.terminate_simulation.into(),
                    nominalsOfContinuousStatesChanged: info
                        .nominals_of_continuous_states_changed
                        .into(),
                    valuesOfContinuousStatesChanged: info
                        .values_of_continuous_states_changed
                        .into(),
                    nextEventTimeDefined: info.next_event_time.is_some().into(),
                    nextEventTime: info.next_event_time.unwrap_or(0.0),
                };
            }
            status
        })
    }
}

pub unsafe extern "C" fn fmi2EnterContinuousTimeMode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the crate's contract: `c` an instance.
    unsafe {
        with::<M>(
            c,
            Func::EnterContinuousTimeMode,
            Instance::<M>::enter_continuous_time_mode,
        )
    }
}

pub unsafe extern "C" fn fmi2CompletedIntegratorStep<M: FmuModel>(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    let f = Func::CompletedIntegratorStep;
    // SAFETY: the crate's contract: `c` an instance, the flags null or writable.
    unsafe {
        with::<M>(c, f, |i| {
            if enterEventMode.is_null() {
                return i.null_argument(f, "enterEventMode");
            }
            if terminateSimulation.is_null() {
                return i.null_argument(f, "terminateSimulation");
            }
            let mut terminate = false;
            let status = i.completed_integrator_step(&mut terminate);
            if status <= Status::Warning {
                *enterEventMode = 0;
                *terminateSimulation = terminate.into();
            }
            status
        })
    }
}

pub unsafe extern "C" fn fmi2SetTime<M: FmuModel>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    // SAFETY: the crate's contract: `c` an instance.
    unsafe { with::<M>(c, Func::SetTime, |i| i.set_time(time)) }
}

pub unsafe extern "C" fn fmi2SetContinuousStates<M: FmuModel>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    let f = Func::SetContinuousStates;
    // SAFETY: the crate's contract: `c` an instance, `x` `nx` long.
    unsafe {
        with::<M>(c, f, |i| match slice(x, nx) {
            Some(x) => i.set_continuous_states(x),
            None => i.null_argument(f, "x"),
        })
    }
}

/// fmi2GetContinuousStates, fmi2GetDerivatives, fmi2GetNominalsOfContinuousStates.
///
/// # Safety
/// The crate's contract: `c` an instance, `out` `nx` long.
unsafe fn states<M: FmuModel>(
    c: fmi2Component,
    f: Func,
    name: &str,
    out: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        with::<M>(c, f, |i| match slice_mut(out, nx) {
            Some(out) if f == Func::GetNominalsOfContinuousStates => i.get_nominals(out),
            Some(out) => i.get_states(f, out),
            None => i.null_argument(f, name),
        })
    }
}

pub unsafe extern "C" fn fmi2GetContinuousStates<M: FmuModel>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: the crate's contract, passed on.
    unsafe { states::<M>(c, Func::GetContinuousStates, "x", x, nx) }
}

pub unsafe extern "C" fn fmi2GetDerivatives<M: FmuModel>(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: the crate's contract, passed on.
    unsafe { states::<M>(c, Func::GetDerivatives, "derivatives", derivatives, nx) }
}

pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates<M: FmuModel>(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    let f = Func::GetNominalsOfContinuousStates;
    // SAFETY: the crate's contract, passed on.
    unsafe { states::<M>(c, f, "x_nominal", x_nominal, nx) }
}

pub unsafe extern "C" fn fmi2GetEventIndicators<M: FmuModel>(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    let f = Func::GetEventIndicators;
    // SAFETY: the crate's contract: `c` an instance, `eventIndicators` `ni` long.
    unsafe {
        with::<M>(c, f, |i| match slice_mut(eventIndicators, ni) {
            Some(z) => i.get_event_indicators(z),
            None => i.null_argument(f, "eventIndicators"),
        })
    }
}
