//! The interface table of Generator.fmu (value reference = position).
//! A crate of its own so that build.rs can read it as a build-dependency
//! (for modelDescription.xml) and the runtime as a dependency.
#![forbid(unsafe_code)]

use fmi2_export::vardef::{Causality, Initial, VarDef, Variability};

#[rustfmt::skip]
mod structure;
/// The ModelStructure, computed from the model (see the file).
pub use structure::MODEL_STRUCTURE;

#[allow(clippy::too_many_arguments)] // one row of the table, named in order
const fn real(
    name: &'static str,
    vr: u32,
    causality: Causality,
    variability: Variability,
    start: Option<f64>,
    range: (Option<f64>, Option<f64>),
    unit: &'static str,
    description: &'static str,
) -> VarDef {
    let initial = match causality {
        Causality::Parameter => Some(Initial::Exact),
        Causality::Output => Some(Initial::Calculated),
        _ => None,
    };
    VarDef {
        name,
        vr,
        causality,
        variability,
        initial,
        start,
        min: range.0,
        max: range.1,
        unit: Some(unit),
        description,
        ..VarDef::REAL
    }
}

use Causality::{Input, Output, Parameter};
use Variability::{Continuous, Fixed, Tunable};

pub const K_F: u32 = 0;
pub const DZ: u32 = 1;
pub const H_V: u32 = 2;
pub const T_F: u32 = 3;
pub const T_P: u32 = 4;
pub const P_MIN: u32 = 5;
pub const P_MAX: u32 = 6;
pub const OMEGA_GUARD: u32 = 7;
pub const OMEGA_TRIP: u32 = 8;
pub const P_RATE: u32 = 9;
pub const P_STEP: u32 = 10;
pub const T_STEP: u32 = 11;
pub const F_GRID: u32 = 12;
pub const P_REF: u32 = 13;
pub const OMEGA: u32 = 14;
pub const P_G: u32 = 15;
pub const P_E: u32 = 16;
pub const P_STAR: u32 = 17;
pub const P_DROOP: u32 = 18;
pub const P_INERTIA: u32 = 19;
pub const P_LIM: u32 = 20;
pub const F_M: u32 = 21;
pub const T_G: u32 = 22;
pub const T_BOOST: u32 = 23;
pub const P_RATE_BACK: u32 = 24;
pub const P_AVAIL: u32 = 25;
pub const P_SUST: u32 = 26;
pub const BOOST_REMAINING: u32 = 27;
pub const P_TURBINE: u32 = 28;
pub const P_FFR: u32 = 29;
pub const F_FFR: u32 = 30;
pub const T_FFR_HOLD: u32 = 31;
pub const FFR_RAMP: u32 = 32;
pub const T_FFR_REARM: u32 = 33;
pub const P_FFR_OUT: u32 = 34;
pub const P_PUMP_MIN: u32 = 35;
pub const P_PUMP_MAX: u32 = 36;
pub const PUMP_MARGIN: u32 = 37;

pub const VARIABLES: &[VarDef] = &[
    real(
        "K_f",
        K_F,
        Parameter,
        Tunable,
        Some(20.0),
        (Some(0.0), Some(1000.0)),
        "1",
        "Droop gain: pu of power per pu of frequency deviation (20 = 5 % droop)",
    ),
    real(
        "dz",
        DZ,
        Parameter,
        Tunable,
        Some(0.0),
        (Some(0.0), Some(0.5)),
        "1",
        "Dead band of the droop on 1 - f_grid (pu of frequency); the droop starts from zero at its edge",
    ),
    real(
        "H_v",
        H_V,
        Parameter,
        Tunable,
        Some(0.0),
        (Some(0.0), Some(100.0)),
        "s",
        "Virtual inertia constant: adds -2*H_v*df_m/dt to the set-point (0 = off)",
    ),
    real(
        "T_f",
        T_F,
        Parameter,
        Tunable,
        Some(0.02),
        (Some(1e-4), Some(10.0)),
        "s",
        "Time constant of the frequency filter f_m whose derivative the virtual inertia uses",
    ),
    real(
        "T_p",
        T_P,
        Parameter,
        Tunable,
        Some(0.1),
        (Some(1e-4), Some(100.0)),
        "s",
        "Time constant of the converter's power control (first-order lag)",
    ),
    real(
        "P_min",
        P_MIN,
        Parameter,
        Tunable,
        Some(0.0),
        (Some(-10.0), Some(10.0)),
        "1",
        "Lower power limit in generating mode (P_ref >= 0; pu); the speed guard wins over it \
         (below omega_trip the converter draws P_turbine even if P_min is higher); not applied \
         in pump mode (P_ref < 0), where P_pump_min is the floor",
    ),
    real(
        "P_max",
        P_MAX,
        Parameter,
        Tunable,
        Some(1.1),
        (Some(0.0), Some(10.0)),
        "1",
        "Converter power rating (pu of the plant's P_R), in both directions: the upper limit of \
         P_g in generating mode, the largest absorbed power -P_g in pump mode (P_ref < 0)",
    ),
    real(
        "omega_guard",
        OMEGA_GUARD,
        Parameter,
        Tunable,
        Some(0.9),
        (Some(0.0), Some(3.0)),
        "1",
        "Speed guard: full power P_max at and above this speed, falling linearly to the turbine's \
         P_turbine at omega_trip (pu)",
    ),
    real(
        "omega_trip",
        OMEGA_TRIP,
        Parameter,
        Tunable,
        Some(0.8),
        (Some(0.0), Some(3.0)),
        "1",
        "Speed guard: at and below this speed the converter draws at most P_turbine (within [0, P_max]), \
         so the shaft stops decelerating; linear up to P_max at omega_guard (pu; 0 = guard off); \
         off in pump mode",
    ),
    real(
        "P_rate",
        P_RATE,
        Parameter,
        Tunable,
        Some(1.0),
        (Some(1e-6), Some(1e6)),
        "1/s",
        "Ramp limit of the drawn power |dP_g/dt| (pu/s)",
    ),
    real(
        "P_step",
        P_STEP,
        Parameter,
        Fixed,
        Some(0.0),
        (Some(-10.0), Some(10.0)),
        "1",
        "Built-in set-point step: P_ref + P_step from t = t_step on (pu), for runs without a master",
    ),
    real(
        "t_step",
        T_STEP,
        Parameter,
        Fixed,
        Some(5.0),
        (None, None),
        "s",
        "Time of the built-in set-point step",
    ),
    real(
        "f_grid",
        F_GRID,
        Input,
        Continuous,
        Some(1.0),
        (Some(0.5), Some(1.5)),
        "1",
        "Grid frequency (pu, 1 = nominal)",
    ),
    real(
        "P_ref",
        P_REF,
        Input,
        Continuous,
        Some(0.5),
        (Some(-10.0), Some(10.0)),
        "1",
        "Power set-point before droop and virtual inertia (pu of P_R); its sign sets the mode: \
         >= 0 generating, < 0 pumping (absorbed power -P_ref)",
    ),
    real(
        "omega",
        OMEGA,
        Input,
        Continuous,
        Some(1.0),
        (Some(0.0), Some(3.0)),
        "1",
        "Turbine speed from the plant model, for the speed guard (pu of n_R)",
    ),
    real(
        "P_g",
        P_G,
        Output,
        Continuous,
        None,
        (None, None),
        "1",
        "Power drawn from the shaft (pu of P_R): connect to VSHP.P_g",
    ),
    real(
        "P_e",
        P_E,
        Output,
        Continuous,
        None,
        (None, None),
        "1",
        "Power delivered to the grid (pu; lossless, equals P_g)",
    ),
    real(
        "P_star",
        P_STAR,
        Output,
        Continuous,
        None,
        (None, None),
        "1",
        "Set-point P_sust + virtual inertia + FFR, before the power limits (pu)",
    ),
    real(
        "P_droop",
        P_DROOP,
        Output,
        Continuous,
        None,
        (None, None),
        "1",
        "Droop share K_f*dz(1 - f_grid) of the set-point (pu)",
    ),
    real(
        "P_inertia",
        P_INERTIA,
        Output,
        Continuous,
        None,
        (None, None),
        "1",
        "Virtual inertia share -2*H_v*df_m/dt of the set-point (pu)",
    ),
    real(
        "P_lim",
        P_LIM,
        Output,
        Continuous,
        None,
        (None, None),
        "1",
        "Present upper power limit (pu): min(P_max, P_guard(omega, P_turbine)) in generating \
         mode, -P_pump_min in pump mode",
    ),
    real(
        "f_m",
        F_M,
        Output,
        Continuous,
        None,
        (None, None),
        "1",
        "Filtered grid frequency (pu)",
    ),
    real(
        "T_g",
        T_G,
        Output,
        Continuous,
        None,
        (None, None),
        "1",
        "Electromagnetic torque P_g/omega (pu)",
    ),
    // The capability bound, appended so that earlier value references stay.
    real(
        "t_boost",
        T_BOOST,
        Parameter,
        Tunable,
        Some(10.0),
        (Some(0.0), Some(600.0)),
        "s",
        "Longest time the droop above P_avail may draw on the shaft's kinetic energy; \
         re-granted once P_ref + droop has stayed at or below P_avail this long",
    ),
    real(
        "P_rate_back",
        P_RATE_BACK,
        Parameter,
        Tunable,
        Some(0.2),
        (Some(1e-6), Some(100.0)),
        "1/s",
        "Rate at which the droop above P_avail is taken back after t_boost (pu/s)",
    ),
    real(
        "P_avail",
        P_AVAIL,
        Input,
        Continuous,
        Some(1e3),
        (None, None),
        "1",
        "Largest steady power the turbine can give now (pu; connect to VSHP.P_avail): \
         bounds P_ref + droop, never below P_min, in generating mode only; the default 1e3 means \
         unconnected",
    ),
    real(
        "P_sust",
        P_SUST,
        Output,
        Continuous,
        None,
        (None, None),
        "1",
        "Sustained part P_ref + droop after the capability bound P_avail (pu)",
    ),
    real(
        "boost_remaining",
        BOOST_REMAINING,
        Output,
        Continuous,
        None,
        (None, None),
        "s",
        "Seconds of boost above P_avail the unit can still give (t_boost when armed, 0 after the hold)",
    ),
    // The speed guard's floor, appended likewise.
    real(
        "P_turbine",
        P_TURBINE,
        Input,
        Continuous,
        Some(0.0),
        (Some(-10.0), Some(10.0)),
        "1",
        "The turbine's mechanical power (pu of P_R; connect to VSHP.P_m): the speed guard takes the \
         power down to it, within [0, P_max], not to zero, so the shaft stops decelerating at \
         omega_trip; the default 0 means unconnected (the guard down to zero)",
    ),
    // The fast frequency reserve, appended likewise.
    real(
        "P_ffr",
        P_FFR,
        Parameter,
        Fixed,
        Some(0.0),
        (Some(0.0), Some(1.1)),
        "1",
        "Fast frequency reserve: the power step when f_grid falls to f_ffr (pu of P_R; 0 = off); \
         like the virtual inertia not bounded by P_avail",
    ),
    real(
        "f_ffr",
        F_FFR,
        Parameter,
        Fixed,
        Some(0.994),
        (Some(0.9), Some(1.0)),
        "1",
        "Activation level of the FFR on the raw f_grid (pu; 0.994 = 49.7 Hz at 50 Hz)",
    ),
    real(
        "t_ffr_hold",
        T_FFR_HOLD,
        Parameter,
        Fixed,
        Some(5.0),
        (Some(0.0), Some(600.0)),
        "s",
        "Support duration of the FFR: P_ffr is held this long from the trigger",
    ),
    real(
        "ffr_ramp",
        FFR_RAMP,
        Parameter,
        Fixed,
        Some(0.2),
        (Some(1e-6), Some(100.0)),
        "1/s",
        "Deactivation rate of the FFR after the hold, as a fraction of P_ffr per second",
    ),
    real(
        "t_ffr_rearm",
        T_FFR_REARM,
        Parameter,
        Fixed,
        Some(900.0),
        (Some(0.0), Some(1e6)),
        "s",
        "Time from the end of the FFR's deactivation until it can trigger again",
    ),
    real(
        "P_ffr_out",
        P_FFR_OUT,
        Output,
        Continuous,
        None,
        (None, None),
        "1",
        "FFR share of the set-point: P_ffr from the trigger for t_ffr_hold, then ramped to 0 \
         at ffr_ramp*P_ffr per second (pu)",
    ),
    // The pump's operating zone, appended likewise.
    real(
        "P_pump_min",
        P_PUMP_MIN,
        Input,
        Continuous,
        Some(0.0),
        (Some(0.0), None),
        "1",
        "Least power the pump may absorb (pu of P_R, positive; connect to VSHP.P_pump_min): in \
         pump mode (P_ref < 0) P_g stays at or below -P_pump_min; unused in generating mode; \
         the default 0 means unconnected",
    ),
    real(
        "P_pump_max",
        P_PUMP_MAX,
        Input,
        Continuous,
        Some(1e3),
        (Some(0.0), None),
        "1",
        "Largest power the pump may absorb (pu of P_R, positive; connect to VSHP.P_pump_max): in \
         pump mode (P_ref < 0) P_g stays at or above -min(P_max, P_pump_max); unused in \
         generating mode; the default 1e3 means unconnected",
    ),
    real(
        "pump_margin",
        PUMP_MARGIN,
        Parameter,
        Tunable,
        Some(0.02),
        (Some(0.0), Some(1.0)),
        "1",
        "Fraction of the pump's zone kept inside it: in pump mode the absorbed power stays \
         within [P_pump_min*(1 + pump_margin), P_pump_max*(1 - pump_margin)], since the speed \
         overshoots a little when it settles at a zone limit (the shaft with the waterway's \
         slow mode) and VSHP stops a run that leaves the zone",
    ),
];
