//! The travelling wave's past (docs/model.md §3.2, §15.1): the waves
//! leaving both ends, recorded from every accepted step's dense output, the
//! kinks they carry one travel time on, and the step bound and error
//! estimate that keep the recorded history as accurate as the state.
#![allow(non_snake_case)]

use super::{PlantOde, FLOW, G, NX_MAX, Q_HR, X_ST};
use crate::numerics::delay;
use crate::numerics::dual::Real;
use crate::numerics::DenseOutput;
use crate::plant::penstock::wave_lower_end;
use crate::plant::turbine::ieee;
use crate::plant::waterway::{inflow_from_wave, junction_head};
use crate::plant::TurbineModel;

/// Wave history samples recorded per accepted step (at quarter steps, from
/// the integrator's dense output), so that the interpolation of the delayed
/// waves is much finer than the step (`history_error` checks that it is).
pub(super) const WAVE_SAMPLES_PER_STEP: usize = 4;

/// Longest step per wave travel time: the delayed times of a step then stay
/// NODES/2 sample spacings behind its start, so every delayed value is read
/// on a centred stencil of samples already recorded (none of the step's own).
const WAVE_STEP_PER_T_E: f64 =
    WAVE_SAMPLES_PER_STEP as f64 / (WAVE_SAMPLES_PER_STEP + delay::NODES / 2) as f64;

/// Where the history's error is estimated, in sample spacings from the
/// step's start: between the first two interior samples, where the
/// polynomial through the step's samples errs most.
const CHECK_AT: f64 = 1.5;

/// Where it is estimated too in a step that starts at a kink: the history
/// reads the first interval after a kink on a one-sided stencil, and the
/// wave leaving bends sharply in the first one or two milliseconds after a
/// kink's arrival, which the samples of a longer step round off (by 6.5e-7
/// at 2.5 ms spacing in the transient of docs/model.md §15.1).
const CHECK_AFTER_KINK_AT: f64 = 0.5;

/// How much shorter than the longest step (see `capacity`) the internal
/// steps may be, on average over the history's span, before the
/// preallocated history would have to grow.
const HISTORY_STEP_MARGIN: f64 = 8.0;

/// Closest spacing of two history samples, per wave travel time; kinks
/// closer than that count as one.
pub(super) const MIN_SPACING_PER_T_E: f64 = 1e-4;

/// Samples the history is preallocated for. It spans 2*T_e (the delay
/// line's horizon). The adaptive steps follow the tolerance, far below the
/// longest step in transients, so room is made for steps down to
/// min(longest step, T_e/16)/HISTORY_STEP_MARGIN on average: the history
/// then does not grow, and fmi2DoStep does not allocate
/// (tests/alloc_free.rs). Samples closer than MIN_SPACING_PER_T_E*T_e are
/// skipped, so that steps shortened far below any the tolerance asks for
/// (e.g. at a located switch) cannot make it grow without bound; the
/// history is exact to far below any tolerance at that spacing.
pub(super) fn capacity(T_e: f64, longest_step: f64) -> usize {
    let finest = longest_step.min(T_e / 16.0) / HISTORY_STEP_MARGIN;
    WAVE_SAMPLES_PER_STEP * ((2.0 * T_e / finest).ceil() as usize + 8)
}

/// The waves leaving at the sample points of one step, with the step
/// (start, length, end state) they belong to.
#[derive(Clone, Copy, Debug)]
pub(super) struct StepSamples {
    t0: f64,
    h: f64,
    x1: [f64; NX_MAX],
    waves: [[f64; 2]; WAVE_SAMPLES_PER_STEP + 1],
}

impl StepSamples {
    pub(super) const NONE: StepSamples = StepSamples {
        t0: f64::NAN,
        h: f64::NAN,
        x1: [f64::NAN; NX_MAX],
        waves: [[f64::NAN; 2]; WAVE_SAMPLES_PER_STEP + 1],
    };

    fn of(&self, step: &dyn DenseOutput) -> bool {
        let x1 = step.x1();
        self.t0 == step.t0() && self.h == step.h() && self.x1[..x1.len()] == *x1
    }
}

/// Times closer than this count as the same kink (rounding of step ends).
fn break_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

impl PlantOde {
    /// The travelling wave's ends at turbine flow q, with the waves
    /// [W+, W-] arriving (docs/model.md §3.2): the penstock inflow and
    /// junction head the upper characteristic gives, and the waves leaving
    /// [W+, W-] = [h_j + Z_0*q_in, hh - Z_0*q].
    pub(super) fn wave_ends<R: Real>(
        &self,
        x_st: R,
        q_hr: R,
        q: R,
        [W_plus_d, W_minus_d]: [R; 2],
    ) -> (R, R, [R; 2]) {
        let f_p0 = self.p.f_p0;
        let q_in = inflow_from_wave(f_p0, self.Z_0, x_st, q_hr, W_minus_d);
        let h_j = junction_head(f_p0, x_st, q_hr, q_in);
        let (_, W_minus) = wave_lower_end(self.Z_0, W_plus_d, q);
        (q_in, h_j, [h_j + q_in * self.Z_0, W_minus])
    }

    /// [W+, W-] leaving the ends at (t, x): the expressions of `evaluate`,
    /// without the turbine power, governor and derivatives that the history
    /// does not need.
    fn waves_leaving(&self, t: f64, x: &[f64]) -> [f64; 2] {
        let arriving = self.waves.eval(t - self.p.T_e);
        let q = match self.s.turbine {
            // The pump's state is its own flow q_p = -q.
            _ if self.pumping() => -x[FLOW],
            TurbineModel::Euler => self.c.r * x[FLOW],
            _ => ieee::flow_travelling_wave(x[G].max(0.0), self.Z_0, self.p.f_p1, arriving[0]),
        };
        self.wave_ends(x[X_ST], x[Q_HR], q, arriving).2
    }

    /// Longest step from `t`: a fraction of the travel time, and landing on
    /// the next kink.
    pub(super) fn wave_step_bound(&self, t: f64) -> f64 {
        let cap = WAVE_STEP_PER_T_E * self.p.T_e;
        match self.pending.iter().find(|&&b| b > t + break_tolerance(t)) {
            Some(&b) => cap.min(b - t),
            None => cap,
        }
    }

    /// Inputs or settings change at `t` (state `x`): the waves leaving then
    /// get a kink, which arrives at the other end one travel time later.
    pub(crate) fn mark_change(&mut self, t: f64, x: &[f64]) {
        if !self.travelling_wave() {
            return;
        }
        if self
            .waves
            .newest()
            .is_none_or(|tn| t - tn > break_tolerance(t))
        {
            let waves = self.waves_leaving(t, x);
            self.waves.push(t, waves);
        }
        self.waves.mark_break();
        self.add_pending(t + self.p.T_e);
    }

    /// Inserts a coming kink in time order, merging near-duplicates.
    fn add_pending(&mut self, b: f64) {
        let i = self.pending.partition_point(|&p| p < b);
        let near = |j: usize| {
            self.pending
                .get(j)
                .is_some_and(|&p| (p - b).abs() < self.wave_spacing)
        };
        if !(near(i) || (i > 0 && near(i - 1))) {
            self.pending.insert(i, b);
        }
    }

    /// The history's interpolation error over this step, estimated where it
    /// is largest between the samples `record` records: the wave there from
    /// the dense output against the polynomial through the step's samples
    /// (one degree lower and off-centre, so an overestimate of the history's
    /// centred quintic). Measured against the tolerance of a 1 pu head, not
    /// relative to the wave: W = h +- Z_0*q is a head offset by 4 to 6 pu,
    /// and its error goes into the turbine's head one for one.
    pub(super) fn history_error(&self, step: &dyn DenseOutput, atol: f64, rtol: f64) -> f64 {
        let (t0, h) = (step.t0(), step.h());
        let n = step.x1().len();
        let mut x = [0.0; NX_MAX];
        let mut wave = |s: f64| {
            let theta = s / WAVE_SAMPLES_PER_STEP as f64;
            step.eval(theta, &mut x[..n]);
            self.waves_leaving(t0 + theta * h, &x[..n])
        };
        let nodes: [[f64; 2]; WAVE_SAMPLES_PER_STEP + 1] = std::array::from_fn(|k| wave(k as f64));
        let mut x1 = [0.0; NX_MAX];
        x1[..n].copy_from_slice(step.x1());
        self.samples.set(StepSamples {
            t0,
            h,
            x1,
            waves: nodes,
        });
        let after_kink = self.waves.newest_is_break()
            && self
                .waves
                .newest()
                .is_some_and(|tn| (tn - t0).abs() <= break_tolerance(t0));
        let mut error_at = |s: f64| {
            let direct = wave(s);
            let mut interpolated = [0.0; 2];
            for (j, vj) in nodes.iter().enumerate() {
                let w: f64 = (0..nodes.len())
                    .filter(|&m| m != j)
                    .map(|m| (s - m as f64) / (j as f64 - m as f64))
                    .product();
                for (o, v) in interpolated.iter_mut().zip(vj) {
                    *o += w * v;
                }
            }
            direct
                .iter()
                .zip(interpolated)
                .map(|(d, i)| (d - i).abs() / (atol + rtol))
                .fold(0.0, f64::max)
        };
        let err = error_at(CHECK_AT);
        if after_kink {
            err.max(error_at(CHECK_AFTER_KINK_AT))
        } else {
            err
        }
    }

    /// Records the waves leaving over an accepted step (the samples
    /// `history_error` computed for it, if it was that step), and moves a
    /// kink the step landed on one travel time on.
    pub(super) fn record(&mut self, step: &dyn DenseOutput) {
        let (t0, h) = (step.t0(), step.h());
        let t1 = t0 + h;
        // A kink reached: the step was cut to land on it (`wave_step_bound`).
        let at_break = self
            .pending
            .front()
            .is_some_and(|&b| b <= t1 + break_tolerance(t1));
        let n = step.x1().len();
        let mut x = [0.0; NX_MAX];
        let cached = self.samples.replace(StepSamples::NONE);
        let cached = cached.of(step).then_some(cached.waves);
        for i in 1..=WAVE_SAMPLES_PER_STEP {
            let theta = i as f64 / WAVE_SAMPLES_PER_STEP as f64;
            let t = t0 + theta * h;
            let last = i == WAVE_SAMPLES_PER_STEP && at_break;
            if !last
                && self
                    .waves
                    .newest()
                    .is_some_and(|tn| t - tn < self.wave_spacing)
            {
                continue;
            }
            let waves = match cached {
                Some(w) => w[i],
                None => {
                    step.eval(theta, &mut x[..n]);
                    self.waves_leaving(t, &x[..n])
                }
            };
            self.waves.push(t, waves);
        }
        if at_break {
            self.waves.mark_break();
            while self
                .pending
                .front()
                .is_some_and(|&b| b <= t1 + break_tolerance(t1))
            {
                self.pending.pop_front();
            }
            // The wave carries the kink on: neutral delay equations do
            // not smooth it out.
            self.add_pending(t1 + self.p.T_e);
        }
    }
}
