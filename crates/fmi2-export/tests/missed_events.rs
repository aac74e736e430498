//! The layer's watch for state events a Model Exchange host steps over, with
//! a small model: a level x falling at rate 1 until it reaches 0.45 (event
//! indicator 0: x - 0.45), where it stops, a switch the model makes only
//! in Event Mode. Two fixed-step Euler hosts drive it through the exported
//! C functions: one ignores the events and is warned once; one detects the
//! sign change at a completed step, locates it by bisection (setting time
//! and states back and forth) and enters Event Mode there, and is not. Each
//! host runs through FMI 2.0 and through FMI 3.0, whose warning names FMI
//! 3.0's functions. Also FMI 3.0's Model Exchange where its state machine
//! differs from FMI 2.0's, and its variables beyond the table: `time` and
//! `event_indicator_1`.

mod common;

use std::ffi::{c_void, CString};
use std::ptr;

use common::{callbacks, instantiate_me3, last_message, messages};
use fmi2_export::codec::{Reader, Writer};
use fmi2_export::fmi2::{fmi2Component, fmi2EventInfo, fmi2ModelExchange, fmi2Status};
use fmi2_export::model::{FmuModel, Phase, StepStatus};
use fmi2_export::vardef::{Initial, VarDef};

const LEVEL: f64 = 0.45;
const H: f64 = 0.1;

const VARIABLES: &[VarDef] = &[
    VarDef {
        initial: Some(Initial::Calculated),
        ..VarDef::REAL
    }
    .named("x", 0),
    VarDef {
        initial: Some(Initial::Calculated),
        derivative_of: Some("x"),
        ..VarDef::REAL
    }
    .named("der_x", 1),
];

#[derive(Clone)]
struct Tank {
    x: f64,
    /// The discrete state: x has reached the level and stays.
    stopped: bool,
}

impl FmuModel for Tank {
    const VARIABLES: &'static [VarDef] = VARIABLES;
    const GUID: &'static str = "{00000000-0000-0000-0000-0000000000e1}";
    const STATE_MAGIC: [u8; 8] = *b"TANKSTAT";
    const STATE_VERSION: u32 = 1;
    const MODEL_EXCHANGE: bool = true;
    const EVENT_INDICATORS: usize = 1;

    fn new() -> Self {
        Tank {
            x: 1.0,
            stopped: false,
        }
    }
    fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        Ok([self.x, self.rate()][vr as usize])
    }
    fn set_real(&mut self, _vr: u32, _value: f64, _phase: Phase) -> Result<(), String> {
        Err("nothing to set".into())
    }
    fn get_integer(&mut self, _vr: u32) -> Result<i32, String> {
        Err("no integers".into())
    }
    fn set_integer(&mut self, _vr: u32, _value: i32, _phase: Phase) -> Result<(), String> {
        Err("no integers".into())
    }
    fn setup_experiment(&mut self, _tolerance: Option<f64>, _start_time: f64) {}
    fn exit_initialization(&mut self, _log: &mut dyn FnMut(&str)) -> Result<(), String> {
        Ok(())
    }
    fn do_step(
        &mut self,
        _t: f64,
        _h: f64,
        _log: &mut dyn FnMut(&str),
    ) -> Result<StepStatus, String> {
        Err("Model Exchange only".into())
    }
    fn prepare_model_exchange(&mut self, _log: &mut dyn FnMut(&str)) -> Result<(), String> {
        Ok(())
    }
    fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<(), String> {
        x[0] = self.x;
        Ok(())
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        self.x = x[0];
        Ok(())
    }
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), String> {
        dx[0] = self.rate();
        Ok(())
    }
    fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<(), String> {
        z[0] = self.x - LEVEL;
        Ok(())
    }
    fn event_indicator_meaning(&self, _k: usize) -> Option<String> {
        Some(format!("the level reaching {LEVEL}"))
    }
    fn update_discrete_states(&mut self) -> Result<(), String> {
        self.stopped = self.x <= LEVEL;
        Ok(())
    }
    fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        w.f64(self.x);
        w.f64(if self.stopped { 1.0 } else { 0.0 });
    }
    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        let mut r = Reader::new(bytes);
        let tank = Tank {
            x: r.f64()?,
            stopped: r.f64()? != 0.0,
        };
        r.finish()?;
        Ok(tank)
    }
}

impl Tank {
    fn rate(&self) -> f64 {
        if self.stopped {
            0.0
        } else {
            -1.0
        }
    }
}

#[allow(unsafe_code)]
mod exports {
    fmi2_export::export_fmi2!(super::Tank);
    fmi2_export::export_fmi3!(super::Tank);
}
use exports::*;

const OK: fmi2Status = 0;
const WARNING: fmi2Status = 1;
const ERROR: fmi2Status = 3;

/// What the Euler host calls, through one of the two ABIs.
trait Abi {
    /// The prefix of the function names its messages use.
    const PREFIX: &'static str;
    /// Instantiated and in Continuous-Time Mode at t = 0.
    fn running() -> *mut c_void;
    /// The state, the event indicator and the derivative.
    unsafe fn x_z_dx(c: *mut c_void) -> (f64, f64, f64);
    /// Time and state set as a host does at a step's end or a trial point.
    unsafe fn set(c: *mut c_void, t: f64, x: f64);
    unsafe fn completed(c: *mut c_void);
    /// Event Mode, the event iteration, back to Continuous-Time Mode.
    unsafe fn handle_event(c: *mut c_void);
    unsafe fn free(c: *mut c_void);
}

struct Fmi2;
struct Fmi3;

unsafe fn event_iteration(c: fmi2Component) {
    let mut info = fmi2EventInfo {
        newDiscreteStatesNeeded: 0,
        terminateSimulation: 0,
        nominalsOfContinuousStatesChanged: 0,
        valuesOfContinuousStatesChanged: 0,
        nextEventTimeDefined: 0,
        nextEventTime: 0.0,
    };
    unsafe {
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(fmi2EnterContinuousTimeMode(c), OK);
    }
}

impl Abi for Fmi2 {
    const PREFIX: &'static str = "fmi2";
    fn running() -> *mut c_void {
        let name = CString::new("tank").unwrap();
        let guid = CString::new(Tank::GUID).unwrap();
        unsafe {
            let c = fmi2Instantiate(
                name.as_ptr(),
                fmi2ModelExchange,
                guid.as_ptr(),
                ptr::null(),
                callbacks(),
                0,
                0,
            );
            assert!(!c.is_null());
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(c), OK);
            assert_eq!(fmi2ExitInitializationMode(c), OK);
            event_iteration(c);
            c
        }
    }
    unsafe fn x_z_dx(c: *mut c_void) -> (f64, f64, f64) {
        let (mut x, mut z, mut dx) = (0.0, 0.0, 0.0);
        unsafe {
            assert_eq!(fmi2GetContinuousStates(c, &mut x, 1), OK);
            assert_eq!(fmi2GetEventIndicators(c, &mut z, 1), OK);
            assert_eq!(fmi2GetDerivatives(c, &mut dx, 1), OK);
        }
        (x, z, dx)
    }
    unsafe fn set(c: *mut c_void, t: f64, x: f64) {
        unsafe {
            assert_eq!(fmi2SetTime(c, t), OK);
            assert_eq!(fmi2SetContinuousStates(c, &x, 1), OK);
        }
    }
    unsafe fn completed(c: *mut c_void) {
        let (mut enter, mut terminate) = (1, 1);
        let status = unsafe { fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate) };
        // The warning is logged; the call itself succeeds.
        assert_eq!((status, enter, terminate), (OK, 0, 0));
    }
    unsafe fn handle_event(c: *mut c_void) {
        unsafe {
            assert_eq!(fmi2EnterEventMode(c), OK);
            event_iteration(c);
        }
    }
    unsafe fn free(c: *mut c_void) {
        unsafe { fmi2FreeInstance(c) }
    }
}

/// An FMI 3.0 Model Exchange instance, instantiated.
fn instantiate3() -> *mut c_void {
    let c = instantiate_me3::<Tank>("tank3");
    assert!(!c.is_null());
    c
}

unsafe fn update_discrete_states3(c: *mut c_void) {
    let mut flags = [true; 5];
    let mut next = 0.0;
    let [a, b, d, e, g] = &mut flags;
    unsafe {
        assert_eq!(fmi3UpdateDiscreteStates(c, a, b, d, e, g, &mut next), OK);
    }
    assert_eq!(
        flags[..2],
        [false, false],
        "no further iteration, no termination"
    );
}

impl Abi for Fmi3 {
    const PREFIX: &'static str = "fmi3";
    fn running() -> *mut c_void {
        let c = instantiate3();
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                OK
            );
            assert_eq!(fmi3ExitInitializationMode(c), OK);
            update_discrete_states3(c);
            assert_eq!(fmi3EnterContinuousTimeMode(c), OK);
        }
        c
    }
    unsafe fn x_z_dx(c: *mut c_void) -> (f64, f64, f64) {
        let (mut x, mut z, mut dx) = (0.0, 0.0, 0.0);
        unsafe {
            assert_eq!(fmi3GetContinuousStates(c, &mut x, 1), OK);
            assert_eq!(fmi3GetEventIndicators(c, &mut z, 1), OK);
            assert_eq!(fmi3GetContinuousStateDerivatives(c, &mut dx, 1), OK);
        }
        (x, z, dx)
    }
    unsafe fn set(c: *mut c_void, t: f64, x: f64) {
        unsafe {
            assert_eq!(fmi3SetTime(c, t), OK);
            assert_eq!(fmi3SetContinuousStates(c, &x, 1), OK);
        }
    }
    unsafe fn completed(c: *mut c_void) {
        let (mut enter, mut terminate) = (true, true);
        let status = unsafe { fmi3CompletedIntegratorStep(c, true, &mut enter, &mut terminate) };
        assert_eq!((status, enter, terminate), (OK, false, false));
    }
    unsafe fn handle_event(c: *mut c_void) {
        unsafe {
            assert_eq!(fmi3EnterEventMode(c), OK);
            update_discrete_states3(c);
            assert_eq!(fmi3EnterContinuousTimeMode(c), OK);
        }
    }
    unsafe fn free(c: *mut c_void) {
        unsafe { fmi3FreeInstance(c) }
    }
}

/// Forward Euler to t = 1, handling the state events or not; the final x.
fn euler<A: Abi>(handle_events: bool) -> f64 {
    let c = A::running();
    let mut t = 0.0;
    unsafe {
        for n in 1..=10 {
            let (x0, z0, dx) = A::x_z_dx(c);
            let t0 = t;
            t = n as f64 * H;
            A::set(c, t, x0 + H * dx);
            A::completed(c);
            let (_, z, _) = A::x_z_dx(c);
            if handle_events && (z0 > 0.0) != (z > 0.0) {
                // Bisection on the step's line, back and forth across the root.
                let (mut lo, mut hi) = (t0, t);
                for _ in 0..20 {
                    let mid = 0.5 * (lo + hi);
                    A::set(c, mid, x0 + (mid - t0) * dx);
                    if (A::x_z_dx(c).1 > 0.0) == (z0 > 0.0) {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                // The step cut at the event is completed too (back in time).
                A::set(c, hi, x0 + (hi - t0) * dx);
                A::completed(c);
                A::handle_event(c);
                t = hi;
            }
        }
        let x = A::x_z_dx(c).0;
        A::free(c);
        x
    }
}

fn warnings() -> Vec<String> {
    messages()
        .into_iter()
        .filter(|m| m.0 == WARNING)
        .map(|m| m.1)
        .collect()
}

/// The ignoring host's one warning, naming the ABI's own functions.
fn ignoring_host_is_warned_once<A: Abi>() {
    let x = euler::<A>(false);
    assert!(x < 0.1, "the level was not stopped: x = {x}");
    let warnings = warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = &warnings[0];
    let p = A::PREFIX;
    let update = match p {
        "fmi2" => "fmi2NewDiscreteStates",
        _ => "fmi3UpdateDiscreteStates",
    };
    let which = match p {
        "fmi2" => "z[0]",
        _ => "event_indicator_1",
    };
    for words in [
        format!(
            "{p}CompletedIntegratorStep: event indicator {which} (the level reaching 0.45) changed sign"
        ),
        "between t = 0.5 s and t = 0.6".into(),
        format!("without {p}EnterEventMode: this host does not handle state events"),
        format!("call {p}EnterEventMode and {update} there"),
    ] {
        assert!(w.contains(&words), "{words:?} not in {w:?}");
    }
    let other = if p == "fmi2" { "fmi3" } else { "fmi2" };
    assert!(!w.contains(other), "{other} named in {w:?}");
    assert_eq!(&last_message(), w, "nothing after it: once per instance");
}

#[test]
fn a_host_that_steps_over_a_state_event_is_warned_once() {
    ignoring_host_is_warned_once::<Fmi2>();
}

#[test]
fn an_fmi3_host_that_steps_over_a_state_event_is_warned_in_fmi3_names() {
    ignoring_host_is_warned_once::<Fmi3>();
}

#[test]
fn a_host_that_locates_and_enters_event_mode_is_not() {
    for x in [euler::<Fmi2>(true), euler::<Fmi3>(true)] {
        assert!((x - LEVEL).abs() < 1e-6, "stopped at the level: x = {x}");
    }
    assert_eq!(warnings(), Vec::<String>::new());
}

/// Value references of FMI 3.0's variables beyond the table.
const TIME: u32 = VARIABLES.len() as u32;
const INDICATOR: u32 = TIME + 1;

unsafe fn get3(c: *mut c_void, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
    let mut out = vec![f64::NAN; vrs.len()];
    let status = unsafe { fmi3GetFloat64(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), vrs.len()) };
    (status, out)
}

#[test]
fn fmi3_gets_time_and_the_event_indicator_and_refuses_to_set_them() {
    let c = Fmi3::running();
    unsafe {
        Fmi3::set(c, 0.3, 0.7);
        let (status, v) = get3(c, &[TIME, INDICATOR, 0]);
        assert_eq!(status, OK);
        assert_eq!(v, [0.3, 0.7 - LEVEL, 0.7], "time, x - 0.45 and x");
        let mut z = 0.0;
        assert_eq!(fmi3GetEventIndicators(c, &mut z, 1), OK);
        assert_eq!(v[1].to_bits(), z.to_bits());
        assert_eq!(get3(c, &[INDICATOR + 1]).0, ERROR);
        assert_eq!(
            last_message(),
            "fmi3GetFloat64: unknown value reference 4 (no Real variable has it)"
        );
        assert_eq!(fmi3Reset(c), OK);
        assert_eq!(fmi3SetFloat64(c, &TIME, 1, &2.0, 1), ERROR);
        assert!(last_message().starts_with(
            "fmi3SetFloat64: time = 2 refused: time is the independent variable: its value \
             comes from fmi3EnterInitializationMode's startTime"
        ));
        assert_eq!(fmi3Reset(c), OK);
        assert_eq!(fmi3SetFloat64(c, &INDICATOR, 1, &0.5, 1), ERROR);
        assert_eq!(
            last_message(),
            "fmi3SetFloat64: event_indicator_1 = 0.5 refused: event_indicator_1 is a local \
             variable that the FMU computes (event indicator 1 at the current time and states, \
             as fmi3GetEventIndicators gives it), so it cannot be set"
        );
        // Before initialisation only start values: time has none.
        assert_eq!(fmi3Reset(c), OK);
        assert_eq!(get3(c, &[TIME]).0, ERROR);
        assert_eq!(
            last_message(),
            "fmi3GetFloat64: time refused in state Instantiated: before \
             fmi3EnterInitializationMode only variables with a start value can be got, and time \
             has none"
        );
        fmi3FreeInstance(c);
    }
    // FMI 2.0 has no variables there.
    let c = Fmi2::running();
    unsafe {
        assert_eq!(fmi2GetReal(c, &TIME, 1, &mut 0.0), ERROR);
        assert_eq!(
            last_message(),
            "fmi2GetReal: unknown value reference 2 (no Real variable has it)"
        );
        fmi2FreeInstance(c);
    }
}

/// Each call of Model Exchange where FMI 3.0's state machine differs from
/// FMI 2.0's, through both ABIs.
#[test]
fn fmi3_model_exchange_follows_its_own_state_machine() {
    let c3 = instantiate3();
    let c2 = {
        let c = Fmi2::running();
        unsafe { assert_eq!(fmi2Reset(c), OK) };
        c
    };
    let mut v = 0.0;
    unsafe {
        // Instantiated: the nominals only from Initialization Mode on.
        assert_eq!(fmi3GetNominalsOfContinuousStates(c3, &mut v, 1), ERROR);
        assert_eq!(
            last_message(),
            "fmi3GetNominalsOfContinuousStates: not allowed in state Instantiated (Model \
             Exchange)"
        );
        assert_eq!(fmi2GetNominalsOfContinuousStates(c2, &mut v, 1), OK);
        assert_eq!(fmi3Reset(c3), OK);
        // Initialization Mode: derivatives and nominals.
        assert_eq!(
            fmi3EnterInitializationMode(c3, false, 0.0, 0.0, false, 0.0),
            OK
        );
        assert_eq!(fmi2SetupExperiment(c2, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c2), OK);
        assert_eq!(fmi3GetContinuousStateDerivatives(c3, &mut v, 1), OK);
        assert_eq!(v, -1.0, "the level falls at rate 1");
        assert_eq!(fmi3GetNominalsOfContinuousStates(c3, &mut v, 1), OK);
        assert_eq!(v, 1.0);
        assert_eq!(fmi2GetDerivatives(c2, &mut v, 1), ERROR);
        assert!(last_message()
            .starts_with("fmi2GetDerivatives: not allowed in state InitializationMode"));
        // Event Mode: neither EnterEventMode again nor SetTime.
        assert_eq!(fmi3ExitInitializationMode(c3), OK);
        assert_eq!(fmi3EnterEventMode(c3), ERROR);
        assert_eq!(
            last_message(),
            "fmi3EnterEventMode: not allowed in state EventMode (Model Exchange)"
        );
        fmi2FreeInstance(c2);
        let c2 = Fmi2::running();
        assert_eq!(fmi2EnterEventMode(c2), OK);
        assert_eq!(
            fmi2EnterEventMode(c2),
            OK,
            "FMI 2.0 allows it in Event Mode"
        );
        assert_eq!(fmi2SetTime(c2, 0.0), OK);
        fmi3FreeInstance(c3);
        let c3 = Fmi3::running();
        assert_eq!(fmi3EnterEventMode(c3), OK);
        assert_eq!(fmi3SetTime(c3, 0.0), ERROR);
        assert_eq!(
            last_message(),
            "fmi3SetTime: not allowed in state EventMode (Model Exchange)"
        );
        // fmi3Error leaves FMI 3.0's Terminated, named so.
        assert_eq!(fmi3EnterContinuousTimeMode(c3), ERROR);
        assert_eq!(
            last_message(),
            "fmi3EnterContinuousTimeMode: not allowed in state Terminated (after fmi3Error) \
             (Model Exchange)"
        );
        fmi2FreeInstance(c2);
        fmi3FreeInstance(c3);
    }
}

/// FMI 3.0's Continuous-Time Mode sets a continuous state through
/// fmi3SetFloat64 too; FMI 2.0's only through fmi2SetContinuousStates, and
/// neither outside it.
#[test]
fn fmi3_sets_a_continuous_state_by_value_reference_in_continuous_time_mode() {
    let (c3, c2) = (Fmi3::running(), Fmi2::running());
    unsafe {
        assert_eq!(fmi3SetFloat64(c3, &0, 1, &0.6, 1), OK);
        let (x, z, _) = Fmi3::x_z_dx(c3);
        assert_eq!((x, z), (0.6, 0.6 - LEVEL));
        assert_eq!(fmi3SetFloat64(c3, &0, 1, &f64::NAN, 1), ERROR);
        assert_eq!(
            last_message(),
            "fmi3SetFloat64: x = NaN refused: not a finite number, valid range [-inf, inf]"
        );
        assert_eq!(fmi2SetReal(c2, &0, 1, &0.6), ERROR);
        assert_eq!(
            last_message(),
            "fmi2SetReal: x (local variable, continuous) cannot be set in state \
             ContinuousTimeMode (value 0.6 refused); it is a continuous state: set it with \
             fmi2SetContinuousStates"
        );
        fmi3FreeInstance(c3);
        let c3 = Fmi3::running();
        assert_eq!(fmi3EnterEventMode(c3), OK);
        assert_eq!(fmi3SetFloat64(c3, &0, 1, &0.6, 1), ERROR);
        assert!(last_message().ends_with("set it with fmi3SetContinuousStates"));
        fmi2FreeInstance(c2);
        fmi3FreeInstance(c3);
    }
}
