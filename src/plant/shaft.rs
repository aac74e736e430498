//! Shaft (docs/model.md §5): power form of the swing equation.
#![allow(non_snake_case)]

use crate::numerics::dual::Real;

/// Below this speed the division by omega is held off; the speed band check
/// (omega_min) stops the simulation long before.
const OMEGA_FLOOR: f64 = 1e-6;

/// T_a*omega*domega/dt = P_m - P_g.
pub fn domega_dt<R: Real>(T_a: f64, omega: R, P_m: R, P_g: R) -> R {
    (P_m - P_g) / (omega.max(R::cst(OMEGA_FLOOR)) * T_a)
}

/// Torque from power, T_m = P_m/omega.
pub fn torque<R: Real>(P_m: R, omega: R) -> R {
    P_m / omega.max(R::cst(OMEGA_FLOOR))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinetic_energy_balance() {
        // d/dt (T_a*omega^2/2) = T_a*omega*domega/dt = P_m - P_g.
        let (T_a, omega) = (20.0, 0.9);
        let d = domega_dt(T_a, omega, 0.7, 0.5);
        assert!((T_a * omega * d - 0.2).abs() < 1e-15);
        assert!((torque(0.45, 0.9) - 0.5).abs() < 1e-15);
    }
}
