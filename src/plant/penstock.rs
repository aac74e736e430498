//! Penstock variants (docs/model.md §3): rigid column, exact travelling
//! wave, and the lumped tanh approximation of the paper (docs/model.md §3.2).
#![allow(non_snake_case)]

use super::waterway::junction_head;
use super::TANH_ORDER_MAX;
use crate::numerics::dual::Real;

/// Most states the lumped tanh penstock can have.
pub const PD_STATES_MAX: usize = 2 * TANH_ORDER_MAX + 2;

/// Lower end of the travelling wave: hh(t) = W+(t - T_e) - Z_0*q(t), and the
/// wave sent back upstream W-(t) = hh(t) - Z_0*q(t).
pub fn wave_lower_end<R: Real>(Z_0: f64, W_plus_delayed: R, q: R) -> (R, R) {
    let hh = W_plus_delayed - q * Z_0;
    (hh, hh - q * Z_0)
}

/// The waterway at the turbine's inlet at one instant, as the turbine's
/// flow/head loop reads it (docs/model.md §4.1, §4.2): the junction of §3.1
/// and what the penstock adds between it and the turbine.
#[derive(Clone, Copy, Debug)]
pub struct Inlet<R> {
    pub f_p0: f64,
    pub f_p1: f64,
    pub Z_0: f64,
    pub x_st: R,
    pub q_hr: R,
    pub end: LowerEnd<R>,
}

/// The penstock between the junction and the turbine.
#[derive(Clone, Copy, Debug)]
pub enum LowerEnd<R> {
    /// A rigid column: its inertia T_w*dq/dt is the turbine flow
    /// equation's to carry.
    Rigid,
    /// The travelling wave arriving, W+(t - T_e).
    Wave { W_plus: R },
    /// The lumped tanh's head Z_0*y, from its states.
    Lumped { Z_0_y: R },
}

impl<R: Real> Inlet<R> {
    /// h_j at penstock inflow q_in.
    pub fn junction_head(&self, q_in: R) -> R {
        junction_head(self.f_p0, self.x_st, self.q_hr, q_in)
    }

    /// The head at the turbine at flow q, less the rigid column's inertia
    /// term: h_j - f_p1*q|q| (rigid), W+ - Z_0*q - f_p1*q|q| (wave),
    /// h_j - f_p1*q|q| - Z_0*y (lumped tanh), with h_j at q_in = q.
    pub fn head(&self, q: R) -> R {
        let friction = q * q.abs() * self.f_p1;
        match self.end {
            LowerEnd::Rigid => self.junction_head(q) - friction,
            LowerEnd::Wave { W_plus } => wave_lower_end(self.Z_0, W_plus, q).0 - friction,
            LowerEnd::Lumped { Z_0_y } => self.junction_head(q) - friction - Z_0_y,
        }
    }
}

/// y = T_n(s) q as a cascade of second-order sections in the scaled time
/// tau = t/T_e (p = s*T_e), which keeps the realisation well conditioned for
/// every order; a single high-order polynomial would not be.
///
///   T_n(p) = p/(1 + (p/b_{n+1})^2) * prod_k (1 + (p/a_k)^2)/(1 + (p/b_k)^2),
///   a_k = k*pi, b_k = (2k-1)*pi/2.
///
/// Each section has the states (z1, z2) with z1' = z2, z2' = -b^2*z1 + u. The
/// first (strictly proper) section outputs b^2*z2; the others output
/// c*u + b^2*(1 - c)*z1 with c = b^2/a^2, their high-frequency gain.
#[derive(Clone, Debug, PartialEq)]
pub struct LumpedTanh {
    n: usize,
    T_e: f64,
    /// b^2 of every section, first the strictly proper one.
    b2: [f64; TANH_ORDER_MAX + 1],
    /// c of the biproper sections (index 1..=n; entry 0 unused).
    c: [f64; TANH_ORDER_MAX + 1],
}

impl LumpedTanh {
    pub fn new(n: usize, T_e: f64) -> LumpedTanh {
        assert!(
            (1..=TANH_ORDER_MAX).contains(&n),
            "tanh order {n} out of range"
        );
        let pi = std::f64::consts::PI;
        let b = |k: usize| (2 * k - 1) as f64 * pi / 2.0;
        let mut b2 = [0.0; TANH_ORDER_MAX + 1];
        let mut c = [0.0; TANH_ORDER_MAX + 1];
        b2[0] = b(n + 1).powi(2);
        for k in 1..=n {
            b2[k] = b(k).powi(2);
            c[k] = b2[k] / (k as f64 * pi).powi(2);
        }
        LumpedTanh { n, T_e, b2, c }
    }

    pub fn states(&self) -> usize {
        2 * self.n + 2
    }

    /// y from the states alone (the model is strictly proper).
    pub fn output<R: Real>(&self, z: &[R]) -> R {
        let mut y = z[1] * self.b2[0];
        for k in 1..=self.n {
            y = y * self.c[k] + z[2 * k] * (self.b2[k] * (1.0 - self.c[k]));
        }
        y
    }

    /// dz/dt for input q.
    pub fn derivatives<R: Real>(&self, z: &[R], q: R, dz: &mut [R]) {
        let mut u = q;
        for k in 0..=self.n {
            let (z1, z2) = (z[2 * k], z[2 * k + 1]);
            dz[2 * k] = z2 / self.T_e;
            dz[2 * k + 1] = (u - z1 * self.b2[k]) / self.T_e;
            u = if k == 0 {
                z2 * self.b2[0]
            } else {
                u * self.c[k] + z1 * (self.b2[k] * (1.0 - self.c[k]))
            };
        }
    }

    /// States at rest under a constant q: only the first section is loaded
    /// (its output, the flow's derivative, is zero).
    pub fn steady_state(&self, q: f64, z: &mut [f64]) {
        z[..self.states()].fill(0.0);
        z[0] = q / self.b2[0];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Transfer function of the realisation at s = j*w, by solving
    /// (sI - A) z = B with complex Gaussian elimination on the matrices the
    /// derivative function defines (probed column by column).
    fn frequency_response(m: &LumpedTanh, w: f64) -> (f64, f64) {
        let n = m.states();
        let mut a = vec![vec![0.0; n]; n];
        let mut bvec = vec![0.0; n];
        let mut dz = vec![0.0; n];
        m.derivatives(&vec![0.0; n], 1.0, &mut dz);
        bvec.copy_from_slice(&dz);
        for j in 0..n {
            let mut z = vec![0.0; n];
            z[j] = 1.0;
            m.derivatives(&z, 0.0, &mut dz);
            for i in 0..n {
                a[i][j] = dz[i];
            }
        }
        let mut cvec = vec![0.0; n];
        for j in 0..n {
            let mut z = vec![0.0; n];
            z[j] = 1.0;
            cvec[j] = m.output(&z);
        }
        // Complex matrix (re, im) of s*I - A and right-hand side B.
        let mut mr: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| -a[i][j]).collect()).collect();
        let mut mi: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| if i == j { w } else { 0.0 }).collect())
            .collect();
        let mut rr = bvec.clone();
        let mut ri = vec![0.0; n];
        for col in 0..n {
            let piv = (col..n)
                .max_by(|&x, &y| {
                    (mr[x][col].hypot(mi[x][col])).total_cmp(&mr[y][col].hypot(mi[y][col]))
                })
                .unwrap();
            mr.swap(col, piv);
            mi.swap(col, piv);
            rr.swap(col, piv);
            ri.swap(col, piv);
            let (pr, pi) = (mr[col][col], mi[col][col]);
            let d = pr * pr + pi * pi;
            for row in col + 1..n {
                let (xr, xi) = (mr[row][col], mi[row][col]);
                let (fr, fi) = ((xr * pr + xi * pi) / d, (xi * pr - xr * pi) / d);
                for k in col..n {
                    let (ur, ui) = (mr[col][k], mi[col][k]);
                    mr[row][k] -= fr * ur - fi * ui;
                    mi[row][k] -= fr * ui + fi * ur;
                }
                let (ur, ui) = (rr[col], ri[col]);
                rr[row] -= fr * ur - fi * ui;
                ri[row] -= fr * ui + fi * ur;
            }
        }
        let mut zr = vec![0.0; n];
        let mut zi = vec![0.0; n];
        for row in (0..n).rev() {
            let (mut sr, mut si) = (rr[row], ri[row]);
            for k in row + 1..n {
                sr -= mr[row][k] * zr[k] - mi[row][k] * zi[k];
                si -= mr[row][k] * zi[k] + mi[row][k] * zr[k];
            }
            let (pr, pi) = (mr[row][row], mi[row][row]);
            let d = pr * pr + pi * pi;
            zr[row] = (sr * pr + si * pi) / d;
            zi[row] = (si * pr - sr * pi) / d;
        }
        let yr: f64 = (0..n).map(|j| cvec[j] * zr[j]).sum();
        let yi: f64 = (0..n).map(|j| cvec[j] * zi[j]).sum();
        (yr, yi)
    }

    /// T_n(j*x) from the product formula of docs/model.md §3 (purely imaginary).
    fn product_formula(n: usize, x: f64) -> f64 {
        let pi = std::f64::consts::PI;
        let num: f64 = (1..=n)
            .map(|k| 1.0 - (x / (k as f64 * pi)).powi(2))
            .product();
        let den: f64 = (1..=n + 1)
            .map(|k| 1.0 - (2.0 * x / ((2 * k - 1) as f64 * pi)).powi(2))
            .product();
        x * num / den
    }

    /// Largest relative error against tan(x) = tanh(j*x)/j on (0, x_max],
    /// away from the poles and zeros of tan (where it is 0/0 or inf/inf).
    fn worst_error(m: &LumpedTanh, T_e: f64, x_max: f64) -> f64 {
        let mut worst = 0.0f64;
        for i in 1..=400 {
            let x = x_max * i as f64 / 400.0;
            let d = (x / std::f64::consts::FRAC_PI_2).rem_euclid(1.0);
            if x > 1.0 && !(0.04..=0.96).contains(&d) {
                continue;
            }
            let (_, yi) = frequency_response(m, x / T_e);
            worst = worst.max((yi - x.tan()).abs() / x.tan().abs());
        }
        worst
    }

    #[test]
    fn realises_the_product_formula() {
        let T_e = 0.126;
        for n in 1..=TANH_ORDER_MAX {
            let m = LumpedTanh::new(n, T_e);
            for i in 1..200 {
                let x = 0.173 * i as f64;
                let (yr, yi) = frequency_response(&m, x / T_e);
                let f = product_formula(n, x);
                assert!(
                    yr.abs() <= 1e-9 * (1.0 + yi.abs()),
                    "lossless: no real part"
                );
                assert!(
                    (yi - f).abs() <= 1e-8 * (1.0 + f.abs()),
                    "n = {n}, x = {x}: {yi} vs {f}"
                );
            }
        }
    }

    #[test]
    fn accuracy_against_exact_tanh() {
        // The paper (after Kundur): order 1 is valid up to about 1 Hz at
        // T_e = 0.5 s, i.e. x = w*T_e up to pi. Measured: within 2 % up to
        // x = 1 and within 20 % up to pi (poles and zeros there exact);
        // order 8 stays within 1 % up to pi and 3 % up to 2*pi.
        let T_e = 0.5;
        let pi = std::f64::consts::PI;
        for (n, x_max, bound) in [
            (1usize, 1.0, 0.02),
            (1, pi, 0.20),
            (2, pi, 0.075),
            (8, pi, 0.01),
            (8, 2.0 * pi, 0.03),
        ] {
            let worst = worst_error(&LumpedTanh::new(n, T_e), T_e, x_max);
            assert!(
                worst < bound,
                "n = {n}, x <= {x_max}: worst relative error {worst}"
            );
        }
    }

    #[test]
    fn steady_state_is_at_rest_with_zero_output() {
        let m = LumpedTanh::new(3, 0.126);
        let mut z = [0.0; PD_STATES_MAX];
        m.steady_state(0.7, &mut z);
        let mut dz = [1.0; PD_STATES_MAX];
        m.derivatives(&z, 0.7, &mut dz);
        assert!(dz[..m.states()].iter().all(|d| d.abs() < 1e-15));
        assert_eq!(m.output(&z), 0.0);
    }

    #[test]
    fn low_frequency_limit_is_the_rigid_column() {
        // tanh(s*T_e) ~ s*T_e: Z_0*y ~ T_w*dq/dt for slow changes.
        let m = LumpedTanh::new(1, 0.126);
        let (_, yi) = frequency_response(&m, 0.1);
        assert!((yi - 0.1 * 0.126).abs() < 1e-6);
    }

    #[test]
    fn lower_end_characteristic() {
        let (hh, W_minus) = wave_lower_end(9.6, 12.0, 0.5);
        assert_eq!(hh, 12.0 - 4.8);
        assert_eq!(W_minus, 12.0 - 9.6);
    }
}
