//! Linearised turbine (Kundur): P_m(s)/g(s) = (1 - T_w s)/(1 + T_w s/2),
//! applied to g itself so that P_m = g in steady state.
#![allow(non_snake_case)]

use super::{Constants, Hydraulics, Instant};
use crate::numerics::dual::Real;
use crate::plant::Parameters;

/// The lag state x and the power, flow and head it gives (§4.4); speed
/// and head play no part.
#[inline]
pub fn hydraulics<R: Real>(p: &Parameters, c: &Constants, at: Instant<R>) -> Hydraulics<R> {
    let x = at.flow;
    let (q, h) = flow_and_head(at.g, x);
    c.hydraulics(q, h, dx_dt(p.T_w, at.g, x), power(at.g, x))
}

/// (T_w/2)*dx/dt = g - x.
fn dx_dt<R: Real>(T_w: f64, g: R, x: R) -> R {
    (g - x) / (T_w / 2.0)
}

/// P_m = 3x - 2g.
fn power<R: Real>(g: R, x: R) -> R {
    x * 3.0 - g * 2.0
}

/// The model's own flow and head, from the Hygov linearisation it comes
/// from: q = x, h = 1 + 2*(x - g) (so that P_m = q + (h - 1) to first order).
fn flow_and_head<R: Real>(g: R, x: R) -> (R, R) {
    (x, (x - g) * 2.0 + 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hydraulics_at_the_design_point() {
        // x = g = 1: P_m = g = 1, q = h = 1, at rest, whatever the speed.
        let (p, c, at) = crate::plant::turbine::defaults_at(1.0, 1.3, 1.0);
        let hy = hydraulics(&p, &c, at);
        assert!(hy.P_m == 1.0 && hy.q == 1.0 && hy.h == 1.0 && hy.d_flow == 0.0);
        let eta_h = crate::plant::turbine::eta_h_by_hand(&p, 1.0, 1.0, 1.0);
        assert!((hy.eta_h - eta_h).abs() < 1e-14);
    }

    #[test]
    fn non_minimum_phase_step() {
        // Just after a step in g the power moves the wrong way by -2*dg,
        // and settles at +dg.
        assert!((power(0.6, 0.5) - (0.5 - 0.2)).abs() < 1e-15);
        assert_eq!(power(0.6, 0.6), 0.6f64 * 3.0 - 1.2);
        let (q, h) = flow_and_head(0.6, 0.5);
        assert!((q + h - 1.0 - power(0.6, 0.5)).abs() < 1e-15);
        assert!((dx_dt(1.211, 0.6, 0.5) - 0.1 / 0.6055).abs() < 1e-14);
    }
}
