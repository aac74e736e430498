//! The layer on its own, with a small model: a first-order lag
//! T*y' = u - y (parameter T, input u, output y), exported through
//! `export_fmi2!` into this test binary and driven through the exported C
//! functions as a host would: the state machine, getting and setting values,
//! the communication step, FMU states and their serialized form, refusals;
//! and through `export_fmi3!`'s functions, which serve the same instance.

mod common;

use std::ffi::{c_void, CString};
use std::ptr;

use common::{callbacks, instantiate_me3, last_message, logger3};
use fmi2_export::codec::{Reader, Writer};
use fmi2_export::fmi2::{
    fmi2Byte, fmi2CoSimulation, fmi2Component, fmi2FMUstate, fmi2ModelExchange, fmi2Status,
    fmi2Type,
};
use fmi2_export::model::{FmuModel, Phase, StepStatus};
use fmi2_export::vardef::{Causality, Initial, VarDef, Variability};

const T: u32 = 0;
const U: u32 = 1;
const Y: u32 = 2;

const VARIABLES: &[VarDef] = &[
    VarDef {
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        start: Some(1.0),
        min: Some(1e-3),
        max: Some(1e3),
        ..VarDef::REAL
    }
    .named("T", T),
    VarDef {
        causality: Causality::Input,
        start: Some(0.0),
        ..VarDef::REAL
    }
    .named("u", U),
    VarDef {
        causality: Causality::Output,
        initial: Some(Initial::Calculated),
        ..VarDef::REAL
    }
    .named("y", Y),
];

#[derive(Clone)]
struct Lag {
    t: f64,
    u: f64,
    y: f64,
}

impl FmuModel for Lag {
    const VARIABLES: &'static [VarDef] = VARIABLES;
    const GUID: &'static str = "{00000000-0000-0000-0000-00000000001a}";
    const STATE_MAGIC: [u8; 8] = *b"LAGSTATE";
    const STATE_VERSION: u32 = 1;

    fn new() -> Self {
        Lag {
            t: 1.0,
            u: 0.0,
            y: 0.0,
        }
    }
    fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        Ok([self.t, self.u, self.y][vr as usize])
    }
    fn set_real(&mut self, vr: u32, value: f64, _phase: Phase) -> Result<(), String> {
        match vr {
            T => self.t = value,
            _ => self.u = value,
        }
        Ok(())
    }
    fn get_integer(&mut self, _vr: u32) -> Result<i32, String> {
        Err("no integers".into())
    }
    fn set_integer(&mut self, _vr: u32, _value: i32, _phase: Phase) -> Result<(), String> {
        Err("no integers".into())
    }
    fn setup_experiment(&mut self, _tolerance: Option<f64>, _start_time: f64) {}
    fn exit_initialization(&mut self, log: &mut dyn FnMut(&str)) -> Result<(), String> {
        log("lag initialised");
        Ok(())
    }
    fn do_step(
        &mut self,
        _t: f64,
        h: f64,
        _log: &mut dyn FnMut(&str),
    ) -> Result<StepStatus, String> {
        self.y += (self.u - self.y) * (1.0 - (-h / self.t).exp());
        Ok(StepStatus::Ok)
    }
    fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        [self.t, self.u, self.y].iter().for_each(|&v| w.f64(v));
    }
    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        let mut r = Reader::new(bytes);
        let lag = Lag {
            t: r.f64()?,
            u: r.f64()?,
            y: r.f64()?,
        };
        r.finish()?;
        Ok(lag)
    }
}

#[allow(unsafe_code)]
mod exports {
    fmi2_export::export_fmi2!(super::Lag);
    fmi2_export::export_fmi3!(super::Lag);
}
use exports::*;

const OK: fmi2Status = 0;
const ERROR: fmi2Status = 3;

fn instantiate(fmu_type: fmi2Type) -> fmi2Component {
    let name = CString::new("lag").unwrap();
    let guid = CString::new(Lag::GUID).unwrap();
    unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmu_type,
            guid.as_ptr(),
            ptr::null(),
            callbacks(),
            0,
            0,
        )
    }
}

/// Instantiated, initialised with T = 2 and u = 1.
fn running() -> fmi2Component {
    let c = instantiate(fmi2CoSimulation);
    assert!(!c.is_null());
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(set(c, T, 2.0), OK);
        assert_eq!(set(c, U, 1.0), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
    }
    c
}

unsafe fn set(c: fmi2Component, vr: u32, v: f64) -> fmi2Status {
    unsafe { fmi2SetReal(c, &vr, 1, &v) }
}

unsafe fn get(c: fmi2Component, vr: u32) -> f64 {
    let mut v = f64::NAN;
    assert_eq!(unsafe { fmi2GetReal(c, &vr, 1, &mut v) }, OK);
    v
}

#[test]
fn steps_follow_the_lag_and_time_must_match() {
    let c = running();
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.0, 1.0, 1), OK);
        assert_eq!(get(c, Y), 1.0 - (-0.5f64).exp());
        // The next step starts at 1.0, not 0.5.
        assert_eq!(fmi2DoStep(c, 0.5, 1.0, 1), ERROR);
        assert!(last_message().contains("is not the FMU's time"));
        // Error state: only the getters, Reset and the FMU states remain.
        assert_eq!(fmi2DoStep(c, 1.0, 1.0, 1), ERROR);
        assert!(last_message().contains("not allowed in state Error"));
        assert_eq!(fmi2Reset(c), OK);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        fmi2FreeInstance(c);
    }
}

#[test]
fn the_state_machine_refuses_calls_out_of_order() {
    let c = instantiate(fmi2CoSimulation);
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.0, 1.0, 1), ERROR);
        assert!(last_message().contains("fmi2DoStep: not allowed in state Instantiated"));
        let mut x = [0.0];
        assert_eq!(fmi2GetContinuousStates(c, x.as_mut_ptr(), 1), ERROR);
        assert!(last_message().contains("a Model Exchange function"));
        fmi2FreeInstance(c);
    }
    // Model Exchange is not offered by this model.
    assert!(instantiate(fmi2ModelExchange).is_null());
    assert!(last_message().contains("supports only fmi2CoSimulation"));
}

#[test]
fn values_are_checked_before_the_model_sees_them() {
    let c = running();
    unsafe {
        // A fixed parameter between steps.
        assert_eq!(set(c, T, 3.0), ERROR);
        assert!(last_message().contains("T (parameter, fixed) cannot be set"));
        fmi2Reset(c);
        assert_eq!(set(c, T, 1e4), ERROR);
        assert!(last_message().contains("outside its range"));
        fmi2Reset(c);
        assert_eq!(set(c, U, f64::NAN), ERROR);
        assert!(last_message().contains("not a finite number"));
        fmi2Reset(c);
        assert_eq!(set(c, Y, 1.0), ERROR);
        let (vr, mut i) = (U, 0);
        assert_eq!(fmi2GetInteger(c, &vr, 1, &mut i), ERROR);
        assert!(last_message().contains("of type Real, not Integer"));
        assert_eq!(fmi2GetReal(c, &7, 1, &mut 0.0), ERROR);
        assert!(last_message().contains("unknown value reference 7"));
        assert_eq!(fmi2GetReal(c, ptr::null(), 1, &mut 0.0), ERROR);
        assert!(last_message().contains("`vr` is a null pointer"));
        fmi2FreeInstance(c);
    }
}

#[test]
fn fmu_states_restore_and_serialize_by_value() {
    let c = running();
    unsafe {
        let mut s: fmi2FMUstate = ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut s), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 1.0, 1), OK);
        let y1 = get(c, Y);
        assert_eq!(fmi2SetFMUstate(c, s), OK);
        assert_eq!(get(c, Y), 0.0);
        assert_eq!(fmi2DoStep(c, 0.0, 1.0, 1), OK);
        assert_eq!(get(c, Y), y1, "the same step from the same state");

        assert_eq!(fmi2GetFMUstate(c, &mut s), OK);
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, s, &mut size), OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(fmi2SerializeFMUstate(c, s, bytes.as_mut_ptr(), size), OK);
        assert_eq!(&bytes[..8], b"LAGSTATE".map(|b| b as fmi2Byte));
        assert_eq!(fmi2DoStep(c, 1.0, 1.0, 1), OK);
        let mut back: fmi2FMUstate = ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut back),
            OK
        );
        assert_eq!(fmi2SetFMUstate(c, back), OK);
        assert_eq!(get(c, Y), y1);

        // One flipped bit is caught by the checksum.
        bytes[size / 2] ^= 1;
        let mut bad: fmi2FMUstate = ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut bad),
            ERROR
        );
        assert!(last_message().contains("checksum mismatch"));
        assert!(bad.is_null());
        // A short buffer is refused.
        assert_eq!(fmi2Reset(c), OK);
        assert_eq!(fmi2SerializeFMUstate(c, s, bytes.as_mut_ptr(), 4), ERROR);
        assert!(last_message().contains("less than the"));
        for mut st in [s, back] {
            assert_eq!(fmi2FreeFMUstate(c, &mut st), OK);
            assert!(st.is_null());
        }
        fmi2FreeInstance(c);
    }
}

#[test]
fn a_wrong_guid_is_refused() {
    let name = CString::new("lag").unwrap();
    let guid = CString::new("{not-this-one}").unwrap();
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            callbacks(),
            0,
            0,
        )
    };
    assert!(c.is_null());
    assert!(last_message().contains("does not match this FMU's"));
}

fn instantiate3(token: &str) -> *mut c_void {
    let (name, token) = (CString::new("lag3").unwrap(), CString::new(token).unwrap());
    unsafe {
        fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            false,
            false,
            ptr::null(),
            0,
            ptr::null_mut(),
            Some(logger3),
            None,
        )
    }
}

#[test]
fn fmi3_steps_as_fmi2_does_and_refuses_in_fmi3_names() {
    let (c2, c3) = (running(), instantiate3(Lag::GUID));
    assert!(!c3.is_null());
    unsafe {
        // A call in the wrong state, named as FMI 3.0 names function and state.
        let (mut flags, mut last) = ([false; 3], 0.0);
        let [a, b, e] = &mut flags;
        assert_eq!(fmi3DoStep(c3, 0.0, 0.1, true, a, b, e, &mut last), ERROR);
        assert_eq!(
            last_message(),
            "fmi3DoStep: not allowed in state Instantiated (Co-Simulation)"
        );
        assert_eq!(fmi3Reset(c3), OK);
        assert_eq!(
            fmi3EnterInitializationMode(c3, false, 0.0, 0.0, false, 0.0),
            OK
        );
        assert_eq!(
            fmi3SetFloat64(c3, [T, U].as_ptr(), 2, [2.0, 1.0].as_ptr(), 2),
            OK
        );
        assert_eq!(fmi3ExitInitializationMode(c3), OK);
        for k in 0..10 {
            let t = f64::from(k) * 0.1;
            assert_eq!(fmi2DoStep(c2, t, 0.1, 1), OK);
            let [a, b, e] = &mut flags;
            assert_eq!(fmi3DoStep(c3, t, 0.1, true, a, b, e, &mut last), OK);
            assert_eq!(flags, [false; 3]);
            assert_eq!(last, t + 0.1);
            let (mut y2, mut y3) = (0.0, 0.0);
            assert_eq!(fmi2GetReal(c2, &Y, 1, &mut y2), OK);
            assert_eq!(fmi3GetFloat64(c3, &Y, 1, &mut y3, 1), OK);
            assert_eq!(y3.to_bits(), y2.to_bits());
        }
        // A type without variables names the variable behind the reference.
        let mut b = false;
        assert_eq!(fmi3GetBoolean(c3, &Y, 1, &mut b, 1), ERROR);
        assert!(last_message().starts_with("fmi3GetBoolean: value reference 2 is y"));
        assert_eq!(fmi3Reset(c3), OK);
        assert_eq!(fmi3EnterStepMode(c3), ERROR);
        assert_eq!(
            last_message(),
            "fmi3EnterStepMode: not supported by this FMU (see its modelDescription.xml)"
        );
        fmi2FreeInstance(c2);
        fmi3FreeInstance(c3);
    }
}

#[test]
fn fmi3_refuses_a_wrong_token_and_model_exchange() {
    assert!(instantiate3("{not-this-one}").is_null());
    assert!(last_message().starts_with("fmi3InstantiateCoSimulation: instantiationToken"));
    let c = instantiate_me3::<Lag>("lag3");
    assert!(c.is_null());
    assert_eq!(
        last_message(),
        "fmi3InstantiateModelExchange: this FMU offers only Co-Simulation (see its \
         modelDescription.xml)"
    );
}

/// FMI 3.0: start values before initialisation, the independent variable
/// `time` after the table's variables (value reference 3), and no event
/// indicators (the lag offers no Model Exchange).
#[test]
fn fmi3_gets_start_values_and_time_which_fmi2_does_not() {
    const TIME: u32 = VARIABLES.len() as u32;
    let c3 = instantiate3(Lag::GUID);
    let c2 = instantiate(fmi2CoSimulation);
    unsafe {
        let mut v = [f64::NAN; 2];
        assert_eq!(
            fmi3GetFloat64(c3, [T, U].as_ptr(), 2, v.as_mut_ptr(), 2),
            OK
        );
        assert_eq!(v, [1.0, 0.0], "the table's start values");
        assert_eq!(fmi2GetReal(c2, &T, 1, &mut v[0]), ERROR);
        assert!(last_message().starts_with("fmi2GetReal: not allowed in state Instantiated"));
        assert_eq!(fmi3GetFloat64(c3, &Y, 1, &mut v[0], 1), ERROR);
        assert_eq!(
            last_message(),
            "fmi3GetFloat64: y refused in state Instantiated: before \
             fmi3EnterInitializationMode only variables with a start value can be got, and y \
             has none"
        );
        assert_eq!(fmi3Reset(c3), OK);
        assert_eq!(
            fmi3EnterInitializationMode(c3, false, 0.0, 0.5, false, 0.0),
            OK
        );
        assert_eq!(fmi3ExitInitializationMode(c3), OK);
        let (mut flags, mut last) = ([false; 3], 0.0);
        let time = || {
            let mut t = f64::NAN;
            assert_eq!(fmi3GetFloat64(c3, &TIME, 1, &mut t, 1), OK);
            t
        };
        assert_eq!(time(), 0.5, "startTime");
        for k in 0..2 {
            let [a, b, e] = &mut flags;
            let t = 0.5 + 0.25 * f64::from(k);
            assert_eq!(fmi3DoStep(c3, t, 0.25, true, a, b, e, &mut last), OK);
        }
        assert_eq!(time(), 1.0, "after two steps of 0.25");
        let mut i = 0;
        assert_eq!(fmi3GetInt32(c3, &TIME, 1, &mut i, 1), ERROR);
        assert_eq!(
            last_message(),
            "fmi3GetInt32: value reference 3 (time) is of type Real, not Integer"
        );
        assert_eq!(fmi3Reset(c3), OK);
        assert_eq!(fmi3GetFloat64(c3, &(TIME + 1), 1, &mut v[0], 1), ERROR);
        assert_eq!(
            last_message(),
            "fmi3GetFloat64: unknown value reference 4 (no Real variable has it)"
        );
        assert_eq!(fmi3Reset(c3), OK);
        assert_eq!(fmi3SetFloat64(c3, &TIME, 1, &2.0, 1), ERROR);
        assert!(last_message()
            .starts_with("fmi3SetFloat64: time = 2 refused: time is the independent variable"));
        fmi2FreeInstance(c2);
        fmi3FreeInstance(c3);
    }
}
