//! Linear stability of an explicit step: whether the fixed step of RK4 keeps
//! every decaying mode of a linearisation decaying.

use super::OdeSystem;
use nalgebra::{Complex, DMatrix};

/// Jacobian df/dx at (t, x) by central differences.
pub fn jacobian<S: OdeSystem>(sys: &S, t: f64, x: &[f64]) -> DMatrix<f64> {
    let n = x.len();
    let mut jac = DMatrix::zeros(n, n);
    let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        let dx = 1e-7 * x[j].abs().max(1e-3);
        xp[j] = x[j] + dx;
        xm[j] = x[j] - dx;
        sys.rhs(t, &xp, &mut fp);
        sys.rhs(t, &xm, &mut fm);
        for i in 0..n {
            jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * dx);
        }
        xp[j] = x[j];
        xm[j] = x[j];
    }
    jac
}

/// Stability function of classical RK4, R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24.
fn rk4_amplification(z: Complex<f64>) -> f64 {
    (Complex::new(1.0, 0.0) + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)))).norm()
}

/// A decaying mode that RK4 at step `h` would make grow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnstableMode {
    pub lambda: Complex<f64>,
    /// Largest step at which RK4 keeps every decaying mode decaying.
    pub h_stable: f64,
}

/// The worst mode of `jac` with Re(lambda) < 0 that RK4 with step `h`
/// amplifies, if any. Modes that grow anyway are the system's own business.
pub fn rk4_unstable_mode(jac: &DMatrix<f64>, h: f64) -> Option<UnstableMode> {
    let stable_at = |lambda: Complex<f64>, h: f64| rk4_amplification(lambda * h) <= 1.0 + 1e-12;
    let mut worst: Option<UnstableMode> = None;
    for lambda in jac.complex_eigenvalues().iter().copied() {
        if lambda.re >= 0.0 || stable_at(lambda, h) {
            continue;
        }
        // Every decaying mode is stable for small enough steps: bisect.
        let (mut lo, mut hi) = (0.0, h);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if stable_at(lambda, mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        if worst.is_none_or(|w| lo < w.h_stable) {
            worst = Some(UnstableMode {
                lambda,
                h_stable: lo,
            });
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn real_axis_limit_of_rk4() {
        // RK4's stability interval on the negative real axis ends at -2.785.
        let jac = DMatrix::from_row_slice(1, 1, &[-100.0]);
        assert!(rk4_unstable_mode(&jac, 0.027).is_none());
        let m = rk4_unstable_mode(&jac, 0.03).expect("unstable at h*lambda = -3");
        assert!((m.h_stable * 100.0 - 2.7853).abs() < 1e-3, "{}", m.h_stable);
    }

    #[test]
    fn oscillator_limit_and_growing_modes() {
        // Undamped oscillator w = 100: the imaginary-axis limit is 2*sqrt(2)
        // but RK4 is dissipative there, so only beyond it does it grow;
        // add a little damping to make the mode decaying.
        let jac = DMatrix::from_row_slice(2, 2, &[-1.0, 100.0, -100.0, -1.0]);
        assert!(rk4_unstable_mode(&jac, 0.02).is_none());
        assert!(rk4_unstable_mode(&jac, 0.03).is_some());
        // A growing mode is not reported.
        let jac = DMatrix::from_row_slice(1, 1, &[5.0]);
        assert!(rk4_unstable_mode(&jac, 1.0).is_none());
    }
}
