//! The GUID of a model: a stable 128-bit FNV-1a hash of its interface.
//!
//! Everything that `modelDescription.xml` states about the interface (identity, capabilities,
//! units, default experiment, every variable with all its attributes, log categories) is fed to
//! the hash in a fixed, length-prefixed encoding. Any change of the interface changes the GUID;
//! the HTML documentation does not take part. The same function serves the XML generator and
//! `fmi2Instantiate`, so the two always agree.

use crate::logging::CATEGORIES;
use crate::table::{Causality, Initial, Kind, Variability};
use crate::Model;

const FNV128_OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
const FNV128_PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
const FNV64_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV64_PRIME: u64 = 0x0000_0100_0000_01b3;

/// FNV-1a, 64 bit, of `bytes` (used as the checksum of serialized FMU states).
pub fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(FNV64_OFFSET, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(FNV64_PRIME)
    })
}

/// Incremental FNV-1a, 128 bit, with a typed, length-prefixed encoding of values.
struct Hasher(u128);

impl Hasher {
    fn bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u128::from(b)).wrapping_mul(FNV128_PRIME);
        }
    }
    fn tag(&mut self, tag: u8) {
        self.bytes(&[tag]);
    }
    fn str(&mut self, s: &str) {
        self.tag(b's');
        self.bytes(&(s.len() as u64).to_le_bytes());
        self.bytes(s.as_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.tag(b'u');
        self.bytes(&v.to_le_bytes());
    }
    fn i64(&mut self, v: i64) {
        self.tag(b'i');
        self.bytes(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.tag(b'f');
        self.bytes(&v.to_bits().to_le_bytes());
    }
    fn opt_f64(&mut self, v: Option<f64>) {
        match v {
            Some(v) => self.f64(v),
            None => self.tag(b'-'),
        }
    }
    fn opt_i64(&mut self, v: Option<i64>) {
        match v {
            Some(v) => self.i64(v),
            None => self.tag(b'-'),
        }
    }
    fn opt_str(&mut self, v: Option<&str>) {
        match v {
            Some(v) => self.str(v),
            None => self.tag(b'-'),
        }
    }
}

fn causality_code(c: Causality) -> u64 {
    match c {
        Causality::Parameter => 1,
        Causality::CalculatedParameter => 2,
        Causality::Input => 3,
        Causality::Output => 4,
        Causality::Local => 5,
    }
}

fn variability_code(v: Variability) -> u64 {
    match v {
        Variability::Constant => 1,
        Variability::Fixed => 2,
        Variability::Tunable => 3,
        Variability::Discrete => 4,
        Variability::Continuous => 5,
    }
}

fn initial_code(i: Option<Initial>) -> u64 {
    match i {
        None => 0,
        Some(Initial::Exact) => 1,
        Some(Initial::Approx) => 2,
        Some(Initial::Calculated) => 3,
    }
}

/// The 128-bit interface hash of `M`.
pub fn interface_hash<M: Model>() -> u128 {
    let info = M::info();
    let mut h = Hasher(FNV128_OFFSET);
    h.str("fmi-layer interface v1");
    h.str(info.model_name);
    h.str(info.model_identifier);
    h.str(info.description);
    h.str(info.author);
    h.str(info.version);
    h.u64(u64::from(info.can_interpolate_inputs));
    h.u64(u64::from(info.max_output_derivative_order));
    h.f64(info.default_experiment.start_time);
    h.f64(info.default_experiment.stop_time);
    h.f64(info.default_experiment.step_size);
    h.u64(info.units.len() as u64);
    for u in info.units {
        h.str(u.name);
        for e in [u.kg, u.m, u.s, u.a, u.k, u.rad] {
            h.i64(i64::from(e));
        }
        h.f64(u.factor);
    }
    h.u64(CATEGORIES.len() as u64);
    for (name, description) in CATEGORIES {
        h.str(name);
        h.str(description);
    }
    let vars = M::variables();
    h.u64(vars.len() as u64);
    for v in vars {
        h.str(v.name);
        h.u64(u64::from(v.value_reference));
        h.str(v.description);
        h.u64(causality_code(v.causality));
        h.u64(variability_code(v.variability));
        h.u64(initial_code(v.initial));
        match v.kind {
            Kind::Real {
                start,
                unit,
                min,
                max,
            } => {
                h.tag(b'R');
                h.opt_f64(start);
                h.opt_str(unit);
                h.opt_f64(min);
                h.opt_f64(max);
            }
            Kind::Integer { start, min, max } => {
                h.tag(b'I');
                h.opt_i64(start.map(i64::from));
                h.opt_i64(min.map(i64::from));
                h.opt_i64(max.map(i64::from));
            }
            Kind::Boolean { start } => {
                h.tag(b'B');
                h.opt_i64(start.map(i64::from));
            }
            Kind::String { start } => {
                h.tag(b'S');
                h.opt_str(start);
            }
        }
        h.u64(v.depends_on.len() as u64);
        for &d in v.depends_on {
            h.u64(u64::from(d));
        }
    }
    h.0
}

/// The GUID of `M`, formatted `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` (lower-case hex).
/// Hashed once per model type and process (every instantiation compares it), then looked up.
pub fn guid<M: Model>() -> String {
    format_guid(interface_hash_cached::<M>())
}

/// Model types whose interface hash [`guid`] keeps (an FMU binary holds one or two).
const GUID_CACHE_TYPES: usize = 8;

/// [`interface_hash`] of `M`, computed once per model type and process. The cache is a
/// fixed array in static memory, without heap: an importer may `dlclose` the FMU binary, and
/// heap that only a static points to would then be lost. Beyond [`GUID_CACHE_TYPES`] types
/// (only in test binaries) the hash is computed at each call.
fn interface_hash_cached<M: Model>() -> u128 {
    use std::any::TypeId;
    use std::sync::Mutex;
    static KNOWN: Mutex<[Option<(TypeId, u128)>; GUID_CACHE_TYPES]> =
        Mutex::new([None; GUID_CACHE_TYPES]);
    let id = TypeId::of::<M>();
    let mut list = KNOWN
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some((_, h)) = list.iter().flatten().find(|(t, _)| *t == id) {
        return *h;
    }
    let h = interface_hash::<M>();
    if let Some(free) = list.iter_mut().find(|e| e.is_none()) {
        *free = Some((id, h));
    }
    h
}

/// Format 128 bits as `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`.
pub fn format_guid(x: u128) -> String {
    let hex = format!("{x:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv64_known_values() {
        assert_eq!(fnv1a_64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a_64(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn fnv128_known_value() {
        let mut h = Hasher(FNV128_OFFSET);
        h.bytes(b"a");
        assert_eq!(h.0, 0xd228_cb69_6f1a_8caf_7891_2b70_4e4a_8964);
    }

    #[test]
    fn guid_format() {
        let g = format_guid(0x0123_4567_89ab_cdef_0011_2233_4455_6677);
        assert_eq!(g, "{01234567-89ab-cdef-0011-223344556677}");
    }
}
