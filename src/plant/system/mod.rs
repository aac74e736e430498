//! The plant as one ODE system (docs/model.md §7.1): the state layout, the
//! `PlantOde` that holds the plant between steps, and its `OdeSystem`
//! face. The concerns it joins live one per file, so that each reads on its
//! own:
//!
//! - `rhs`: the right-hand side, in the order the equations read each
//!   other (waterway at the inlet, one turbine model, the waterway's ends,
//!   shaft and governor, derivatives);
//! - `wave_history`: the travelling wave's recorded past, its kinks and the
//!   steps they bound;
//! - `switching`: the governor's limit switches, located in time;
//! - `outputs`: the user-facing outputs of §9.
//!
//! The plant knows only physics: the integrator's step bound, step budget
//! and solver belong to the simulator (`Simulator`, `Structure::physics`).
#![allow(non_snake_case)]

mod outputs;
mod rhs;
mod switching;
mod wave_history;

pub use outputs::Outputs;

use super::governor::Windup;
use super::penstock::{LumpedTanh, PD_STATES_MAX};
use super::pump::PUMP_GUARDS;
use super::turbine::{euler::Euler, Constants};
use super::{Inputs, OperatingMode, Parameters, PenstockModel, Physics, ShaftModel, TurbineModel};
use crate::numerics::delay::DelayLine;
use crate::numerics::{DenseOutput, Flow, OdeSystem};
use std::cell::Cell;
use std::collections::VecDeque;
use wave_history::StepSamples;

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

/// Why the plant ended a step early: it left the model's validity (§8).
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
    /// Pump mode: the flow ratio phi/phi_b left the zone [phi_lo, phi_hi].
    PumpZone {
        ratio: f64,
    },
    /// Pump mode: the head drives the water back through the pump.
    PumpReverse {
        q_p: f64,
    },
    /// Pump mode: the converter asks the motor for more than its rating.
    PumpRating {
        P_g: f64,
    },
    NotFinite,
}

/// The plant ODE. Over each communication step the inputs are
/// `inputs + input_rates*(t - input_time)`: held when the rates are zero (the
/// default), ramps when a coupling master gives their time derivatives.
#[derive(Clone, Debug)]
pub struct PlantOde {
    pub p: Parameters,
    pub s: Physics,
    pub inputs: Inputs,
    /// Time derivatives of the inputs (zero: held).
    pub input_rates: Inputs,
    /// The time at which `inputs` hold exactly.
    pub input_time: f64,
    euler: Euler,
    tanh: Option<LumpedTanh>,
    Z_0: f64,
    /// What the turbine models read besides the parameters.
    c: Constants,
    /// [W+, W-] of the travelling wave.
    pub(crate) waves: DelayLine<2>,
    /// Smallest time between two history samples.
    wave_spacing: f64,
    /// Coming times at which the delayed waves have a kink (an input or
    /// setting changed one or more wave travel times earlier): internal steps
    /// land on them and the history is not interpolated across them.
    pub(crate) pending: VecDeque<f64>,
    /// Why and when (the end of the internal step that crossed, whose
    /// values the reason holds) the plant stopped.
    pub(crate) stop: Option<(StopReason, f64)>,
    /// The anti-windup rule's discrete state (located switches).
    pub windup: Windup,
    /// The opening of the initial equilibrium: the droop's load reference.
    pub g_0: f64,
    /// (time, count) of the switches located at one instant, so that a
    /// chattering classification cannot stall the integrator.
    pub(crate) switches_at: (f64, u32),
    /// The samples `recorded_error` computed for the step it was given, so
    /// that `accept` of that same step need not compute them again.
    samples: Cell<StepSamples>,
}

impl PlantOde {
    /// `longest_step`: the longest internal step the integrator will take,
    /// which sizes the wave history (see `wave_history::capacity`).
    pub fn new(p: Parameters, s: Physics, inputs: Inputs, longest_step: f64) -> PlantOde {
        let tanh = match s.penstock {
            PenstockModel::LumpedTanh(n) if uses_waterway(s.turbine) => {
                Some(LumpedTanh::new(n, p.T_e))
            }
            _ => None,
        };
        let capacity = wave_history::capacity(p.T_e, longest_step);
        PlantOde {
            euler: Euler::new(p.psi, p.xi, p.alpha_1R, p.sigma),
            tanh,
            Z_0: p.Z_0(),
            c: Constants::new(&p, s.a_qs),
            waves: DelayLine::new(2.0 * p.T_e, capacity),
            pending: VecDeque::with_capacity(capacity / wave_history::WAVE_SAMPLES_PER_STEP),
            wave_spacing: wave_history::MIN_SPACING_PER_T_E * p.T_e,
            stop: None,
            windup: Windup::Integrating,
            g_0: 0.0,
            switches_at: (f64::NAN, 0),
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
        self.s.a_qs
    }

    /// Whether the FLOW state is a flow behind the opening (§4.5); the
    /// pump's flow is not throttled by the vanes.
    pub fn orifice_flow(&self) -> bool {
        uses_orifice_flow(self.s.turbine, self.s.penstock) && !self.pumping()
    }

    pub fn tanh(&self) -> Option<&LumpedTanh> {
        self.tanh.as_ref()
    }

    pub(crate) fn travelling_wave(&self) -> bool {
        self.s.penstock == PenstockModel::TravellingWave && uses_waterway(self.s.turbine)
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
        if self.pumping() {
            return self.check_pump(t, omega, x[FLOW]);
        }
        if self.s.turbine == TurbineModel::Euler && x[FLOW] < Q_T_REVERSE {
            return Some(StopReason::ReverseFlow { q_t: x[FLOW] });
        }
        None
    }

    pub fn pumping(&self) -> bool {
        self.s.mode == OperatingMode::Pumping
    }

    /// The pump's zone (docs/model.md §16) at speed omega and flow q_p.
    fn check_pump(&self, t: f64, omega: f64, q_p: f64) -> Option<StopReason> {
        let pump = &self.p.pump;
        if q_p <= 0.0 {
            return Some(StopReason::PumpReverse { q_p });
        }
        let ratio = pump.flow_ratio(omega, q_p);
        if !(pump.phi_lo..=pump.phi_hi).contains(&ratio) {
            return Some(StopReason::PumpZone { ratio });
        }
        // With the external shaft the motor is the generator model's.
        let P_g = self.inputs_at(t).P_g;
        if self.s.shaft == ShaftModel::Internal && -P_g > pump.P_rated {
            return Some(StopReason::PumpRating { P_g });
        }
        None
    }

    /// The pump's switching functions (zone limits, zero flow) at (t, x);
    /// 1 (never crossing) when generating.
    pub(crate) fn pump_guards(&self, t: f64, x: &[f64]) -> [f64; PUMP_GUARDS] {
        if !self.pumping() {
            return [1.0; PUMP_GUARDS];
        }
        let pump = &self.p.pump;
        let ratio = pump.flow_ratio(self.speed(t, x), x[FLOW]);
        [ratio - pump.phi_lo, pump.phi_hi - ratio, x[FLOW]]
    }
}

/// Whether the FLOW state is integrated: not for IEEE on an elastic
/// penstock, whose flow is algebraic.
pub fn uses_flow_state(turbine: TurbineModel, penstock: PenstockModel) -> bool {
    turbine != TurbineModel::Ieee || penstock == PenstockModel::Rigid
}

/// Whether the FLOW state is a flow behind the opening (§4.5), the one
/// `opening_qs` bounds: Euler, Hygov, IEEE on the rigid penstock.
pub fn uses_orifice_flow(turbine: TurbineModel, penstock: PenstockModel) -> bool {
    uses_flow_state(turbine, penstock) && turbine != TurbineModel::Linearised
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

    /// Only the travelling wave bounds the step (its delay and kinks); the
    /// integrator adds its own bound.
    fn max_step(&self, t: f64) -> f64 {
        if self.travelling_wave() {
            self.wave_step_bound(t)
        } else {
            f64::INFINITY
        }
    }

    fn locate_switch(&mut self, step: &dyn DenseOutput) -> Option<f64> {
        self.locate_governor_switch(step)
    }

    fn switch(&mut self, t: f64, x: &mut [f64]) {
        self.switch_governor(t, x);
    }

    fn recorded_error(&self, step: &dyn DenseOutput, atol: f64, rtol: f64) -> f64 {
        if self.travelling_wave() {
            self.history_error(step, atol, rtol)
        } else {
            0.0
        }
    }

    fn accept(&mut self, step: &dyn DenseOutput) -> Flow {
        let (t0, h) = (step.t0(), step.h());
        if let Some(reason) = self.check(t0 + h, step.x1()) {
            self.stop = Some((reason, t0 + h));
            return Flow::Stop;
        }
        if self.travelling_wave() {
            self.record(step);
        }
        Flow::Continue
    }
}
