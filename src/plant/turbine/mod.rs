//! The four turbine models of docs/model.md §4.
#![allow(non_snake_case)]

pub mod euler;
pub mod hygov;
pub mod ieee;
pub mod linearised;

use crate::numerics::dual::Real;

/// Opening below which the turbine flow equation takes its quasi-static limit.
///
/// A water column T*dq/dt = H - q|q|/a^2 behind an opening a relaxes with the
/// time constant a*T/(2*sqrt(H)), which goes to zero as the guide vanes
/// close; at a = 0 the equation is singular. Below `OPENING_QS` the column's
/// inertia is raised to T*(OPENING_QS/a)^2, bounding that time constant at
/// about OPENING_QS*T/2 (6 ms for T = 1.2 s) so that both integrators stay
/// stable, while flows there are below 1 % of rated. Above it the equation
/// is exact; steady states are unchanged everywhere.
pub const OPENING_QS: f64 = 0.01;

/// dq/dt of T*dq/dt = H - q|q|/a^2, multiplied through by a^2 so that it
/// stays finite at a = 0 (where it drives q to zero), with the floor above.
pub fn orifice_flow_rate<R: Real>(T: f64, a: R, H: R, q: R) -> R {
    let a2 = a * a;
    (a2 * H - q * q.abs()) / (a2.max(R::cst(OPENING_QS * OPENING_QS)) * T)
}

/// q/a, the flow's velocity through the opening, consistent with the floor
/// (zero at a = 0).
pub fn through_opening<R: Real>(q: R, a: R) -> R {
    q * a / (a * a).max(R::cst(OPENING_QS * OPENING_QS))
}

/// P_m = A_t*h*(q - q_nl) - D_t*g*(omega - 1) of IEEE and Hygov (D4: the
/// damping acts on the deviation from rated speed).
pub fn ieee_power<R: Real>(A_t: f64, q_nl: f64, D_t: f64, h: R, q: R, g: R, omega: R) -> R {
    h * (q - q_nl) * A_t - g * (omega - 1.0) * D_t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_above_the_quasi_static_opening() {
        let (T, a, H, q) = (1.211, 0.3, 0.95, 0.28);
        let exact = (H - q * q / (a * a)) / T;
        assert!((orifice_flow_rate(T, a, H, q) - exact).abs() < 1e-15);
        assert!((through_opening(q, a) - q / a).abs() < 1e-15);
    }

    #[test]
    fn finite_and_draining_when_closed() {
        let d = orifice_flow_rate(1.211, 0.0, 1.0, 0.01);
        assert!(d.is_finite() && d < 0.0);
        assert_eq!(orifice_flow_rate(1.211, 0.0, 1.0, 0.0), 0.0);
        assert_eq!(through_opening(0.01, 0.0), 0.0);
        // The fastest relaxation stays bounded: |d(dq/dt)/dq| <= 2*sqrt(H)/(T*a_qs).
        let (T, H) = (1.211, 1.0f64);
        let mut worst = 0.0f64;
        for i in 0..=200 {
            let a = OPENING_QS * 2.0 * i as f64 / 200.0;
            let q = a * H.sqrt();
            let eps = 1e-9;
            let lam = (orifice_flow_rate(T, a, H, q + eps) - orifice_flow_rate(T, a, H, q - eps))
                / (2.0 * eps);
            worst = worst.max(lam.abs());
        }
        assert!(
            worst <= 2.0 * H.sqrt() / (T * OPENING_QS) * 1.0001,
            "{worst}"
        );
    }
}
