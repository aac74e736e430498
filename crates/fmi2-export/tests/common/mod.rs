//! What the layer's tests share: a host's logger that keeps every message.

use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr;

use fmi2_export::fmi2::{fmi2CallbackFunctions, fmi2CallbackLogger, fmi2Status};
use fmi2_export::model::FmuModel;

thread_local! {
    static LOG: RefCell<Vec<(fmi2Status, String)>> = const { RefCell::new(Vec::new()) };
}

/// The logger with the one argument the layer passes after its "%s".
unsafe extern "C" fn logger(
    _env: *mut c_void,
    _name: *const c_char,
    status: fmi2Status,
    _category: *const c_char,
    _fmt: *const c_char,
    msg: *const c_char,
) {
    // SAFETY: the layer passes a NUL-terminated message.
    let text = unsafe { CStr::from_ptr(msg) }
        .to_string_lossy()
        .into_owned();
    LOG.with(|l| l.borrow_mut().push((status, text)));
}

/// The FMI 3.0 logger: no instance name, no format.
pub unsafe extern "C" fn logger3(
    _env: *mut c_void,
    status: u32,
    _category: *const c_char,
    msg: *const c_char,
) {
    // SAFETY: the layer passes a NUL-terminated message.
    let text = unsafe { CStr::from_ptr(msg) }
        .to_string_lossy()
        .into_owned();
    LOG.with(|l| l.borrow_mut().push((status, text)));
}

/// Every message so far on this thread, with its status.
pub fn messages() -> Vec<(fmi2Status, String)> {
    LOG.with(|l| l.borrow().clone())
}

pub fn last_message() -> String {
    messages().pop().map(|m| m.1).unwrap_or_default()
}

pub fn callbacks() -> &'static fmi2CallbackFunctions {
    let fixed: unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        fmi2Status,
        *const c_char,
        *const c_char,
        *const c_char,
    ) = logger;
    // SAFETY: the layer always calls the logger with exactly one string after
    // the format, which the C calling convention passes as a fixed argument.
    let logger: fmi2CallbackLogger = unsafe { std::mem::transmute(fixed) };
    Box::leak(Box::new(fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut(),
    }))
}

/// An FMI 3.0 Model Exchange instance of `M` through the layer's entry
/// point, logging here; null if refused.
pub fn instantiate_me3<M: FmuModel>(name: &str) -> *mut c_void {
    let (name, token) = (CString::new(name).unwrap(), CString::new(M::GUID).unwrap());
    // SAFETY: both strings are NUL-terminated and outlive the call; the
    // logger is this module's.
    unsafe {
        fmi2_export::fmi3::fmi3InstantiateModelExchange::<M>(
            name.as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            ptr::null_mut(),
            Some(logger3),
        )
    }
}
