//! Little-endian bytes: the one reader and writer of every binary entry of the archive (the
//! [`crate::format`] entries, the avatar, the lexicon). Bounds-checked, never panicking on short
//! input; each entry's decoder turns [`Short`] into its own typed error (with the entry's name and
//! what it was reading). A leaf module: it knows no entry.

/// The input ended `at` this offset, before the bytes asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Short {
    pub at: usize,
}

/// Sequential reading from the start of a byte slice.
#[derive(Clone, Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Reader { bytes, pos: 0 }
    }

    /// Bytes read so far.
    pub fn pos(&self) -> usize {
        self.pos
    }

    /// Bytes left.
    pub fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    pub fn take(&mut self, n: usize) -> Result<&'a [u8], Short> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or(Short { at: self.pos })?;
        let out = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(out)
    }

    pub fn array<const N: usize>(&mut self) -> Result<[u8; N], Short> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }

    pub fn u8(&mut self) -> Result<u8, Short> {
        Ok(self.take(1)?[0])
    }

    pub fn u16(&mut self) -> Result<u16, Short> {
        self.array().map(u16::from_le_bytes)
    }

    pub fn i16(&mut self) -> Result<i16, Short> {
        self.array().map(i16::from_le_bytes)
    }

    pub fn u32(&mut self) -> Result<u32, Short> {
        self.array().map(u32::from_le_bytes)
    }

    /// Any bit pattern, NaN and infinities included: checking is the caller's.
    pub fn f32(&mut self) -> Result<f32, Short> {
        self.array().map(f32::from_le_bytes)
    }
}

/// The `u16` at byte `off` of `s`, if all of it is there (random access into an entry read in
/// place, as the lexicon's tables are).
#[inline]
pub fn u16_at(s: &[u8], off: usize) -> Option<u16> {
    match s.get(off..off.checked_add(2)?) {
        Some(&[a, b]) => Some(u16::from_le_bytes([a, b])),
        _ => None,
    }
}

/// The `i16` at byte `off` of `s`, if all of it is there.
#[inline]
pub fn i16_at(s: &[u8], off: usize) -> Option<i16> {
    u16_at(s, off).map(|v| v as i16)
}

/// The `u32` at byte `off` of `s`, if all of it is there.
#[inline]
pub fn u32_at(s: &[u8], off: usize) -> Option<u32> {
    match s.get(off..off.checked_add(4)?) {
        Some(&[a, b, c, d]) => Some(u32::from_le_bytes([a, b, c, d])),
        _ => None,
    }
}

/// Appends `v`, little-endian (for encoders that build plain `Vec`s, like the lexicon's).
#[cfg(feature = "write")]
pub fn put_u16(b: &mut Vec<u8>, v: u16) {
    b.extend_from_slice(&v.to_le_bytes());
}

/// Appends `v`, little-endian.
#[cfg(feature = "write")]
pub fn put_u32(b: &mut Vec<u8>, v: u32) {
    b.extend_from_slice(&v.to_le_bytes());
}

/// Little-endian writing, the mirror of [`Reader`].
#[cfg(feature = "write")]
#[derive(Default)]
pub struct Writer {
    pub out: Vec<u8>,
}

#[cfg(feature = "write")]
impl Writer {
    pub fn with_capacity(n: usize) -> Self {
        Writer {
            out: Vec::with_capacity(n),
        }
    }
    pub fn bytes(&mut self, b: &[u8]) {
        self.out.extend_from_slice(b);
    }
    pub fn u8(&mut self, v: u8) {
        self.out.push(v);
    }
    pub fn u16(&mut self, v: u16) {
        put_u16(&mut self.out, v);
    }
    pub fn i16(&mut self, v: i16) {
        put_u16(&mut self.out, v as u16);
    }
    pub fn u32(&mut self, v: u32) {
        put_u32(&mut self.out, v);
    }
    pub fn f32(&mut self, v: f32) {
        put_u32(&mut self.out, v.to_bits());
    }
    /// Strings longer than 255 bytes are a caller bug (the packer validates glosses first).
    pub fn str8(&mut self, s: &str) {
        let n = u8::try_from(s.len()).expect("string of at most 255 bytes");
        self.u8(n);
        self.bytes(s.as_bytes());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_little_endian_and_stops_at_the_end() {
        let b = [1, 2, 3, 4, 5, 6, 7];
        let mut r = Reader::new(&b);
        assert_eq!(r.u8(), Ok(1));
        assert_eq!(r.u16(), Ok(0x0302));
        assert_eq!(r.u32(), Ok(0x0706_0504));
        assert_eq!(r.remaining(), 0);
        assert_eq!(r.u8(), Err(Short { at: 7 }));
        let mut r = Reader::new(&b[..3]);
        r.u8().unwrap();
        assert_eq!(r.u32(), Err(Short { at: 1 }), "a short read takes nothing");
        assert_eq!(r.pos(), 1);
        assert_eq!(r.take(usize::MAX), Err(Short { at: 1 }));
        assert_eq!(u16_at(&b, 5), Some(0x0706));
        assert_eq!(u16_at(&b, 6), None);
        assert_eq!(u32_at(&b, usize::MAX), None);
    }

    #[cfg(feature = "write")]
    #[test]
    fn writer_mirrors_reader() {
        let mut w = Writer::default();
        w.u8(7);
        w.u16(0xBEEF);
        w.i16(-2);
        w.u32(0xDEAD_BEEF);
        w.f32(-1.5);
        w.str8("hé");
        let mut r = Reader::new(&w.out);
        assert_eq!(r.u8(), Ok(7));
        assert_eq!(r.u16(), Ok(0xBEEF));
        assert_eq!(r.i16(), Ok(-2));
        assert_eq!(r.u32(), Ok(0xDEAD_BEEF));
        assert_eq!(r.f32(), Ok(-1.5));
        let n = r.u8().unwrap() as usize;
        assert_eq!(r.take(n), Ok("hé".as_bytes()));
        assert_eq!(r.remaining(), 0);
    }
}
