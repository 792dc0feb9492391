//! Bounds-checked little-endian reading for the archive's entries.

use super::ArchiveError;

pub(crate) struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
    entry: &'static str,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8], entry: &'static str) -> Self {
        Reader {
            bytes,
            pos: 0,
            entry,
        }
    }

    pub fn error(&self, what: &'static str) -> ArchiveError {
        ArchiveError::Malformed {
            entry: self.entry,
            offset: self.pos,
            what,
        }
    }

    pub fn bytes(&mut self, n: usize) -> Result<&'a [u8], ArchiveError> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| self.error("unexpected end of entry"))?;
        let out = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(out)
    }

    pub fn u8(&mut self) -> Result<u8, ArchiveError> {
        Ok(self.bytes(1)?[0])
    }

    pub fn u16(&mut self) -> Result<u16, ArchiveError> {
        let b = self.bytes(2)?;
        Ok(u16::from_le_bytes([b[0], b[1]]))
    }

    pub fn i16(&mut self) -> Result<i16, ArchiveError> {
        Ok(self.u16()? as i16)
    }

    pub fn u32(&mut self) -> Result<u32, ArchiveError> {
        let b = self.bytes(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    pub fn f32(&mut self) -> Result<f32, ArchiveError> {
        let v = f32::from_bits(self.u32()?);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.error("number is not finite"))
        }
    }

    /// A string of at most 255 bytes, preceded by its length.
    pub fn str8(&mut self) -> Result<&'a str, ArchiveError> {
        let n = self.u8()? as usize;
        let b = self.bytes(n)?;
        std::str::from_utf8(b).map_err(|_| self.error("string is not UTF-8"))
    }

    pub fn finish(&self) -> Result<(), ArchiveError> {
        if self.pos == self.bytes.len() {
            Ok(())
        } else {
            Err(self.error("trailing bytes"))
        }
    }
}

/// Little-endian writing, the mirror of [`Reader`].
#[cfg(feature = "write")]
#[derive(Default)]
pub(crate) struct Writer {
    pub out: Vec<u8>,
}

#[cfg(feature = "write")]
impl Writer {
    pub fn u8(&mut self, v: u8) {
        self.out.push(v);
    }
    pub fn u16(&mut self, v: u16) {
        self.out.extend_from_slice(&v.to_le_bytes());
    }
    pub fn i16(&mut self, v: i16) {
        self.u16(v as u16);
    }
    pub fn u32(&mut self, v: u32) {
        self.out.extend_from_slice(&v.to_le_bytes());
    }
    pub fn f32(&mut self, v: f32) {
        self.u32(v.to_bits());
    }
    /// Strings longer than 255 bytes are a caller bug (the packer validates glosses first).
    pub fn str8(&mut self, s: &str) {
        let n = u8::try_from(s.len()).expect("string of at most 255 bytes");
        self.u8(n);
        self.out.extend_from_slice(s.as_bytes());
    }
}
