//! The model's part of an FMU state: every value, the tolerance and start
//! time, the running plant's dynamic state and the input ramps, and their
//! checks on the way back (a state that decodes must be one this plant can
//! be in).

use super::values::{is_extra_output, output_of};
use super::variables::{self, Var, VARIABLES};
use super::{vardef, Hydro, INPUTS, MIN_TOLERANCE};
use crate::plant::governor::Windup;
use crate::plant::simulator::DynamicState;
use crate::plant::system::uses_waterway;
use crate::plant::{PenstockModel, Simulator};
use fmi2_export::codec::{Reader, Writer};
use fmi2_export::model::FmuModel;

impl Hydro {
    /// `FmuModel::serialize`.
    pub(super) fn save(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        for v in self.values.0 {
            w.f64(v);
        }
        w.f64(self.tolerance);
        w.f64(self.start_time);
        w.u64(u64::from(self.model_exchange));
        match &self.sim {
            None => w.u64(0),
            Some(sim) => {
                let d = sim.save();
                w.u64(1);
                w.f64(d.t);
                w.f64(d.h_next);
                w.f64s(&d.x);
                w.u64(d.waves.len() as u64);
                for (t, [a, b]) in d.waves {
                    w.f64(t);
                    w.f64(a);
                    w.f64(b);
                }
                w.f64s(&d.wave_breaks);
                w.f64s(&d.pending_breaks);
                w.u64(d.windup.code());
                w.f64(d.switches_at.0);
                w.u64(u64::from(d.switches_at.1));
                w.f64(d.g_0);
                w.f64(d.omega_set);
            }
        }
        for x in self.ramps.rate.iter().chain(&self.ramps.anchor) {
            w.f64(*x);
        }
    }

    /// `FmuModel::deserialize`: garbage is refused with the reason.
    pub(super) fn load(bytes: &[u8]) -> Result<Self, String> {
        let mut r = Reader::new(bytes);
        let mut h = Hydro::new();
        for (v, d) in h.values.0.iter_mut().zip(VARIABLES) {
            *v = r.f64()?;
            let in_range = d.min.is_none_or(|m| *v >= m) && d.max.is_none_or(|m| *v <= m);
            if !v.is_finite() || !in_range {
                return Err(format!(
                    "serialized state holds {} = {v}, outside its range",
                    d.name
                ));
            }
        }
        h.tolerance = r.f64()?;
        if !(h.tolerance >= MIN_TOLERANCE && h.tolerance.is_finite()) {
            return Err(format!(
                "serialized state holds tolerance {:e}, outside [{MIN_TOLERANCE:e}, inf)",
                h.tolerance
            ));
        }
        h.start_time = r.f64()?;
        h.model_exchange = match r.u64()? {
            0 => false,
            1 => true,
            k => {
                return Err(format!(
                    "serialized state holds interface flag {k}, not 0 or 1"
                ))
            }
        };
        if r.u64()? == 1 {
            let t = r.f64()?;
            let h_next = r.f64()?;
            let x = r.f64s()?;
            let m = r.len(24)?;
            let waves = (0..m)
                .map(|_| Ok((r.f64()?, [r.f64()?, r.f64()?])))
                .collect::<Result<Vec<_>, String>>()?;
            let wave_breaks = r.f64s()?;
            let pending_breaks = r.f64s()?;
            let code = r.u64()?;
            let windup = Windup::from_code(code)
                .ok_or_else(|| format!("serialized state holds governor mode {code}, not 0..4"))?;
            let at = r.f64()?;
            let count = u32::try_from(r.u64()?)
                .map_err(|_| "serialized state holds a switch count beyond u32".to_string())?;
            let d = DynamicState {
                t,
                x,
                h_next,
                waves,
                wave_breaks,
                pending_breaks,
                windup,
                switches_at: (at, count),
                g_0: r.f64()?,
                omega_set: r.f64()?,
            };
            let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
            let times_ordered = |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]);
            let wave_times: Vec<f64> = d.waves.iter().map(|s| s.0).collect();
            if !(d.t.is_finite()
                && d.g_0.is_finite()
                && d.omega_set.is_finite()
                && finite(&d.x)
                && d.waves.iter().all(|(t, w)| t.is_finite() && finite(w))
                && [&wave_times, &d.wave_breaks, &d.pending_breaks]
                    .iter()
                    .all(|v| finite(v) && times_ordered(v)))
            {
                return Err("serialized state holds non-finite or unordered plant values".into());
            }
            let vals = &h.values;
            // The travelling wave's history ends where the plant is: it is
            // appended at every step (other penstocks keep only the start).
            let s = vals.structure(h.tolerance);
            let wave = s.penstock == PenstockModel::TravellingWave && uses_waterway(s.turbine);
            let newest = d.waves.last().map(|s| s.0).filter(|_| wave);
            let horizon = 2.0 * vals.v(Var::T_e);
            if newest.is_some_and(|tn| tn > d.t + 1e-9 * d.t.abs().max(1.0) || d.t - tn > horizon) {
                return Err(format!(
                    "serialized plant time {} s does not fit its wave history (newest sample at {} s)",
                    d.t,
                    newest.unwrap_or(f64::NAN)
                ));
            }
            h.sim = Some(Simulator::resume(
                vals.parameters(),
                h.structure(),
                vals.inputs(),
                &d,
            )?);
        }
        for x in h.ramps.rate.iter_mut().chain(h.ramps.anchor.iter_mut()) {
            *x = r.f64()?;
            if !x.is_finite() {
                return Err("serialized state holds a non-finite input derivative".into());
            }
        }
        r.finish()?;
        // Each finite on its own, a value and a ramp can still overflow.
        let t = h.now();
        if let Some(i) = (0..INPUTS.len()).find(|&i| !h.input_at(i, t).is_finite()) {
            return Err(format!(
                "serialized state gives input {} = {} at t = {t} s on its ramp: not finite",
                VARIABLES[INPUTS[i] as usize].name,
                h.input_at(i, t)
            ));
        }
        h.push_inputs();
        // Finite but absurd values (a flow of 1e190, a far input ramp) would
        // put NaN into the outputs: not a state this plant can be in.
        if let Some(sim) = &h.sim {
            let o = sim.outputs();
            let outputs_finite = VARIABLES
                .iter()
                .zip(variables::VARS)
                .filter(|(d, v)| d.causality == vardef::Causality::Output && !is_extra_output(**v))
                .all(|(_, &v)| output_of(&o, v).is_finite());
            if !outputs_finite || sim.derivatives().iter().any(|x| !x.is_finite()) {
                return Err(
                    "serialized state gives non-finite outputs or derivatives: not a state of this plant"
                        .into(),
                );
            }
        }
        Ok(h)
    }
}
