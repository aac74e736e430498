//! The converter's controls (docs/model.md §13), knowing nothing of FMI:
//!
//! ```text
//! T_f * df_m/dt = f_grid - f_m
//! P*  = P_ref + K_f*dz(1 - f_grid) - 2*H_v*df_m/dt + P_ffr_out
//! P_lim = min(P_max, P_guard(omega)),  P_floor = clamp(P_turbine, 0, P_max)
//! P_guard = P_floor + (P_max - P_floor)*clamp((omega - omega_trip)/(omega_guard - omega_trip), 0, 1)
//! T_p * dP_g/dt = min(max(P*, P_min), P_lim) - P_g,   |dP_g/dt| <= P_rate
//! ```
//!
//! The guard stops the converter drawing on the shaft's kinetic energy: it
//! takes the power down towards the turbine's `P_turbine`, not to zero, so a
//! slowing unit keeps its base power (unconnected, `P_turbine = 0`, it is the
//! guard down to zero). It is a protection, so it wins over `P_min`: at and
//! below `omega_trip` the converter draws `P_floor` even if `P_min` is above
//! it. The dead band is continuous (the droop starts from zero at the band's
//! edge), so the set-point never jumps with the frequency.
//!
//! The capability bound (docs/model.md §13, "Capability"): the sustained part
//! `S = P_ref + K_f*dz(1 - f_grid)` is bounded by `B = max(P_avail, P_min)`
//! except during a boost, [`Boost`]; the virtual inertia share is never bounded
//! by it, so in the first line `P_ref + K_f*dz(..)` becomes `P_sust = min(S, B + cap)`.
//!
//! The fast frequency reserve (docs/model.md §13, "Fast frequency reserve"),
//! [`Ffr`]: `P_ffr_out` steps to `P_ffr` when `f_grid` falls to `f_ffr`, is held,
//! then ramped back; it lasts seconds, so like the virtual inertia it comes
//! after the capability bound.
//!
//! Pump mode (docs/model.md §13, "Pump mode"): the sign of the set-point
//! decides, `P_ref < 0` pumping (absorbed power `-P_g`), so that no extra
//! input can disagree with the set-point's direction. `P*` is the same sum,
//! so a frequency drop raises it, lowering the absorbed power (upward
//! reserve), and the lag and rate limit are the same; the limits are the
//! pump's zone, kept the fraction m = `pump_margin` inside it, and the
//! rating, `P_target = max(min(P*, -P_pump_min*(1 + m)), -min(P_max,
//! P_pump_max*(1 - m)))` (the rating
//! wins, as the guard does in generating mode; the margin because the speed
//! overshoots a little when it settles at a zone limit, and VSHP stops a run
//! that leaves the zone). The generating-only pieces are off: the speed guard (a pump's speed
//! falls with its power by design, there is no stall to stop), the
//! capability bound with its boost (nothing to bound: VSHP's `P_avail` is 0
//! in pump mode) and the floor `P_min`. The FFR stays: it lowers the absorbed
//! power as it raises the generated one.

use numerics::dopri5::Dopri5;
use numerics::{DenseOutput, Flow, Integrator, OdeSystem, Outcome};

/// Tunable settings of the controls, per unit of the unit's rating.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(non_snake_case)]
pub struct Params {
    pub K_f: f64,
    pub dz: f64,
    pub H_v: f64,
    pub T_f: f64,
    pub T_p: f64,
    pub P_min: f64,
    pub P_max: f64,
    pub omega_guard: f64,
    pub omega_trip: f64,
    pub P_rate: f64,
    pub t_boost: f64,
    pub P_rate_back: f64,
    pub P_ffr: f64,
    pub f_ffr: f64,
    pub t_ffr_hold: f64,
    pub ffr_ramp: f64,
    pub t_ffr_rearm: f64,
    /// Fraction of the pump's zone limits kept inside them.
    pub pump_margin: f64,
}

/// The inputs at one instant, and their rates of change (first-order hold).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct Inputs {
    pub f_grid: f64,
    pub P_ref: f64,
    pub omega: f64,
    pub P_avail: f64,
    pub P_turbine: f64,
    /// The pump's zone of absorbed power (positive), pump mode only.
    pub P_pump_min: f64,
    pub P_pump_max: f64,
}

impl Inputs {
    /// `self` moved along `rate` by `dt`.
    pub fn along(&self, rate: &Inputs, dt: f64) -> Inputs {
        Inputs {
            f_grid: self.f_grid + rate.f_grid * dt,
            P_ref: self.P_ref + rate.P_ref * dt,
            omega: self.omega + rate.omega * dt,
            P_avail: self.P_avail + rate.P_avail * dt,
            P_turbine: self.P_turbine + rate.P_turbine * dt,
            P_pump_min: self.P_pump_min + rate.P_pump_min * dt,
            P_pump_max: self.P_pump_max + rate.P_pump_max * dt,
        }
    }

    /// Pump mode: a negative set-point (`-0.0` is generating).
    pub fn pumping(&self) -> bool {
        self.P_ref < 0.0
    }
}

/// Continuous states: filtered frequency and power drawn from the shaft.
pub const F_M: usize = 0;
pub const P_G: usize = 1;
pub const NX: usize = 2;

/// Everything the controls compute from the state and inputs at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(non_snake_case)]
pub struct Signals {
    /// Droop share `K_f*dz(1 - f_grid)`.
    pub P_droop: f64,
    /// Virtual inertia share `-2*H_v*df_m/dt`.
    pub P_inertia: f64,
    /// Fast frequency reserve share, [`Ffr::share`].
    pub P_ffr: f64,
    /// Sustained part `P_ref` + droop after the capability bound.
    pub P_sust: f64,
    /// Set-point before the limits.
    pub P_star: f64,
    /// Upper limit: `min(P_max, P_guard(omega))` generating, `-P_pump_min` pumping.
    pub P_lim: f64,
    /// Set-point after the limits.
    pub P_target: f64,
    /// `dP_g/dt` with the ramp limit.
    pub dP_g: f64,
    pub df_m: f64,
}

impl Params {
    /// Combinations the ranges of single variables cannot express.
    pub fn check(&self) -> Result<(), String> {
        if self.P_min > self.P_max {
            return Err(format!(
                "P_min = {} exceeds P_max = {}: need P_min <= P_max",
                self.P_min, self.P_max
            ));
        }
        if self.omega_trip > 0.0 && self.omega_trip >= self.omega_guard {
            return Err(format!(
                "omega_trip = {} is not below omega_guard = {}: need 0 < omega_trip < omega_guard \
                 (or omega_trip = 0 to turn the speed guard off)",
                self.omega_trip, self.omega_guard
            ));
        }
        Ok(())
    }

    /// The dead band: zero inside `[-dz, dz]`, shifted by `dz` outside.
    pub fn dead_band(&self, x: f64) -> f64 {
        if x > self.dz {
            x - self.dz
        } else if x < -self.dz {
            x + self.dz
        } else {
            0.0
        }
    }

    /// Largest power the speed allows: full above `omega_guard`, falling
    /// linearly to the floor, the turbine's power within `[0, P_max]`, at
    /// `omega_trip`, where the shaft stops decelerating from the converter's
    /// side; `omega_trip = 0` turns it off. With a floor of 0 this is
    /// `P_max*s` bit for bit (`P_max - 0` and `0 + x` are exact).
    pub fn p_guard(&self, u: &Inputs) -> f64 {
        if self.omega_trip == 0.0 {
            return self.P_max;
        }
        let s = (u.omega - self.omega_trip) / (self.omega_guard - self.omega_trip);
        // max/min, not clamp: no panic whatever the input.
        let floor = u.P_turbine.max(0.0).min(self.P_max);
        floor + (self.P_max - floor) * s.clamp(0.0, 1.0)
    }

    fn droop(&self, u: &Inputs) -> f64 {
        self.K_f * self.dead_band(1.0 - u.f_grid)
    }

    /// The capability bound on the sustained part: `P_avail`, but never below
    /// `P_min` (below it the turbine cannot even cover the converter's floor;
    /// the speed guard, not the bound, is the protection then).
    pub fn bound(&self, u: &Inputs) -> f64 {
        u.P_avail.max(self.P_min)
    }

    /// Sustained part above the bound (negative below it); in pump mode,
    /// which has no bound, `-inf`: never above it.
    pub fn excess(&self, u: &Inputs) -> f64 {
        if u.pumping() {
            return f64::NEG_INFINITY;
        }
        u.P_ref + self.droop(u) - self.bound(u)
    }

    /// The signals with the sustained part allowed `cap` above the bound
    /// ([`Boost::cap`]; infinite: unbounded, and then bit for bit the
    /// converter without the bound) and the FFR share `p_ffr`.
    pub fn signals(&self, u: &Inputs, x: &[f64; NX], cap: f64, p_ffr: f64) -> Signals {
        self.signals_in(u.pumping(), u, x, cap, p_ffr)
    }

    /// [`Params::signals`] in the mode `pump`, which [`advance`] holds over a
    /// piece of integration so that no stage sees the other mode's limits.
    fn signals_in(&self, pump: bool, u: &Inputs, x: &[f64; NX], cap: f64, p_ffr: f64) -> Signals {
        let df_m = (u.f_grid - x[F_M]) / self.T_f;
        let p_droop = self.droop(u);
        let p_inertia = -2.0 * self.H_v * df_m;
        let p_sust = if pump {
            u.P_ref + p_droop
        } else {
            (u.P_ref + p_droop).min(self.bound(u) + cap)
        };
        let mut p_star = p_sust + p_inertia;
        // Added only when non-zero: `-0.0 + 0.0` is `+0.0`, and with the FFR
        // idle the set-point is the one without it, bit for bit.
        if p_ffr != 0.0 {
            p_star += p_ffr;
        }
        let (p_lim, p_target) = if pump {
            // The rating is applied last: it wins over the zone's floor.
            let m = self.pump_margin;
            let p_lim = -(u.P_pump_min * (1.0 + m));
            (
                p_lim,
                p_star
                    .min(p_lim)
                    .max(-self.P_max.min(u.P_pump_max * (1.0 - m))),
            )
        } else {
            let p_lim = self.P_max.min(self.p_guard(u));
            (p_lim, p_star.max(self.P_min).min(p_lim))
        };
        let dp_g = ((p_target - x[P_G]) / self.T_p).clamp(-self.P_rate, self.P_rate);
        Signals {
            P_droop: p_droop,
            P_inertia: p_inertia,
            P_ffr: p_ffr,
            P_sust: p_sust,
            P_star: p_star,
            P_lim: p_lim,
            P_target: p_target,
            dP_g: dp_g,
            df_m,
        }
    }

    /// The steady state at held inputs, starting at `t`: filter settled,
    /// power at its target, the boost and the FFR as [`Boost::start`] and
    /// [`Ffr::start`] give them (neither adds anything at the start).
    pub fn equilibrium(&self, u: &Inputs, t: f64) -> ([f64; NX], Boost, Ffr) {
        let boost = Boost::start(self, u, t);
        let mut x = [u.f_grid, 0.0];
        x[P_G] = self.signals(u, &x, boost.cap(self, t), 0.0).P_target;
        (x, boost, Ffr::start(self, u, t))
    }

    /// Times at which the excess, inputs moving from `u0` at `t0` along
    /// `rate`, has a kink (the dead band's edges, `P_avail` crossing `P_min`)
    /// or a jump (`P_ref` crossing zero, the mode's change); not finite where
    /// an input does not move.
    fn kinks(&self, u0: &Inputs, rate: &Inputs, t0: f64) -> [f64; 4] {
        [
            t0 + (1.0 - self.dz - u0.f_grid) / rate.f_grid,
            t0 + (1.0 + self.dz - u0.f_grid) / rate.f_grid,
            t0 + (self.P_min - u0.P_avail) / rate.P_avail,
            t0 - u0.P_ref / rate.P_ref,
        ]
    }

    /// The first time in `(a, b]` at which "the excess is above `level`"
    /// (a linear function of time) differs from what it is at `a`. Between
    /// kinks the excess is linear in time (inputs on ramps), so the ends of
    /// the linear pieces miss no crossing; bisection then brackets it to
    /// rounding and returns the bracket's end on the new side.
    fn crossing(
        &self,
        u0: &Inputs,
        rate: &Inputs,
        t0: f64,
        a: f64,
        b: f64,
        level: impl Fn(f64) -> f64,
    ) -> Option<f64> {
        let above = |t: f64| self.excess(&u0.along(rate, t - t0)) > level(t);
        let side = above(a);
        let mut ends = [b; 5];
        for (e, k) in ends.iter_mut().zip(self.kinks(u0, rate, t0)) {
            if k > a && k < b {
                *e = k;
            }
        }
        ends.sort_by(f64::total_cmp);
        let mut lo = a;
        for hi in ends {
            if above(hi) != side {
                return Some(bisect(|t| above(t) != side, lo, hi));
            }
            lo = hi;
        }
        None
    }

    /// The first time in `(t, t1]` at which the mode differs from the one at
    /// `t` (`P_ref`, a straight line, crossing zero), located by bisection to
    /// rounding, or `t1`.
    fn mode_change(&self, u0: &Inputs, rate: &Inputs, t0: f64, t: f64, t1: f64) -> f64 {
        let pump = |s: f64| u0.along(rate, s - t0).pumping();
        let now = pump(t);
        if pump(t1) != now {
            bisect(|s| pump(s) != now, t, t1)
        } else {
            t1
        }
    }

    /// When the FFR, triggered at `since`, has ramped back to zero.
    fn ffr_end(&self, since: f64) -> f64 {
        since + self.t_ffr_hold + 1.0 / self.ffr_ramp
    }
}

/// The first time in `(lo, hi]` at which `flipped` holds, given that it
/// holds at `hi`, not at `lo`, and changes once in between: bisection to
/// rounding, returning the bracket's end on the new side, so that the
/// transition taken there sees the new side.
fn bisect(flipped: impl Fn(f64) -> bool, mut lo: f64, mut hi: f64) -> f64 {
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return hi;
        }
        if flipped(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
}

/// The memory of the capability bound: whether the unit may draw on its
/// shaft's kinetic energy for the droop above the bound (docs/model.md §13).
/// Its transitions are events in time, located exactly inside a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Boost {
    /// A boost is granted the moment the sustained part exceeds the bound.
    Armed,
    /// Granted at `since`: the whole excess passes until `since + t_boost`.
    Hold { since: f64 },
    /// After the hold: the excess allowed above the bound, `cap` at time
    /// `at`, falls at `P_rate_back` to zero. The unit is armed again once the
    /// sustained part has stayed at or below the bound for `t_boost`:
    /// `below_since` is when it last went there (`None`: above it now).
    Back {
        at: f64,
        cap: f64,
        below_since: Option<f64>,
    },
}

impl Boost {
    /// A start in equilibrium is dispatch, not an event: a sustained part
    /// above the bound there starts at the bound, with the boost spent.
    pub fn start(p: &Params, u: &Inputs, t: f64) -> Boost {
        if p.excess(u) > 0.0 {
            Boost::Back {
                at: t,
                cap: 0.0,
                below_since: None,
            }
        } else {
            Boost::Armed
        }
    }

    /// How far the sustained part may be above the bound at `t`.
    pub fn cap(&self, p: &Params, t: f64) -> f64 {
        match *self {
            Boost::Back { at, cap, .. } if t < ramp_end(p, at, cap) => {
                (cap - p.P_rate_back * (t - at)).max(0.0)
            }
            Boost::Back { .. } => 0.0,
            Boost::Armed | Boost::Hold { .. } => f64::INFINITY,
        }
    }

    /// Seconds of boost the unit could give from `t` on.
    pub fn remaining(&self, p: &Params, t: f64) -> f64 {
        match *self {
            Boost::Armed => p.t_boost,
            Boost::Hold { since } => (since + p.t_boost - t).max(0.0),
            Boost::Back { .. } => 0.0,
        }
    }

    /// Takes every transition due at `t` (inputs `u`).
    fn settle(&mut self, p: &Params, u: &Inputs, t: f64) {
        let excess = p.excess(u);
        let above = excess > 0.0;
        loop {
            *self = match *self {
                Boost::Armed if above => Boost::Hold { since: t },
                Boost::Hold { since } if t >= since + p.t_boost => Boost::Back {
                    at: t,
                    cap: excess.max(0.0),
                    below_since: (!above).then_some(t),
                },
                Boost::Back {
                    below_since: Some(s),
                    ..
                } if !above && t >= s + p.t_boost => Boost::Armed,
                Boost::Back {
                    at,
                    cap,
                    below_since,
                } if below_since.is_some() == above => Boost::Back {
                    at,
                    cap,
                    below_since: (!above).then_some(t),
                },
                _ => return,
            };
        }
    }

    /// The next time in `(t, t1]` at which a transition is due or the
    /// sustained part has a kink of the boost's making (the ramp back ends,
    /// or the excess meets the falling cap), or `t1`: pieces without them
    /// integrate alike whatever the communication steps.
    fn next_event(&self, p: &Params, u0: &Inputs, rate: &Inputs, t0: f64, t: f64, t1: f64) -> f64 {
        let (mut end, ramp) = match *self {
            Boost::Hold { since } => return (since + p.t_boost).min(t1),
            Boost::Armed => (t1, None),
            Boost::Back {
                at,
                cap,
                below_since,
            } => {
                let rearm = below_since.map_or(t1, |s| (s + p.t_boost).min(t1));
                let falling = t < ramp_end(p, at, cap);
                (rearm, falling.then_some((at, cap)))
            }
        };
        if let Some((at, cap)) = ramp {
            end = end.min(ramp_end(p, at, cap));
            let line = |t: f64| cap - p.P_rate_back * (t - at);
            end = p.crossing(u0, rate, t0, t, end, line).unwrap_or(end);
        }
        p.crossing(u0, rate, t0, t, end, |_| 0.0).unwrap_or(end)
    }

    /// Re-anchored at `t`, so that a `P_rate_back` changed between steps
    /// acts from the change on, without a jump.
    fn anchor(&mut self, p: &Params, t: f64) {
        let now = self.cap(p, t);
        if let Boost::Back { at, cap, .. } = self {
            (*at, *cap) = (t, now);
        }
    }
}

/// When the cap, `cap` at `at`, has fallen to zero.
fn ramp_end(p: &Params, at: f64, cap: f64) -> f64 {
    at + cap / p.P_rate_back
}

/// The fast frequency reserve (docs/model.md §13): a relay on the raw
/// `f_grid`, not on the filtered `f_m`, since the product asks for the full
/// power within 1.3 s of the crossing. Its transitions are events in time,
/// located exactly inside a step; `P_ffr = 0` turns it off (armed for ever,
/// no events, no share).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Ffr {
    /// Triggers the moment `f_grid` is at or below `f_ffr`.
    Armed,
    /// Triggered at `since`: `P_ffr` for `t_ffr_hold`, then falling at
    /// `ffr_ramp*P_ffr` per second to zero.
    Active { since: f64 },
    /// Ramped back to zero at `ended` (or started at or below `f_ffr`):
    /// armed again `t_ffr_rearm` later.
    Spent { ended: f64 },
}

impl Ffr {
    /// A start at or below the level is dispatch, not an event (as for the
    /// boost): the reserve starts spent.
    pub fn start(p: &Params, u: &Inputs, t: f64) -> Ffr {
        if p.P_ffr > 0.0 && u.f_grid <= p.f_ffr {
            Ffr::Spent { ended: t }
        } else {
            Ffr::Armed
        }
    }

    /// The FFR share of the set-point at `t`.
    pub fn share(&self, p: &Params, t: f64) -> f64 {
        match *self {
            Ffr::Active { since } => {
                let hold_end = since + p.t_ffr_hold;
                p.P_ffr * (1.0 - p.ffr_ramp * (t - hold_end)).clamp(0.0, 1.0)
            }
            Ffr::Armed | Ffr::Spent { .. } => 0.0,
        }
    }

    /// Takes every transition due at `t` (inputs `u`). A frequency still at
    /// or below the level when the reserve is armed again triggers it again.
    fn settle(&mut self, p: &Params, u: &Inputs, t: f64) {
        loop {
            *self = match *self {
                Ffr::Armed if p.P_ffr > 0.0 && u.f_grid <= p.f_ffr => Ffr::Active { since: t },
                Ffr::Active { since } if t >= p.ffr_end(since) => Ffr::Spent {
                    ended: p.ffr_end(since),
                },
                Ffr::Spent { ended } if t >= ended + p.t_ffr_rearm => Ffr::Armed,
                _ => return,
            };
        }
    }

    /// The next time in `(t, t1]` at which a transition is due or the share
    /// has a kink (the hold's end), or `t1`. The trigger: `f_grid` is on a
    /// straight line, so the first instant at or below the level is found
    /// by bisection to rounding.
    fn next_event(&self, p: &Params, u0: &Inputs, rate: &Inputs, t0: f64, t: f64, t1: f64) -> f64 {
        match *self {
            Ffr::Armed if p.P_ffr > 0.0 => {
                let low = |t: f64| u0.along(rate, t - t0).f_grid <= p.f_ffr;
                if low(t1) {
                    bisect(low, t, t1)
                } else {
                    t1
                }
            }
            Ffr::Armed => t1,
            Ffr::Active { since } => {
                let hold_end = since + p.t_ffr_hold;
                let next = if t < hold_end {
                    hold_end
                } else {
                    p.ffr_end(since)
                };
                next.min(t1)
            }
            Ffr::Spent { ended } => (ended + p.t_ffr_rearm).min(t1),
        }
    }
}

/// The controls over a communication step, inputs on their ramps from `t0`.
struct Ode<'a> {
    p: &'a Params,
    u0: Inputs,
    rate: Inputs,
    t0: f64,
    boost: Boost,
    ffr: Ffr,
    /// The mode over the piece, [`Params::signals_in`].
    pump: bool,
}

impl OdeSystem for Ode<'_> {
    fn dim(&self) -> usize {
        NX
    }
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        let u = self.u0.along(&self.rate, t - self.t0);
        let s = self.p.signals_in(
            self.pump,
            &u,
            &[x[F_M], x[P_G]],
            self.boost.cap(self.p, t),
            self.ffr.share(self.p, t),
        );
        dxdt[F_M] = s.df_m;
        dxdt[P_G] = s.dP_g;
    }
    fn accept(&mut self, _step: &dyn DenseOutput) -> Flow {
        Flow::Continue
    }
}

/// Advances `x`, `boost` and `ffr` from `t0` (inputs `u0` there, changing at
/// `rate`) to `t1` with Dormand-Prince 5(4) at relative and absolute
/// tolerance `tol`, split at the boost's and the FFR's transitions and at the
/// mode's change so that they are exact whatever the communication steps; the clamps are kinks that
/// the step-size control resolves. `h_next` carries the step proposal from one
/// call to the next.
#[allow(clippy::too_many_arguments)] // one integration, its data named
pub fn advance(
    p: &Params,
    u0: Inputs,
    rate: Inputs,
    t0: f64,
    t1: f64,
    x: &mut [f64; NX],
    boost: &mut Boost,
    ffr: &mut Ffr,
    tol: f64,
    h_next: &mut f64,
) -> Result<(), String> {
    let mut t = t0;
    loop {
        let u = u0.along(&rate, t - t0);
        boost.settle(p, &u, t);
        ffr.settle(p, &u, t);
        if t >= t1 {
            return Ok(());
        }
        let te = boost
            .next_event(p, &u0, &rate, t0, t, t1)
            .min(ffr.next_event(p, &u0, &rate, t0, t, t1))
            .min(p.mode_change(&u0, &rate, t0, t, t1));
        let mut ode = Ode {
            p,
            u0,
            rate,
            t0,
            boost: *boost,
            ffr: *ffr,
            pump: u.pumping(),
        };
        integrate(&mut ode, t, te, x, tol, h_next)?;
        boost.anchor(p, te);
        t = te;
    }
}

/// One piece of [`advance`] without transitions, from `ta` to `tb`.
fn integrate(
    ode: &mut Ode,
    ta: f64,
    tb: f64,
    x: &mut [f64; NX],
    tol: f64,
    h_next: &mut f64,
) -> Result<(), String> {
    // The filter sets the time scale: a step of T_f/2 never misses it.
    let mut solver = Dopri5::new(NX, tol, tol, 0.5 * ode.p.T_f.min(ode.p.T_p));
    solver.set_h_next(*h_next);
    let outcome = solver.advance(ode, ta, x, tb);
    *h_next = solver.h_next();
    match outcome {
        Outcome::Reached => Ok(()),
        Outcome::Stopped { t } | Outcome::Failed { t } => {
            Err(format!("the converter's integration failed at t = {t}"))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn defaults() -> Params {
        Params {
            K_f: 20.0,
            dz: 0.0,
            H_v: 0.0,
            T_f: 0.02,
            T_p: 0.1,
            P_min: 0.0,
            P_max: 1.1,
            omega_guard: 0.9,
            omega_trip: 0.8,
            P_rate: 1.0,
            t_boost: 10.0,
            P_rate_back: 0.2,
            P_ffr: 0.0,
            f_ffr: 0.994,
            t_ffr_hold: 5.0,
            ffr_ramp: 0.2,
            t_ffr_rearm: 900.0,
            pump_margin: 0.0,
        }
    }

    /// At nominal frequency and speed, the bound and the floor unconnected.
    fn at(p_ref: f64) -> Inputs {
        Inputs {
            f_grid: 1.0,
            P_ref: p_ref,
            omega: 1.0,
            P_avail: 1e3,
            P_turbine: 0.0,
            P_pump_min: 0.0,
            P_pump_max: 1e3,
        }
    }

    /// At speed `omega`, the turbine giving `p_turbine`.
    fn turning(omega: f64, p_turbine: f64) -> Inputs {
        Inputs {
            omega,
            P_turbine: p_turbine,
            ..at(0.9)
        }
    }

    /// A converter run in communication steps of 20 ms.
    struct Run {
        p: Params,
        x: [f64; NX],
        boost: Boost,
        ffr: Ffr,
        t: f64,
        h: f64,
    }

    impl Run {
        fn new(p: Params, u: &Inputs) -> Run {
            let (x, boost, ffr) = p.equilibrium(u, 0.0);
            Run {
                p,
                x,
                boost,
                ffr,
                t: 0.0,
                h: 0.0,
            }
        }

        /// Until `t_end`, inputs `u` now and moving at `rate`.
        fn to(&mut self, t_end: f64, u: Inputs, rate: Inputs) {
            let t_u = self.t;
            while self.t < t_end - 1e-9 {
                let (t0, t1) = (self.t, self.t + 0.02);
                let u0 = u.along(&rate, t0 - t_u);
                advance(
                    &self.p,
                    u0,
                    rate,
                    t0,
                    t1,
                    &mut self.x,
                    &mut self.boost,
                    &mut self.ffr,
                    1e-10,
                    &mut self.h,
                )
                .unwrap();
                self.t = t1;
            }
        }

        fn held(&mut self, t_end: f64, u: Inputs) {
            self.to(t_end, u, Inputs::default());
        }

        fn signals(&self, u: &Inputs) -> Signals {
            self.p.signals(
                u,
                &self.x,
                self.boost.cap(&self.p, self.t),
                self.ffr.share(&self.p, self.t),
            )
        }
    }

    /// Pumping at `p_ref` < 0 in the zone [0.69, 1.31] of VSHP's defaults at
    /// h_0 = 1; the speed low, the turbine's power and capability as VSHP
    /// gives them in pump mode, a generating floor that would bind: none of
    /// them may act.
    fn pumping(p_ref: f64) -> Inputs {
        Inputs {
            omega: 0.5,
            P_avail: 0.0,
            P_turbine: -0.9,
            P_pump_min: 0.69,
            P_pump_max: 1.31,
            ..at(p_ref)
        }
    }

    /// Steady P_g = clamp(P_ref + K_f*(1 - f), -min(P_max, P_pump_max),
    /// -P_pump_min), worked out by hand: a frequency drop lowers the absorbed
    /// power, a rise raises it; each limit binds; the rating wins over the
    /// zone's floor.
    #[test]
    fn pump_mode_droop_settles_within_the_pumps_zone() {
        let p = Params {
            P_min: 0.3,
            ..defaults()
        };
        for (f, p_max, pump_max, steady) in [
            (0.995, 1.1, 1.31, -0.8),  // -0.9 + 20*0.005
            (1.004, 1.1, 1.31, -0.98), // -0.9 - 20*0.004
            (0.98, 1.1, 1.31, -0.69),  // -0.5: at -P_pump_min
            (1.02, 1.1, 1.31, -1.1),   // -1.3: at the rating
            (1.02, 1.1, 1.0, -1.0),    // at -P_pump_max
            (0.98, 0.6, 1.31, -0.6),   // rating 0.6 below the zone's 0.69
        ] {
            let p = Params { P_max: p_max, ..p };
            let calm = Inputs {
                P_pump_max: pump_max,
                ..pumping(-0.9)
            };
            let mut r = Run::new(p, &calm);
            assert_eq!(r.x[P_G], (-0.9f64).max(-p_max.min(pump_max)));
            let u = Inputs { f_grid: f, ..calm };
            r.held(5.0, u);
            assert!(
                (r.x[P_G] - steady).abs() < 1e-9,
                "{f} {p_max} {pump_max}: {}",
                r.x[P_G]
            );
            let s = r.signals(&u);
            assert_eq!((s.P_lim, r.boost), (-0.69, Boost::Armed));
            assert!(
                (s.P_sust - (-0.9 + 20.0 * (1.0 - f))).abs() < 1e-14,
                "{s:?}"
            );
        }
    }

    /// With a margin m the zone's limits move inwards by the fraction m: the
    /// steady P_g at a large drop is -P_pump_min*(1 + m), at a large rise
    /// -P_pump_max*(1 - m) (the rating above it), and inside the zone the
    /// margin changes nothing.
    #[test]
    fn pump_margin_keeps_the_power_inside_the_zone() {
        let m = 0.02;
        let p = Params {
            pump_margin: m,
            P_max: 2.0,
            ..defaults()
        };
        for (f, steady) in [(0.98, -0.69 * 1.02), (1.03, -1.31 * 0.98), (0.995, -0.8)] {
            let calm = pumping(-0.9);
            let mut r = Run::new(p, &calm);
            let u = Inputs { f_grid: f, ..calm };
            r.held(5.0, u);
            assert!((r.x[P_G] - steady).abs() < 1e-9, "{f}: {}", r.x[P_G]);
            assert_eq!(r.signals(&u).P_lim, -(0.69 * (1.0 + m)));
        }
    }

    /// Unconnected (P_pump_min 0, P_pump_max 1e3) the zone binds nothing but
    /// the direction: a droop larger than the set-point stops the pump at 0,
    /// it never turns it into generation; P_avail 0 bounds nothing.
    #[test]
    fn pump_mode_unconnected_stops_at_zero_absorbed_power() {
        let u = Inputs {
            f_grid: 0.98,
            ..at(-0.2)
        };
        let u = Inputs { P_avail: 0.0, ..u };
        let mut r = Run::new(defaults(), &Inputs { f_grid: 1.0, ..u });
        assert_eq!(r.x[P_G], -0.2);
        r.held(20.0, u);
        let s = r.signals(&u);
        assert!((s.P_sust - 0.2).abs() < 1e-14, "{s:?}");
        assert!(r.x[P_G].abs() < 1e-9, "{}", r.x[P_G]);
        assert_eq!(r.boost, Boost::Armed);
    }

    /// A frequency ramp of -0.005 pu/s in pump mode with H_v = 4: the
    /// inertia share -2*4*(-0.005) = +0.04 lowers the absorbed power from
    /// 0.9 to 0.86, as it raises the generated power in generating mode.
    #[test]
    fn pump_mode_virtual_inertia_lowers_the_absorbed_power_on_a_frequency_drop() {
        let p = Params {
            K_f: 0.0,
            H_v: 4.0,
            ..defaults()
        };
        let u = pumping(-0.9);
        let mut r = Run::new(p, &u);
        let rate = Inputs {
            f_grid: -0.005,
            ..Inputs::default()
        };
        r.to(2.0, u, rate);
        let s = r.signals(&u.along(&rate, 2.0));
        assert!((s.P_inertia - 0.04).abs() < 1e-9, "{s:?}");
        assert!((r.x[P_G] + 0.86).abs() < 1e-8, "{}", r.x[P_G]);
    }

    /// A set-point step from -0.7 to -1.0: the lag's initial slope -3 pu/s
    /// is cut to -1 pu/s down to -0.9 at 0.2 s, then the lag's exponential.
    #[test]
    fn pump_mode_ramp_limit_bounds_the_slope() {
        let mut r = Run::new(defaults(), &pumping(-0.7));
        r.held(0.1, pumping(-1.0));
        assert!((r.x[P_G] + 0.8).abs() < 1e-9, "{}", r.x[P_G]);
        r.held(0.2, pumping(-1.0));
        assert!((r.x[P_G] + 0.9).abs() < 1e-9, "{}", r.x[P_G]);
        r.held(0.5, pumping(-1.0));
        let closed = -1.0 + 0.1 * (-3.0f64).exp();
        assert!((r.x[P_G] - closed).abs() < 1e-9, "{}", r.x[P_G]);
    }

    /// P_ref ramped at -0.21 pu/s from 0.3 crosses zero at 10/7 s, inside a
    /// 20 ms step: until then P_g lags the ramp by 0.21*T_p, from then on the
    /// target is -P_pump_min = -0.69 and P_g falls at P_rate to -0.59, then
    /// follows the lag. The closed form holds on either side of the switch.
    #[test]
    fn the_mode_changes_where_p_ref_crosses_zero_inside_a_step() {
        let p = defaults();
        let u = Inputs {
            P_pump_min: 0.69,
            ..at(0.3)
        };
        let rate = Inputs {
            P_ref: -0.21,
            ..Inputs::default()
        };
        let mut r = Run::new(p, &u);
        let tc = 0.3 / 0.21;
        let lag = 0.21 * p.T_p;
        let at_tc = lag * (1.0 - (-tc / p.T_p).exp());
        let t_rate_end = tc + (at_tc + 0.59);
        let closed = |t: f64| {
            if t <= tc {
                0.3 - 0.21 * t + lag * (1.0 - (-t / p.T_p).exp())
            } else if t <= t_rate_end {
                at_tc - (t - tc)
            } else {
                -0.69 + 0.1 * (-(t - t_rate_end) / p.T_p).exp()
            }
        };
        for t in [1.0, 1.42, 1.44, 1.6, 1.84, 1.9, 2.3, 3.0] {
            r.to(t, u.along(&rate, r.t), rate);
            assert_eq!(
                r.signals(&u.along(&rate, r.t)).P_lim < 0.0,
                r.t > tc,
                "{}",
                r.t
            );
            assert!(
                (r.x[P_G] - closed(r.t)).abs() < 1e-9,
                "t {}: {} against {}",
                r.t,
                r.x[P_G],
                closed(r.t)
            );
        }
    }

    #[test]
    fn droop_settles_at_k_f_times_the_deviation_beyond_the_band() {
        let p = Params {
            dz: 0.001,
            ..defaults()
        };
        let mut r = Run::new(p, &at(0.5));
        assert_eq!(r.x[P_G], 0.5);
        r.held(
            5.0,
            Inputs {
                f_grid: 0.996,
                ..at(0.5)
            },
        );
        // 20 * (0.004 - 0.001) = 0.06
        assert!((r.x[P_G] - 0.56).abs() < 1e-9, "{}", r.x[P_G]);
    }

    #[test]
    fn ramp_limit_bounds_the_slope_and_the_lag_ends_on_target() {
        let mut r = Run::new(defaults(), &at(0.2));
        // The lag's initial slope (0.9 - 0.2)/0.1 = 7 pu/s is cut to 1 pu/s.
        r.held(0.2, at(0.9));
        assert!((r.x[P_G] - 0.4).abs() < 1e-9, "{}", r.x[P_G]);
        r.held(3.0, at(0.9));
        assert!((r.x[P_G] - 0.9).abs() < 1e-9);
    }

    #[test]
    fn guard_follows_its_formula_and_wins_over_p_min() {
        let p = Params {
            P_min: 0.1,
            ..defaults()
        };
        assert_eq!(p.p_guard(&turning(0.95, 0.0)), 1.1);
        assert!((p.p_guard(&turning(0.85, 0.0)) - 0.55).abs() < 1e-15);
        assert_eq!(p.p_guard(&turning(0.7, 0.0)), 0.0);
        assert_eq!(p.equilibrium(&turning(0.7, 0.0), 0.0).0[P_G], 0.0);
        let off = Params {
            omega_trip: 0.0,
            ..p
        };
        assert_eq!(off.p_guard(&turning(0.3, 0.6)), 1.1);
    }

    /// The floor: P_max at omega_guard, the line from P_max to P_turbine in
    /// between, P_turbine at and below omega_trip, where it wins over a
    /// higher P_min (the guard is the protection).
    #[test]
    fn guard_falls_to_the_turbine_power_and_wins_over_p_min() {
        let p = Params {
            P_min: 0.8,
            ..defaults()
        };
        assert_eq!(p.p_guard(&turning(0.9, 0.7)), 1.1);
        // 0.7 + (1.1 - 0.7) * 0.25 = 0.8
        assert!((p.p_guard(&turning(0.825, 0.7)) - 0.8).abs() < 1e-15);
        assert!((p.p_guard(&turning(0.85, 0.7)) - 0.9).abs() < 1e-15);
        for omega in [0.8, 0.75, 0.3] {
            assert_eq!(p.p_guard(&turning(omega, 0.7)), 0.7, "{omega}");
            // P_ref 0.5 is raised to P_min 0.8, then the guard takes it to 0.7.
            let u = Inputs {
                P_ref: 0.5,
                ..turning(omega, 0.7)
            };
            let (x, ..) = p.equilibrium(&u, 0.0);
            assert_eq!(x[P_G], 0.7, "{omega}");
        }
    }

    /// A floor outside [0, P_max] is clamped into it: the guard never asks
    /// for more than the rating, nor for a negative power.
    #[test]
    fn the_floor_is_clamped_to_zero_and_p_max() {
        let p = defaults();
        assert_eq!(p.p_guard(&turning(0.8, 1.5)), 1.1);
        assert_eq!(p.p_guard(&turning(0.85, 1.5)), 1.1);
        assert_eq!(p.p_guard(&turning(0.8, -0.3)), 0.0);
        assert_eq!(
            p.p_guard(&turning(0.85, -0.3)),
            p.p_guard(&turning(0.85, 0.0))
        );
    }

    /// Unconnected (P_turbine = 0), the guard is P_max*s bit for bit, s on
    /// a fine grid of speeds through the whole guard band and beyond.
    #[test]
    fn an_unconnected_floor_is_the_old_guard_bit_for_bit() {
        for p_max in [1.1, 0.37, 3.0, 0.0] {
            let p = Params {
                P_max: p_max,
                ..defaults()
            };
            for k in 0..=4000 {
                let omega = 0.75 + 2e-5 * k as f64 + 1e-9 * (k % 7) as f64;
                let s = (omega - p.omega_trip) / (p.omega_guard - p.omega_trip);
                let old = p.P_max * s.clamp(0.0, 1.0);
                let new = p.p_guard(&turning(omega, 0.0));
                assert_eq!(new.to_bits(), old.to_bits(), "{p_max} {omega}");
            }
        }
    }

    #[test]
    fn combinations_are_refused() {
        assert!(defaults().check().is_ok());
        let bad = Params {
            omega_trip: 0.9,
            ..defaults()
        };
        assert!(bad.check().unwrap_err().contains("omega_trip = 0.9"));
        let bad = Params {
            P_min: 1.2,
            ..defaults()
        };
        assert!(bad.check().unwrap_err().contains("P_min = 1.2"));
    }

    /// A frequency dip at 0.5 %/s to 0.97 with droop, inertia and the speed
    /// falling into the guard: the set-point is P_ref + droop + inertia as
    /// without the bound, bit for bit, whatever large P_avail stands for
    /// "unconnected".
    #[test]
    fn a_large_p_avail_changes_nothing() {
        let p = Params {
            H_v: 4.0,
            ..defaults()
        };
        let trace = |p_avail: f64| {
            let u = Inputs {
                P_avail: p_avail,
                ..at(0.7)
            };
            let mut r = Run::new(p, &u);
            let rate = Inputs {
                f_grid: -0.005,
                omega: -0.02,
                ..Inputs::default()
            };
            let mut out = Vec::new();
            for k in 1..=400 {
                let u_k = u.along(&rate, r.t);
                r.to(0.02 * k as f64, u_k, rate);
                let u_k = u.along(&rate, r.t);
                let s = r.signals(&u_k);
                assert_eq!(r.boost, Boost::Armed);
                assert_eq!(s.P_sust, u_k.P_ref + s.P_droop);
                assert_eq!(s.P_star, u_k.P_ref + s.P_droop + s.P_inertia);
                out.push((r.x, s));
            }
            out
        };
        let a = trace(1e3);
        // Droop, inertia and guard all acted (the speed ends at 0.84).
        let (x, s) = a[a.len() - 1];
        assert!(
            s.P_droop > 0.39 && s.P_inertia > 0.039 && s.P_lim < 0.45,
            "{s:?}"
        );
        assert!(x[P_G] < s.P_lim + 0.03, "{x:?}");
        assert_eq!(a, trace(1e9));
        assert_eq!(a, trace(f64::MAX));
    }

    /// Sustained part at the bound from the start (the boost is for events,
    /// not dispatch); a frequency ramp's inertia share still passes above it.
    #[test]
    fn sustained_part_is_clamped_at_p_avail_and_inertia_passes_above() {
        let p = Params {
            H_v: 4.0,
            ..defaults()
        };
        let u = Inputs {
            f_grid: 0.99,
            P_avail: 0.75,
            ..at(0.7)
        };
        let mut r = Run::new(p, &u);
        assert_eq!(r.x[P_G], 0.75);
        assert_eq!(r.boost.remaining(&p, 0.0), 0.0);
        let rate = Inputs {
            f_grid: -0.005,
            ..Inputs::default()
        };
        r.to(2.0, u, rate);
        let s = r.signals(&u.along(&rate, 2.0));
        assert_eq!(s.P_sust, 0.75);
        // -2 * 4 * (-0.005) = 0.04 above the bound.
        assert!((s.P_inertia - 0.04).abs() < 1e-9, "{s:?}");
        assert!((r.x[P_G] - 0.79).abs() < 1e-8, "{}", r.x[P_G]);
    }

    /// The dip reaches P_ref + droop = 0.8 = P_avail at t = 1.25 s, inside
    /// a step; the droop above it is held until 11.25 s (also inside a step),
    /// then taken back from 0.1 at 0.2 pu/s, to the bound at 11.75 s.
    #[test]
    fn droop_above_the_bound_is_held_for_t_boost_then_ramped_back() {
        let p = defaults();
        let u = Inputs {
            P_avail: 0.8,
            ..at(0.7)
        };
        let mut r = Run::new(p, &u);
        let rate = Inputs {
            f_grid: -0.004,
            ..Inputs::default()
        };
        r.to(1.24, u, rate);
        assert_eq!((r.boost, r.boost.remaining(&p, r.t)), (Boost::Armed, 10.0));
        r.to(2.5, u.along(&rate, r.t), rate);
        let u = Inputs { f_grid: 0.99, ..u };
        let since = match r.boost {
            Boost::Hold { since } => since,
            b => panic!("{b:?}"),
        };
        assert!((since - 1.25).abs() < 1e-12, "{since}");
        r.held(11.24, u);
        assert!((r.boost.remaining(&p, r.t) - 0.01).abs() < 1e-9);
        assert!((r.x[P_G] - 0.9).abs() < 1e-9, "{}", r.x[P_G]);
        // Lag behind a ramp of slope -r from 0.9 at tau = 0, then behind 0.8.
        let (rb, tp) = (p.P_rate_back, p.T_p);
        let ramp = |tau: f64| 0.9 - rb * tau + rb * tp * (1.0 - (-tau / tp).exp());
        let closed = |tau: f64| {
            if tau <= 0.5 {
                ramp(tau)
            } else {
                0.8 + (ramp(0.5) - 0.8) * (-(tau - 0.5) / tp).exp()
            }
        };
        for t in [11.3, 11.5, 11.74, 11.76, 12.0, 12.5] {
            r.held(t, u);
            let tau = r.t - 11.25;
            let s = r.signals(&u);
            let sust = 0.8 + (0.1 - rb * tau).max(0.0);
            assert!((s.P_sust - sust).abs() < 1e-12, "t {} {s:?}", r.t);
            assert!(
                (r.x[P_G] - closed(tau)).abs() < 1e-9,
                "t {}: {} against {}",
                r.t,
                r.x[P_G],
                closed(tau)
            );
            assert_eq!(r.boost.remaining(&p, r.t), 0.0);
        }
    }

    /// A sustained part that pokes above the bound for 10 ms inside one
    /// step (P_ref rising, f_grid rising out of the dead band at 0.99 s)
    /// still starts a boost, at the crossing; so does P_avail falling
    /// through the sustained part inside a step.
    #[test]
    fn crossings_inside_a_step_start_the_boost_there() {
        let p = Params {
            dz: 0.01,
            ..defaults()
        };
        let u = Inputs {
            f_grid: 1.0001,
            P_avail: 0.5985,
            ..at(0.5)
        };
        let rate = Inputs {
            f_grid: 0.01,
            P_ref: 0.1,
            ..Inputs::default()
        };
        let mut r = Run::new(p, &u);
        r.to(0.98, u, rate);
        assert_eq!(r.boost, Boost::Armed);
        r.to(1.0, u.along(&rate, r.t), rate);
        assert!(p.excess(&u.along(&rate, 1.0)) < 0.0);
        match r.boost {
            Boost::Hold { since } => assert!((since - 0.985).abs() < 1e-12, "{since}"),
            b => panic!("{b:?}"),
        }
        let u = Inputs {
            P_avail: 0.6,
            ..at(0.5)
        };
        let rate = Inputs {
            P_avail: -0.07,
            ..Inputs::default()
        };
        let mut r = Run::new(p, &u);
        r.to(2.0, u, rate);
        match r.boost {
            Boost::Hold { since } => assert!((since - 0.1 / 0.07).abs() < 1e-12, "{since}"),
            b => panic!("{b:?}"),
        }
    }

    /// A negative P_avail bounds at P_min, not below.
    #[test]
    fn the_bound_is_never_below_p_min() {
        let p = Params {
            P_min: 0.1,
            ..defaults()
        };
        let u = Inputs {
            P_avail: -0.2,
            ..at(0.3)
        };
        let r = Run::new(p, &u);
        assert_eq!((r.signals(&u).P_sust, r.x[P_G]), (0.1, 0.1));
    }

    /// P_rate_back changed during the ramp back acts from the change on,
    /// without a jump of the sustained part.
    #[test]
    fn a_new_p_rate_back_takes_the_rest_of_the_ramp_from_where_it_is() {
        let dip = Inputs {
            f_grid: 0.99,
            P_avail: 0.8,
            ..at(0.7)
        };
        let p = Params {
            t_boost: 1.0,
            ..defaults()
        };
        let mut r = Run::new(p, &Inputs { f_grid: 1.0, ..dip });
        r.held(1.3, dip);
        // The hold ended at 1 s: the cap fell from 0.1 at 0.2 pu/s for 0.3 s.
        assert!((r.signals(&dip).P_sust - 0.84).abs() < 1e-12);
        r.p.P_rate_back = 0.05;
        assert!((r.signals(&dip).P_sust - 0.84).abs() < 1e-12);
        r.held(1.7, dip);
        assert!((r.signals(&dip).P_sust - 0.82).abs() < 1e-12);
        r.held(2.5, dip);
        assert!((r.signals(&dip).P_sust - 0.8).abs() < 1e-12);
    }

    /// After the hold, a new boost needs t_boost at or below the bound
    /// without interruption: a dip 7 s after the recovery gets none.
    #[test]
    fn a_new_boost_waits_for_t_boost_at_or_below_the_bound() {
        let p = defaults();
        let calm = Inputs {
            P_avail: 0.8,
            ..at(0.7)
        };
        let dip = Inputs {
            f_grid: 0.99,
            ..calm
        };
        let mut r = Run::new(p, &calm);
        r.held(1.0, calm);
        r.held(13.0, dip);
        assert!(matches!(r.boost, Boost::Back { .. }));
        r.held(20.0, calm);
        assert_eq!(r.boost.remaining(&p, r.t), 0.0);
        r.held(22.0, dip);
        assert_eq!(r.signals(&dip).P_sust, 0.8);
        assert!((r.x[P_G] - 0.8).abs() < 1e-9);
        r.held(31.9, calm);
        assert_eq!(r.boost.remaining(&p, r.t), 0.0);
        r.held(32.1, calm);
        assert_eq!(r.boost, Boost::Armed);
        r.held(35.0, dip);
        assert!((r.x[P_G] - 0.9).abs() < 1e-9);
        assert!((r.boost.remaining(&p, r.t) - 7.1).abs() < 1e-9);
    }

    /// FFR of 0.2 with the droop off, held 4.99 s (so that the hold's and the
    /// ramp's ends fall inside steps when the trigger is on the grid), armed
    /// again 20 s after the ramp back.
    fn ffr() -> Params {
        Params {
            K_f: 0.0,
            P_ffr: 0.2,
            t_ffr_hold: 4.99,
            t_ffr_rearm: 20.0,
            ..defaults()
        }
    }

    /// Frequency falling at 0.7 %/s from 1.0 at 1 s: the trigger at
    /// 1 + 0.006/0.007 s, inside a step; the hold ends 4.99 s later, the ramp
    /// back 5 s after that, the re-arming 20 s later, all inside steps.
    #[test]
    fn ffr_triggers_at_the_crossing_is_held_and_ramped_back_exactly() {
        let p = ffr();
        let u = at(0.5);
        let mut r = Run::new(p, &u);
        r.held(1.0, u);
        let rate = Inputs {
            f_grid: -0.007,
            ..Inputs::default()
        };
        r.to(1.84, u, rate);
        assert_eq!(r.ffr, Ffr::Armed);
        r.to(1.88, u.along(&rate, r.t - 1.0), rate);
        let since = match r.ffr {
            Ffr::Active { since } => since,
            f => panic!("{f:?}"),
        };
        assert!((since - (1.0 + 0.006 / 0.007)).abs() < 1e-12, "{since}");
        let low = u.along(&rate, 0.88);
        let hold_end = since + 4.99;
        for t in [2.0, 6.82, 6.86, 9.0, 11.82] {
            r.held(t, low);
            let s = r.signals(&low);
            let closed = 0.2 * (1.0 - 0.2 * (r.t - hold_end)).min(1.0);
            assert!((s.P_ffr - closed).abs() < 1e-15, "t {} {s:?}", r.t);
            assert_eq!(s.P_star, 0.5 + s.P_ffr);
        }
        r.held(11.86, low);
        let ended = hold_end + 5.0;
        assert_eq!(r.ffr, Ffr::Spent { ended });
        assert_eq!(r.signals(&low).P_ffr, 0.0);
        // Still below the level when armed again, 20 s later: triggered again.
        r.held(ended + 19.99, low);
        assert_eq!(r.ffr, Ffr::Spent { ended });
        r.held(ended + 20.02, low);
        assert_eq!(
            r.ffr,
            Ffr::Active {
                since: ended + 20.0
            }
        );
    }

    /// A start at or below the level is dispatch: no share, spent, armed
    /// t_ffr_rearm later; a frequency that stays above the level triggers nothing.
    #[test]
    fn ffr_starts_spent_below_the_level_and_never_triggers_above_it() {
        let p = ffr();
        let low = Inputs {
            f_grid: 0.994,
            ..at(0.5)
        };
        let mut r = Run::new(p, &low);
        assert_eq!((r.ffr, r.x[P_G]), (Ffr::Spent { ended: 0.0 }, 0.5));
        let high = Inputs {
            f_grid: 0.99401,
            ..low
        };
        r.held(30.0, high);
        assert_eq!(r.ffr, Ffr::Armed);
        assert!((r.x[P_G] - 0.5).abs() < 1e-12, "{}", r.x[P_G]);
        let t = r.t;
        r.held(t + 0.02, low);
        assert_eq!(r.ffr, Ffr::Active { since: t });
    }

    /// P_ffr = 0 is off: armed through a deep dip, no share, no events; a
    /// set-point of -0.0 stays -0.0 (adding the idle share would make it +0.0).
    #[test]
    fn ffr_off_adds_nothing_not_even_the_sign_of_zero() {
        let p = Params {
            H_v: 4.0,
            ..defaults()
        };
        let mut r = Run::new(p, &at(0.7));
        r.held(
            2.0,
            Inputs {
                f_grid: 0.97,
                ..at(0.7)
            },
        );
        assert_eq!(r.ffr, Ffr::Armed);
        let u = Inputs {
            f_grid: 1.01,
            ..at(-0.0)
        };
        let s = Params { K_f: 0.0, ..p }.signals(&u, &[1.01, 0.0], f64::INFINITY, 0.0);
        assert_eq!((s.P_ffr, s.P_star.to_bits()), (0.0, (-0.0f64).to_bits()));
    }
}
