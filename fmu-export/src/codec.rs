//! The byte form of an FMU state (`fmi2SerializeFMUstate`): a self-checking frame
//! around the postcard encoding of a [`Snapshot`], so that a truncated, corrupted or
//! foreign blob is refused instead of restored.
//!
//! Layout (little endian):
//! `magic[8] | format u32 | guid_len u32 | guid | payload_len u64 | payload | fnv64 u64`,
//! where the checksum covers everything before it.

use crate::model::FmuModel;
use crate::snapshot::{Snapshot, State};

/// Identifies the frame.
pub const MAGIC: [u8; 8] = *b"BPVFMUS\0";
/// Bumped whenever the frame or the snapshot layout changes.
pub const FORMAT_VERSION: u32 = 3;

/// Encode a snapshot of the FMU with this GUID.
pub fn encode<M: FmuModel>(guid: &str, snapshot: &Snapshot<M>) -> Vec<u8> {
    // Only numbers, booleans, strings and enums: postcard cannot fail on these.
    let payload = postcard::to_stdvec(snapshot).expect("snapshot encodes");
    let mut out = Vec::with_capacity(8 + 4 + 4 + guid.len() + 8 + payload.len() + 8);
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let sum = fnv1a_64(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// Decode a blob; every way it can be wrong is a message.
pub fn decode<M: FmuModel>(guid: &str, bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let mut r = Reader { bytes, pos: 0 };
    if r.take(8)? != MAGIC {
        return Err("not an FMU state of this project (bad magic number)".into());
    }
    let version = u32::from_le_bytes(r.array()?);
    if version != FORMAT_VERSION {
        return Err(format!(
            "state format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let guid_len = u32::from_le_bytes(r.array()?) as usize;
    let their_guid = r.take(guid_len)?;
    if their_guid != guid.as_bytes() {
        return Err(format!(
            "the state belongs to another FMU (GUID {}, this FMU is {guid})",
            String::from_utf8_lossy(their_guid)
        ));
    }
    let payload_len = u64::from_le_bytes(r.array()?);
    let payload_len = usize::try_from(payload_len).map_err(|_| "payload length overflows")?;
    let payload = r.take(payload_len)?;
    let body_len = r.pos;
    let sum = u64::from_le_bytes(r.array()?);
    if r.pos != bytes.len() {
        return Err(format!(
            "{} trailing bytes after the state",
            bytes.len() - r.pos
        ));
    }
    if sum != fnv1a_64(&bytes[..body_len]) {
        return Err("checksum mismatch: the state is corrupted".into());
    }
    let snapshot: Snapshot<M> =
        postcard::from_bytes(payload).map_err(|e| format!("the state does not decode: {e}"))?;
    // fmi2GetFMUstate is refused in these machine states, so no genuine state holds them.
    if matches!(snapshot.state, State::Error | State::Fatal) {
        return Err(format!(
            "the state records machine state {:?}, which fmi2GetFMUstate never saves",
            snapshot.state
        ));
    }
    Ok(snapshot)
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| {
            format!(
                "truncated state: {} bytes, needed at least {}",
                self.bytes.len(),
                self.pos.saturating_add(n)
            )
        })?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let s = self.take(N)?;
        let mut a = [0; N];
        a.copy_from_slice(s);
        Ok(a)
    }
}

fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100000001b3)
    })
}
