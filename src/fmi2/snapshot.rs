//! The serialized FMU state, by value: magic, version, GUID, state code,
//! time, stop time, model bytes, checksum. Anything that does not decode to
//! a state of this FMU is refused with the reason, never misread.

use super::build_shared::{fnv1a64, FNV_BASIS};
use super::instance::Sim;
use super::model::FmuModel;
use super::state_machine::State;

const MAGIC: &[u8; 8] = b"VSHPSTAT";

pub(super) fn serialize<M: FmuModel>(sim: &Sim<M>) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&M::STATE_VERSION.to_le_bytes());
    out.extend_from_slice(&(M::GUID.len() as u32).to_le_bytes());
    out.extend_from_slice(M::GUID.as_bytes());
    out.push(sim.state.code(sim.interface));
    out.extend_from_slice(&sim.time.to_le_bytes());
    out.push(u8::from(sim.stop_time.is_some()));
    out.extend_from_slice(&sim.stop_time.unwrap_or(0.0).to_le_bytes());
    let mut model = Vec::new();
    sim.model.serialize(&mut model);
    out.extend_from_slice(&(model.len() as u64).to_le_bytes());
    out.extend_from_slice(&model);
    let checksum = fnv1a64(FNV_BASIS, &out);
    out.extend_from_slice(&checksum.to_le_bytes());
    out
}

/// Reads fields front to back; running short is an error, not a panic.
struct Reader<'a>(&'a [u8]);

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.0.len() < n {
            return Err("truncated".into());
        }
        let (head, tail) = self.0.split_at(n);
        self.0 = tail;
        Ok(head)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }

    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.array::<1>()?[0])
    }

    fn u32(&mut self) -> Result<u32, String> {
        self.array().map(u32::from_le_bytes)
    }

    fn f64(&mut self) -> Result<f64, String> {
        self.array().map(f64::from_le_bytes)
    }
}

pub(super) fn deserialize<M: FmuModel>(bytes: &[u8]) -> Result<Sim<M>, String> {
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err("not a serialized state of this FMU (wrong magic bytes)".into());
    }
    let (body, checksum) = bytes.split_at(bytes.len().saturating_sub(8).max(MAGIC.len()));
    let mut r = Reader(&body[MAGIC.len()..]);
    let version = r.u32()?;
    if version != M::STATE_VERSION {
        return Err(format!(
            "format version {version}, this FMU reads version {}",
            M::STATE_VERSION
        ));
    }
    if checksum.len() != 8 || fnv1a64(FNV_BASIS, body).to_le_bytes() != checksum {
        return Err("checksum mismatch (corrupted or truncated)".into());
    }
    let guid_len = r.u32()? as usize;
    let guid = r.take(guid_len)?;
    if guid != M::GUID.as_bytes() {
        return Err(format!(
            "state of another FMU (GUID {}), this is {}",
            String::from_utf8_lossy(guid),
            M::GUID
        ));
    }
    let (state, interface) = State::from_code(r.u8()?).ok_or("unknown state code")?;
    let time = r.f64()?;
    let stop_time = match r.u8()? {
        0 => {
            r.f64()?;
            None
        }
        1 => Some(r.f64()?),
        _ => return Err("bad stop-time flag".into()),
    };
    let model_len = u64::from_le_bytes(r.array()?);
    let model_bytes = r.take(usize::try_from(model_len).map_err(|_| "model length too large")?)?;
    if !r.0.is_empty() {
        return Err(format!("{} bytes after the model data", r.0.len()));
    }
    if !time.is_finite() {
        return Err("time is not finite".into());
    }
    let model = M::deserialize(model_bytes).map_err(|e| format!("model data: {e}"))?;
    Ok(Sim {
        model,
        interface,
        state,
        time,
        stop_time,
    })
}
