//! The snapshot of an instance that an FMU state holds, and its versioned byte form.

use super::State;
use crate::{read_f64s, write_f64s, Model};

/// A copy of everything that determines the future of an instance, the state of the
/// call sequence included (restoring a copy restores the state machine too).
#[derive(Debug, Clone)]
pub struct Snapshot<M: Model> {
    pub(super) state: State,
    pub(super) values: Vec<f64>,
    pub(super) time: f64,
    pub(super) saved: M::Saved,
    pub(super) dirty: bool,
}

/// The serialised FMU state: the model's magic and version (u32), the variable count
/// (u32), the call state (u32, its [`State`] bit), the values, the time, a flag byte
/// (bit 0 dirty, the model's 7 flag bits above) and the model's bytes
/// ([`Model::write_saved`]), all little-endian.
impl<M: Model> Snapshot<M> {
    /// Serialised size in bytes.
    pub fn serialized_size() -> usize {
        8 + 4 + 4 + 4 + 8 * M::INFO.variables.len() + 8 + 1 + M::SAVED_SIZE
    }

    /// The versioned byte form.
    pub fn serialize(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(Self::serialized_size());
        out.extend_from_slice(M::INFO.state_magic);
        out.extend_from_slice(&M::INFO.state_version.to_le_bytes());
        out.extend_from_slice(&(self.values.len() as u32).to_le_bytes());
        out.extend_from_slice(&self.state.bit().to_le_bytes());
        write_f64s(&self.values, &mut out);
        out.extend_from_slice(&self.time.to_le_bytes());
        let flags_at = out.len();
        out.push(0);
        let flags = M::write_saved(&self.saved, &mut out);
        out[flags_at] = self.dirty as u8 | flags << 1;
        out
    }

    /// Reads the byte form back; checks magic, version and size.
    pub fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        let count = M::INFO.variables.len();
        if bytes.len() != Self::serialized_size() {
            return Err(format!(
                "serialized state has {} bytes, expected {}",
                bytes.len(),
                Self::serialized_size()
            ));
        }
        if &bytes[..8] != M::INFO.state_magic {
            return Err(format!("not a serialized {} state", M::INFO.identifier));
        }
        let u32_at = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
        let version = M::INFO.state_version;
        if u32_at(8) != version {
            return Err(format!(
                "serialized state version {} is not supported (expected {version})",
                u32_at(8)
            ));
        }
        if u32_at(12) as usize != count {
            return Err(format!(
                "serialized state has {} variables, expected {count}",
                u32_at(12)
            ));
        }
        let state = State::from_bit(u32_at(16))
            .ok_or_else(|| format!("serialized state has an unknown call state {}", u32_at(16)))?;
        let mut at = 20;
        let values = (0..count).map(|i| read_f64s::<1>(&bytes[at + 8 * i..])[0]).collect();
        at += 8 * count;
        let [time] = read_f64s::<1>(&bytes[at..]);
        at += 8;
        let flags = bytes[at];
        at += 1;
        Ok(Snapshot {
            state,
            values,
            time,
            saved: M::read_saved(flags >> 1, &bytes[at..])?,
            dirty: flags & 1 != 0,
        })
    }
}
