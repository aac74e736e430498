//! The converter's controls (docs/model.md §13), knowing nothing of FMI:
//!
//! ```text
//! T_f * df_m/dt = f_grid - f_m
//! P*  = P_ref + K_f*dz(1 - f_grid) - 2*H_v*df_m/dt
//! P_lim = min(P_max, P_guard(omega)),  P_guard = P_max*clamp((omega - omega_trip)/(omega_guard - omega_trip), 0, 1)
//! T_p * dP_g/dt = min(max(P*, P_min), P_lim) - P_g,   |dP_g/dt| <= P_rate
//! ```
//!
//! The guard is a protection, so it wins over `P_min`: below `omega_trip` the
//! converter draws nothing. The dead band is continuous (the droop starts from
//! zero at the band's edge), so the set-point never jumps with the frequency.

use vshp::numerics::dopri5::Dopri5;
use vshp::numerics::{DenseOutput, Flow, Integrator, OdeSystem, Outcome};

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
}

/// The inputs at one instant, and their rates of change (first-order hold).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct Inputs {
    pub f_grid: f64,
    pub P_ref: f64,
    pub omega: f64,
}

impl Inputs {
    /// `self` moved along `rate` by `dt`.
    pub fn along(&self, rate: &Inputs, dt: f64) -> Inputs {
        Inputs {
            f_grid: self.f_grid + rate.f_grid * dt,
            P_ref: self.P_ref + rate.P_ref * dt,
            omega: self.omega + rate.omega * dt,
        }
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
    /// Set-point before the limits.
    pub P_star: f64,
    /// Upper limit `min(P_max, P_guard(omega))`.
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
    /// linearly to zero at `omega_trip`; `omega_trip = 0` turns it off.
    pub fn p_guard(&self, omega: f64) -> f64 {
        if self.omega_trip == 0.0 {
            return self.P_max;
        }
        let s = (omega - self.omega_trip) / (self.omega_guard - self.omega_trip);
        self.P_max * s.clamp(0.0, 1.0)
    }

    pub fn signals(&self, u: &Inputs, x: &[f64; NX]) -> Signals {
        let df_m = (u.f_grid - x[F_M]) / self.T_f;
        let p_droop = self.K_f * self.dead_band(1.0 - u.f_grid);
        let p_inertia = -2.0 * self.H_v * df_m;
        let p_star = u.P_ref + p_droop + p_inertia;
        let p_lim = self.P_max.min(self.p_guard(u.omega));
        let p_target = p_star.max(self.P_min).min(p_lim);
        let dp_g = ((p_target - x[P_G]) / self.T_p).clamp(-self.P_rate, self.P_rate);
        Signals {
            P_droop: p_droop,
            P_inertia: p_inertia,
            P_star: p_star,
            P_lim: p_lim,
            P_target: p_target,
            dP_g: dp_g,
            df_m,
        }
    }

    /// The steady state at held inputs: filter settled, power at its target.
    pub fn equilibrium(&self, u: &Inputs) -> [f64; NX] {
        let mut x = [u.f_grid, 0.0];
        x[P_G] = self.signals(u, &x).P_target;
        x
    }
}

/// The controls over a communication step, inputs on their ramps from `t0`.
struct Ode<'a> {
    p: &'a Params,
    u0: Inputs,
    rate: Inputs,
    t0: f64,
}

impl OdeSystem for Ode<'_> {
    fn dim(&self) -> usize {
        NX
    }
    fn rhs(&self, t: f64, x: &[f64], dxdt: &mut [f64]) {
        let u = self.u0.along(&self.rate, t - self.t0);
        let s = self.p.signals(&u, &[x[F_M], x[P_G]]);
        dxdt[F_M] = s.df_m;
        dxdt[P_G] = s.dP_g;
    }
    fn accept(&mut self, _step: &dyn DenseOutput) -> Flow {
        Flow::Continue
    }
}

/// Advances `x` from `t0` (inputs `u0` there, changing at `rate`) to `t1`
/// with Dormand-Prince 5(4) at relative and absolute tolerance `tol`; the
/// clamps are kinks that the step-size control resolves. `h_next` carries the
/// step proposal from one call to the next.
#[allow(clippy::too_many_arguments)] // one integration, its data named
pub fn advance(
    p: &Params,
    u0: Inputs,
    rate: Inputs,
    t0: f64,
    t1: f64,
    x: &mut [f64; NX],
    tol: f64,
    h_next: &mut f64,
) -> Result<(), String> {
    // The filter sets the time scale: a step of T_f/2 never misses it.
    let mut solver = Dopri5::new(NX, tol, tol, 0.5 * p.T_f.min(p.T_p));
    solver.set_h_next(*h_next);
    let mut ode = Ode { p, u0, rate, t0 };
    let outcome = solver.advance(&mut ode, t0, x, t1);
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
        }
    }

    fn run(p: &Params, u: Inputs, rate: Inputs, x: &mut [f64; NX], t_end: f64) {
        let mut h = 0.0;
        let dt = 0.02;
        let n = (t_end / dt).round() as usize;
        for k in 0..n {
            let t = k as f64 * dt;
            let uk = u.along(&rate, t);
            advance(p, uk, rate, t, t + dt, x, 1e-10, &mut h).unwrap();
        }
    }

    #[test]
    fn droop_settles_at_k_f_times_the_deviation_beyond_the_band() {
        let p = Params {
            dz: 0.001,
            ..defaults()
        };
        let u0 = Inputs {
            f_grid: 1.0,
            P_ref: 0.5,
            omega: 1.0,
        };
        let mut x = p.equilibrium(&u0);
        assert_eq!(x[P_G], 0.5);
        let u = Inputs {
            f_grid: 0.996,
            ..u0
        };
        run(&p, u, Inputs::default(), &mut x, 5.0);
        // 20 * (0.004 - 0.001) = 0.06
        assert!((x[P_G] - 0.56).abs() < 1e-9, "{}", x[P_G]);
    }

    #[test]
    fn ramp_limit_bounds_the_slope_and_the_lag_ends_on_target() {
        let p = defaults();
        let u0 = Inputs {
            f_grid: 1.0,
            P_ref: 0.2,
            omega: 1.0,
        };
        let mut x = p.equilibrium(&u0);
        let u = Inputs { P_ref: 0.9, ..u0 };
        // The lag's initial slope (0.9 - 0.2)/0.1 = 7 pu/s is cut to 1 pu/s.
        run(&p, u, Inputs::default(), &mut x, 0.2);
        assert!((x[P_G] - 0.4).abs() < 1e-9, "{}", x[P_G]);
        run(&p, u, Inputs::default(), &mut x, 3.0);
        assert!((x[P_G] - 0.9).abs() < 1e-9);
    }

    #[test]
    fn guard_follows_its_formula_and_wins_over_p_min() {
        let p = Params {
            P_min: 0.1,
            ..defaults()
        };
        assert_eq!(p.p_guard(0.95), 1.1);
        assert!((p.p_guard(0.85) - 0.55).abs() < 1e-15);
        assert_eq!(p.p_guard(0.7), 0.0);
        let u = Inputs {
            f_grid: 1.0,
            P_ref: 0.9,
            omega: 0.7,
        };
        assert_eq!(p.equilibrium(&u)[P_G], 0.0);
        let off = Params {
            omega_trip: 0.0,
            ..p
        };
        assert_eq!(off.p_guard(0.3), 1.1);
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
}
