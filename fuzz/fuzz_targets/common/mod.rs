//! Shared harness of the fuzz targets: a real, variadic FMI logger callback,
//! a byte cursor that turns libFuzzer's input into decisions, and the checks
//! every call must pass. Built only with `RUSTC_BOOTSTRAP=1` (c_variadic).
#![allow(dead_code)]

use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr, VaList};
use std::ptr;
use std::sync::atomic::{AtomicU64, Ordering};

pub use vshp::exports::*;
#[allow(unused_imports)] // Each target uses its own part.
pub use fmi2_export::fmi2::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2CallbackLogger, fmi2CoSimulation,
    fmi2Component, fmi2ComponentEnvironment, fmi2FMUstate, fmi2Integer, fmi2Status, fmi2StatusKind,
    fmi2String, fmi2ValueReference,
};
use fmi2_export::vardef::{Causality, Kind, VarDef};
use vshp::model::variables::VARIABLES;
use vshp::Model;

pub const OK: fmi2Status = 0;
pub const WARNING: fmi2Status = 1;
pub const DISCARD: fmi2Status = 2;
pub const ERROR: fmi2Status = 3;
pub const FATAL: fmi2Status = 4;

thread_local! {
    /// Every message the FMU logged in this run: (status, category, text).
    pub static LOG: RefCell<Vec<(fmi2Status, String, String)>> = const { RefCell::new(Vec::new()) };
}

/// The FMI 2.0 logger, variadic as the standard declares it: checks that the
/// FMU passes a "%s" format with one valid C string, and keeps the message.
pub unsafe extern "C" fn logger(
    env: *mut c_void,
    name: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    fmt: *const c_char,
    mut args: ...
) {
    assert_eq!(
        env as usize, 0x5eed,
        "componentEnvironment not passed through"
    );
    assert!(!name.is_null() && !category.is_null() && !fmt.is_null());
    assert!(status <= FATAL, "logger got status {status}");
    let fmt = CStr::from_ptr(fmt).to_str().expect("format is UTF-8");
    let text = if fmt == "%s" {
        let p: *const c_char = VaList::arg(&mut args);
        assert!(!p.is_null(), "null %s argument");
        CStr::from_ptr(p).to_string_lossy().into_owned()
    } else {
        assert!(!fmt.contains('%'), "format {fmt:?} with conversions");
        fmt.to_owned()
    };
    let category = CStr::from_ptr(category).to_string_lossy().into_owned();
    LOG.with(|l| l.borrow_mut().push((status, category, text)));
}

pub fn log_len() -> usize {
    LOG.with(|l| l.borrow().len())
}

pub fn last_log() -> Option<(fmi2Status, String, String)> {
    LOG.with(|l| l.borrow().last().cloned())
}

pub fn clear_log() {
    LOG.with(|l| l.borrow_mut().clear());
}

/// On the caller's stack on purpose: the FMU must copy what it needs during
/// fmi2Instantiate (ASan reports a use after return otherwise).
pub fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: 0x5eed as *mut c_void,
    }
}

pub fn guid() -> std::ffi::CString {
    std::ffi::CString::new(<Model as fmi2_export::model::FmuModel>::GUID).unwrap()
}

pub unsafe fn instantiate(logging_on: bool) -> fmi2Component {
    let g = guid();
    let cb = callbacks();
    let c = fmi2Instantiate(
        c"fuzz".as_ptr(),
        fmi2CoSimulation,
        g.as_ptr(),
        c"file:///nowhere".as_ptr(),
        &cb,
        0,
        fmi2Boolean::from(logging_on),
    );
    assert!(!c.is_null(), "fmi2Instantiate refused valid arguments");
    c
}

/// The status of one call: in range, never Fatal (a caught panic), and every
/// Error or Discard has logged a message.
pub fn check(status: fmi2Status, logs_before: usize, what: &str) -> fmi2Status {
    count_call();
    assert!(status <= FATAL, "{what}: status {status} out of range");
    assert_ne!(
        status,
        FATAL,
        "{what}: fmi2Fatal (a panic inside the FMU): {:?}",
        last_log()
    );
    if status == ERROR || status == DISCARD {
        assert!(
            log_len() > logs_before,
            "{what}: status {status} without a log message"
        );
    }
    status
}

static CALLS: AtomicU64 = AtomicU64::new(0);

/// Counts checked FMI calls; every 10 000 the total goes to the file named by
/// VSHP_FUZZ_COUNTS (libFuzzer has no exit hook), for docs/robustness.md.
fn count_call() {
    let n = CALLS.fetch_add(1, Ordering::Relaxed) + 1;
    if n % 10_000 == 0 {
        if let Some(path) = std::env::var_os("VSHP_FUZZ_COUNTS") {
            let _ = std::fs::write(path, format!("{n}\n"));
        }
    }
}

/// Runs a call and checks its status.
#[macro_export]
macro_rules! call {
    ($what:expr, $e:expr) => {{
        let before = $crate::common::log_len();
        let s = $e;
        $crate::common::check(s, before, $what)
    }};
}

/// Reads libFuzzer's input front to back; zeros when it runs out.
pub struct Bytes<'a>(pub &'a [u8]);

impl Bytes<'_> {
    pub fn empty(&self) -> bool {
        self.0.is_empty()
    }
    pub fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }
    pub fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            usize::from(self.u8()) % n
        }
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    pub fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }
    pub fn f64_bits(&mut self) -> f64 {
        f64::from_bits(self.u64())
    }
    /// A fraction in [0, 1].
    pub fn unit(&mut self) -> f64 {
        f64::from(u16::from_le_bytes([self.u8(), self.u8()])) / f64::from(u16::MAX)
    }
}

pub fn settable() -> Vec<&'static VarDef> {
    VARIABLES
        .iter()
        .filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
        .collect()
}

/// A value for `v` chosen by the input: inside the declared range mostly,
/// else the edges, just outside, non-finite or any bit pattern.
pub fn value_for(b: &mut Bytes, v: &VarDef) -> f64 {
    let (lo, hi) = (v.min.unwrap_or(-1e9), v.max.unwrap_or(1e9));
    let x = match b.below(16) {
        0 => lo,
        1 => hi,
        2 => lo - 1.0,
        3 => hi + 1.0,
        4 => f64::NAN,
        5 => f64::INFINITY,
        6 => f64::NEG_INFINITY,
        7 => b.f64_bits(),
        8 => v.start.unwrap_or(0.0),
        _ => lo + (hi - lo) * b.unit(),
    };
    if v.kind == Kind::Integer {
        x.round().clamp(i32::MIN as f64, i32::MAX as f64)
    } else {
        x
    }
}

pub fn all_real_vrs() -> Vec<fmi2ValueReference> {
    VARIABLES
        .iter()
        .filter(|v| v.kind == Kind::Real)
        .map(|v| v.vr)
        .collect()
}

/// Every Real of the table (parameters, calculated parameters, outputs,
/// states) must be finite whenever fmi2GetReal returns fmi2OK.
pub unsafe fn check_reals_finite(c: fmi2Component, what: &str) {
    let vrs = all_real_vrs();
    let mut out = vec![0.0; vrs.len()];
    let s = call!(
        "fmi2GetReal(all)",
        fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
    );
    if s == OK {
        for (v, x) in vrs.iter().zip(&out) {
            assert!(
                x.is_finite(),
                "{what}: {} = {x} after fmi2GetReal returned fmi2OK; log: {:?}",
                VARIABLES[*v as usize].name,
                last_log()
            );
        }
    }
}

pub fn null<T>() -> *const T {
    ptr::null()
}
