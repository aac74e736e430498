//! An FMU state: the part of an instance that fmi2GetFMUstate captures and
//! fmi2Reset renews, and its serialized form by value (magic, version, GUID,
//! state code, time, stop time, model bytes, checksum). Anything that does
//! not decode to a state of this FMU is refused with the reason, never
//! misread. Apart from the instance, so that the instance uses it and not
//! the other way round.

use crate::build_shared::{fnv1a64, FNV_BASIS};
use crate::codec::{Reader, Writer};
use crate::model::FmuModel;
use crate::state_machine::{Interface, State};

/// What an FMU state holds (the interface only to refuse a state of the
/// other interface).
#[derive(Clone)]
pub struct Sim<M> {
    pub(crate) model: M,
    pub(crate) interface: Interface,
    pub(crate) state: State,
    pub(crate) time: f64,
    pub(crate) stop_time: Option<f64>,
}

impl<M: FmuModel> Sim<M> {
    pub(crate) fn new(interface: Interface) -> Self {
        Sim {
            model: M::new(),
            interface,
            state: State::Instantiated,
            time: 0.0,
            stop_time: None,
        }
    }

    pub(crate) fn serialize(&self) -> Vec<u8> {
        let mut out = Vec::new();
        let mut w = Writer(&mut out);
        w.bytes(&M::STATE_MAGIC);
        w.u32(M::STATE_VERSION);
        w.u32(M::GUID.len() as u32);
        w.bytes(M::GUID.as_bytes());
        w.u8(self.state.code(self.interface));
        w.f64(self.time);
        w.u8(u8::from(self.stop_time.is_some()));
        w.f64(self.stop_time.unwrap_or(0.0));
        let mut model = Vec::new();
        self.model.serialize(&mut model);
        w.u64(model.len() as u64);
        w.bytes(&model);
        let checksum = fnv1a64(FNV_BASIS, &out);
        out.extend_from_slice(&checksum.to_le_bytes());
        out
    }

    pub(crate) fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        let magic = &M::STATE_MAGIC[..];
        if bytes.len() < magic.len() || &bytes[..magic.len()] != magic {
            return Err("not a serialized state of this FMU (wrong magic bytes)".into());
        }
        let (body, checksum) = bytes.split_at(bytes.len().saturating_sub(8).max(magic.len()));
        let mut r = Reader::new(&body[magic.len()..]);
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
        let model_len = r.u64()?;
        let model_bytes =
            r.take(usize::try_from(model_len).map_err(|_| "model length too large")?)?;
        if r.remaining() != 0 {
            return Err(format!("{} bytes after the model data", r.remaining()));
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
}
