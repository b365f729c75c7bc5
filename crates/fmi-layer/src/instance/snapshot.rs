//! FMU states: the snapshot of an instance ([`Snapshot`]), the instance's registry of them
//! (the `fmi2FMUstate` / `fmi3FMUState` pointers) and their serialized form.

use super::{Instance, LayerState};
use crate::bytes::{Reader, Writer};
use crate::guid::fnv1a_64;
use crate::state::{reachable, FmiState, Interface};
use crate::status::{FmiError, FmiResult, Status};
use crate::Model;

/// A saved FMU state (`fmi2FMUstate` points to one, owned by the instance's registry).
#[derive(Clone)]
pub struct Snapshot<M: Model> {
    model: M,
    layer: LayerState,
}

/// Magic bytes at the start of a serialized FMU state.
pub const STATE_MAGIC: [u8; 8] = *b"FMI2SLV\0";
/// Version of the serialized FMU state format this layer writes. Version 1 (without the
/// event and integrator-step times) is still read.
pub const STATE_FORMAT_VERSION: u32 = 2;
/// Size of the layer fields of a version-1 state: state u8, time f64, start time f64,
/// stop-time-defined u8, stop time f64, last step status u8.
const LAYER_BYTES_V1: usize = 1 + 8 + 8 + 1 + 8 + 1;
/// Size of the layer fields of a version-2 state: version 1's, then the time of the last
/// `EnterEventMode` f64 and those of the second-last and last `CompletedIntegratorStep` f64.
const LAYER_BYTES: usize = LAYER_BYTES_V1 + 3 * 8;

impl<M: Model> Instance<M> {
    // ---- FMU states -----------------------------------------------------------------

    /// A snapshot of the current instance.
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            model: self.model.clone(),
            layer: self.layer,
        }
    }

    /// Store a snapshot in the registry and return its address (the `fmi2FMUstate`).
    pub fn register(&mut self, snapshot: Snapshot<M>) -> *mut Snapshot<M> {
        let mut b = Box::new(snapshot);
        let p: *mut Snapshot<M> = &mut *b;
        self.snapshots.push(b);
        p
    }

    fn find(&self, addr: usize) -> FmiResult<usize> {
        self.snapshots
            .iter()
            .position(|s| std::ptr::from_ref::<Snapshot<M>>(&**s) as usize == addr)
            .ok_or_else(|| {
                FmiError::error(format!(
                    "FMU state 0x{addr:x} was not created by this instance (or was already freed)"
                ))
            })
    }

    /// Overwrite the registered snapshot at `addr` with `snapshot`.
    pub fn overwrite(&mut self, addr: usize, snapshot: Snapshot<M>) -> FmiResult {
        let i = self.find(addr)?;
        *self.snapshots[i] = snapshot;
        Ok(())
    }

    /// `fmi2SetFMUstate`: restore the registered snapshot at `addr`.
    pub fn restore(&mut self, addr: usize) -> FmiResult {
        let i = self.find(addr)?;
        let s = &self.snapshots[i];
        self.model = s.model.clone();
        self.layer = s.layer;
        // A deserialized state does not carry the resources directory: this instance's holds.
        self.model.set_resources(self.resources.as_deref());
        Ok(())
    }

    /// `fmi2FreeFMUstate`: drop the registered snapshot at `addr`.
    pub fn free_snapshot(&mut self, addr: usize) -> FmiResult {
        let i = self.find(addr)?;
        self.snapshots.swap_remove(i);
        Ok(())
    }

    /// Number of snapshots in the registry.
    pub fn snapshot_count(&self) -> usize {
        self.snapshots.len()
    }

    /// `fmi2SerializeFMUstate`: the bytes of the registered snapshot at `addr`.
    pub fn serialize_snapshot(&self, addr: usize) -> FmiResult<Vec<u8>> {
        let i = self.find(addr)?;
        Ok(serialize_snapshot(&self.guid, &self.snapshots[i]))
    }

    /// `fmi2DeSerializeFMUstate`: parse bytes made by [`Instance::serialize_snapshot`].
    pub fn deserialize_snapshot(&self, bytes: &[u8]) -> FmiResult<Snapshot<M>> {
        deserialize_snapshot(self.iface, &self.guid, bytes).map_err(FmiError::error)
    }
}

fn status_code(s: Status) -> u8 {
    s as u8
}

fn status_from_code(c: u8) -> Option<Status> {
    [
        Status::Ok,
        Status::Warning,
        Status::Discard,
        Status::Error,
        Status::Fatal,
    ]
    .get(usize::from(c))
    .copied()
}

/// Serialize a snapshot: magic, format version (u32), GUID (u32 length + bytes), payload length
/// (u64), payload = layer fields + model bytes, then FNV-1a 64 of everything before (u64).
/// Integers and floats are little-endian; floats are stored by their bits.
pub fn serialize_snapshot<M: Model>(guid: &str, s: &Snapshot<M>) -> Vec<u8> {
    let model = s.model.serialize();
    let mut w = Writer(Vec::with_capacity(64 + guid.len() + model.len()));
    w.bytes(&STATE_MAGIC);
    w.u32(STATE_FORMAT_VERSION);
    w.u32(guid.len() as u32);
    w.bytes(guid.as_bytes());
    w.u64((LAYER_BYTES + model.len()) as u64);
    let l = &s.layer;
    w.u8(l.state.code());
    w.f64(l.time);
    w.f64(l.start_time);
    w.bool(l.stop_time.is_some());
    w.f64(l.stop_time.unwrap_or(0.0));
    w.u8(status_code(l.last_step));
    w.f64(l.event_time);
    w.f64(l.completed[0]);
    w.f64(l.completed[1]);
    w.bytes(&model);
    let sum = fnv1a_64(&w.0);
    w.u64(sum);
    w.0
}

/// Parse bytes made by [`serialize_snapshot`]; every inconsistency is an error message.
pub fn deserialize_snapshot<M: Model>(
    iface: Interface,
    guid: &str,
    bytes: &[u8],
) -> Result<Snapshot<M>, String> {
    parse_snapshot(iface, guid, bytes).map_err(|e| {
        if e.starts_with("serialized FMU state") || e.starts_with("not a serialized") {
            e
        } else {
            format!("serialized FMU state: {e}")
        }
    })
}

fn parse_snapshot<M: Model>(
    iface: Interface,
    guid: &str,
    bytes: &[u8],
) -> Result<Snapshot<M>, String> {
    let mut r = Reader::new(bytes);
    let magic = r.array::<8>("magic")?;
    if magic != STATE_MAGIC {
        return Err("not a serialized FMU state of this FMU (wrong magic bytes)".into());
    }
    let version = r.u32("format version")?;
    let layer_bytes = match version {
        1 => LAYER_BYTES_V1,
        STATE_FORMAT_VERSION => LAYER_BYTES,
        _ => {
            return Err(format!(
                "serialized FMU state has format version {version}, this FMU reads versions 1 and {STATE_FORMAT_VERSION}"
            ))
        }
    };
    let guid_len = r.u32("GUID length")? as usize;
    let their = r.bytes(guid_len, "GUID")?;
    if their != guid.as_bytes() {
        return Err(format!(
            "serialized FMU state belongs to GUID {}, this FMU has GUID {guid}",
            String::from_utf8_lossy(their)
        ));
    }
    let payload_len = r.u64("payload length")?;
    let expected_total = u64::try_from(r.position())
        .ok()
        .and_then(|p| p.checked_add(payload_len))
        .and_then(|p| p.checked_add(8));
    if expected_total != Some(bytes.len() as u64) {
        return Err(format!(
            "serialized FMU state has {} bytes, its header announces a payload of {payload_len} bytes ({} in all)",
            bytes.len(),
            expected_total.map_or_else(|| "overflow".to_string(), |t| t.to_string())
        ));
    }
    let body_end = bytes.len() - 8;
    let mut sum_bytes = [0u8; 8];
    sum_bytes.copy_from_slice(&bytes[body_end..]);
    if u64::from_le_bytes(sum_bytes) != fnv1a_64(&bytes[..body_end]) {
        return Err("serialized FMU state is corrupted (checksum mismatch)".into());
    }
    let payload_len = payload_len as usize;
    if payload_len < layer_bytes {
        return Err(format!(
            "serialized FMU state payload of {payload_len} bytes is too short"
        ));
    }
    let mut code = r.u8("state")?;
    if version == 1 && iface.is_fmi3() && code == FmiState::Error.code() {
        // Version 1 put an FMI 3.0 instance in Error after a panic; FMI 3.0 has no such
        // state, and its error state is Terminated.
        code = FmiState::Terminated.code();
    }
    let state = FmiState::from_code(code)
        .filter(|s| s.bit() & reachable(iface) != 0)
        .ok_or_else(|| format!("serialized FMU state has an invalid state code {code}"))?;
    let time = r.f64("time")?;
    let start_time = r.f64("start time")?;
    let stop_defined = r.bool("stop time flag")?;
    let stop = r.f64("stop time")?;
    let last = r.u8("last step status")?;
    let last_step = status_from_code(last)
        .ok_or_else(|| format!("serialized FMU state has an invalid status code {last}"))?;
    let (event_time, completed) = if version == 1 {
        (f64::MIN, [f64::MIN; 2])
    } else {
        let event = r.f64("event time")?;
        (
            event,
            [
                r.f64("integrator step time")?,
                r.f64("integrator step time")?,
            ],
        )
    };
    let model_bytes = r.bytes(payload_len - layer_bytes, "model state")?;
    let model =
        M::deserialize(model_bytes).map_err(|e| format!("model state rejected: {}", e.message))?;
    Ok(Snapshot {
        model,
        layer: LayerState {
            state,
            time,
            start_time,
            stop_time: stop_defined.then_some(stop),
            last_step,
            event_time,
            completed,
        },
    })
}
