//! The review page's data, without GL: every entry of the archive with what the archive says of
//! it (description summary and source from its `notes`, the verdict its lexicon was built with),
//! and the reviewer's verdicts
//! of this session, kept as a [`ReviewFile`] (the page stores its TOML text in the browser's
//! `localStorage` and exports it as `review.toml`; [`ReviewSession::load`] reads one back).

use serde_json::{json, Map, Value};
use signrt::format::Archive;
use signrt::lexicon::{Letter, Lexicon, Verdict, WordId, WordKind};
use signrt::review::{Review, ReviewFile};

/// Every clip of `archive`, in index order: `index`, `gloss`, `kind` (`letter` for the manual
/// alphabet and numbers, else `word`), `pos`, `forms` (the lexicon's synonyms signed with it),
/// `description`, `source` (from the archive's `notes`; empty without them) and `status` (the
/// verdict the archive was built with, or null).
pub fn entries_json(archive: &Archive, lexicon: &Lexicon) -> Result<Value, String> {
    let n = archive.clips().len();
    // An archive without notes (built before they existed) lists its entries without them.
    let notes = archive.notes().map_err(|e| format!("notes: {e}"))?;
    let mut letter = vec![false; n];
    for l in Letter::ALL {
        if let Some(s) = lexicon.letter_sign(l).filter(|&s| (s as usize) < n) {
            letter[s as usize] = true;
        }
    }
    let mut synonyms: Vec<Vec<&str>> = vec![Vec::new(); n];
    for i in 0..lexicon.len() as u32 {
        if let Some(w) = lexicon.word(WordId(i)) {
            if let (WordKind::Synonym, Some(s)) = (w.kind, w.sign) {
                if let Some(list) = synonyms.get_mut(s as usize) {
                    list.push(w.form);
                }
            }
        }
    }
    let entries: Vec<Value> = archive
        .clips()
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let note = notes.as_ref().and_then(|n| n.get(i));
            json!({
                "index": i,
                "gloss": c.gloss,
                "kind": if letter[i] { "letter" } else { "word" },
                "pos": c.part_of_speech,
                "synonyms": synonyms[i],
                "description": note.map_or("", |n| n.description),
                "source": note.map_or("", |n| n.source),
                "status": lexicon.verdict(i as u32).map(Verdict::name),
            })
        })
        .collect();
    Ok(Value::Array(entries))
}

/// This reviewer's verdicts, as the review file they will export.
#[derive(Clone, Debug, Default)]
pub struct ReviewSession {
    pub file: ReviewFile,
}

fn field<'v>(v: &'v Value, key: &str) -> Result<&'v str, String> {
    match v.get(key) {
        None | Some(Value::Null) => Ok(""),
        Some(Value::String(s)) => Ok(s),
        Some(other) => Err(format!("{key}: expected a string, got {other}")),
    }
}

impl ReviewSession {
    /// Replace the verdicts with those of a review file's text; returns how many it holds. On
    /// error nothing changes.
    pub fn load(&mut self, text: &str) -> Result<usize, String> {
        let file = ReviewFile::parse(text).map_err(|e| e.to_string())?;
        let n = file.reviews.len();
        self.file = file;
        Ok(n)
    }

    /// Set one gloss's review from `{"gloss", "verdict", "comment", "reviewer", "date"}`; a
    /// verdict of `""` or null removes the gloss's review.
    pub fn set(&mut self, v: &Value) -> Result<(), String> {
        let gloss = field(v, "gloss")?;
        if gloss.trim().is_empty() {
            return Err("gloss: empty".into());
        }
        let verdict = field(v, "verdict")?;
        if verdict.is_empty() {
            self.file.reviews.remove(gloss);
            return Ok(());
        }
        let verdict = Verdict::from_name(verdict)
            .ok_or_else(|| format!("verdict {verdict:?}: expected right, wrong or unsure"))?;
        let review = Review {
            verdict,
            comment: field(v, "comment")?.to_string(),
            reviewer: field(v, "reviewer")?.trim().to_string(),
            date: field(v, "date")?.trim().to_string(),
        };
        review.check().map_err(|e| e.to_string())?;
        self.file.reviews.insert(gloss.to_string(), review);
        Ok(())
    }

    pub fn toml(&self) -> String {
        self.file.to_toml()
    }

    /// gloss → {verdict, comment, reviewer, date}.
    pub fn json(&self) -> Value {
        let mut m = Map::new();
        for (g, r) in &self.file.reviews {
            m.insert(
                g.clone(),
                json!({
                    "verdict": r.verdict.name(),
                    "comment": r.comment,
                    "reviewer": r.reviewer,
                    "date": r.date,
                }),
            );
        }
        Value::Object(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_entry_is_listed_with_its_notes() {
        let archive = crate::default_archive();
        let lexicon = Lexicon::parse(archive.lexicon_bytes().unwrap()).unwrap();
        let v = entries_json(archive, &lexicon).unwrap();
        let list = v.as_array().unwrap();
        assert_eq!(list.len(), archive.clips().len());
        let find = |g: &str| list.iter().find(|e| e["gloss"] == g).unwrap();
        let a = find("A");
        assert_eq!(a["kind"], "letter");
        assert!(
            a["source"].as_str().unwrap().contains("manual alphabet"),
            "{a}"
        );
        let hello = find("你好");
        assert_eq!(hello["kind"], "word");
        assert!(!hello["description"].as_str().unwrap().is_empty());
        assert!(hello["synonyms"]
            .as_array()
            .unwrap()
            .iter()
            .any(|s| s == "您好"));
        assert!(list
            .iter()
            .all(|e| !e["source"].as_str().unwrap().is_empty()));
        assert!(
            list.iter().all(|e| e["status"].is_null()),
            "nothing reviewed yet"
        );
    }

    #[test]
    fn verdicts_set_export_and_load_back() {
        let mut s = ReviewSession::default();
        s.set(
            &json!({"gloss": "你好", "verdict": "wrong", "comment": "palm \"down\"\nnot up",
            "reviewer": " Li ", "date": "2026-05-20"}),
        )
        .unwrap();
        s.set(&json!({"gloss": "A", "verdict": "unsure"})).unwrap();
        s.set(&json!({"gloss": "B", "verdict": "right"})).unwrap();
        s.set(&json!({"gloss": "B", "verdict": ""})).unwrap();
        assert!(s.set(&json!({"gloss": "C", "verdict": "maybe"})).is_err());
        assert!(s
            .set(&json!({"gloss": "C", "verdict": "right", "date": "May"}))
            .is_err());
        assert!(s.set(&json!({"gloss": "C", "verdict": 3})).is_err());
        let text = s.toml();
        let mut back = ReviewSession::default();
        assert_eq!(back.load(&text), Ok(2));
        assert_eq!(back.json(), s.json());
        assert_eq!(back.json()["你好"]["reviewer"], "Li");
        assert_eq!(back.json()["你好"]["comment"], "palm \"down\"\nnot up");
        assert!(back.load("verdict = 3").is_err());
        assert_eq!(back.file.reviews.len(), 2, "a failed load changes nothing");
    }
}
