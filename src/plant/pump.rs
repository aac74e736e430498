//! Pump mode (docs/model.md §16): the machine as a pump on the same
//! waterway, with the flow reversed. The Euler turbine equations cannot
//! pump as written, so the pump has its own characteristic, written in the
//! pump's positive quantities: flow `q_p = -q`, head rise `h_pump`, the
//! absorbed shaft power `P_p`. Nothing here knows the integrator or FMI.
#![allow(non_snake_case)]

use super::penstock::{Inlet, LowerEnd};
use super::turbine::{Constants, Hydraulics, Instant};
use super::Parameters;
use crate::numerics::dual::Real;

/// Whether the machine turns as a turbine or as a pump; fixed for a run
/// (a mode change is a sequence of minutes, outside a grid study's horizon).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OperatingMode {
    #[default]
    Generating,
    Pumping,
}

/// Number of the pump's switching functions (Model Exchange's event
/// indicators after the governor's): the zone's two flow limits and the
/// flow itself.
pub const PUMP_GUARDS: usize = 3;

/// What each of the pump's switching functions marks, for the host's log.
pub const PUMP_MEANINGS: [&str; PUMP_GUARDS] = [
    "pump flow ratio phi/phi_b at the zone's lower limit phi_lo (the part-load saddle)",
    "pump flow ratio phi/phi_b at the zone's upper limit phi_hi (cavitation)",
    "pump flow q_p at zero (the head would drive the water back through the pump)",
];

/// Lowest efficiency the characteristic is evaluated with: far outside
/// the zone (where a run has already stopped) the parabola would reach
/// zero, and a trial point of the integrator must stay finite.
const ETA_FLOOR: f64 = 1e-3;

/// Lowest speed in the flow ratio phi = q_p/omega, for the same reason.
const OMEGA_FLOOR: f64 = 1e-6;

/// The pump's characteristic and operating zone (docs/model.md §16).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PumpParams {
    /// Shut-off head at omega = 1 (pu of H_R).
    pub h_so: f64,
    /// Head-flow coefficient of the characteristic.
    pub c_p: f64,
    /// Best-efficiency flow ratio q_p/omega.
    pub phi_b: f64,
    pub eta_pmax: f64,
    /// Curvature of the efficiency parabola in phi/phi_b.
    pub k_eta: f64,
    /// The zone's limits on phi/phi_b.
    pub phi_lo: f64,
    pub phi_hi: f64,
    /// Motor rating: the largest absorbed power (pu of P_R).
    pub P_rated: f64,
    /// Guide vane opening while pumping (the governor is off).
    pub g_pump: f64,
}

impl Default for PumpParams {
    fn default() -> Self {
        PumpParams {
            h_so: 1.34,
            c_p: 0.736,
            phi_b: 0.65,
            eta_pmax: 0.92,
            k_eta: 0.8,
            phi_lo: 0.75,
            phi_hi: 1.2,
            P_rated: 1.1,
            g_pump: 1.0,
        }
    }
}

/// The pump's quantities at one instant, positive when pumping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PumpPoint<R = f64> {
    pub q_p: R,
    pub h_pump: R,
    pub eta_p: R,
    /// Absorbed shaft power (pu of P_R).
    pub P_p: R,
}

impl PumpParams {
    /// h_pump = h_so*omega^2 - c_p*q_p*|q_p| (the affinity laws: h/omega^2
    /// a function of q/omega).
    pub fn head<R: Real>(&self, omega: R, q_p: R) -> R {
        omega * omega * self.h_so - q_p * q_p.abs() * self.c_p
    }

    /// phi/phi_b, the zone's coordinate.
    pub fn flow_ratio<R: Real>(&self, omega: R, q_p: R) -> R {
        q_p / (omega.max(R::cst(OMEGA_FLOOR)) * self.phi_b)
    }

    /// eta_p = eta_pmax*(1 - k_eta*(phi/phi_b - 1)^2), floored at ETA_FLOOR.
    pub fn efficiency<R: Real>(&self, omega: R, q_p: R) -> R {
        let d = self.flow_ratio(omega, q_p) - 1.0;
        (-(d * d * self.k_eta) + 1.0).max(R::cst(ETA_FLOOR / self.eta_pmax)) * self.eta_pmax
    }

    /// The machine at speed omega and flow q_p; `base` converts q*h (plant
    /// base) to pu of P_R: Q_R*H_R/(eta_R*Q_Rt*H_Rt).
    pub fn point<R: Real>(&self, omega: R, q_p: R, base: f64) -> PumpPoint<R> {
        let h_pump = self.head(omega, q_p);
        let eta_p = self.efficiency(omega, q_p);
        PumpPoint {
            q_p,
            h_pump,
            eta_p,
            P_p: q_p * h_pump / eta_p * base,
        }
    }

    /// Steady flow at speed omega against the reservoir head h_0 through
    /// the waterway's friction F = f_p1 + f_p2: h_so*omega^2 - c_p*q_p^2 =
    /// h_0 + F*q_p^2; 0 below the zero-flow speed sqrt(h_0/h_so).
    pub fn steady_flow<R: Real>(&self, omega: R, h_0: f64, F: f64) -> R {
        let lift = omega * omega * self.h_so - h_0;
        if lift.re() <= 0.0 {
            return R::cst(0.0);
        }
        (lift / (self.c_p + F)).sqrt()
    }

    /// The steady speed at flow ratio phi/phi_b = `ratio` (q_p = phi*omega
    /// in the steady balance): omega^2 = h_0/(h_so - (c_p + F)*phi^2); None
    /// where the pump cannot reach that ratio at any speed.
    pub fn steady_speed_at_ratio(&self, ratio: f64, h_0: f64, F: f64) -> Option<f64> {
        let phi = ratio * self.phi_b;
        let den = self.h_so - (self.c_p + F) * phi * phi;
        (den > 0.0).then(|| (h_0 / den).sqrt())
    }

    /// The pump on the waterway (§16): the flow state's equation is driven
    /// by h_pump less the head at the machine; on the rigid penstock the
    /// column shares the state, so its water starting time adds T_w and the
    /// head at the machine carries the column's inertia. The waterway keeps
    /// q > 0 towards the machine: q = -q_p, and the inlet's signed losses
    /// then oppose the pumped flow.
    pub fn hydraulics<R: Real>(
        &self,
        p: &Parameters,
        c: &Constants,
        inlet: &Inlet<R>,
        at: Instant<R>,
    ) -> Hydraulics<R> {
        let q_p = at.flow;
        let q = -q_p;
        let head = inlet.head(q);
        let pump = self.point(at.omega, q_p, p.pump_base());
        let (d_flow, h) = match inlet.end {
            LowerEnd::Rigid => {
                let d = (pump.h_pump - head) / (p.T_wt + p.T_w);
                (d, head + d * p.T_w)
            }
            LowerEnd::Wave { .. } | LowerEnd::Lumped { .. } => {
                ((pump.h_pump - head) / p.T_wt, head)
            }
        };
        Hydraulics {
            q,
            h,
            q_t: q / c.r,
            h_t: h * c.m,
            d_flow,
            P_m: -pump.P_p,
            eta_h: pump.eta_p,
        }
    }
}

/// The range of absorbed power a pump can hold in steady state at the
/// reservoir head h_0: at the zone's speed limits, the upper one also
/// bounded by the motor rating; with the speeds of the zone's ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PumpRange {
    pub P_min: f64,
    pub P_max: f64,
    pub omega_lo: f64,
    pub omega_hi: f64,
}

impl PumpParams {
    /// The steady absorbed power at speed omega and head h_0.
    pub fn steady_power<R: Real>(&self, omega: R, h_0: f64, F: f64, base: f64) -> R {
        self.point(omega, self.steady_flow(omega, h_0, F), base).P_p
    }

    /// The zone's steady range at head h_0 (None if the zone's lower limit
    /// cannot be reached at any speed: the parameters admit no operation).
    pub fn range(&self, h_0: f64, F: f64, base: f64) -> Option<PumpRange> {
        let omega_lo = self.steady_speed_at_ratio(self.phi_lo, h_0, F)?;
        // Above the characteristic's reach the zone is bounded by the
        // rating alone: the speed that reaches the rating bounds it.
        let omega_hi = self
            .steady_speed_at_ratio(self.phi_hi, h_0, F)
            .unwrap_or(f64::INFINITY);
        let P_min = self.steady_power(omega_lo, h_0, F, base);
        let P_hi = if omega_hi.is_finite() {
            self.steady_power(omega_hi, h_0, F, base)
        } else {
            f64::INFINITY
        };
        Some(PumpRange {
            P_min,
            P_max: P_hi.min(self.P_rated),
            omega_lo,
            omega_hi,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base(p: &Parameters) -> f64 {
        p.Q_R * p.H_R / (p.eta_R() * p.Q_Rt * p.H_Rt)
    }

    #[test]
    fn design_point_of_the_defaults() {
        // h_0 = 1, omega = 1: q_p = sqrt((h_so - 1)/(c_p + f_p1 + f_p2))
        // = 0.650, at the best-efficiency flow, P_p = 0.952.
        let p = Parameters::default();
        let pump = PumpParams::default();
        let F = p.f_p1 + p.f_p2;
        let q_p: f64 = pump.steady_flow(1.0, 1.0, F);
        assert!((q_p - (0.34f64 / 0.805).sqrt()).abs() < 1e-15);
        assert!((q_p - 0.650).abs() < 5e-4, "{q_p}");
        let P: f64 = pump.steady_power(1.0, 1.0, F, base(&p));
        assert!((P - 0.952).abs() < 5e-4, "{P}");
        // Zero flow at the zero-flow speed sqrt(h_0/h_so) = 0.864.
        let w0 = (1.0f64 / 1.34).sqrt();
        assert!((w0 - 0.864).abs() < 5e-4);
        assert_eq!(pump.steady_flow(w0 * (1.0 - 1e-12), 1.0, F), 0.0);
    }

    #[test]
    fn zone_of_the_defaults() {
        // At h_0 = 1 the zone is omega in about [0.933, 1.085], P_p 0.69-1.31
        // (the rating 1.1 bounds it); at h_0 = 0.8, [0.835, 0.970].
        let p = Parameters::default();
        let pump = PumpParams::default();
        let F = p.f_p1 + p.f_p2;
        let r = pump.range(1.0, F, base(&p)).unwrap();
        assert!((r.omega_lo - 0.933).abs() < 5e-4 && (r.omega_hi - 1.085).abs() < 5e-4);
        assert!((r.P_min - 0.69).abs() < 5e-3, "{}", r.P_min);
        assert_eq!(r.P_max, 1.1);
        let hi: f64 = pump.steady_power(r.omega_hi, 1.0, F, base(&p));
        assert!((hi - 1.31).abs() < 5e-3, "{hi}");
        let r8 = pump.range(0.8, F, base(&p)).unwrap();
        assert!((r8.omega_lo - 0.835).abs() < 5e-4 && (r8.omega_hi - 0.970).abs() < 5e-4);
        // The ends are where the steady flow ratio is the zone's limit.
        for (w, lim) in [(r.omega_lo, pump.phi_lo), (r.omega_hi, pump.phi_hi)] {
            let q: f64 = pump.steady_flow(w, 1.0, F);
            assert!((pump.flow_ratio(w, q) - lim).abs() < 1e-14);
        }
    }

    #[test]
    fn rigid_column_shares_the_flow_state() {
        // (T_wt + T_w)*dq_p/dt = h_pump - h_j - f_p1*q_p*|q_p|, and the head
        // at the machine h = h_pump - T_wt*dq_p/dt.
        let p = Parameters::default();
        let c = Constants::new(&p, crate::plant::turbine::OPENING_QS);
        let pump = PumpParams::default();
        let inlet = Inlet {
            f_p0: p.f_p0,
            f_p1: p.f_p1,
            Z_0: p.Z_0(),
            x_st: 1.02,
            q_hr: -0.6,
            end: LowerEnd::Rigid,
        };
        let (omega, q_p) = (1.02, 0.63);
        let hy = pump.hydraulics(
            &p,
            &c,
            &inlet,
            Instant {
                g: 1.0,
                omega,
                flow: q_p,
            },
        );
        let h_pump = 1.34 * omega * omega - 0.736 * q_p * q_p;
        let h_j = inlet.junction_head(-q_p);
        let d = (h_pump - h_j - p.f_p1 * q_p * q_p) / (p.T_wt + p.T_w);
        assert!((hy.d_flow - d).abs() < 1e-14);
        assert!((hy.h - (h_pump - p.T_wt * d)).abs() < 1e-14);
        assert_eq!(hy.q, -q_p);
        let phi = q_p / omega / 0.65;
        let eta = 0.92 * (1.0 - 0.8 * (phi - 1.0) * (phi - 1.0));
        assert!((hy.eta_h - eta).abs() < 1e-15);
        let P_p = q_p * h_pump / eta * base(&p);
        assert!((hy.P_m + P_p).abs() < 1e-14);
    }

    #[test]
    fn power_exponent_near_four() {
        // d ln P_p/d ln omega at omega = 1, h_0 = 1: 4.16 (the static head
        // makes it far steeper than the cube of a pipe without lift).
        use crate::numerics::dual::Dual;
        let p = Parameters::default();
        let pump = PumpParams::default();
        let F = p.f_p1 + p.f_p2;
        let P = pump.steady_power(Dual::new(1.0, 1.0), 1.0, F, base(&p));
        let exponent = P.du / P.re;
        assert!((exponent - 4.16).abs() < 5e-3, "{exponent}");
    }
}
