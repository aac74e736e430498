//! Euler turbine equations (Nielsen; docs/model.md §4, decisions D1, D2, D7).
#![allow(non_snake_case)]

use super::through_opening;
use crate::numerics::dual::Real;

/// Turbine constants and the bases it needs, precomputed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Euler {
    pub psi: f64,
    pub xi: f64,
    pub sigma: f64,
    pub eta_R: f64,
    sin_a1R: f64,
    tan_a1R: f64,
}

/// Operating quantities of the runner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerPower<R = f64> {
    pub m_s: R,
    pub P_m: R,
}

impl Euler {
    pub fn new(psi: f64, xi: f64, alpha_1R: f64, sigma: f64) -> Euler {
        Euler {
            psi,
            xi,
            sigma,
            eta_R: xi / alpha_1R.cos() - psi,
            sin_a1R: alpha_1R.sin(),
            tan_a1R: alpha_1R.tan(),
        }
    }

    /// Centrifugal head sigma*(omega^2 - 1): with D1 it opposes the flow as
    /// speed rises.
    pub fn centrifugal_head<R: Real>(&self, omega: R) -> R {
        (omega * omega - 1.0) * self.sigma
    }

    /// m_s = xi*(q_t/kappa)*(cos(alpha_1) + tan(alpha_1R)*sin(alpha_1)),
    /// alpha_1 = asin(kappa*sin(alpha_1R));
    /// P_m = q_t*(m_s - psi*omega)*omega/eta_R (D2: power form, rated point 1);
    /// q_t/kappa as `through_opening` with the threshold `a_qs` (§4.5).
    pub fn power<R: Real>(&self, q_t: R, kappa: R, omega: R, a_qs: f64) -> EulerPower<R> {
        let s1 = (kappa * self.sin_a1R).min(R::cst(1.0));
        let cos_a1 = (-(s1 * s1) + 1.0).sqrt();
        let m_s = through_opening(q_t, kappa, a_qs) * (cos_a1 + s1 * self.tan_a1R) * self.xi;
        EulerPower {
            m_s,
            P_m: q_t * (m_s - omega * self.psi) * omega / self.eta_R,
        }
    }

    /// eta_h = (m_s - psi*omega)*omega/h_t (0 without head).
    pub fn eta_h<R: Real>(&self, m_s: R, omega: R, h_t: R) -> R {
        if h_t.re() > 0.0 {
            (m_s - omega * self.psi) * omega / h_t
        } else {
            R::cst(0.0)
        }
    }

    /// Steady flow with the waterway's friction F = f_p1 + f_p2 (plant base)
    /// from the reservoir head h_0:
    /// 0 = m*(h_0 - F*r^2*q_t^2) - q_t^2/kappa^2 - sigma*(omega^2 - 1), solved
    /// in a form that is finite at kappa = 0. `m`, `r` as in docs/model.md §1.
    pub fn steady_flow(&self, kappa: f64, omega: f64, m: f64, r: f64, F: f64, h_0: f64) -> f64 {
        let drive = m * h_0 - self.centrifugal_head(omega);
        if drive <= 0.0 {
            return 0.0;
        }
        kappa * (drive / (1.0 + kappa * kappa * m * F * r * r)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rated_point_by_hand() {
        // q_t = 1, h_t = 1, omega = 1, kappa = 1: m_s = xi/cos(alpha_1R),
        // so P_m = (xi/cos(alpha_1R) - psi)/eta_R = 1 and eta_h = eta_R.
        let e = Euler::new(0.376, 0.906, 0.738, 0.369);
        let p = e.power(1.0, 1.0, 1.0, crate::plant::turbine::OPENING_QS);
        assert!((p.m_s - 0.906 / 0.738f64.cos()).abs() < 1e-14);
        assert!((p.P_m - 1.0).abs() < 1e-14);
        assert!((e.eta_h(p.m_s, 1.0, 1.0) - e.eta_R).abs() < 1e-14);
        // and the momentum equation is at rest there without friction (D1).
        let q_t = e.steady_flow(1.0, 1.0, 1.0, 0.9, 0.0, 1.0);
        assert!((q_t - 1.0).abs() < 1e-15);
    }

    #[test]
    fn higher_speed_passes_less_water() {
        let e = Euler::new(0.376, 0.906, 0.738, 0.369);
        let lo = e.steady_flow(0.7, 0.9, 1.0, 0.9, 0.069, 1.0);
        let hi = e.steady_flow(0.7, 1.1, 1.0, 0.9, 0.069, 1.0);
        assert!(hi < lo);
        assert_eq!(e.steady_flow(0.0, 1.0, 1.0, 0.9, 0.069, 1.0), 0.0);
    }
}
