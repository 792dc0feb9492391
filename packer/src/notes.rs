//! The archive's `notes` entry (FORMAT.md §11) for each sign: a one-line summary of its description and
//! where it comes from, for the review page.

use glam::DVec3;

use crate::dictionary::Entry;
use crate::edit::{Edit, Orientation};
use crate::generate::description::{
    Contact, Distance, HandSpec, Hands, Location, Path3, SignDescription, Size,
};

/// Longest summary or source stored, in bytes (cut at a character boundary with `…`).
pub const MAX_NOTE_BYTES: usize = 600;

/// How a captured entry's summary and source begin (BVH motion capture).
pub const CAPTURED: &str = "motion capture";
/// How a recorded entry's summary and source begin (a signer's `.pose` landmarks or video).
pub const RECORDED: &str = "recording of a signer";

/// Whether a sign's note says it comes from a capture or a recording (its own, or that of the
/// word it is edited from) rather than a description: what `signpack stats` and the review page
/// call captured and generated.
pub fn is_captured(source: &str) -> bool {
    // An edit's source is `edited from X (signpack edit); ` and its base's.
    let root = source.rsplit("; ").next().unwrap_or(source);
    root.starts_with(&format!("{CAPTURED} (")) || root.starts_with(&format!("{RECORDED} ("))
}

/// (summary of the description, source) for one dictionary entry.
pub fn entry_note(entry: &Entry) -> (String, String) {
    let (mut summary, mut source) = match &entry.generated {
        Some(desc) => (describe(desc), desc.source.trim().to_string()),
        None => {
            let file = entry
                .bvh
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            let span = match (entry.start, entry.end) {
                (None, None) => String::new(),
                (s, e) => format!(
                    ", frames {}–{}",
                    s.map_or("start".into(), |s| s.to_string()),
                    e.map_or("end".into(), |e| e.to_string())
                ),
            };
            if entry.pose {
                (
                    format!("{RECORDED} {file}{span}"),
                    format!("{RECORDED} ({file})"),
                )
            } else {
                (
                    format!("{CAPTURED} {file}{span}"),
                    format!("{CAPTURED} ({file})"),
                )
            }
        }
    };
    if let Some(first) = entry.edits.first() {
        let edits: Vec<String> = entry.edits.iter().map(describe_edit).collect();
        summary = format!(
            "{}, edited from {}: {summary}",
            edits.join("; "),
            first.base
        );
        source = format!("edited from {} (signpack edit); {source}", first.base);
    }
    (cut(summary), cut(source))
}

fn cut(mut s: String) -> String {
    if s.len() > MAX_NOTE_BYTES {
        let mut end = MAX_NOTE_BYTES - '…'.len_utf8();
        while !s.is_char_boundary(end) {
            end -= 1;
        }
        s.truncate(end);
        s.push('…');
    }
    s
}

/// A direction as the description's words (`up-left`, `out`), from its unit vector.
fn direction_words(v: DVec3) -> String {
    let mut parts = Vec::new();
    for (c, pos, neg) in [
        (v.y, "up", "down"),
        (v.z, "out", "in"),
        (v.x, "left", "right"),
    ] {
        if c > 0.2 {
            parts.push(pos);
        } else if c < -0.2 {
            parts.push(neg);
        }
    }
    if parts.is_empty() {
        "none".into()
    } else {
        parts.join("-")
    }
}

fn location_words(l: &Location) -> String {
    let d = match l.distance {
        Distance::Touch => "touch",
        Distance::Near => "near",
        Distance::Far => "far",
    };
    format!("{} {d}", l.place)
}

fn size_word(s: Size) -> &'static str {
    match s {
        Size::Small => "small",
        Size::Medium => "medium",
        Size::Large => "large",
    }
}

fn hand_words(h: &HandSpec) -> String {
    let mut s = h.handshape.clone();
    if let Some(end) = &h.end_handshape {
        s += &format!("→{end}");
    }
    s += &format!(" at {}", location_words(&h.location));
    if let Contact::Tip(f) = h.contact {
        let finger = ["thumb", "index", "middle", "ring", "pinky"]
            .get(f)
            .copied()
            .unwrap_or("finger");
        s += &format!(" ({finger} tip)");
    }
    let given = |yes: bool, v: DVec3| {
        if yes {
            direction_words(v)
        } else {
            format!("{} (natural)", direction_words(v))
        }
    };
    s += &format!(
        ", palm {}, fingers {}",
        given(h.palm_given, h.palm),
        given(h.direction_given, h.direction)
    );
    let path = match &h.movement.path {
        Path3::None => None,
        Path3::Straight(d, z) => Some(format!(
            "straight {} {}",
            direction_words(*d),
            size_word(*z)
        )),
        Path3::Arc(d, z) => Some(format!("arc {} {}", direction_words(*d), size_word(*z))),
        Path3::Circle(d, z) => Some(format!("circle {} {}", direction_words(*d), size_word(*z))),
        Path3::To { arc } | Path3::Line { arc, .. } => Some(format!(
            "{} to {}",
            if *arc { "arc" } else { "straight" },
            h.end_location
                .as_ref()
                .map_or_else(|| "its end".to_string(), location_words)
        )),
    };
    if let Some((palm, fingers)) = h.end_orientation {
        s += &format!(
            ", turning to palm {}, fingers {}",
            direction_words(palm),
            direction_words(fingers)
        );
    }
    let mut moves: Vec<String> = path.into_iter().collect();
    for seg in &h.movement.then {
        let words = match &seg.path {
            Path3::Straight(d, z) => format!("straight {} {}", direction_words(*d), size_word(*z)),
            Path3::Arc(d, z) => format!("arc {} {}", direction_words(*d), size_word(*z)),
            Path3::Circle(d, z) => format!("circle {} {}", direction_words(*d), size_word(*z)),
            _ => "on".to_string(),
        };
        let times = if seg.repeat > 1 {
            format!(" ×{}", seg.repeat)
        } else {
            String::new()
        };
        moves.push(format!("then {words}{times}"));
    }
    if h.movement.wiggle {
        moves.push("wiggle".into());
    }
    if h.movement.repeat > 1 {
        moves.push(format!("×{}", h.movement.repeat));
    }
    if h.movement.alternating {
        moves.push("alternating".into());
    }
    if moves.is_empty() {
        s += ", held";
    } else {
        s += &format!(", {}", moves.join(" "));
    }
    s
}

/// One line saying how a described sign is made: `finger2 at chest near (index tip), palm down,
/// fingers in, circle up small; 0.7 s`, then its face, mouth and head gestures if it has any
/// (`; face smile, head nod`).
pub fn describe(d: &SignDescription) -> String {
    if !d.next.is_empty() {
        let parts: Vec<String> = d
            .parts()
            .iter()
            .enumerate()
            .map(|(k, p)| format!("part {}: {}", k + 1, describe(&p.first_part())))
            .collect();
        return parts.join("; then ");
    }
    let body = match (d.hands, &d.nondominant) {
        (Hands::Both, Some(nd)) => format!(
            "right hand: {}; left hand: {}",
            hand_words(&d.dominant),
            hand_words(nd)
        ),
        (Hands::Symmetric, _) => format!("both hands, mirrored: {}", hand_words(&d.dominant)),
        _ => hand_words(&d.dominant),
    };
    let nm = &d.nonmanual;
    let head = nm.head.and_then(|h| {
        signrt::nonmanual::HeadMotion::NAMES
            .iter()
            .find(|(_, m)| *m == h)
            .map(|(n, _)| *n)
    });
    let gestures: Vec<String> = [("face", nm.face), ("mouth", nm.mouth), ("head", head)]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| format!("{k} {v}")))
        .collect();
    if gestures.is_empty() {
        format!("{body}; {} s", d.duration)
    } else {
        format!("{body}; {} s; {}", d.duration, gestures.join(", "))
    }
}

fn describe_edit(e: &Edit) -> String {
    let mut parts = Vec::new();
    if let Some(l) = &e.location {
        parts.push(format!("moved to {}", location_words(l)));
    }
    match &e.orientation {
        Some(Orientation::Palm(p)) => parts.push(format!("palm {}", direction_words(*p))),
        Some(Orientation::Rotate(axis, a)) => parts.push(format!(
            "turned {:.0}° about {}",
            a.to_degrees(),
            direction_words(*axis)
        )),
        None => {}
    }
    if let Some(h) = &e.handshape {
        parts.push(format!("handshape {h}"));
    }
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dictionary::Dictionary;
    use std::path::Path;

    #[test]
    fn captured_and_recorded_notes_are_told_from_descriptions() {
        assert!(is_captured("motion capture (hello.bvh)"));
        assert!(is_captured("recording of a signer (essen.pose)"));
        assert!(is_captured(
            "edited from 天 (signpack edit); recording of a signer (tian.pose)"
        ));
        assert!(!is_captured(
            "edited from 天 (signpack edit); ref = 3608, looked at"
        ));
        assert!(!is_captured(
            "ref = 5 (follows the motion capture of a signer)"
        ));
        let (summary, source) = entry_note(&Entry::recorded("essen", "rec/essen.pose", true));
        assert_eq!(summary, "recording of a signer essen.pose");
        assert!(is_captured(&source), "{source}");
    }

    fn default_entry(gloss: &str) -> Entry {
        let d =
            Dictionary::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/default.toml"))
                .unwrap();
        d.entries.into_iter().find(|e| e.gloss == gloss).unwrap()
    }

    #[test]
    fn summaries_say_what_the_description_says() {
        // A one-part sign: its hand, place, contact, orientation (what the description leaves
        // to the generator said as natural), movement and time.
        let d = crate::generate::parse_signs(
            "[signs.x]\nsource = \"t\"\nhandshape = \"finger2\"\nlocation = \"chest near\"\n\
             contact = \"index\"\ndirection = \"in\"\nmovement = \"circle up small\"\n\
             duration = 0.7\n",
            "t",
        )
        .unwrap()
        .remove(0)
        .1;
        assert_eq!(
            describe(&d),
            "finger2 at chest near (index tip), palm down-left (natural), fingers in, circle up \
             small; 0.7 s"
        );
        // A sign in parts: each part, in order.
        let (summary, source) = entry_note(&default_entry("我们"));
        assert!(
            summary.starts_with("part 1: finger2 at chest ") && summary.contains("; then part 2: "),
            "{summary}"
        );
        assert!(source.contains("awaits review by Deaf signers"), "{source}");
        assert!(source.starts_with("ref = "), "{source}");
        // An edited word names its edit and its base.
        let (summary, source) = entry_note(&default_entry("两天"));
        assert!(
            summary.starts_with("handshape finger23spread, edited from 天: "),
            "{summary}"
        );
        assert!(source.starts_with("edited from 天"), "{source}");
    }

    #[test]
    fn face_mouth_and_head_gestures_are_named() {
        let d = default_entry("高兴");
        let g = d.generated.as_ref().unwrap();
        assert!(!g.nonmanual.is_empty(), "高兴 carries a face gesture");
        let (summary, _) = entry_note(&d);
        assert!(summary.contains("; face smile"), "{summary}");
    }

    #[test]
    fn long_text_is_cut_at_a_character() {
        let s = cut("字".repeat(400));
        assert!(s.len() <= MAX_NOTE_BYTES && s.ends_with('…'));
        assert_eq!(
            direction_words(DVec3::new(1.0, 1.0, 0.0).normalize()),
            "up-left"
        );
        assert_eq!(direction_words(DVec3::NEG_Z), "in");
    }
}
