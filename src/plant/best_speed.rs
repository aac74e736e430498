//! The speed of best efficiency (docs/model.md §12): at power P, the speed in
//! [omega_best_min, omega_best_max] whose steady state delivering P_m = P
//! (waterway at steady flow, so the head carries the steady losses) has the
//! highest hydraulic efficiency eta_h. Only the Euler turbine has such a
//! maximum; IEEE and Hygov lose efficiency as speed rises (the lower bound is
//! best) and the Linearised model has none (1 is used).
//!
//! The search is exact to 1e-10 in speed and takes about 40 us, so it is
//! run for every new power rather than interpolated from a table.

use super::equilibrium::steady_point;
use super::system::PlantOde;
use super::TurbineModel;
use crate::numerics::roots::{brent, maximise};

/// Speeds sampled to bracket the maximum before the golden-section search.
const SCAN: usize = 40;
/// Width of the final bracket of the golden-section search.
const SPEED_TOL: f64 = 1e-10;
/// Power step of the central difference that gives d omega_best/dP.
const SLOPE_STEP: f64 = 1e-5;

/// eta_h of the Euler steady state that delivers `P` at `omega`, or None if
/// no opening in [g_min, g_max] does.
pub fn steady_efficiency(ode: &PlantOde, P: f64, omega: f64) -> Option<f64> {
    let gp = &ode.p.governor;
    let g = brent(
        |g| steady_point(ode, g, omega).P_m - P,
        gp.g_min,
        gp.g_max,
        0.0,
        200,
    )?;
    Some(steady_point(ode, g, omega).eta_h)
}

/// The Euler turbine's speed of best efficiency at `P`. Where no speed of the
/// range reaches `P`, the speed of the largest steady power (at g_max).
pub fn search(ode: &PlantOde, P: f64) -> f64 {
    let (lo, hi) = (ode.p.omega_best_min, ode.p.omega_best_max);
    let eta = |w: f64| steady_efficiency(ode, P, w).unwrap_or(f64::NEG_INFINITY);
    maximise(eta, lo, hi, SCAN, SPEED_TOL).unwrap_or_else(|| {
        let g_max = ode.p.governor.g_max;
        maximise(|w| steady_point(ode, g_max, w).P_m, lo, hi, SCAN, SPEED_TOL).unwrap_or(lo)
    })
}

/// omega_best(P) for the plant's turbine model.
pub fn omega_best(ode: &PlantOde, P: f64) -> f64 {
    let p = &ode.p;
    match ode.s.turbine {
        TurbineModel::Euler => search(ode, P),
        TurbineModel::Ieee | TurbineModel::Hygov => p.omega_best_min,
        TurbineModel::Linearised => 1f64.clamp(p.omega_best_min, p.omega_best_max),
    }
}

/// d omega_best/dP by a central difference (about 1e-5 relative).
pub fn slope(ode: &PlantOde, P: f64) -> f64 {
    let h = SLOPE_STEP;
    (omega_best(ode, P + h) - omega_best(ode, P - h)) / (2.0 * h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{Inputs, Parameters, Structure};

    fn euler(h_0: f64) -> PlantOde {
        let p = Parameters {
            h_0,
            ..Parameters::default()
        };
        let s = Structure::default();
        let physics = s.physics(&p);
        PlantOde::new(p, physics, Inputs::default(), s.step_bound())
    }

    #[test]
    fn best_speed_is_an_efficiency_maximum() {
        let ode = euler(0.8);
        for P in [0.3, 0.5, 0.7] {
            let w = search(&ode, P);
            let best = steady_efficiency(&ode, P, w).unwrap();
            for dw in [-0.02, -1e-4, 1e-4, 0.02] {
                assert!(steady_efficiency(&ode, P, w + dw).unwrap() < best);
            }
        }
    }

    #[test]
    fn unreachable_power_gives_the_speed_of_largest_power() {
        let ode = euler(0.8);
        let w = search(&ode, 2.0);
        let P_top = |w: f64| steady_point(&ode, 1.0, w).P_m;
        assert!(P_top(w) >= P_top(w + 1e-4) && P_top(w) >= P_top(w - 1e-4));
        assert!(P_top(w) < 2.0);
    }

    #[test]
    fn models_without_a_maximum_use_the_bound() {
        let mut ode = euler(1.0);
        ode.s.turbine = TurbineModel::Ieee;
        assert_eq!(omega_best(&ode, 0.5), 0.8);
        ode.s.turbine = TurbineModel::Linearised;
        assert_eq!(omega_best(&ode, 0.5), 1.0);
        assert_eq!(slope(&ode, 0.5), 0.0);
    }
}
