//! The four turbine models of docs/model.md §4. Each model exposes one
//! function, `hydraulics`, that turns the instant (opening, speed, its flow
//! state) and, for Euler and IEEE, the waterway at the inlet into the same
//! `Hydraulics`: the right-hand side then dispatches once on the model, and
//! a new model is one more file with one more such function.
#![allow(non_snake_case)]

pub mod euler;
pub mod hygov;
pub mod ieee;
pub mod linearised;

use super::Parameters;
use crate::numerics::dual::Real;

/// What a turbine model gives the right-hand side at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hydraulics<R = f64> {
    /// Flow and head at the turbine, plant base.
    pub q: R,
    pub h: R,
    /// The same in the turbine base.
    pub q_t: R,
    pub h_t: R,
    /// Rate of the FLOW state (zero where the flow is algebraic).
    pub d_flow: R,
    pub P_m: R,
    pub eta_h: R,
}

/// The turbine's inputs at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instant<R = f64> {
    /// Guide vane opening, max(g_state, 0).
    pub g: R,
    pub omega: R,
    /// The FLOW state: q_t (Euler), q (IEEE on the rigid penstock, Hygov),
    /// x (Linearised); unused where the flow is algebraic.
    pub flow: R,
}

/// The plant constants the models read besides their own parameters,
/// computed once per plant: P_R takes a cosine, and a_qs depends on the
/// solver (`Structure::physics`), which the models need not know.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constants {
    /// r = Q_Rt/Q_R and m = H_R/H_Rt (docs/model.md §1).
    pub r: f64,
    pub m: f64,
    /// P_R and the hydraulic power of the plant base, for eta_h.
    pub P_R: f64,
    pub P_hyd_base: f64,
    /// Opening below which the flow's time constant is bounded (§4.5, D9).
    pub a_qs: f64,
}

impl Constants {
    pub fn new(p: &Parameters, a_qs: f64) -> Constants {
        Constants {
            r: p.r(),
            m: p.m(),
            P_R: p.P_R(),
            P_hyd_base: p.P_hyd_base(),
            a_qs,
        }
    }

    /// Flow and head in both bases, with eta_h = P_m/(q*h) in pu of the
    /// hydraulic power (0 without it): the models whose power is not the
    /// Euler runner's (IEEE, Hygov, Linearised).
    fn hydraulics<R: Real>(&self, q: R, h: R, d_flow: R, P_m: R) -> Hydraulics<R> {
        let hydraulic = q * h;
        Hydraulics {
            q,
            h,
            q_t: q / self.r,
            h_t: h * self.m,
            d_flow,
            P_m,
            eta_h: if hydraulic.re() > 0.0 {
                P_m * self.P_R / (hydraulic * self.P_hyd_base)
            } else {
                R::cst(0.0)
            },
        }
    }
}

/// Default opening below which the turbine flow's fastest time constant is
/// bounded (docs/model.md §4.5, D9; the parameter `opening_qs`).
///
/// A water column T*dq/dt = H - q|q|/a^2 behind an opening a relaxes with the
/// time constant a*T/(2*sqrt(H)), which goes to zero as the guide vanes
/// close; at a = 0 the equation is singular. Below a_qs the inertia T*a^2 is
/// raised to T*a_qs*max(a, min(|q|, a_qs)) (`inertia_factor`), which keeps
/// that time constant at about a_qs*T/(2*sqrt(H)) (0.6 ms for T = 1.2 s)
/// instead of letting it vanish: the flow still follows its quasi-static
/// value q = a*sqrt(H) with a relative lag of that time constant over the
/// closing time (the servo's T_G), so the error is of order a_qs^2. Above
/// a_qs the equation is exact; steady states are unchanged everywhere.
pub const OPENING_QS: f64 = 1e-3;

/// The factor replacing a^2 in front of T*dq/dt: a^2 above the threshold,
/// a_qs*max(a, min(|q|, a_qs)) below it. The linearised relaxation rate
/// 2|q|/(T*factor) then stays below about (1 + max(H, |q/a|^2))/(T*a_qs)
/// wherever |q| <= a_qs; at a = 0 the flow drains with the time constant
/// T*a_qs. Kept positive at a = q = 0, where the equation's numerator is 0.
fn inertia_factor<R: Real>(a: R, q: R, a_qs: f64) -> R {
    let a2 = a * a;
    let below = a.max(q.abs().min(R::cst(a_qs))) * a_qs;
    a2.max(below).max(R::cst(f64::MIN_POSITIVE))
}

/// dq/dt of T*dq/dt = H - q|q|/a^2, multiplied through by a^2 so that it
/// stays finite at a = 0 (where it drives q to zero), with the bound on the
/// inertia above below the opening `a_qs`.
pub fn orifice_flow_rate<R: Real>(T: f64, a: R, H: R, q: R, a_qs: f64) -> R {
    (a * a * H - q * q.abs()) / (inertia_factor(a, q, a_qs) * T)
}

/// q/a, the flow's velocity through the opening, written q*a/max(a^2, a_qs^4)
/// so that it is finite (zero) at a = 0: below a_qs^2 the flow is below
/// a_qs^2*sqrt(H), so the change is of that order.
pub fn through_opening<R: Real>(q: R, a: R, a_qs: f64) -> R {
    q * a / (a * a).max(R::cst(a_qs.powi(4)))
}

/// P_m = A_t*h*(q - q_nl) - D_t*g*(omega - 1) of IEEE and Hygov (D4: the
/// damping acts on the deviation from rated speed).
pub fn ieee_power<R: Real>(A_t: f64, q_nl: f64, D_t: f64, h: R, q: R, g: R, omega: R) -> R {
    h * (q - q_nl) * A_t - g * (omega - 1.0) * D_t
}

/// The default plant's parameters and constants, and an instant of opening
/// `g`, speed `omega` and flow state `flow`: the models' design-point tests.
#[cfg(test)]
fn defaults_at(g: f64, omega: f64, flow: f64) -> (Parameters, Constants, Instant<f64>) {
    let p = Parameters::default();
    let c = Constants::new(&p, OPENING_QS);
    (p, c, Instant { g, omega, flow })
}

/// eta_h of the IEEE, Hygov and Linearised models by hand: P_m/(q*h) in pu
/// of the hydraulic power, P_R/(rho*g*Q_R*H_R) = eta_R*Q_Rt*H_Rt/(Q_R*H_R).
#[cfg(test)]
fn eta_h_by_hand(p: &Parameters, P_m: f64, q: f64, h: f64) -> f64 {
    let eta_R = p.xi / p.alpha_1R.cos() - p.psi;
    P_m / (q * h) * eta_R * p.Q_Rt * p.H_Rt / (p.Q_R * p.H_R)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_above_the_quasi_static_opening() {
        let (T, a, H, q) = (1.211, 0.3, 0.95, 0.28);
        let exact = (H - q * q / (a * a)) / T;
        for a_qs in [0.1, OPENING_QS, 1e-6] {
            assert!((orifice_flow_rate(T, a, H, q, a_qs) - exact).abs() < 1e-15);
            assert!((through_opening(q, a, a_qs) - q / a).abs() < 1e-15);
        }
        // Just above the threshold, even with a flow far above the opening.
        let (a, q) = (1.0001e-3, 0.5);
        let exact = (H - q * q / (a * a)) / T;
        let d = orifice_flow_rate(T, a, H, q, 1e-3);
        assert!(((d - exact) / exact).abs() < 1e-14, "{d} vs {exact}");
    }

    #[test]
    fn finite_and_draining_when_closed() {
        for a_qs in [0.1, OPENING_QS, 1e-6] {
            let d = orifice_flow_rate(1.211, 0.0, 1.0, 0.01, a_qs);
            assert!(d.is_finite() && d < 0.0);
            assert_eq!(orifice_flow_rate(1.211, 0.0, 1.0, 0.0, a_qs), 0.0);
            assert_eq!(through_opening(0.01, 0.0, a_qs), 0.0);
        }
    }

    #[test]
    fn fastest_relaxation_stays_bounded() {
        // |d(dq/dt)/dq| <= (1 + max(H, (q/a)^2))/(T*a_qs) wherever |q| <= a_qs,
        // over openings and flows from zero to twice the threshold; the exact
        // equation's 2|q|/(T*a^2) grows without bound as a -> 0.
        let (T, H) = (1.211, 1.3f64);
        for a_qs in [1e-2, 1e-3, 1e-5] {
            let mut worst = 0.0f64;
            for i in 0..=200 {
                let a = a_qs * 2.0 * i as f64 / 200.0;
                for j in 0..=40 {
                    let q = a_qs * j as f64 / 40.0;
                    if q > a_qs.max(a * 1.2) {
                        continue;
                    }
                    let eps = 1e-7 * a_qs;
                    let lam = (orifice_flow_rate(T, a, H, q + eps, a_qs)
                        - orifice_flow_rate(T, a, H, (q - eps).max(0.0), a_qs))
                        / (q + eps - (q - eps).max(0.0));
                    worst = worst.max(lam.abs() * T * a_qs);
                }
            }
            assert!(
                worst <= (1.0 + H.max(1.44)) * 1.001,
                "a_qs = {a_qs}: {worst}"
            );
        }
    }

    #[test]
    fn quasi_static_flow_is_followed() {
        // The opening closing like the servo, a = a0*exp(-t/T_G), from the
        // quasi-static flow a0*sqrt(H): below a_qs the flow stays within a
        // relative a_qs*T/(2*sqrt(H)*T_G) (the bounded time constant over the
        // closing time) of a*sqrt(H), the exact equation's limit, down to
        // 1e-3*a_qs (midpoint steps far below that time constant).
        let (T, H, T_G, a0) = (1.211, 1.0f64, 0.5, 2e-2f64);
        for a_qs in [1e-2, 1e-3] {
            let n = 400_000;
            let t_end = T_G * (a0 / (1e-3 * a_qs)).ln();
            let dt = t_end / n as f64;
            let mut q = a0 * H.sqrt();
            let mut worst = 0.0f64;
            for k in 0..n {
                let t = k as f64 * dt;
                let a = |t: f64| a0 * (-t / T_G).exp();
                let half = q + 0.5 * dt * orifice_flow_rate(T, a(t), H, q, a_qs);
                q += dt * orifice_flow_rate(T, a(t + 0.5 * dt), H, half, a_qs);
                if a(t + dt) <= a_qs {
                    worst = worst.max((q / (a(t + dt) * H.sqrt()) - 1.0).abs());
                }
            }
            let bound = a_qs * T / (2.0 * H.sqrt() * T_G);
            assert!(worst < 1.2 * bound, "a_qs = {a_qs}: {worst} vs {bound}");
        }
    }
}
