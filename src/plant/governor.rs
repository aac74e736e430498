//! PID governor without permanent droop (docs/model.md §6).
#![allow(non_snake_case)]

use super::InvalidParameter;
use crate::numerics::dual::Real;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GovernorParams {
    pub k_p: f64,
    pub k_i: f64,
    pub k_d: f64,
    pub T_G: f64,
    pub g_rate: f64,
    pub g_min: f64,
    pub g_max: f64,
    /// Derivative filter time constant; 0 = exact derivative.
    pub T_d: f64,
}

impl Default for GovernorParams {
    fn default() -> Self {
        GovernorParams {
            k_p: 1.80,
            k_i: 0.172,
            k_d: 0.696,
            T_G: 0.5,
            g_rate: 0.05,
            g_min: 0.0,
            g_max: 1.0,
            T_d: 0.0,
        }
    }
}

impl GovernorParams {
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        if self.g_min >= self.g_max || self.g_min.is_nan() || self.g_max.is_nan() {
            return Err(InvalidParameter(format!(
                "g_min = {} must be below g_max = {}",
                self.g_min, self.g_max
            )));
        }
        if self.T_G.is_nan() || self.T_G <= 0.0 || self.g_rate.is_nan() || self.g_rate <= 0.0 {
            return Err(InvalidParameter(format!(
                "T_G = {} and g_rate = {} must both be positive: valid range (0, inf)",
                self.T_G, self.g_rate
            )));
        }
        if self.T_d > 0.0 && self.T_d < T_D_MIN {
            return Err(InvalidParameter(format!(
                "T_d = {} is invalid: valid range 0 (exact derivative) or [{T_D_MIN}, 100] s",
                self.T_d
            )));
        }
        if self.k_p < 0.0 || self.k_i < 0.0 || self.k_d < 0.0 || self.T_d < 0.0 {
            return Err(InvalidParameter(format!(
                "governor gains k_p = {}, k_i = {}, k_d = {} and T_d = {} must be non-negative: valid range [0, inf)",
                self.k_p, self.k_i, self.k_d, self.T_d
            )));
        }
        Ok(())
    }
}

/// Shortest derivative filter (s): the shortest wave travel time and servo
/// time constant the FMU accepts (`T_e`, `T_G`). A shorter filter is a stiff
/// mode that the explicit integrators follow only in steps of about `T_d`, so
/// a run would crawl (1e-6 s: a million steps per second) instead of failing.
pub const T_D_MIN: f64 = 1e-4;

/// What the governor computes at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GovernorOut<R = f64> {
    /// Unsaturated PID output.
    pub u: R,
    pub g_ref: R,
    pub dx_i_dt: R,
    pub dg_dt: R,
}

/// Width of the band in u over which the anti-windup switch acts (pu).
///
/// The anti-windup rule of docs/model.md §6 stops the integrator exactly when u crosses a limit with e
/// pushing outwards. When u then rests on the limit, the right-hand side
/// switches on and off at every step (a sliding mode) and an adaptive
/// integrator crawls across the switches. Fading the integration out over
/// `WINDUP_BAND` inside the limit gives the same saturated behaviour with a
/// continuous right-hand side; the integrator's own time constant there is
/// WINDUP_BAND/(k_i*|e|), e.g. 6 ms at k_i = 0.172 and |e| = 0.1, which both
/// integrators resolve. Away from the limits the rule is exact (decision D14).
pub const WINDUP_BAND: f64 = 1e-4;

/// 1 where the integrator runs, 0 where the rule of docs/model.md §6 stops it, and a
/// linear fade over `WINDUP_BAND` in between.
fn integration_factor<R: Real>(p: &GovernorParams, u: R, e: R) -> R {
    if e.re() > 0.0 {
        (-(u - p.g_max) / WINDUP_BAND).clamp(0.0, 1.0)
    } else if e.re() < 0.0 {
        ((u - p.g_min) / WINDUP_BAND).clamp(0.0, 1.0)
    } else {
        R::cst(1.0)
    }
}

/// e = omega_ref - omega; u = k_p*e + x_i - k_d*w'; g_ref = clamp(u);
/// the integrator stops while the output is saturated in the direction of e
/// (anti-windup) and the servo is rate limited.
pub fn governor<R: Real>(
    p: &GovernorParams,
    omega_ref: R,
    omega: R,
    w_dot: R,
    x_i: R,
    g: R,
) -> GovernorOut<R> {
    let e = omega_ref - omega;
    let u = e * p.k_p + x_i - w_dot * p.k_d;
    let g_ref = u.clamp(p.g_min, p.g_max);
    let dx_i_dt = e * p.k_i * integration_factor(p, u, e);
    let dg_dt = ((g_ref - g) / p.T_G).clamp(-p.g_rate, p.g_rate);
    GovernorOut {
        u,
        g_ref,
        dx_i_dt,
        dg_dt,
    }
}

/// Speed derivative through 1/(1 + T_d s): w' = (omega - x_d)/T_d, dx_d/dt = w'.
pub fn derivative_filter<R: Real>(T_d: f64, omega: R, x_d: R) -> R {
    (omega - x_d) / T_d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filter_shorter_than_its_floor_is_refused() {
        let p = |T_d| GovernorParams {
            T_d,
            ..GovernorParams::default()
        };
        assert!(p(0.0).validate().is_ok() && p(T_D_MIN).validate().is_ok());
        for bad in [3.2e-319, 2.9e-300, 1e-6, 5e-5] {
            let e = p(bad).validate().unwrap_err().0;
            assert!(e.contains("T_d = ") && e.contains("valid range 0"), "{e}");
        }
    }

    #[test]
    fn proportional_and_integral_action_at_rest() {
        let p = GovernorParams::default();
        let o = governor(&p, 1.0, 0.99, 0.0, 0.5, 0.5);
        assert!((o.u - (0.5 + 1.8 * 0.01)).abs() < 1e-15);
        assert!((o.dx_i_dt - 0.172 * 0.01).abs() < 1e-15);
        // (g_ref - g)/T_G = 0.036 < g_rate: not rate limited.
        assert!((o.dg_dt - 0.018 / 0.5).abs() < 1e-14);
    }

    #[test]
    fn rate_limit_and_saturation() {
        let p = GovernorParams::default();
        let o = governor(&p, 1.0, 0.5, 0.0, 0.9, 0.2);
        assert_eq!(o.g_ref, 1.0);
        assert_eq!(o.dg_dt, 0.05);
        assert_eq!(o.dx_i_dt, 0.0, "anti-windup at the upper limit with e > 0");
        let o = governor(&p, 1.0, 1.5, 0.0, 0.1, 0.8);
        assert_eq!(o.g_ref, 0.0);
        assert_eq!(o.dg_dt, -0.05);
        assert_eq!(o.dx_i_dt, 0.0, "anti-windup at the lower limit with e < 0");
        // Just inside a limit, within the band, the integration fades out.
        let o = governor(
            &p,
            1.0,
            0.99,
            0.0,
            1.0 - 1.8 * 0.01 - WINDUP_BAND / 2.0,
            0.9,
        );
        assert!(
            (o.dx_i_dt - 0.5 * 0.172 * 0.01).abs() < 1e-12,
            "{}",
            o.dx_i_dt
        );
        // Saturated high while e < 0 pulls back inwards: the integrator unwinds.
        let o = governor(&p, 1.0, 1.1, 0.0, 1.5, 1.0);
        assert!(o.u > 1.0);
        assert!((o.dx_i_dt - 0.172 * -0.1).abs() < 1e-15);
    }

    #[test]
    fn derivative_acts_on_measured_speed_only() {
        let p = GovernorParams::default();
        let a = governor(&p, 1.0, 1.0, 0.0, 0.5, 0.5);
        let b = governor(&p, 0.95, 1.0, 0.0, 0.5, 0.5);
        // A reference step moves u by k_p*delta only: no derivative kick (D8).
        assert!(((a.u - b.u) - 1.8 * 0.05).abs() < 1e-14);
        let c = governor(&p, 1.0, 1.0, 0.01, 0.5, 0.5);
        assert!(((a.u - c.u) - 0.696 * 0.01).abs() < 1e-15);
    }
}
