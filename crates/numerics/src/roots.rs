//! Bracketing root finders, e.g. for locating events inside a dense-output
//! step, and a bracketing maximiser.

/// The point in [lo, hi] where `p` turns from false (at `lo`) to true (at
/// `hi`), by bisection to `xtol`: the returned end is one where `p` holds,
/// so a switch located with it is always just past. Bisection, not Brent:
/// `p` is a sign pattern of several functions, not one smooth function.
pub fn boundary<P: FnMut(f64) -> bool>(mut p: P, lo: f64, hi: f64, xtol: f64) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    while hi - lo > xtol {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if p(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// Brent's method: a root of `f` in the bracket [a, b] (or [b, a]), combining
/// inverse quadratic interpolation and secant steps with bisection, so it is
/// as safe as bisection and usually superlinear.
///
/// Returns `None` if f(a) and f(b) have the same sign (strictly), if `f`
/// returns a non-finite value, or if `max_iter` evaluations (besides the two
/// at the ends) neither hit a zero nor shrink the
/// bracket to 4 * eps * |x| + `xtol`. An endpoint where f is zero is
/// returned as is.
pub fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    xtol: f64,
    max_iter: usize,
) -> Option<f64> {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (f(a), f(b));
    if !(fa.is_finite() && fb.is_finite()) {
        return None;
    }
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    if (fa > 0.0) == (fb > 0.0) {
        return None;
    }
    // b is the best estimate, c the other end of the bracket around it, a
    // the previous b; d the last step and e the one before.
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..max_iter {
        if (fb > 0.0) == (fc > 0.0) {
            (c, fc) = (a, fa);
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            (a, fa) = (b, fb);
            (b, fb) = (c, fc);
            (c, fc) = (a, fa);
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol {
            return Some(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Interpolate: secant if only two distinct points, else inverse
            // quadratic; accept only a step well inside the bracket that
            // shrinks faster than bisection would.
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let (q, r) = (fa / fc, fb / fc);
                (
                    s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        (a, fa) = (b, fb);
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if fb == 0.0 {
            return Some(b);
        }
        if !fb.is_finite() {
            return None;
        }
    }
    None
}

/// The maximum of `f` over [lo, hi]: the best of `scan` + 1 samples, refined
/// by golden section between its neighbours to a bracket of width `xtol`.
/// `f` may be -inf where it is not defined; ties between two such points
/// keep the bracket around the best point known. None if `f` is -inf at
/// every sample.
pub fn maximise(f: impl Fn(f64) -> f64, lo: f64, hi: f64, scan: usize, xtol: f64) -> Option<f64> {
    let at = |k: usize| lo + (hi - lo) * k as f64 / scan as f64;
    let (k, f_k) = (0..=scan)
        .map(|k| (k, f(at(k))))
        .fold((0, f64::NEG_INFINITY), |b, c| if c.1 > b.1 { c } else { b });
    if f_k == f64::NEG_INFINITY {
        return None;
    }
    let (mut x_best, mut f_best) = (at(k), f_k);
    let (mut a, mut b) = (at(k.saturating_sub(1)), at((k + 1).min(scan)));
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - r * (b - a), a + r * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > xtol {
        for (x, fx) in [(c, fc), (d, fd)] {
            if fx > f_best {
                (x_best, f_best) = (x, fx);
            }
        }
        let keep_left = if fc == fd { x_best < d } else { fc > fd };
        if keep_left {
            (b, d, fd) = (d, c, fc);
            c = b - r * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    Some(0.5 * (a + b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_root_of_two() {
        let mut calls = 0;
        let f = |x: f64| {
            calls += 1;
            x * x - 2.0
        };
        let r = brent(f, 0.0, 2.0, 1e-14, 100).unwrap();
        assert!((r - 2f64.sqrt()).abs() < 1e-14, "{r}");
        assert!(calls < 15, "{calls} evaluations");
        let r = brent(|x| x * x - 2.0, 2.0, 0.0, 1e-14, 100).unwrap();
        assert!((r - 2f64.sqrt()).abs() < 1e-14, "reversed bracket: {r}");
    }

    #[test]
    fn root_at_an_endpoint() {
        assert_eq!(brent(|x| x - 1.0, 1.0, 3.0, 1e-12, 50), Some(1.0));
        assert_eq!(brent(|x| x - 3.0, 1.0, 3.0, 1e-12, 50), Some(3.0));
    }

    #[test]
    fn cubic_with_a_flat_region() {
        // Root of multiplicity three at 1: f is below 1e-15 over a width of
        // 2e-5, so only the bracket, not f, can tell where the root is.
        let r = brent(|x: f64| (x - 1.0).powi(3), -3.0, 4.0, 1e-10, 200).unwrap();
        assert!((r - 1.0).abs() < 1e-9, "{r}");
        let r = brent(|x: f64| x.powi(3) - 1e-3 * x - 0.5, 0.0, 2.0, 1e-12, 100).unwrap();
        assert!((r.powi(3) - 1e-3 * r - 0.5).abs() < 1e-11, "{r}");
    }

    #[test]
    fn no_bracket_or_nan_is_none() {
        assert_eq!(brent(|x| x * x + 1.0, -1.0, 2.0, 1e-12, 50), None);
        assert_eq!(brent(|x: f64| (x - 0.5).sqrt(), 0.0, 2.0, 1e-12, 50), None);
        assert_eq!(brent(|x| x * x * x - 2.0, 0.0, 2.0, 1e-12, 2), None);
    }
}
