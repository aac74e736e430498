//! The right-hand side (docs/model.md §3-§6), in the order the equations
//! read each other: the waterway at the turbine's inlet, the one turbine
//! model's hydraulics, the waterway's ends at the turbine's flow, then
//! shaft and governor, and the derivatives from all of them.
#![allow(non_snake_case)]

use super::{Algebraics, PlantOde, FLOW, G, OMEGA, PD, Q_HR, X_D, X_I, X_ST};
use crate::numerics::dual::Real;
use crate::plant::governor::{derivative_filter, governor, GovernorOut};
use crate::plant::penstock::{Inlet, LowerEnd, LumpedTanh, PD_STATES_MAX};
use crate::plant::turbine::{hygov, ieee, linearised, Hydraulics, Instant};
use crate::plant::waterway::{dq_hr_dt, dx_st_dt};
use crate::plant::{shaft, Inputs, PenstockModel, ShaftModel, TurbineModel};

/// The waterway's side of the turbine's flow (§3): penstock inflow, the
/// junction and the waves leaving.
#[derive(Clone, Copy, Debug, Default)]
struct Ends<R> {
    q_in: R,
    h_j: R,
    x_st: R,
    q_hr: R,
    W_plus: R,
    W_minus: R,
}

/// Shaft and governor at one instant (§5, §6).
struct Control<R> {
    domega_dt: R,
    /// The speed's derivative as the governor's D term sees it, and whether
    /// it is the filter's (T_d > 0) rather than the shaft's own.
    w_dot: R,
    filtered: bool,
    gov: GovernorOut<R>,
}

impl PlantOde {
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
        let omega = if self.s.shaft == ShaftModel::Internal {
            x[OMEGA]
        } else {
            inputs.omega_shaft
        };
        let g = x[G].max(R::cst(0.0));
        let arriving = self.arriving_waves(t);
        let at = Instant {
            g,
            omega,
            flow: x[FLOW],
        };
        let (hyd, inlet) = self.hydraulics(x, at, arriving[0]);
        let mut d_pd = [R::cst(0.0); PD_STATES_MAX];
        let ends = self.ends(inlet, x, hyd.q, arriving, &mut d_pd);
        let control = self.control(x, inputs, omega, hyd.P_m);
        let a = Algebraics {
            omega,
            domega_dt: control.domega_dt,
            g,
            kappa: g / self.c.r,
            q: hyd.q,
            q_in: ends.q_in,
            q_hr: ends.q_hr,
            x_st: ends.x_st,
            h: hyd.h,
            h_j: ends.h_j,
            q_t: hyd.q_t,
            h_t: hyd.h_t,
            P_m: hyd.P_m,
            eta_h: hyd.eta_h,
            e: control.gov.e,
            u: control.gov.u,
            g_ref: control.gov.g_ref,
            W_plus: ends.W_plus,
            W_minus: ends.W_minus,
            h_0: R::cst(self.p.gross_head(self.s.turbine)),
        };
        if let Some(dx) = dx {
            self.derivatives(x, &a, &control, hyd.d_flow, &d_pd, dx);
        }
        a
    }

    /// [W+, W-] arriving at the ends, sent one travel time ago (zero
    /// without the travelling wave).
    fn arriving_waves<R: Real>(&self, t: f64) -> [R; 2] {
        if self.travelling_wave() {
            self.waves.eval(t - self.p.T_e).map(R::cst)
        } else {
            [R::cst(0.0); 2]
        }
    }

    /// The lumped tanh penstock, which `new` builds whenever it is chosen
    /// for a turbine on the waterway.
    fn lumped(&self) -> &LumpedTanh {
        self.tanh
            .as_ref()
            .expect("lumped tanh built with the structure")
    }

    /// The waterway at the turbine's inlet, for the turbines on it.
    fn inlet<R: Real>(&self, x: &[R], W_plus: R) -> Inlet<R> {
        let end = match self.s.penstock {
            PenstockModel::Rigid => LowerEnd::Rigid,
            PenstockModel::TravellingWave => LowerEnd::Wave { W_plus },
            PenstockModel::LumpedTanh(_) => LowerEnd::Lumped {
                Z_0_y: self.lumped().output(&x[PD..]) * self.Z_0,
            },
        };
        Inlet {
            f_p0: self.p.f_p0,
            f_p1: self.p.f_p1,
            Z_0: self.Z_0,
            x_st: x[X_ST],
            q_hr: x[Q_HR],
            end,
        }
    }

    /// The one dispatch on the turbine model, with the inlet it read
    /// (none for the models that carry their own water column).
    fn hydraulics<R: Real>(
        &self,
        x: &[R],
        at: Instant<R>,
        W_plus: R,
    ) -> (Hydraulics<R>, Option<Inlet<R>>) {
        let (p, c) = (&self.p, &self.c);
        if self.pumping() {
            let inlet = self.inlet(x, W_plus);
            return (p.pump.hydraulics(p, c, &inlet, at), Some(inlet));
        }
        match self.s.turbine {
            TurbineModel::Euler => {
                let inlet = self.inlet(x, W_plus);
                (self.euler.hydraulics(p, c, &inlet, at), Some(inlet))
            }
            TurbineModel::Ieee => {
                let inlet = self.inlet(x, W_plus);
                (ieee::hydraulics(p, c, &inlet, at), Some(inlet))
            }
            TurbineModel::Hygov => (hygov::hydraulics(p, c, at), None),
            TurbineModel::Linearised => (linearised::hydraulics(p, c, at), None),
        }
    }

    /// The waterway's ends at the turbine's flow q, and the lumped tanh's
    /// derivatives into `d_pd`.
    fn ends<R: Real>(
        &self,
        inlet: Option<Inlet<R>>,
        x: &[R],
        q: R,
        arriving: [R; 2],
        d_pd: &mut [R; PD_STATES_MAX],
    ) -> Ends<R> {
        let Some(inlet) = inlet else {
            // No tunnel or tank: the reservoir sits at the penstock inlet.
            let h_j = R::cst(self.p.gross_head(self.s.turbine));
            return Ends {
                q_in: q,
                h_j,
                x_st: h_j,
                q_hr: q,
                ..Default::default()
            };
        };
        let (x_st, q_hr) = (inlet.x_st, inlet.q_hr);
        let at_junction = |q_in: R| Ends {
            q_in,
            h_j: inlet.junction_head(q_in),
            x_st,
            q_hr,
            ..Default::default()
        };
        match inlet.end {
            LowerEnd::Rigid => at_junction(q),
            LowerEnd::Lumped { .. } => {
                self.lumped().derivatives(&x[PD..], q, d_pd);
                at_junction(q)
            }
            LowerEnd::Wave { .. } => {
                let (q_in, h_j, [W_plus, W_minus]) = self.wave_ends(x_st, q_hr, q, arriving);
                Ends {
                    q_in,
                    h_j,
                    x_st,
                    q_hr,
                    W_plus,
                    W_minus,
                }
            }
        }
    }

    /// The shaft's acceleration and the governor at turbine power P_m.
    fn control<R: Real>(&self, x: &[R], inputs: Inputs<R>, omega: R, P_m: R) -> Control<R> {
        let p = &self.p;
        let domega_dt = if self.s.shaft == ShaftModel::Internal {
            shaft::domega_dt(p.T_a, omega, P_m, inputs.P_g)
        } else {
            R::cst(0.0)
        };
        let gp = &p.governor;
        if self.pumping() {
            // The converter sets the absorbed power; the vanes stay put.
            let g = R::cst(p.pump.g_pump);
            return Control {
                domega_dt,
                w_dot: R::cst(0.0),
                filtered: false,
                gov: GovernorOut {
                    e: R::cst(0.0),
                    u: g,
                    g_ref: g,
                    dx_i_dt: R::cst(0.0),
                    dg_dt: R::cst(0.0),
                },
            };
        }
        let filtered = gp.T_d > 0.0;
        let w_dot = if filtered {
            derivative_filter(gp.T_d, omega, x[X_D])
        } else {
            domega_dt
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
        Control {
            domega_dt,
            w_dot,
            filtered,
            gov,
        }
    }

    /// dx/dt; the states a configuration does not use stay constant.
    fn derivatives<R: Real>(
        &self,
        x: &[R],
        a: &Algebraics<R>,
        control: &Control<R>,
        d_flow: R,
        d_pd: &[R; PD_STATES_MAX],
        dx: &mut [R],
    ) {
        let p = &self.p;
        let zero = R::cst(0.0);
        dx[OMEGA] = control.domega_dt;
        dx[X_I] = control.gov.dx_i_dt;
        dx[G] = control.gov.dg_dt;
        dx[X_D] = if control.filtered {
            control.w_dot
        } else {
            zero
        };
        let waterway = super::uses_waterway(self.s.turbine);
        dx[Q_HR] = if waterway {
            dq_hr_dt(p.T_w2, p.f_p2, p.h_0, x[Q_HR], a.h_j)
        } else {
            zero
        };
        dx[X_ST] = if waterway {
            dx_st_dt(p.C_s, x[Q_HR], a.q_in)
        } else {
            zero
        };
        dx[FLOW] = d_flow;
        let n_pd = dx.len() - PD;
        dx[PD..].copy_from_slice(&d_pd[..n_pd]);
    }
}
