//! Random sequences of FMI calls with random arguments against the exported
//! functions of the library, as a careless host would make them: calls out of
//! order, null pointers (where the standard's C types allow a null), unknown
//! value references, wrong types, zero lengths, too-small serialization
//! buffers, bad time arguments, unknown status kinds and log categories,
//! several instances and FMU states mixed. The harness itself never breaks
//! the C contract (no freed pointers, arrays at least as long as announced),
//! so anything ASan or the checks find is the FMU's.
#![feature(c_variadic)]
#![no_main]

mod common;

use std::ffi::{c_char, CString};
use std::ptr;

use common::*;
use libfuzzer_sys::fuzz_target;
use vshp::model::variables::VARIABLES;

/// A value reference: of the table mostly, else anything.
fn vr(b: &mut Bytes) -> fmi2ValueReference {
    match b.below(8) {
        0 => b.u32(),
        1 => VARIABLES.len() as u32 + b.below(4) as u32,
        _ => b.below(VARIABLES.len()) as u32,
    }
}

fn real(b: &mut Bytes) -> f64 {
    let v = &VARIABLES[b.below(VARIABLES.len())];
    value_for(b, v)
}

fn time(b: &mut Bytes, now: f64) -> f64 {
    match b.below(8) {
        0 => f64::NAN,
        1 => -1.0,
        2 => b.f64_bits(),
        3 => now + 1.0,
        _ => now,
    }
}

fn step(b: &mut Bytes) -> f64 {
    match b.below(10) {
        0 => 0.0,
        1 => -0.01,
        2 => f64::NAN,
        3 => f64::INFINITY,
        4 => 1e-12,
        5 => 0.3,
        _ => 0.01,
    }
}

struct Inst {
    c: fmi2Component,
    /// Our idea of the FMU's time, for sensible communication points.
    t: f64,
}

const NAMES: [&str; 8] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
    "logNothing",
    "",
];

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let mut insts: Vec<Inst> = Vec::new();
    let mut states: Vec<fmi2FMUstate> = Vec::new();
    let mut blob: Vec<u8> = Vec::new();
    let guid = guid();
    let strings = [CString::new("x").unwrap(), CString::new("%s%n%d").unwrap()];
    clear_log();
    // Simulated time is bounded so that one input stays fast.
    let mut budget = 20.0f64;
    let mut calls = 0;
    unsafe {
        while !b.empty() && calls < 300 {
            calls += 1;
            let op = b.u8() % 32;
            // Instantiate (with bad arguments half of the time).
            if op == 0 || insts.is_empty() {
                if insts.len() >= 3 {
                    continue;
                }
                let cb = callbacks();
                let no_logger = fmi2CallbackFunctions {
                    logger: None,
                    ..callbacks()
                };
                let bad = if op == 0 { b.below(12) } else { 99 };
                let name: *const c_char = match bad {
                    0 => ptr::null(),
                    1 => c"".as_ptr(),
                    _ => c"inst".as_ptr(),
                };
                let kind = if bad == 2 { 7 } else { fmi2CoSimulation }; // 7: no such fmuType
                let g = match bad {
                    3 => ptr::null(),
                    4 => c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
                    _ => guid.as_ptr(),
                };
                let f = match bad {
                    5 => ptr::null(),
                    6 => &no_logger,
                    _ => &cb,
                };
                let loc = if bad == 7 {
                    ptr::null()
                } else {
                    c"file:///tmp".as_ptr()
                };
                let c = fmi2Instantiate(name, kind, g, loc, f, 0, fmi2Boolean::from(b.bool()));
                if bad <= 6 {
                    assert!(c.is_null(), "fmi2Instantiate accepted bad argument {bad}");
                } else {
                    assert!(!c.is_null());
                    insts.push(Inst { c, t: 0.0 });
                }
                continue;
            }
            let k = b.below(insts.len());
            let i = &mut insts[k];
            let c = i.c;
            let n = b.below(5);
            match op {
                1 => {
                    fmi2FreeInstance(c);
                    insts.swap_remove(k);
                }
                2 => {
                    let start = if b.below(4) == 0 {
                        time(&mut b, 0.0)
                    } else {
                        0.0
                    };
                    let s = call!(
                        "setup",
                        fmi2SetupExperiment(
                            c,
                            fmi2Boolean::from(b.bool()),
                            real(&mut b),
                            start,
                            fmi2Boolean::from(b.bool()),
                            real(&mut b)
                        )
                    );
                    if s == OK {
                        i.t = start;
                    }
                }
                3 => {
                    call!("enter", fmi2EnterInitializationMode(c));
                }
                4 => {
                    call!("exit", fmi2ExitInitializationMode(c));
                }
                5 => {
                    call!("terminate", fmi2Terminate(c));
                }
                6 => {
                    if call!("reset", fmi2Reset(c)) == OK {
                        i.t = 0.0;
                    }
                }
                7 | 8 => {
                    let vrs: Vec<_> = (0..n).map(|_| vr(&mut b)).collect();
                    let null_vr = n > 0 && b.below(8) == 0;
                    let null_val = n > 0 && b.below(8) == 0;
                    let pv = if null_vr { ptr::null() } else { vrs.as_ptr() };
                    if op == 7 {
                        let mut out = vec![0.0; n];
                        let po = if null_val {
                            ptr::null_mut()
                        } else {
                            out.as_mut_ptr()
                        };
                        if call!("fmi2GetReal", fmi2GetReal(c, pv, n, po)) == OK {
                            for (&r, x) in vrs.iter().zip(&out) {
                                assert!(x.is_finite(), "{} = {x}", VARIABLES[r as usize].name);
                            }
                        }
                    } else {
                        let mut out = vec![0; n];
                        let po = if null_val {
                            ptr::null_mut()
                        } else {
                            out.as_mut_ptr()
                        };
                        call!("fmi2GetInteger", fmi2GetInteger(c, pv, n, po));
                    }
                }
                9 | 10 => {
                    let vrs: Vec<_> = (0..n).map(|_| vr(&mut b)).collect();
                    let null_val = n > 0 && b.below(8) == 0;
                    if op == 9 {
                        let vals: Vec<f64> = (0..n).map(|_| real(&mut b)).collect();
                        let pv = if null_val { ptr::null() } else { vals.as_ptr() };
                        call!("fmi2SetReal", fmi2SetReal(c, vrs.as_ptr(), n, pv));
                    } else {
                        let vals: Vec<i32> = (0..n).map(|_| real(&mut b) as i32).collect();
                        let pv = if null_val { ptr::null() } else { vals.as_ptr() };
                        call!("fmi2SetInteger", fmi2SetInteger(c, vrs.as_ptr(), n, pv));
                    }
                }
                11 => {
                    let vrs: Vec<_> = (0..n).map(|_| vr(&mut b)).collect();
                    let mut out = vec![0; n];
                    call!(
                        "fmi2GetBoolean",
                        fmi2GetBoolean(c, vrs.as_ptr(), n, out.as_mut_ptr())
                    );
                    let vals = vec![1; n];
                    call!(
                        "fmi2SetBoolean",
                        fmi2SetBoolean(c, vrs.as_ptr(), n, vals.as_ptr())
                    );
                }
                12 => {
                    let vrs: Vec<_> = (0..n).map(|_| vr(&mut b)).collect();
                    let mut out = vec![ptr::null(); n];
                    call!(
                        "fmi2GetString",
                        fmi2GetString(c, vrs.as_ptr(), n, out.as_mut_ptr())
                    );
                    let vals: Vec<fmi2String> = (0..n)
                        .map(|_| match b.below(3) {
                            0 => ptr::null(),
                            j => strings[j - 1].as_ptr(),
                        })
                        .collect();
                    call!(
                        "fmi2SetString",
                        fmi2SetString(c, vrs.as_ptr(), n, vals.as_ptr())
                    );
                }
                13 | 14 => {
                    // DoStep, mostly at the right communication point.
                    let t = if b.below(6) == 0 {
                        time(&mut b, i.t)
                    } else {
                        i.t
                    };
                    let h = step(&mut b);
                    if h.is_finite() && h > 0.0 {
                        if budget < h {
                            continue;
                        }
                        budget -= h;
                    }
                    match call!(
                        "fmi2DoStep",
                        fmi2DoStep(c, t, h, fmi2Boolean::from(b.bool()))
                    ) {
                        OK => i.t = t + h,
                        DISCARD => {
                            let mut last = f64::NAN;
                            call!("last", fmi2GetRealStatus(c, 2, &mut last));
                            assert!(last.is_finite());
                            i.t = last;
                        }
                        _ => {}
                    }
                }
                15 => {
                    // Get a new state or into an existing one (reuse).
                    let mut st = if !states.is_empty() && b.bool() {
                        states.swap_remove(b.below(states.len()))
                    } else {
                        ptr::null_mut()
                    };
                    if b.below(10) == 0 {
                        call!("getstate", fmi2GetFMUstate(c, ptr::null_mut()));
                    }
                    call!("getstate", fmi2GetFMUstate(c, &mut st));
                    if !st.is_null() {
                        states.push(st);
                    }
                }
                16 => {
                    let st = if states.is_empty() || b.below(8) == 0 {
                        ptr::null_mut()
                    } else {
                        states[b.below(states.len())]
                    };
                    if call!("setstate", fmi2SetFMUstate(c, st)) == OK {
                        let mut t = 0.0;
                        if fmi2GetRealStatus(c, 2, &mut t) == OK {
                            i.t = t;
                        }
                    }
                }
                17 => {
                    if states.is_empty() || b.below(6) == 0 {
                        let mut none: fmi2FMUstate = ptr::null_mut();
                        call!("freestate", fmi2FreeFMUstate(c, &mut none));
                        call!("freestate", fmi2FreeFMUstate(c, ptr::null_mut()));
                    } else {
                        let j = b.below(states.len());
                        let mut st = states[j];
                        if call!("freestate", fmi2FreeFMUstate(c, &mut st)) == OK {
                            assert!(st.is_null());
                            states.swap_remove(j);
                        }
                    }
                }
                18 | 19 => {
                    let st = if states.is_empty() || b.below(8) == 0 {
                        ptr::null_mut()
                    } else {
                        states[b.below(states.len())]
                    };
                    let mut size = 0usize;
                    let ps = if b.below(8) == 0 {
                        ptr::null_mut()
                    } else {
                        &raw mut size
                    };
                    if call!("size", fmi2SerializedFMUstateSize(c, st, ps)) == OK {
                        // Exact, too small, larger, or a null buffer.
                        let len = match b.below(6) {
                            0 => size.saturating_sub(1 + b.below(64)),
                            1 => size + 7,
                            2 => 0,
                            _ => size,
                        };
                        let mut buf = vec![0 as fmi2Byte; len];
                        let pb = if b.below(10) == 0 {
                            ptr::null_mut()
                        } else {
                            buf.as_mut_ptr()
                        };
                        if call!("serialize", fmi2SerializeFMUstate(c, st, pb, len)) == OK {
                            blob = buf.iter().map(|&x| x as u8).collect();
                        }
                    }
                }
                20 => {
                    // Deserialize the last blob, perhaps damaged.
                    let mut bytes = blob.clone();
                    match b.below(5) {
                        0 if !bytes.is_empty() => {
                            let j = b.below(bytes.len());
                            bytes[j] ^= 1 << b.below(8);
                        }
                        1 => bytes.truncate(b.below(bytes.len() + 1)),
                        2 => bytes.push(b.u8()),
                        _ => {}
                    }
                    let mut st: fmi2FMUstate = if !states.is_empty() && b.bool() {
                        states.swap_remove(b.below(states.len()))
                    } else {
                        ptr::null_mut()
                    };
                    let pb = if b.below(10) == 0 {
                        ptr::null()
                    } else {
                        bytes.as_ptr().cast()
                    };
                    call!(
                        "deserialize",
                        fmi2DeSerializeFMUstate(c, pb, bytes.len(), &mut st)
                    );
                    if !st.is_null() {
                        states.push(st);
                    }
                }
                21 => {
                    call!("cancel", fmi2CancelStep(c));
                }
                22 => {
                    let kind = b.below(6) as fmi2StatusKind;
                    let nul = b.below(8) == 0;
                    let mut s = 0;
                    let mut r = 0.0;
                    let mut int = 0;
                    let mut bo = 0;
                    let mut st: fmi2String = ptr::null();
                    match b.below(5) {
                        0 => call!(
                            "st",
                            fmi2GetStatus(c, kind, if nul { ptr::null_mut() } else { &mut s })
                        ),
                        1 => {
                            let r0 = call!(
                                "st",
                                fmi2GetRealStatus(
                                    c,
                                    kind,
                                    if nul { ptr::null_mut() } else { &mut r }
                                )
                            );
                            if r0 == OK {
                                assert!(r.is_finite());
                            }
                            r0
                        }
                        2 => call!(
                            "st",
                            fmi2GetIntegerStatus(
                                c,
                                kind,
                                if nul { ptr::null_mut() } else { &mut int }
                            )
                        ),
                        3 => call!(
                            "st",
                            fmi2GetBooleanStatus(
                                c,
                                kind,
                                if nul { ptr::null_mut() } else { &mut bo }
                            )
                        ),
                        _ => call!(
                            "st",
                            fmi2GetStringStatus(
                                c,
                                kind,
                                if nul { ptr::null_mut() } else { &mut st }
                            )
                        ),
                    };
                }
                23 => {
                    let names: Vec<CString> = (0..n)
                        .map(|_| CString::new(NAMES[b.below(NAMES.len())]).unwrap())
                        .collect();
                    let mut ptrs: Vec<fmi2String> = names.iter().map(|s| s.as_ptr()).collect();
                    if n > 0 && b.below(6) == 0 {
                        ptrs[0] = ptr::null();
                    }
                    let pp = if n > 0 && b.below(8) == 0 {
                        ptr::null()
                    } else {
                        ptrs.as_ptr()
                    };
                    call!(
                        "debug",
                        fmi2SetDebugLogging(c, fmi2Boolean::from(b.bool()), n, pp)
                    );
                }
                24 => {
                    let vrs = [vr(&mut b)];
                    let mut out = [0.0];
                    let order = [1];
                    call!(
                        "dd",
                        fmi2GetDirectionalDerivative(
                            c,
                            vrs.as_ptr(),
                            1,
                            vrs.as_ptr(),
                            1,
                            out.as_ptr(),
                            out.as_mut_ptr()
                        )
                    );
                    call!(
                        "rid",
                        fmi2SetRealInputDerivatives(
                            c,
                            vrs.as_ptr(),
                            1,
                            order.as_ptr(),
                            out.as_ptr()
                        )
                    );
                    call!(
                        "rod",
                        fmi2GetRealOutputDerivatives(
                            c,
                            vrs.as_ptr(),
                            1,
                            order.as_ptr(),
                            out.as_mut_ptr()
                        )
                    );
                }
                25 => {
                    assert_eq!(std::ffi::CStr::from_ptr(fmi2GetVersion()), c"2.0");
                    assert_eq!(std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()), c"default");
                }
                26 => {
                    // Null component everywhere: Error, no crash, nothing logged.
                    let mut x = 0.0;
                    assert_eq!(fmi2DoStep(ptr::null_mut(), 0.0, 0.01, 0), ERROR);
                    assert_eq!(fmi2GetReal(ptr::null_mut(), ptr::null(), 0, &mut x), ERROR);
                    assert_eq!(fmi2Reset(ptr::null_mut()), ERROR);
                    fmi2FreeInstance(ptr::null_mut());
                }
                _ => {
                    // The happy path, so that sequences reach stepping.
                    call!("setup", fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0));
                    call!("enter", fmi2EnterInitializationMode(c));
                    if call!("exit", fmi2ExitInitializationMode(c)) <= WARNING {
                        i.t = 0.0;
                    }
                }
            }
        }
        // A well-behaved end: every state and instance freed (LeakSanitizer
        // reports anything the FMU keeps).
        let c = match insts.first() {
            Some(i) => i.c,
            None => {
                insts.push(Inst {
                    c: instantiate(false),
                    t: 0.0,
                });
                insts[0].c
            }
        };
        for mut st in states {
            fmi2FreeFMUstate(c, &mut st);
            if !st.is_null() {
                // Refused (e.g. Fatal state): free through a fresh instance.
                let d = instantiate(false);
                assert_eq!(fmi2FreeFMUstate(d, &mut st), OK);
                fmi2FreeInstance(d);
            }
        }
        for i in insts {
            fmi2FreeInstance(i.c);
        }
    }
});
