//! The viseme table: `visemes.txt` beside this file (its header says what each row pictures and
//! where the phonetics come from), compiled in and parsed once.

use std::sync::OnceLock;

use crate::face::face_channel;

/// The table's text, as committed.
pub const VISEMES_TXT: &str = include_str!("visemes.txt");

/// One mouth shape: a key (a pinyin initial, vowel or coda) and its face-channel weights.
#[derive(Clone, Debug, PartialEq)]
pub struct Viseme {
    pub key: &'static str,
    pub shape: Vec<(usize, f32)>,
}

/// Every row of the table, in file order; a key's index is its [`VisemeId`].
#[derive(Clone, Debug, PartialEq)]
pub struct VisemeTable {
    pub visemes: Vec<Viseme>,
}

/// Index of a row of the [`VisemeTable`].
pub type VisemeId = u8;

/// A line of the table that does not read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("visemes.txt line {line}: {problem}")]
pub struct TableError {
    pub line: usize,
    pub problem: String,
}

impl VisemeTable {
    /// Parses the table's text (`#` starts a comment; blank lines are skipped).
    pub fn parse(text: &'static str) -> Result<VisemeTable, TableError> {
        let mut visemes: Vec<Viseme> = Vec::new();
        for (n, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let err = |problem: String| TableError {
                line: n + 1,
                problem,
            };
            let mut fields = line.split_whitespace();
            let key = fields.next().expect("a non-empty line has a field");
            if visemes.iter().any(|v| v.key == key) {
                return Err(err(format!("the key {key} is given twice")));
            }
            let mut shape = Vec::new();
            for field in fields {
                let (name, weight) = field
                    .split_once('=')
                    .ok_or_else(|| err(format!("{field:?} is not CHANNEL=WEIGHT")))?;
                let channel = face_channel(name)
                    .ok_or_else(|| err(format!("{name:?} is not a face channel")))?;
                let weight: f32 = weight
                    .parse()
                    .map_err(|_| err(format!("{weight:?} is not a number")))?;
                if !(weight > 0.0 && weight <= 1.0) {
                    return Err(err(format!("{name}={weight} is not in (0, 1]")));
                }
                if shape.iter().any(|&(c, _)| c == channel) {
                    return Err(err(format!("{name} is given twice")));
                }
                shape.push((channel, weight));
            }
            if shape.is_empty() {
                return Err(err(format!("{key} names no channel")));
            }
            visemes.push(Viseme { key, shape });
        }
        if visemes.len() > VisemeId::MAX as usize {
            return Err(TableError {
                line: 0,
                problem: format!("{} rows; at most {}", visemes.len(), VisemeId::MAX),
            });
        }
        Ok(VisemeTable { visemes })
    }

    /// The committed table, parsed on first use (a test holds that it parses).
    pub fn builtin() -> &'static VisemeTable {
        static TABLE: OnceLock<VisemeTable> = OnceLock::new();
        TABLE.get_or_init(|| VisemeTable::parse(VISEMES_TXT).expect("visemes.txt parses (tested)"))
    }

    /// The id of a key.
    pub fn id(&self, key: &str) -> Option<VisemeId> {
        self.visemes
            .iter()
            .position(|v| v.key == key)
            .map(|i| i as VisemeId)
    }

    /// The shape of an id.
    pub fn shape(&self, id: VisemeId) -> &[(usize, f32)] {
        self.visemes
            .get(id as usize)
            .map_or(&[][..], |v| &v.shape[..])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_committed_table_parses_and_names_mouth_channels() {
        let t = VisemeTable::parse(VISEMES_TXT).unwrap();
        assert_eq!(t, *VisemeTable::builtin());
        for v in &t.visemes {
            for &(c, _) in &v.shape {
                let name = crate::face::FACE_CHANNEL_NAMES[c];
                // A viseme moves the mouth and jaw, never the brows or eyes (those are grammar's).
                assert!(
                    name.starts_with("mouth") || name.starts_with("jaw"),
                    "{}: {name}",
                    v.key
                );
            }
        }
        // The bilabials close the lips; a opens the jaw wider than any other key; u rounds.
        let w = |key: &str, ch: &str| {
            let c = face_channel(ch).unwrap();
            t.shape(t.id(key).unwrap())
                .iter()
                .find(|&&(k, _)| k == c)
                .map_or(0.0, |&(_, w)| w)
        };
        assert!(w("b", "mouthPressLeft") > 0.3 && w("b", "jawOpen") == 0.0);
        let widest = t
            .visemes
            .iter()
            .map(|v| w(v.key, "jawOpen"))
            .fold(0.0f32, f32::max);
        assert_eq!(w("a", "jawOpen"), widest);
        assert!(w("u", "mouthPucker") > 0.5 && w("i", "mouthPucker") == 0.0);
    }

    #[test]
    fn bad_rows_are_refused_with_their_line() {
        let e = VisemeTable::parse("a jawOpen=0.5\nb jawOpn=0.5\n").unwrap_err();
        assert_eq!(e.line, 2);
        assert!(e.problem.contains("jawOpn"), "{e}");
        for bad in [
            "a jawOpen=1.5",
            "a jawOpen=0",
            "a jawOpen",
            "a jawOpen=x",
            "a",
            "a jawOpen=0.2 jawOpen=0.3",
            "a jawOpen=0.2\na jawOpen=0.3",
        ] {
            assert!(VisemeTable::parse(bad).is_err(), "{bad:?}");
        }
        assert_eq!(
            VisemeTable::parse("# only a comment\n\n")
                .unwrap()
                .visemes
                .len(),
            0
        );
    }
}
