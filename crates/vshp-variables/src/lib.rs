//! The FMU's interface: the single table from which modelDescription.xml
//! (written by build.rs) and the runtime's value references both come. A
//! crate of its own so that build.rs reads it as a build-dependency and
//! the runtime as a dependency.
//!
//! Value reference = position in the table, so the enum `Var` *is* the list
//! of value references. Names are the contract of docs/model.md §9.
#![forbid(unsafe_code)]

use fmi2_export::vardef::{Causality, Initial, Kind, UnitDef, VarDef, Variability};

#[rustfmt::skip]
mod structure;
/// The ModelStructure, computed from the model (see the file).
pub use structure::MODEL_STRUCTURE;

/// Largest lumped-tanh order n; the FMU always declares 2*N_MAX+2 tanh states.
pub const TANH_ORDER_MAX: usize = 8;

/// numberOfEventIndicators: the governor's six switching functions
/// (docs/model.md §6), then the pump's three (§16).
pub const EVENT_INDICATORS: usize = 9;

pub const UNITS: &[UnitDef] = &[
    unit("1", 0, 0, 0, 0, 1.0, Some(("%", 100.0, 0.0))),
    unit("s", 0, 0, 1, 0, 1.0, None),
    unit("1/s", 0, 0, -1, 0, 1.0, None),
    unit("m", 0, 1, 0, 0, 1.0, None),
    unit("m3/s", 0, 3, -1, 0, 1.0, None),
    unit("kg/m3", 1, -3, 0, 0, 1.0, None),
    unit("m/s2", 0, 1, -2, 0, 1.0, None),
    unit(
        "rad",
        0,
        0,
        0,
        1,
        1.0,
        Some(("deg", 180.0 / std::f64::consts::PI, 0.0)),
    ),
    unit("W", 1, 2, -3, 0, 1.0, Some(("MW", 1e-6, 0.0))),
    unit("MW", 1, 2, -3, 0, 1e6, None),
    unit("rpm", 0, 0, -1, 1, std::f64::consts::PI / 30.0, None),
];

const fn unit(
    name: &'static str,
    kg: i32,
    m: i32,
    s: i32,
    rad: i32,
    factor: f64,
    display: Option<(&'static str, f64, f64)>,
) -> UnitDef {
    UnitDef {
        name,
        kg,
        m,
        s,
        rad,
        factor,
        display,
    }
}

const BLANK: VarDef = VarDef::REAL;

const fn parameter(
    variability: Variability,
    start: f64,
    min: f64,
    max: f64,
    unit: &'static str,
    description: &'static str,
) -> VarDef {
    VarDef {
        causality: Causality::Parameter,
        variability,
        initial: Some(Initial::Exact),
        start: Some(start),
        min: Some(min),
        max: Some(max),
        unit: Some(unit),
        description,
        ..BLANK
    }
}

/// A parameter fixed after initialisation.
const fn fixed(start: f64, min: f64, max: f64, unit: &'static str, d: &'static str) -> VarDef {
    parameter(Variability::Fixed, start, min, max, unit, d)
}

/// A parameter the host may change between communication steps.
const fn tunable(start: f64, min: f64, max: f64, unit: &'static str, d: &'static str) -> VarDef {
    parameter(Variability::Tunable, start, min, max, unit, d)
}

/// A structural (Integer) parameter, fixed at instantiation.
const fn structural(start: i32, min: i32, max: i32, d: &'static str) -> VarDef {
    VarDef {
        kind: Kind::Integer,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
        start: Some(start as f64),
        min: Some(min as f64),
        max: Some(max as f64),
        description: d,
        ..BLANK
    }
}

const fn calculated(unit: &'static str, d: &'static str) -> VarDef {
    VarDef {
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Calculated),
        unit: Some(unit),
        description: d,
        ..BLANK
    }
}

const fn input(start: f64, min: f64, max: f64, d: &'static str) -> VarDef {
    VarDef {
        causality: Causality::Input,
        start: Some(start),
        min: Some(min),
        max: Some(max),
        unit: Some("1"),
        description: d,
        ..BLANK
    }
}

const fn output(unit: &'static str, d: &'static str) -> VarDef {
    VarDef {
        causality: Causality::Output,
        initial: Some(Initial::Calculated),
        unit: Some(unit),
        description: d,
        ..BLANK
    }
}

/// An output shown in percent by tools that honour display units.
const fn output_pct(d: &'static str) -> VarDef {
    VarDef {
        display_unit: Some("%"),
        ..output("1", d)
    }
}

/// The time derivative of the continuous state `of` (Model Exchange).
const fn derivative(of: &'static str, d: &'static str) -> VarDef {
    VarDef {
        initial: Some(Initial::Calculated),
        unit: Some("1/s"),
        description: d,
        derivative_of: Some(of),
        ..BLANK
    }
}

/// A continuous state of the plant, exposed for inspection.
const fn state(d: &'static str) -> VarDef {
    VarDef {
        initial: Some(Initial::Calculated),
        unit: Some("1"),
        description: d,
        ..BLANK
    }
}

macro_rules! variables {
    ($($name:ident => $def:expr;)*) => {
        /// Value references, in table order.
        #[allow(non_camel_case_types)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[repr(u32)]
        pub enum Var { $($name,)* }

        pub const VARIABLES: &[VarDef] = &[$($def.named(stringify!($name), Var::$name as u32),)*];

        /// `Var` by value reference.
        pub const VARS: &[Var] = &[$(Var::$name,)*];
    };
}

const BIG: f64 = 1e6;

variables! {
    // Structural parameters (docs/model.md §9).
    turbine_model => structural(1, 1, 4, "Turbine model: 1 Euler, 2 IEEE, 3 Hygov, 4 Linearised");
    penstock_model => structural(2, 1, 3, "Penstock model: 1 rigid, 2 travelling_wave, 3 lumped_tanh");
    shaft_model => structural(1, 1, 2, "Shaft: 1 internal (inertia in the FMU), 2 external (input omega_shaft)");
    solver => structural(1, 1, 2, "Integrator: 1 adaptive Dormand-Prince 5(4), 2 fixed-step RK4");
    tanh_order => structural(1, 1, TANH_ORDER_MAX as i32, "Order n of the lumped tanh penstock (2n+2 states)");
    max_step => fixed(0.01, 1e-6, 1.0, "s", "Upper bound of the internal step; the tolerance sets the accuracy, so this need not be small (RK4 steps at rk4_step)");
    // Bases (docs/model.md §1).
    Q_R => fixed(170.0, 1e-3, BIG, "m3/s", "Plant rated flow (base of q)");
    H_R => fixed(425.0, 1e-3, BIG, "m", "Plant rated head (base of h)");
    Q_Rt => fixed(153.0, 1e-3, BIG, "m3/s", "Turbine rated flow (base of q_t)");
    H_Rt => fixed(425.0, 1e-3, BIG, "m", "Turbine rated head (base of h_t)");
    n_R => fixed(750.0, 1e-3, BIG, "rpm", "Rated speed (omega = 1)");
    rho => fixed(1000.0, 1.0, 2000.0, "kg/m3", "Water density");
    g_grav => fixed(9.81, 0.1, 100.0, "m/s2", "Gravitational acceleration");
    // Waterway (docs/model.md §2, §3).
    T_w => fixed(1.211, 1e-3, 100.0, "s", "Penstock water starting time");
    T_e => fixed(0.126, 1e-4, 10.0, "s", "Penstock wave travel time L/a");
    f_p1 => fixed(0.049, 0.0, 10.0, "1", "Penstock friction coefficient");
    f_p0 => fixed(0.036, 0.0, 10.0, "1", "Surge tank throttle loss coefficient");
    C_s => fixed(0.099, 1e-6, 1e6, "s", "Surge tank storage constant");
    T_w2 => fixed(4.34, 1e-3, 1000.0, "s", "Headrace tunnel water starting time");
    f_p2 => fixed(0.020, 0.0, 10.0, "1", "Headrace tunnel friction coefficient");
    // IEEE and Hygov turbine.
    A_t => fixed(1.075, 1e-3, 10.0, "1", "Turbine gain (IEEE, Hygov)");
    q_nl => fixed(0.07, 0.0, 1.0, "1", "No-load flow (IEEE, Hygov)");
    D_t => fixed(0.5, 0.0, 10.0, "1", "Turbine speed damping (IEEE, Hygov)");
    // Euler turbine.
    psi => fixed(0.376, 0.0, 10.0, "1", "Euler turbine constant psi (runner outlet)");
    xi => fixed(0.906, 1e-3, 10.0, "1", "Euler turbine constant xi (runner inlet)");
    alpha_1R => fixed(0.738, 1e-3, std::f64::consts::FRAC_PI_2, "rad", "Guide vane outlet angle at the rated point");
    sigma => fixed(0.369, 0.0, 10.0, "1", "Euler turbine centrifugal head constant");
    T_wt => fixed(1.211, 1e-3, 100.0, "s", "Water starting time of the Euler momentum equation (docs/model.md D7)");
    // Shaft.
    T_a => fixed(20.0, 1e-3, 1000.0, "s", "Mechanical starting time of turbine and generator");
    omega_min => fixed(0.2, 0.0, 10.0, "1", "Lowest speed before the simulation stops (stall)");
    omega_max => fixed(2.0, 0.0, 10.0, "1", "Highest speed before the simulation stops (runaway)");
    // Governor (docs/model.md §6).
    k_p => tunable(1.80, 0.0, 100.0, "1", "Governor proportional gain");
    k_i => tunable(0.172, 0.0, 100.0, "1/s", "Governor integral gain");
    k_d => tunable(0.696, 0.0, 100.0, "s", "Governor derivative gain (on measured speed)");
    T_G => fixed(0.5, 1e-4, 100.0, "s", "Guide vane servo time constant");
    g_rate => tunable(0.05, 1e-6, 100.0, "1/s", "Guide vane rate limit, both directions");
    g_min => tunable(0.0, 0.0, 1.0, "1", "Lower guide vane limit");
    g_max => tunable(1.0, 0.0, 1.0, "1", "Upper guide vane limit");
    T_d => fixed(0.0, 0.0, 100.0, "s", "Derivative filter time constant (0: exact derivative; otherwise at least 1e-4 s)");
    // Calculated parameters.
    Z_0 => calculated("1", "Penstock surge impedance T_w/T_e");
    P_R => calculated("W", "Rated power eta_R*rho*g_grav*Q_Rt*H_Rt");
    eta_R => calculated("1", "Euler hydraulic efficiency at the rated point xi/cos(alpha_1R) - psi");
    // Inputs (docs/model.md §5).
    P_g => input(0.6, -2.0, 2.0, "Power drawn by the generator/converter (pu of P_R)");
    omega_ref => input(1.0, 0.2, 2.0, "Speed reference of the governor (pu of n_R)");
    omega_shaft => input(1.0, 0.0, 3.0, "Shaft speed from an external generator model (shaft_model = 2)");
    // Outputs (docs/model.md §9).
    omega => output("1", "Turbine speed (pu of n_R)");
    speed_rpm => output("rpm", "Turbine speed");
    P_m => output("1", "Mechanical power (pu of P_R)");
    P_m_MW => output("MW", "Mechanical power");
    T_m => output("1", "Mechanical torque P_m/omega (pu)");
    q => output("1", "Turbine flow (pu of Q_R)");
    Q => output("m3/s", "Turbine flow");
    h => output("1", "Head at the turbine inlet (pu of H_R)");
    H => output("m", "Head at the turbine inlet");
    h_j => output("1", "Head at the tunnel/surge tank/penstock junction");
    x_st => output("1", "Surge tank level (pu head)");
    q_hr => output("1", "Headrace tunnel flow");
    q_in => output("1", "Flow entering the penstock");
    q_t => output("1", "Turbine flow in turbine base (pu of Q_Rt)");
    h_t => output("1", "Turbine head in turbine base (pu of H_Rt)");
    g => output_pct("Guide vane opening");
    g_ref => output_pct("Guide vane reference from the governor");
    kappa => output("1", "Opening degree of the turbine g*Q_R/Q_Rt");
    eta_h => output_pct("Hydraulic efficiency of the turbine");
    eta_total => output_pct("Mechanical power over hydraulic power at the reservoir's gross head");
    // States not visible among the outputs.
    x_i => state("Governor integrator state");
    x_d => state("Speed derivative filter state (T_d > 0)");
    x_flow => state("Turbine flow state: q_t (Euler), q (IEEE with rigid penstock, Hygov), x (Linearised); 0 otherwise");
    x_pd_1 => state("Lumped tanh penstock state 1");
    x_pd_2 => state("Lumped tanh penstock state 2");
    x_pd_3 => state("Lumped tanh penstock state 3");
    x_pd_4 => state("Lumped tanh penstock state 4");
    x_pd_5 => state("Lumped tanh penstock state 5");
    x_pd_6 => state("Lumped tanh penstock state 6");
    x_pd_7 => state("Lumped tanh penstock state 7");
    x_pd_8 => state("Lumped tanh penstock state 8");
    x_pd_9 => state("Lumped tanh penstock state 9");
    x_pd_10 => state("Lumped tanh penstock state 10");
    x_pd_11 => state("Lumped tanh penstock state 11");
    x_pd_12 => state("Lumped tanh penstock state 12");
    x_pd_13 => state("Lumped tanh penstock state 13");
    x_pd_14 => state("Lumped tanh penstock state 14");
    x_pd_15 => state("Lumped tanh penstock state 15");
    x_pd_16 => state("Lumped tanh penstock state 16");
    x_pd_17 => state("Lumped tanh penstock state 17");
    x_pd_18 => state("Lumped tanh penstock state 18");
    // Derivatives of the continuous states, in the plant's state order, which is
    // that of the states' value references (Model Exchange).
    der_omega => derivative("omega", "Time derivative of omega");
    der_x_st => derivative("x_st", "Time derivative of x_st");
    der_q_hr => derivative("q_hr", "Time derivative of q_hr");
    der_g => derivative("g", "Time derivative of g");
    der_x_i => derivative("x_i", "Time derivative of x_i");
    der_x_d => derivative("x_d", "Time derivative of x_d");
    der_x_flow => derivative("x_flow", "Time derivative of x_flow");
    der_x_pd_1 => derivative("x_pd_1", "Time derivative of x_pd_1");
    der_x_pd_2 => derivative("x_pd_2", "Time derivative of x_pd_2");
    der_x_pd_3 => derivative("x_pd_3", "Time derivative of x_pd_3");
    der_x_pd_4 => derivative("x_pd_4", "Time derivative of x_pd_4");
    der_x_pd_5 => derivative("x_pd_5", "Time derivative of x_pd_5");
    der_x_pd_6 => derivative("x_pd_6", "Time derivative of x_pd_6");
    der_x_pd_7 => derivative("x_pd_7", "Time derivative of x_pd_7");
    der_x_pd_8 => derivative("x_pd_8", "Time derivative of x_pd_8");
    der_x_pd_9 => derivative("x_pd_9", "Time derivative of x_pd_9");
    der_x_pd_10 => derivative("x_pd_10", "Time derivative of x_pd_10");
    der_x_pd_11 => derivative("x_pd_11", "Time derivative of x_pd_11");
    der_x_pd_12 => derivative("x_pd_12", "Time derivative of x_pd_12");
    der_x_pd_13 => derivative("x_pd_13", "Time derivative of x_pd_13");
    der_x_pd_14 => derivative("x_pd_14", "Time derivative of x_pd_14");
    der_x_pd_15 => derivative("x_pd_15", "Time derivative of x_pd_15");
    der_x_pd_16 => derivative("x_pd_16", "Time derivative of x_pd_16");
    der_x_pd_17 => derivative("x_pd_17", "Time derivative of x_pd_17");
    der_x_pd_18 => derivative("x_pd_18", "Time derivative of x_pd_18");
    // Reservoir level and speed of best efficiency (docs/model.md §12, §12a).
    h_0 => tunable(1.0, 0.5, 1.5, "1", "Reservoir head net of tail water (pu of H_R): the waterway's upstream boundary for Euler, IEEE and Hygov (Linearised ignores it)");
    speed_reference => structural(1, 1, 2, "Speed reference of the governor: 1 the input omega_ref, 2 the speed of best efficiency omega_best(P_g) through the rate limit omega_ref_rate");
    omega_best_min => fixed(0.8, 0.2, 2.0, "1", "Lowest speed the speed of best efficiency is searched from");
    omega_best_max => fixed(1.2, 0.2, 2.0, "1", "Highest speed the speed of best efficiency is searched to");
    omega_ref_rate => tunable(0.01, 1e-6, 10.0, "1/s", "Rate limit of the best-efficiency speed reference (speed_reference = 2)");
    omega_best => output("1", "Speed of best efficiency of the steady state at the present P_g and h_0 (pu of n_R)");
    omega_set => output("1", "Speed reference the governor uses: omega_ref, or the rate-limited omega_best with speed_reference = 2");
    // Closed guide vanes (docs/model.md §4.5, D9); last, so that no value reference moves.
    opening_qs => fixed(1e-3, 1e-6, 0.1, "1", "Opening below which the turbine flow's time constant is bounded (docs/model.md D9); raised to rk4_step/T with RK4");
    rk4_step => fixed(0.005, 1e-6, 1.0, "s", "Fixed internal step of the RK4 solver (solver = 2, which does not read max_step)");
    // Permanent droop and available power (docs/model.md §6, §7.2); last, so that no value reference moves.
    R_p => fixed(0.0, 0.0, 0.2, "1", "Permanent droop of the governor (pu speed per pu opening): e = omega_ref - omega - R_p*(g_ref - g_0), g_0 the initial equilibrium's opening; 0 = none");
    P_avail => output("1", "Largest steady mechanical power at the present speed and reservoir head with g <= g_max (pu of P_R); 0 in pump mode");
    // Pump mode (docs/model.md §16); last, so that no value reference moves.
    operating_mode => structural(1, 1, 2, "Operating mode: 1 generating, 2 pumping (the converter sets the absorbed power -P_g; the governor is off)");
    h_so => fixed(1.34, 0.01, 10.0, "1", "Pump shut-off head at omega = 1 (pu of H_R): h_pump = h_so*omega^2 - c_p*q_p*|q_p|");
    c_p => fixed(0.736, 0.0, 10.0, "1", "Pump head-flow coefficient");
    phi_b => fixed(0.65, 1e-3, 10.0, "1", "Pump best-efficiency flow ratio q_p/omega");
    eta_pmax => fixed(0.92, 0.01, 1.0, "1", "Pump best efficiency: eta_p = eta_pmax*(1 - k_eta*(phi/phi_b - 1)^2)");
    k_eta => fixed(0.8, 0.0, 100.0, "1", "Curvature of the pump's efficiency in phi/phi_b");
    phi_lo => fixed(0.75, 0.0, 10.0, "1", "Lower limit of the pump's zone in phi/phi_b (below it: the unstable part-load saddle)");
    phi_hi => fixed(1.2, 0.0, 10.0, "1", "Upper limit of the pump's zone in phi/phi_b (above it: cavitation)");
    P_pump_rated => fixed(1.1, 1e-3, 10.0, "1", "Motor rating in pump mode: the largest absorbed power -P_g (pu of P_R)");
    g_pump => fixed(1.0, 0.0, 1.0, "1", "Guide vane opening while pumping");
    P_pump_min => output("1", "Smallest steady absorbed power in pump mode at the present reservoir head: at phi/phi_b = phi_lo (pu of P_R); 0 when generating");
    P_pump_max => output("1", "Largest steady absorbed power in pump mode at the present reservoir head: at phi/phi_b = phi_hi, at most P_pump_rated (pu of P_R); 0 when generating");
}
