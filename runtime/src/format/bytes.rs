//! The archive entries' reader: [`crate::bytes`] with errors that name the entry and the offset,
//! finite numbers only, and length-prefixed strings.

use super::ArchiveError;
#[cfg(feature = "write")]
pub(crate) use crate::bytes::Writer;

pub(crate) struct Reader<'a> {
    inner: crate::bytes::Reader<'a>,
    entry: &'static str,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8], entry: &'static str) -> Self {
        Reader {
            inner: crate::bytes::Reader::new(bytes),
            entry,
        }
    }

    pub fn error(&self, what: &'static str) -> ArchiveError {
        ArchiveError::Malformed {
            entry: self.entry,
            offset: self.inner.pos(),
            what,
        }
    }

    fn short(&self) -> ArchiveError {
        self.error("unexpected end of entry")
    }

    pub fn bytes(&mut self, n: usize) -> Result<&'a [u8], ArchiveError> {
        self.inner.take(n).map_err(|_| self.short())
    }

    pub fn u8(&mut self) -> Result<u8, ArchiveError> {
        self.inner.u8().map_err(|_| self.short())
    }

    pub fn u16(&mut self) -> Result<u16, ArchiveError> {
        self.inner.u16().map_err(|_| self.short())
    }

    pub fn i16(&mut self) -> Result<i16, ArchiveError> {
        self.inner.i16().map_err(|_| self.short())
    }

    pub fn u32(&mut self) -> Result<u32, ArchiveError> {
        self.inner.u32().map_err(|_| self.short())
    }

    pub fn f32(&mut self) -> Result<f32, ArchiveError> {
        let v = self.inner.f32().map_err(|_| self.short())?;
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
        if self.inner.remaining() == 0 {
            Ok(())
        } else {
            Err(self.error("trailing bytes"))
        }
    }
}
