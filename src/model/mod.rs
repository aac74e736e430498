//! The glue between the interface table and the plant: maps value references
//! to parameters, inputs and outputs, and implements what the FMI layer needs.
//!
//! Cut by what each part reads: `values` maps value references to the
//! plant's parameters, inputs and outputs (knows the table and the plant's
//! types, not the running plant); `glue` runs the plant behind the values
//! (builds it, feeds it inputs, reads outputs and states); `serialize` is
//! the model's part of an FMU state; this file the model type and the FMI
//! trait, each method a short call into those.

mod glue;
mod serialize;
mod values;

pub use fmi2_export::vardef;
/// The interface table, a crate of its own so that build.rs can read it.
pub use vshp_variables as variables;

use crate::plant::governor;
use crate::plant::pump::PUMP_MEANINGS;
use crate::plant::simulator::OUTPUT_RATE_STEP;
use crate::plant::system::{uses_waterway, FLOW, NX_MAX};
use crate::plant::{
    Inputs, OperatingMode, Outputs, PenstockModel, ShaftModel, Simulator, SpeedReference,
    TurbineModel,
};
use fmi2_export::model::{FmuModel, Phase, StepStatus};
use values::{
    is_derivative, is_extra_output, is_output, is_state_or_derivative, output_of, state_index, var,
    Ramps, Values,
};
use variables::{Var, VARIABLES};

const _: () = assert!(variables::TANH_ORDER_MAX == crate::plant::TANH_ORDER_MAX);
const _: () = assert!(variables::EVENT_INDICATORS == crate::plant::simulator::SWITCHING_FUNCTIONS);
// The derivative variables follow the plant's state vector one to one.
const _: () = assert!(
    Var::der_x_pd_18 as usize + 1 - Var::der_omega as usize == crate::plant::system::NX_MAX
);

const N: usize = VARIABLES.len();

/// Default relative tolerance when the host gives none (docs/model.md §7).
const DEFAULT_TOLERANCE: f64 = 1e-6;

/// Tighter tolerances are raised to this one (about 50 machine epsilons):
/// the integrator cannot meet them, and its steps would shrink towards
/// rounding, making every run crawl.
const MIN_TOLERANCE: f64 = 1e-14;

/// The inputs, in the order of `Ramps`.
const INPUTS: [Var; 3] = [Var::P_g, Var::omega_ref, Var::omega_shaft];

#[derive(Clone, Debug)]
pub struct Hydro {
    values: Values,
    tolerance: f64,
    start_time: f64,
    /// After initialisation, the running plant; before it, a preview at the
    /// current values for outputs asked in initialisation mode.
    sim: Option<Simulator>,
    /// Outputs at the current time and inputs, until something changes.
    cache: Option<Outputs>,
    ramps: Ramps,
    /// Model Exchange: the travelling wave runs as the lumped tanh of the
    /// highest order (D16 in docs/model.md).
    model_exchange: bool,
    /// By value reference: set by the host since instantiation (for the
    /// warnings about parameters the chosen models ignore).
    set_by_host: [bool; N],
}

/// The finite-state stand-in for the travelling wave in Model Exchange.
const ME_WAVE: PenstockModel = PenstockModel::LumpedTanh(crate::plant::TANH_ORDER_MAX);

impl FmuModel for Hydro {
    const VARIABLES: &'static [vardef::VarDef] = VARIABLES;
    const GUID: &'static str = env!("VSHP_GUID");
    const CAN_INTERPOLATE_INPUTS: bool = true;
    const MODEL_EXCHANGE: bool = true;
    const DIRECTIONAL_DERIVATIVES: bool = true;
    const MAX_OUTPUT_DERIVATIVE_ORDER: i32 = 1;
    const STATE_MAGIC: [u8; 8] = *b"VSHPSTAT";
    /// 2: the model bytes may carry more of the model's state; 3: the
    /// parameters opening_qs and rk4_step, and a wave history read by another
    /// interpolation; 4: the parameter R_p and the droop's load reference g_0;
    /// 5: pump mode's parameters.
    const STATE_VERSION: u32 = 5;

    fn new() -> Self {
        let mut values = Values([0.0; N]);
        for (v, d) in values.0.iter_mut().zip(VARIABLES) {
            *v = d.start.unwrap_or(0.0);
        }
        Hydro {
            values,
            tolerance: DEFAULT_TOLERANCE,
            start_time: 0.0,
            sim: None,
            cache: None,
            ramps: Ramps::default(),
            model_exchange: false,
            set_by_host: [false; N],
        }
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        let v = var(vr);
        let p = self.values.parameters();
        Ok(match v {
            Var::Z_0 => p.Z_0(),
            Var::P_R => p.P_R(),
            Var::eta_R => p.eta_R(),
            v if is_extra_output(v) => self.extra_output(v, &[0.0; NX_MAX], Inputs::ZERO)?[0],
            v if is_output(v) => output_of(&self.outputs()?, v),
            Var::P_g | Var::omega_ref | Var::omega_shaft => {
                let i = INPUTS.iter().position(|&u| u == v).expect("an input");
                self.input_at(i, self.now())
            }
            v if is_state_or_derivative(v) => self.state_value(v)?,
            v => self.v(v),
        })
    }

    fn set_real(&mut self, vr: u32, value: f64, phase: Phase) -> Result<(), String> {
        let v = var(vr);
        let mut next = self.values;
        next.0[v as usize] = value;
        let mut ramps = self.ramps;
        if let Some(i) = INPUTS.iter().position(|&u| u == v) {
            // A new value starts a new input: held until told otherwise.
            ramps.rate[i] = 0.0;
            ramps.anchor[i] = self.now();
        }
        self.apply(next, ramps, phase)?;
        self.set_by_host[v as usize] = true;
        Ok(())
    }

    fn set_input_derivative(&mut self, vr: u32, rate: f64, phase: Phase) -> Result<(), String> {
        let v = var(vr);
        let i = INPUTS
            .iter()
            .position(|&u| u == v)
            .ok_or("not an input of this model")?;
        // Re-anchored at the current time on the current (possibly ramped) value.
        let t = self.now();
        let mut next = self.values;
        next.0[v as usize] = self.input_at(i, t);
        let mut ramps = self.ramps;
        ramps.rate[i] = rate;
        ramps.anchor[i] = t;
        self.apply(next, ramps, phase)
    }

    /// Central difference along the trajectory (states moved by their
    /// derivatives from the right-hand side, inputs along their ramps) with
    /// step OUTPUT_RATE_STEP: exact up to rounding for states and outputs
    /// linear in them, second-order accurate (~1e-12 relative) otherwise.
    fn get_output_derivative(&mut self, vr: u32) -> Result<f64, String> {
        let v = var(vr);
        if is_extra_output(v) {
            return Ok(self.extra_output(v, &[0.0; NX_MAX], Inputs::ZERO)?[2]);
        }
        self.outputs()?;
        let sim = self.sim.as_ref().expect("outputs() built it");
        let dt = OUTPUT_RATE_STEP;
        let (plus, minus) = (sim.outputs_along(dt), sim.outputs_along(-dt));
        if !is_output(v) {
            return Err("not an output of this model".into());
        }
        Ok((output_of(&plus, v) - output_of(&minus, v)) / (2.0 * dt))
    }

    fn get_integer(&mut self, vr: u32) -> Result<i32, String> {
        Ok(self.v(var(vr)) as i32)
    }

    fn set_integer(&mut self, vr: u32, value: i32, phase: Phase) -> Result<(), String> {
        self.set_real(vr, f64::from(value), phase)
    }

    fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64) {
        self.tolerance = tolerance
            .filter(|t| *t > 0.0 && t.is_finite())
            .map_or(DEFAULT_TOLERANCE, |t| t.max(MIN_TOLERANCE));
        self.start_time = start_time;
        self.sim = None;
        self.cache = None;
    }

    fn exit_initialization(&mut self, log: &mut dyn FnMut(&str)) -> Result<(), String> {
        // Input ramps set before now start at the start time.
        self.ramps.anchor = [self.start_time; 3];
        let sim = self.start()?;
        let s = sim.ode.s;
        if sim.ode.pumping() {
            let a = sim.algebraics();
            let (lo, hi) = sim.pump_limits();
            log(&format!(
                "pump mode: equilibrium at P_g = {}, omega = {}: q_p = {}, h = {}, eta_p = {}; \
                 steady absorbed power at h_0 = {} within [P_pump_min, P_pump_max] = [{lo}, {hi}]",
                sim.ode.inputs.P_g, a.omega, -a.q, a.h, a.eta_h, sim.ode.p.h_0
            ));
            self.sim = Some(sim);
            self.push_inputs();
            self.cache = None;
            return Ok(());
        }
        if s.shaft == ShaftModel::External && sim.ode.p.governor.T_d == 0.0 {
            log("external shaft with T_d = 0: the governor's derivative term is off (set T_d > 0 to filter the measured speed)");
        }
        if s.speed_reference == SpeedReference::BestEfficiency {
            let why = match s.turbine {
                TurbineModel::Euler => "the steady state's highest eta_h",
                TurbineModel::Ieee | TurbineModel::Hygov => {
                    "IEEE and Hygov lose efficiency as speed rises: the lower bound omega_best_min"
                }
                TurbineModel::Linearised => "the Linearised model's efficiency is flat: 1",
            };
            log(&format!(
                "speed_reference = 2: omega_best = {} at P_g = {} ({why})",
                sim.omega_best(),
                sim.ode.inputs.P_g
            ));
        }
        let a = sim.algebraics();
        log(&format!(
            "equilibrium at P_g = {}, omega = {}: g0 = {}, q = {}, h = {}",
            sim.ode.inputs.P_g, a.omega, a.g, a.q, a.h
        ));
        self.sim = Some(sim);
        self.push_inputs();
        self.cache = None;
        Ok(())
    }

    fn initialization_warnings(&self) -> Vec<String> {
        let s = self.values.structure(self.tolerance);
        let pumping = s.mode == OperatingMode::Pumping;
        let mut warnings = Vec::new();
        if pumping && self.set_by_host[Var::omega_ref as usize] {
            warnings.push(format!(
                "omega_ref = {} was set but has no effect with operating_mode = 2: in pump mode the \
                 converter sets the absorbed power and the speed settles where the pump absorbs it",
                self.v(Var::omega_ref)
            ));
        }
        let mode = if pumping { ", operating_mode = 2" } else { "" };
        warnings.extend(s.unused_parameters().into_iter().filter_map(|(name, why)| {
            let vr = VARIABLES.iter().position(|d| d.name == name)?;
            self.set_by_host[vr].then(|| {
                format!(
                    "{name} = {} was set but has no effect with turbine_model = {}, \
                         penstock_model = {}, shaft_model = {}{mode}: {why}",
                    self.values.0[vr],
                    self.v(Var::turbine_model),
                    self.v(Var::penstock_model),
                    self.v(Var::shaft_model)
                )
            })
        }));
        warnings
    }

    fn do_step(
        &mut self,
        t: f64,
        h: f64,
        _log: &mut dyn FnMut(&str),
    ) -> Result<StepStatus, String> {
        let Some(sim) = self.sim.as_ref() else {
            return Err("the plant is not initialised".into());
        };
        // A restored state whose plant time differs from the host's would
        // integrate backwards and break the wave history's time order.
        if (sim.time() - t).abs() > 1e-9 * t.abs().max(1.0) {
            return Err(format!(
                "the step starts at t = {t} s but the plant is at t = {} s (inconsistent restored state)",
                sim.time()
            ));
        }
        self.push_inputs();
        let sim = self.sim.as_mut().expect("checked above");
        self.cache = None;
        match sim.step_to(t + h) {
            Ok(()) => Ok(StepStatus::Ok),
            Err(e) => Ok(StepStatus::Discard {
                last_successful_time: e.t,
                message: e.message,
            }),
        }
    }

    fn prepare_model_exchange(&mut self, log: &mut dyn FnMut(&str)) -> Result<(), String> {
        self.model_exchange = true;
        let s = self.values.structure(self.tolerance);
        if s.speed_reference == SpeedReference::BestEfficiency
            && s.mode == OperatingMode::Generating
        {
            return Err(
                "Model Exchange needs speed_reference = 1 (the input omega_ref): \
                        the best-efficiency reference of speed_reference = 2 is advanced \
                        at communication points (Co-Simulation)"
                    .into(),
            );
        }
        if s.penstock == PenstockModel::TravellingWave && uses_waterway(s.turbine) {
            let PenstockModel::LumpedTanh(n) = ME_WAVE else {
                unreachable!("the stand-in is a lumped tanh")
            };
            log(&format!(
                "Model Exchange: the travelling-wave penstock (penstock_model = 2, a delay without \
                 a finite state) runs as the lumped tanh of order {n} ({} states, within 1 % of \
                 tanh(s*T_e) up to {:.2} Hz); Co-Simulation integrates the travelling wave itself",
                2 * n + 2,
                0.5 / self.v(Var::T_e)
            ));
        }
        Ok(())
    }

    fn set_time(&mut self, t: f64) {
        if let Some(sim) = self.sim.as_mut() {
            sim.set_time(t);
            self.cache = None;
        }
    }

    fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<(), String> {
        let sim = self.sim.as_ref().ok_or("the plant is not initialised")?;
        let active = sim.states();
        x.fill(0.0);
        x[..active.len()].copy_from_slice(active);
        Ok(())
    }

    /// 1 (per unit), except the flow behind the opening: near closure it is
    /// of the order of the opening and matters far below 1 (docs/model.md
    /// §4.5), so its nominal is the threshold a_qs, and a host that scales
    /// its absolute tolerance by the nominal (CVode in FMPy) integrates it
    /// as the FMU's own solver does.
    fn nominals(&self, x_nominal: &mut [f64]) {
        x_nominal.fill(1.0);
        if let Some(sim) = self.sim.as_ref().filter(|s| s.ode.orifice_flow()) {
            x_nominal[FLOW] = sim.ode.a_qs();
        }
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "state {} = {} is not finite",
                VARIABLES[Var::der_omega as usize + i]
                    .derivative_of
                    .unwrap_or("?"),
                x[i]
            ));
        }
        let sim = self.sim.as_mut().ok_or("the plant is not initialised")?;
        sim.set_states(x);
        self.cache = None;
        Ok(())
    }

    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), String> {
        let sim = self.sim.as_ref().ok_or("the plant is not initialised")?;
        dx.copy_from_slice(&sim.derivatives()[..dx.len()]);
        Ok(())
    }

    const EVENT_INDICATORS: usize = variables::EVENT_INDICATORS;

    fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<(), String> {
        let sim = self.sim.as_ref().ok_or("the plant is not initialised")?;
        z.copy_from_slice(&sim.switching_functions());
        Ok(())
    }

    fn event_indicator_meaning(&self, k: usize) -> Option<String> {
        let sim = self.sim.as_ref()?;
        let pump = k.checked_sub(governor::GUARDS);
        match pump {
            None => governor::meanings(sim.ode.windup)
                .get(k)
                .map(|m| m.to_string()),
            Some(j) => PUMP_MEANINGS.get(j).map(|m| m.to_string()),
        }
    }

    fn update_discrete_states(&mut self) -> Result<(), String> {
        let sim = self.sim.as_mut().ok_or("the plant is not initialised")?;
        sim.switch();
        self.cache = None;
        Ok(())
    }

    fn completed_integrator_step(&mut self) -> Result<Option<String>, String> {
        let sim = self.sim.as_ref().ok_or("the plant is not initialised")?;
        Ok(sim.invalidity())
    }

    fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        self.outputs()?;
        let sim = self.sim.as_ref().expect("outputs() built it");
        let mut dx = [0.0; NX_MAX];
        let mut du = [0.0; 3];
        for (&vr, &s) in knowns.iter().zip(seed) {
            let v = var(vr);
            if let Some(k) = state_index(v) {
                dx[k] += s;
            } else if let Some(i) = INPUTS.iter().position(|&u| u == v) {
                du[i] += s;
            } else {
                return Err(format!(
                    "known {} is neither a continuous state nor an input",
                    VARIABLES[vr as usize].name
                ));
            }
        }
        let du = Inputs {
            P_g: du[0],
            omega_ref: du[1],
            omega_shaft: du[2],
        };
        let (a, f) = sim.tangent(&dx, du);
        let o = Outputs::new(&sim.ode.p, sim.ode.s.mode, &a);
        for (&vr, o_i) in unknowns.iter().zip(out.iter_mut()) {
            let v = var(vr);
            *o_i = if is_extra_output(v) {
                self.extra_output(v, &dx, du)?[1]
            } else if is_derivative(v) {
                f[v as usize - Var::der_omega as usize].du
            } else if is_output(v) {
                output_of(&o, v).du
            } else if let Some(k) = state_index(v) {
                dx[k]
            } else {
                return Err(format!(
                    "unknown {} is neither a derivative, an output nor a state",
                    VARIABLES[vr as usize].name
                ));
            };
        }
        Ok(())
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        self.save(out);
    }

    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        Hydro::load(bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plant names the parameters it ignores; each must be a parameter
    /// of the table, or its warning would silently never be given.
    #[test]
    fn unused_parameters_are_parameters_of_the_table() {
        let mut names = 0;
        for turbine in 1..=4 {
            for penstock in 1..=3 {
                for shaft in 1..=2 {
                    let mut h = Hydro::new();
                    h.values.0[Var::turbine_model as usize] = f64::from(turbine);
                    h.values.0[Var::penstock_model as usize] = f64::from(penstock);
                    h.values.0[Var::shaft_model as usize] = f64::from(shaft);
                    for (name, _) in h.values.structure(1e-6).unused_parameters() {
                        let d = VARIABLES.iter().find(|d| d.name == name);
                        assert!(
                            d.is_some_and(|d| d.causality == vardef::Causality::Parameter),
                            "{name} is not a parameter of the table"
                        );
                        names += 1;
                    }
                }
            }
        }
        assert!(names > 0);
    }

    /// The table's default threshold (a literal: build.rs reads the table
    /// without the plant) is the plant's.
    #[test]
    fn default_opening_qs_is_the_plants() {
        let h = Hydro::new();
        assert_eq!(
            h.values.structure(1e-6).opening_qs,
            crate::plant::turbine::OPENING_QS
        );
    }
}
