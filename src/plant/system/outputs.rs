//! The user-facing outputs of docs/model.md §9, from the algebraics: the
//! plant's quantities in physical units and the efficiencies.
#![allow(non_snake_case)]

use super::Algebraics;
use crate::numerics::dual::Real;
use crate::plant::{shaft, OperatingMode, Parameters};

/// User-facing outputs of docs/model.md §9.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs<R = f64> {
    pub omega: R,
    pub speed_rpm: R,
    pub P_m: R,
    pub P_m_MW: R,
    pub T_m: R,
    pub q: R,
    pub Q: R,
    pub h: R,
    pub H: R,
    pub h_j: R,
    pub x_st: R,
    pub q_hr: R,
    pub q_in: R,
    pub q_t: R,
    pub h_t: R,
    pub g: R,
    pub g_ref: R,
    pub kappa: R,
    pub eta_h: R,
    pub eta_total: R,
}

impl<R: Real> Outputs<R> {
    pub fn new(p: &Parameters, mode: OperatingMode, a: &Algebraics<R>) -> Outputs<R> {
        let P_R = p.P_R();
        Outputs {
            omega: a.omega,
            speed_rpm: a.omega * p.n_R,
            P_m: a.P_m,
            P_m_MW: a.P_m * (P_R * 1e-6),
            T_m: shaft::torque(a.P_m, a.omega),
            q: a.q,
            Q: a.q * p.Q_R,
            h: a.h,
            H: a.h * p.H_R,
            h_j: a.h_j,
            x_st: a.x_st,
            q_hr: a.q_hr,
            q_in: a.q_in,
            q_t: a.q_t,
            h_t: a.h_t,
            g: a.g,
            g_ref: a.g_ref,
            kappa: a.kappa,
            eta_h: a.eta_h,
            // Mechanical power over the hydraulic power of the flow at the
            // reservoir's gross head h_0.
            eta_total: if mode == OperatingMode::Pumping {
                // Pumping: the hydraulic power lifted to the reservoir's
                // gross head over the shaft power absorbed.
                if a.P_m.re() < 0.0 {
                    a.q * a.h_0 * p.P_hyd_base() / (a.P_m * P_R)
                } else {
                    R::cst(0.0)
                }
            } else if a.q.re() > 0.0 {
                a.P_m * P_R / (a.q * a.h_0 * p.P_hyd_base())
            } else {
                R::cst(0.0)
            },
        }
    }
}
