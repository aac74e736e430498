//! The converter of a variable speed unit (docs/model.md §13) as an FMI 2.0
//! Co-Simulation FMU (Generator.fmu), for coupling with VSHP.fmu (internal
//! shaft: VSHP owns the inertia) and a grid model.
//!
//! Inputs: grid frequency `f_grid`, set-point `P_ref`, turbine speed `omega`,
//! the turbine's capability `P_avail` and mechanical power `P_turbine`, the
//! pump's zone `P_pump_min`, `P_pump_max`. The set-point gets a droop share on the
//! frequency deviation (with a dead band), bounded by `P_avail` except for a
//! timed boost, and a virtual inertia share on the filtered frequency's
//! derivative, and, when the frequency falls to `f_ffr`, a fast frequency
//! reserve (a step of `P_ffr`, held, then ramped back); it is limited by the
//! rating and by a speed guard that takes the power down to the turbine's as
//! the shaft slows towards `omega_trip`, and the drawn power `P_g` follows it
//! through a rate-limited first-order lag; the grid receives `P_e = P_g`
//! (lossless).
//! A negative `P_ref` is pump mode (inputs `P_pump_min`, `P_pump_max`: the
//! pump's zone of absorbed power): the same set-point, limited to the zone
//! and the rating, without the speed guard, the capability bound and `P_min`.
//! The physics is in [`converter`]; every FMI rule is checked by the generic
//! layer `fmi2-export`, the integrator is the `numerics` crate's. Only
//! `exports`, the expansion of the export macro, is `unsafe`.
#![deny(unsafe_code)]

#[forbid(unsafe_code)]
pub mod converter;
/// The interface table, a crate of its own so that build.rs can read it.
pub use generator_variables as variables;

use converter::{Boost, Ffr, Inputs, Params, Signals, NX, P_G as X_P_G};
use fmi2_export::codec::{Reader, Writer};
use fmi2_export::model::{FmuModel, Phase, StepStatus};
use fmi2_export::vardef::VarDef;

use variables::*;

const N: usize = VARIABLES.len();

/// Relative and absolute tolerance when the host gives none.
const DEFAULT_TOLERANCE: f64 = 1e-6;

/// The inputs, in the order of `rate`/`anchor`.
const INPUTS: [u32; NU] = [
    F_GRID, P_REF, OMEGA, P_AVAIL, P_TURBINE, P_PUMP_MIN, P_PUMP_MAX,
];
const NU: usize = 7;

#[derive(Clone, Debug, PartialEq)]
pub struct Converter {
    /// Parameters and inputs by value reference (outputs unused).
    values: [f64; N],
    /// fmi2SetRealInputDerivatives: input i is `values + rate*(t - anchor)`;
    /// fmi2SetReal of an input resets its rate to zero.
    rate: [f64; NU],
    anchor: [f64; NU],
    /// The state (filtered frequency, drawn power; the boost of the
    /// capability bound, the FFR), valid once initialised.
    x: [f64; NX],
    boost: Boost,
    ffr: Ffr,
    time: f64,
    tolerance: f64,
    /// The integrator's step proposal, kept so a restored state continues bit for bit.
    h_next: f64,
    initialised: bool,
}

impl Converter {
    fn v(&self, vr: u32) -> f64 {
        self.values[vr as usize]
    }

    fn params(values: &[f64; N]) -> Params {
        let v = |vr: u32| values[vr as usize];
        Params {
            K_f: v(K_F),
            dz: v(DZ),
            H_v: v(H_V),
            T_f: v(T_F),
            T_p: v(T_P),
            P_min: v(P_MIN),
            P_max: v(P_MAX),
            omega_guard: v(OMEGA_GUARD),
            omega_trip: v(OMEGA_TRIP),
            P_rate: v(P_RATE),
            t_boost: v(T_BOOST),
            P_rate_back: v(P_RATE_BACK),
            P_ffr: v(P_FFR),
            f_ffr: v(F_FFR),
            t_ffr_hold: v(T_FFR_HOLD),
            ffr_ramp: v(FFR_RAMP),
            t_ffr_rearm: v(T_FFR_REARM),
            pump_margin: v(PUMP_MARGIN),
        }
    }

    /// The built-in set-point step, active from `t_step` on.
    fn p_step_at(&self, t: f64) -> f64 {
        if t >= self.v(T_STEP) - 1e-9 {
            self.v(P_STEP)
        } else {
            0.0
        }
    }

    /// The inputs at `t` on their ramps, the built-in step added to `P_ref`.
    fn inputs_at(&self, t: f64) -> Inputs {
        let u = |i: usize| self.v(INPUTS[i]) + self.rate[i] * (t - self.anchor[i]);
        Inputs {
            f_grid: u(0),
            P_ref: u(1) + self.p_step_at(t),
            omega: u(2),
            P_avail: u(3),
            P_turbine: u(4),
            P_pump_min: u(5),
            P_pump_max: u(6),
        }
    }

    fn rates(&self) -> Inputs {
        Inputs {
            f_grid: self.rate[0],
            P_ref: self.rate[1],
            omega: self.rate[2],
            P_avail: self.rate[3],
            P_turbine: self.rate[4],
            P_pump_min: self.rate[5],
            P_pump_max: self.rate[6],
        }
    }

    /// The state: the running one, or before initialisation the equilibrium
    /// the start would take at the present values.
    fn state(&self) -> ([f64; NX], Boost, Ffr) {
        if self.initialised {
            (self.x, self.boost, self.ffr)
        } else {
            Self::params(&self.values).equilibrium(&self.inputs_at(self.time), self.time)
        }
    }

    fn signals(&self) -> (Signals, [f64; NX], Boost, Inputs) {
        let (x, boost, ffr) = self.state();
        let u = self.inputs_at(self.time);
        let p = Self::params(&self.values);
        let (cap, share) = (boost.cap(&p, self.time), ffr.share(&p, self.time));
        (p.signals(&u, &x, cap, share), x, boost, u)
    }

    /// Integrates over [t0, t1], inside which the inputs are smooth.
    fn advance(&mut self, t0: f64, t1: f64) -> Result<(), String> {
        let p = Self::params(&self.values);
        let u0 = self.inputs_at(t0);
        converter::advance(
            &p,
            u0,
            self.rates(),
            t0,
            t1,
            &mut self.x,
            &mut self.boost,
            &mut self.ffr,
            self.tolerance,
            &mut self.h_next,
        )
    }
}

impl FmuModel for Converter {
    const VARIABLES: &'static [VarDef] = VARIABLES;
    const GUID: &'static str = env!("GENERATOR_GUID");
    const CAN_INTERPOLATE_INPUTS: bool = true;
    /// The magic of the states VSHP.fmu writes too, so that the states stay
    /// byte for byte those of earlier versions.
    const STATE_MAGIC: [u8; 8] = *b"VSHPSTAT";
    /// 5: the pump's zone as inputs (4: the FFR's state).
    const STATE_VERSION: u32 = 5;

    fn new() -> Self {
        let mut values = [0.0; N];
        for (v, d) in values.iter_mut().zip(VARIABLES) {
            *v = d.start.unwrap_or(0.0);
        }
        Converter {
            values,
            rate: [0.0; NU],
            anchor: [0.0; NU],
            x: [0.0; NX],
            boost: Boost::Armed,
            ffr: Ffr::Armed,
            time: 0.0,
            tolerance: DEFAULT_TOLERANCE,
            h_next: 0.0,
            initialised: false,
        }
    }

    fn get_real(&mut self, vr: u32) -> Result<f64, String> {
        let (s, x, boost, u) = self.signals();
        Ok(match vr {
            P_G | P_E => x[X_P_G],
            P_SUST => s.P_sust,
            BOOST_REMAINING => boost.remaining(&Self::params(&self.values), self.time),
            P_STAR => s.P_star,
            P_DROOP => s.P_droop,
            P_INERTIA => s.P_inertia,
            P_FFR_OUT => s.P_ffr,
            P_LIM => s.P_lim,
            F_M => x[converter::F_M],
            T_G => x[X_P_G] / u.omega.max(1e-6),
            F_GRID => u.f_grid,
            P_REF => u.P_ref - self.p_step_at(self.time),
            OMEGA => u.omega,
            vr => self.v(vr),
        })
    }

    /// A tunable parameter changed between steps must keep the settings
    /// consistent; before initialisation the check waits for the end of it,
    /// so that parameters can be set in any order.
    fn set_real(&mut self, vr: u32, value: f64, phase: Phase) -> Result<(), String> {
        let mut next = self.values;
        next[vr as usize] = value;
        if phase == Phase::Stepping {
            Self::params(&next).check()?;
        }
        if let Some(i) = INPUTS.iter().position(|&u| u == vr) {
            self.rate[i] = 0.0;
            self.anchor[i] = self.time;
        }
        self.values = next;
        Ok(())
    }

    fn set_input_derivative(&mut self, vr: u32, rate: f64, _phase: Phase) -> Result<(), String> {
        let i = INPUTS
            .iter()
            .position(|&u| u == vr)
            .ok_or("not an input of this model")?;
        // Re-anchored at the present time on the present (possibly ramped) value.
        let t = self.time;
        self.values[vr as usize] += self.rate[i] * (t - self.anchor[i]);
        self.rate[i] = rate;
        self.anchor[i] = t;
        Ok(())
    }

    fn get_integer(&mut self, _vr: u32) -> Result<i32, String> {
        Err("Generator.fmu has no Integer variables".into())
    }

    fn set_integer(&mut self, _vr: u32, _value: i32, _phase: Phase) -> Result<(), String> {
        Err("Generator.fmu has no Integer variables".into())
    }

    fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64) {
        self.tolerance = tolerance
            .filter(|t| *t > 0.0 && t.is_finite())
            .unwrap_or(DEFAULT_TOLERANCE);
        self.time = start_time;
    }

    /// Starts in equilibrium: filter settled on f_grid, P_g at the limited set-point.
    fn exit_initialization(&mut self, log: &mut dyn FnMut(&str)) -> Result<(), String> {
        Self::params(&self.values).check()?;
        self.anchor = [self.time; NU];
        (self.x, self.boost, self.ffr) = self.state();
        self.initialised = true;
        let (s, x, _, u) = self.signals();
        log(&if u.pumping() {
            format!(
                "converter starts pumping at P_g = {} (P* = {}, absorbed power within [{}, {}])",
                x[X_P_G],
                s.P_star,
                u.P_pump_min,
                u.P_pump_max.min(Self::params(&self.values).P_max)
            )
        } else {
            format!(
                "converter starts at P_g = {} (P* = {}, upper limit {} at omega = {})",
                x[X_P_G], s.P_star, s.P_lim, u.omega
            )
        });
        Ok(())
    }

    fn do_step(
        &mut self,
        t: f64,
        h: f64,
        _log: &mut dyn FnMut(&str),
    ) -> Result<StepStatus, String> {
        if !self.initialised {
            return Err("the converter is not initialised".into());
        }
        // Split the step at the built-in set-point step so that it lands exactly.
        let t_s = self.v(T_STEP);
        let saved = (self.x, self.boost, self.ffr, self.h_next);
        let result = if t < t_s - 1e-9 && t_s < t + h - 1e-9 {
            self.advance(t, t_s).and_then(|()| self.advance(t_s, t + h))
        } else {
            self.advance(t, t + h)
        };
        if let Err(e) = result {
            (self.x, self.boost, self.ffr, self.h_next) = saved;
            return Err(e);
        }
        self.time = t + h;
        Ok(StepStatus::Ok)
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        let scalars = [self.time, self.tolerance, self.h_next];
        let mut w = Writer(out);
        self.values
            .iter()
            .chain(&self.rate)
            .chain(&self.anchor)
            .chain(&self.x)
            .chain(&boost_to_floats(&self.boost))
            .chain(&ffr_to_floats(&self.ffr))
            .chain(&scalars)
            .for_each(|&v| w.f64(v));
        w.u8(u8::from(self.initialised));
    }

    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        const FLOATS: usize = N + NU + NU + NX + NB + NF + 3;
        if bytes.len() != 8 * FLOATS + 1 || bytes[8 * FLOATS] > 1 {
            return Err(format!(
                "{} bytes, expected {} ending in 0 or 1",
                bytes.len(),
                8 * FLOATS + 1
            ));
        }
        let mut r = Reader::new(bytes);
        let f = (0..FLOATS)
            .map(|_| r.f64())
            .collect::<Result<Vec<f64>, _>>()?;
        if let Some(v) = f.iter().find(|v| !v.is_finite()) {
            return Err(format!("serialized state holds the non-finite value {v}"));
        }
        let mut c = Converter::new();
        c.values.copy_from_slice(&f[..N]);
        for (v, d) in c.values.iter().zip(VARIABLES) {
            let in_range = d.min.is_none_or(|m| *v >= m) && d.max.is_none_or(|m| *v <= m);
            if !in_range {
                return Err(format!(
                    "serialized state holds {} = {v}, outside its range",
                    d.name
                ));
            }
        }
        Self::params(&c.values).check()?;
        let mut rest = f[N..].iter().copied();
        for v in c.rate.iter_mut().chain(&mut c.anchor).chain(&mut c.x) {
            *v = rest.next().expect("counted");
        }
        let b: [f64; NB] = std::array::from_fn(|_| rest.next().expect("counted"));
        c.boost = boost_from_floats(b)?;
        c.ffr = ffr_from_floats(std::array::from_fn(|_| rest.next().expect("counted")))?;
        [c.time, c.tolerance, c.h_next] = std::array::from_fn(|_| rest.next().expect("counted"));
        if c.tolerance <= 0.0 {
            return Err(format!(
                "serialized tolerance {} is not positive",
                c.tolerance
            ));
        }
        c.initialised = bytes[8 * FLOATS] == 1;
        Ok(c)
    }
}

/// The boost in the serialized state: a code and its times and cap.
const NB: usize = 4;

fn boost_to_floats(b: &Boost) -> [f64; NB] {
    match *b {
        Boost::Armed => [0.0; NB],
        Boost::Hold { since } => [1.0, since, 0.0, 0.0],
        Boost::Back {
            at,
            cap,
            below_since,
        } => match below_since {
            None => [2.0, at, cap, 0.0],
            Some(s) => [3.0, at, cap, s],
        },
    }
}

fn boost_from_floats(b: [f64; NB]) -> Result<Boost, String> {
    let [code, t, cap, s] = b;
    match code {
        0.0 => Ok(Boost::Armed),
        1.0 => Ok(Boost::Hold { since: t }),
        2.0 | 3.0 if cap >= 0.0 => Ok(Boost::Back {
            at: t,
            cap,
            below_since: (code == 3.0).then_some(s),
        }),
        _ => Err(format!(
            "serialized boost {b:?} is not one of the converter's boost states"
        )),
    }
}

/// The FFR in the serialized state: a code and its time.
const NF: usize = 2;

fn ffr_to_floats(f: &Ffr) -> [f64; NF] {
    match *f {
        Ffr::Armed => [0.0; NF],
        Ffr::Active { since } => [1.0, since],
        Ffr::Spent { ended } => [2.0, ended],
    }
}

fn ffr_from_floats(f: [f64; NF]) -> Result<Ffr, String> {
    match f {
        [0.0, _] => Ok(Ffr::Armed),
        [1.0, since] => Ok(Ffr::Active { since }),
        [2.0, ended] => Ok(Ffr::Spent { ended }),
        _ => Err(format!(
            "serialized FFR {f:?} is not one of the converter's FFR states"
        )),
    }
}

/// The fmi2* and fmi3* symbols, only in the nested FMU build (see build.rs).
#[cfg(feature = "fmu-exports")]
#[allow(unsafe_code)]
pub mod exports {
    fmi2_export::export_fmi2!(crate::Converter);
    fmi2_export::export_fmi3!(crate::Converter);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stepped(c: &mut Converter, t_end: f64) {
        let n = (t_end / 0.02).round() as usize;
        for k in 0..n {
            c.do_step(k as f64 * 0.02, 0.02, &mut |_| {}).unwrap();
        }
    }

    #[test]
    fn built_in_step_lands_and_state_round_trips() {
        let mut c = Converter::new();
        c.set_real(P_STEP, 0.4, Phase::Setup).unwrap();
        c.exit_initialization(&mut |_| {}).unwrap();
        assert_eq!(c.get_real(P_G).unwrap(), 0.5);
        stepped(&mut c, 10.0);
        assert!((c.get_real(P_G).unwrap() - 0.9).abs() < 1e-9);
        assert_eq!(c.get_real(P_REF).unwrap(), 0.5);
        let mut bytes = Vec::new();
        c.serialize(&mut bytes);
        assert_eq!(Converter::deserialize(&bytes).unwrap(), c);
        assert!(Converter::deserialize(&bytes[1..]).is_err());
    }

    #[test]
    fn the_boost_round_trips_in_every_phase_and_garbage_is_refused() {
        let mut c = Converter::new();
        c.set_real(P_AVAIL, 0.55, Phase::Setup).unwrap();
        c.exit_initialization(&mut |_| {}).unwrap();
        c.set_real(F_GRID, 0.99, Phase::Stepping).unwrap();
        let mut phases = Vec::new();
        for t_end in [1.0, 11.0, 12.0] {
            let t0 = c.time;
            let n = ((t_end - t0) / 0.02).round() as usize;
            for k in 0..n {
                c.do_step(t0 + k as f64 * 0.02, 0.02, &mut |_| {}).unwrap();
            }
            if t_end == 11.0 {
                c.set_real(F_GRID, 1.0, Phase::Stepping).unwrap();
            }
            let mut bytes = Vec::new();
            c.serialize(&mut bytes);
            assert_eq!(Converter::deserialize(&bytes).unwrap(), c);
            phases.push(boost_to_floats(&c.boost)[0]);
        }
        // Hold; ramping back, above the bound; back at or below it.
        assert_eq!(phases, [1.0, 2.0, 3.0]);
        for bad in [
            [4.0, 0.0, 0.0, 0.0],
            [2.0, 1.0, -0.1, 0.0],
            [0.5, 0.0, 0.0, 0.0],
        ] {
            assert!(boost_from_floats(bad).is_err(), "{bad:?}");
        }
    }

    /// Held, ramping back, spent, armed again (t_ffr_rearm 1 s): each round
    /// trips; codes that are no FFR state are refused.
    #[test]
    fn the_ffr_round_trips_in_every_phase_and_garbage_is_refused() {
        let mut c = Converter::new();
        for (vr, v) in [(P_FFR, 0.1), (T_FFR_HOLD, 1.0), (T_FFR_REARM, 1.0)] {
            c.set_real(vr, v, Phase::Setup).unwrap();
        }
        c.exit_initialization(&mut |_| {}).unwrap();
        let mut codes = Vec::new();
        for (t_end, f) in [(0.5, 0.99), (1.5, 0.99), (6.5, 1.0), (7.5, 1.0)] {
            c.set_real(F_GRID, f, Phase::Stepping).unwrap();
            let t0 = c.time;
            for k in 0..((t_end - t0) / 0.02).round() as usize {
                c.do_step(t0 + k as f64 * 0.02, 0.02, &mut |_| {}).unwrap();
            }
            let mut bytes = Vec::new();
            c.serialize(&mut bytes);
            assert_eq!(Converter::deserialize(&bytes).unwrap(), c);
            codes.push(ffr_to_floats(&c.ffr)[0]);
        }
        // Held to 1 s, ramped back to 6 s, armed again at 7 s.
        assert_eq!(codes, [1.0, 1.0, 2.0, 0.0]);
        for bad in [[3.0, 0.0], [0.5, 1.0], [-1.0, 0.0]] {
            assert!(ffr_from_floats(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn inconsistent_guard_is_refused_between_steps_and_leaves_the_state() {
        let mut c = Converter::new();
        c.exit_initialization(&mut |_| {}).unwrap();
        let before = c.clone();
        let e = c.set_real(OMEGA_TRIP, 0.95, Phase::Stepping).unwrap_err();
        assert!(
            e.contains("omega_trip = 0.95") && e.contains("omega_guard = 0.9"),
            "{e}"
        );
        assert_eq!(c, before);
    }

    #[test]
    fn input_ramp_of_the_frequency_gives_the_inertia_share() {
        let mut c = Converter::new();
        c.set_real(K_F, 0.0, Phase::Setup).unwrap();
        c.set_real(H_V, 4.0, Phase::Setup).unwrap();
        c.setup_experiment(Some(1e-10), 0.0);
        c.exit_initialization(&mut |_| {}).unwrap();
        c.set_input_derivative(F_GRID, -0.005, Phase::Stepping)
            .unwrap();
        stepped(&mut c, 2.0);
        // -2 * 4 * (-0.005) = 0.04 on top of P_ref = 0.5.
        assert!((c.get_real(P_INERTIA).unwrap() - 0.04).abs() < 1e-9);
        assert!((c.get_real(P_G).unwrap() - 0.54).abs() < 1e-8);
        assert!((c.get_real(F_GRID).unwrap() - 0.99).abs() < 1e-12);
    }

    /// Below omega_trip the limit is the turbine's power on its ramp: 0.5 +
    /// 0.1*2 = 0.7 at 2 s, P_g behind it by the lag's 0.1 s * 0.1 pu/s.
    #[test]
    fn the_guard_follows_a_ramp_of_p_turbine_below_omega_trip() {
        let mut c = Converter::new();
        c.set_real(P_REF, 0.9, Phase::Setup).unwrap();
        c.set_real(OMEGA, 0.7, Phase::Setup).unwrap();
        c.set_real(P_TURBINE, 0.5, Phase::Setup).unwrap();
        c.setup_experiment(Some(1e-10), 0.0);
        c.exit_initialization(&mut |_| {}).unwrap();
        assert_eq!(c.get_real(P_G).unwrap(), 0.5);
        c.set_input_derivative(P_TURBINE, 0.1, Phase::Stepping)
            .unwrap();
        stepped(&mut c, 2.0);
        assert!((c.get_real(P_LIM).unwrap() - 0.7).abs() < 1e-12);
        assert!((c.get_real(P_G).unwrap() - 0.69).abs() < 1e-8);
    }
}
