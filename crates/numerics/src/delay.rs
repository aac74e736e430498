//! History of vector samples for retarded values x(t - tau), interpolated
//! with quintic Lagrange polynomials on centred stencils.
//!
//! Quintic: its error is O(spacing^6), below the O(h^5) local error of the
//! steps that produce the samples (a few per step), so the history is as
//! accurate as the integration. Centred (three nodes each side of `t`): a
//! history read back into itself one travel time later (the waves reflect
//! at both ends) would make an off-centre stencil amplify its own error
//! from pass to pass, like an off-centre semi-Lagrangian scheme.

use std::cell::Cell;
use std::collections::VecDeque;

/// Nodes of the interpolating polynomial (even: centred on the interval).
pub const NODES: usize = 6;

/// A time-ordered history of samples (t, [f64; M]) covering at least the last
/// `horizon` seconds.
///
/// Before the first sample the history is constant (the steady state before
/// the start, see [`reset`](Self::reset)). Samples are kept in a ring buffer
/// preallocated for `capacity` samples; a push beyond that grows it instead
/// of losing history, so size `capacity` for horizon / smallest step.
#[derive(Debug)]
pub struct DelayLine<const M: usize> {
    horizon: f64,
    /// Kept contiguous (see `push`), so that reads search and index a plain
    /// slice.
    samples: VecDeque<(f64, [f64; M])>,
    /// `inverse_denominators[i]`: 1/prod(t_j - t_m, m != j) of the Lagrange
    /// weights on the NODES samples from `i`, computed once per sample
    /// rather than at each of the dozen reads per step.
    inverse_denominators: VecDeque<[f64; NODES]>,
    /// Sample times across which the history is not smooth: interpolation
    /// never mixes nodes from both sides of one.
    breaks: VecDeque<f64>,
    /// Where the last read found its place: the reads of a step lie within
    /// a few samples of each other, so a walk from there beats a binary
    /// search (whose dependent loads dominated the read).
    hint: Cell<usize>,
}

/// A clone keeps the preallocated room (a derived clone would shrink it to
/// the samples held, and the next pushes would allocate).
impl<const M: usize> Clone for DelayLine<M> {
    fn clone(&self) -> Self {
        fn copy<T: Copy>(d: &VecDeque<T>) -> VecDeque<T> {
            let mut out = VecDeque::with_capacity(d.capacity());
            out.extend(d.iter().copied());
            out
        }
        Self {
            horizon: self.horizon,
            samples: copy(&self.samples),
            inverse_denominators: copy(&self.inverse_denominators),
            breaks: copy(&self.breaks),
            hint: self.hint.clone(),
        }
    }
}

impl<const M: usize> DelayLine<M> {
    /// An empty history; call [`reset`](Self::reset) before
    /// [`eval`](Self::eval).
    pub fn new(horizon: f64, capacity: usize) -> Self {
        Self {
            horizon,
            samples: VecDeque::with_capacity(capacity.max(NODES)),
            inverse_denominators: VecDeque::with_capacity(capacity.max(NODES)),
            breaks: VecDeque::with_capacity(capacity / NODES + NODES),
            hint: Cell::new(0),
        }
    }

    /// Constant history `value` up to and at `t0`.
    pub fn reset(&mut self, t0: f64, value: [f64; M]) {
        self.samples.clear();
        self.inverse_denominators.clear();
        self.breaks.clear();
        self.samples.push_back((t0, value));
    }

    /// The history is not smooth at the newest sample (e.g. an input jumped
    /// there): later interpolation keeps to one side of it.
    pub fn mark_break(&mut self) {
        if let Some(&(t, _)) = self.samples.back() {
            if self.breaks.back().is_none_or(|&b| b < t) {
                self.breaks.push_back(t);
            }
        }
    }

    /// Append a sample at `t` (strictly after the newest one) and drop those
    /// no longer needed: every time in [newest - horizon, newest] keeps
    /// NODES/2 nodes on each side where the history has them.
    pub fn push(&mut self, t: f64, value: [f64; M]) {
        debug_assert!(
            self.samples.back().is_none_or(|&(tb, _)| t > tb),
            "non-increasing time {t}"
        );
        self.samples.push_back((t, value));
        // Moves the samples only when the ring wraps, once per about
        // capacity - len pushes.
        self.samples.make_contiguous();
        if let Some(start) = self.samples.len().checked_sub(NODES) {
            let d = inverse_denominators(self.nodes(start));
            self.inverse_denominators.push_back(d);
        }
        let oldest_needed = t - self.horizon;
        while self.samples.len() > NODES && self.samples[NODES / 2].0 <= oldest_needed {
            self.samples.pop_front();
            self.inverse_denominators.pop_front();
        }
        let oldest = self.samples[0].0;
        while self.breaks.front().is_some_and(|&b| b < oldest) {
            self.breaks.pop_front();
        }
    }

    /// The NODES samples from `start`.
    fn nodes(&self, start: usize) -> &[(f64, [f64; M])] {
        &self.samples.as_slices().0[start..start + NODES]
    }

    /// The newest sample is a break: a step starting there starts at a kink.
    pub fn newest_is_break(&self) -> bool {
        self.breaks
            .back()
            .is_some_and(|&b| Some(b) == self.newest())
    }

    /// The value at `t`: the first sample's before it, Lagrange
    /// interpolation on the NODES nodes around `t` inside the history (fewer
    /// and lower order only while there are fewer samples), the newest
    /// sample's after it (no extrapolation). O(log n).
    ///
    /// # Panics
    /// If the history is empty.
    pub fn eval(&self, t: f64) -> [f64; M] {
        let samples = self.samples.as_slices().0;
        let n = samples.len();
        let (first_t, first) = *samples.first().expect("DelayLine::eval on empty history");
        if t <= first_t {
            return first;
        }
        let t = t.min(samples[n - 1].0);
        let i = self.place(samples, t);
        let (lo, hi) = self.smooth_piece(samples, t, i);
        let k = (hi + 1 - lo).min(NODES);
        let start = i.saturating_sub(NODES / 2).clamp(lo, hi + 1 - k);
        if k == NODES {
            return self.full(t, start);
        }
        let nodes = &samples[start..start + k];
        let mut out = [0.0; M];
        for (j, (tj, vj)) in nodes.iter().enumerate() {
            let w: f64 = nodes
                .iter()
                .enumerate()
                .filter(|&(m, _)| m != j)
                .map(|(_, (tm, _))| (t - tm) / (tj - tm))
                .product();
            for (o, v) in out.iter_mut().zip(vj) {
                *o += w * v;
            }
        }
        out
    }

    /// The `i` with samples[i - 1].0 < t <= samples[i].0, for t after the
    /// first sample and at most the last (so there are two at least).
    fn place(&self, samples: &[(f64, [f64; M])], t: f64) -> usize {
        const WALK: usize = 4;
        let n = samples.len();
        let mut i = self.hint.get().clamp(1, n - 1);
        for _ in 0..WALK {
            if samples[i].0 < t {
                i += 1;
                if i == n {
                    break;
                }
            } else if samples[i - 1].0 >= t {
                i -= 1;
                if i == 0 {
                    break;
                }
            } else {
                self.hint.set(i);
                return i;
            }
        }
        let i = samples.partition_point(|&(ts, _)| ts < t);
        self.hint.set(i);
        i
    }

    /// The samples [lo, hi] the nodes for `t` may span: the smooth piece
    /// between the breaks around `t` (`i` is the first sample at or after
    /// `t`). The samples are searched only when a break falls inside the
    /// default window.
    fn smooth_piece(&self, samples: &[(f64, [f64; M])], t: f64, i: usize) -> (usize, usize) {
        let n = samples.len();
        let window = (i.saturating_sub(NODES / 2), (i + NODES / 2 - 1).min(n - 1));
        let j = self.breaks.partition_point(|&b| b < t);
        let lo_t = j
            .checked_sub(1)
            .map_or(f64::NEG_INFINITY, |j| self.breaks[j]);
        let hi_t = self.breaks.get(j).copied().unwrap_or(f64::INFINITY);
        if samples[window.0].0 >= lo_t && samples[window.1].0 <= hi_t {
            return (0, n - 1);
        }
        let lo = samples.partition_point(|&(ts, _)| ts < lo_t);
        let hi = samples.partition_point(|&(ts, _)| ts <= hi_t) - 1;
        (lo, hi)
    }

    /// Lagrange interpolation at `t` on the NODES samples from `start`
    /// (the hot path of every delayed value): the weights' numerators from
    /// prefix and suffix products, their denominators from the cache.
    #[inline]
    fn full(&self, t: f64, start: usize) -> [f64; M] {
        let nodes = self.nodes(start);
        let inverse = &self.inverse_denominators[start];
        let d: [f64; NODES] = std::array::from_fn(|j| t - nodes[j].0);
        let mut before = [1.0; NODES];
        for j in 1..NODES {
            before[j] = before[j - 1] * d[j - 1];
        }
        let mut after = 1.0;
        let mut out = [0.0; M];
        for j in (0..NODES).rev() {
            let w = before[j] * after * inverse[j];
            after *= d[j];
            for (o, v) in out.iter_mut().zip(&nodes[j].1) {
                *o += w * v;
            }
        }
        out
    }

    /// The break times, oldest first, for serialization.
    pub fn breaks(&self) -> impl Iterator<Item = f64> + '_ {
        self.breaks.iter().copied()
    }

    /// The samples, oldest first, for serialization.
    pub fn samples(&self) -> impl Iterator<Item = (f64, [f64; M])> + '_ {
        self.samples.iter().copied()
    }

    /// Number of samples held.
    /// Time of the latest sample.
    pub fn newest(&self) -> Option<f64> {
        self.samples.back().map(|s| s.0)
    }

    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// No samples yet.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Replace the content by `samples` (oldest first), e.g. from
    /// [`samples`](Self::samples); keeps the allocation.
    pub fn restore(
        &mut self,
        samples: impl IntoIterator<Item = (f64, [f64; M])>,
        breaks: impl IntoIterator<Item = f64>,
    ) {
        self.samples.clear();
        self.samples.extend(samples);
        self.samples.make_contiguous();
        self.inverse_denominators.clear();
        for start in 0..(self.samples.len() + 1).saturating_sub(NODES) {
            let d = inverse_denominators(self.nodes(start));
            self.inverse_denominators.push_back(d);
        }
        self.breaks.clear();
        self.breaks.extend(breaks);
        debug_assert!(self
            .samples
            .iter()
            .zip(self.samples.iter().skip(1))
            .all(|(a, b)| a.0 < b.0));
    }
}

/// 1/prod(t_j - t_m, m != j) for each node j.
fn inverse_denominators<const M: usize>(nodes: &[(f64, [f64; M])]) -> [f64; NODES] {
    std::array::from_fn(|j| {
        let den: f64 = (0..NODES)
            .filter(|&m| m != j)
            .map(|m| nodes[j].0 - nodes[m].0)
            .product();
        1.0 / den
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(ts: &[f64], f: impl Fn(f64) -> [f64; 2]) -> DelayLine<2> {
        let mut d = DelayLine::new(f64::INFINITY, 4);
        d.reset(ts[0], f(ts[0]));
        for &t in &ts[1..] {
            d.push(t, f(t));
        }
        d
    }

    #[test]
    fn quintic_is_exact_on_non_uniform_nodes() {
        let f = |t: f64| {
            let p = 1.0 - 2.0 * t + 0.5 * t * t - 0.3 * t.powi(3) + 0.2 * t.powi(4);
            [p - 0.05 * t.powi(5), 3.0 * t]
        };
        let ts = [0.0, 0.1, 0.35, 0.4, 0.9, 1.0, 1.7, 2.05, 2.1];
        let d = line(&ts, f);
        for i in 0..=210 {
            let t = 0.01 * i as f64;
            let (got, want) = (d.eval(t), f(t));
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() < 1e-12, "t {t}: {g} vs {w}");
            }
        }
    }

    #[test]
    fn few_samples_lower_the_order() {
        let d = line(&[1.0, 2.0], |t| [t, -t]);
        assert_eq!(d.eval(1.5), [1.5, -1.5]);
        assert_eq!(d.eval(3.0), [2.0, -2.0]);
    }

    #[test]
    fn sine_error_is_sixth_order() {
        let err = |h: f64| {
            let n = (10.0 / h) as usize;
            let ts: Vec<f64> = (0..=n).map(|i| i as f64 * h).collect();
            let d = line(&ts, |t| [t.sin(), t.cos()]);
            (0..1000)
                .map(|i| 0.0095 * i as f64)
                .map(|t| (d.eval(t)[0] - t.sin()).abs())
                .fold(0.0, f64::max)
        };
        let order = (err(0.1) / err(0.05)).log2();
        assert!((5.7..6.3).contains(&order), "order {order}");
    }

    #[test]
    fn constant_before_start_and_clamped_after_end() {
        let d = line(&[0.0, 0.5, 1.0, 1.5, 2.0], |t| [t * t, 1.0]);
        assert_eq!(d.eval(-3.0), [0.0, 1.0]);
        assert_eq!(d.eval(0.0), [0.0, 1.0]);
        assert_eq!(d.eval(5.0), [4.0, 1.0]);
        assert_eq!(d.eval(1.5), [2.25, 1.0]);
    }

    #[test]
    fn pruning_keeps_the_horizon() {
        let mut d = DelayLine::<1>::new(1.0, 16);
        d.reset(0.0, [0.0]);
        let h = 0.1;
        for i in 1..=100 {
            let t = i as f64 * h;
            d.push(t, [t.sin()]);
            let oldest = d.samples().next().unwrap().0;
            assert!(d.len() <= (1.0 / h) as usize + NODES, "{} samples", d.len());
            if t > 1.5 {
                let inner = d.samples().nth(NODES / 2 - 1).unwrap().0;
                assert!(
                    inner <= t - 1.0 && oldest > t - 1.0 - (NODES / 2 + 1) as f64 * h,
                    "t {t}: oldest {oldest}"
                );
                let tq = t - 1.0;
                assert!((d.eval(tq)[0] - tq.sin()).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn reads_in_any_order_find_the_same_nodes() {
        // The walk from the last read's place must land where a binary
        // search does, however far the reads jump: compared with a copy
        // restored before every read (its search starts afresh).
        let ts: Vec<f64> = (0..200)
            .map(|i| 0.05 * i as f64 + 0.001 * (i % 7) as f64)
            .collect();
        let d = line(&ts, |t| [t.sin(), (2.0 * t).cos()]);
        let saved: Vec<_> = d.samples().collect();
        let mut x = 0.37_f64;
        for _ in 0..500 {
            x = (x * 3.9 * (1.0 - x)).clamp(1e-3, 0.999);
            let t = x * 10.0;
            let mut fresh = DelayLine::new(f64::INFINITY, 8);
            fresh.restore(saved.iter().copied(), d.breaks());
            assert_eq!(d.eval(t), fresh.eval(t), "t = {t}");
        }
    }

    #[test]
    fn restore_round_trip() {
        let d = line(&[0.0, 0.3, 0.5, 0.6, 1.0], |t| [t.exp(), t]);
        let saved: Vec<_> = d.samples().collect();
        let mut other = DelayLine::new(f64::INFINITY, 8);
        other.reset(7.0, [1.0, 1.0]);
        other.restore(saved.iter().copied(), d.breaks());
        assert_eq!(other.len(), d.len());
        assert!(other.samples().eq(d.samples()));
        assert_eq!(other.eval(0.42), d.eval(0.42));
    }

    #[test]
    fn interpolation_keeps_to_one_side_of_a_break() {
        // A kink at t = 1: |t - 1| sampled at 0.25 spacing. Across the kink
        // a cubic would round it off; with the break each side is exact.
        let mut d = DelayLine::new(f64::INFINITY, 64);
        d.reset(0.0, [1.0]);
        for i in 1..=8 {
            let t = i as f64 * 0.25;
            d.push(t, [(t - 1.0f64).abs()]);
            if i == 4 {
                d.mark_break();
            }
        }
        for &t in &[0.6, 0.9, 0.99, 1.0, 1.01, 1.1, 1.4] {
            assert!(
                (d.eval(t)[0] - (t - 1.0f64).abs()).abs() < 1e-14,
                "t = {t}: {:?}",
                d.eval(t)
            );
        }
        let breaks: Vec<f64> = d.breaks().collect();
        assert_eq!(breaks, vec![1.0]);
    }

    #[test]
    fn a_short_piece_between_two_breaks_stays_inside_them() {
        // Breaks at 1.0 and 1.2 with only three samples between them: the
        // interpolation there uses those three (a quadratic, exact for one).
        let f = |t: f64| {
            if (1.0..=1.2).contains(&t) {
                t * t
            } else {
                7.0 * t
            }
        };
        let mut d = DelayLine::new(f64::INFINITY, 64);
        d.reset(0.0, [0.0]);
        for &t in &[0.25, 0.5, 0.75, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5] {
            d.push(t, [f(t)]);
            if t == 1.0 || t == 1.2 {
                d.mark_break();
            }
        }
        for &t in &[1.02, 1.05, 1.15, 1.19] {
            assert!(
                (d.eval(t)[0] - t * t).abs() < 1e-14,
                "t = {t}: {:?}",
                d.eval(t)
            );
        }
    }
}
