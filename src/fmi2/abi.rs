//! The FMI 2.0 C ABI (common, Co-Simulation and Model Exchange functions):
//! the only `unsafe` code of the crate. Each function checks its pointers, turns them into
//! slices and strings, and calls `Instance` inside `catch_unwind`, so that no
//! panic crosses the C boundary (a panic gives fmi2Fatal).
//!
//! Safety contract of every function (hence no per-function `# Safety`):
//! the host follows the FMI 2.0 standard, i.e. passes an `fmi2Component`
//! returned by `fmi2Instantiate` and not yet freed, FMU states from this FMU,
//! and arrays of at least the given lengths; it does not call one instance
//! from two threads at once. Null pointers are detected and refused.
#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]
#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use super::instance::{EventInfo, Func, Instance, Interface, LogSink, Sim, Status};
use super::model::FmuModel;

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;
/// C enums: `int`-sized; the values are the standard's.
pub type fmi2Status = c_uint;
pub type fmi2Type = c_uint;
pub type fmi2StatusKind = c_uint;

pub const fmi2ModelExchange: fmi2Type = 0;
pub const fmi2CoSimulation: fmi2Type = 1;
const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
const fmi2Terminated: fmi2StatusKind = 3;

pub type fmi2CallbackLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
pub type fmi2StepFinished = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status);

#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<fmi2CallbackLogger>,
    pub allocateMemory: Option<fmi2CallbackAllocateMemory>,
    pub freeMemory: Option<fmi2CallbackFreeMemory>,
    pub stepFinished: Option<fmi2StepFinished>,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// fmi2NewDiscreteStates' out-argument, as in fmi2FunctionTypes.h.
#[repr(C)]
pub struct fmi2EventInfo {
    pub newDiscreteStatesNeeded: fmi2Boolean,
    pub terminateSimulation: fmi2Boolean,
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    pub nextEventTimeDefined: fmi2Boolean,
    pub nextEventTime: fmi2Real,
}

/// The host's logger, always called with format "%s" so that a `%` in a
/// message is harmless.
struct CLogger {
    logger: fmi2CallbackLogger,
    env: fmi2ComponentEnvironment,
    name: CString,
}

/// Interior NULs would end the C string early: replace them.
fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{fffd}")).unwrap_or_default()
}

impl LogSink for CLogger {
    fn log(&self, status: Status, category: &str, message: &str) {
        let (category, message) = (c_string(category), c_string(message));
        // SAFETY: the logger and environment are the host's, given to fmi2Instantiate.
        unsafe {
            (self.logger)(
                self.env,
                self.name.as_ptr(),
                status as fmi2Status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            )
        }
    }
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic".into())
}

/// Runs `body` on the instance `c`, turning a panic into fmi2Fatal.
unsafe fn with<M: FmuModel>(
    c: fmi2Component,
    f: Func,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    if c.is_null() {
        return Status::Error as fmi2Status;
    }
    let inst = c.cast::<Instance<M>>();
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(status) => status as fmi2Status,
        Err(payload) => {
            let text = panic_text(&*payload);
            // Logging may itself panic; the status is Fatal regardless.
            let _ = catch_unwind(AssertUnwindSafe(|| (*inst).fatal(f, &text)));
            Status::Fatal as fmi2Status
        }
    }
}

/// `n` elements at `p`; `None` for a null pointer with `n` > 0.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    match n {
        0 => Some(&[]),
        _ if p.is_null() => None,
        _ => Some(std::slice::from_raw_parts(p, n)),
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    match n {
        0 => Some(&mut []),
        _ if p.is_null() => None,
        _ => Some(std::slice::from_raw_parts_mut(p, n)),
    }
}

unsafe fn string(p: fmi2String) -> Option<String> {
    (!p.is_null()).then(|| CStr::from_ptr(p).to_string_lossy().into_owned())
}

fn boolean(b: fmi2Boolean) -> bool {
    b != 0
}

// ---------------------------------------------------------------------------
// Inquire platform and version, logging

pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

pub unsafe extern "C" fn fmi2SetDebugLogging<M: FmuModel>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let f = Func::SetDebugLogging;
    with::<M>(c, f, |i| {
        let Some(cats) = slice(categories, nCategories) else {
            return i.null_argument(f, "categories");
        };
        let mut names = Vec::with_capacity(cats.len());
        for &p in cats {
            match string(p) {
                Some(s) => names.push(s),
                None => return i.null_argument(f, "categories[i]"),
            }
        }
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        i.set_debug_logging(boolean(loggingOn), &names)
    })
}

// ---------------------------------------------------------------------------
// Creation and destruction

pub unsafe extern "C" fn fmi2Instantiate<M: FmuModel>(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let make = || -> Option<fmi2Component> {
        // Without a logger there is no way to report anything: refuse.
        let functions = functions.as_ref()?;
        let logger = functions.logger?;
        let name = string(instanceName).unwrap_or_default();
        let sink = CLogger {
            logger,
            env: functions.componentEnvironment,
            name: c_string(&name),
        };
        let refuse = |message: String| {
            sink.log(
                Status::Error,
                "logStatusError",
                &format!("fmi2Instantiate: {message}"),
            );
            None
        };
        if name.is_empty() {
            return refuse("instanceName is null or empty".into());
        }
        let interface = match fmuType {
            fmi2CoSimulation => Interface::CoSimulation,
            fmi2ModelExchange if M::MODEL_EXCHANGE => Interface::ModelExchange,
            _ if M::MODEL_EXCHANGE => {
                return refuse(format!(
                    "fmuType = {fmuType} refused: this FMU supports fmi2ModelExchange (0) and \
                     fmi2CoSimulation (1)"
                ))
            }
            _ => {
                return refuse(format!(
                    "fmuType = {fmuType} refused: this FMU supports only fmi2CoSimulation (1)"
                ))
            }
        };
        match string(fmuGUID) {
            Some(guid) if guid == M::GUID => {}
            guid => {
                let guid = guid.unwrap_or_else(|| "null".into());
                return refuse(format!(
                    "fmuGUID {guid} does not match this FMU's {}",
                    M::GUID
                ));
            }
        }
        let inst: Box<Instance<M>> =
            Box::new(Instance::new(Box::new(sink), boolean(loggingOn), interface));
        Some(Box::into_raw(inst).cast())
    };
    catch_unwind(AssertUnwindSafe(make))
        .ok()
        .flatten()
        .unwrap_or(ptr::null_mut())
}

pub unsafe extern "C" fn fmi2FreeInstance<M: FmuModel>(c: fmi2Component) {
    if !c.is_null() {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            drop(Box::from_raw(c.cast::<Instance<M>>()))
        }));
    }
}

// ---------------------------------------------------------------------------
// Initialisation, termination, reset

pub unsafe extern "C" fn fmi2SetupExperiment<M: FmuModel>(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    with::<M>(c, Func::SetupExperiment, |i| {
        let tolerance = boolean(toleranceDefined).then_some(tolerance);
        let stop = boolean(stopTimeDefined).then_some(stopTime);
        i.setup_experiment(tolerance, startTime, stop)
    })
}

pub unsafe extern "C" fn fmi2EnterInitializationMode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with::<M>(
        c,
        Func::EnterInitializationMode,
        Instance::<M>::enter_initialization_mode,
    )
}

pub unsafe extern "C" fn fmi2ExitInitializationMode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with::<M>(
        c,
        Func::ExitInitializationMode,
        Instance::<M>::exit_initialization_mode,
    )
}

pub unsafe extern "C" fn fmi2Terminate<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with::<M>(c, Func::Terminate, Instance::<M>::terminate)
}

pub unsafe extern "C" fn fmi2Reset<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with::<M>(c, Func::Reset, Instance::<M>::reset)
}

// ---------------------------------------------------------------------------
// Getting and setting variable values

unsafe fn get<M: FmuModel, T: super::instance::Scalar>(
    c: fmi2Component,
    f: Func,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
) -> fmi2Status {
    with::<M>(c, f, |i| match (slice(vr, nvr), slice_mut(value, nvr)) {
        (Some(vr), Some(value)) => i.get(f, vr, value),
        (None, _) => i.null_argument(f, "vr"),
        (_, None) => i.null_argument(f, "value"),
    })
}

unsafe fn set<M: FmuModel, T: super::instance::Scalar>(
    c: fmi2Component,
    f: Func,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
) -> fmi2Status {
    with::<M>(c, f, |i| match (slice(vr, nvr), slice(value, nvr)) {
        (Some(vr), Some(value)) => i.set(f, vr, value),
        (None, _) => i.null_argument(f, "vr"),
        (_, None) => i.null_argument(f, "value"),
    })
}

/// Boolean and String: no such variables, so every value reference is unknown.
unsafe fn none<M: FmuModel, T>(
    c: fmi2Component,
    f: Func,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    kind: &str,
) -> fmi2Status {
    with::<M>(c, f, |i| match (slice(vr, nvr), slice(value, nvr)) {
        (Some(vr), Some(_)) => i.get_none(f, vr, kind),
        (None, _) => i.null_argument(f, "vr"),
        (_, None) => i.null_argument(f, "value"),
    })
}

pub unsafe extern "C" fn fmi2GetReal<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    get::<M, _>(c, Func::GetReal, vr, nvr, value)
}

pub unsafe extern "C" fn fmi2GetInteger<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get::<M, _>(c, Func::GetInteger, vr, nvr, value)
}

pub unsafe extern "C" fn fmi2GetBoolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    none::<M, _>(c, Func::GetBoolean, vr, nvr, value.cast_const(), "Boolean")
}

pub unsafe extern "C" fn fmi2GetString<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    none::<M, _>(c, Func::GetString, vr, nvr, value.cast_const(), "String")
}

pub unsafe extern "C" fn fmi2SetReal<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    set::<M, _>(c, Func::SetReal, vr, nvr, value)
}

pub unsafe extern "C" fn fmi2SetInteger<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    set::<M, _>(c, Func::SetInteger, vr, nvr, value)
}

pub unsafe extern "C" fn fmi2SetBoolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    none::<M, _>(c, Func::SetBoolean, vr, nvr, value, "Boolean")
}

pub unsafe extern "C" fn fmi2SetString<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    none::<M, _>(c, Func::SetString, vr, nvr, value, "String")
}

// ---------------------------------------------------------------------------
// FMU states

/// The `Sim` behind an FMU state pointer handed out by this FMU.
unsafe fn sim<'a, M: FmuModel>(s: fmi2FMUstate) -> &'a mut Sim<M> {
    &mut *s.cast::<Sim<M>>()
}

/// Stores `new` into `*state`: into the existing allocation if the host
/// passes one back (the standard allows reuse), else a new one.
unsafe fn store<M: FmuModel>(state: *mut fmi2FMUstate, new: Sim<M>) {
    if (*state).is_null() {
        *state = Box::into_raw(Box::new(new)).cast();
    } else {
        *sim::<M>(*state) = new;
    }
}

pub unsafe extern "C" fn fmi2GetFMUstate<M: FmuModel>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Func::GetFMUstate;
    with::<M>(c, f, |i| {
        if FMUstate.is_null() {
            return i.null_argument(f, "FMUstate");
        }
        match i.get_fmu_state() {
            Ok(s) => {
                store::<M>(FMUstate, s);
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

pub unsafe extern "C" fn fmi2SetFMUstate<M: FmuModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
) -> fmi2Status {
    let f = Func::SetFMUstate;
    with::<M>(c, f, |i| {
        if FMUstate.is_null() {
            return i.null_argument(f, "FMUstate");
        }
        i.set_fmu_state(sim::<M>(FMUstate))
    })
}

pub unsafe extern "C" fn fmi2FreeFMUstate<M: FmuModel>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Func::FreeFMUstate;
    with::<M>(c, f, |i| {
        if FMUstate.is_null() {
            return i.null_argument(f, "FMUstate");
        }
        if let Err(s) = i.enter(f) {
            return s;
        }
        if !(*FMUstate).is_null() {
            drop(Box::from_raw((*FMUstate).cast::<Sim<M>>()));
            *FMUstate = ptr::null_mut();
        }
        Status::Ok
    })
}

pub unsafe extern "C" fn fmi2SerializedFMUstateSize<M: FmuModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let f = Func::SerializedFMUstateSize;
    with::<M>(c, f, |i| {
        if FMUstate.is_null() {
            return i.null_argument(f, "FMUstate");
        }
        if size.is_null() {
            return i.null_argument(f, "size");
        }
        match i.serialize(f, sim::<M>(FMUstate)) {
            Ok(bytes) => {
                *size = bytes.len();
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

pub unsafe extern "C" fn fmi2SerializeFMUstate<M: FmuModel>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let f = Func::SerializeFMUstate;
    with::<M>(c, f, |i| {
        if FMUstate.is_null() {
            return i.null_argument(f, "FMUstate");
        }
        let Some(out) = slice_mut(serializedState, size) else {
            return i.null_argument(f, "serializedState");
        };
        match i.serialize(f, sim::<M>(FMUstate)) {
            Ok(bytes) if bytes.len() <= out.len() => {
                for (o, b) in out.iter_mut().zip(bytes) {
                    *o = b as fmi2Byte;
                }
                Status::Ok
            }
            Ok(bytes) => i.fail(
                f,
                format_args!(
                    "size = {size} is less than the {} bytes needed",
                    bytes.len()
                ),
            ),
            Err(s) => s,
        }
    })
}

pub unsafe extern "C" fn fmi2DeSerializeFMUstate<M: FmuModel>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Func::DeSerializeFMUstate;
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

// ---------------------------------------------------------------------------
// Directional derivatives and input/output derivatives

pub unsafe extern "C" fn fmi2GetDirectionalDerivative<M: FmuModel>(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    let f = Func::GetDirectionalDerivative;
    with::<M>(c, f, |i| {
        match (
            slice(vUnknown_ref, nUnknown),
            slice(vKnown_ref, nKnown),
            slice(dvKnown, nKnown),
            slice_mut(dvUnknown, nUnknown),
        ) {
            (Some(u), Some(k), Some(dk), Some(du)) => i.get_directional_derivative(u, k, dk, du),
            (None, _, _, _) => i.null_argument(f, "vUnknown_ref"),
            (_, None, _, _) => i.null_argument(f, "vKnown_ref"),
            (_, _, None, _) => i.null_argument(f, "dvKnown"),
            (_, _, _, None) => i.null_argument(f, "dvUnknown"),
        }
    })
}

pub unsafe extern "C" fn fmi2SetRealInputDerivatives<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let f = Func::SetRealInputDerivatives;
    with::<M>(c, f, |i| {
        match (slice(vr, nvr), slice(order, nvr), slice(value, nvr)) {
            (Some(vr), Some(order), Some(value)) => i.set_input_derivatives(vr, order, value),
            (None, _, _) => i.null_argument(f, "vr"),
            (_, None, _) => i.null_argument(f, "order"),
            (_, _, None) => i.null_argument(f, "value"),
        }
    })
}

pub unsafe extern "C" fn fmi2GetRealOutputDerivatives<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let f = Func::GetRealOutputDerivatives;
    with::<M>(c, f, |i| {
        match (slice(vr, nvr), slice(order, nvr), slice_mut(value, nvr)) {
            (Some(vr), Some(order), Some(value)) => i.get_output_derivatives(vr, order, value),
            (None, _, _) => i.null_argument(f, "vr"),
            (_, None, _) => i.null_argument(f, "order"),
            (_, _, None) => i.null_argument(f, "value"),
        }
    })
}

// ---------------------------------------------------------------------------
// Stepping and status

pub unsafe extern "C" fn fmi2DoStep<M: FmuModel>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    with::<M>(c, Func::DoStep, |i| {
        i.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

pub unsafe extern "C" fn fmi2CancelStep<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    let f = Func::CancelStep;
    with::<M>(c, f, |i| match i.enter(f) {
        Ok(()) => Status::Ok,
        Err(s) => s,
    })
}

/// Status inquiries: `value` must not be null; `answer` gives the value or
/// refuses the kind.
unsafe fn status<M: FmuModel, T>(
    c: fmi2Component,
    f: Func,
    value: *mut T,
    answer: impl FnOnce(&mut Instance<M>) -> Result<T, Status>,
) -> fmi2Status {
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

fn unknown_kind<M: FmuModel, T>(
    i: &mut Instance<M>,
    f: Func,
    kind: fmi2StatusKind,
) -> Result<T, Status> {
    i.enter(f)?;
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
    status::<M, _>(c, f, value, |i| unknown_kind(i, f, s))
}

pub unsafe extern "C" fn fmi2GetRealStatus<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    let f = Func::GetRealStatus;
    status::<M, _>(c, f, value, |i| match s {
        fmi2LastSuccessfulTime => i.last_successful_time(f),
        _ => unknown_kind(i, f, s),
    })
}

pub unsafe extern "C" fn fmi2GetIntegerStatus<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let f = Func::GetIntegerStatus;
    status::<M, _>(c, f, value, |i| unknown_kind(i, f, s))
}

pub unsafe extern "C" fn fmi2GetBooleanStatus<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let f = Func::GetBooleanStatus;
    status::<M, _>(c, f, value, |i| match s {
        fmi2Terminated => i.terminated(f).map(fmi2Boolean::from),
        _ => unknown_kind(i, f, s),
    })
}

pub unsafe extern "C" fn fmi2GetStringStatus<M: FmuModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    let f = Func::GetStringStatus;
    status::<M, _>(c, f, value, |i| unknown_kind(i, f, s))
}

// ---------------------------------------------------------------------------
// Model Exchange

pub unsafe extern "C" fn fmi2EnterEventMode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with::<M>(c, Func::EnterEventMode, Instance::<M>::enter_event_mode)
}

pub unsafe extern "C" fn fmi2NewDiscreteStates<M: FmuModel>(
    c: fmi2Component,
    fmi2eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    let f = Func::NewDiscreteStates;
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
                valuesOfContinuousStatesChanged: info.values_of_continuous_states_changed.into(),
                nextEventTimeDefined: info.next_event_time.is_some().into(),
                nextEventTime: info.next_event_time.unwrap_or(0.0),
            };
        }
        status
    })
}

pub unsafe extern "C" fn fmi2EnterContinuousTimeMode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    with::<M>(
        c,
        Func::EnterContinuousTimeMode,
        Instance::<M>::enter_continuous_time_mode,
    )
}

pub unsafe extern "C" fn fmi2CompletedIntegratorStep<M: FmuModel>(
    c: fmi2Component,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    let f = Func::CompletedIntegratorStep;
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

pub unsafe extern "C" fn fmi2SetTime<M: FmuModel>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    with::<M>(c, Func::SetTime, |i| i.set_time(time))
}

pub unsafe extern "C" fn fmi2SetContinuousStates<M: FmuModel>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    let f = Func::SetContinuousStates;
    with::<M>(c, f, |i| match slice(x, nx) {
        Some(x) => i.set_continuous_states(x),
        None => i.null_argument(f, "x"),
    })
}

/// fmi2GetContinuousStates, fmi2GetDerivatives, fmi2GetNominalsOfContinuousStates.
unsafe fn states<M: FmuModel>(
    c: fmi2Component,
    f: Func,
    name: &str,
    out: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    with::<M>(c, f, |i| match slice_mut(out, nx) {
        Some(out) if f == Func::GetNominalsOfContinuousStates => i.get_nominals(out),
        Some(out) => i.get_states(f, out),
        None => i.null_argument(f, name),
    })
}

pub unsafe extern "C" fn fmi2GetContinuousStates<M: FmuModel>(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    states::<M>(c, Func::GetContinuousStates, "x", x, nx)
}

pub unsafe extern "C" fn fmi2GetDerivatives<M: FmuModel>(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    states::<M>(c, Func::GetDerivatives, "derivatives", derivatives, nx)
}

pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates<M: FmuModel>(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    states::<M>(
        c,
        Func::GetNominalsOfContinuousStates,
        "x_nominal",
        x_nominal,
        nx,
    )
}

pub unsafe extern "C" fn fmi2GetEventIndicators<M: FmuModel>(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    let f = Func::GetEventIndicators;
    with::<M>(c, f, |i| match slice_mut(eventIndicators, ni) {
        Some(z) => i.get_event_indicators(z),
        None => i.null_argument(f, "eventIndicators"),
    })
}

// ---------------------------------------------------------------------------
// The exported symbols

/// Exports the FMI 2.0 C functions of both interfaces (`fmi2DoStep`,
/// `fmi2GetDerivatives`, ...) for the model type `$model`, at the place of the
/// invocation; fmi2Instantiate refuses Model Exchange unless
/// `$model::MODEL_EXCHANGE`. A cdylib invokes it
/// once, for its one model: `vshp::export_fmi2!(crate::MyModel);`. Each
/// exported function only forwards to the generic function of the same name
/// in this module, instantiated for `$model`.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::fmi2::abi::fmi2GetTypesPlatform()
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::fmi2::abi::fmi2GetVersion()
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::fmi2::abi::fmi2Component,
            loggingOn: $crate::fmi2::abi::fmi2Boolean,
            nCategories: usize,
            categories: *const $crate::fmi2::abi::fmi2String,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2SetDebugLogging::<$model>(c, loggingOn, nCategories, categories)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: $crate::fmi2::abi::fmi2String,
            fmuType: $crate::fmi2::abi::fmi2Type,
            fmuGUID: $crate::fmi2::abi::fmi2String,
            _fmuResourceLocation: $crate::fmi2::abi::fmi2String,
            functions: *const $crate::fmi2::abi::fmi2CallbackFunctions,
            _visible: $crate::fmi2::abi::fmi2Boolean,
            loggingOn: $crate::fmi2::abi::fmi2Boolean,
        ) -> $crate::fmi2::abi::fmi2Component {
            $crate::fmi2::abi::fmi2Instantiate::<$model>(
                instanceName,
                fmuType,
                fmuGUID,
                _fmuResourceLocation,
                functions,
                _visible,
                loggingOn,
            )
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::fmi2::abi::fmi2Component) {
            $crate::fmi2::abi::fmi2FreeInstance::<$model>(c)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::fmi2::abi::fmi2Component,
            toleranceDefined: $crate::fmi2::abi::fmi2Boolean,
            tolerance: $crate::fmi2::abi::fmi2Real,
            startTime: $crate::fmi2::abi::fmi2Real,
            stopTimeDefined: $crate::fmi2::abi::fmi2Boolean,
            stopTime: $crate::fmi2::abi::fmi2Real,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2SetupExperiment::<$model>(
                c,
                toleranceDefined,
                tolerance,
                startTime,
                stopTimeDefined,
                stopTime,
            )
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::fmi2::abi::fmi2Component,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2EnterInitializationMode::<$model>(c)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::fmi2::abi::fmi2Component,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2ExitInitializationMode::<$model>(c)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::fmi2::abi::fmi2Component,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2Terminate::<$model>(c)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::fmi2::abi::fmi2Component,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2Reset::<$model>(c)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::fmi2::abi::fmi2Component,
            vr: *const $crate::fmi2::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2::abi::fmi2Real,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetReal::<$model>(c, vr, nvr, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::fmi2::abi::fmi2Component,
            vr: *const $crate::fmi2::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2::abi::fmi2Integer,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetInteger::<$model>(c, vr, nvr, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::fmi2::abi::fmi2Component,
            vr: *const $crate::fmi2::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2::abi::fmi2Boolean,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetBoolean::<$model>(c, vr, nvr, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::fmi2::abi::fmi2Component,
            vr: *const $crate::fmi2::abi::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2::abi::fmi2String,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetString::<$model>(c, vr, nvr, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::fmi2::abi::fmi2Component,
            vr: *const $crate::fmi2::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2::abi::fmi2Real,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2SetReal::<$model>(c, vr, nvr, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::fmi2::abi::fmi2Component,
            vr: *const $crate::fmi2::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2::abi::fmi2Integer,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2SetInteger::<$model>(c, vr, nvr, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::fmi2::abi::fmi2Component,
            vr: *const $crate::fmi2::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2::abi::fmi2Boolean,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2SetBoolean::<$model>(c, vr, nvr, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::fmi2::abi::fmi2Component,
            vr: *const $crate::fmi2::abi::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2::abi::fmi2String,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2SetString::<$model>(c, vr, nvr, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::fmi2::abi::fmi2Component,
            FMUstate: *mut $crate::fmi2::abi::fmi2FMUstate,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetFMUstate::<$model>(c, FMUstate)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::fmi2::abi::fmi2Component,
            FMUstate: $crate::fmi2::abi::fmi2FMUstate,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2SetFMUstate::<$model>(c, FMUstate)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::fmi2::abi::fmi2Component,
            FMUstate: *mut $crate::fmi2::abi::fmi2FMUstate,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2FreeFMUstate::<$model>(c, FMUstate)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::fmi2::abi::fmi2Component,
            FMUstate: $crate::fmi2::abi::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2SerializedFMUstateSize::<$model>(c, FMUstate, size)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::fmi2::abi::fmi2Component,
            FMUstate: $crate::fmi2::abi::fmi2FMUstate,
            serializedState: *mut $crate::fmi2::abi::fmi2Byte,
            size: usize,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2SerializeFMUstate::<$model>(c, FMUstate, serializedState, size)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::fmi2::abi::fmi2Component,
            serializedState: *const $crate::fmi2::abi::fmi2Byte,
            size: usize,
            FMUstate: *mut $crate::fmi2::abi::fmi2FMUstate,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2DeSerializeFMUstate::<$model>(c, serializedState, size, FMUstate)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::fmi2::abi::fmi2Component,
            vUnknown_ref: *const $crate::fmi2::abi::fmi2ValueReference,
            nUnknown: usize,
            vKnown_ref: *const $crate::fmi2::abi::fmi2ValueReference,
            nKnown: usize,
            dvKnown: *const $crate::fmi2::abi::fmi2Real,
            dvUnknown: *mut $crate::fmi2::abi::fmi2Real,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetDirectionalDerivative::<$model>(
                c,
                vUnknown_ref,
                nUnknown,
                vKnown_ref,
                nKnown,
                dvKnown,
                dvUnknown,
            )
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::fmi2::abi::fmi2Component,
            vr: *const $crate::fmi2::abi::fmi2ValueReference,
            nvr: usize,
            order: *const $crate::fmi2::abi::fmi2Integer,
            value: *const $crate::fmi2::abi::fmi2Real,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2SetRealInputDerivatives::<$model>(c, vr, nvr, order, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::fmi2::abi::fmi2Component,
            vr: *const $crate::fmi2::abi::fmi2ValueReference,
            nvr: usize,
            order: *const $crate::fmi2::abi::fmi2Integer,
            value: *mut $crate::fmi2::abi::fmi2Real,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetRealOutputDerivatives::<$model>(c, vr, nvr, order, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::fmi2::abi::fmi2Component,
            currentCommunicationPoint: $crate::fmi2::abi::fmi2Real,
            communicationStepSize: $crate::fmi2::abi::fmi2Real,
            _noSetFMUStatePriorToCurrentPoint: $crate::fmi2::abi::fmi2Boolean,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2DoStep::<$model>(
                c,
                currentCommunicationPoint,
                communicationStepSize,
                _noSetFMUStatePriorToCurrentPoint,
            )
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::fmi2::abi::fmi2Component,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2CancelStep::<$model>(c)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::fmi2::abi::fmi2Component,
            s: $crate::fmi2::abi::fmi2StatusKind,
            value: *mut $crate::fmi2::abi::fmi2Status,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetStatus::<$model>(c, s, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::fmi2::abi::fmi2Component,
            s: $crate::fmi2::abi::fmi2StatusKind,
            value: *mut $crate::fmi2::abi::fmi2Real,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetRealStatus::<$model>(c, s, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::fmi2::abi::fmi2Component,
            s: $crate::fmi2::abi::fmi2StatusKind,
            value: *mut $crate::fmi2::abi::fmi2Integer,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetIntegerStatus::<$model>(c, s, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::fmi2::abi::fmi2Component,
            s: $crate::fmi2::abi::fmi2StatusKind,
            value: *mut $crate::fmi2::abi::fmi2Boolean,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetBooleanStatus::<$model>(c, s, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::fmi2::abi::fmi2Component,
            s: $crate::fmi2::abi::fmi2StatusKind,
            value: *mut $crate::fmi2::abi::fmi2String,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetStringStatus::<$model>(c, s, value)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2EnterEventMode(
            c: $crate::fmi2::abi::fmi2Component,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2EnterEventMode::<$model>(c)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2NewDiscreteStates(
            c: $crate::fmi2::abi::fmi2Component,
            fmi2eventInfo: *mut $crate::fmi2::abi::fmi2EventInfo,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2NewDiscreteStates::<$model>(c, fmi2eventInfo)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(
            c: $crate::fmi2::abi::fmi2Component,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2EnterContinuousTimeMode::<$model>(c)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
            c: $crate::fmi2::abi::fmi2Component,
            noSetFMUStatePriorToCurrentPoint: $crate::fmi2::abi::fmi2Boolean,
            enterEventMode: *mut $crate::fmi2::abi::fmi2Boolean,
            terminateSimulation: *mut $crate::fmi2::abi::fmi2Boolean,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2CompletedIntegratorStep::<$model>(
                c,
                noSetFMUStatePriorToCurrentPoint,
                enterEventMode,
                terminateSimulation,
            )
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetTime(
            c: $crate::fmi2::abi::fmi2Component,
            time: $crate::fmi2::abi::fmi2Real,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2SetTime::<$model>(c, time)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2SetContinuousStates(
            c: $crate::fmi2::abi::fmi2Component,
            x: *const $crate::fmi2::abi::fmi2Real,
            nx: usize,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2SetContinuousStates::<$model>(c, x, nx)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetEventIndicators(
            c: $crate::fmi2::abi::fmi2Component,
            eventIndicators: *mut $crate::fmi2::abi::fmi2Real,
            ni: usize,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetEventIndicators::<$model>(c, eventIndicators, ni)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetContinuousStates(
            c: $crate::fmi2::abi::fmi2Component,
            x: *mut $crate::fmi2::abi::fmi2Real,
            nx: usize,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetContinuousStates::<$model>(c, x, nx)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetDerivatives(
            c: $crate::fmi2::abi::fmi2Component,
            derivatives: *mut $crate::fmi2::abi::fmi2Real,
            nx: usize,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetDerivatives::<$model>(c, derivatives, nx)
        }
        #[no_mangle]
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
            c: $crate::fmi2::abi::fmi2Component,
            x_nominal: *mut $crate::fmi2::abi::fmi2Real,
            nx: usize,
        ) -> $crate::fmi2::abi::fmi2Status {
            $crate::fmi2::abi::fmi2GetNominalsOfContinuousStates::<$model>(c, x_nominal, nx)
        }
    };
}
