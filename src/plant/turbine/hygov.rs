//! Hygov (Kundur): inelastic column from the reservoir head h_0 (1 in the
//! paper), no surge tank, tunnel or friction. T_w*dq/dt = h_0 - h, h = q|q|/g^2.
#![allow(non_snake_case)]

use super::{ieee_power, orifice_flow_rate, Constants, Hydraulics, Instant};
use crate::numerics::dual::Real;
use crate::plant::Parameters;

/// The column's flow q (the state) and the IEEE power at its head (§4.3).
#[inline]
pub fn hydraulics<R: Real>(p: &Parameters, c: &Constants, at: Instant<R>) -> Hydraulics<R> {
    let q = at.flow;
    let (d_flow, h) = flow_and_head(p.T_w, p.h_0, at.g, q, c.a_qs);
    let P_m = ieee_power(p.A_t, p.q_nl, p.D_t, h, q, at.g, at.omega);
    c.hydraulics(q, h, d_flow, P_m)
}

/// dq/dt and the head h = h_0 - T_w*dq/dt, equal to q|q|/g^2 above the
/// quasi-static opening `a_qs` and finite at g = 0.
fn flow_and_head<R: Real>(T_w: f64, h_0: f64, g: R, q: R, a_qs: f64) -> (R, R) {
    let dq = orifice_flow_rate(T_w, g, R::cst(h_0), q, a_qs);
    (dq, -(dq * T_w) + h_0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hydraulics_at_the_design_point() {
        // g = q = h_0 = omega = 1: h = q^2/g^2 = 1 at rest, the IEEE power.
        let (p, c, at) = crate::plant::turbine::defaults_at(1.0, 1.0, 1.0);
        let hy = hydraulics(&p, &c, at);
        let P_m = p.A_t * (1.0 - p.q_nl);
        let eta_h = crate::plant::turbine::eta_h_by_hand(&p, P_m, 1.0, 1.0);
        assert!(hy.q == 1.0 && (hy.h - 1.0).abs() < 1e-15 && hy.d_flow.abs() < 1e-15);
        assert!((hy.P_m - P_m).abs() < 1e-14 && (hy.eta_h - eta_h).abs() < 1e-14);
    }

    #[test]
    fn head_is_the_valve_law() {
        let (dq, h) = flow_and_head(1.211, 1.0, 0.6, 0.5, crate::plant::turbine::OPENING_QS);
        assert!((h - (0.5f64 / 0.6).powi(2)).abs() < 1e-14);
        assert!((dq - (1.0 - h) / 1.211).abs() < 1e-15);
        let (dq, h) = flow_and_head(1.211, 1.0, 0.6, 0.6, crate::plant::turbine::OPENING_QS);
        assert!(dq.abs() < 1e-16 && (h - 1.0).abs() < 1e-15);
    }
}
