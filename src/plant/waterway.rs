//! Reservoir, headrace tunnel and surge tank with throttle (docs/model.md §3).
//! States: tunnel flow q_hr and tank level x_st. Reservoir head h_0 (pu of H_R,
//! docs/model.md §12a).
#![allow(non_snake_case)]

use crate::numerics::dual::Real;

/// T_w2*dq_hr/dt = h_0 - h_j - f_p2*q_hr*|q_hr|.
pub fn dq_hr_dt<R: Real>(T_w2: f64, f_p2: f64, h_0: f64, q_hr: R, h_j: R) -> R {
    (-h_j - q_hr * q_hr.abs() * f_p2 + h_0) / T_w2
}

/// C_s*dx_st/dt = q_hr - q_in.
pub fn dx_st_dt<R: Real>(C_s: f64, q_hr: R, q_in: R) -> R {
    (q_hr - q_in) / C_s
}

/// h_j = x_st + f_p0*q_st*|q_st| with q_st = q_hr - q_in: the throttle loss
/// always dissipates (decision D3).
pub fn junction_head<R: Real>(f_p0: f64, x_st: R, q_hr: R, q_in: R) -> R {
    let q_st = q_hr - q_in;
    x_st + q_st * q_st.abs() * f_p0
}

/// Penstock inflow q_in when the junction head is tied to an incoming wave by
/// h_j - Z_0*q_in = W (the upper characteristic of the travelling wave).
///
/// With s = q_st = q_hr - q_in the relation is f_p0*s|s| + Z_0*s = K,
/// K = W + Z_0*q_hr - x_st, whose unique root is taken in a form without
/// cancellation that also holds for f_p0 = 0.
pub fn inflow_from_wave<R: Real>(f_p0: f64, Z_0: f64, x_st: R, q_hr: R, W: R) -> R {
    let K = W + q_hr * Z_0 - x_st;
    let s = K * 2.0 / ((K.abs() * (4.0 * f_p0) + Z_0 * Z_0).sqrt() + Z_0);
    q_hr - s
}

/// Steady state at flow q: no tank flow, x_st = h_j = h_0 - f_p2*q|q|.
pub fn steady_level(f_p2: f64, h_0: f64, q: f64) -> f64 {
    h_0 - f_p2 * q * q.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inflow_solves_the_characteristic() {
        for &(f_p0, Z_0, x_st, q_hr, W) in &[
            (0.036, 9.61, 0.99, 0.7, -5.0),
            (0.036, 9.61, 0.99, 0.7, -8.0),
            (0.0, 9.61, 1.0, 0.5, -3.0),
            (5.0, 0.5, 0.9, -0.2, 2.0),
        ] {
            let q_in = inflow_from_wave(f_p0, Z_0, x_st, q_hr, W);
            let h_j = junction_head(f_p0, x_st, q_hr, q_in);
            let resid = h_j - Z_0 * q_in - W;
            assert!(resid.abs() < 1e-13 * (1.0 + W.abs()), "residual {resid}");
        }
    }

    #[test]
    fn steady_state_has_zero_derivatives() {
        let q = 0.8;
        for h_0 in [1.0, 0.8, 1.3] {
            let x_st = steady_level(0.02, h_0, q);
            let h_j = junction_head(0.036, x_st, q, q);
            assert_eq!(dx_st_dt(0.099, q, q), 0.0);
            assert!(dq_hr_dt(4.34, 0.02, h_0, q, h_j).abs() < 1e-16);
        }
    }
}
