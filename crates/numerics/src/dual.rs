//! Forward-mode automatic differentiation: the physics is written once over
//! `Real`, evaluated with `f64` to simulate and with `Dual` to get exact
//! directional derivatives (no finite differences).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The arithmetic the plant equations need. Comparisons and branches use
/// `re()`, so piecewise functions differentiate piece by piece.
pub trait Real:
    Copy
    + Default
    + std::fmt::Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    fn cst(v: f64) -> Self;
    fn re(self) -> f64;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self {
        if self.re() < 0.0 {
            -self
        } else {
            self
        }
    }
    fn max(self, other: Self) -> Self {
        if other.re() > self.re() {
            other
        } else {
            self
        }
    }
    fn min(self, other: Self) -> Self {
        if other.re() < self.re() {
            other
        } else {
            self
        }
    }
    fn clamp(self, lo: f64, hi: f64) -> Self {
        self.max(Self::cst(lo)).min(Self::cst(hi))
    }
}

impl Real for f64 {
    fn cst(v: f64) -> Self {
        v
    }
    fn re(self) -> f64 {
        self
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn abs(self) -> Self {
        f64::abs(self)
    }
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    fn min(self, other: Self) -> Self {
        f64::min(self, other)
    }
    fn clamp(self, lo: f64, hi: f64) -> Self {
        f64::clamp(self, lo, hi)
    }
}

/// A value and its derivative along one direction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dual {
    pub re: f64,
    pub du: f64,
}

impl Dual {
    pub fn new(re: f64, du: f64) -> Dual {
        Dual { re, du }
    }
}

impl Real for Dual {
    fn cst(v: f64) -> Self {
        Dual { re: v, du: 0.0 }
    }
    fn re(self) -> f64 {
        self.re
    }
    fn sqrt(self) -> Self {
        let s = self.re.sqrt();
        // d sqrt(x) = dx/(2 sqrt(x)); at 0 only a zero tangent stays finite.
        let du = if self.du == 0.0 {
            0.0
        } else {
            self.du / (2.0 * s)
        };
        Dual { re: s, du }
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual::new(self.re + o.re, self.du + o.du)
    }
}
impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual::new(self.re - o.re, self.du - o.du)
    }
}
impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual::new(self.re * o.re, self.du * o.re + self.re * o.du)
    }
}
impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        Dual::new(
            self.re / o.re,
            (self.du * o.re - self.re * o.du) / (o.re * o.re),
        )
    }
}
impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual::new(-self.re, -self.du)
    }
}
impl Add<f64> for Dual {
    type Output = Dual;
    fn add(self, o: f64) -> Dual {
        Dual::new(self.re + o, self.du)
    }
}
impl Sub<f64> for Dual {
    type Output = Dual;
    fn sub(self, o: f64) -> Dual {
        Dual::new(self.re - o, self.du)
    }
}
impl Mul<f64> for Dual {
    type Output = Dual;
    fn mul(self, o: f64) -> Dual {
        Dual::new(self.re * o, self.du * o)
    }
}
impl Div<f64> for Dual {
    type Output = Dual;
    fn div(self, o: f64) -> Dual {
        Dual::new(self.re / o, self.du / o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f<T: Real>(x: T, y: T) -> T {
        (x * y + x / (y + 2.0)).sqrt() * x.abs().max(y) - (x - y).clamp(-0.5, 0.5) * 3.0
    }

    #[test]
    fn derivatives_match_the_calculus() {
        // At (x, y) = (1.3, 0.4): x.abs().max(y) = x, (x - y) = 0.9 clamps to 0.5.
        let (x, y) = (1.3, 0.4);
        let dx = f(Dual::new(x, 1.0), Dual::cst(y)).du;
        let dy = f(Dual::cst(x), Dual::new(y, 1.0)).du;
        let g: f64 = x * y + x / (y + 2.0);
        let dg_dx = y + 1.0 / (y + 2.0);
        let dg_dy = x - x / (y + 2.0).powi(2);
        let exact_dx = dg_dx / (2.0 * g.sqrt()) * x + g.sqrt();
        let exact_dy = dg_dy / (2.0 * g.sqrt()) * x;
        assert!((dx - exact_dx).abs() < 1e-14, "{dx} vs {exact_dx}");
        assert!((dy - exact_dy).abs() < 1e-14, "{dy} vs {exact_dy}");
        assert_eq!(f(Dual::new(x, 1.0), Dual::cst(y)).re, f(x, y));
    }
}
