//! The plant as one ODE system: state layout, algebraic loops, right-hand
//! side and the wave history it records after every accepted step.
#![allow(non_snake_case)]

use super::governor::{self, derivative_filter, governor, Windup, GUARDS};
use super::penstock::{wave_lower_end, LumpedTanh, PD_STATES_MAX};
use super::turbine::{euler::Euler, hygov, ieee, ieee_power, linearised, orifice_flow_rate};
use super::waterway::{dq_hr_dt, dx_st_dt, inflow_from_wave, junction_head};
use super::{
    shaft, Inputs, Parameters, PenstockModel, ShaftModel, SolverChoice, Structure, TurbineModel,
};
use crate::numerics::delay::{self, DelayLine};
use crate::numerics::dual::Real;
use crate::numerics::roots::boundary;
use crate::numerics::{DenseOutput, Flow, OdeSystem};
use std::cell::Cell;
use std::collections::VecDeque;

/// State layout. Every configuration has the same first `CORE` states (those
/// a model does not use are held constant); the lumped tanh states follow.
/// The order is that of the states' value references in the FMU (outputs
/// omega, x_st, q_hr, g, then the locals), which some hosts assume.
pub const OMEGA: usize = 0;
pub const X_ST: usize = 1;
pub const Q_HR: usize = 2;
pub const G: usize = 3;
pub const X_I: usize = 4;
pub const X_D: usize = 5;
/// q_t (Euler), q (IEEE with rigid penstock, Hygov) or x (Linearised).
pub const FLOW: usize = 6;
pub const PD: usize = 7;
pub const CORE: usize = PD;
pub const NX_MAX: usize = CORE + PD_STATES_MAX;

/// Flow through the Euler turbine below which the runner would pump
/// (not modelled): the step is ended (docs/model.md §8).
pub const Q_T_REVERSE: f64 = -0.01;

/// Wave history samples recorded per accepted step (at quarter steps, from
/// the integrator's dense output), so that the interpolation of the delayed
/// waves is much finer than the step (`recorded_error` checks that it is).
const WAVE_SAMPLES_PER_STEP: usize = 4;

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

/// How much shorter than the planned step (see `PlantOde::new`) the internal
/// steps may be, on average over the history's span, before the
/// preallocated history would have to grow.
const HISTORY_STEP_MARGIN: f64 = 8.0;

/// Closest spacing of two history samples, per wave travel time; kinks
/// closer than that count as one.
const MIN_SPACING_PER_T_E: f64 = 1e-4;

/// Every algebraic quantity at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Algebraics<R = f64> {
    pub omega: R,
    pub domega_dt: R,
    pub g: R,
    pub kappa: R,
    pub q: R,
    pub q_in: R,
    pub q_hr: R,
    pub x_st: R,
    pub h: R,
    pub h_j: R,
    /// Turbine flow and head in turbine base.
    pub q_t: R,
    pub h_t: R,
    pub P_m: R,
    pub eta_h: R,
    /// The governor's speed error (droop included) and output.
    pub e: R,
    pub u: R,
    pub g_ref: R,
    /// Waves leaving the ends (travelling wave only).
    pub W_plus: R,
    pub W_minus: R,
    /// Reservoir head the efficiency is counted from (Parameters::gross_head).
    pub h_0: R,
}

/// Why a step was ended early.
#[derive(Clone, Debug, PartialEq)]
pub enum StopReason {
    Stall {
        omega: f64,
    },
    Runaway {
        omega: f64,
    },
    ReverseFlow {
        q_t: f64,
    },
    NotFinite,
    /// The communication step's budget of internal steps is spent.
    /// `bound`: the step bound that planned the budget, and its value.
    TooMuchWork {
        steps: u64,
        bound: (&'static str, f64),
    },
}

/// The plant ODE. Over each communication step the inputs are
/// `inputs + input_rates*(t - input_time)`: held when the rates are zero (the
/// default), ramps when a coupling master gives their time derivatives.
#[derive(Clone, Debug)]
pub struct PlantOde {
    pub p: Parameters,
    pub s: Structure,
    pub inputs: Inputs,
    /// Time derivatives of the inputs (zero: held).
    pub input_rates: Inputs,
    /// The time at which `inputs` hold exactly.
    pub input_time: f64,
    euler: Euler,
    tanh: Option<LumpedTanh>,
    Z_0: f64,
    r: f64,
    m: f64,
    /// P_R and P_hyd_base for eta_h of IEEE, Hygov and Linearised
    /// (precomputed: P_R() takes a cosine).
    P_R: f64,
    P_hyd_base: f64,
    /// Opening below which the flow's time constant is bounded (§4.5, D9).
    a_qs: f64,
    /// [W+, W-] of the travelling wave.
    pub(crate) waves: DelayLine<2>,
    /// Smallest time between two history samples.
    wave_spacing: f64,
    /// Coming times at which the delayed waves have a kink (an input or
    /// setting changed one or more wave travel times earlier): internal steps
    /// land on them and the history is not interpolated across them.
    pub(crate) pending: VecDeque<f64>,
    pub(crate) stop: Option<StopReason>,
    /// The anti-windup rule's discrete state (located switches).
    pub windup: Windup,
    /// The opening of the initial equilibrium: the droop's load reference.
    pub g_0: f64,
    /// (time, count) of the switches located at one instant, so that a
    /// chattering classification cannot stall the integrator.
    pub(crate) switches_at: (f64, u32),
    /// Internal steps the current communication step may still take, and
    /// how many it was given (`Simulator` sets both).
    pub(crate) steps_left: u64,
    pub(crate) steps_budget: u64,
    /// The samples `recorded_error` computed for the step it was given, so
    /// that `accept` of that same step need not compute them again.
    samples: Cell<StepSamples>,
}

/// The waves leaving at the sample points of one step, with the step
/// (start, length, end state) they belong to.
#[derive(Clone, Copy, Debug)]
struct StepSamples {
    t0: f64,
    h: f64,
    x1: [f64; NX_MAX],
    waves: [[f64; 2]; WAVE_SAMPLES_PER_STEP + 1],
}

impl StepSamples {
    const NONE: StepSamples = StepSamples {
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

/// Step of the central difference for dv/dt along the solution (s); its
/// error (dt^2/6)*v''' stays far below the switching decisions it serves.
const V_DOT_STEP: f64 = 1e-6;

/// Switches located at one instant before the rest of the step is taken
/// without locating (a safeguard against a mode that flips at once).
const MAX_SWITCHES_AT_ONCE: u32 = 8;

impl PlantOde {
    pub fn new(p: Parameters, s: Structure, inputs: Inputs) -> PlantOde {
        let tanh = match s.penstock {
            PenstockModel::LumpedTanh(n) if uses_waterway(s.turbine) => {
                Some(LumpedTanh::new(n, p.T_e))
            }
            _ => None,
        };
        // The history spans 2*T_e (the delay line's horizon below). The
        // adaptive steps follow the tolerance, far below max_step in
        // transients, so room is made for steps down to
        // min(step bound, T_e/16)/HISTORY_STEP_MARGIN on average: the
        // history then does not grow, and fmi2DoStep does not allocate
        // (tests/alloc_free.rs). Samples closer than MIN_SPACING_PER_T_E*T_e
        // are skipped, so that steps shortened far below any the tolerance
        // asks for (e.g. at a located switch) cannot make it grow without
        // bound; the history is exact to far below any tolerance at that
        // spacing.
        let finest = s.step_bound().min(p.T_e / 16.0) / HISTORY_STEP_MARGIN;
        let capacity = WAVE_SAMPLES_PER_STEP * ((2.0 * p.T_e / finest).ceil() as usize + 8);
        let a_qs = quasi_static_opening(&p, s);
        PlantOde {
            euler: Euler::new(p.psi, p.xi, p.alpha_1R, p.sigma),
            a_qs,
            tanh,
            Z_0: p.Z_0(),
            r: p.r(),
            m: p.m(),
            P_R: p.P_R(),
            P_hyd_base: p.P_hyd_base(),
            waves: DelayLine::new(2.0 * p.T_e, capacity),
            pending: VecDeque::with_capacity(capacity / WAVE_SAMPLES_PER_STEP),
            wave_spacing: MIN_SPACING_PER_T_E * p.T_e,
            stop: None,
            windup: Windup::Integrating,
            g_0: 0.0,
            switches_at: (f64::NAN, 0),
            steps_left: u64::MAX,
            steps_budget: u64::MAX,
            samples: Cell::new(StepSamples::NONE),
            p,
            s,
            inputs,
            input_rates: Inputs::ZERO,
            input_time: 0.0,
        }
    }

    /// The inputs at time `t` (held, or ramping at `input_rates`).
    #[inline]
    pub fn inputs_at(&self, t: f64) -> Inputs {
        let (u, r, dt) = (&self.inputs, &self.input_rates, t - self.input_time);
        Inputs {
            P_g: u.P_g + r.P_g * dt,
            omega_ref: u.omega_ref + r.omega_ref * dt,
            omega_shaft: u.omega_shaft + r.omega_shaft * dt,
        }
    }

    /// The opening below which the flow's time constant is bounded.
    pub fn a_qs(&self) -> f64 {
        self.a_qs
    }

    /// Whether the FLOW state is a flow behind the opening (§4.5).
    pub fn orifice_flow(&self) -> bool {
        uses_orifice_flow(self.s)
    }

    pub fn tanh(&self) -> Option<&LumpedTanh> {
        self.tanh.as_ref()
    }

    pub(crate) fn travelling_wave(&self) -> bool {
        self.s.penstock == PenstockModel::TravellingWave && uses_waterway(self.s.turbine)
    }

    /// All algebraic quantities at (t, x); the derivatives too if `dx` is given.
    pub fn evaluate(&self, t: f64, x: &[f64], dx: Option<&mut [f64]>) -> Algebraics {
        self.evaluate_with(t, x, self.inputs_at(t), dx)
    }

    /// `evaluate` over any `Real`: with dual numbers it gives exact
    /// directional derivatives along the tangents of `x` and `inputs`
    /// (the delayed waves are constants there: they depend on the past only).
    pub fn evaluate_with<R: Real>(
        &self,
        t: f64,
        x: &[R],
        inputs: Inputs<R>,
        dx: Option<&mut [R]>,
    ) -> Algebraics<R> {
        let p = &self.p;
        let zero = R::cst(0.0);
        let internal = self.s.shaft == ShaftModel::Internal;
        let omega = if internal {
            x[OMEGA]
        } else {
            inputs.omega_shaft
        };
        let g = x[G].max(zero);
        let (q_hr, x_st) = (x[Q_HR], x[X_ST]);
        let mut a = Algebraics {
            omega,
            g,
            kappa: g / self.r,
            q_hr,
            x_st,
            ..Default::default()
        };
        let mut d_flow = zero;
        let mut d_pd = [zero; PD_STATES_MAX];
        let [W_plus_d, W_minus_d] = if self.travelling_wave() {
            self.waves.eval(t - p.T_e).map(R::cst)
        } else {
            [zero; 2]
        };
        let z = &x[PD..];
        match self.s.turbine {
            TurbineModel::Euler => {
                let q_t = x[FLOW];
                let q = q_t * self.r;
                let cent = self.euler.centrifugal_head(omega);
                a.q = q;
                match self.s.penstock {
                    PenstockModel::Rigid => {
                        a.q_in = q;
                        a.h_j = junction_head(p.f_p0, x_st, q_hr, q);
                        let drive = (a.h_j - q * q.abs() * p.f_p1) * self.m - cent;
                        d_flow = orifice_flow_rate(
                            p.T_wt + self.m * self.r * p.T_w,
                            a.kappa,
                            drive,
                            q_t,
                            self.a_qs,
                        );
                        a.h = a.h_j - q * q.abs() * p.f_p1 - d_flow * (p.T_w * self.r);
                    }
                    PenstockModel::TravellingWave => {
                        a.q_in = inflow_from_wave(p.f_p0, self.Z_0, x_st, q_hr, W_minus_d);
                        a.h_j = junction_head(p.f_p0, x_st, q_hr, a.q_in);
                        let (hh, W_minus) = wave_lower_end(self.Z_0, W_plus_d, q);
                        a.h = hh - q * q.abs() * p.f_p1;
                        a.W_plus = a.h_j + a.q_in * self.Z_0;
                        a.W_minus = W_minus;
                        d_flow =
                            orifice_flow_rate(p.T_wt, a.kappa, a.h * self.m - cent, q_t, self.a_qs);
                    }
                    PenstockModel::LumpedTanh(_) => {
                        let tanh = self
                            .tanh
                            .as_ref()
                            .expect("lumped tanh built with the structure");
                        a.q_in = q;
                        a.h_j = junction_head(p.f_p0, x_st, q_hr, q);
                        a.h = a.h_j - q * q.abs() * p.f_p1 - tanh.output(z) * self.Z_0;
                        d_flow =
                            orifice_flow_rate(p.T_wt, a.kappa, a.h * self.m - cent, q_t, self.a_qs);
                        tanh.derivatives(z, q, &mut d_pd);
                    }
                }
                a.q_t = q_t;
                a.h_t = a.h * self.m;
                let power = self.euler.power(q_t, a.kappa, omega, self.a_qs);
                a.P_m = power.P_m;
                a.eta_h = self.euler.eta_h(power.m_s, omega, a.h_t);
            }
            TurbineModel::Ieee => {
                match self.s.penstock {
                    PenstockModel::Rigid => {
                        let q = x[FLOW];
                        a.q = q;
                        a.q_in = q;
                        a.h_j = junction_head(p.f_p0, x_st, q_hr, q);
                        let drive = a.h_j - q * q.abs() * p.f_p1;
                        d_flow = orifice_flow_rate(p.T_w, g, drive, q, self.a_qs);
                        a.h = drive - d_flow * p.T_w;
                    }
                    PenstockModel::TravellingWave => {
                        let q = ieee::flow_travelling_wave(g, self.Z_0, p.f_p1, W_plus_d);
                        a.q = q;
                        let (hh, W_minus) = wave_lower_end(self.Z_0, W_plus_d, q);
                        a.h = hh - q * q.abs() * p.f_p1;
                        a.q_in = inflow_from_wave(p.f_p0, self.Z_0, x_st, q_hr, W_minus_d);
                        a.h_j = junction_head(p.f_p0, x_st, q_hr, a.q_in);
                        a.W_plus = a.h_j + a.q_in * self.Z_0;
                        a.W_minus = W_minus;
                    }
                    PenstockModel::LumpedTanh(_) => {
                        let tanh = self
                            .tanh
                            .as_ref()
                            .expect("lumped tanh built with the structure");
                        let Z_0_y = tanh.output(z) * self.Z_0;
                        let q = ieee::flow_lumped(g, p.f_p0, p.f_p1, x_st, q_hr, Z_0_y);
                        a.q = q;
                        a.q_in = q;
                        a.h_j = junction_head(p.f_p0, x_st, q_hr, q);
                        a.h = a.h_j - q * q.abs() * p.f_p1 - Z_0_y;
                        tanh.derivatives(z, q, &mut d_pd);
                    }
                }
                a.P_m = ieee_power(p.A_t, p.q_nl, p.D_t, a.h, a.q, g, omega);
            }
            TurbineModel::Hygov => {
                a.q = x[FLOW];
                let (dq, h) = hygov::flow_and_head(p.T_w, p.h_0, g, a.q, self.a_qs);
                d_flow = dq;
                a.h = h;
                a.P_m = ieee_power(p.A_t, p.q_nl, p.D_t, h, a.q, g, omega);
            }
            TurbineModel::Linearised => {
                let (q, h) = linearised::flow_and_head(g, x[FLOW]);
                d_flow = linearised::dx_dt(p.T_w, g, x[FLOW]);
                a.q = q;
                a.h = h;
                a.P_m = linearised::power(g, x[FLOW]);
            }
        }
        if !uses_waterway(self.s.turbine) {
            // No tunnel or tank: the reservoir sits at the penstock inlet.
            a.h_j = R::cst(p.gross_head(self.s.turbine));
            a.x_st = a.h_j;
            a.q_hr = a.q;
            a.q_in = a.q;
        }
        if self.s.turbine != TurbineModel::Euler {
            a.q_t = a.q / self.r;
            a.h_t = a.h * self.m;
            let hydraulic = a.q * a.h;
            a.eta_h = if hydraulic.re() > 0.0 {
                a.P_m * self.P_R / (hydraulic * self.P_hyd_base)
            } else {
                zero
            };
        }
        let P_g = inputs.P_g;
        a.domega_dt = if internal {
            shaft::domega_dt(p.T_a, omega, a.P_m, P_g)
        } else {
            zero
        };
        let gp = &p.governor;
        let filtered = gp.T_d > 0.0;
        let w_dot = if filtered {
            derivative_filter(gp.T_d, omega, x[X_D])
        } else {
            a.domega_dt
        };
        let gov = governor(
            gp,
            self.windup,
            inputs.omega_ref,
            omega,
            w_dot,
            x[X_I],
            x[G],
            self.g_0,
        );
        a.e = gov.e;
        a.u = gov.u;
        a.g_ref = gov.g_ref;
        a.h_0 = R::cst(p.gross_head(self.s.turbine));
        if let Some(dx) = dx {
            dx[OMEGA] = a.domega_dt;
            dx[X_I] = gov.dx_i_dt;
            dx[G] = gov.dg_dt;
            dx[X_D] = if filtered { w_dot } else { zero };
            let waterway = uses_waterway(self.s.turbine);
            dx[Q_HR] = if waterway {
                dq_hr_dt(p.T_w2, p.f_p2, p.h_0, q_hr, a.h_j)
            } else {
                zero
            };
            dx[X_ST] = if waterway {
                dx_st_dt(p.C_s, q_hr, a.q_in)
            } else {
                zero
            };
            dx[FLOW] = d_flow;
            let n_pd = dx.len() - PD;
            dx[PD..].copy_from_slice(&d_pd[..n_pd]);
        }
        a
    }

    /// [W+, W-] leaving the ends of the travelling wave at (t, x): the same
    /// expressions as in `evaluate`, without the turbine power, governor and
    /// derivatives that the history does not need.
    fn waves_leaving(&self, t: f64, x: &[f64]) -> [f64; 2] {
        let p = &self.p;
        let [W_plus_d, W_minus_d] = self.waves.eval(t - p.T_e);
        let (q_hr, x_st) = (x[Q_HR], x[X_ST]);
        let q = match self.s.turbine {
            TurbineModel::Euler => self.r * x[FLOW],
            _ => ieee::flow_travelling_wave(x[G].max(0.0), self.Z_0, p.f_p1, W_plus_d),
        };
        let q_in = inflow_from_wave(p.f_p0, self.Z_0, x_st, q_hr, W_minus_d);
        let h_j = junction_head(p.f_p0, x_st, q_hr, q_in);
        let (_, W_minus) = wave_lower_end(self.Z_0, W_plus_d, q);
        [h_j + self.Z_0 * q_in, W_minus]
    }

    /// The speed evaluate() would report, without the rest of it.
    pub fn speed(&self, t: f64, x: &[f64]) -> f64 {
        if self.s.shaft == ShaftModel::Internal {
            x[OMEGA]
        } else {
            self.inputs_at(t).omega_shaft
        }
    }

    /// Checks of docs/model.md §8 on an accepted state.
    pub(crate) fn check(&self, t: f64, x: &[f64]) -> Option<StopReason> {
        if x.iter().any(|v| !v.is_finite()) {
            return Some(StopReason::NotFinite);
        }
        let omega = self.speed(t, x);
        if omega < self.p.omega_min {
            return Some(StopReason::Stall { omega });
        }
        if omega > self.p.omega_max {
            return Some(StopReason::Runaway { omega });
        }
        if self.s.turbine == TurbineModel::Euler && x[FLOW] < Q_T_REVERSE {
            return Some(StopReason::ReverseFlow { q_t: x[FLOW] });
        }
        None
    }
}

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
}

/// Times closer than this count as the same kink (rounding of step ends).
fn break_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

impl PlantOde {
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
}

/// The threshold of §4.5 the equations use: `opening_qs`, raised for RK4
/// to rk4_step/T (T the flow equation's water starting time) so that the
/// bounded relaxation rate, at most about 2.5/(T*a_qs) for heads up to
/// 1.5 pu, stays inside RK4's stability interval (2.78/rk4_step).
fn quasi_static_opening(p: &Parameters, s: Structure) -> f64 {
    if s.solver != SolverChoice::Rk4 || !uses_orifice_flow(s) {
        return s.opening_qs;
    }
    let T = match (s.turbine, s.penstock) {
        (TurbineModel::Euler, PenstockModel::Rigid) => p.T_wt + p.m() * p.r() * p.T_w,
        (TurbineModel::Euler, _) => p.T_wt,
        _ => p.T_w,
    };
    s.opening_qs.max(s.rk4_step / T)
}

/// Whether the FLOW state is integrated: not for IEEE on an elastic
/// penstock, whose flow is algebraic.
pub fn uses_flow_state(s: Structure) -> bool {
    s.turbine != TurbineModel::Ieee || s.penstock == PenstockModel::Rigid
}

/// Whether the FLOW state is a flow behind the opening (§4.5), the one
/// `opening_qs` bounds: Euler, Hygov, IEEE on the rigid penstock.
pub fn uses_orifice_flow(s: Structure) -> bool {
    uses_flow_state(s) && s.turbine != TurbineModel::Linearised
}

/// Euler and IEEE sit on the full waterway; Hygov and Linearised carry their own.
pub fn uses_waterway(t: TurbineModel) -> bool {
    matches!(t, TurbineModel::Euler | TurbineModel::Ieee)
}

impl OdeSystem for PlantOde {
    fn dim(&self) -> usize {
        CORE + self.tanh.as_ref().map_or(0, |t| t.states())
    }

    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.evaluate(t, x, Some(dxdt));
    }

    fn max_step(&self, t: f64) -> f64 {
        if !self.travelling_wave() {
            return self.s.step_bound();
        }
        let cap = (WAVE_STEP_PER_T_E * self.p.T_e).min(self.s.step_bound());
        match self.pending.iter().find(|&&b| b > t + break_tolerance(t)) {
            Some(&b) => cap.min(b - t),
            None => cap,
        }
    }

    fn locate_switch(&mut self, step: &dyn DenseOutput) -> Option<f64> {
        let (t0, h) = (step.t0(), step.h());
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

    fn switch(&mut self, t: f64, x: &mut [f64]) {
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

    /// The history's interpolation error over this step, estimated where it
    /// is largest between the samples `accept` records: the wave there from
    /// the dense output against the polynomial through the step's samples
    /// (one degree lower and off-centre, so an overestimate of the history's
    /// centred quintic). Measured against the tolerance of a 1 pu head, not
    /// relative to the wave: W = h +- Z_0*q is a head offset by 4 to 6 pu,
    /// and its error goes into the turbine's head one for one.
    fn recorded_error(&self, step: &dyn DenseOutput, atol: f64, rtol: f64) -> f64 {
        if !self.travelling_wave() {
            return 0.0;
        }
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

    fn accept(&mut self, step: &dyn DenseOutput) -> Flow {
        let (t0, h) = (step.t0(), step.h());
        if self.steps_left == 0 {
            let name = match self.s.solver {
                SolverChoice::Rk4 => "rk4_step",
                SolverChoice::Adaptive { .. } => "max_step",
            };
            self.stop = Some(StopReason::TooMuchWork {
                steps: self.steps_budget,
                bound: (name, self.s.step_bound()),
            });
            return Flow::Stop;
        }
        self.steps_left -= 1;
        if let Some(reason) = self.check(t0 + h, step.x1()) {
            self.stop = Some(reason);
            return Flow::Stop;
        }
        if self.travelling_wave() {
            let t1 = t0 + h;
            // A kink reached: the step was cut to land on it (max_step).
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
        Flow::Continue
    }
}

/// User-facing outputs of docs/model.md §9.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs<R = f64> {
    pub omega: R,
    pub speed_rpm: R,
    pub P_m: R,
    pub P_m_MW: R,
    pub T_m: R,
    pub q: R,
    pub Q: R,
    pub h: R,
    pub H: R,
    pub h_j: R,
    pub x_st: R,
    pub q_hr: R,
    pub q_in: R,
    pub q_t: R,
    pub h_t: R,
    pub g: R,
    pub g_ref: R,
    pub kappa: R,
    pub eta_h: R,
    pub eta_total: R,
}

impl<R: Real> Outputs<R> {
    pub fn new(p: &Parameters, a: &Algebraics<R>) -> Outputs<R> {
        let P_R = p.P_R();
        Outputs {
            omega: a.omega,
            speed_rpm: a.omega * p.n_R,
            P_m: a.P_m,
            P_m_MW: a.P_m * (P_R * 1e-6),
            T_m: shaft::torque(a.P_m, a.omega),
            q: a.q,
            Q: a.q * p.Q_R,
            h: a.h,
            H: a.h * p.H_R,
            h_j: a.h_j,
            x_st: a.x_st,
            q_hr: a.q_hr,
            q_in: a.q_in,
            q_t: a.q_t,
            h_t: a.h_t,
            g: a.g,
            g_ref: a.g_ref,
            kappa: a.kappa,
            eta_h: a.eta_h,
            // Mechanical power over the hydraulic power of the flow at the
            // reservoir's gross head h_0.
            eta_total: if a.q.re() > 0.0 {
                a.P_m * P_R / (a.q * a.h_0 * p.P_hyd_base())
            } else {
                R::cst(0.0)
            },
        }
    }
}
