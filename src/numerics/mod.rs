//! Generic numerics, independent of the plant: explicit Runge-Kutta
//! integrators with dense output, a delay line for retarded values, a
//! bracketing root finder, and the linear stability of a fixed step.

pub mod delay;
pub mod dopri5;
pub mod dual;
pub mod rk4;
pub mod roots;
pub mod stability;

/// A system of ODEs x' = f(t, x) whose right-hand side may read a history
/// (delay lines) that it records itself after every accepted step.
pub trait OdeSystem {
    /// Number of state components.
    fn dim(&self) -> usize;
    /// Evaluate f(t, x) into `dxdt` (same length as `x`).
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]);
    /// Largest internal step from `t` the system allows, e.g. its smallest
    /// delay so that every retarded value is already in the history, or the
    /// distance to a known kink of its right-hand side so a step lands on it.
    fn max_step(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    /// Called once for every accepted internal step, before the integrator
    /// moves on. Returning `Flow::Stop` rejects the step: the integrator keeps
    /// the state at the start of this step and reports `Outcome::Stopped`.
    fn accept(&mut self, step: &dyn DenseOutput) -> Flow;
}

/// Answer of `OdeSystem::accept`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    Continue,
    Stop,
}

/// The continuous solution over one accepted step [t0, t0 + h].
pub trait DenseOutput {
    fn t0(&self) -> f64;
    fn h(&self) -> f64;
    /// State at the end of the step.
    fn x1(&self) -> &[f64];
    /// State at t0 + theta*h, theta in [0, 1], into `out`.
    fn eval(&self, theta: f64, out: &mut [f64]);
}

/// Result of `Integrator::advance`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// `t_end` was reached.
    Reached,
    /// The system rejected a step; the state is that at `t`.
    Stopped { t: f64 },
    /// No acceptable step could be taken (step size underflow or a non-finite
    /// derivative); the state is that at `t`.
    Failed { t: f64 },
}

/// A one-step method driven between communication points.
pub trait Integrator {
    /// Advance `x` from `t` to `t_end`. Internal steps never cross `t_end`.
    /// No heap allocation happens here once the integrator is built.
    fn advance<S: OdeSystem>(&mut self, sys: &mut S, t: f64, x: &mut [f64], t_end: f64) -> Outcome;
}
