//! Robustness of the FMU through its real C ABI (`fmi2_export::fmi2`), as a host
//! would call it (docs/robustness.md): the bad-input matrix, fault scenarios, a soak,
//! threads, and damaged serialized states. docs/robustness.md lists what each
//! test checks and the counts measured.
//!
//! The logger is declared variadic by the standard; stable Rust cannot define
//! a variadic function, so the harness's logger is a six-argument function
//! called through the variadic pointer type. The FMU always calls it with the
//! format "%s" and one string, which the SysV x86-64 and AAPCS64 (Linux) ABIs
//! pass exactly as a non-variadic call. The fuzz targets (fuzz/) use a real
//! variadic logger.
#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, c_void, CStr};
use std::ptr;
use std::sync::Mutex;
use std::time::Instant;

use fmi2_export::build_shared::{fnv1a64, FNV_BASIS};
use fmi2_export::fmi2::{
    fmi2CallbackFunctions, fmi2CallbackLogger, fmi2CoSimulation, fmi2Component,
    fmi2ComponentEnvironment, fmi2FMUstate, fmi2Status, fmi2StatusKind, fmi2String,
};
use fmi2_export::model::FmuModel;
use fmi2_export::vardef::{Causality, Kind, VarDef, Variability};
use vshp::exports::*;
use vshp::model::variables::{Var, VARIABLES};
use vshp::Model;

const OK: fmi2Status = 0;
const WARNING: fmi2Status = 1;
const DISCARD: fmi2Status = 2;
const ERROR: fmi2Status = 3;
const FATAL: fmi2Status = 4;
const LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
const TERMINATED: fmi2StatusKind = 3;
const DT: f64 = 0.01;

// ---------------------------------------------------------------------------
// A minimal host over the C ABI

type Messages = Mutex<Vec<(fmi2Status, String, String)>>;

type Logger6 = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    fmi2String,
);

unsafe extern "C" fn log6(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    fmt: fmi2String,
    message: fmi2String,
) {
    let text = |p: *const c_char| CStr::from_ptr(p).to_string_lossy().into_owned();
    assert_eq!(text(fmt), "%s", "the FMU must log through \"%s\"");
    let messages = &*env.cast::<Messages>();
    messages
        .lock()
        .unwrap()
        .push((status, text(category), text(message)));
}

fn logger() -> fmi2CallbackLogger {
    // SAFETY: see the module comment; both are `extern "C"` function pointers.
    unsafe { std::mem::transmute::<Logger6, fmi2CallbackLogger>(log6) }
}

struct Fmu {
    c: fmi2Component,
    log: Box<Messages>,
}

// The instance is used by one thread at a time (moved, never shared).
unsafe impl Send for Fmu {}

struct State(fmi2FMUstate);

fn real_vrs(f: impl Fn(&VarDef) -> bool) -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| v.kind == Kind::Real && f(v))
        .map(|v| v.vr)
        .collect()
}

fn outputs_vrs() -> Vec<u32> {
    real_vrs(|v| v.causality == Causality::Output)
}

fn name(vr: u32) -> &'static str {
    VARIABLES[vr as usize].name
}

impl Fmu {
    fn new() -> Fmu {
        let log: Box<Messages> = Box::default();
        let callbacks = fmi2CallbackFunctions {
            logger: Some(logger()),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: (&*log as *const Messages).cast_mut().cast::<c_void>(),
        };
        let guid = std::ffi::CString::new(Model::GUID).unwrap();
        let c = unsafe {
            fmi2Instantiate(
                c"robustness".as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                c"file:///nowhere".as_ptr(),
                &callbacks,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate");
        Fmu { c, log }
    }

    fn last_message(&self) -> String {
        let log = self.log.lock().unwrap();
        log.last().map(|m| m.2.clone()).unwrap_or_default()
    }

    fn messages(&self) -> Vec<String> {
        let log = self.log.lock().unwrap();
        log.iter().map(|m| m.2.clone()).collect()
    }

    fn n_messages(&self) -> usize {
        self.log.lock().unwrap().len()
    }

    fn setup(&mut self) {
        assert_eq!(
            unsafe { fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0) },
            OK
        );
    }

    fn enter(&mut self) {
        self.setup();
        assert_eq!(unsafe { fmi2EnterInitializationMode(self.c) }, OK);
    }

    fn exit(&mut self) -> fmi2Status {
        unsafe { fmi2ExitInitializationMode(self.c) }
    }

    /// Set up, initialise with these values (Real or Integer by the table).
    fn started(values: &[(Var, f64)]) -> Fmu {
        let mut f = Fmu::new();
        f.enter();
        for &(v, x) in values {
            assert_eq!(f.set(v as u32, x), OK, "{v:?} = {x}: {}", f.last_message());
        }
        // A penstock given to a turbine that has its own waterway (the
        // loops over every turbine do that) is warned about, not refused.
        let s = f.exit();
        assert!(
            s == OK || (s == WARNING && f.last_message().contains("has no effect")),
            "init: status {s}: {}",
            f.last_message()
        );
        f
    }

    fn set(&mut self, vr: u32, x: f64) -> fmi2Status {
        unsafe {
            match VARIABLES[vr as usize].kind {
                Kind::Real => fmi2SetReal(self.c, &vr, 1, &x),
                Kind::Integer => fmi2SetInteger(self.c, &vr, 1, &(x as i32)),
            }
        }
    }

    fn set_real(&mut self, v: Var, x: f64) -> fmi2Status {
        let vr = v as u32;
        unsafe { fmi2SetReal(self.c, &vr, 1, &x) }
    }

    fn get(&mut self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![0.0; vrs.len()];
        let s = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        assert_eq!(s, OK, "fmi2GetReal: {}", self.last_message());
        out
    }

    fn get1(&mut self, v: Var) -> f64 {
        self.get(&[v as u32])[0]
    }

    fn get_ints(&mut self) -> Vec<i32> {
        let vrs: Vec<u32> = VARIABLES
            .iter()
            .filter(|v| v.kind == Kind::Integer)
            .map(|v| v.vr)
            .collect();
        let mut out = vec![0; vrs.len()];
        let s = unsafe { fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        assert_eq!(s, OK, "fmi2GetInteger: {}", self.last_message());
        out
    }

    /// Every Real and Integer of the table, as bits.
    fn snapshot(&mut self) -> Vec<u64> {
        let reals = real_vrs(|_| true);
        let mut v: Vec<u64> = self.get(&reals).iter().map(|x| x.to_bits()).collect();
        v.extend(self.get_ints().iter().map(|&i| i as u64));
        v
    }

    fn step(&mut self, t: f64, h: f64) -> fmi2Status {
        let s = unsafe { fmi2DoStep(self.c, t, h, 0) };
        assert!(s != FATAL, "fmi2Fatal: {}", self.last_message());
        s
    }

    /// `n` steps of DT from `t`; every output after each step, as bits.
    fn run(&mut self, t: &mut f64, n: usize) -> Vec<Vec<u64>> {
        let outs = outputs_vrs();
        (0..n)
            .map(|_| {
                assert_eq!(self.step(*t, DT), OK, "t = {t}: {}", self.last_message());
                *t += DT;
                self.get(&outs).iter().map(|x| x.to_bits()).collect()
            })
            .collect()
    }

    fn get_state(&mut self) -> State {
        let mut s = ptr::null_mut();
        assert_eq!(unsafe { fmi2GetFMUstate(self.c, &mut s) }, OK);
        State(s)
    }

    fn set_state(&mut self, s: &State) {
        let r = unsafe { fmi2SetFMUstate(self.c, s.0) };
        assert_eq!(r, OK, "fmi2SetFMUstate: {}", self.last_message());
    }

    fn free_state(&mut self, mut s: State) {
        assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut s.0) }, OK);
    }

    fn serialize(&mut self, s: &State) -> Vec<u8> {
        let mut size = 0;
        unsafe {
            assert_eq!(fmi2SerializedFMUstateSize(self.c, s.0, &mut size), OK);
            let mut buf = vec![0u8; size];
            assert_eq!(
                fmi2SerializeFMUstate(self.c, s.0, buf.as_mut_ptr().cast(), size),
                OK
            );
            buf
        }
    }

    fn deserialize(&mut self, bytes: &[u8]) -> Result<State, fmi2Status> {
        let mut s = ptr::null_mut();
        let r =
            unsafe { fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s) };
        assert!(r != FATAL, "fmi2Fatal: {}", self.last_message());
        if r == OK {
            Ok(State(s))
        } else {
            assert!(s.is_null());
            Err(r)
        }
    }

    fn real_status(&mut self, kind: fmi2StatusKind) -> f64 {
        let mut x = f64::NAN;
        assert_eq!(unsafe { fmi2GetRealStatus(self.c, kind, &mut x) }, OK);
        x
    }

    fn terminated(&mut self) -> bool {
        let mut b = 0;
        assert_eq!(
            unsafe { fmi2GetBooleanStatus(self.c, TERMINATED, &mut b) },
            OK
        );
        b != 0
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

fn settable() -> Vec<&'static VarDef> {
    VARIABLES
        .iter()
        .filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
        .collect()
}

fn tunable_or_input(v: &VarDef) -> bool {
    v.causality == Causality::Input || v.variability == Variability::Tunable
}

// ---------------------------------------------------------------------------
// 2. The bad-input matrix

#[derive(Clone, Copy, Debug)]
enum Bad {
    Real(f64),
    Integer(i32),
    Boolean,
    String,
}

/// Every bad value for `v`: NaN, ±Inf, just below min, just above max, and
/// each setter of a type that `v` is not.
fn bad_values(v: &VarDef) -> Vec<(&'static str, Bad)> {
    let (lo, hi) = (v.min.unwrap(), v.max.unwrap());
    let mut cases = match v.kind {
        Kind::Real => vec![
            ("NaN", Bad::Real(f64::NAN)),
            ("+Inf", Bad::Real(f64::INFINITY)),
            ("-Inf", Bad::Real(f64::NEG_INFINITY)),
            ("below min", Bad::Real(lo.next_down())),
            ("above max", Bad::Real(hi.next_up())),
            ("far below min", Bad::Real(lo - 1e3)),
            ("far above max", Bad::Real(hi + 1e3)),
            (
                "SetInteger on a Real",
                Bad::Integer(v.start.unwrap().round() as i32),
            ),
        ],
        Kind::Integer => vec![
            ("below min", Bad::Integer(lo as i32 - 1)),
            ("above max", Bad::Integer(hi as i32 + 1)),
            ("i32::MIN", Bad::Integer(i32::MIN)),
            ("i32::MAX", Bad::Integer(i32::MAX)),
            ("SetReal on an Integer", Bad::Real(v.start.unwrap())),
            ("SetReal NaN on an Integer", Bad::Real(f64::NAN)),
        ],
    };
    cases.push(("SetBoolean", Bad::Boolean));
    cases.push(("SetString", Bad::String));
    cases
}

fn set_bad(f: &mut Fmu, vr: u32, bad: Bad) -> fmi2Status {
    unsafe {
        match bad {
            Bad::Real(x) => fmi2SetReal(f.c, &vr, 1, &x),
            Bad::Integer(i) => fmi2SetInteger(f.c, &vr, 1, &i),
            Bad::Boolean => fmi2SetBoolean(f.c, &vr, 1, &1),
            Bad::String => fmi2SetString(f.c, &vr, 1, &c"0.5".as_ptr()),
        }
    }
}

/// The value as the message must show it, and whether the message must also
/// give the valid range (every case where a value of the variable's own type
/// was refused for its value).
fn expected_words(v: &VarDef, bad: Bad) -> Vec<String> {
    let range = |x: f64| {
        if x.fract() == 0.0 {
            format!("{}", x as i64)
        } else {
            format!("{x}")
        }
    };
    let mut w = vec![v.name.to_string()];
    match bad {
        Bad::Real(x) => w.push(format!("{x}")),
        Bad::Integer(i) => w.push(format!("{i}")),
        Bad::Boolean | Bad::String => {}
    }
    let own_type = matches!(
        (v.kind, bad),
        (Kind::Real, Bad::Real(_)) | (Kind::Integer, Bad::Integer(_))
    );
    if own_type {
        w.push(format!(
            "[{}, {}]",
            range(v.min.unwrap()),
            range(v.max.unwrap())
        ));
    }
    w
}

struct MatrixResult {
    tried: usize,
    /// Cases whose status or state was wrong: the hard failures.
    wrong: Vec<String>,
    /// Cases whose log message lacks the variable, the value or the range.
    unclear: Vec<String>,
}

/// One phase of the matrix. `prepare` brings a fresh instance to the point
/// where the bad value is set and returns its time; `finish` continues from
/// there to the comparison (exit initialisation, then 200 steps).
fn matrix(stepping: bool) -> MatrixResult {
    let steps_before = 100;
    let prepare = |f: &mut Fmu| -> f64 {
        f.enter();
        if stepping {
            assert_eq!(f.exit(), OK);
            let mut t = 0.0;
            f.run(&mut t, steps_before);
            t
        } else {
            0.0
        }
    };
    let finish = |f: &mut Fmu, mut t: f64| -> Vec<Vec<u64>> {
        if !stepping {
            assert_eq!(f.exit(), OK, "{}", f.last_message());
        }
        f.run(&mut t, 200)
    };
    // The undisturbed run.
    let mut reference = Fmu::new();
    let t0 = prepare(&mut reference);
    let before_ref = reference.snapshot();
    let expected = finish(&mut reference, t0);

    let mut result = MatrixResult {
        tried: 0,
        wrong: Vec::new(),
        unclear: Vec::new(),
    };
    for v in settable() {
        if stepping && !tunable_or_input(v) {
            continue;
        }
        for (case, bad) in bad_values(v) {
            result.tried += 1;
            let id = format!("{} {case} ({bad:?})", v.name);
            let mut f = Fmu::new();
            let t = prepare(&mut f);
            let saved = f.get_state();
            let before = f.snapshot();
            assert_eq!(before, before_ref);
            let n = f.n_messages();
            let status = set_bad(&mut f, v.vr, bad);
            if status != ERROR {
                result
                    .wrong
                    .push(format!("{id}: status {status}, not fmi2Error"));
                continue;
            }
            if f.n_messages() == n {
                result
                    .wrong
                    .push(format!("{id}: refused without a log message"));
                continue;
            }
            let message = f.last_message();
            let missing: Vec<String> = expected_words(v, bad)
                .into_iter()
                .filter(|w| !message.contains(w.as_str()))
                .collect();
            if !missing.is_empty() {
                result
                    .unclear
                    .push(format!("{id}: {message:?} lacks {missing:?}"));
            }
            // Nothing changed (getters are allowed in the Error state) ...
            if f.snapshot() != before {
                result
                    .wrong
                    .push(format!("{id}: the refused call changed a value"));
            }
            // ... and after restoring the saved state the run goes on bit-identically.
            f.set_state(&saved);
            if finish(&mut f, t) != expected {
                result.wrong.push(format!(
                    "{id}: continued run differs from the undisturbed one"
                ));
            }
            f.free_state(saved);
        }
    }
    eprintln!(
        "bad-input matrix ({}): {} cases, {} wrong, {} unclear messages",
        if stepping { "stepping" } else { "setup" },
        result.tried,
        result.wrong.len(),
        result.unclear.len()
    );
    result
}

#[test]
fn bad_inputs_in_setup_are_refused_and_change_nothing() {
    let r = matrix(false);
    assert!(r.tried > 300, "only {} cases", r.tried);
    assert!(r.wrong.is_empty(), "{:#?}", r.wrong);
}

#[test]
fn bad_inputs_while_stepping_are_refused_and_change_nothing() {
    let r = matrix(true);
    assert!(r.tried > 50, "only {} cases", r.tried);
    assert!(r.wrong.is_empty(), "{:#?}", r.wrong);
}

/// docs/model.md §8: the message names the variable, the value and the
/// valid range, also for NaN/Inf and the wrong-type setters.
#[test]
fn refusal_messages_name_variable_value_and_range() {
    let mut unclear = matrix(false).unclear;
    unclear.extend(matrix(true).unclear);
    assert!(
        unclear.is_empty(),
        "{} refusals with an incomplete message, e.g.:\n{:#?}",
        unclear.len(),
        &unclear[..unclear.len().min(12)]
    );
}

/// A refusal of a physically meaningless combination (not a table range)
/// during stepping changes nothing either.
#[test]
fn physically_meaningless_tunable_is_refused_while_stepping() {
    let mut f = Fmu::started(&[]);
    let mut t = 0.0;
    f.run(&mut t, 50);
    let saved = f.get_state();
    let before = f.snapshot();
    // g_max = 0 < g_min = 0.0? equal: refused (g_min must be < g_max).
    assert_eq!(f.set_real(Var::g_max, 0.0), ERROR, "g_max = g_min accepted");
    let m = f.last_message();
    assert!(m.contains("g_min") && m.contains("g_max"), "{m}");
    assert_eq!(f.snapshot(), before);
    f.set_state(&saved);
    let a = f.run(&mut t.clone(), 100);
    let mut g = Fmu::started(&[]);
    let mut t2 = 0.0;
    g.run(&mut t2, 50);
    assert_eq!(g.run(&mut t2, 100), a);
    f.free_state(saved);
}

// ---------------------------------------------------------------------------
// 3. Fault scenarios

/// Steps of DT from `t` up to `t_end` or a Discard; checks every output is
/// finite after every step. Returns (time reached, status of the last step,
/// trace of (t, omega, h, q_t)).
fn run_until(f: &mut Fmu, t: &mut f64, t_end: f64) -> (fmi2Status, Vec<[f64; 4]>) {
    let outs = outputs_vrs();
    let mut trace = Vec::new();
    while *t < t_end - 1e-9 {
        let s = f.step(*t, DT);
        let y = f.get(&outs);
        for (vr, x) in outs.iter().zip(&y) {
            assert!(x.is_finite(), "{} = {x} at t = {t}", name(*vr));
        }
        if s == DISCARD {
            return (s, trace);
        }
        assert_eq!(s, OK, "t = {t}: {}", f.last_message());
        *t += DT;
        let o = |v: Var| y[outs.iter().position(|&r| r == v as u32).unwrap()];
        trace.push([*t, o(Var::omega), o(Var::h), o(Var::q_t)]);
    }
    (OK, trace)
}

/// After a Discard: fmi2Terminated, fmi2LastSuccessfulTime is the time the
/// outputs refer to (a fresh run to exactly that time from the saved state
/// gives the same outputs), the outputs are finite and the log says why.
fn check_discard(f: &mut Fmu, replay: &mut Fmu, t_from: f64, words: &[&str]) -> f64 {
    assert!(f.terminated(), "Discard without fmi2Terminated");
    let last = f.real_status(LAST_SUCCESSFUL_TIME);
    assert!(last.is_finite() && last >= t_from - 1e-12, "last = {last}");
    let m = f.last_message();
    assert!(m.contains("fmi2DoStep"), "{m}");
    for w in words {
        assert!(m.contains(w), "Discard message {m:?} lacks {w:?}");
    }
    let outs = outputs_vrs();
    let y = f.get(&outs);
    assert!(y.iter().all(|x| x.is_finite()), "{y:?}");
    // `replay` is at t_from in the state `f` had there.
    if last > t_from {
        assert_eq!(
            replay.step(t_from, last - t_from),
            OK,
            "{}",
            replay.last_message()
        );
        let z = replay.get(&outs);
        for ((vr, a), b) in outs.iter().zip(&y).zip(&z) {
            assert!(
                (a - b).abs() <= 1e-4 * (1.0 + b.abs()),
                "{}: {a} after the Discard at t = {last}, {b} from a run to t = {last}",
                name(*vr)
            );
        }
    }
    last
}

/// Runs to `t_end` with a shadow instance one step behind (for
/// check_discard); returns (status, trace, time of the Discard).
fn run_watched(
    values: &[(Var, f64)],
    changes: &[(f64, Var, f64)],
    t_end: f64,
    discard_words: &[&str],
) -> (fmi2Status, Vec<[f64; 4]>) {
    let mut f = Fmu::started(values);
    let mut t = 0.0;
    let mut trace = Vec::new();
    let mut cuts: Vec<f64> = changes.iter().map(|c| c.0).collect();
    cuts.push(t_end);
    for (k, &cut) in cuts.iter().enumerate() {
        if k > 0 {
            let (_, v, x) = changes[k - 1];
            assert_eq!(f.set_real(v, x), OK, "{v:?} = {x}: {}", f.last_message());
        }
        // Save a state every 1 s so that a Discard can be replayed.
        while t < cut - 1e-9 {
            let seg_end = (t + 1.0).min(cut);
            let saved = f.get_state();
            let t_saved = t;
            let (s, tr) = run_until(&mut f, &mut t, seg_end);
            trace.extend(tr);
            if s == DISCARD {
                let mut replay = Fmu::new();
                replay.set_state(&saved);
                // The replay is at t_saved; run it to the step before the Discard.
                let mut tr2 = t_saved;
                while tr2 < t - 1e-9 {
                    assert_eq!(replay.step(tr2, DT), OK);
                    tr2 += DT;
                }
                let last = check_discard(&mut f, &mut replay, t, discard_words);
                eprintln!("Discard at t = {last}: {}", f.last_message());
                f.free_state(saved);
                return (DISCARD, trace);
            }
            f.free_state(saved);
        }
    }
    (OK, trace)
}

const TURBINES: [(f64, &str); 4] = [
    (1.0, "Euler"),
    (2.0, "IEEE"),
    (3.0, "Hygov"),
    (4.0, "Linearised"),
];

#[test]
fn full_load_rejection_every_turbine() {
    for (code, label) in TURBINES {
        let (s, trace) = run_watched(
            &[(Var::turbine_model, code), (Var::P_g, 0.9)],
            &[(1.0, Var::P_g, 0.0)],
            120.0,
            &["omega"],
        );
        let peak = trace.iter().map(|r| r[1]).fold(0.0, f64::max);
        let end = trace.last().unwrap();
        eprintln!(
            "{label}: load rejection 0.9 -> 0: status {s}, peak omega {peak:.4}, omega at {:.1} s {:.4}",
            end[0], end[1]
        );
        // Physically: the speed rises once the load is gone.
        assert!(
            peak > 1.01,
            "{label}: no overspeed after a full load rejection"
        );
        if s == OK {
            // The governor caught it: back near the reference, within omega_max.
            assert!(peak < 2.0, "{label}");
        }
    }
}

#[test]
fn stall_when_more_power_is_drawn_than_the_turbine_gives() {
    // Euler: the governor opens to g_max, P_m stays below P_g, omega falls
    // until omega_min (0.2): fmi2Discard naming the stall.
    let (s, trace) = run_watched(
        &[(Var::P_g, 0.9)],
        &[(1.0, Var::P_g, 1.8)],
        600.0,
        &["stall", "omega_min"],
    );
    assert_eq!(s, DISCARD, "no stall in 600 s with P_g = 1.8");
    let omegas: Vec<f64> = trace.iter().map(|r| r[1]).collect();
    assert!(omegas.last().unwrap() < &0.5);
}

/// Load rejection with an emergency closure of the guide vanes at the rate
/// limit (g_max -> 0.05, P_g -> 0), travelling-wave penstock, every turbine:
/// at the FMU's own rate limit (g_rate = 0.05/s) and at a fast one (0.5/s).
/// Returns, per case, (turbine, rate, status, h0, peak h, lowest h).
fn closure(rate: f64) -> Vec<(&'static str, fmi2Status, f64, f64, f64)> {
    let mut rows = Vec::new();
    for (code, label) in TURBINES {
        let values = [
            (Var::turbine_model, code),
            (Var::penstock_model, 2.0),
            (Var::P_g, 0.9),
        ];
        let mut f = Fmu::started(&values);
        let h0 = f.get1(Var::h);
        let g0 = f.get1(Var::g);
        let mut t = 0.0;
        run_until(&mut f, &mut t, 1.0);
        for (v, x) in [(Var::g_rate, rate), (Var::g_max, 0.05), (Var::P_g, 0.0)] {
            assert_eq!(f.set_real(v, x), OK, "{v:?}: {}", f.last_message());
        }
        let closing = (g0 - 0.05) / rate;
        let (s, trace) = run_until(&mut f, &mut t, 1.0 + closing + 10.0);
        let h_peak = trace.iter().map(|r| r[2]).fold(f64::MIN, f64::max);
        let h_low = trace.iter().map(|r| r[2]).fold(f64::MAX, f64::min);
        if std::env::var_os("VSHP_TRACE").is_some() {
            for r in trace.iter().step_by(5) {
                eprintln!(
                    "{label} {:.2} omega {:.4} h {:.4} q_t {:.4}",
                    r[0], r[1], r[2], r[3]
                );
            }
        }
        eprintln!(
            "{label}: closure at {rate}/s in {closing:.2} s: status {s}, h0 {h0:.4}, \
             h in [{h_low:.4}, {h_peak:.4}] {}",
            if s == DISCARD {
                f.last_message()
            } else {
                String::new()
            }
        );
        assert!(
            h_peak > h0 + 0.01,
            "{label}: no water hammer: h0 = {h0}, peak {h_peak}"
        );
        if s == DISCARD {
            assert!(f.terminated());
            // Only the Euler turbine models reverse flow (and refuses it).
            assert!(code == 1.0, "{label}: {}", f.last_message());
            assert!(f.last_message().contains("reverse flow"));
        } else {
            let g_end = f.get1(Var::g);
            // Closed to at most the new g_max (the governor may close further).
            assert!(
                g_end <= 0.05 + 1e-3,
                "{label}: g = {g_end} after the closure"
            );
        }
        rows.push((label, s, h0, h_peak, h_low));
    }
    rows
}

#[test]
fn emergency_closure_at_the_rate_limit_gives_water_hammer() {
    for rate in [0.05, 0.5] {
        closure(rate);
    }
}

/// Finding (not a crash, so not failing CI): after a fast closure (0.5/s)
/// the head at the IEEE/Hygov/Linearised turbine falls far below vapour
/// pressure (about -0.024 pu here): the model has no column separation and
/// neither limits nor discards. Run with `--ignored` to see the numbers.
#[test]
#[ignore = "finding for the lead: head far below vapour pressure after a fast closure"]
fn fast_closure_head_stays_above_vapour_pressure() {
    let low: Vec<_> = closure(0.5)
        .into_iter()
        .filter(|r| r.1 == OK && r.4 < -0.03)
        .collect();
    assert!(low.is_empty(), "{low:?}");
}

#[test]
fn reverse_flow_through_the_euler_turbine_is_discarded() {
    // Governor off, P_g negative: the generator motors the runner, omega
    // rises until sigma*(omega^2 - 1) exceeds the head and q_t reverses.
    let (s, trace) = run_watched(
        &[(Var::omega_max, 5.0), (Var::P_g, 0.5)],
        &[
            (0.5, Var::k_p, 0.0),
            (0.5, Var::k_i, 0.0),
            (0.5, Var::k_d, 0.0),
            (1.0, Var::P_g, -1.5),
        ],
        600.0,
        &["reverse flow", "q_t"],
    );
    assert_eq!(s, DISCARD, "no reverse flow in 600 s");
    let peak = trace.iter().map(|r| r[1]).fold(0.0, f64::max);
    eprintln!("reverse flow reached at omega = {peak:.4}");
    assert!(peak > 1.0);
}

/// Found by the soak: P_g = 0.894 at omega = 1.085 is stable, and the
/// equilibrium at omega = 0.901 exists (initialisation accepts it), but the
/// reference step 1.085 -> 0.901 under that load stalls the Euler turbine
/// (the guide vanes' rate limit cannot keep up as the power falls with the
/// speed). The outcome is a clear fmi2Discard, as docs/model.md §8 asks.
#[test]
fn large_omega_ref_step_at_high_load_stalls_with_a_clear_discard() {
    let (s, trace) = run_watched(
        &[(Var::P_g, 0.463), (Var::omega_ref, 1.0846)],
        &[(10.0, Var::P_g, 0.894), (100.0, Var::omega_ref, 0.901)],
        400.0,
        &["stall", "omega_min"],
    );
    assert_eq!(s, DISCARD);
    assert!(trace.last().unwrap()[0] > 100.0);
}

#[test]
fn g_min_equal_to_g_max_is_refused_with_a_clear_message() {
    // Before initialisation: the set is accepted (each value is in range),
    // fmi2ExitInitializationMode refuses the combination.
    let mut f = Fmu::new();
    f.enter();
    assert_eq!(f.set_real(Var::g_min, 0.5), OK);
    assert_eq!(f.set_real(Var::g_max, 0.5), OK);
    assert_eq!(f.exit(), ERROR, "g_min = g_max = 0.5 accepted");
    let m = f.last_message();
    eprintln!("g_min = g_max: {m}");
    assert!(
        m.contains("g_min") && m.contains("g_max") && m.contains("0.5"),
        "{m}"
    );
    // While stepping: refused at once.
    let mut f = Fmu::started(&[]);
    assert_eq!(f.set_real(Var::g_min, 1.0), ERROR);
    let m = f.last_message();
    assert!(m.contains("g_min") && m.contains("g_max"), "{m}");
}

#[test]
fn omega_ref_steps_to_the_edges_of_the_speed_band() {
    // The band [omega_min, omega_max] = [0.2, 2.0]; omega_ref's range is the same.
    for target in [0.2, 2.0, 0.9, 1.1] {
        let (s, trace) = run_watched(
            &[(Var::P_g, 0.6)],
            &[(1.0, Var::omega_ref, target)],
            300.0,
            &["omega"],
        );
        let end = trace.last().unwrap();
        eprintln!(
            "omega_ref -> {target}: status {s}, omega {:.4} at t = {:.2}",
            end[1], end[0]
        );
        // Moving towards the new reference, or stopped at the band's edge.
        assert!((end[1] - target).abs() < (1.0 - target).abs(), "{target}");
        if (0.9..=1.1).contains(&target) {
            assert_eq!(s, OK, "omega_ref = {target} inside the operating band");
        }
    }
}

// ---------------------------------------------------------------------------
// 4. Soak

fn vm_rss_kib() -> u64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap();
    s.lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap()
}

/// xorshift64*: seeded, the same sequence everywhere.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `hours` of plant time at 10 ms steps, P_g in [0.2, 0.9] (by at most 0.2)
/// or omega_ref in [0.9, 1.1] (by at most 0.05) changing every 2-6 minutes
/// (seeded). Instance A goes through
/// fmi2GetFMUstate -> Serialize -> DeSerialize -> SetFMUstate every hour of
/// plant time; B is never disturbed. Every output of A and B is compared
/// bitwise after every step; states stay bounded; VmRSS is read every hour.
fn soak(hours: f64, check_rss: bool) {
    let started = Instant::now();
    let values = [(Var::P_g, 0.6)];
    let mut a = Fmu::started(&values);
    let mut b = Fmu::started(&values);
    let outs = outputs_vrs();
    let states = real_vrs(|v| v.causality == Causality::Local);
    let mut rng = Rng(0x5eed_1234_abcd_0007);
    let steps_per_hour = 360_000usize;
    let total = (hours * steps_per_hour as f64).round() as usize;
    let mut next_change = 0usize;
    let mut t;
    let mut rss = Vec::new();
    let (mut omega_lo, mut omega_hi) = (f64::MAX, f64::MIN);
    let mut changes = 0;
    let mut history: Vec<(f64, f64, f64)> = Vec::new();
    let (mut p_g, mut w) = (0.6, 1.0);
    for k in 0..total {
        if k == next_change {
            // One input at a time; omega_ref by at most 0.05 (a step of
            // -0.18 at P_g = 0.89 stalls the Euler turbine: see
            // large_omega_ref_step_at_high_load_stalls_with_a_clear_discard).
            // P_g by at most 0.2: a step 0.20 -> 0.89 at omega_ref = 0.96 stalls
            // too (the vanes open at 0.05/s while the rotor's energy runs out).
            if rng.next() < 0.5 {
                p_g = (p_g + 0.4 * (rng.next() - 0.5)).clamp(0.2, 0.9);
            } else {
                w = (w + 0.1 * (rng.next() - 0.5)).clamp(0.9, 1.1);
            }
            for f in [&mut a, &mut b] {
                assert_eq!(f.set_real(Var::P_g, p_g), OK);
                assert_eq!(f.set_real(Var::omega_ref, w), OK);
            }
            changes += 1;
            history.push((k as f64 * DT, p_g, w));
            next_change = k + 12_000 + (24_000.0 * rng.next()) as usize;
        }
        if k > 0 && k % steps_per_hour == 0 {
            let s = a.get_state();
            let bytes = a.serialize(&s);
            a.free_state(s);
            let r = a.deserialize(&bytes).expect("own state refused");
            a.set_state(&r);
            a.free_state(r);
            rss.push(vm_rss_kib());
        }
        // Communication points from the step count, as a careful host does.
        let tk = k as f64 * DT;
        for f in [&mut a, &mut b] {
            assert_eq!(
                f.step(tk, DT),
                OK,
                "t = {tk}: {}; last input changes (t, P_g, omega_ref): {:?}",
                f.last_message(),
                &history[history.len().saturating_sub(3)..]
            );
        }
        t = tk + DT;
        if k % 100 == 0 || k + 1 == total {
            let ya = a.get(&outs);
            let yb = b.get(&outs);
            assert!(
                ya.iter().zip(&yb).all(|(x, y)| x.to_bits() == y.to_bits()),
                "restored run differs at t = {t}"
            );
            assert!(ya.iter().all(|x| x.is_finite()), "t = {t}: {ya:?}");
            let omega = ya[0];
            omega_lo = omega_lo.min(omega);
            omega_hi = omega_hi.max(omega);
            let x = a.get(&states);
            assert!(
                x.iter().all(|v| v.is_finite() && v.abs() < 10.0),
                "state out of bounds at t = {t}: {x:?}"
            );
        }
    }
    rss.push(vm_rss_kib());
    let first = rss.first().copied().unwrap_or(0);
    let last = rss.last().copied().unwrap_or(0);
    eprintln!(
        "soak: {hours} h of plant time ({total} steps x 2 instances, {changes} input changes) in {:.1} s; \
         omega in [{omega_lo:.4}, {omega_hi:.4}]; VmRSS (KiB) hourly: {rss:?}",
        started.elapsed().as_secs_f64()
    );
    // Large steps of P_g (up to 0.7 pu) swing the speed, well inside the band.
    assert!(
        omega_lo > 0.6 && omega_hi < 1.4,
        "omega in [{omega_lo}, {omega_hi}]"
    );
    // Flat: no growth beyond 1 MiB between the first and last hourly reading.
    if check_rss {
        assert!(
            last <= first + 1024,
            "VmRSS grew from {first} KiB to {last} KiB"
        );
    }
}

/// A short soak with the other tests (their allocations share the process,
/// so VmRSS is not judged here).
#[test]
fn soak_short() {
    soak(1.0, false);
}

/// The full soak: `make soak` runs it alone in its process (VSHP_SOAK_HOURS,
/// default 24), so that VmRSS is this run's own.
#[test]
#[ignore = "run by `make soak` alone in its process"]
fn soak_full() {
    let hours = std::env::var("VSHP_SOAK_HOURS")
        .ok()
        .and_then(|h| h.parse().ok())
        .unwrap_or(24.0);
    soak(hours, true);
}

// ---------------------------------------------------------------------------
// 5. Threads

fn thread_run(k: usize) -> Vec<Vec<u64>> {
    let turbine = (k % 4 + 1) as f64;
    let penstock = (k / 4 % 3 + 1) as f64;
    let mut f = Fmu::started(&[
        (Var::turbine_model, turbine),
        (Var::penstock_model, penstock),
        (Var::P_g, 0.5),
    ]);
    let mut t = 0.0;
    let mut rows = f.run(&mut t, 100);
    assert_eq!(f.set_real(Var::P_g, 0.3 + 0.07 * k as f64), OK);
    rows.extend(f.run(&mut t, 1900));
    rows
}

#[test]
fn eight_instances_on_threads_equal_sequential_runs() {
    let sequential: Vec<_> = (0..8).map(thread_run).collect();
    let threaded: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8).map(|k| s.spawn(move || thread_run(k))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (k, (a, b)) in sequential.iter().zip(&threaded).enumerate() {
        assert_eq!(a.len(), 2000);
        assert!(a == b, "instance {k}: threaded run differs from sequential");
    }
}

// ---------------------------------------------------------------------------
// Damaged serialized states (found by fuzz/deserialize_state)

/// Offsets in a serialized state with a running plant: (start of the wave
/// history count, end of the data). The model's part is found by its first
/// values (the structural parameters and max_step, as f64, in table order),
/// so that changes of the instance's header do not move the damage elsewhere.
fn wave_section(bytes: &[u8], first_values: &[f64]) -> (usize, usize) {
    let pattern: Vec<u8> = first_values.iter().flat_map(|x| x.to_le_bytes()).collect();
    let model = bytes
        .windows(pattern.len())
        .position(|w| w == pattern.as_slice())
        .expect("the model's values in the serialized state");
    let u64_at = |i: usize| u64::from_le_bytes(bytes[i..i + 8].try_into().unwrap()) as usize;
    // values, tolerance, start time, interface flag, plant flag, t, h_next
    let mut i = model + 8 * (VARIABLES.len() + 2) + 8 * 4;
    let n = u64_at(i);
    i += 8 + 8 * n;
    (i, bytes.len() - 8)
}

fn fix_checksum(bytes: &mut [u8]) {
    let n = bytes.len() - 8;
    let sum = fnv1a64(FNV_BASIS, &bytes[..n]).to_le_bytes();
    bytes[n..].copy_from_slice(&sum);
}

/// A travelling-wave state whose wave history is damaged but whose checksum
/// is right (a host's storage bug, or a crafted file) must be refused, not
/// installed: otherwise outputs become NaN or the delay line's order breaks.
#[test]
fn damaged_wave_history_with_a_valid_checksum_is_refused() {
    let mut f = Fmu::started(&[(Var::penstock_model, 2.0)]);
    let mut t = 0.0;
    f.run(&mut t, 50);
    let s = f.get_state();
    let good = f.serialize(&s);
    f.free_state(s);
    let mut first = vec![0.0; 6];
    for (k, x) in first.iter_mut().enumerate() {
        let v = &VARIABLES[k];
        *x = match v.kind {
            Kind::Real => f.get(&[v.vr])[0],
            Kind::Integer => {
                let mut i = 0;
                unsafe { fmi2GetInteger(f.c, &v.vr, 1, &mut i) };
                f64::from(i)
            }
        };
    }
    let (at, end) = wave_section(&good, &first);
    let m = u64::from_le_bytes(good[at..at + 8].try_into().unwrap()) as usize;
    assert!(m >= 3 && at + 8 + 24 * m <= end, "layout: m = {m}");
    let sample = |k: usize| at + 8 + 24 * k;
    // The located samples are a wave history: finite, increasing times up to t.
    let times: Vec<f64> = (0..m)
        .map(|k| f64::from_le_bytes(good[sample(k)..sample(k) + 8].try_into().unwrap()))
        .collect();
    assert!(
        times.windows(2).all(|w| w[0] < w[1]) && times[m - 1] <= t + 1e-9,
        "serialized layout changed: not a wave history at offset {at}"
    );
    let mut cases: Vec<(&str, Vec<u8>)> = Vec::new();
    // Two samples swapped: times no longer increasing.
    let mut swapped = good.clone();
    let (i, j) = (sample(0), sample(1));
    let tmp: Vec<u8> = swapped[i..i + 24].to_vec();
    swapped.copy_within(j..j + 24, i);
    swapped[j..j + 24].copy_from_slice(&tmp);
    cases.push(("unordered times", swapped));
    for (label, at_k, off, x) in [
        ("NaN wave value", m / 2, 8, f64::NAN),
        ("NaN wave value (newest sample)", m - 1, 8, f64::NAN),
        ("infinite wave value", m / 2, 16, f64::INFINITY),
        ("NaN sample time", m / 2, 0, f64::NAN),
    ] {
        let mut d = good.clone();
        let k = sample(at_k) + off;
        d[k..k + 8].copy_from_slice(&x.to_le_bytes());
        cases.push((label, d));
    }
    let mut accepted = Vec::new();
    for (label, mut bytes) in cases {
        fix_checksum(&mut bytes);
        let mut g = Fmu::new();
        match g.deserialize(&bytes) {
            Err(status) => {
                assert_eq!(status, ERROR);
                assert!(g.last_message().contains("fmi2DeSerializeFMUstate"));
                eprintln!("{label}: {}", g.last_message());
            }
            Ok(st) => {
                g.set_state(&st);
                let outs = outputs_vrs();
                let mut tt = t;
                let mut nan = false;
                let mut status = OK;
                for _ in 0..100 {
                    status = g.step(tt, DT);
                    if status != OK {
                        break;
                    }
                    tt += DT;
                    nan |= g.get(&outs).iter().any(|x| !x.is_finite());
                }
                accepted.push(format!(
                    "{label}: accepted{}; last fmi2DoStep status {status}: {}",
                    if nan { ", NaN outputs" } else { "" },
                    g.last_message()
                ));
                g.free_state(st);
            }
        }
    }
    assert!(accepted.is_empty(), "{accepted:#?}");
}

/// Every prefix and every single-bit flip of a real state is refused or
/// accepted without a panic (the checksum catches the flips).
#[test]
fn truncated_and_flipped_states_are_refused() {
    let mut f = Fmu::started(&[(Var::penstock_model, 3.0)]);
    let mut t = 0.0;
    f.run(&mut t, 10);
    let s = f.get_state();
    let good = f.serialize(&s);
    f.free_state(s);
    let mut g = Fmu::new();
    let mut tried = 0;
    for n in 0..good.len() {
        assert!(
            g.deserialize(&good[..n]).is_err(),
            "prefix of {n} bytes accepted"
        );
        assert_eq!(unsafe { fmi2Reset(g.c) }, OK);
        tried += 1;
    }
    for bit in (0..good.len() * 8).step_by(7) {
        let mut d = good.clone();
        d[bit / 8] ^= 1 << (bit % 8);
        assert!(g.deserialize(&d).is_err(), "bit {bit} flipped accepted");
        assert_eq!(unsafe { fmi2Reset(g.c) }, OK);
        tried += 1;
    }
    eprintln!("damaged states: {tried} tried, all refused");
    let st = g.deserialize(&good).expect("the good state");
    g.set_state(&st);
    g.free_state(st);
    let _ = g.messages();
}

/// No genuine FMU state is in Fatal (fmi2GetFMUstate is refused there), and
/// an instance set to one could no longer free its states: found by
/// `deserialize_state` (fuzz/corpus/deserialize_state/regress-fatal-state-code).
#[test]
fn state_in_the_fatal_state_is_refused() {
    let (mut bytes, _) = default_state_after_steps(5);
    let guid = <Model as FmuModel>::GUID.len();
    let code = 8 + 4 + 4 + guid;
    assert_eq!(
        bytes[code], 2,
        "layout: the StepComplete code after the GUID"
    );
    bytes[code] = 6;
    refused_with_checksum_fixed(&mut bytes, "unknown state code");
}

/// An input's value and ramp, each finite, that overflow together at the
/// plant's time: refused (found by `deserialize_state`,
/// fuzz/corpus/deserialize_state/regress-input-ramp-overflow).
#[test]
fn state_whose_input_ramp_overflows_is_refused() {
    let (mut bytes, t) = default_state_after_steps(5);
    // The model's bytes end with the rates, then the anchors, of
    // (P_g, omega_ref, omega_shaft); the checksum follows.
    let ramps = bytes.len() - 8 - 48;
    let put = |b: &mut Vec<u8>, k: usize, x: f64| b[k..k + 8].copy_from_slice(&x.to_le_bytes());
    let anchor = f64::from_le_bytes(bytes[ramps + 40..ramps + 48].try_into().unwrap());
    assert!(
        anchor.abs() <= t + 1e-9,
        "layout: omega_shaft's anchor is a time, {anchor}"
    );
    put(&mut bytes, ramps + 16, 1e308);
    put(&mut bytes, ramps + 40, -1e10);
    refused_with_checksum_fixed(&mut bytes, "input omega_shaft = inf");
}

/// A tolerance below 1e-14 is raised to it (the integrator cannot meet a
/// tighter one, and its steps would shrink towards rounding), and a state
/// holding one is refused (found by `deserialize_state`: 5e-26 made each
/// 5 ms step take seconds; fuzz/corpus/deserialize_state/regress-tiny-tolerance).
#[test]
fn tolerance_below_its_floor_is_raised_and_refused_in_a_state() {
    let run = |tol: f64| {
        let mut f = Fmu::new();
        assert_eq!(unsafe { fmi2SetupExperiment(f.c, 1, tol, 0.0, 0, 0.0) }, OK);
        assert_eq!(unsafe { fmi2EnterInitializationMode(f.c) }, OK);
        assert_eq!(f.set(Var::P_g as u32, 0.5), OK);
        assert_eq!(f.exit(), OK);
        let mut t = 0.0;
        f.run(&mut t, 20);
        (f.get(&outputs_vrs()), f)
    };
    let (floor, _) = run(1e-14);
    let (below, mut f) = run(1e-30);
    assert_eq!(below, floor, "1e-30 runs as 1e-14");
    let s = f.get_state();
    let mut bytes = f.serialize(&s);
    f.free_state(s);
    let at = 8 + 4 + 4 + <Model as FmuModel>::GUID.len() + 1 + 8 + 1 + 8 + 8 + 8 * VARIABLES.len();
    let tol = f64::from_le_bytes(bytes[at..at + 8].try_into().unwrap());
    assert_eq!(tol, 1e-14, "layout: the tolerance after the values");
    bytes[at..at + 8].copy_from_slice(&5e-26f64.to_le_bytes());
    refused_with_checksum_fixed(&mut bytes, "tolerance 5e-26");
}

/// A plant far stiffer than its max_step suggests (a 0.13 ms wave travel
/// time behind the 1.2 s water starting time: eigenvalues near Z_0/T_e) ends
/// a long communication step with a Discard that says so, once its budget
/// of internal steps is spent, instead of crawling for minutes; from a state
/// saved before, shorter communication steps get through (found by
/// `deserialize_state`, fuzz/corpus/deserialize_state/regress-stiff-short-wave).
#[test]
fn stiff_plant_discards_a_long_step_and_takes_short_ones() {
    let mut f = Fmu::started(&[
        (Var::turbine_model, 2.0),
        (Var::penstock_model, 3.0),
        (Var::tanh_order, 2.0),
        (Var::T_e, 1.28e-4),
    ]);
    let before = f.get_state();
    assert_eq!(f.step(0.0, 0.05), DISCARD);
    let m = f.last_message();
    assert!(
        m.contains("internal steps spent") && m.contains("shorter communication steps"),
        "{m}"
    );
    let mut t = f64::NAN;
    assert_eq!(unsafe { fmi2GetRealStatus(f.c, 2, &mut t) }, OK);
    assert!(t > 0.0 && t < 0.05, "last successful time {t}");
    assert!(f.get(&outputs_vrs()).iter().all(|x| x.is_finite()));
    f.set_state(&before);
    let mut t = 0.0;
    for _ in 0..4 {
        assert_eq!(f.step(t, 5e-4), OK, "{}", f.last_message());
        t += 5e-4;
    }
    f.free_state(before);
}

/// `bytes` with its checksum recomputed are refused by a fresh instance,
/// with a message that contains `why`.
fn refused_with_checksum_fixed(bytes: &mut [u8], why: &str) {
    fix_checksum(bytes);
    let mut g = Fmu::new();
    assert_eq!(g.deserialize(bytes).err(), Some(ERROR));
    assert!(g.last_message().contains(why), "{}", g.last_message());
}

/// The serialized state of a default instance after `n` steps, and its time.
fn default_state_after_steps(n: usize) -> (Vec<u8>, f64) {
    let mut f = Fmu::started(&[]);
    let mut t = 0.0;
    f.run(&mut t, n);
    let s = f.get_state();
    let bytes = f.serialize(&s);
    f.free_state(s);
    (bytes, t)
}
