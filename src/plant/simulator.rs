//! Drives the plant ODE between communication points with the chosen
//! integrator, and owns everything that evolves in time. The solver and its
//! step limits (the step bound, the budget of steps per communication step,
//! the quasi-static opening RK4's stability needs) are settled here, so
//! that the plant's equations see physics only.
#![allow(non_snake_case)]

use super::best_speed::{self, BestSpeed};
use super::equilibrium::{
    fill_state, largest_power, largest_power_near, opening, operating_speed, pump_speed,
    steady_point,
};
use super::governor::{Windup, GUARDS};
use super::pump::PUMP_GUARDS;
use super::system::{
    uses_orifice_flow, Algebraics, PlantOde, StopReason, FLOW, NX_MAX, Q_T_REVERSE,
};
use super::{
    Inputs, InvalidParameter, Outputs, Parameters, PenstockModel, Physics, SolverChoice,
    SpeedReference, Structure, TurbineModel,
};
use crate::numerics::dopri5::Dopri5;
use crate::numerics::dual::Dual;
use crate::numerics::rk4::Rk4;
use crate::numerics::stability::{jacobian, rk4_unstable_mode};
use crate::numerics::{Integrator, OdeSystem, Outcome, StepBudget};
use std::cell::Cell;

/// The governor's switching functions and the pump's.
pub const SWITCHING_FUNCTIONS: usize = GUARDS + PUMP_GUARDS;

#[derive(Clone, Debug)]
enum Solver {
    Adaptive(Dopri5),
    Fixed(Rk4),
}

/// Step of the central difference along the trajectory for output rates, in s.
/// Its truncation error is (dt^2/6)*y''' and its rounding error about
/// 1e-16*|y|/dt: the fastest dynamics here (water hammer, T_e = 0.126 s;
/// turbine flow T_wt ~ 1 s) make y'''/y' at most ~1e3 1/s^2, so dt = 1e-6 s
/// gives both errors below 1e-9 relative, far inside any coupling error.
pub const OUTPUT_RATE_STEP: f64 = 1e-6;

/// Spacing of the node speeds at which P_avail's opening is searched over
/// the whole range: over 1e-3 in speed the power curve keeps its shape, so
/// the maximum moves by far less than the full search's sample spacing.
const AVAIL_NODE: f64 = 1e-3;
const NO_NODES: [(f64, f64); 2] = [(f64::NAN, f64::NAN); 2];

/// P_avail at one speed, and the opening that gives it.
#[derive(Clone, Copy, Debug)]
struct Available {
    omega: f64,
    g: f64,
    P: f64,
}

/// A step that ended before its end time; the plant stays at `t`.
#[derive(Clone, Debug, PartialEq)]
pub struct StepError {
    pub t: f64,
    pub message: String,
}

impl Structure {
    /// The longest internal step the solver takes: RK4's fixed step, or the
    /// bound of the adaptive one.
    pub fn step_bound(&self) -> f64 {
        match self.solver {
            SolverChoice::Rk4 => self.rk4_step,
            SolverChoice::Adaptive { .. } => self.max_step,
        }
    }

    /// The step bound's parameter name, for the user.
    fn step_bound_name(&self) -> &'static str {
        match self.solver {
            SolverChoice::Rk4 => "rk4_step",
            SolverChoice::Adaptive { .. } => "max_step",
        }
    }

    /// What the plant's equations read of this structure with parameters `p`.
    pub fn physics(&self, p: &Parameters) -> Physics {
        Physics {
            turbine: self.turbine,
            penstock: self.penstock,
            shaft: self.shaft,
            speed_reference: self.speed_reference,
            mode: self.mode,
            a_qs: self.quasi_static_opening(p),
        }
    }

    /// The threshold of §4.5 the equations use: `opening_qs`, raised for RK4
    /// to rk4_step/T (T the flow equation's water starting time) so that the
    /// bounded relaxation rate, at most about 2.5/(T*a_qs) for heads up to
    /// 1.5 pu, stays inside RK4's stability interval (2.78/rk4_step).
    fn quasi_static_opening(&self, p: &Parameters) -> f64 {
        if self.solver != SolverChoice::Rk4 || !uses_orifice_flow(self.turbine, self.penstock) {
            return self.opening_qs;
        }
        let T = match (self.turbine, self.penstock) {
            (TurbineModel::Euler, PenstockModel::Rigid) => p.T_wt + p.m() * p.r() * p.T_w,
            (TurbineModel::Euler, _) => p.T_wt,
            _ => p.T_w,
        };
        self.opening_qs.max(self.rk4_step / T)
    }
}

#[derive(Clone, Debug)]
pub struct Simulator {
    pub ode: PlantOde,
    /// The structure the plant was built from, the solver's settings with it.
    structure: Structure,
    x: [f64; NX_MAX],
    t: f64,
    solver: Solver,
    /// The last omega_best(P) found, as (P, omega_best), for the present parameters.
    best: Cell<Option<(f64, BestSpeed)>>,
    /// The last P_avail found, for the present parameters.
    avail: Cell<Option<Available>>,
    /// The openings of the largest power at the last two node speeds
    /// (node, g), for the present parameters.
    avail_nodes: Cell<[(f64, f64); 2]>,
}

/// What changes in time, for saving and restoring a run.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicState {
    pub t: f64,
    pub x: Vec<f64>,
    pub h_next: f64,
    pub waves: Vec<(f64, [f64; 2])>,
    pub wave_breaks: Vec<f64>,
    pub pending_breaks: Vec<f64>,
    /// The governor's mode, and (time, count) of the switches located at
    /// that instant.
    pub windup: Windup,
    pub switches_at: (f64, u32),
    /// The droop's load reference (the initial equilibrium's opening).
    pub g_0: f64,
    /// The governor's speed reference (the rate-limited omega_best with
    /// speed_reference = 2; the input omega_ref otherwise).
    pub omega_set: f64,
}

impl Simulator {
    /// Validates the parameters and starts in equilibrium at `t0`.
    pub fn new(p: Parameters, s: Structure, inputs: Inputs, t0: f64) -> Result<Simulator, String> {
        let mut sim = Simulator::build(p, s, inputs, t0)?;
        if sim.best_efficiency() {
            // The reference starts at the speed of best efficiency.
            let w = sim.omega_best();
            sim.ode.inputs.omega_ref = w;
            sim.ode.input_rates.omega_ref = 0.0;
        }
        let omega0 = if sim.ode.pumping() {
            pump_speed(&sim.ode)?
        } else {
            operating_speed(&sim.ode)
        };
        let (lo, hi) = (sim.ode.p.omega_min, sim.ode.p.omega_max);
        if !(lo..=hi).contains(&omega0) {
            return Err(format!(
                "operating speed {omega0} is outside the speed band [omega_min, omega_max] = [{lo}, {hi}]"
            ));
        }
        let g0 = if sim.ode.pumping() {
            sim.ode.p.pump.g_pump
        } else {
            opening(&sim.ode)?
        };
        sim.ode.g_0 = g0;
        let n = sim.ode.dim();
        let waves = fill_state(&sim.ode, g0, omega0, &mut sim.x[..n]);
        sim.ode.waves.reset(t0, waves);
        if let Solver::Fixed(_) = sim.solver {
            sim.check_rk4_step()?;
        }
        Ok(sim)
    }

    /// A fixed step that makes a decaying mode of the operating point grow
    /// would give silently wrong results: refuse it, naming the step to use.
    fn check_rk4_step(&self) -> Result<(), String> {
        let h = self.structure.step_bound().min(self.ode.max_step(self.t));
        let jac = jacobian(&self.ode, self.t, self.states());
        match rk4_unstable_mode(&jac, h) {
            None => Ok(()),
            Some(m) => Err(format!(
                "rk4_step = {h} s is too long for the fixed-step RK4 solver at this operating point: \
                 the decaying mode at lambda = {:.1} {:+.1}i 1/s would grow; use rk4_step <= {:.3e} s \
                 or the adaptive solver (solver = 1)",
                m.lambda.re, m.lambda.im, m.h_stable
            )),
        }
    }

    /// Continues a saved run (no equilibrium: the inputs may have moved on).
    pub fn resume(
        p: Parameters,
        s: Structure,
        inputs: Inputs,
        d: &DynamicState,
    ) -> Result<Simulator, String> {
        let mut sim = Simulator::build(p, s, inputs, d.t)?;
        sim.restore(d)?;
        Ok(sim)
    }

    fn build(p: Parameters, s: Structure, inputs: Inputs, t0: f64) -> Result<Simulator, String> {
        p.validate(&s).map_err(|InvalidParameter(m)| m)?;
        let physics = s.physics(&p);
        let ode = PlantOde::new(p, physics, inputs, s.step_bound());
        let n = ode.dim();
        let solver = match s.solver {
            SolverChoice::Adaptive { tol } => {
                let mut ig = Dopri5::new(n, tol, tol, s.max_step);
                if ode.orifice_flow() {
                    // While the vanes are nearly closed the flow is of the
                    // order of the opening, far below 1: its absolute error
                    // must scale with it, else it is as large as the flow and
                    // (as Z_0*q) noise in the lossless penstock's waves, and
                    // T_w*dq/dt in the rigid penstock's head (docs/model.md §4.5).
                    ig.set_atol(FLOW, tol * ode.a_qs());
                }
                Solver::Adaptive(ig)
            }
            SolverChoice::Rk4 => Solver::Fixed(Rk4::new(n, s.rk4_step)),
        };
        Ok(Simulator {
            ode,
            structure: s,
            x: [0.0; NX_MAX],
            t: t0,
            solver,
            best: Cell::new(None),
            avail: Cell::new(None),
            avail_nodes: Cell::new(NO_NODES),
        })
    }

    /// The governor follows omega_best (never in pump mode: it is off).
    fn best_efficiency(&self) -> bool {
        self.ode.s.speed_reference == SpeedReference::BestEfficiency && !self.ode.pumping()
    }

    /// omega_best at the present P_g (searched once per value of P_g); in
    /// pump mode the pump's steady speed of best efficiency (phi = phi_b) at
    /// the reservoir head, whatever the power (0 if it has none).
    pub fn omega_best(&self) -> f64 {
        if self.ode.pumping() {
            let p = &self.ode.p;
            return p
                .pump
                .steady_speed_at_ratio(1.0, p.h_0, p.waterway_friction())
                .unwrap_or(0.0);
        }
        self.best_speed().speed()
    }

    fn best_speed(&self) -> BestSpeed {
        let P_g = self.ode.inputs_at(self.t).P_g;
        match self.best.get() {
            Some((P, w)) if P == P_g => w,
            _ => {
                let w = best_speed::omega_best(&self.ode, P_g);
                self.best.set(Some((P_g, w)));
                w
            }
        }
    }

    /// d omega_best/dP_g at the present P_g, exact (`best_speed::slope`).
    pub fn omega_best_slope(&self) -> f64 {
        if self.ode.pumping() {
            return 0.0;
        }
        let P_g = self.ode.inputs_at(self.t).P_g;
        best_speed::slope(&self.ode, P_g, self.best_speed())
    }

    /// P_avail: the largest steady P_m at the present speed and head with g
    /// in [g_min, g_max], found once per speed. A full search of the
    /// opening range (about 240 steady states, 70 us for Euler) is done once
    /// per node speed, a multiple of AVAIL_NODE; at the present speed the
    /// maximum is followed from the node's opening (2 steady states on a
    /// limit, about 30 inside). So P_avail is a function of the speed and
    /// the parameters alone, whatever was read before.
    fn available(&self) -> Available {
        let omega = self.ode.speed(self.t, self.states());
        if let Some(a) = self.avail.get().filter(|a| a.omega == omega) {
            return a;
        }
        let node = (omega / AVAIL_NODE).round();
        let mut nodes = self.avail_nodes.get();
        let g_node = match nodes.iter().find(|n| n.0 == node) {
            Some(n) => n.1,
            None => {
                let g = largest_power(&self.ode, node * AVAIL_NODE).0;
                nodes = [(node, g), nodes[0]];
                self.avail_nodes.set(nodes);
                g
            }
        };
        let (g, P) = largest_power_near(&self.ode, omega, g_node)
            .unwrap_or_else(|| largest_power(&self.ode, omega));
        // Finite for every parameter set the FMU accepts; never NaN.
        let P = if P.is_finite() { P } else { 0.0 };
        let a = Available { omega, g, P };
        self.avail.set(Some(a));
        a
    }

    /// 0 in pump mode: the machine has no generating capability there.
    pub fn P_avail(&self) -> f64 {
        if self.ode.pumping() {
            return 0.0;
        }
        self.available().P
    }

    /// (P_pump_min, P_pump_max): the pump's steady range of absorbed power at
    /// the present reservoir head; (0, 0) when generating.
    pub fn pump_limits(&self) -> (f64, f64) {
        match self.ode.p.pump_range() {
            Some(r) if self.ode.pumping() => (r.P_min, r.P_max),
            _ => (0.0, 0.0),
        }
    }

    /// dP_avail/domega: by the envelope theorem the partial derivative at
    /// the maximising opening (on a limit, or at an interior maximum where
    /// dP/dg = 0), exact by a dual number in the speed.
    pub fn P_avail_slope(&self) -> f64 {
        if self.ode.pumping() {
            return 0.0;
        }
        let Available { omega, g, .. } = self.available();
        steady_point(&self.ode, Dual::new(g, 0.0), Dual::new(omega, 1.0))
            .P_m
            .du
    }

    /// The governor's speed reference now, and its rate; (0, 0) in pump
    /// mode, where the governor is off.
    pub fn omega_set(&self) -> (f64, f64) {
        if self.ode.pumping() {
            return (0.0, 0.0);
        }
        (
            self.ode.inputs_at(self.t).omega_ref,
            self.ode.input_rates.omega_ref,
        )
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    pub fn states(&self) -> &[f64] {
        &self.x[..self.ode.dim()]
    }

    /// Model Exchange: the host sets the time.
    pub fn set_time(&mut self, t: f64) {
        self.t = t;
    }

    /// Model Exchange: the host sets the active states (the first `dim()` of `x`).
    pub fn set_states(&mut self, x: &[f64]) {
        let n = self.ode.dim();
        self.x[..n].copy_from_slice(&x[..n]);
    }

    /// Why the current state is outside the model's validity (docs/model.md §8), if it is.
    pub fn invalidity(&self) -> Option<String> {
        let reason = self.ode.check(self.t, self.states())?;
        Some(describe(&reason, &self.ode.p, self.t))
    }

    /// Algebraics and derivatives with their exact derivatives along the
    /// tangent (`dx` of the planned state vector, `du` of the inputs), by
    /// forward-mode automatic differentiation through the same equations.
    /// With speed_reference = 2 the governor's reference is the plant's own
    /// (`set_input_ramp`), so a change of the input omega_ref moves nothing.
    pub fn tangent(&self, dx: &[f64; NX_MAX], du: Inputs) -> (Algebraics<Dual>, [Dual; NX_MAX]) {
        let n = self.ode.dim();
        let x: [Dual; NX_MAX] = std::array::from_fn(|i| Dual::new(self.x[i], dx[i]));
        let u = self.ode.inputs_at(self.t);
        let d_ref = if self.best_efficiency() {
            0.0
        } else {
            du.omega_ref
        };
        let inputs = Inputs {
            P_g: Dual::new(u.P_g, du.P_g),
            omega_ref: Dual::new(u.omega_ref, d_ref),
            omega_shaft: Dual::new(u.omega_shaft, du.omega_shaft),
        };
        let mut f = [Dual::default(); NX_MAX];
        let a = self
            .ode
            .evaluate_with(self.t, &x[..n], inputs, Some(&mut f[..n]));
        (a, f)
    }

    /// dx/dt of the whole planned state vector (0 beyond the active states).
    pub fn derivatives(&self) -> [f64; NX_MAX] {
        let n = self.ode.dim();
        let mut dx = [0.0; NX_MAX];
        self.ode.evaluate(self.t, self.states(), Some(&mut dx[..n]));
        dx
    }

    pub fn algebraics(&self) -> Algebraics {
        self.ode.evaluate(self.t, self.states(), None)
    }

    pub fn outputs(&self) -> Outputs {
        Outputs::new(&self.ode.p, self.ode.s.mode, &self.algebraics())
    }

    /// Inputs held from now on.
    pub fn set_inputs(&mut self, inputs: Inputs) {
        self.set_input_ramp(inputs, Inputs::ZERO);
    }

    /// Inputs that equal `inputs` now and change at `rates` from now on
    /// (first-order extrapolation by a coupling master). With
    /// speed_reference = 2 the governor's reference is the plant's own and
    /// the input omega_ref is not used.
    pub fn set_input_ramp(&mut self, mut inputs: Inputs, mut rates: Inputs) {
        if self.best_efficiency() {
            (inputs.omega_ref, rates.omega_ref) = self.omega_set();
        }
        self.ramp_inputs(inputs, rates);
    }

    fn ramp_inputs(&mut self, inputs: Inputs, rates: Inputs) {
        if inputs != self.ode.inputs || rates != self.ode.input_rates {
            let n = self.ode.dim();
            self.ode.mark_change(self.t, &self.x[..n]);
        }
        self.ode.inputs = inputs;
        self.ode.input_rates = rates;
        self.ode.input_time = self.t;
    }

    /// The outputs at `t + dt` on the tangent through the current state,
    /// x + dt*dx/dt (inputs on their ramps). A central difference of two of
    /// these gives the outputs' first time derivatives along the trajectory
    /// (`OUTPUT_RATE_STEP`).
    pub fn outputs_along(&self, dt: f64) -> Outputs {
        let n = self.ode.dim();
        let mut f = [0.0; NX_MAX];
        self.ode.evaluate(self.t, self.states(), Some(&mut f[..n]));
        let mut x = [0.0; NX_MAX];
        for ((xs, &x0), &f0) in x[..n].iter_mut().zip(self.states()).zip(&f[..n]) {
            *xs = x0 + dt * f0;
        }
        Outputs::new(
            &self.ode.p,
            self.ode.s.mode,
            &self.ode.evaluate(self.t + dt, &x[..n], None),
        )
    }

    /// The governor's switching functions, then the pump's, at the current
    /// time and states: Model Exchange's event indicators.
    pub fn switching_functions(&self) -> [f64; SWITCHING_FUNCTIONS] {
        let (gov, pump) = (
            self.ode.guards(self.t, self.states()),
            self.ode.pump_guards(self.t, self.states()),
        );
        std::array::from_fn(|k| if k < GUARDS { gov[k] } else { pump[k - GUARDS] })
    }

    /// At a state event (Model Exchange): the governor's mode for the
    /// current time and states, which may move x_i onto a sliding limit.
    pub fn switch(&mut self) {
        let n = self.ode.dim();
        self.ode.switch(self.t, &mut self.x[..n]);
    }

    /// Tunable settings (governor, reservoir head h_0, reference rate limit)
    /// changed between steps; refused (and nothing changed) if invalid. A
    /// change is a step of the boundary conditions, tracked through the wave
    /// history like an input step; omega_best follows a new head.
    pub fn set_tunables(&mut self, p: Parameters) -> Result<(), String> {
        p.validate(&self.structure)
            .map_err(|InvalidParameter(m)| m)?;
        if p != self.ode.p {
            let n = self.ode.dim();
            self.ode.mark_change(self.t, &self.x[..n]);
            self.best.set(None);
            self.avail.set(None);
            self.avail_nodes.set(NO_NODES);
        }
        self.ode.p = p;
        Ok(())
    }

    /// Advance to `t_end`. With speed_reference = 2 the reference moves at
    /// the rate limit towards omega_best of P_g at the step's start and stops
    /// there: where it arrives inside the step, the integration stops and
    /// restarts, so the reference's kink is landed on exactly.
    pub fn step_to(&mut self, t_end: f64) -> Result<(), StepError> {
        if !self.best_efficiency() {
            return self.advance_to(t_end);
        }
        let (omega_set, _) = self.omega_set();
        let target = self.omega_best();
        let gap = target - omega_set;
        let rate = self.ode.p.omega_ref_rate;
        let t_reach = self.t + gap.abs() / rate;
        if gap.abs() <= 1e-12 || t_reach <= self.t + 1e-9 {
            // Arrived (to rounding): hold.
            self.set_reference(target, 0.0);
        } else if t_reach < t_end - 1e-9 {
            self.set_reference(omega_set, rate.copysign(gap));
            self.advance_to(t_reach)?;
            self.set_reference(target, 0.0);
        } else {
            self.set_reference(omega_set, rate.copysign(gap));
        }
        self.advance_to(t_end)
    }

    /// The governor's reference from now on: `value`, changing at `rate`.
    fn set_reference(&mut self, value: f64, rate: f64) {
        let mut inputs = self.ode.inputs_at(self.t);
        let mut rates = self.ode.input_rates;
        inputs.omega_ref = value;
        rates.omega_ref = rate;
        self.ramp_inputs(inputs, rates);
    }

    /// Advance to `t_end` with the inputs on their ramps.
    fn advance_to(&mut self, t_end: f64) -> Result<(), StepError> {
        let bound = self.structure.step_bound();
        let planned = ((t_end - self.t) / bound).ceil();
        let budget = (STEP_BUDGET_FACTOR * planned).max(MIN_STEP_BUDGET as f64) as u64;
        let n = self.ode.dim();
        let x = &mut self.x[..n];
        let mut ode = StepBudget::new(&mut self.ode, budget);
        let outcome = match &mut self.solver {
            Solver::Adaptive(s) => s.advance(&mut ode, self.t, x, t_end),
            Solver::Fixed(s) => s.advance(&mut ode, self.t, x, t_end),
        };
        let spent = ode.spent();
        match outcome {
            Outcome::Reached => {
                self.t = t_end;
                Ok(())
            }
            Outcome::Stopped { t } if spent => {
                self.t = t;
                let name = self.structure.step_bound_name();
                Err(StepError {
                    t,
                    message: format!(
                        "{budget} internal steps spent at t = {t} s without reaching the end of the communication step: \
                         the plant is far stiffer here than {name} = {bound} s suggests (time constants such as T_e, C_s, T_G \
                         far below the others); take shorter communication steps, or check the parameters"
                    ),
                })
            }
            Outcome::Stopped { t } => {
                self.t = t;
                // The message names the time of the values it quotes; the
                // plant stays at the last accepted time t.
                let (reason, seen) = self.ode.stop.take().unwrap_or((StopReason::NotFinite, t));
                Err(StepError {
                    t,
                    message: describe(&reason, &self.ode.p, seen),
                })
            }
            Outcome::Failed { t } => {
                self.t = t;
                Err(StepError {
                    t,
                    message: format!(
                        "the integrator could not continue past t = {t} s (step size underflow)"
                    ),
                })
            }
        }
    }

    pub fn save(&self) -> DynamicState {
        DynamicState {
            t: self.t,
            x: self.states().to_vec(),
            h_next: match &self.solver {
                Solver::Adaptive(s) => s.h_next(),
                Solver::Fixed(_) => 0.0,
            },
            waves: self.ode.waves.samples().collect(),
            wave_breaks: self.ode.waves.breaks().collect(),
            pending_breaks: self.ode.pending.iter().copied().collect(),
            windup: self.ode.windup,
            switches_at: self.ode.switches_at,
            g_0: self.ode.g_0,
            omega_set: self.omega_set().0,
        }
    }

    pub fn restore(&mut self, d: &DynamicState) -> Result<(), String> {
        let n = self.ode.dim();
        if d.x.len() != n {
            return Err(format!(
                "saved state has {} states, this configuration {n}",
                d.x.len()
            ));
        }
        if self.ode.travelling_wave() && d.waves.is_empty() {
            return Err("saved state has no wave history for the travelling-wave penstock".into());
        }
        self.t = d.t;
        self.x[..n].copy_from_slice(&d.x);
        if let Solver::Adaptive(s) = &mut self.solver {
            s.set_h_next(d.h_next);
        }
        self.ode
            .waves
            .restore(d.waves.iter().copied(), d.wave_breaks.iter().copied());
        self.ode.pending.clear();
        self.ode.pending.extend(d.pending_breaks.iter().copied());
        self.ode.windup = d.windup;
        self.ode.switches_at = d.switches_at;
        self.ode.g_0 = d.g_0;
        if self.best_efficiency() {
            self.ode.inputs.omega_ref = d.omega_set;
            self.ode.input_rates.omega_ref = 0.0;
        }
        Ok(())
    }
}

/// A communication step may take `STEP_BUDGET_FACTOR` times the internal
/// steps that the step bound (`max_step`, RK4's `rk4_step`) plans, and at least `MIN_STEP_BUDGET` (as CVODE's
/// mxstep or DOPRI5's nmax): a plant made stiff far beyond its time scales
/// (a wave travel time of 0.1 ms behind a water starting time of 1 s) would
/// otherwise take the explicit solver hours per step; the host gets a
/// Discard and can take shorter communication steps.
const STEP_BUDGET_FACTOR: f64 = 10.0;
const MIN_STEP_BUDGET: u64 = 100_000;

fn describe(reason: &StopReason, p: &Parameters, t: f64) -> String {
    match reason {
        StopReason::Stall { omega } => format!(
            "stall at t = {t} s: omega = {omega} fell below omega_min = {} (more power drawn than the turbine gives at this speed)",
            p.omega_min
        ),
        StopReason::Runaway { omega } => format!(
            "runaway at t = {t} s: omega = {omega} rose above omega_max = {} (load lost)",
            p.omega_max
        ),
        StopReason::ReverseFlow { q_t } => format!(
            "reverse flow through the Euler turbine at t = {t} s: q_t = {q_t} < {Q_T_REVERSE} (the turbine equations do not pump: \
             pump mode is operating_mode = 2, chosen before initialisation)"
        ),
        StopReason::PumpZone { ratio } => {
            let (side, name, bound, why) = if *ratio < p.pump.phi_lo {
                ("below", "phi_lo", p.pump.phi_lo, "the unstable part-load saddle; absorb more power or lower the head")
            } else {
                ("above", "phi_hi", p.pump.phi_hi, "cavitation; absorb less power")
            };
            format!(
                "pump left its operating zone at t = {t} s: phi/phi_b = {ratio} is {side} {name} = {bound} ({why})"
            )
        }
        StopReason::PumpReverse { q_p } => format!(
            "flow reversal through the pump at t = {t} s: q_p = {q_p} <= 0 (the head {} exceeds what the speed lifts; \
             too little power absorbed for the head)",
            p.h_0
        ),
        StopReason::PumpRating { P_g } => format!(
            "P_g = {P_g} at t = {t} s asks the pump's motor for {} pu, above its rating P_pump_rated = {} \
             (valid: -P_pump_rated <= P_g < 0 in pump mode)",
            -P_g, p.pump.P_rated
        ),
        StopReason::NotFinite => format!("the plant state became non-finite at t = {t} s"),
    }
}
