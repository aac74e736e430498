//! Value references to the plant's parameters, inputs and outputs: the
//! table's values as the plant's types, and which variable is what.

use super::variables::{self, Var, VARIABLES};
use super::{vardef, N};
use crate::numerics::dual::Real;
use crate::plant::governor::GovernorParams;
use crate::plant::{
    Inputs, OperatingMode, Outputs, Parameters, PenstockModel, PumpParams, ShaftModel,
    SolverChoice, SpeedReference, Structure, TurbineModel,
};

/// Input derivatives set by fmi2SetRealInputDerivatives: input i is
/// `values[i] + rate[i]*(t - anchor[i])`; fmi2SetReal of an input resets its
/// rate to zero (the new value starts a new, held, input).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Ramps {
    pub(super) rate: [f64; 3],
    pub(super) anchor: [f64; 3],
}

/// Every parameter and input at its current value (integers exactly as f64),
/// indexed by value reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Values(pub(super) [f64; N]);

pub(super) fn var(vr: u32) -> Var {
    // The layer only passes value references of the table.
    variables::VARS[vr as usize]
}

pub(super) fn is_output(v: Var) -> bool {
    VARIABLES[v as usize].causality == vardef::Causality::Output
}

/// The derivative variables, in the plant's state order.
pub(super) fn is_derivative(v: Var) -> bool {
    (Var::der_omega as usize..=Var::der_x_pd_18 as usize).contains(&(v as usize))
}

/// States not among the outputs, and the derivatives.
pub(super) fn is_state_or_derivative(v: Var) -> bool {
    (Var::x_i as usize..=Var::der_x_pd_18 as usize).contains(&(v as usize))
}

/// Outputs outside the plant's `Outputs`: the speed reference's, and the
/// available power (searched over steady states, not read off the state).
pub(super) fn is_extra_output(v: Var) -> bool {
    matches!(
        v,
        Var::omega_best | Var::omega_set | Var::P_avail | Var::P_pump_min | Var::P_pump_max
    )
}

/// The value of output `v` in `o`.
pub(super) fn output_of<R: Real>(o: &Outputs<R>, v: Var) -> R {
    match v {
        Var::omega => o.omega,
        Var::speed_rpm => o.speed_rpm,
        Var::P_m => o.P_m,
        Var::P_m_MW => o.P_m_MW,
        Var::T_m => o.T_m,
        Var::q => o.q,
        Var::Q => o.Q,
        Var::h => o.h,
        Var::H => o.H,
        Var::h_j => o.h_j,
        Var::x_st => o.x_st,
        Var::q_hr => o.q_hr,
        Var::q_in => o.q_in,
        Var::q_t => o.q_t,
        Var::h_t => o.h_t,
        Var::g => o.g,
        Var::g_ref => o.g_ref,
        Var::kappa => o.kappa,
        Var::eta_h => o.eta_h,
        Var::eta_total => o.eta_total,
        _ => unreachable!("{v:?} is not an output"),
    }
}

/// Position of `v` in the continuous state vector, if it is a state: the
/// states are those the derivative variables name, in their order.
pub(super) fn state_index(v: Var) -> Option<usize> {
    let name = VARIABLES[v as usize].name;
    VARIABLES[Var::der_omega as usize..=Var::der_x_pd_18 as usize]
        .iter()
        .position(|d| d.derivative_of == Some(name))
}

impl Values {
    pub(super) fn v(&self, v: Var) -> f64 {
        self.0[v as usize]
    }

    pub(super) fn parameters(&self) -> Parameters {
        Parameters {
            Q_R: self.v(Var::Q_R),
            H_R: self.v(Var::H_R),
            Q_Rt: self.v(Var::Q_Rt),
            H_Rt: self.v(Var::H_Rt),
            n_R: self.v(Var::n_R),
            rho: self.v(Var::rho),
            g_grav: self.v(Var::g_grav),
            T_w: self.v(Var::T_w),
            T_e: self.v(Var::T_e),
            f_p1: self.v(Var::f_p1),
            f_p0: self.v(Var::f_p0),
            C_s: self.v(Var::C_s),
            T_w2: self.v(Var::T_w2),
            f_p2: self.v(Var::f_p2),
            A_t: self.v(Var::A_t),
            q_nl: self.v(Var::q_nl),
            D_t: self.v(Var::D_t),
            psi: self.v(Var::psi),
            xi: self.v(Var::xi),
            alpha_1R: self.v(Var::alpha_1R),
            sigma: self.v(Var::sigma),
            T_wt: self.v(Var::T_wt),
            T_a: self.v(Var::T_a),
            omega_min: self.v(Var::omega_min),
            omega_max: self.v(Var::omega_max),
            governor: self.governor(),
            h_0: self.v(Var::h_0),
            omega_best_min: self.v(Var::omega_best_min),
            omega_best_max: self.v(Var::omega_best_max),
            omega_ref_rate: self.v(Var::omega_ref_rate),
            pump: PumpParams {
                h_so: self.v(Var::h_so),
                c_p: self.v(Var::c_p),
                phi_b: self.v(Var::phi_b),
                eta_pmax: self.v(Var::eta_pmax),
                k_eta: self.v(Var::k_eta),
                phi_lo: self.v(Var::phi_lo),
                phi_hi: self.v(Var::phi_hi),
                P_rated: self.v(Var::P_pump_rated),
                g_pump: self.v(Var::g_pump),
            },
        }
    }

    pub(super) fn governor(&self) -> GovernorParams {
        GovernorParams {
            k_p: self.v(Var::k_p),
            k_i: self.v(Var::k_i),
            k_d: self.v(Var::k_d),
            T_G: self.v(Var::T_G),
            g_rate: self.v(Var::g_rate),
            g_min: self.v(Var::g_min),
            g_max: self.v(Var::g_max),
            T_d: self.v(Var::T_d),
            R_p: self.v(Var::R_p),
        }
    }

    pub(super) fn structure(&self, tolerance: f64) -> Structure {
        // Codes are range-checked by the layer against the table.
        let code = |v: Var| self.v(v) as i32;
        let mode = match code(Var::operating_mode) {
            1 => OperatingMode::Generating,
            _ => OperatingMode::Pumping,
        };
        Structure {
            mode,
            // The pump runs on the Euler turbine's waterway and flow state.
            turbine: match code(Var::turbine_model) {
                _ if mode == OperatingMode::Pumping => TurbineModel::Euler,
                1 => TurbineModel::Euler,
                2 => TurbineModel::Ieee,
                3 => TurbineModel::Hygov,
                _ => TurbineModel::Linearised,
            },
            penstock: match code(Var::penstock_model) {
                1 => PenstockModel::Rigid,
                2 => PenstockModel::TravellingWave,
                _ => PenstockModel::LumpedTanh(code(Var::tanh_order) as usize),
            },
            shaft: match code(Var::shaft_model) {
                1 => ShaftModel::Internal,
                _ => ShaftModel::External,
            },
            speed_reference: match code(Var::speed_reference) {
                1 => SpeedReference::Input,
                _ => SpeedReference::BestEfficiency,
            },
            solver: match code(Var::solver) {
                1 => SolverChoice::Adaptive { tol: tolerance },
                _ => SolverChoice::Rk4,
            },
            max_step: self.v(Var::max_step),
            opening_qs: self.v(Var::opening_qs),
            rk4_step: self.v(Var::rk4_step),
        }
    }

    pub(super) fn inputs(&self) -> Inputs {
        Inputs {
            P_g: self.v(Var::P_g),
            omega_ref: self.v(Var::omega_ref),
            omega_shaft: self.v(Var::omega_shaft),
        }
    }
}
