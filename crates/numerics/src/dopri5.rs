//! Dormand–Prince 5(4) with step-size control and 4th-order dense output,
//! after Hairer, Nørsett & Wanner, *Solving ODEs I* (code DOPRI5).

use super::{accept_cut, DenseOutput, Flow, Integrator, OdeSystem, Outcome};

/// Stage times c2..c7 (c1 = 0).
const C: [f64; 6] = [1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Rows a_s1..a_s(s-1) for stages 2..7. The last row is the 5th-order
/// solution, so stage 7 is f(t + h, x1): the first stage of the next step.
const A: [&[f64]; 6] = [
    &[1.0 / 5.0],
    &[3.0 / 40.0, 9.0 / 40.0],
    &[44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0],
    &[
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
    ],
    &[
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
    ],
    &[
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// Difference between the 5th- and the embedded 4th-order weights.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Weights of the 4th-order continuous extension (Hairer's d1..d7).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Step-size controller of Hairer's DOPRI5 (elementary, exponent 1/5).
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;

/// Explicit Dormand–Prince 5(4) integrator.
///
/// The only state carried from one `advance` call to the next is the
/// proposed step size [`h_next`](Self::h_next); the FSAL derivative is
/// recomputed at the start of every call. Saving `h_next` together with the
/// system state therefore gives a bit-identical continuation after a restore.
#[derive(Clone, Debug)]
pub struct Dopri5 {
    dim: usize,
    rtol: f64,
    /// Absolute tolerance of each component.
    atol: Vec<f64>,
    /// The absolute tolerance `new` was given, for what the system records
    /// (`OdeSystem::recorded_error`), which has no component of its own.
    atol_recorded: f64,
    h_max: f64,
    h_next: f64,
    /// Stages k1..k7, `dim` each.
    k: Vec<f64>,
    /// Stage argument; after the last stage it holds the new state x1.
    xs: Vec<f64>,
    /// Dense-output coefficients of the last step, 4 blocks of `dim`.
    rcont: Vec<f64>,
    /// The state at a switch inside the last step.
    x_cut: Vec<f64>,
}

impl Dopri5 {
    /// Allocates all work vectors; `advance` allocates nothing.
    /// `h_max` caps the step in addition to `OdeSystem::max_step`.
    pub fn new(dim: usize, rtol: f64, atol: f64, h_max: f64) -> Self {
        Self {
            dim,
            rtol,
            atol: vec![atol; dim],
            atol_recorded: atol,
            h_max,
            h_next: 0.0,
            k: vec![0.0; 7 * dim],
            xs: vec![0.0; dim],
            rcont: vec![0.0; 4 * dim],
            x_cut: vec![0.0; dim],
        }
    }

    /// A component whose values may be far below 1 while they matter (a
    /// flow that vanishes, say) gets its own, smaller absolute tolerance.
    pub fn set_atol(&mut self, i: usize, atol: f64) {
        self.atol[i] = atol;
    }

    /// Step size the next `advance` call starts with (0 if none yet).
    pub fn h_next(&self) -> f64 {
        self.h_next
    }

    /// Set the starting step size, e.g. from a saved state. A value that is
    /// not positive and finite makes the next call pick one by itself.
    pub fn set_h_next(&mut self, h: f64) {
        self.h_next = h;
    }

    /// Hairer's starting-step heuristic (`hinit`): a step for which an Euler
    /// step would have a local error of about the tolerance, bounded by an
    /// estimate of the second derivative. Independent of `t_end`, so the
    /// start does not depend on the host's communication step. Needs k1 = f(t, x)
    /// and costs one right-hand side evaluation.
    fn initial_step<S: OdeSystem>(&mut self, sys: &S, t: f64, x: &[f64], cap: f64) -> f64 {
        let n = self.dim;
        let (f0, rest) = self.k.split_at_mut(n);
        let f1 = &mut rest[..n];
        let (atol, rtol) = (&self.atol, self.rtol);
        let sk = |i: usize, xi: f64| atol[i] + rtol * xi.abs();
        let (mut dnf, mut dny) = (0.0, 0.0);
        for (i, (&xi, &fi)) in x.iter().zip(f0.iter()).enumerate() {
            dnf += (fi / sk(i, xi)).powi(2);
            dny += (xi / sk(i, xi)).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            0.01 * (dny / dnf).sqrt()
        };
        h = h.min(cap);
        for ((xs, &xi), &fi) in self.xs.iter_mut().zip(x).zip(f0.iter()) {
            *xs = xi + h * fi;
        }
        sys.rhs(t + h, &self.xs, f1);
        let der2 = x
            .iter()
            .zip(f0.iter().zip(f1.iter()))
            .enumerate()
            .map(|(i, (&xi, (&a, &b)))| ((b - a) / sk(i, xi)).powi(2))
            .sum::<f64>()
            .sqrt()
            / h;
        let der12 = der2.max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(0.2)
        };
        let h = (100.0 * h).min(h1).min(cap);
        if h > 0.0 {
            h
        } else {
            1e-6_f64.min(cap)
        }
    }

    /// Stages 2..7 of a step of size `h` from (t, x); k1 must be in place.
    /// Leaves x1 in `xs`.
    fn stages<S: OdeSystem>(&mut self, sys: &S, t: f64, x: &[f64], h: f64) {
        let n = self.dim;
        for (s, (a, c)) in A.iter().zip(C).enumerate() {
            let (done, rest) = self.k.split_at_mut((s + 1) * n);
            for (i, (xs, &xi)) in self.xs.iter_mut().zip(x).enumerate() {
                let acc: f64 = a
                    .iter()
                    .zip(done.chunks_exact(n))
                    .map(|(a, kj)| a * kj[i])
                    .sum();
                *xs = xi + h * acc;
            }
            sys.rhs(t + c * h, &self.xs, &mut rest[..n]);
        }
    }

    /// `sum_j w_j k_j[i]` over the seven stages.
    fn combine(&self, w: &[f64; 7], i: usize) -> f64 {
        w.iter()
            .zip(self.k.chunks_exact(self.dim))
            .map(|(w, kj)| w * kj[i])
            .sum()
    }

    /// RMS over components of err_i / (atol_i + rtol * max(|x_i|, |x1_i|)).
    /// NaN if anything in the step was not finite.
    fn error_norm(&self, x: &[f64], h: f64) -> f64 {
        let sum: f64 = x
            .iter()
            .zip(&self.xs)
            .enumerate()
            .map(|(i, (&x0, &x1))| {
                let sk = self.atol[i] + self.rtol * x0.abs().max(x1.abs());
                (h * self.combine(&E, i) / sk).powi(2)
            })
            .sum();
        (sum / self.dim.max(1) as f64).sqrt()
    }

    /// Fill `rcont` for the accepted step (Hairer's `rcont2..rcont5`).
    fn prepare_dense(&mut self, x: &[f64], h: f64) {
        let n = self.dim;
        let k7 = 6 * n;
        for (i, &x0) in x.iter().enumerate() {
            let ydiff = self.xs[i] - x0;
            let bspl = h * self.k[i] - ydiff;
            let r4 = ydiff - h * self.k[k7 + i] - bspl;
            let r5 = h * self.combine(&D, i);
            for (block, v) in [ydiff, bspl, r4, r5].into_iter().enumerate() {
                self.rcont[block * n + i] = v;
            }
        }
    }
}

/// Continuous extension of one accepted DOPRI5 step.
struct Dense<'a> {
    t0: f64,
    h: f64,
    x0: &'a [f64],
    x1: &'a [f64],
    rcont: &'a [f64],
}

impl DenseOutput for Dense<'_> {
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
        let n = self.x0.len();
        let th1 = 1.0 - theta;
        let r = |b: usize, i: usize| self.rcont[b * n + i];
        for (i, (o, &x0)) in out.iter_mut().zip(self.x0).enumerate() {
            *o = x0 + theta * (r(0, i) + th1 * (r(1, i) + theta * (r(2, i) + th1 * r(3, i))));
        }
    }
}

/// Size of the next internal step from `t` with proposal `h <= cap`, so that
/// steps never cross `t_end` and never leave a remainder below 1e-3 of a step
/// the tolerance chose. Returns the step and whether it lands on `t_end`. A
/// remainder slightly larger than `h` is taken in one slightly stretched step
/// if `cap` allows it, else in two halves, so `cap` is never exceeded by more
/// than the rounding of the times (`t_end - t` errs by ulps of `t_end`: a
/// remainder that is `cap` up to that rounding is one step, not two halves).
/// When `cap` itself sets the step (a kink's arrival just before `t_end`, say)
/// the step is `cap`: halving would only meet the same cap again, halving
/// towards it step after step. The landing step is trimmed by ulps if needed
/// so that `t + step <= t_end` in floating point.
pub(super) fn step_to(t: f64, h: f64, cap: f64, t_end: f64) -> (f64, bool) {
    let rem = t_end - t;
    let rounding = 4.0 * f64::EPSILON * t_end.abs().max(t.abs());
    let lands = rem <= h || (rem < h * (1.0 + 1e-3) && rem <= cap + rounding);
    if lands {
        let mut hs = rem;
        while t + hs > t_end {
            hs = hs.next_down();
        }
        (hs, true)
    } else if rem < h * (1.0 + 1e-3) && h < cap {
        (0.5 * rem, false)
    } else {
        (h, false)
    }
}

/// All components finite.
pub(super) fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl Integrator for Dopri5 {
    /// Steps are capped by `h_max` and `sys.max_step(t)`. A step whose
    /// derivative or error estimate is not finite is rejected like one with
    /// a too large error; when the step falls below 1e-12 * max(1, |t|) the
    /// call fails with `x` at `t` and `h_next` cleared. After a step shortened to land on `t_end`
    /// the un-shortened proposal is kept as `h_next`, so the solution depends
    /// little on how the host chops time. On `Flow::Stop` `h_next` is left at
    /// the proposal for the stopped step.
    fn advance<S: OdeSystem>(&mut self, sys: &mut S, t: f64, x: &mut [f64], t_end: f64) -> Outcome {
        debug_assert_eq!(x.len(), self.dim);
        debug_assert_eq!(sys.dim(), self.dim);
        let n = self.dim;
        let mut t = t;
        if t >= t_end {
            return Outcome::Reached;
        }
        sys.switch(t, x);
        sys.rhs(t, x, &mut self.k[..n]);
        let mut h = self.h_next;
        if !(h > 0.0 && h.is_finite()) {
            let cap = self.h_max.min(sys.max_step(t));
            h = self.initial_step(sys, t, x, cap);
        }
        let mut rejected = false;
        // Set while the attempt is the step redone up to a switch located in
        // an attempt before it: that attempt's length.
        let mut to_switch: Option<f64> = None;
        loop {
            let cap = self.h_max.min(sys.max_step(t));
            h = h.min(cap);
            if h < 1e-12 * t.abs().max(1.0) {
                self.h_next = 0.0;
                return Outcome::Failed { t };
            }
            let (hs, lands) = step_to(t, h, cap, t_end);
            self.stages(sys, t, x, hs);
            let mut err = self.error_norm(x, hs);
            if err <= 1.0 {
                self.prepare_dense(x, hs);
            }
            // (Only read once prepared, below.)
            let dense = Dense {
                t0: t,
                h: hs,
                x0: x,
                x1: &self.xs,
                rcont: &self.rcont,
            };
            if err <= 1.0 {
                err = err.max(sys.recorded_error(&dense, self.atol_recorded, self.rtol));
            }
            if err.is_nan() || err > 1.0 {
                // Non-finite: shrink as much as the controller allows.
                let fac = if err.is_finite() {
                    (err.powf(0.2) / SAFETY).min(1.0 / FAC_MIN)
                } else {
                    1.0 / FAC_MIN
                };
                h = hs / fac;
                rejected = true;
                continue;
            }
            let fac = (err.powf(0.2) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            let mut h_new = hs / fac;
            if rejected {
                h_new = h_new.min(hs);
            }
            let redone = to_switch.take();
            if let Some(theta) = sys.locate_switch(&dense) {
                // (Not when the step to the switch would be too short to
                // take: the straddled part is then far too short to matter.)
                if redone.is_none() && theta < 1.0 && theta * hs > 1e-9 * t.abs().max(1.0) {
                    // The stages past the switch saw the right-hand side's
                    // other branch, so the dense output before it is only
                    // as good as a step across a kink: redo the step up to
                    // the switch (its stages then all lie before it), and
                    // locate the switch again in that step.
                    h = theta * hs;
                    to_switch = Some(hs);
                    continue;
                }
                // End the step at the switch; the next one starts afresh.
                if accept_cut(sys, &dense, theta, &mut self.x_cut) == Flow::Stop {
                    self.h_next = h;
                    return Outcome::Stopped { t };
                }
                x.copy_from_slice(&self.x_cut);
                t += theta * hs;
                sys.switch(t, x);
                sys.rhs(t, x, &mut self.k[..n]);
                if lands && theta >= 1.0 {
                    self.h_next = h_new;
                    return Outcome::Reached;
                }
                h = h_new.min(redone.unwrap_or(hs));
                rejected = false;
                continue;
            }
            if sys.accept(&dense) == Flow::Stop {
                self.h_next = h;
                return Outcome::Stopped { t };
            }
            x.copy_from_slice(&self.xs);
            self.k.copy_within(6 * n..7 * n, 0);
            if lands {
                self.h_next = if hs < h { h } else { h_new };
                return Outcome::Reached;
            }
            t += hs;
            h = h_new;
            rejected = false;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// x' = -x (dim 1) or the harmonic oscillator x'' = -x (dim 2), with the
    /// closed-form solution from x(0) = (1, 0); records every accepted step.
    struct Test {
        dim: usize,
        max_step: f64,
        steps: Vec<(f64, f64)>,
        dense_err: f64,
        stop_after: usize,
        nan_after: f64,
        /// Step whose recorded error is the tolerance: (h / this)^5.
        recorded_at: f64,
    }

    impl Test {
        fn new(dim: usize) -> Self {
            Self {
                dim,
                max_step: f64::INFINITY,
                steps: Vec::new(),
                dense_err: 0.0,
                stop_after: usize::MAX,
                nan_after: f64::INFINITY,
                recorded_at: f64::INFINITY,
            }
        }
        fn x0(&self) -> Vec<f64> {
            self.exact(0.0)
        }
        fn exact(&self, t: f64) -> Vec<f64> {
            if self.dim == 1 {
                vec![(-t).exp()]
            } else {
                vec![t.cos(), -t.sin()]
            }
        }
    }

    impl OdeSystem for Test {
        fn dim(&self) -> usize {
            self.dim
        }
        fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) {
            if self.dim == 1 {
                dxdt[0] = -x[0];
            } else {
                dxdt[0] = x[1];
                dxdt[1] = -x[0];
            }
            if t > self.nan_after {
                dxdt[0] = f64::NAN;
            }
        }
        fn max_step(&self, _t: f64) -> f64 {
            self.max_step
        }
        fn recorded_error(&self, step: &dyn DenseOutput, _atol: f64, _rtol: f64) -> f64 {
            (step.h() / self.recorded_at).powi(5)
        }
        fn accept(&mut self, step: &dyn DenseOutput) -> Flow {
            if self.steps.len() == self.stop_after {
                return Flow::Stop;
            }
            self.steps.push((step.t0(), step.h()));
            let mut mid = vec![0.0; self.dim];
            step.eval(0.5, &mut mid);
            let exact = self.exact(step.t0() + 0.5 * step.h());
            for (a, b) in mid.iter().zip(&exact) {
                self.dense_err = self.dense_err.max((a - b).abs());
            }
            Flow::Continue
        }
    }

    fn max_err(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }

    /// The test system `shaped`, its start and an integrator at `tol`.
    fn start(
        dim: usize,
        tol: f64,
        h_max: f64,
        shaped: impl FnOnce(&mut Test),
    ) -> (Test, Vec<f64>, Dopri5) {
        let mut sys = Test::new(dim);
        shaped(&mut sys);
        let x = sys.x0();
        (sys, x, Dopri5::new(dim, tol, tol, h_max))
    }

    /// Global error at `t_end` and the max dense-output error at theta 0.5.
    fn solve(dim: usize, tol: f64, t_end: f64) -> (f64, f64) {
        let (mut sys, mut x, mut ig) = start(dim, tol, f64::INFINITY, |_| {});
        assert_eq!(ig.advance(&mut sys, 0.0, &mut x, t_end), Outcome::Reached);
        (max_err(&x, &sys.exact(t_end)), sys.dense_err)
    }

    /// x' = min(x, 1) from x(0) = 1/2: exponential growth up to the kink at
    /// x = 1 (t = ln 2), then x' = 1. The right-hand side's kink is located
    /// (guard x - 1), as the governor's clamps are.
    struct Kinked {
        switches: Vec<f64>,
    }

    impl Kinked {
        fn exact(t: f64) -> f64 {
            let t_s = std::f64::consts::LN_2;
            if t < t_s {
                0.5 * t.exp()
            } else {
                1.0 + (t - t_s)
            }
        }
    }

    impl OdeSystem for Kinked {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&self, _t: f64, x: &[f64], dxdt: &mut [f64]) {
            dxdt[0] = x[0].min(1.0);
        }
        fn locate_switch(&mut self, step: &dyn DenseOutput) -> Option<f64> {
            let mut x = [0.0];
            step.eval(0.0, &mut x);
            if x[0] >= 1.0 || step.x1()[0] < 1.0 {
                return None;
            }
            let crossed = |theta: f64| {
                let mut x = [0.0];
                step.eval(theta, &mut x);
                x[0] >= 1.0
            };
            Some(crate::roots::boundary(crossed, 0.0, 1.0, 1e-14))
        }
        fn switch(&mut self, t: f64, _x: &mut [f64]) {
            self.switches.push(t);
        }
        fn accept(&mut self, _step: &dyn DenseOutput) -> Flow {
            Flow::Continue
        }
    }

    #[test]
    fn a_located_kink_is_as_accurate_as_the_tolerance() {
        // Cut at the switch on the dense output of the step across it (whose
        // later stages saw x' = 1), the state there and everything after was
        // off by 2.2e-7 at tolerance 1e-8, and the switch by as much in time.
        for tol in [1e-8, 1e-10] {
            let mut sys = Kinked { switches: vec![] };
            let mut x = [0.5];
            let mut ig = Dopri5::new(1, tol, tol, f64::INFINITY);
            assert_eq!(ig.advance(&mut sys, 0.0, &mut x, 3.0), Outcome::Reached);
            let err = (x[0] - Kinked::exact(3.0)).abs();
            let at = sys
                .switches
                .iter()
                .map(|&t| (t - std::f64::consts::LN_2).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                err < 10.0 * tol && at < 10.0 * tol,
                "tol {tol}: error {err:.1e}, switch {at:.1e} off"
            );
        }
    }

    /// A remainder equal to the cap up to the rounding of `t_end - t` is one
    /// step (it used to be two halves), and a cap just short of `t_end`
    /// (a kink) is taken whole, not halved towards.
    #[test]
    fn step_to_lands_on_a_remainder_equal_to_the_cap() {
        let (t, t_end, cap) = (200.29, 200.3, 0.01);
        assert!(t_end - t > cap, "the case needs the rounding");
        assert_eq!(step_to(t, cap, cap, t_end), (t_end - t, true));
        let kink = t_end - 1e-9 - t;
        assert_eq!(step_to(t, kink, kink, t_end), (kink, false));
        // Below the cap the remainder is still split into two halves.
        let (h, rem) = (0.004, 0.004 * (1.0 + 5e-4));
        assert_eq!(step_to(0.0, h, rem * 0.9999, rem), (0.5 * rem, false));
    }

    #[test]
    fn accuracy_scales_with_tolerance() {
        for (dim, t_end) in [(1, 5.0), (2, 4.0 * PI)] {
            let (coarse, dense_coarse) = solve(dim, 1e-6, t_end);
            let (fine, dense_fine) = solve(dim, 1e-10, t_end);
            assert!(
                coarse < 2e-5 && fine < 2e-9,
                "dim {dim}: {coarse:e} {fine:e}"
            );
            assert!(fine < coarse * 1e-2, "dim {dim}: {coarse:e} {fine:e}");
            assert!(
                dense_coarse < 2e-5 && dense_fine < 2e-9,
                "dim {dim}: {dense_coarse:e} {dense_fine:e}"
            );
        }
    }

    #[test]
    fn steps_never_cross_t_end_nor_max_step() {
        let (mut sys, mut x, mut ig) = start(2, 1e-4, f64::INFINITY, |s| s.max_step = 0.3);
        let mut t = 0.0;
        for i in 1..=40 {
            let t_end = 0.137 * i as f64;
            let first = sys.steps.len();
            assert_eq!(ig.advance(&mut sys, t, &mut x, t_end), Outcome::Reached);
            let steps = &sys.steps[first..];
            assert!(!steps.is_empty());
            assert_eq!(steps[0].0, t);
            for &(t0, h) in steps {
                assert!(t0 + h <= t_end && h <= sys.max_step, "{t0} + {h} > {t_end}");
            }
            t = t_end;
        }
        assert!(max_err(&x, &sys.exact(t)) < 1e-3);
    }

    #[test]
    fn the_recorded_error_bounds_the_step() {
        // At 1e-3 the oscillator alone takes steps of about 0.3; a system
        // whose recorded history errs by (h/0.05)^5 keeps them at 0.05, and
        // the controller finds that bound rather than staying far below it.
        let (mut sys, mut x, mut ig) = start(2, 1e-3, f64::INFINITY, |s| s.recorded_at = 0.05);
        assert_eq!(ig.advance(&mut sys, 0.0, &mut x, 10.0), Outcome::Reached);
        let longest = sys.steps.iter().map(|s| s.1).fold(0.0, f64::max);
        let n = sys.steps.len() as f64;
        assert!(
            longest <= 0.05 && n < 10.0 / 0.03,
            "longest {longest}, {n} steps"
        );
    }

    #[test]
    fn chopping_barely_changes_the_solution() {
        let tol = 1e-8;
        let (mut sys, mut one, mut ig) = start(2, tol, f64::INFINITY, |_| {});
        assert_eq!(ig.advance(&mut sys, 0.0, &mut one, 1.0), Outcome::Reached);

        let mut ten = sys.x0();
        let mut ig = Dopri5::new(2, tol, tol, f64::INFINITY);
        for i in 0..10 {
            let (t, t_end) = (0.1 * i as f64, 0.1 * (i + 1) as f64);
            assert_eq!(ig.advance(&mut sys, t, &mut ten, t_end), Outcome::Reached);
        }
        assert!(max_err(&one, &ten) < 10.0 * tol, "{one:?} {ten:?}");
    }

    #[test]
    fn restoring_h_next_continues_bit_identically() {
        let (mut sys, mut x, mut ig) = start(2, 1e-6, 0.5, |_| {});
        ig.advance(&mut sys, 0.0, &mut x, 0.7);
        let (saved_x, saved_h) = (x.clone(), ig.h_next());
        ig.advance(&mut sys, 0.7, &mut x, 1.9);
        let first = x.clone();

        let mut other = Dopri5::new(2, 1e-6, 1e-6, 0.5);
        other.set_h_next(saved_h);
        x = saved_x;
        other.advance(&mut sys, 0.7, &mut x, 1.9);
        assert_eq!(x, first);
    }

    #[test]
    fn stop_keeps_the_step_start() {
        let (mut sys, mut x, mut ig) = start(1, 1e-6, 0.1, |s| s.stop_after = 3);
        let outcome = ig.advance(&mut sys, 0.0, &mut x, 1.0);
        let &(t0, h) = sys.steps.last().unwrap();
        assert_eq!(outcome, Outcome::Stopped { t: t0 + h });
        assert!(max_err(&x, &sys.exact(t0 + h)) < 1e-6);
    }

    #[test]
    fn non_finite_derivative_fails_at_last_good_time() {
        let (mut sys, mut x, mut ig) = start(1, 1e-6, f64::INFINITY, |s| s.nan_after = 0.5);
        let Outcome::Failed { t } = ig.advance(&mut sys, 0.0, &mut x, 1.0) else {
            panic!("expected failure");
        };
        assert!(t <= 0.5 && t > 0.49, "{t}");
        assert!(max_err(&x, &sys.exact(t)) < 1e-6);
    }
}
