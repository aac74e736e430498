//! No heap allocation in fmi2DoStep after initialisation (docs/performance.md): a
//! counting global allocator watches every fmi2DoStep call, through the
//! exported C functions, during scenario S2 (P_g 0.9 -> 0.3 at t = 5 s,
//! 10 ms communication steps) for every turbine model, penstock and solver.
//! The wave history is preallocated from T_e and max_step, so it must not
//! grow either. Allocations outside fmi2DoStep (instantiation, SetReal of the
//! load step, GetReal) are not counted; only the calling thread is watched,
//! so tests running in parallel do not interfere.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::{c_char, c_void, CString};

use fmi2_export::fmi2::{self as abi, fmi2CallbackFunctions};
use vshp::model::variables::Var;

/// The crate's exported C entry points (the FMU binary's symbols).
use vshp::exports as ex;

struct Counting;

thread_local! {
    static WATCHING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

fn note() {
    // try_with: the thread-locals may be gone while a thread exits.
    let _ = WATCHING.try_with(|w| {
        if w.get() {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        }
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        System.alloc(layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        System.realloc(ptr, layout, new_size)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        note();
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations (and frees) made by `f` on this thread.
fn allocations(f: impl FnOnce() -> u32) -> (u64, u32) {
    COUNT.with(|c| c.set(0));
    WATCHING.with(|w| w.set(true));
    let status = f();
    WATCHING.with(|w| w.set(false));
    (COUNT.with(Cell::get), status)
}

unsafe extern "C" fn logger(
    _env: *mut c_void,
    _name: *const c_char,
    _status: u32,
    _category: *const c_char,
    _fmt: *const c_char,
    _msg: *const c_char,
) {
}

type FixedLogger = unsafe extern "C" fn(
    *mut c_void,
    *const c_char,
    u32,
    *const c_char,
    *const c_char,
    *const c_char,
);

/// Runs S2 for `seconds` and returns the allocations seen inside
/// fmi2DoStep, with the time of the first offending step.
fn s2_allocations(
    turbine: i32,
    penstock: i32,
    tanh_order: i32,
    solver: i32,
    seconds: f64,
) -> (u64, Option<f64>) {
    let fixed: FixedLogger = logger;
    // SAFETY: the FMU always calls the logger as (..., "%s", message): on
    // x86_64 System V a fixed-arity callee receives the same registers.
    let logger: abi::fmi2CallbackLogger = unsafe { std::mem::transmute(fixed) };
    let callbacks = fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let name = CString::new("alloc").unwrap();
    let guid = CString::new(<vshp::Model as fmi2_export::model::FmuModel>::GUID).unwrap();
    let res = CString::new("file:///tmp").unwrap();
    let (mut total, mut first) = (0, None);
    // SAFETY: the calls follow the FMI 2.0 state machine on one instance.
    unsafe {
        let c = ex::fmi2Instantiate(
            name.as_ptr(),
            abi::fmi2CoSimulation,
            guid.as_ptr(),
            res.as_ptr(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(ex::fmi2SetupExperiment(c, 1, 1e-6, 0.0, 0, 0.0), 0);
        assert_eq!(ex::fmi2EnterInitializationMode(c), 0);
        // The penstock and its order only where they are used (elsewhere
        // they draw a warning at initialisation).
        let mut settings = vec![(Var::turbine_model, turbine), (Var::solver, solver)];
        if turbine <= 2 {
            settings.push((Var::penstock_model, penstock));
            if penstock == 3 {
                settings.push((Var::tanh_order, tanh_order));
            }
        }
        let vrs: Vec<u32> = settings.iter().map(|&(v, _)| v as u32).collect();
        let vals: Vec<i32> = settings.iter().map(|&(_, x)| x).collect();
        assert_eq!(
            ex::fmi2SetInteger(c, vrs.as_ptr(), vrs.len(), vals.as_ptr()),
            0
        );
        // RK4 at 2 ms: at the default 5 ms the fastest lumped tanh mode of
        // order 8 lies outside its stability region and is refused.
        let (rvrs, rvals) = ([Var::P_g as u32, Var::rk4_step as u32], [0.9, 0.002]);
        let n = if solver == 2 { 2 } else { 1 };
        assert_eq!(ex::fmi2SetReal(c, rvrs.as_ptr(), n, rvals.as_ptr()), 0);
        assert_eq!(ex::fmi2ExitInitializationMode(c), 0);
        let dt = 0.01;
        let steps = (seconds / dt).round() as usize;
        let out_vrs = [Var::omega as u32, Var::P_m as u32, Var::h as u32];
        let mut out = [0.0; 3];
        for k in 0..steps {
            let t = k as f64 * dt;
            if k == 500 {
                // Two values at once: the FMI layer applies them to a copy of
                // the model, which must keep the history's preallocated room.
                let (vrs, vals) = ([Var::P_g as u32, Var::omega_ref as u32], [0.3, 1.0]);
                assert_eq!(ex::fmi2SetReal(c, vrs.as_ptr(), 2, vals.as_ptr()), 0);
            }
            let (n, status) = allocations(|| ex::fmi2DoStep(c, t, dt, 1));
            assert_eq!(status, 0, "fmi2DoStep at t = {t}");
            if n > 0 && first.is_none() {
                first = Some(t);
            }
            total += n;
            assert_eq!(ex::fmi2GetReal(c, out_vrs.as_ptr(), 3, out.as_mut_ptr()), 0);
        }
        assert!(out.iter().all(|v| v.is_finite()));
        ex::fmi2FreeInstance(c);
    }
    (total, first)
}

#[test]
fn counting_allocator_sees_allocations() {
    let (n, _) = allocations(|| {
        std::hint::black_box(vec![1u8; 64]);
        0
    });
    assert!(n >= 2, "the counter works: {n}");
}

#[test]
fn do_step_never_allocates_during_s2() {
    let mut failures = Vec::new();
    for turbine in 1..=4 {
        for (penstock, order) in [(1, 1), (2, 1), (3, 1), (3, 8)] {
            for solver in [1, 2] {
                // Long enough for the load step and the wave history to wrap
                // many times; the whole 300 s for the default configuration.
                let seconds = if (turbine, penstock, solver) == (1, 2, 1) {
                    300.0
                } else {
                    30.0
                };
                let (n, first) = s2_allocations(turbine, penstock, order, solver, seconds);
                if n > 0 {
                    failures.push(format!(
                        "turbine {turbine} penstock {penstock} order {order} solver {solver}: {n} allocations, first in the step from t = {first:?}"
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "heap allocations in fmi2DoStep:\n{}",
        failures.join("\n")
    );
}
