//! The glue between the interface table and the plant: maps value references
//! to parameters, inputs and outputs, and implements what the FMI layer needs.

pub use fmi2_export::vardef;
/// The interface table, a crate of its own so that build.rs can read it.
pub use vshp_variables as variables;

use crate::numerics::dual::Real;
use crate::plant::governor::{GovernorParams, Windup};
use crate::plant::simulator::{DynamicState, OUTPUT_RATE_STEP};
use crate::plant::system::NX_MAX;
use crate::plant::system::{uses_waterway, FLOW, OMEGA, PD, X_D, X_I};
use crate::plant::{
    Inputs, Outputs, Parameters, PenstockModel, ShaftModel, Simulator, SolverChoice,
    SpeedReference, Structure, TurbineModel,
};
use fmi2_export::codec::{Reader, Writer};
use fmi2_export::model::{FmuModel, Phase, StepStatus};
use variables::{Var, VARIABLES};

const _: () = assert!(variables::TANH_ORDER_MAX == crate::plant::TANH_ORDER_MAX);
const _: () = assert!(variables::EVENT_INDICATORS == crate::plant::governor::GUARDS);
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

/// Input derivatives set by fmi2SetRealInputDerivatives: input i is
/// `values[i] + rate[i]*(t - anchor[i])`; fmi2SetReal of an input resets its
/// rate to zero (the new value starts a new, held, input).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Ramps {
    rate: [f64; 3],
    anchor: [f64; 3],
}

/// Every parameter and input at its current value (integers exactly as f64),
/// indexed by value reference.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Values([f64; N]);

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

fn var(vr: u32) -> Var {
    // The layer only passes value references of the table.
    variables::VARS[vr as usize]
}

fn is_output(v: Var) -> bool {
    VARIABLES[v as usize].causality == vardef::Causality::Output
}

/// The derivative variables, in the plant's state order.
fn is_derivative(v: Var) -> bool {
    (Var::der_omega as usize..=Var::der_x_pd_18 as usize).contains(&(v as usize))
}

/// States not among the outputs, and the derivatives.
fn is_state_or_derivative(v: Var) -> bool {
    (Var::x_i as usize..=Var::der_x_pd_18 as usize).contains(&(v as usize))
}

/// Outputs outside the plant's `Outputs`: the speed reference's, and the
/// available power (searched over steady states, not read off the state).
fn is_extra_output(v: Var) -> bool {
    matches!(v, Var::omega_best | Var::omega_set | Var::P_avail)
}

/// The value of output `v` in `o`.
fn output_of<R: Real>(o: &Outputs<R>, v: Var) -> R {
    match v {
        Var::omega => o.omega,
        Var::speed_rpm => o.speed_rpm,
        Var::P_m => o.P_m,
        Var::P_m_MW => o.P_m_MW,
        Var::T_m => o.T_m,
        Var::q => o.q,
        Var::Q => o.Q,
        Var::h => o.h,
        Var::H => o.H,
        Var::h_j => o.h_j,
        Var::x_st => o.x_st,
        Var::q_hr => o.q_hr,
        Var::q_in => o.q_in,
        Var::q_t => o.q_t,
        Var::h_t => o.h_t,
        Var::g => o.g,
        Var::g_ref => o.g_ref,
        Var::kappa => o.kappa,
        Var::eta_h => o.eta_h,
        Var::eta_total => o.eta_total,
        _ => unreachable!("{v:?} is not an output"),
    }
}

/// Position of `v` in the continuous state vector, if it is a state: the
/// states are those the derivative variables name, in their order.
fn state_index(v: Var) -> Option<usize> {
    let name = VARIABLES[v as usize].name;
    VARIABLES[Var::der_omega as usize..=Var::der_x_pd_18 as usize]
        .iter()
        .position(|d| d.derivative_of == Some(name))
}

impl Values {
    fn v(&self, v: Var) -> f64 {
        self.0[v as usize]
    }

    fn parameters(&self) -> Parameters {
        Parameters {
            Q_R: self.v(Var::Q_R),
            H_R: self.v(Var::H_R),
            Q_Rt: self.v(Var::Q_Rt),
            H_Rt: self.v(Var::H_Rt),
            n_R: self.v(Var::n_R),
            rho: self.v(Var::rho),
            g_grav: self.v(Var::g_grav),
            T_w: self.v(Var::T_w),
            T_e: self.v(Var::T_e),
            f_p1: self.v(Var::f_p1),
            f_p0: self.v(Var::f_p0),
            C_s: self.v(Var::C_s),
            T_w2: self.v(Var::T_w2),
            f_p2: self.v(Var::f_p2),
            A_t: self.v(Var::A_t),
            q_nl: self.v(Var::q_nl),
            D_t: self.v(Var::D_t),
            psi: self.v(Var::psi),
            xi: self.v(Var::xi),
            alpha_1R: self.v(Var::alpha_1R),
            sigma: self.v(Var::sigma),
            T_wt: self.v(Var::T_wt),
            T_a: self.v(Var::T_a),
            omega_min: self.v(Var::omega_min),
            omega_max: self.v(Var::omega_max),
            governor: self.governor(),
            h_0: self.v(Var::h_0),
            omega_best_min: self.v(Var::omega_best_min),
            omega_best_max: self.v(Var::omega_best_max),
            omega_ref_rate: self.v(Var::omega_ref_rate),
        }
    }

    fn governor(&self) -> GovernorParams {
        GovernorParams {
            k_p: self.v(Var::k_p),
            k_i: self.v(Var::k_i),
            k_d: self.v(Var::k_d),
            T_G: self.v(Var::T_G),
            g_rate: self.v(Var::g_rate),
            g_min: self.v(Var::g_min),
            g_max: self.v(Var::g_max),
            T_d: self.v(Var::T_d),
            R_p: self.v(Var::R_p),
        }
    }

    fn structure(&self, tolerance: f64) -> Structure {
        // Codes are range-checked by the layer against the table.
        let code = |v: Var| self.v(v) as i32;
        Structure {
            turbine: match code(Var::turbine_model) {
                1 => TurbineModel::Euler,
                2 => TurbineModel::Ieee,
                3 => TurbineModel::Hygov,
                _ => TurbineModel::Linearised,
            },
            penstock: match code(Var::penstock_model) {
                1 => PenstockModel::Rigid,
                2 => PenstockModel::TravellingWave,
                _ => PenstockModel::LumpedTanh(code(Var::tanh_order) as usize),
            },
            shaft: match code(Var::shaft_model) {
                1 => ShaftModel::Internal,
                _ => ShaftModel::External,
            },
            speed_reference: match code(Var::speed_reference) {
                1 => SpeedReference::Input,
                _ => SpeedReference::BestEfficiency,
            },
            solver: match code(Var::solver) {
                1 => SolverChoice::Adaptive { tol: tolerance },
                _ => SolverChoice::Rk4,
            },
            max_step: self.v(Var::max_step),
            opening_qs: self.v(Var::opening_qs),
            rk4_step: self.v(Var::rk4_step),
        }
    }

    fn inputs(&self) -> Inputs {
        Inputs {
            P_g: self.v(Var::P_g),
            omega_ref: self.v(Var::omega_ref),
            omega_shaft: self.v(Var::omega_shaft),
        }
    }
}

impl Hydro {
    fn v(&self, v: Var) -> f64 {
        self.values.v(v)
    }

    /// The FMU's time: the plant's once it runs, else the start time.
    fn now(&self) -> f64 {
        self.sim.as_ref().map_or(self.start_time, Simulator::time)
    }

    /// Input `i` of INPUTS at time `t` on its ramp.
    fn input_at(&self, i: usize, t: f64) -> f64 {
        let r = &self.ramps;
        self.v(INPUTS[i]) + r.rate[i] * (t - r.anchor[i])
    }

    /// Gives the plant its inputs (values at its current time and rates).
    fn push_inputs(&mut self) {
        let t = self.now();
        let u = |i| self.input_at(i, t);
        let inputs = Inputs {
            P_g: u(0),
            omega_ref: u(1),
            omega_shaft: u(2),
        };
        let r = self.ramps.rate;
        let rates = Inputs {
            P_g: r[0],
            omega_ref: r[1],
            omega_shaft: r[2],
        };
        if let Some(sim) = self.sim.as_mut() {
            sim.set_input_ramp(inputs, rates);
        }
    }

    /// The structure the plant runs with: in Model Exchange the travelling
    /// wave (a delay, no finite state) becomes its lumped stand-in.
    fn structure(&self) -> Structure {
        let mut s = self.values.structure(self.tolerance);
        if self.model_exchange && s.penstock == PenstockModel::TravellingWave {
            s.penstock = ME_WAVE;
        }
        s
    }

    /// The plant at the current values, started in equilibrium.
    fn start(&self) -> Result<Simulator, String> {
        let vals = &self.values;
        Simulator::new(
            vals.parameters(),
            self.structure(),
            vals.inputs(),
            self.start_time,
        )
    }

    fn outputs(&mut self) -> Result<Outputs, String> {
        if self.sim.is_none() {
            self.sim = Some(self.start()?);
        }
        let sim = self.sim.as_ref().expect("just set");
        Ok(*self.cache.get_or_insert_with(|| sim.outputs()))
    }

    /// A state not among the outputs, or a state derivative (value
    /// references in the plant's state order from `der_omega` on).
    fn state_value(&mut self, v: Var) -> Result<f64, String> {
        self.outputs()?;
        let sim = self.sim.as_ref().expect("outputs() built it");
        if is_derivative(v) {
            let k = v as usize - Var::der_omega as usize;
            return Ok(sim.derivatives()[k]);
        }
        let x = sim.states();
        Ok(match v {
            Var::x_i => x[X_I],
            Var::x_d => x[X_D],
            Var::x_flow => x[FLOW],
            _ => {
                let k = v as usize - Var::x_pd_1 as usize;
                x.get(PD + k).copied().unwrap_or(0.0)
            }
        })
    }

    /// omega_best, omega_set or P_avail (`v`): its value, its directional
    /// derivative along the state change `dx` and input change `du`, and its
    /// time derivative.
    fn extra_output(&mut self, v: Var, dx: &[f64; NX_MAX], du: Inputs) -> Result<[f64; 3], String> {
        self.outputs()?;
        let sim = self.sim.as_ref().expect("outputs() built it");
        Ok(match v {
            Var::omega_best => {
                let w = sim.omega_best();
                let slope = if du.P_g != 0.0 || sim.ode.input_rates.P_g != 0.0 {
                    sim.omega_best_slope()
                } else {
                    0.0
                };
                [w, slope * du.P_g, slope * sim.ode.input_rates.P_g]
            }
            Var::P_avail => {
                // P_avail moves with the speed only (the head is a parameter).
                let (d_omega, rate) = match sim.ode.s.shaft {
                    ShaftModel::Internal => (dx[OMEGA], sim.derivatives()[OMEGA]),
                    ShaftModel::External => (du.omega_shaft, sim.ode.input_rates.omega_shaft),
                };
                let slope = if d_omega != 0.0 || rate != 0.0 {
                    sim.P_avail_slope()
                } else {
                    0.0
                };
                [sim.P_avail(), slope * d_omega, slope * rate]
            }
            _ => {
                let (w, rate) = sim.omega_set();
                let own = sim.ode.s.speed_reference == SpeedReference::BestEfficiency;
                [w, if own { 0.0 } else { du.omega_ref }, rate]
            }
        })
    }

    /// Puts the changed values into the plant, or refuses them unchanged.
    fn apply(&mut self, next: Values, ramps: Ramps, phase: Phase) -> Result<(), String> {
        match phase {
            Phase::Setup => {
                self.sim = None;
            }
            Phase::Stepping => {
                let sim = self.sim.as_mut().ok_or("the plant is not initialised")?;
                sim.set_tunables(next.parameters())?;
            }
        }
        self.values = next;
        self.ramps = ramps;
        self.push_inputs();
        self.cache = None;
        Ok(())
    }
}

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
    /// interpolation; 4: the parameter R_p and the droop's load reference g_0.
    const STATE_VERSION: u32 = 4;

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
        s.unused_parameters()
            .into_iter()
            .filter_map(|(name, why)| {
                let vr = VARIABLES.iter().position(|d| d.name == name)?;
                self.set_by_host[vr].then(|| {
                    format!(
                        "{name} = {} was set but has no effect with turbine_model = {}, \
                         penstock_model = {}, shaft_model = {}: {why}",
                        self.values.0[vr],
                        self.v(Var::turbine_model),
                        self.v(Var::penstock_model),
                        self.v(Var::shaft_model)
                    )
                })
            })
            .collect()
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
        if s.speed_reference == SpeedReference::BestEfficiency {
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
        let o = Outputs::new(&sim.ode.p, &a);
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
        let mut w = Writer(out);
        for v in self.values.0 {
            w.f64(v);
        }
        w.f64(self.tolerance);
        w.f64(self.start_time);
        w.u64(u64::from(self.model_exchange));
        match &self.sim {
            None => w.u64(0),
            Some(sim) => {
                let d = sim.save();
                w.u64(1);
                w.f64(d.t);
                w.f64(d.h_next);
                w.f64s(&d.x);
                w.u64(d.waves.len() as u64);
                for (t, [a, b]) in d.waves {
                    w.f64(t);
                    w.f64(a);
                    w.f64(b);
                }
                w.f64s(&d.wave_breaks);
                w.f64s(&d.pending_breaks);
                w.u64(d.windup.code());
                w.f64(d.switches_at.0);
                w.u64(u64::from(d.switches_at.1));
                w.f64(d.g_0);
                w.f64(d.omega_set);
            }
        }
        for x in self.ramps.rate.iter().chain(&self.ramps.anchor) {
            w.f64(*x);
        }
    }

    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        let mut r = Reader::new(bytes);
        let mut h = Hydro::new();
        for (v, d) in h.values.0.iter_mut().zip(VARIABLES) {
            *v = r.f64()?;
            let in_range = d.min.is_none_or(|m| *v >= m) && d.max.is_none_or(|m| *v <= m);
            if !v.is_finite() || !in_range {
                return Err(format!(
                    "serialized state holds {} = {v}, outside its range",
                    d.name
                ));
            }
        }
        h.tolerance = r.f64()?;
        if !(h.tolerance >= MIN_TOLERANCE && h.tolerance.is_finite()) {
            return Err(format!(
                "serialized state holds tolerance {:e}, outside [{MIN_TOLERANCE:e}, inf)",
                h.tolerance
            ));
        }
        h.start_time = r.f64()?;
        h.model_exchange = match r.u64()? {
            0 => false,
            1 => true,
            k => {
                return Err(format!(
                    "serialized state holds interface flag {k}, not 0 or 1"
                ))
            }
        };
        if r.u64()? == 1 {
            let t = r.f64()?;
            let h_next = r.f64()?;
            let x = r.f64s()?;
            let m = r.len(24)?;
            let waves = (0..m)
                .map(|_| Ok((r.f64()?, [r.f64()?, r.f64()?])))
                .collect::<Result<Vec<_>, String>>()?;
            let wave_breaks = r.f64s()?;
            let pending_breaks = r.f64s()?;
            let code = r.u64()?;
            let windup = Windup::from_code(code)
                .ok_or_else(|| format!("serialized state holds governor mode {code}, not 0..4"))?;
            let at = r.f64()?;
            let count = u32::try_from(r.u64()?)
                .map_err(|_| "serialized state holds a switch count beyond u32".to_string())?;
            let d = DynamicState {
                t,
                x,
                h_next,
                waves,
                wave_breaks,
                pending_breaks,
                windup,
                switches_at: (at, count),
                g_0: r.f64()?,
                omega_set: r.f64()?,
            };
            let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
            let times_ordered = |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]);
            let wave_times: Vec<f64> = d.waves.iter().map(|s| s.0).collect();
            if !(d.t.is_finite()
                && d.g_0.is_finite()
                && d.omega_set.is_finite()
                && finite(&d.x)
                && d.waves.iter().all(|(t, w)| t.is_finite() && finite(w))
                && [&wave_times, &d.wave_breaks, &d.pending_breaks]
                    .iter()
                    .all(|v| finite(v) && times_ordered(v)))
            {
                return Err("serialized state holds non-finite or unordered plant values".into());
            }
            let vals = &h.values;
            // The travelling wave's history ends where the plant is: it is
            // appended at every step (other penstocks keep only the start).
            let s = vals.structure(h.tolerance);
            let wave = s.penstock == PenstockModel::TravellingWave && uses_waterway(s.turbine);
            let newest = d.waves.last().map(|s| s.0).filter(|_| wave);
            let horizon = 2.0 * vals.v(Var::T_e);
            if newest.is_some_and(|tn| tn > d.t + 1e-9 * d.t.abs().max(1.0) || d.t - tn > horizon) {
                return Err(format!(
                    "serialized plant time {} s does not fit its wave history (newest sample at {} s)",
                    d.t,
                    newest.unwrap_or(f64::NAN)
                ));
            }
            h.sim = Some(Simulator::resume(
                vals.parameters(),
                h.structure(),
                vals.inputs(),
                &d,
            )?);
        }
        for x in h.ramps.rate.iter_mut().chain(h.ramps.anchor.iter_mut()) {
            *x = r.f64()?;
            if !x.is_finite() {
                return Err("serialized state holds a non-finite input derivative".into());
            }
        }
        r.finish()?;
        // Each finite on its own, a value and a ramp can still overflow.
        let t = h.now();
        if let Some(i) = (0..INPUTS.len()).find(|&i| !h.input_at(i, t).is_finite()) {
            return Err(format!(
                "serialized state gives input {} = {} at t = {t} s on its ramp: not finite",
                VARIABLES[INPUTS[i] as usize].name,
                h.input_at(i, t)
            ));
        }
        h.push_inputs();
        // Finite but absurd values (a flow of 1e190, a far input ramp) would
        // put NaN into the outputs: not a state this plant can be in.
        if let Some(sim) = &h.sim {
            let o = sim.outputs();
            let outputs_finite = VARIABLES
                .iter()
                .zip(variables::VARS)
                .filter(|(d, v)| d.causality == vardef::Causality::Output && !is_extra_output(**v))
                .all(|(_, &v)| output_of(&o, v).is_finite());
            if !outputs_finite || sim.derivatives().iter().any(|x| !x.is_finite()) {
                return Err(
                    "serialized state gives non-finite outputs or derivatives: not a state of this plant"
                        .into(),
                );
            }
        }
        Ok(h)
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
