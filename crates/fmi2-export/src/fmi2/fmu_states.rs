//! fmi2GetFMUstate and its relatives: an FMU state handed to the host is a
//! boxed `Sim`; serializing it is `Sim::serialize` (see `crate::fmu_state`).

use std::ptr;

use super::entry::{slice, slice_mut, with};
use super::types::*;
use crate::fmu_state::Sim;
use crate::model::FmuModel;
use crate::state_machine::{Func, Status};

/// The `Sim` behind an FMU state pointer handed out by this FMU.
///
/// # Safety
/// `s` is a non-null FMU state of this FMU, not freed, not otherwise borrowed.
unsafe fn sim<'a, M: FmuModel>(s: fmi2FMUstate) -> &'a mut Sim<M> {
    // SAFETY: by this function's contract.
    unsafe { &mut *s.cast::<Sim<M>>() }
}

/// Stores `new` into `*state`: into the existing allocation if the host
/// passes one back (the standard allows reuse), else a new one.
///
/// # Safety
/// `state` is non-null and `*state` null or an FMU state of this FMU.
unsafe fn store<M: FmuModel>(state: *mut fmi2FMUstate, new: Sim<M>) {
    // SAFETY: by this function's contract.
    unsafe {
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(new)).cast();
        } else {
            *sim::<M>(*state) = new;
        }
    }
}

pub unsafe extern "C" fn fmi2GetFMUstate<M: FmuModel>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Func::GetFMUstate;
    // SAFETY: the crate's contract: `c` an instance, `*FMUstate` null or ours.
    unsafe {
        with::<M>(c, f, |i| {
            if FMUstate.is_null() {
                return i.null_argument(f, "FMUstate");
            }
            store::<M>(FMUstate, i.get_fmu_state());
            Status::Ok
        })
    }
}

pub unsafe extern "C" fn fmi2SetFMUstate<M: FmuModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
) -> fmi2Status {
    let f = Func::SetFMUstate;
    // SAFETY: the crate's contract: `c` an instance, `FMUstate` null or ours.
    unsafe {
        with::<M>(c, f, |i| {
            if FMUstate.is_null() {
                return i.null_argument(f, "FMUstate");
            }
            i.set_fmu_state(sim::<M>(FMUstate))
        })
    }
}

pub unsafe extern "C" fn fmi2FreeFMUstate<M: FmuModel>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Func::FreeFMUstate;
    // SAFETY: the crate's contract: `c` an instance, `*FMUstate` null or ours.
    unsafe {
        with::<M>(c, f, |i| {
            if FMUstate.is_null() {
                return i.null_argument(f, "FMUstate");
            }
            if !(*FMUstate).is_null() {
                drop(Box::from_raw((*FMUstate).cast::<Sim<M>>()));
                *FMUstate = ptr::null_mut();
            }
            Status::Ok
        })
    }
}

pub unsafe extern "C" fn fmi2SerializedFMUstateSize<M: FmuModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let f = Func::SerializedFMUstateSize;
    // SAFETY: the crate's contract: `c` an instance, `FMUstate` ours.
    unsafe {
        with::<M>(c, f, |i| {
            if FMUstate.is_null() {
                return i.null_argument(f, "FMUstate");
            }
            if size.is_null() {
                return i.null_argument(f, "size");
            }
            *size = sim::<M>(FMUstate).serialize().len();
            Status::Ok
        })
    }
}

pub unsafe extern "C" fn fmi2SerializeFMUstate<M: FmuModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let f = Func::SerializeFMUstate;
    // SAFETY: the crate's contract: `c` an instance, `FMUstate` ours,
    // `serializedState` `size` bytes.
    unsafe {
        with::<M>(c, f, |i| {
            if FMUstate.is_null() {
                return i.null_argument(f, "FMUstate");
            }
            let Some(out) = slice_mut(serializedState, size) else {
                return i.null_argument(f, "serializedState");
            };
            let bytes = sim::<M>(FMUstate).serialize();
            if bytes.len() > out.len() {
                return i.fail(
                    f,
                    format_args!(
                        "size = {size} is less than the {} bytes needed",
                        bytes.len()
                    ),
                );
            }
            for (o, b) in out.iter_mut().zip(bytes) {
                *o = b as fmi2Byte;
            }
            Status::Ok
        })
    }
}

pub unsafe extern "C" fn fmi2DeSerializeFMUstate<M: FmuModel>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Func::DeSerializeFMUstate;
    // SAFETY: the crate's contract: `c` an instance, `serializedState` `size`
    // bytes, `*FMUstate` null or ours.
    unsafe {
        with::<M>(c, f, |i| {
            if FMUstate.is_null() {
                return i.null_argument(f, "FMUstate");
            }
            let Some(bytes) = slice(serializedState.cast::<u8>(), size) else {
                return i.null_argument(f, "serializedState");
            };
            match i.deserialize(bytes) {
                Ok(s) => {
                    store::<M>(FMUstate, s);
                    Status::Ok
                }
                Err(s) => s,
            }
        })
    }
}
