//! Generic numerics, independent of the plant: explicit Runge-Kutta
//! integrators with dense output, a delay line for retarded values,
//! bracketing root finders and a maximiser, and the linear stability of a
//! fixed step. A crate of its own so that both FMUs' models (and the
//! benchmarks) use it without the hydropower plant or the FMI layer.
#![forbid(unsafe_code)]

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
    /// The error of what `accept` would record from this step (e.g. a
    /// history later read by interpolation), estimated from the step's dense
    /// output, relative to atol + rtol*|value|. An adaptive integrator takes
    /// it into its own error estimate, so that the tolerance bounds the
    /// recorded history as well as the state.
    fn recorded_error(&self, _step: &dyn DenseOutput, _atol: f64, _rtol: f64) -> f64 {
        0.0
    }
    /// Where in a step (before `accept`) the right-hand side switches, as
    /// theta in (0, 1] just past the switch, if it does: the integrator then
    /// ends the step there (accepting it up to theta) and calls `switch`.
    fn locate_switch(&mut self, _step: &dyn DenseOutput) -> Option<f64> {
        None
    }
    /// At a located switch (t, x): change the right-hand side's mode, and
    /// `x` if the new mode needs it. Also called at the start of every
    /// `advance`, where a jump of the inputs may have switched it.
    fn switch(&mut self, _t: f64, _x: &mut [f64]) {}
}

/// A budget of accepted steps for one `advance`, put on any system (as
/// CVODE's mxstep): once it is spent the next step is refused as by
/// `Flow::Stop`, so `advance` reports `Outcome::Stopped` at its start, and
/// `spent` tells that the budget, not the system, stopped it.
pub struct StepBudget<'a, S> {
    sys: &'a mut S,
    left: u64,
    spent: bool,
}

impl<'a, S: OdeSystem> StepBudget<'a, S> {
    pub fn new(sys: &'a mut S, steps: u64) -> Self {
        StepBudget {
            sys,
            left: steps,
            spent: false,
        }
    }

    pub fn spent(&self) -> bool {
        self.spent
    }
}

impl<S: OdeSystem> OdeSystem for StepBudget<'_, S> {
    fn dim(&self) -> usize {
        self.sys.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.sys.rhs(t, x, dxdt)
    }
    fn max_step(&self, t: f64) -> f64 {
        self.sys.max_step(t)
    }
    fn accept(&mut self, step: &dyn DenseOutput) -> Flow {
        if self.left == 0 {
            self.spent = true;
            return Flow::Stop;
        }
        self.left -= 1;
        self.sys.accept(step)
    }
    fn recorded_error(&self, step: &dyn DenseOutput, atol: f64, rtol: f64) -> f64 {
        self.sys.recorded_error(step, atol, rtol)
    }
    fn locate_switch(&mut self, step: &dyn DenseOutput) -> Option<f64> {
        self.sys.locate_switch(step)
    }
    fn switch(&mut self, t: f64, x: &mut [f64]) {
        self.sys.switch(t, x)
    }
}

/// One accepted step cut short at `theta`: the integrator's step from its
/// start up to a switch.
struct Cut<'a> {
    pub step: &'a dyn DenseOutput,
    pub theta: f64,
    pub x1: &'a [f64],
}

impl DenseOutput for Cut<'_> {
    fn t0(&self) -> f64 {
        self.step.t0()
    }
    fn h(&self) -> f64 {
        self.theta * self.step.h()
    }
    fn x1(&self) -> &[f64] {
        self.x1
    }
    fn eval(&self, theta: f64, out: &mut [f64]) {
        self.step.eval(theta * self.theta, out);
    }
}

/// At a switch located at `theta` inside `step`: the state there into
/// `x_cut`, and the step up to it offered to `sys.accept`.
pub(crate) fn accept_cut<S: OdeSystem + ?Sized>(
    sys: &mut S,
    step: &dyn DenseOutput,
    theta: f64,
    x_cut: &mut [f64],
) -> Flow {
    step.eval(theta, x_cut);
    sys.accept(&Cut {
        step,
        theta,
        x1: x_cut,
    })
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
