//! A thin FMI 2.0 Co-Simulation host in Rust: the function table either
//! straight from the rlib's exported C functions (`fmi2_export::fmi2`) or from
//! the packaged FMU's binary, dlopened like any FMI importer does.
#![allow(dead_code, non_snake_case)]

use std::ffi::{c_char, c_void, CString};
use std::io::Read;
use std::path::{Path, PathBuf};

use fmi2_export::fmi2::{self as abi, fmi2CallbackFunctions, fmi2Component};
use vshp::model::variables::Var;

type Status = u32;
pub const OK: Status = 0;

type InstantiateFn = unsafe extern "C" fn(
    *const c_char,
    u32,
    *const c_char,
    *const c_char,
    *const fmi2CallbackFunctions,
    i32,
    i32,
) -> fmi2Component;
type SetupFn = unsafe extern "C" fn(fmi2Component, i32, f64, f64, i32, f64) -> Status;
type ModeFn = unsafe extern "C" fn(fmi2Component) -> Status;
type FreeFn = unsafe extern "C" fn(fmi2Component);
type SetRealFn = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const f64) -> Status;
type GetRealFn = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut f64) -> Status;
type SetIntFn = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const i32) -> Status;
type DoStepFn = unsafe extern "C" fn(fmi2Component, f64, f64, i32) -> Status;

/// The FMI functions a Co-Simulation master needs.
#[derive(Clone, Copy)]
pub struct Api {
    pub instantiate: InstantiateFn,
    pub setup_experiment: SetupFn,
    pub enter_initialization_mode: ModeFn,
    pub exit_initialization_mode: ModeFn,
    pub free_instance: FreeFn,
    pub set_real: SetRealFn,
    pub get_real: GetRealFn,
    pub set_integer: SetIntFn,
    pub do_step: DoStepFn,
}

impl Api {
    /// The exported functions of the rlib, called directly.
    pub fn rlib() -> Api {
        Api {
            instantiate: vshp::exports::fmi2Instantiate,
            setup_experiment: vshp::exports::fmi2SetupExperiment,
            enter_initialization_mode: vshp::exports::fmi2EnterInitializationMode,
            exit_initialization_mode: vshp::exports::fmi2ExitInitializationMode,
            free_instance: vshp::exports::fmi2FreeInstance,
            set_real: vshp::exports::fmi2SetReal,
            get_real: vshp::exports::fmi2GetReal,
            set_integer: vshp::exports::fmi2SetInteger,
            do_step: vshp::exports::fmi2DoStep,
        }
    }

    /// The functions of a dlopened FMU binary (the library stays loaded for
    /// the life of the process).
    pub fn dlopen(so: &Path) -> Api {
        // SAFETY: the library is this project's FMU binary; its symbols have
        // the FMI 2.0 signatures declared above (checked against the header
        // by tests/fmi_signatures.rs).
        unsafe {
            let lib = Box::leak(Box::new(
                libloading::Library::new(so).expect("dlopen the FMU binary"),
            ));
            macro_rules! sym {
                ($name:literal) => {
                    *lib.get($name).expect(concat!("symbol ", stringify!($name)))
                };
            }
            Api {
                instantiate: sym!(b"fmi2Instantiate\0"),
                setup_experiment: sym!(b"fmi2SetupExperiment\0"),
                enter_initialization_mode: sym!(b"fmi2EnterInitializationMode\0"),
                exit_initialization_mode: sym!(b"fmi2ExitInitializationMode\0"),
                free_instance: sym!(b"fmi2FreeInstance\0"),
                set_real: sym!(b"fmi2SetReal\0"),
                get_real: sym!(b"fmi2GetReal\0"),
                set_integer: sym!(b"fmi2SetInteger\0"),
                do_step: sym!(b"fmi2DoStep\0"),
            }
        }
    }
}

/// The FMU's binary and GUID, extracted from target/fmu/VSHP.fmu into
/// target/bench/.
pub fn unpack_fmu(fmu: &Path, tag: &str) -> (PathBuf, String) {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).expect("open the FMU"))
        .expect("FMU is a zip");
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .expect("modelDescription.xml")
        .read_to_string(&mut xml)
        .expect("read modelDescription.xml");
    let guid = xml
        .split("guid=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .expect("guid attribute")
        .to_string();
    let mut so = Vec::new();
    zip.by_name("binaries/linux64/VSHP.so")
        .expect("binaries/linux64/VSHP.so")
        .read_to_end(&mut so)
        .expect("read the binary");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench");
    std::fs::create_dir_all(&dir).expect("target/bench");
    let path = dir.join(format!("VSHP-{tag}-{}.so", std::process::id()));
    std::fs::write(&path, so).expect("write the binary");
    (path, guid)
}

/// The rlib's GUID (the one compiled into `vshp`).
pub fn rlib_guid() -> String {
    <vshp::Model as fmi2_export::model::FmuModel>::GUID.to_string()
}

/// Quiet logger. The standard's logger is variadic; the FMU always calls it
/// as (…, "%s", message), which on x86_64 System V passes the same registers
/// as this fixed-arity function.
unsafe extern "C" fn logger(
    _env: *mut c_void,
    _name: *const c_char,
    _status: u32,
    _category: *const c_char,
    _fmt: *const c_char,
    _msg: *const c_char,
) {
}

fn callbacks() -> &'static fmi2CallbackFunctions {
    let fixed: unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        u32,
        *const c_char,
        *const c_char,
        *const c_char,
    ) = logger;
    // SAFETY: see `logger`.
    let logger: abi::fmi2CallbackLogger = unsafe { std::mem::transmute(fixed) };
    Box::leak(Box::new(fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }))
}

/// Structural choice of one run.
#[derive(Clone, Copy, Debug)]
pub struct Config {
    pub turbine: i32,
    pub penstock: i32,
    pub tanh_order: i32,
    /// 1 adaptive, 2 RK4.
    pub solver: i32,
}

impl Config {
    pub const EULER_WAVE: Config = Config {
        turbine: 1,
        penstock: 2,
        tanh_order: 1,
        solver: 1,
    };
    pub fn name(&self) -> String {
        let t = ["euler", "ieee", "hygov", "linearised"][self.turbine as usize - 1];
        let p = match self.penstock {
            1 => "rigid".to_string(),
            2 => "wave".to_string(),
            _ => format!("tanh{}", self.tanh_order),
        };
        let s = if self.solver == 1 { "adaptive" } else { "rk4" };
        format!("{t}/{p}/{s}")
    }
}

/// One FMU instance in scenario S2.
pub struct Plant {
    api: Api,
    c: fmi2Component,
    pub t: f64,
    outputs: [f64; 3],
}

pub const DT: f64 = 0.01;
pub const STEPS: usize = 30_000; // 300 s
pub const STEP_AT: usize = 500; // t = 5 s
pub const OUTPUT_VRS: [u32; 3] = [Var::omega as u32, Var::P_m as u32, Var::g as u32];

impl Plant {
    /// Instantiated, parameterised and initialised at P_g = 0.9 (S2's start).
    pub fn new(api: Api, guid: &str, cfg: Config) -> Plant {
        let name = CString::new("bench").unwrap();
        let guid = CString::new(guid).unwrap();
        let res = CString::new("file:///tmp").unwrap();
        unsafe {
            let c = (api.instantiate)(
                name.as_ptr(),
                abi::fmi2CoSimulation,
                guid.as_ptr(),
                res.as_ptr(),
                callbacks(),
                0,
                0,
            );
            assert!(!c.is_null(), "fmi2Instantiate");
            assert_eq!((api.setup_experiment)(c, 1, 1e-6, 0.0, 1, 300.0), OK);
            assert_eq!((api.enter_initialization_mode)(c), OK);
            // The penstock and its order only where used (else a warning).
            let mut settings = vec![(Var::turbine_model, cfg.turbine), (Var::solver, cfg.solver)];
            if cfg.turbine <= 2 {
                settings.push((Var::penstock_model, cfg.penstock));
                if cfg.penstock == 3 {
                    settings.push((Var::tanh_order, cfg.tanh_order));
                }
            }
            let vrs: Vec<u32> = settings.iter().map(|&(v, _)| v as u32).collect();
            let vals: Vec<i32> = settings.iter().map(|&(_, x)| x).collect();
            assert_eq!(
                (api.set_integer)(c, vrs.as_ptr(), vrs.len(), vals.as_ptr()),
                OK
            );
            let p0 = 0.9f64;
            assert_eq!((api.set_real)(c, &(Var::P_g as u32), 1, &p0), OK);
            assert_eq!((api.exit_initialization_mode)(c), OK);
            Plant {
                api,
                c,
                t: 0.0,
                outputs: [0.0; 3],
            }
        }
    }

    /// Communication step `k` of S2 (0-based): the load step at t = 5 s, one
    /// fmi2DoStep of 10 ms, and the outputs a master would read.
    #[inline]
    pub fn step(&mut self, k: usize) {
        unsafe {
            if k == STEP_AT {
                let p1 = 0.3f64;
                assert_eq!((self.api.set_real)(self.c, &(Var::P_g as u32), 1, &p1), OK);
            }
            let status = (self.api.do_step)(self.c, self.t, DT, 1);
            assert_eq!(status, OK, "fmi2DoStep at t = {}", self.t);
            self.t = (k + 1) as f64 * DT;
            (self.api.get_real)(
                self.c,
                OUTPUT_VRS.as_ptr(),
                OUTPUT_VRS.len(),
                self.outputs.as_mut_ptr(),
            );
        }
    }

    /// fmi2DoStep alone (no set/get), for the bare cost.
    #[inline]
    pub fn do_step_only(&mut self, k: usize) -> u32 {
        unsafe {
            if k == STEP_AT {
                let p1 = 0.3f64;
                (self.api.set_real)(self.c, &(Var::P_g as u32), 1, &p1);
            }
            let s = (self.api.do_step)(self.c, self.t, DT, 1);
            self.t = (k + 1) as f64 * DT;
            s
        }
    }

    pub fn outputs(&self) -> [f64; 3] {
        self.outputs
    }
}

impl Drop for Plant {
    fn drop(&mut self) {
        unsafe { (self.api.free_instance)(self.c) }
    }
}
