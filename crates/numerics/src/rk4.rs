//! Classical fixed-step 4th-order Runge–Kutta with cubic Hermite dense
//! output: a cheap, predictable reference for the adaptive integrator.

use super::dopri5::{finite, step_to};
use super::{accept_cut, DenseOutput, Flow, Integrator, OdeSystem, Outcome};

/// Fixed-step classical RK4.
///
/// f(t1, x1) is evaluated once per step, for the Hermite dense output, and
/// reused as the first stage of the next step; it is recomputed at the start
/// of every `advance` call, so no state is carried between calls.
#[derive(Clone, Debug)]
pub struct Rk4 {
    h: f64,
    /// f(t0, x0), stages 2..4, stage argument, x1 and f(t1, x1).
    f0: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    xs: Vec<f64>,
    x1: Vec<f64>,
    f1: Vec<f64>,
    /// The state at a switch inside the last step.
    x_cut: Vec<f64>,
}

impl Rk4 {
    /// Allocates all work vectors; `advance` allocates nothing.
    pub fn new(dim: usize, h: f64) -> Self {
        let v = || vec![0.0; dim];
        Self {
            h,
            f0: v(),
            k2: v(),
            k3: v(),
            k4: v(),
            xs: v(),
            x1: v(),
            f1: v(),
            x_cut: v(),
        }
    }

    /// One RK4 step of size `h` from (t, x) with f0 in place; leaves x1 and
    /// f1 = f(t + h, x1).
    fn step<S: OdeSystem>(&mut self, sys: &S, t: f64, x: &[f64], h: f64) {
        let axpy = |out: &mut [f64], a: f64, k: &[f64]| {
            for ((o, &xi), &ki) in out.iter_mut().zip(x).zip(k) {
                *o = xi + a * ki;
            }
        };
        axpy(&mut self.xs, 0.5 * h, &self.f0);
        sys.rhs(t + 0.5 * h, &self.xs, &mut self.k2);
        axpy(&mut self.xs, 0.5 * h, &self.k2);
        sys.rhs(t + 0.5 * h, &self.xs, &mut self.k3);
        axpy(&mut self.xs, h, &self.k3);
        sys.rhs(t + h, &self.xs, &mut self.k4);
        let ks = self
            .f0
            .iter()
            .zip(&self.k2)
            .zip(self.k3.iter().zip(&self.k4));
        for ((x1, &xi), ((&k1, &k2), (&k3, &k4))) in self.x1.iter_mut().zip(x).zip(ks) {
            let slope = k1 + 2.0 * (k2 + k3) + k4;
            *x1 = xi + h / 6.0 * slope;
        }
        sys.rhs(t + h, &self.x1, &mut self.f1);
    }
}

/// Cubic Hermite interpolant of one step through (x0, f0) and (x1, f1).
struct Hermite<'a> {
    t0: f64,
    h: f64,
    x0: &'a [f64],
    f0: &'a [f64],
    x1: &'a [f64],
    f1: &'a [f64],
}

impl DenseOutput for Hermite<'_> {
    fn t0(&self) -> f64 {
        self.t0
    }
    fn h(&self) -> f64 {
        self.h
    }
    fn x1(&self) -> &[f64] {
        self.x1
    }
    fn eval(&self, theta: f64, out: &mut [f64]) {
        let (s, s2) = (theta, theta * theta);
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = 3.0 * s2 - 2.0 * s3;
        let h11 = s3 - s2;
        let xs = self.x0.iter().zip(self.x1);
        let fs = self.f0.iter().zip(self.f1);
        for (o, ((&x0, &x1), (&f0, &f1))) in out.iter_mut().zip(xs.zip(fs)) {
            *o = h00 * x0 + h01 * x1 + self.h * (h10 * f0 + h11 * f1);
        }
    }
}

impl Integrator for Rk4 {
    /// Steps of `h`, capped by `sys.max_step(t)`, the last one fitted to land
    /// on `t_end` (`h` bounds it like any cap). A non-finite derivative
    /// fails the call with `x` at `t`.
    fn advance<S: OdeSystem>(&mut self, sys: &mut S, t: f64, x: &mut [f64], t_end: f64) -> Outcome {
        debug_assert_eq!(x.len(), self.x1.len());
        debug_assert_eq!(sys.dim(), self.x1.len());
        let mut t = t;
        if t >= t_end {
            return Outcome::Reached;
        }
        sys.switch(t, x);
        sys.rhs(t, x, &mut self.f0);
        if !finite(&self.f0) {
            return Outcome::Failed { t };
        }
        loop {
            let cap = self.h.min(sys.max_step(t));
            let (h, lands) = step_to(t, cap, cap, t_end);
            self.step(sys, t, x, h);
            if !(finite(&self.x1) && finite(&self.f1)) {
                return Outcome::Failed { t };
            }
            let dense = Hermite {
                t0: t,
                h,
                x0: x,
                f0: &self.f0,
                x1: &self.x1,
                f1: &self.f1,
            };
            if let Some(theta) = sys.locate_switch(&dense) {
                // End the step at the switch; the next one starts afresh.
                if accept_cut(sys, &dense, theta, &mut self.x_cut) == Flow::Stop {
                    return Outcome::Stopped { t };
                }
                x.copy_from_slice(&self.x_cut);
                t += theta * h;
                sys.switch(t, x);
                sys.rhs(t, x, &mut self.f0);
                if lands && theta >= 1.0 {
                    return Outcome::Reached;
                }
                continue;
            }
            if sys.accept(&dense) == Flow::Stop {
                return Outcome::Stopped { t };
            }
            x.copy_from_slice(&self.x1);
            std::mem::swap(&mut self.f0, &mut self.f1);
            if lands {
                return Outcome::Reached;
            }
            t += h;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x' = -x (dim 1) or x'' = -x (dim 2) from x(0) = (1, 0); records
    /// accepted steps and the worst dense-output error at theta = 0.5.
    struct Test {
        dim: usize,
        steps: Vec<(f64, f64)>,
        dense_err: f64,
        stop_after: usize,
    }

    impl Test {
        fn new(dim: usize) -> Self {
            Self {
                dim,
                steps: Vec::new(),
                dense_err: 0.0,
                stop_after: usize::MAX,
            }
        }
        fn exact(&self, t: f64) -> Vec<f64> {
            if self.dim == 1 {
                vec![(-t).exp()]
            } else {
                vec![t.cos(), -t.sin()]
            }
        }
    }

    fn max_err(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }

    impl OdeSystem for Test {
        fn dim(&self) -> usize {
            self.dim
        }
        fn rhs(&self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
            if self.dim == 1 {
                dxdt[0] = -x[0];
            } else {
                dxdt[0] = x[1];
                dxdt[1] = -x[0];
            }
        }
        fn accept(&mut self, step: &dyn DenseOutput) -> Flow {
            if self.steps.len() == self.stop_after {
                return Flow::Stop;
            }
            self.steps.push((step.t0(), step.h()));
            let mut mid = vec![0.0; self.dim];
            step.eval(0.5, &mut mid);
            let err = max_err(&mid, &self.exact(step.t0() + 0.5 * step.h()));
            self.dense_err = self.dense_err.max(err);
            Flow::Continue
        }
    }

    /// Global error at t = 2 and worst dense error with step `h`.
    fn solve(dim: usize, h: f64) -> (f64, f64) {
        let mut sys = Test::new(dim);
        let mut x = sys.exact(0.0);
        let mut ig = Rk4::new(dim, h);
        assert_eq!(ig.advance(&mut sys, 0.0, &mut x, 2.0), Outcome::Reached);
        (max_err(&x, &sys.exact(2.0)), sys.dense_err)
    }

    #[test]
    fn global_and_dense_errors_are_fourth_order() {
        for dim in [1, 2] {
            let (e1, d1) = solve(dim, 0.1);
            let (e2, d2) = solve(dim, 0.05);
            let order = (e1 / e2).log2();
            assert!(
                (3.8..4.2).contains(&order),
                "dim {dim}: global order {order}"
            );
            let order = (d1 / d2).log2();
            assert!(
                (3.8..4.2).contains(&order),
                "dim {dim}: dense order {order}"
            );
        }
    }

    #[test]
    fn steps_never_cross_t_end() {
        let mut sys = Test::new(2);
        let mut x = sys.exact(0.0);
        let mut ig = Rk4::new(2, 0.03);
        let mut t = 0.0;
        for i in 1..=30 {
            let t_end = 0.1 * i as f64;
            let first = sys.steps.len();
            assert_eq!(ig.advance(&mut sys, t, &mut x, t_end), Outcome::Reached);
            for &(t0, h) in &sys.steps[first..] {
                assert!(t0 + h <= t_end && h <= 0.03, "{t0} + {h} > {t_end}");
                assert!(h > 1e-4, "tiny step {h}");
            }
            t = t_end;
        }
        assert!(max_err(&x, &sys.exact(t)) < 1e-6);
    }

    #[test]
    fn stop_keeps_the_step_start() {
        let mut sys = Test::new(1);
        sys.stop_after = 4;
        let mut x = sys.exact(0.0);
        let mut ig = Rk4::new(1, 0.1);
        let outcome = ig.advance(&mut sys, 0.0, &mut x, 1.0);
        let &(t0, h) = sys.steps.last().unwrap();
        assert_eq!(outcome, Outcome::Stopped { t: t0 + h });
        assert!(max_err(&x, &sys.exact(t0 + h)) < 1e-6);
    }
}
