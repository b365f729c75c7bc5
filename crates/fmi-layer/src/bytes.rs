//! Little-endian, fixed-layout byte writer and bounds-checked reader: the layer's serialized FMU
//! state (header, GUID, checksum) and models' own [`crate::Model::serialize`] payloads.

/// Appends little-endian values to a byte vector.
#[derive(Debug, Default)]
pub struct Writer(pub Vec<u8>);

impl Writer {
    /// Append raw bytes.
    pub fn bytes(&mut self, v: &[u8]) {
        self.0.extend_from_slice(v);
    }
    /// Append a `u8`.
    pub fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    /// Append a `u64`.
    pub fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// Append an `f64`.
    pub fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// Append an `i32`.
    pub fn i32(&mut self, v: i32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// Append a `u32`.
    pub fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// Append a Boolean as one byte, 0 or 1.
    pub fn bool(&mut self, v: bool) {
        self.0.push(u8::from(v));
    }
    /// Append a string: its length in bytes (`u32`), then its UTF-8 bytes. Strings of the
    /// layer are at most [`crate::table::STRING_MAX_BYTES`] long, so the length fits.
    pub fn str(&mut self, v: &str) {
        self.u32(u32::try_from(v.len()).unwrap_or(u32::MAX));
        self.bytes(v.as_bytes());
    }
}

/// Reads little-endian values from a byte slice; every failure names the field.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    /// A reader at the start of `bytes`.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes, at: 0 }
    }
    /// Read `n` raw bytes.
    pub fn bytes(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| {
            format!(
                "truncated at byte {} reading {what} ({n} bytes, {} left)",
                self.at,
                self.bytes.len() - self.at
            )
        })?;
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }
    /// Read `N` raw bytes as an array.
    pub fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        let mut out = [0; N];
        out.copy_from_slice(self.bytes(N, what)?);
        Ok(out)
    }
    fn take<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        self.array(what)
    }
    /// Bytes read so far.
    pub fn position(&self) -> usize {
        self.at
    }
    /// Read a `u8`.
    pub fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.take::<1>(what)?[0])
    }
    /// Read a `u64`.
    pub fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(what)?))
    }
    /// Read a finite `f64`.
    pub fn f64(&mut self, what: &str) -> Result<f64, String> {
        let v = f64::from_le_bytes(self.take(what)?);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("{what} = {v} is not finite"))
        }
    }
    /// Read an `i32`.
    pub fn i32(&mut self, what: &str) -> Result<i32, String> {
        Ok(i32::from_le_bytes(self.take(what)?))
    }
    /// Read a `u32`.
    pub fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(what)?))
    }
    /// Read a Boolean byte (0 or 1).
    pub fn bool(&mut self, what: &str) -> Result<bool, String> {
        match self.take::<1>(what)?[0] {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!("{what} = {b} is not a Boolean (0 or 1)")),
        }
    }
    /// Read a string written by [`Writer::str`]: at most [`crate::table::STRING_MAX_BYTES`]
    /// bytes of UTF-8 without NUL bytes.
    pub fn str(&mut self, what: &str) -> Result<String, String> {
        let n = self.u32(what)? as usize;
        if n > crate::table::STRING_MAX_BYTES {
            return Err(format!(
                "{what}: length {n} is longer than {} bytes",
                crate::table::STRING_MAX_BYTES
            ));
        }
        let b = self.bytes(n, what)?;
        let s = std::str::from_utf8(b).map_err(|_| format!("{what} is not valid UTF-8"))?;
        if s.contains('\0') {
            return Err(format!("{what} contains a NUL byte"));
        }
        Ok(s.to_string())
    }
    /// `Ok` when every byte was read.
    pub fn finish(&self) -> Result<(), String> {
        if self.at == self.bytes.len() {
            Ok(())
        } else {
            Err(format!(
                "{} trailing bytes after byte {}",
                self.bytes.len() - self.at,
                self.at
            ))
        }
    }
}
