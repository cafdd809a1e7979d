//! FMU state snapshots (`fmi2GetFMUstate`) and their byte format
//! (`fmi2SerializeFMUstate`).
//!
//! A snapshot holds everything needed for a bit-exact continuation: the
//! state-machine state it was taken in, the experiment, the time, the whole
//! [`Values`] store and the model's own [`CoSimModel::State`].
//!
//! Serialized layout (all integers little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `b"SPDYFMU2"` |
//! | 2 | format version ([`FORMAT_VERSION`]) |
//! | 2 | length `g` of the GUID |
//! | g | GUID of the FMU (UTF-8) |
//! | 8 | length `p` of the payload |
//! | p | payload: the snapshot in postcard encoding (f64 as IEEE bits) |
//! | 8 | FNV-1a 64 checksum of all preceding bytes |
//!
//! Deserialization checks size, magic, version, GUID, lengths and checksum
//! before decoding, and the decoded store against the variable table, so a
//! truncated, corrupted or foreign buffer gives a precise error.
//!
//! [`CoSimModel::State`]: crate::CoSimModel::State

use serde::{Deserialize, Serialize, de::DeserializeOwned};

use crate::model::Experiment;
use crate::state_machine::Phase;
use crate::values::Values;

const MAGIC: &[u8; 8] = b"SPDYFMU2";
/// Version of the serialized layout; bumped on any incompatible change.
pub const FORMAT_VERSION: u16 = 1;

/// One saved FMU state.
#[derive(Debug, Serialize, Deserialize)]
pub(crate) struct Snapshot<S> {
    pub(crate) phase: Phase,
    pub(crate) experiment: Experiment,
    pub(crate) time: f64,
    /// Whether initialization-mode values changed since the model last
    /// initialized from them.
    pub(crate) dirty: bool,
    pub(crate) values: Values,
    pub(crate) model: S,
}

fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Serializes `snapshot` of the FMU `guid`.
pub(crate) fn encode<S: Serialize>(guid: &str, snapshot: &Snapshot<S>) -> Result<Vec<u8>, String> {
    let payload =
        postcard::to_allocvec(snapshot).map_err(|e| format!("cannot encode the FMU state: {e}"))?;
    let guid_len =
        u16::try_from(guid.len()).map_err(|_| "GUID longer than 65535 bytes".to_string())?;
    let mut out = Vec::with_capacity(8 + 2 + 2 + guid.len() + 8 + payload.len() + 8);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&guid_len.to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let checksum = fnv1a64(&out);
    out.extend_from_slice(&checksum.to_le_bytes());
    Ok(out)
}

/// Reads `n` bytes at the cursor or fails naming `what` was truncated.
fn take<'a>(bytes: &mut &'a [u8], n: usize, what: &str) -> Result<&'a [u8], String> {
    if bytes.len() < n {
        return Err(format!("serialized FMU state truncated in the {what}"));
    }
    let (head, tail) = bytes.split_at(n);
    *bytes = tail;
    Ok(head)
}

fn take_array<const N: usize>(bytes: &mut &[u8], what: &str) -> Result<[u8; N], String> {
    let head = take(bytes, N, what)?;
    let mut a = [0; N];
    a.copy_from_slice(head);
    Ok(a)
}

/// Parses a buffer written by [`encode`] for the FMU `guid`.
pub(crate) fn decode<S: DeserializeOwned>(guid: &str, bytes: &[u8]) -> Result<Snapshot<S>, String> {
    let mut cursor = bytes;
    if take(&mut cursor, MAGIC.len(), "header")? != MAGIC {
        return Err("not a serialized FMU state of spurdyn-fmi2 (wrong magic)".into());
    }
    let version = u16::from_le_bytes(take_array(&mut cursor, "header")?);
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let guid_len = u16::from_le_bytes(take_array(&mut cursor, "header")?);
    let stored_guid = take(&mut cursor, usize::from(guid_len), "GUID")?;
    if stored_guid != guid.as_bytes() {
        return Err(format!(
            "serialized FMU state belongs to the FMU with GUID {:?}, not {guid:?}",
            String::from_utf8_lossy(stored_guid)
        ));
    }
    let payload_len = u64::from_le_bytes(take_array(&mut cursor, "header")?);
    let payload_len = usize::try_from(payload_len)
        .map_err(|_| "payload length does not fit in memory".to_string())?;
    let payload = take(&mut cursor, payload_len, "payload")?;
    let checksum = u64::from_le_bytes(take_array(&mut cursor, "checksum")?);
    if !cursor.is_empty() {
        return Err(format!(
            "serialized FMU state has {} bytes after its end (size {} given, {} expected)",
            cursor.len(),
            bytes.len(),
            bytes.len() - cursor.len()
        ));
    }
    if fnv1a64(&bytes[..bytes.len() - 8]) != checksum {
        return Err("serialized FMU state is corrupted (checksum mismatch)".into());
    }
    match postcard::take_from_bytes::<Snapshot<S>>(payload) {
        Ok((snapshot, [])) => Ok(snapshot),
        Ok((_, rest)) => Err(format!(
            "serialized FMU state payload has {} unread bytes",
            rest.len()
        )),
        Err(e) => Err(format!(
            "serialized FMU state payload cannot be decoded: {e}"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{RealVar, entry, real};

    fn sample() -> Snapshot<Vec<f64>> {
        let table = [entry(real("x").parameter().start(0.1), RealVar::new(0))];
        Snapshot {
            phase: Phase::StepComplete,
            experiment: Experiment::default(),
            time: 1.0 / 3.0,
            dirty: false,
            values: Values::new(&table),
            model: vec![f64::MIN_POSITIVE, -0.0, 1e300],
        }
    }

    #[test]
    fn roundtrip_is_bit_exact() {
        let s = sample();
        let bytes = encode("g", &s).unwrap();
        let back: Snapshot<Vec<f64>> = decode("g", &bytes).unwrap();
        assert_eq!(back.time.to_bits(), s.time.to_bits());
        assert!(back.values.bit_eq(&s.values));
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back.model), bits(&s.model));
        assert_eq!(back.phase, Phase::StepComplete);
    }

    #[test]
    fn every_kind_of_damage_is_detected() {
        let bytes = encode("g", &sample()).unwrap();
        let err = |b: &[u8], guid: &str| decode::<Vec<f64>>(guid, b).unwrap_err();
        assert!(err(&bytes, "other").contains("GUID"));
        assert!(err(&bytes[..5], "g").contains("truncated"));
        assert!(err(&bytes[..bytes.len() - 1], "g").contains("truncated"));
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(err(&longer, "g").contains("after its end"));
        let mut magic = bytes.clone();
        magic[0] ^= 1;
        assert!(err(&magic, "g").contains("magic"));
        let mut version = bytes.clone();
        version[8] = 9;
        assert!(err(&version, "g").contains("version"));
        for i in 20..bytes.len() {
            let mut flipped = bytes.clone();
            flipped[i] ^= 0x10;
            assert!(
                decode::<Vec<f64>>("g", &flipped).is_err(),
                "flip at {i} undetected"
            );
        }
    }
}
