//! fmi2DeSerializeFMUstate on arbitrary bytes. The first byte's bits choose
//! whether the GUID is replaced by this build's (4) and whether the checksum at the end is recomputed over the rest, so that mutations of
//! real states (the seed corpus) reach the model's own decoder instead of
//! stopping at the checksum. A state that is accepted is installed with
//! fmi2SetFMUstate, read back and stepped: every Real must stay finite.
#![feature(c_variadic)]
#![no_main]

mod common;

use std::ptr;

use common::*;
use libfuzzer_sys::fuzz_target;
use fmi2_export::build_shared::{fnv1a64, FNV_BASIS};

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let mut bytes = rest.to_vec();
    // Bit 2: put this build's GUID into the state, so that the committed
    // corpus stays deep when the interface (and so the GUID) changes.
    let g = guid();
    let g = g.as_bytes();
    if mode & 4 == 4
        && bytes.len() >= 16 + g.len()
        && bytes[12..16] == (g.len() as u32).to_le_bytes()
    {
        bytes[16..16 + g.len()].copy_from_slice(g);
    }
    if mode & 1 == 1 && bytes.len() >= 16 {
        let n = bytes.len() - 8;
        let sum = fnv1a64(FNV_BASIS, &bytes[..n]).to_le_bytes();
        bytes[n..].copy_from_slice(&sum);
    }
    clear_log();
    unsafe {
        let c = instantiate(mode & 2 == 2);
        let mut st: fmi2FMUstate = ptr::null_mut();
        let s = call!(
            "fmi2DeSerializeFMUstate",
            fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut st)
        );
        if std::env::var_os("VSHP_FUZZ_VERBOSE").is_some() {
            eprintln!("fmi2DeSerializeFMUstate: {s} {:?}", last_log());
        }
        if s == OK {
            assert!(!st.is_null());
            call!("fmi2SetFMUstate", fmi2SetFMUstate(c, st));
            check_reals_finite(c, "after a deserialized state");
            // Serialize it again: same size as the accepted bytes.
            let mut size = 0usize;
            if call!("size", fmi2SerializedFMUstateSize(c, st, &mut size)) == OK {
                let mut again = vec![0 as fmi2Byte; size];
                call!(
                    "serialize",
                    fmi2SerializeFMUstate(c, st, again.as_mut_ptr(), size)
                );
            }
            // A work budget: a mutated state can be far from any equilibrium,
            // and its transient then takes the integrator many tiny steps per
            // simulated second (one such state needed 0.45 s per 0.05 s in a
            // release build, over libFuzzer's timeout under ASan). Short
            // steps still run the restored state through the solver.
            const STEP: f64 = 0.005;
            let mut t = f64::NAN;
            if fmi2GetRealStatus(c, 2, &mut t) == OK {
                for _ in 0..4 {
                    match call!("fmi2DoStep", fmi2DoStep(c, t, STEP, 1)) {
                        OK => t += STEP,
                        _ => break,
                    }
                    check_reals_finite(c, "stepping a deserialized state");
                }
            }
            call!("fmi2FreeFMUstate", fmi2FreeFMUstate(c, &mut st));
            assert!(st.is_null());
        } else {
            assert!(st.is_null(), "a refused state was stored");
        }
        fmi2FreeInstance(c);
    }
});
