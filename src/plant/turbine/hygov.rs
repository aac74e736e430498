//! Hygov (Kundur): inelastic column from the reservoir head h_0 (1 in the
//! paper), no surge tank, tunnel or friction. T_w*dq/dt = h_0 - h, h = q|q|/g^2.
#![allow(non_snake_case)]

use super::orifice_flow_rate;
use crate::numerics::dual::Real;

/// dq/dt and the head h = h_0 - T_w*dq/dt, equal to q|q|/g^2 above the
/// quasi-static opening `a_qs` and finite at g = 0.
pub fn flow_and_head<R: Real>(T_w: f64, h_0: f64, g: R, q: R, a_qs: f64) -> (R, R) {
    let dq = orifice_flow_rate(T_w, g, R::cst(h_0), q, a_qs);
    (dq, -(dq * T_w) + h_0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_is_the_valve_law() {
        let (dq, h) = flow_and_head(1.211, 1.0, 0.6, 0.5, crate::plant::turbine::OPENING_QS);
        assert!((h - (0.5f64 / 0.6).powi(2)).abs() < 1e-14);
        assert!((dq - (1.0 - h) / 1.211).abs() < 1e-15);
        let (dq, h) = flow_and_head(1.211, 1.0, 0.6, 0.6, crate::plant::turbine::OPENING_QS);
        assert!(dq.abs() < 1e-16 && (h - 1.0).abs() < 1e-15);
    }
}
