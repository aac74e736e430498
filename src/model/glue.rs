//! The running plant behind the values: built from them, fed their inputs on
//! their ramps, and read for outputs, states and the outputs outside the
//! plant's `Outputs`.

use super::values::{is_derivative, Ramps, Values};
use super::variables::Var;
use super::{Hydro, INPUTS, ME_WAVE};
use crate::plant::system::{FLOW, NX_MAX, OMEGA, PD, X_D, X_I};
use crate::plant::{
    Inputs, Outputs, PenstockModel, ShaftModel, Simulator, SpeedReference, Structure,
};
use fmi2_export::model::Phase;

impl Hydro {
    pub(super) fn v(&self, v: Var) -> f64 {
        self.values.v(v)
    }

    /// The FMU's time: the plant's once it runs, else the start time.
    pub(super) fn now(&self) -> f64 {
        self.sim.as_ref().map_or(self.start_time, Simulator::time)
    }

    /// Input `i` of INPUTS at time `t` on its ramp.
    pub(super) fn input_at(&self, i: usize, t: f64) -> f64 {
        let r = &self.ramps;
        self.v(INPUTS[i]) + r.rate[i] * (t - r.anchor[i])
    }

    /// Gives the plant its inputs (values at its current time and rates).
    pub(super) fn push_inputs(&mut self) {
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
    pub(super) fn structure(&self) -> Structure {
        let mut s = self.values.structure(self.tolerance);
        if self.model_exchange && s.penstock == PenstockModel::TravellingWave {
            s.penstock = ME_WAVE;
        }
        s
    }

    /// The plant at the current values, started in equilibrium.
    pub(super) fn start(&self) -> Result<Simulator, String> {
        let vals = &self.values;
        Simulator::new(
            vals.parameters(),
            self.structure(),
            vals.inputs(),
            self.start_time,
        )
    }

    pub(super) fn outputs(&mut self) -> Result<Outputs, String> {
        if self.sim.is_none() {
            self.sim = Some(self.start()?);
        }
        let sim = self.sim.as_ref().expect("just set");
        Ok(*self.cache.get_or_insert_with(|| sim.outputs()))
    }

    /// A state not among the outputs, or a state derivative (value
    /// references in the plant's state order from `der_omega` on).
    pub(super) fn state_value(&mut self, v: Var) -> Result<f64, String> {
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

    /// omega_best, omega_set, P_avail, P_pump_min or P_pump_max (`v`): its value, its directional
    /// derivative along the state change `dx` and input change `du`, and its
    /// time derivative.
    pub(super) fn extra_output(
        &mut self,
        v: Var,
        dx: &[f64; NX_MAX],
        du: Inputs,
    ) -> Result<[f64; 3], String> {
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
            // Functions of the parameters alone (h_0 among them).
            Var::P_pump_min => [sim.pump_limits().0, 0.0, 0.0],
            Var::P_pump_max => [sim.pump_limits().1, 0.0, 0.0],
            _ => {
                let (w, rate) = sim.omega_set();
                // The input moves it only where the governor follows the input.
                let own = sim.ode.s.speed_reference == SpeedReference::BestEfficiency;
                let follows = !own && !sim.ode.pumping();
                [w, if follows { du.omega_ref } else { 0.0 }, rate]
            }
        })
    }

    /// Puts the changed values into the plant, or refuses them unchanged.
    pub(super) fn apply(&mut self, next: Values, ramps: Ramps, phase: Phase) -> Result<(), String> {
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
