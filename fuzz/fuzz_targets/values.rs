//! Random parameter and input values: the input picks settable variables of
//! the table and values for them (in range, at the edges, just outside,
//! non-finite, any bit pattern), sets them before initialisation, and then
//! changes tunable parameters and inputs between steps. Every call returns a
//! status (never fmi2Fatal), each refusal logs, and whatever fmi2GetReal
//! returns with fmi2OK is finite, also after a Discard.
#![feature(c_variadic)]
#![no_main]

mod common;

use common::*;
use libfuzzer_sys::fuzz_target;
use fmi2_export::vardef::{Causality, Kind, VarDef, Variability};

unsafe fn set(c: fmi2Component, v: &VarDef, x: f64) -> fmi2Status {
    if std::env::var_os("VSHP_FUZZ_VERBOSE").is_some() {
        eprintln!("set {} = {x}", v.name);
    }
    match v.kind {
        Kind::Real => call!("fmi2SetReal", fmi2SetReal(c, &v.vr, 1, &x)),
        Kind::Integer => {
            let i = x as fmi2Integer;
            call!("fmi2SetInteger", fmi2SetInteger(c, &v.vr, 1, &i))
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let vars = settable();
    let tunable: Vec<_> = vars
        .iter()
        .filter(|v| v.causality == Causality::Input || v.variability == Variability::Tunable)
        .copied()
        .collect();
    clear_log();
    unsafe {
        let c = instantiate(b.bool());
        let tol = [1e-6, 1e-3, 1e-9][b.below(3)];
        call!("setup", fmi2SetupExperiment(c, 1, tol, 0.0, 0, 0.0));
        call!("enter", fmi2EnterInitializationMode(c));
        // Parameters and inputs before initialisation.
        let n = b.below(8);
        for _ in 0..n {
            let v = vars[b.below(vars.len())];
            let mut x = value_for(&mut b, v);
            // max_step or rk4_step down to their declared 1e-6 is valid but
            // costs 1e6 internal steps per second (seconds per input under
            // ASan): the fuzzer's time goes to other inputs. Bad values of
            // them still go in.
            if (v.name == "max_step" || v.name == "rk4_step") && (1e-6..1e-3).contains(&x) {
                x = 1e-3;
            }
            if set(c, v, x) == ERROR {
                // The standard's way back after fmi2Error: start again.
                fmi2FreeInstance(c);
                return;
            }
        }
        // fmi2Warning: a parameter set that the chosen models ignore.
        if call!("exit", fmi2ExitInitializationMode(c)) > WARNING {
            fmi2FreeInstance(c);
            return;
        }
        check_reals_finite(c, "after initialisation");
        let mut t = 0.0;
        // At most 40 steps of at most 0.25 s.
        for _ in 0..40 {
            if b.empty() {
                break;
            }
            if b.below(3) == 0 {
                let v = tunable[b.below(tunable.len())];
                let x = value_for(&mut b, v);
                if set(c, v, x) != OK {
                    break;
                }
            }
            let h = [0.01, 0.05, 0.1, 0.25][b.below(4)];
            let started = std::time::Instant::now();
            let s = call!("fmi2DoStep", fmi2DoStep(c, t, h, 1));
            if std::env::var_os("VSHP_FUZZ_VERBOSE").is_some() {
                eprintln!("fmi2DoStep({t}, {h}) = {s} in {:?}", started.elapsed());
            }
            check_reals_finite(c, "after a step");
            if s == DISCARD {
                let mut terminated = 0;
                call!("status", fmi2GetBooleanStatus(c, 3, &mut terminated));
                assert_eq!(terminated, 1, "Discard without fmi2Terminated");
                let mut last = f64::NAN;
                call!("status", fmi2GetRealStatus(c, 2, &mut last));
                assert!(
                    last.is_finite() && last >= t && last <= t + h,
                    "last = {last}"
                );
                break;
            }
            if s != OK {
                break;
            }
            t += h;
        }
        fmi2FreeInstance(c);
    }
});
