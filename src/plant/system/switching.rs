//! The governor's limit switches (docs/model.md §6): its switching
//! functions along the solution, where in a step one of them crosses, and
//! the mode it switches to there.

use super::{PlantOde, G, NX_MAX, X_I};
use crate::numerics::roots::boundary;
use crate::numerics::{DenseOutput, OdeSystem};
use crate::plant::governor::{self, Windup, GUARDS};

/// Step of the central difference for dv/dt along the solution (s); its
/// error (dt^2/6)*v''' stays far below the switching decisions it serves.
const V_DOT_STEP: f64 = 1e-6;

/// Switches located at one instant before the rest of the step is taken
/// without locating (a safeguard against a mode that flips at once).
const MAX_SWITCHES_AT_ONCE: u32 = 8;

impl PlantOde {
    /// v = u - x_i (the governor output without its integrator) at (t, x).
    fn v(&self, t: f64, x: &[f64]) -> f64 {
        self.evaluate(t, x, None).u - x[X_I]
    }

    /// dv/dt along the solution through (t, x) with g_ref held on its limit,
    /// by a central difference: how u moves on a limit without the
    /// integrator. The droop term k_p*R_p*(g_ref - g_0) is then constant, so
    /// it is left out of the differenced v (between limits it would move
    /// with g_ref and blur the rate across a limit's kink).
    fn v_dot(&self, t: f64, x: &[f64]) -> f64 {
        let n = x.len();
        let mut f = [0.0; NX_MAX];
        self.rhs(t, x, &mut f[..n]);
        let dt = V_DOT_STEP;
        let droop = self.p.governor.k_p * self.p.governor.R_p;
        let along = |s: f64| {
            let mut y = [0.0; NX_MAX];
            for ((y, &x), &f) in y[..n].iter_mut().zip(x).zip(&f[..n]) {
                *y = x + s * dt * f;
            }
            let a = self.evaluate(t + s * dt, &y[..n], None);
            a.u - y[X_I] + droop * (a.g_ref - self.g_0)
        };
        (along(1.0) - along(-1.0)) / (2.0 * dt)
    }

    /// The governor's switching functions at (t, x) in the current mode.
    pub(crate) fn guards(&self, t: f64, x: &[f64]) -> [f64; GUARDS] {
        if self.pumping() {
            // The governor is off: nothing of it switches.
            return [1.0; GUARDS];
        }
        let a = self.evaluate(t, x, None);
        let v_dot = match self.windup {
            Windup::SlidingLow | Windup::SlidingHigh => self.v_dot(t, x),
            _ => 0.0,
        };
        governor::guards(
            &self.p.governor,
            self.windup,
            a.e,
            a.u,
            v_dot,
            x[G].max(0.0),
        )
    }

    /// Where in `step` a switching function crosses, as theta just past it
    /// (`OdeSystem::locate_switch`).
    pub(super) fn locate_governor_switch(&mut self, step: &dyn DenseOutput) -> Option<f64> {
        let (t0, h) = (step.t0(), step.h());
        if self.pumping() {
            return None;
        }
        if self.switches_at.0 == t0 && self.switches_at.1 >= MAX_SWITCHES_AT_ONCE {
            return None;
        }
        let n = step.x1().len();
        let mut x = [0.0; NX_MAX];
        step.eval(0.0, &mut x[..n]);
        let mode = self.windup;
        let before = self.guards(t0, &x[..n]);
        let any_crossed =
            |g: [f64; GUARDS]| (0..GUARDS).any(|k| governor::crossed(mode, k, before[k], g[k]));
        if !any_crossed(self.guards(t0 + h, step.x1())) {
            return None;
        }
        let mut changed = |theta: f64| {
            step.eval(theta, &mut x[..n]);
            any_crossed(self.guards(t0 + theta * h, &x[..n]))
        };
        // To about 1e-12 s (relative to the time for long runs).
        let xtol = 1e-12 * t0.abs().max(1.0) / h;
        Some(boundary(&mut changed, 0.0, 1.0, xtol))
    }

    /// The governor's mode at (t, x), moving x_i onto a sliding limit when
    /// the mode needs it (`OdeSystem::switch`).
    pub(super) fn switch_governor(&mut self, t: f64, x: &mut [f64]) {
        if self.pumping() {
            return;
        }
        let gp = self.p.governor;
        let v = self.v(t, x);
        if let Some(x_i) = governor::sliding_integrator(&gp, self.windup, v) {
            x[X_I] = x_i;
        }
        let e = self.evaluate(t, x, None).e;
        let u = v + x[X_I];
        let next = governor::classify(&gp, e, u, self.v_dot(t, x));
        if next != self.windup {
            self.windup = next;
            if let Some(x_i) = governor::sliding_integrator(&gp, next, v) {
                x[X_I] = x_i;
            }
        }
        self.switches_at = if self.switches_at.0 == t {
            (t, self.switches_at.1 + 1)
        } else {
            (t, 1)
        };
    }
}
