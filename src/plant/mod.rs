//! The hydropower plant of docs/model.md: waterway, penstock, turbine, governor and
//! shaft, as plain Rust that knows nothing of FMI. Symbols are those of
//! docs/model.md (hence the non-snake-case names); everything is per unit.
//! The equations (`system`, `turbine`, ...) see only `Physics`; the solver
//! and its step limits are the `Simulator`'s.
#![allow(non_snake_case)]

pub mod best_speed;
pub mod equilibrium;
pub mod governor;
pub mod penstock;
pub mod pump;
pub mod shaft;
pub mod simulator;
pub mod system;
pub mod turbine;
pub mod waterway;

pub use pump::{OperatingMode, PumpParams};
pub use simulator::{Simulator, StepError};
pub use system::{Outputs, PlantOde};

/// Parameters of docs/model.md §2 plus the bases of §1.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    pub Q_R: f64,
    pub H_R: f64,
    pub Q_Rt: f64,
    pub H_Rt: f64,
    pub n_R: f64,
    pub rho: f64,
    pub g_grav: f64,
    pub T_w: f64,
    pub T_e: f64,
    pub f_p1: f64,
    pub f_p0: f64,
    pub C_s: f64,
    pub T_w2: f64,
    pub f_p2: f64,
    pub A_t: f64,
    pub q_nl: f64,
    pub D_t: f64,
    pub psi: f64,
    pub xi: f64,
    pub alpha_1R: f64,
    pub sigma: f64,
    pub T_wt: f64,
    pub T_a: f64,
    pub omega_min: f64,
    pub omega_max: f64,
    pub governor: governor::GovernorParams,
    /// Reservoir head net of tail water (pu of H_R, docs/model.md §12a).
    pub h_0: f64,
    /// Search range of the speed of best efficiency (docs/model.md §12).
    pub omega_best_min: f64,
    pub omega_best_max: f64,
    /// Rate limit of the best-efficiency speed reference (pu/s).
    pub omega_ref_rate: f64,
    /// The machine as a pump (docs/model.md §16).
    pub pump: PumpParams,
}

impl Default for Parameters {
    /// The paper's appendix table (docs/model.md §2).
    fn default() -> Self {
        Parameters {
            Q_R: 170.0,
            H_R: 425.0,
            Q_Rt: 153.0,
            H_Rt: 425.0,
            n_R: 750.0,
            rho: 1000.0,
            g_grav: 9.81,
            T_w: 1.211,
            T_e: 0.126,
            f_p1: 0.049,
            f_p0: 0.036,
            C_s: 0.099,
            T_w2: 4.34,
            f_p2: 0.020,
            A_t: 1.075,
            q_nl: 0.07,
            D_t: 0.5,
            psi: 0.376,
            xi: 0.906,
            alpha_1R: 0.738,
            sigma: 0.369,
            T_wt: 1.211,
            T_a: 20.0,
            omega_min: 0.2,
            omega_max: 2.0,
            governor: governor::GovernorParams::default(),
            h_0: 1.0,
            omega_best_min: 0.8,
            omega_best_max: 1.2,
            omega_ref_rate: 0.01,
            pump: PumpParams::default(),
        }
    }
}

impl Parameters {
    /// r = Q_Rt/Q_R, so q = r*q_t.
    pub fn r(&self) -> f64 {
        self.Q_Rt / self.Q_R
    }
    /// m = H_R/H_Rt, so h_t = m*h.
    pub fn m(&self) -> f64 {
        self.H_R / self.H_Rt
    }
    /// Euler hydraulic efficiency at the rated point.
    pub fn eta_R(&self) -> f64 {
        self.xi / self.alpha_1R.cos() - self.psi
    }
    /// Penstock surge impedance.
    pub fn Z_0(&self) -> f64 {
        self.T_w / self.T_e
    }
    /// Rated power in W.
    pub fn P_R(&self) -> f64 {
        self.eta_R() * self.rho * self.g_grav * self.Q_Rt * self.H_Rt
    }
    /// The head the turbine works from: h_0, except for the Linearised model,
    /// which has no head (it ignores h_0).
    pub fn gross_head(&self, t: TurbineModel) -> f64 {
        if t == TurbineModel::Linearised {
            1.0
        } else {
            self.h_0
        }
    }
    /// Hydraulic power of the plant base flow at the plant base head, in W:
    /// converts q*h (plant base) to pu of P_R when divided by P_R.
    pub fn P_hyd_base(&self) -> f64 {
        self.rho * self.g_grav * self.Q_R * self.H_R
    }
    /// q*h in plant base to pu of P_R: Q_R*H_R/(eta_R*Q_Rt*H_Rt).
    pub fn pump_base(&self) -> f64 {
        self.Q_R * self.H_R / (self.eta_R() * self.Q_Rt * self.H_Rt)
    }
    /// Friction of tunnel and penstock in series, the steady loss of a
    /// flow through the waterway (the throttle carries none).
    pub fn waterway_friction(&self) -> f64 {
        self.f_p1 + self.f_p2
    }
    /// The steady range of absorbed power while pumping at the present
    /// reservoir head (docs/model.md §16).
    pub fn pump_range(&self) -> Option<pump::PumpRange> {
        self.pump
            .range(self.h_0, self.waterway_friction(), self.pump_base())
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TurbineModel {
    Euler,
    Ieee,
    Hygov,
    Linearised,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PenstockModel {
    Rigid,
    TravellingWave,
    /// Lumped tanh of the given order n (2n+2 states).
    LumpedTanh(usize),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShaftModel {
    Internal,
    External,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SolverChoice {
    /// Dormand-Prince 5(4) with relative and absolute tolerance `tol`.
    Adaptive { tol: f64 },
    /// Classical RK4 with a fixed step.
    Rk4,
}

/// Where the governor's speed reference comes from (docs/model.md §12).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpeedReference {
    /// The input omega_ref.
    Input,
    /// The speed of best efficiency at the present P_g, through a rate limit.
    BestEfficiency,
}

/// Structural choices and the integrator's settings, fixed at
/// instantiation (the FMU's structural parameters). The equations read
/// only the `Physics` the simulator derives from them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Structure {
    /// With `Pumping`, `turbine` is `Euler`: the pump uses its waterway,
    /// its flow state and its equilibrium's state layout.
    pub mode: OperatingMode,
    pub turbine: TurbineModel,
    pub penstock: PenstockModel,
    pub shaft: ShaftModel,
    pub speed_reference: SpeedReference,
    pub solver: SolverChoice,
    /// Upper bound of every internal step (s): not needed for accuracy
    /// (the tolerance controls the error, the wave history included).
    pub max_step: f64,
    /// Opening below which the turbine flow's time constant is bounded
    /// (docs/model.md §4.5, D9).
    pub opening_qs: f64,
    /// The fixed step of RK4 (s), in place of `max_step`: a fixed step must
    /// stay short for stability and accuracy, whatever bounds the adaptive one.
    pub rk4_step: f64,
}

/// The structural choices the plant's equations read: `Structure` without
/// the integrator's settings (`Structure::physics`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Physics {
    pub mode: OperatingMode,
    pub turbine: TurbineModel,
    pub penstock: PenstockModel,
    pub shaft: ShaftModel,
    pub speed_reference: SpeedReference,
    /// Opening below which the turbine flow's time constant is bounded
    /// (docs/model.md §4.5, D9): `opening_qs`, or what the solver needs.
    pub a_qs: f64,
}

impl Default for Structure {
    fn default() -> Self {
        Structure {
            mode: OperatingMode::Generating,
            turbine: TurbineModel::Euler,
            penstock: PenstockModel::TravellingWave,
            shaft: ShaftModel::Internal,
            speed_reference: SpeedReference::Input,
            solver: SolverChoice::Adaptive { tol: 1e-6 },
            max_step: 0.01,
            opening_qs: turbine::OPENING_QS,
            rk4_step: 0.005,
        }
    }
}

impl Structure {
    /// Parameters (by name) that the equations of this structure never read,
    /// each with the reason: a user who set one is told it has no effect.
    pub fn unused_parameters(&self) -> Vec<(&'static str, &'static str)> {
        let mut unused = Vec::new();
        let mut add = |names: &[&'static str], why: &'static str| {
            unused.extend(names.iter().map(|&n| (n, why)));
        };
        if self.mode == OperatingMode::Generating {
            add(
                &[
                    "h_so",
                    "c_p",
                    "phi_b",
                    "eta_pmax",
                    "k_eta",
                    "phi_lo",
                    "phi_hi",
                    "P_pump_rated",
                    "g_pump",
                ],
                "only pump mode (operating_mode = 2) uses it",
            );
        } else {
            add(
                &["turbine_model"],
                "pump mode has its own machine characteristic on the waterway (h_so, c_p, ...)",
            );
            add(
                &[
                    "A_t",
                    "q_nl",
                    "D_t",
                    "sigma",
                    "opening_qs",
                    "k_p",
                    "k_i",
                    "k_d",
                    "T_G",
                    "g_rate",
                    "g_min",
                    "g_max",
                    "T_d",
                    "R_p",
                    "speed_reference",
                    "omega_best_min",
                    "omega_best_max",
                ],
                "in pump mode the converter sets the absorbed power and the governor is off \
                 (guide vanes at g_pump)",
            );
            if self.speed_reference == SpeedReference::BestEfficiency {
                add(
                    &["omega_ref_rate"],
                    "in pump mode the governor has no speed reference",
                );
            }
        }
        let waterway = system::uses_waterway(self.turbine);
        if !waterway {
            add(
                &["penstock_model", "tanh_order", "T_e", "f_p0", "f_p1", "f_p2", "C_s", "T_w2"],
                "the Hygov and Linearised turbines carry their own waterway (a rigid column of T_w)",
            );
        } else {
            if !matches!(self.penstock, PenstockModel::LumpedTanh(_)) {
                add(
                    &["tanh_order"],
                    "only the lumped tanh penstock has an order",
                );
            }
            if self.penstock == PenstockModel::Rigid {
                add(&["T_e"], "the rigid penstock has no wave travel time");
            }
        }
        if self.turbine != TurbineModel::Euler {
            add(&["sigma", "T_wt"], "only the Euler turbine uses it");
        }
        // Pump mode runs on the Euler turbine's waterway and flow state
        // (`Structure::mode`), so what follows holds for it too.
        if matches!(self.turbine, TurbineModel::Euler | TurbineModel::Linearised) {
            add(
                &["A_t", "q_nl", "D_t"],
                "only the IEEE and Hygov turbines use it",
            );
        }
        if self.shaft == ShaftModel::External {
            add(
                &["T_a"],
                "the shaft is external: its inertia belongs to the generator model",
            );
        }
        if self.turbine == TurbineModel::Linearised {
            add(&["h_0"], "the Linearised turbine has no head");
        }
        if !system::uses_orifice_flow(self.turbine, self.penstock) {
            add(
                &["opening_qs"],
                "only a turbine flow behind the opening as a state (Euler, Hygov, IEEE on the rigid penstock) uses it",
            );
        }
        match self.solver {
            SolverChoice::Rk4 => add(&["max_step"], "RK4 takes the fixed step rk4_step"),
            SolverChoice::Adaptive { .. } => add(
                &["rk4_step"],
                "only the RK4 solver (solver = 2) has a fixed step",
            ),
        }
        if self.speed_reference == SpeedReference::Input {
            add(
                &["omega_ref_rate"],
                "only the best-efficiency reference (speed_reference = 2) is rate limited",
            );
        }
        unused
    }
}

/// The plant's inputs (docs/model.md §5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs<R = f64> {
    pub P_g: R,
    pub omega_ref: R,
    pub omega_shaft: R,
}

impl Inputs {
    /// All zero: the rates of held inputs.
    pub const ZERO: Inputs = Inputs {
        P_g: 0.0,
        omega_ref: 0.0,
        omega_shaft: 0.0,
    };
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs {
            P_g: 0.6,
            omega_ref: 1.0,
            omega_shaft: 1.0,
        }
    }
}

/// Largest lumped tanh order; the state vector is planned for it.
pub const TANH_ORDER_MAX: usize = 8;

/// A parameter set that makes no physical sense, named for the user.
#[derive(Clone, Debug, PartialEq)]
pub struct InvalidParameter(pub String);

impl Parameters {
    /// Checks of docs/model.md §8 that involve more than one variable or a
    /// strict bound; single-variable ranges are the interface table's job.
    pub fn validate(&self, s: &Structure) -> Result<(), InvalidParameter> {
        let strictly_positive = [
            ("Q_R", self.Q_R),
            ("H_R", self.H_R),
            ("Q_Rt", self.Q_Rt),
            ("H_Rt", self.H_Rt),
            ("T_w", self.T_w),
            ("T_e", self.T_e),
            ("C_s", self.C_s),
            ("T_w2", self.T_w2),
            ("T_wt", self.T_wt),
            ("T_a", self.T_a),
            ("xi", self.xi),
            ("alpha_1R", self.alpha_1R),
            ("max_step", s.max_step),
            ("rk4_step", s.rk4_step),
        ];
        for (name, v) in strictly_positive {
            if !(v > 0.0 && v.is_finite()) {
                return Err(InvalidParameter(format!(
                    "{name} = {v} is invalid: valid range (0, inf)"
                )));
            }
        }
        let non_negative = [
            ("f_p0", self.f_p0),
            ("f_p1", self.f_p1),
            ("f_p2", self.f_p2),
            ("q_nl", self.q_nl),
            ("D_t", self.D_t),
            ("psi", self.psi),
            ("sigma", self.sigma),
        ];
        for (name, v) in non_negative {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(InvalidParameter(format!(
                    "{name} = {v} is invalid: valid range [0, inf)"
                )));
            }
        }
        if self.omega_best_min >= self.omega_best_max {
            return Err(InvalidParameter(format!(
                "omega_best_min = {} must be below omega_best_max = {}",
                self.omega_best_min, self.omega_best_max
            )));
        }
        if self.omega_min >= self.omega_max {
            return Err(InvalidParameter(format!(
                "omega_min = {} must be below omega_max = {}",
                self.omega_min, self.omega_max
            )));
        }
        if s.turbine == TurbineModel::Euler {
            if self.eta_R() <= 0.0 {
                return Err(InvalidParameter(format!(
                    "eta_R = xi/cos(alpha_1R) - psi = {} must be positive (xi = {}, alpha_1R = {}, psi = {})",
                    self.eta_R(),
                    self.xi,
                    self.alpha_1R,
                    self.psi
                )));
            }
            let kappa_max = self.governor.g_max / self.r();
            let s1 = kappa_max * self.alpha_1R.sin();
            if s.mode == OperatingMode::Generating && s1 > 1.0 {
                return Err(InvalidParameter(format!(
                    "kappa_max*sin(alpha_1R) = {s1} exceeds 1 (kappa_max = g_max*Q_R/Q_Rt = {kappa_max}): \
                     lower g_max to at most {} or change alpha_1R, Q_R, Q_Rt",
                    self.r() / self.alpha_1R.sin()
                )));
            }
        }
        if s.mode == OperatingMode::Pumping {
            self.validate_pump()?;
        }
        self.governor.validate()
    }

    /// A pump zone that exists: ordered limits, a positive efficiency over
    /// it, and a speed that reaches its lower limit at the present head.
    fn validate_pump(&self) -> Result<(), InvalidParameter> {
        let pu = &self.pump;
        if pu.phi_lo >= pu.phi_hi {
            return Err(InvalidParameter(format!(
                "phi_lo = {} must be below phi_hi = {}",
                pu.phi_lo, pu.phi_hi
            )));
        }
        for (name, ratio) in [("phi_lo", pu.phi_lo), ("phi_hi", pu.phi_hi)] {
            let eta = 1.0 - pu.k_eta * (ratio - 1.0) * (ratio - 1.0);
            if eta <= 0.0 {
                return Err(InvalidParameter(format!(
                    "{name} = {ratio} is outside the efficiency parabola: \
                     1 - k_eta*({name} - 1)^2 = {eta} with k_eta = {}; \
                     the zone must keep a positive efficiency",
                    pu.k_eta
                )));
            }
        }
        if self.pump_range().is_none() {
            let F = self.waterway_friction();
            return Err(InvalidParameter(format!(
                "h_so = {} is too low for the zone: the steady flow ratio phi_lo = {} needs \
                 h_so > (c_p + f_p1 + f_p2)*(phi_lo*phi_b)^2 = {}",
                pu.h_so,
                pu.phi_lo,
                (pu.c_p + F) * (pu.phi_lo * pu.phi_b).powi(2)
            )));
        }
        Ok(())
    }
}
#[cfg(test)]
mod tests;
