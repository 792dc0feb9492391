//! The `notes` entry (FORMAT.md §11): for each clip, a one-line summary of how its sign is
//! described and where the description or motion comes from. Only the review page reads it (on
//! request, like the avatar), so a device that plays signs never holds the text.

use std::borrow::Cow;

use super::bytes::Reader;
use super::{ArchiveError, ENTRY_NOTES};

/// Bytes per clip record: two string refs (u32 offset into the pool, u16 length).
pub(crate) const NOTE_RECORD_LEN: usize = 12;

/// One clip's notes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SignNote<'n> {
    /// A one-line summary of the sign's description (handshape, place, palm, fingers, movement,
    /// duration); may be empty.
    pub description: &'n str,
    /// Where the description or motion comes from (the description's `source`); may be empty.
    pub source: &'n str,
}

/// The `notes` entry, checked once, read in place.
#[derive(Debug)]
pub struct SignNotes<'a> {
    data: Cow<'a, [u8]>,
    count: usize,
    pool: usize,
}

impl<'a> SignNotes<'a> {
    /// Checks the entry against the archive's clip count: every reference inside the pool and
    /// UTF-8.
    pub fn read(data: Cow<'a, [u8]>, clips: usize) -> Result<SignNotes<'a>, ArchiveError> {
        let mut r = Reader::new(&data, ENTRY_NOTES);
        let count = r.u32()? as usize;
        if count != clips {
            return Err(r.error("note count differs from the clip count"));
        }
        let pool = count
            .checked_mul(NOTE_RECORD_LEN)
            .and_then(|n| n.checked_add(4))
            .filter(|&p| p <= data.len())
            .ok_or_else(|| r.error("records run past the end of the entry"))?;
        let text = &data[pool..];
        for _ in 0..2 * count {
            let (off, len) = (r.u32()? as usize, r.u16()? as usize);
            let s = off
                .checked_add(len)
                .and_then(|end| text.get(off..end))
                .ok_or_else(|| r.error("text outside the pool"))?;
            if std::str::from_utf8(s).is_err() {
                return Err(r.error("text is not UTF-8"));
            }
        }
        Ok(SignNotes { data, count, pool })
    }

    /// Number of clips noted (the archive's clip count).
    pub fn len(&self) -> usize {
        self.count
    }

    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The notes on clip `index`.
    pub fn get(&self, index: usize) -> Option<SignNote<'_>> {
        if index >= self.count {
            return None;
        }
        let text = &self.data[self.pool..];
        let field = |k: usize| {
            let o = 4 + index * NOTE_RECORD_LEN + 6 * k;
            let b = &self.data[o..o + 6];
            let off = crate::bytes::u32_at(b, 0).unwrap_or(0) as usize;
            let len = crate::bytes::u16_at(b, 4).unwrap_or(0) as usize;
            // Checked in `read`.
            std::str::from_utf8(&text[off..off + len]).unwrap_or("")
        };
        Some(SignNote {
            description: field(0),
            source: field(1),
        })
    }
}

/// The entry's bytes for `notes` (clip order: description, source); each distinct text is stored
/// once. Texts longer than 65535 bytes are cut at a character boundary.
#[cfg(feature = "write")]
pub fn encode_notes(notes: &[(String, String)]) -> Vec<u8> {
    use std::collections::HashMap;
    let mut pool: Vec<u8> = Vec::new();
    let mut seen: HashMap<&str, (u32, u16)> = HashMap::new();
    let mut refs = Vec::with_capacity(2 * notes.len());
    for (d, s) in notes {
        for t in [d.as_str(), s.as_str()] {
            let mut end = t.len().min(u16::MAX as usize);
            while !t.is_char_boundary(end) {
                end -= 1;
            }
            let t = &t[..end];
            let r = if t.is_empty() {
                (0, 0)
            } else {
                *seen.entry(t).or_insert_with(|| {
                    let r = (pool.len() as u32, t.len() as u16);
                    pool.extend_from_slice(t.as_bytes());
                    r
                })
            };
            refs.push(r);
        }
    }
    let mut w = super::bytes::Writer::default();
    w.u32(notes.len() as u32);
    for (off, len) in refs {
        w.u32(off);
        w.u16(len);
    }
    w.out.extend_from_slice(&pool);
    w.out
}

#[cfg(all(test, feature = "write"))]
mod tests {
    use super::*;

    #[test]
    fn notes_round_trip_and_bad_entries_are_refused() {
        let source = "general knowledge of CSL; awaits review by Deaf signers".to_string();
        let notes = vec![
            (
                "finger2 at chest near, palm down".to_string(),
                source.clone(),
            ),
            (String::new(), String::new()),
            ("flat · \"quoted\" · 你好".to_string(), source.clone()),
        ];
        let bytes = encode_notes(&notes);
        let n = SignNotes::read(Cow::Borrowed(&bytes), 3).unwrap();
        assert_eq!(n.len(), 3);
        for (i, (d, s)) in notes.iter().enumerate() {
            assert_eq!(
                n.get(i),
                Some(SignNote {
                    description: d,
                    source: s
                })
            );
        }
        assert_eq!(n.get(3), None);
        // The repeated source is stored once.
        let count = bytes
            .windows(source.len())
            .filter(|w| *w == source.as_bytes())
            .count();
        assert_eq!(count, 1);

        assert!(SignNotes::read(Cow::Borrowed(&bytes), 2).is_err(), "count");
        assert!(
            SignNotes::read(Cow::Borrowed(&bytes[..20]), 3).is_err(),
            "short"
        );
        let mut bad = bytes.clone();
        bad[4..8].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(SignNotes::read(Cow::Owned(bad), 3).is_err(), "offset");
        let mut bad = bytes.clone();
        let pool = 4 + 3 * NOTE_RECORD_LEN;
        let at = pool + notes[0].0.len() + source.len() + notes[2].0.find('你').unwrap();
        bad[at] = 0xFF;
        assert!(SignNotes::read(Cow::Owned(bad), 3).is_err(), "UTF-8");
        // Corrupt bytes never panic.
        for cut in 0..bytes.len() {
            let _ = SignNotes::read(Cow::Borrowed(&bytes[..cut]), 3);
        }
    }
}
