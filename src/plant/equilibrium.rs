//! Equilibrium start (docs/model.md §7): the opening g0 at which the plant
//! delivers P_g at the given speed with every derivative zero.
#![allow(non_snake_case)]

use super::system::{
    uses_flow_state, uses_waterway, PlantOde, FLOW, G, OMEGA, PD, Q_HR, X_D, X_I, X_ST,
};
use super::turbine::{ieee, ieee_power};
use super::waterway::steady_level;
use super::{ShaftModel, TurbineModel};
use crate::numerics::dual::Real;
use crate::numerics::roots::{brent, maximise};

/// Samples of the opening range used to bracket the root and the largest
/// reachable power.
const SCAN: usize = 200;

/// Width in g of the final bracket of the search for the largest power. A
/// maximum on a limit is the limit itself; at an interior maximum the error
/// in power is of the order of P_gg*G_TOL^2, far below 1e-12.
const G_TOL: f64 = 1e-7;

/// Step inwards from a limit that tells whether the power still rises
/// towards it (its change, slope*1e-6, is far above rounding).
const LIMIT_PROBE: f64 = 1e-6;

/// Steady mechanical power and flow at opening g and speed omega.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadyPoint<R = f64> {
    pub P_m: R,
    /// Plant flow q (plant base).
    pub q: R,
    /// Value of the FLOW state: q_t (Euler), q (IEEE, Hygov), x (Linearised).
    pub flow_state: R,
    /// Hydraulic efficiency of the turbine (Euler only; NaN for the others,
    /// whose efficiency has no maximum in speed).
    pub eta_h: R,
}

/// Generic so that dual numbers give the exact derivatives of what is
/// searched or solved over steady states (omega_best, P_avail); h_0 - x is
/// written -x + h_0, the same operation for f64.
pub fn steady_point<R: Real>(ode: &PlantOde, g: R, omega: R) -> SteadyPoint<R> {
    let p = &ode.p;
    // Tunnel and penstock friction in series; the throttle carries no flow.
    let F = p.waterway_friction();
    let (r, m) = (p.r(), p.m());
    if ode.pumping() {
        let q_p = p.pump.steady_flow(omega, p.h_0, F);
        let pump = p.pump.point(omega, q_p, p.pump_base());
        return SteadyPoint {
            P_m: -pump.P_p,
            q: -q_p,
            flow_state: q_p,
            eta_h: pump.eta_p,
        };
    }
    match ode.s.turbine {
        TurbineModel::Euler => {
            let kappa = g / r;
            let euler = super::turbine::euler::Euler::new(p.psi, p.xi, p.alpha_1R, p.sigma);
            let q_t = euler.steady_flow(kappa, omega, m, r, F, p.h_0);
            let q = q_t * r;
            let power = euler.power(q_t, kappa, omega, ode.a_qs());
            SteadyPoint {
                P_m: power.P_m,
                q,
                flow_state: q_t,
                eta_h: euler.eta_h(power.m_s, omega, (-(q * F * q) + p.h_0) * m),
            }
        }
        TurbineModel::Ieee => {
            let q = ieee::steady_flow(g, F) * p.h_0.sqrt();
            let h = -(q * F * q) + p.h_0;
            SteadyPoint {
                P_m: ieee_power(p.A_t, p.q_nl, p.D_t, h, q, g, omega),
                q,
                flow_state: q,
                eta_h: R::cst(f64::NAN),
            }
        }
        TurbineModel::Hygov => {
            let q = g * p.h_0.sqrt();
            SteadyPoint {
                P_m: ieee_power(p.A_t, p.q_nl, p.D_t, R::cst(p.h_0), q, g, omega),
                q,
                flow_state: q,
                eta_h: R::cst(f64::NAN),
            }
        }
        TurbineModel::Linearised => SteadyPoint {
            P_m: g,
            q: g,
            flow_state: g,
            eta_h: R::cst(f64::NAN),
        },
    }
}

/// Speed at the operating point: the reference with the internal shaft, the
/// generator's speed with the external one.
pub fn operating_speed(ode: &PlantOde) -> f64 {
    match ode.s.shaft {
        ShaftModel::Internal => ode.inputs.omega_ref,
        ShaftModel::External => ode.inputs.omega_shaft,
    }
}

/// The largest steady power at speed `omega` with g in [g_min, g_max], and
/// the opening that gives it: (g, P_m). The power curve may peak inside the
/// range (friction losses grow with the flow) or on a limit.
pub fn largest_power(ode: &PlantOde, omega: f64) -> (f64, f64) {
    let gp = &ode.p.governor;
    best_between(ode, omega, gp.g_min, gp.g_max, SCAN)
}

/// The largest steady power at `omega` near `g_near`, the opening of the
/// largest power at a nearby speed (whose curve has the same shape): on a
/// limit where the power still rises towards it, that limit; otherwise the
/// maximum within one sample spacing of the full search from `g_near`. None
/// if that maximum lies on an end of its bracket that is not a limit (it
/// may lie beyond).
pub fn largest_power_near(ode: &PlantOde, omega: f64, g_near: f64) -> Option<(f64, f64)> {
    let gp = &ode.p.governor;
    let (lo, hi) = (gp.g_min, gp.g_max);
    let power = finite_power(ode, omega);
    for (limit, inwards) in [(hi, -LIMIT_PROBE), (lo, LIMIT_PROBE)] {
        if g_near == limit {
            let P = power(limit);
            if P >= power(limit + inwards) {
                return Some((limit, P));
            }
        }
    }
    let width = (hi - lo) / SCAN as f64;
    let (a, b) = ((g_near - width).max(lo), (g_near + width).min(hi));
    let (g, P) = best_between(ode, omega, a, b, 2);
    ((g != a || a == lo) && (g != b || b == hi)).then_some((g, P))
}

/// Steady power at (g, omega), -inf where it is not finite (for `maximise`).
fn finite_power(ode: &PlantOde, omega: f64) -> impl Fn(f64) -> f64 + '_ {
    move |g| {
        let P = steady_point(ode, g, omega).P_m;
        if P.is_finite() {
            P
        } else {
            f64::NEG_INFINITY
        }
    }
}

/// The largest steady power at `omega` with g in [a, b]: the best of the
/// `scan` + 1 samples refined by golden section, compared with both ends (a
/// maximum on an end is the end itself, not a point within G_TOL of it).
fn best_between(ode: &PlantOde, omega: f64, a: f64, b: f64, scan: usize) -> (f64, f64) {
    let power = finite_power(ode, omega);
    let found = maximise(&power, a, b, scan, G_TOL).unwrap_or(b);
    [found, a, b]
        .map(|g| (g, power(g)))
        .into_iter()
        .fold((b, f64::NEG_INFINITY), |m, c| if c.1 > m.1 { c } else { m })
}

/// Finds g0 with P_m(g0) = P_g at the operating speed; the smallest such
/// opening if the power curve is not monotone.
pub fn opening(ode: &PlantOde) -> Result<f64, String> {
    let gp = &ode.p.governor;
    let omega = operating_speed(ode);
    let P_g = ode.inputs.P_g;
    let (lo, hi) = (gp.g_min, gp.g_max);
    let residual = |g: f64| steady_point(ode, g, omega).P_m - P_g;
    let at = |i: usize| lo + (hi - lo) * i as f64 / SCAN as f64;
    let mut prev = (lo, residual(lo));
    if prev.1 == 0.0 {
        return Ok(lo);
    }
    for i in 0..=SCAN {
        let g = at(i);
        let r = residual(g);
        if i > 0 && prev.1 < 0.0 && r >= 0.0 {
            return brent(residual, prev.0, g, 0.0, 200)
                .ok_or_else(|| format!("no converged equilibrium between g = {} and {g}", prev.0));
        }
        prev = (g, r);
    }
    let P_min = steady_point(ode, lo, omega).P_m;
    if P_g < P_min {
        Err(format!(
            "P_g = {P_g} is below the smallest steady power at omega = {omega}: \
             P_m = {P_min} at g = g_min = {lo}"
        ))
    } else {
        let (best_g, best_P) = largest_power(ode, omega);
        Err(format!(
            "P_g = {P_g} cannot be reached at omega = {omega}: the largest steady power \
             there is P_m = {best_P} (at g = {best_g}, g_max = {hi})"
        ))
    }
}

/// The pump's steady speed (docs/model.md §16): where the steady absorbed
/// power is the converter's -P_g (internal shaft), or the generator's speed
/// (external shaft); refused outside the zone with the feasible range.
pub fn pump_speed(ode: &PlantOde) -> Result<f64, String> {
    let p = &ode.p;
    let pump = &p.pump;
    let (F, base) = (p.waterway_friction(), p.pump_base());
    let range = p
        .pump_range()
        .ok_or("the pump's zone is not reachable with these parameters")?;
    let feasible = format!(
        "at h_0 = {} the pump holds an absorbed power in [P_pump_min, P_pump_max] = [{}, {}] \
         (P_g in [{}, {}]; speeds [{}, {}] at phi/phi_b in [phi_lo, phi_hi] = [{}, {}], rating P_pump_rated = {})",
        p.h_0,
        range.P_min,
        range.P_max,
        -range.P_max,
        -range.P_min,
        range.omega_lo,
        range.omega_hi,
        pump.phi_lo,
        pump.phi_hi,
        pump.P_rated
    );
    if ode.s.shaft == ShaftModel::External {
        let omega = ode.inputs.omega_shaft;
        let P: f64 = pump.steady_power(omega, p.h_0, F, base);
        let q_p: f64 = pump.steady_flow(omega, p.h_0, F);
        let ratio = pump.flow_ratio(omega, q_p);
        if q_p <= 0.0 || !(pump.phi_lo..=pump.phi_hi).contains(&ratio) || P > pump.P_rated {
            return Err(format!(
                "omega_shaft = {omega} puts the pump outside its zone (phi/phi_b = {ratio}, absorbed power {P}): {feasible}"
            ));
        }
        return Ok(omega);
    }
    let P_g = ode.inputs.P_g;
    let p_e = -P_g;
    if !(range.P_min..=range.P_max).contains(&p_e) {
        return Err(format!(
            "P_g = {P_g} asks the pump to absorb {p_e} pu, outside its steady range: {feasible}"
        ));
    }
    let omega_hi = range.omega_hi.min(p.omega_max);
    brent(
        |w| pump.steady_power(w, p.h_0, F, base) - p_e,
        range.omega_lo,
        omega_hi,
        0.0,
        200,
    )
    .ok_or_else(|| format!("no converged pump equilibrium for P_g = {P_g}: {feasible}"))
}

/// Fills the state vector at rest at opening g0 and speed omega, and returns
/// the waves [W+, W-] of the steady travelling wave.
pub fn fill_state(ode: &PlantOde, g0: f64, omega: f64, x: &mut [f64]) -> [f64; 2] {
    let sp = steady_point(ode, g0, omega);
    x.fill(0.0);
    x[OMEGA] = omega;
    x[X_I] = g0;
    x[G] = g0;
    x[X_D] = omega;
    x[Q_HR] = sp.q;
    x[X_ST] = if uses_waterway(ode.s.turbine) {
        steady_level(ode.p.f_p2, ode.p.h_0, sp.q)
    } else {
        1.0
    };
    x[FLOW] = if uses_flow_state(ode.s.turbine, ode.s.penstock) {
        sp.flow_state
    } else {
        0.0
    };
    if let Some(t) = ode.tanh() {
        t.steady_state(sp.q, &mut x[PD..]);
    }
    let Z_0 = ode.p.Z_0();
    // Steady: h_j = x_st, no tank flow; W+ = h_j + Z_0*q, W- = h_j - Z_0*q.
    [x[X_ST] + Z_0 * sp.q, x[X_ST] - Z_0 * sp.q]
}
