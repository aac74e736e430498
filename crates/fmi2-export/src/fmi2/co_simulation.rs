//! The Co-Simulation functions: input and output derivatives, the step, and
//! the status inquiries.

use super::entry::{slice, slice_mut, with};
use super::types::*;
use crate::instance::Instance;
use crate::model::FmuModel;
use crate::state_machine::{Func, Status};

pub unsafe extern "C" fn fmi2SetRealInputDerivatives<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let f = Func::SetRealInputDerivatives;
    // SAFETY: the crate's contract: `c` an instance, the arrays `nvr` long.
    unsafe {
        with::<M>(c, f, |i| {
            match (slice(vr, nvr), slice(order, nvr), slice(value, nvr)) {
                (Some(vr), Some(order), Some(value)) => i.set_input_derivatives(vr, order, value),
                (None, _, _) => i.null_argument(f, "vr"),
                (_, None, _) => i.null_argument(f, "order"),
                (_, _, None) => i.null_argument(f, "value"),
            }
        })
    }
}

pub unsafe extern "C" fn fmi2GetRealOutputDerivatives<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let f = Func::GetRealOutputDerivatives;
    // SAFETY: the crate's contract: `c` an instance, the arrays `nvr` long.
    unsafe {
        with::<M>(c, f, |i| {
            match (slice(vr, nvr), slice(order, nvr), slice_mut(value, nvr)) {
                (Some(vr), Some(order), Some(value)) => i.get_output_derivatives(vr, order, value),
                (None, _, _) => i.null_argument(f, "vr"),
                (_, None, _) => i.null_argument(f, "order"),
                (_, _, None) => i.null_argument(f, "value"),
            }
        })
    }
}

pub unsafe extern "C" fn fmi2DoStep<M: FmuModel>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: the crate's contract: `c` an instance.
    unsafe {
        with::<M>(c, Func::DoStep, |i| {
            i.do_step(currentCommunicationPoint, communicationStepSize)
        })
    }
}

/// Never allowed (no asynchronous steps): `with`'s state check refuses it.
pub unsafe extern "C" fn fmi2CancelStep<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: the crate's contract: `c` an instance.
    unsafe { with::<M>(c, Func::CancelStep, |_| Status::Ok) }
}

/// Status inquiries: `value` must not be null; `answer` gives the value or
/// refuses the kind.
///
/// # Safety
/// The crate's contract: `c` an instance, `value` null or writable.
unsafe fn status<M: FmuModel, T>(
    c: fmi2Component,
    f: Func,
    value: *mut T,
    answer: impl FnOnce(&mut Instance<M>) -> Result<T, Status>,
) -> fmi2Status {
    // SAFETY: by this function's contract.
    unsafe {
        with::<M>(c, f, |i| {
            if value.is_null() {
                return i.null_argument(f, "value");
            }
            match answer(i) {
                Ok(v) => {
                    *value = v;
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}

fn unknown_kind<M: FmuModel, T>(
    i: &mut Instance<M>,
    f: Func,
    kind: fmi2StatusKind,
) -> Result<T, Status> {
    Err(i.fail(
        f,
        format_args!(
            "status kind {kind} is not available from this function (no asynchronous steps)"
        ),
    ))
}

pub unsafe extern "C" fn fmi2GetStatus<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    let f = Func::GetStatus;
    // SAFETY: the crate's contract, passed on.
    unsafe { status::<M, _>(c, f, value, |i| unknown_kind(i, f, s)) }
}

pub unsafe extern "C" fn fmi2GetRealStatus<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    let f = Func::GetRealStatus;
    let answer = |i: &mut Instance<M>| match s {
        fmi2LastSuccessfulTime => Ok(i.last_successful_time()),
        _ => unknown_kind(i, f, s),
    };
    // SAFETY: the crate's contract, passed on.
    unsafe { status::<M, _>(c, f, value, answer) }
}

pub unsafe extern "C" fn fmi2GetIntegerStatus<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let f = Func::GetIntegerStatus;
    // SAFETY: the crate's contract, passed on.
    unsafe { status::<M, _>(c, f, value, |i| unknown_kind(i, f, s)) }
}

pub unsafe extern "C" fn fmi2GetBooleanStatus<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let f = Func::GetBooleanStatus;
    let answer = |i: &mut Instance<M>| match s {
        fmi2Terminated => Ok(fmi2Boolean::from(i.terminated())),
        _ => unknown_kind(i, f, s),
    };
    // SAFETY: the crate's contract, passed on.
    unsafe { status::<M, _>(c, f, value, answer) }
}

pub unsafe extern "C" fn fmi2GetStringStatus<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    let f = Func::GetStringStatus;
    // SAFETY: the crate's contract, passed on.
    unsafe { status::<M, _>(c, f, value, |i| unknown_kind(i, f, s)) }
}
