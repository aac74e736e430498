//! Shared set-up of the benchmarks: scenario S2 of docs/model.md §11
//! (P_g 0.9 -> 0.3 at t = 5 s, omega_ref = 1, 300 s) at the Rust level.
#![allow(dead_code, non_snake_case)]

pub mod host;

use std::cell::Cell;

use numerics::{DenseOutput, Flow, OdeSystem};
use vshp::plant::{
    Inputs, Parameters, PenstockModel, PlantOde, Simulator, SolverChoice, Structure, TurbineModel,
};

pub const S2_P0: f64 = 0.9;
pub const S2_P1: f64 = 0.3;
pub const S2_T_STEP: f64 = 5.0;
pub const S2_T_END: f64 = 300.0;
/// The FMU's default internal step bound / RK4 step (s).
pub const MAX_STEP: f64 = 0.005;
/// The FMU's default tolerance.
pub const TOL: f64 = 1e-6;

pub const TURBINES: [(TurbineModel, &str); 4] = [
    (TurbineModel::Euler, "euler"),
    (TurbineModel::Ieee, "ieee"),
    (TurbineModel::Hygov, "hygov"),
    (TurbineModel::Linearised, "linearised"),
];

pub const PENSTOCKS: [(PenstockModel, &str); 3] = [
    (PenstockModel::Rigid, "rigid"),
    (PenstockModel::TravellingWave, "wave"),
    (PenstockModel::LumpedTanh(1), "tanh1"),
];

pub fn structure(
    turbine: TurbineModel,
    penstock: PenstockModel,
    solver: SolverChoice,
) -> Structure {
    Structure {
        turbine,
        penstock,
        solver,
        max_step: MAX_STEP,
        ..Structure::default()
    }
}

/// A plant in equilibrium at P_g = 0.9 that received the S2 load step at
/// t = 5 s and has run on to `t`: mid-transient (the governor and the
/// waterway are moving).
pub fn s2_at(s: Structure, t: f64) -> Simulator {
    let inputs = Inputs {
        P_g: S2_P0,
        omega_ref: 1.0,
        omega_shaft: 1.0,
    };
    let mut sim = Simulator::new(Parameters::default(), s, inputs, 0.0).expect("S2 start");
    sim.step_to(S2_T_STEP).expect("S2 to the step");
    sim.set_inputs(Inputs {
        P_g: S2_P1,
        ..inputs
    });
    if t > S2_T_STEP {
        sim.step_to(t).expect("S2 after the step");
    }
    sim
}

/// The plant ODE with counters of accepted steps and RHS evaluations.
pub struct Counted {
    pub ode: PlantOde,
    pub steps: u64,
    pub rhs_calls: Cell<u64>,
}

impl Counted {
    pub fn new(ode: PlantOde) -> Self {
        Counted {
            ode,
            steps: 0,
            rhs_calls: Cell::new(0),
        }
    }
}

impl OdeSystem for Counted {
    fn dim(&self) -> usize {
        self.ode.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        self.rhs_calls.set(self.rhs_calls.get() + 1);
        self.ode.rhs(t, x, dxdt)
    }
    fn max_step(&self, t: f64) -> f64 {
        self.ode.max_step(t)
    }
    fn accept(&mut self, step: &dyn DenseOutput) -> Flow {
        self.steps += 1;
        self.ode.accept(step)
    }
}
