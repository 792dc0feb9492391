//! The sign description format (see `assets/signs/README.md`): one sign per TOML table.
//!
//! ```toml
//! [signs."你好"]
//! source = "…"
//! hands = "dominant"        # dominant | both | symmetric
//! handshape = "finger2"
//! location = "chest near"   # place [touch|near|far]
//! palm = "down"             # a direction: which way the palm faces
//! direction = "out"         # a direction: which way the extended fingers point
//! movement = "straight out small"
//! duration = 0.8
//! face = "smile"            # optional face, mouth and head gestures (see `super::nonmanual`)
//! ```

use std::collections::BTreeMap;
use std::path::Path;

use glam::DVec3;
use serde::Deserialize;

use super::nonmanual::NonManualError;
use super::GenerateError;

/// Places a hand can be put, resolved on the rest pose by [`super::body::Body::place`].
pub const PLACES: [&str; 19] = [
    "head-top",
    "forehead",
    "eyes",
    "nose",
    "mouth",
    "chin",
    "cheek",
    "ear",
    "earlobe",
    "neck",
    "shoulder",
    "chest",
    "belly",
    "neutral",
    "neutral-high",
    "neutral-low",
    "side",
    "other-hand",
    "spelling",
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hands {
    /// The dominant (right) hand signs; the other stays at rest.
    Dominant,
    /// Both hands, the non-dominant one from its own `[signs.X.nondominant]` table.
    Both,
    /// Both hands, the non-dominant one mirroring the dominant across the body's midline.
    Symmetric,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Distance {
    Touch,
    Near,
    Far,
}

impl Distance {
    /// How far the contact point stands off the place, metres.
    pub fn offset(self) -> f64 {
        match self {
            Distance::Touch => 0.0,
            Distance::Near => 0.04,
            Distance::Far => 0.12,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Location {
    pub place: String,
    pub distance: Distance,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Size {
    Small,
    Medium,
    Large,
}

impl Size {
    pub fn metres(self) -> f64 {
        match self {
            Size::Small => 0.05,
            Size::Medium => 0.10,
            Size::Large => 0.18,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Path3 {
    None,
    /// Along a direction (signer's frame, unit).
    Straight(DVec3, Size),
    /// Along a direction, bulging upward (or outward when the direction is vertical).
    Arc(DVec3, Size),
    /// A circle in the plane perpendicular to the axis; `Size` is the diameter.
    Circle(DVec3, Size),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Movement {
    pub path: Path3,
    /// Fingers flutter during the movement.
    pub wiggle: bool,
    /// Times the movement is made (a straight or arc repeat goes back between strokes).
    pub repeat: u32,
}

/// Which point of the hand goes to the location.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contact {
    Palm,
    /// The tip of finger 0 (thumb) … 4 (pinky).
    Tip(usize),
    /// The wrist: the hand turns about it (fingerspelling, where the arm stays and the hand
    /// changes).
    Wrist,
}

#[derive(Clone, Debug, PartialEq)]
pub struct HandSpec {
    pub handshape: String,
    /// The handshape the movement ends in (opening / closing signs).
    pub end_handshape: Option<String>,
    pub location: Location,
    /// Which way the palm faces (signer's frame: +X left, +Y up, +Z out), unit.
    pub palm: DVec3,
    /// Which way the extended fingers point, unit, perpendicular enough to `palm`.
    pub direction: DVec3,
    pub movement: Movement,
    pub contact: Contact,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SignDescription {
    pub name: String,
    pub source: String,
    pub hands: Hands,
    pub dominant: HandSpec,
    /// For `Both`: the non-dominant hand as written; for `Symmetric`: the mirrored dominant.
    pub nondominant: Option<HandSpec>,
    /// Seconds of the movement (or of the hold, for a sign without movement).
    pub duration: f64,
    /// Seconds of each hold before and after the movement; `None`: the default
    /// ([`super::motion::hold_seconds`]).
    pub hold: Option<f64>,
    /// Face, mouth and head gestures the sign carries.
    pub nonmanual: super::nonmanual::SignNonManual,
}

impl SignDescription {
    /// Whether nothing moves while the sign is made: no path, no wiggle, no change of handshape.
    pub fn is_static(&self) -> bool {
        std::iter::once(&self.dominant)
            .chain(&self.nondominant)
            .all(|h| {
                h.movement.path == Path3::None && !h.movement.wiggle && h.end_handshape.is_none()
            })
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    signs: BTreeMap<String, RawSign>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSign {
    source: String,
    #[serde(default)]
    hands: Option<String>,
    #[serde(flatten)]
    hand: RawHand,
    #[serde(default)]
    duration: Option<f64>,
    #[serde(default)]
    hold: Option<f64>,
    #[serde(default)]
    nondominant: Option<RawHand>,
    #[serde(default)]
    note: Option<String>,
    #[serde(default)]
    face: Option<String>,
    #[serde(default)]
    mouth: Option<String>,
    #[serde(default)]
    head: Option<String>,
}

#[derive(Debug, Deserialize)]
struct RawHand {
    handshape: String,
    #[serde(default)]
    end_handshape: Option<String>,
    location: String,
    palm: String,
    direction: String,
    #[serde(default)]
    movement: Option<String>,
    #[serde(default)]
    contact: Option<String>,
}

/// Why a direction word is not a direction (the word is in each).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DirectionError {
    #[error("{0:?} is not a direction (up, down, left, right, out, in, joined by '-')")]
    Unknown(String),
    #[error("direction {0:?} repeats or opposes an axis")]
    Repeated(String),
}

/// Why a `movement` field is not a movement.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MovementError {
    #[error("`repeat` needs a count 1..6")]
    RepeatCount,
    #[error("only one path (straight, arc, circle) per movement")]
    TwoPaths,
    /// A path word (`straight`, `arc`, `circle`) with no direction after it.
    #[error("`{0}` needs a direction")]
    NoDirection(String),
    #[error(transparent)]
    Direction(#[from] DirectionError),
    #[error("{0:?} is not a size (small, medium, large)")]
    Size(String),
    #[error("{0:?}: movement is none | straight|arc|circle <direction> [small|medium|large] | wiggle, optionally with repeat N")]
    Unknown(String),
}

/// Why a `location` field is not a location.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LocationError {
    #[error("empty location")]
    Empty,
    #[error("{0:?} is not a place ({places})", places = PLACES.join(", "))]
    UnknownPlace(String),
    #[error("{0:?} is not a distance (touch, near, far)")]
    Distance(String),
    #[error("unexpected {0:?} after the location")]
    Trailing(String),
}

/// Why one hand's fields (dominant or `[nondominant]`) do not describe a hand.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum HandError {
    #[error("palm: {0}")]
    Palm(#[source] DirectionError),
    #[error("direction: {0}")]
    Direction(#[source] DirectionError),
    #[error("palm {palm:?} and finger direction {direction:?} are (nearly) parallel")]
    Parallel { palm: String, direction: String },
    #[error("contact {0:?} is not palm, wrist or a finger")]
    Contact(String),
    #[error(transparent)]
    Location(#[from] LocationError),
    #[error(transparent)]
    Movement(#[from] MovementError),
}

/// Why a sign's hand or gesture fields do not parse ([`GenerateError::Description`] names the
/// sign and the file).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SignFieldError {
    /// The dominant hand's fields.
    #[error(transparent)]
    Hand(#[from] HandError),
    #[error("nondominant: {0}")]
    Nondominant(#[source] HandError),
    #[error(transparent)]
    NonManual(#[from] NonManualError),
}

/// A direction word: one to three of up/down/left/right/out/in joined by `-` (HamNoSys' 18
/// directions and the 8 diagonals between three axes). Left is the signer's left (+X).
pub fn parse_direction(word: &str) -> Result<DVec3, DirectionError> {
    let mut v = DVec3::ZERO;
    for part in word.split('-') {
        let d = match part {
            "up" => DVec3::Y,
            "down" => DVec3::NEG_Y,
            "left" => DVec3::X,
            "right" => DVec3::NEG_X,
            "out" | "forward" => DVec3::Z,
            "in" | "back" => DVec3::NEG_Z,
            _ => return Err(DirectionError::Unknown(word.to_string())),
        };
        if v.dot(d).abs() > 0.0 || v.dot(-d) > 0.0 {
            return Err(DirectionError::Repeated(word.to_string()));
        }
        v += d;
    }
    Ok(v.normalize())
}

fn parse_size(word: Option<&str>) -> Result<Size, MovementError> {
    match word {
        None | Some("medium") => Ok(Size::Medium),
        Some("small") => Ok(Size::Small),
        Some("large") => Ok(Size::Large),
        Some(w) => Err(MovementError::Size(w.to_string())),
    }
}

/// A `movement` field: `none`, or a path (`straight`, `arc` or `circle`, a direction and an
/// optional size), optionally `wiggle` and `repeat N`.
pub fn parse_movement(text: &str) -> Result<Movement, MovementError> {
    let words: Vec<&str> = text.split_whitespace().collect();
    let mut m = Movement {
        path: Path3::None,
        wiggle: false,
        repeat: 1,
    };
    let mut i = 0;
    while i < words.len() {
        match words[i] {
            "none" => i += 1,
            "wiggle" => {
                m.wiggle = true;
                i += 1;
            }
            "repeat" => {
                let n = words
                    .get(i + 1)
                    .and_then(|w| w.parse::<u32>().ok())
                    .filter(|n| (1..=6).contains(n))
                    .ok_or(MovementError::RepeatCount)?;
                m.repeat = n;
                i += 2;
            }
            kind @ ("straight" | "arc" | "circle") => {
                if m.path != Path3::None {
                    return Err(MovementError::TwoPaths);
                }
                let dir = parse_direction(
                    words
                        .get(i + 1)
                        .ok_or_else(|| MovementError::NoDirection(kind.to_string()))?,
                )?;
                let size_word = words
                    .get(i + 2)
                    .copied()
                    .filter(|w| matches!(*w, "small" | "medium" | "large"));
                let size = parse_size(size_word)?;
                i += if size_word.is_some() { 3 } else { 2 };
                m.path = match kind {
                    "straight" => Path3::Straight(dir, size),
                    "arc" => Path3::Arc(dir, size),
                    _ => Path3::Circle(dir, size),
                };
            }
            w => return Err(MovementError::Unknown(w.to_string())),
        }
    }
    Ok(m)
}

/// A `location` field: a place, optionally `touch`, `near` or `far` (default: touch in the
/// signing space and for spelling, near on the body).
pub fn parse_location(text: &str) -> Result<Location, LocationError> {
    let mut words = text.split_whitespace();
    let place = words.next().ok_or(LocationError::Empty)?;
    if !PLACES.contains(&place) {
        return Err(LocationError::UnknownPlace(place.to_string()));
    }
    let distance = match words.next() {
        None => {
            if place.starts_with("neutral") || place == "spelling" {
                Distance::Touch
            } else {
                Distance::Near
            }
        }
        Some("touch") => Distance::Touch,
        Some("near") => Distance::Near,
        Some("far") => Distance::Far,
        Some(w) => return Err(LocationError::Distance(w.to_string())),
    };
    if let Some(w) = words.next() {
        return Err(LocationError::Trailing(w.to_string()));
    }
    Ok(Location {
        place: place.to_string(),
        distance,
    })
}

fn parse_hand(raw: &RawHand) -> Result<HandSpec, HandError> {
    let palm = parse_direction(&raw.palm).map_err(HandError::Palm)?;
    let direction = parse_direction(&raw.direction).map_err(HandError::Direction)?;
    if palm.dot(direction).abs() > 0.8 {
        return Err(HandError::Parallel {
            palm: raw.palm.clone(),
            direction: raw.direction.clone(),
        });
    }
    let contact = match raw.contact.as_deref() {
        None | Some("palm") => Contact::Palm,
        Some("wrist") => Contact::Wrist,
        Some(f) => Contact::Tip(
            super::handshape::finger_index(f).ok_or_else(|| HandError::Contact(f.to_string()))?,
        ),
    };
    Ok(HandSpec {
        handshape: raw.handshape.clone(),
        end_handshape: raw.end_handshape.clone(),
        location: parse_location(&raw.location)?,
        palm,
        direction,
        movement: parse_movement(raw.movement.as_deref().unwrap_or("none"))?,
        contact,
    })
}

fn mirror(v: DVec3) -> DVec3 {
    DVec3::new(-v.x, v.y, v.z)
}

/// The dominant hand's spec mirrored across the midline, for `symmetric` signs.
pub fn mirrored(h: &HandSpec) -> HandSpec {
    let path = match &h.movement.path {
        Path3::None => Path3::None,
        Path3::Straight(d, s) => Path3::Straight(mirror(*d), *s),
        Path3::Arc(d, s) => Path3::Arc(mirror(*d), *s),
        Path3::Circle(d, s) => Path3::Circle(mirror(*d), *s),
    };
    HandSpec {
        palm: mirror(h.palm),
        direction: mirror(h.direction),
        movement: Movement {
            path,
            ..h.movement.clone()
        },
        ..h.clone()
    }
}

/// Parses a sign file's text; `path` only names it in errors. Signs come sorted by name.
pub fn parse_signs(
    text: &str,
    path: &str,
) -> Result<Vec<(String, SignDescription)>, GenerateError> {
    let file: RawFile = toml::from_str(text).map_err(|e| GenerateError::Toml {
        path: path.to_string(),
        message: e.to_string(),
    })?;
    let mut out = Vec::with_capacity(file.signs.len());
    let mut problems = Vec::new();
    for (name, raw) in file.signs {
        match parse_sign(name, raw, path) {
            Ok(sign) => out.push(sign),
            Err(e) => problems.push(e),
        }
    }
    match problems.len() {
        0 => Ok(out),
        1 => Err(problems.remove(0)),
        _ => Err(GenerateError::Many(problems)),
    }
}

/// One sign of a sign file.
fn parse_sign(
    name: String,
    raw: RawSign,
    path: &str,
) -> Result<(String, SignDescription), GenerateError> {
    {
        let err = |what: String| GenerateError::Sign {
            sign: name.clone(),
            what: format!("{path}: {what}"),
        };
        let _ = &raw.note;
        if raw.source.trim().is_empty() {
            return Err(err("`source` is empty".into()));
        }
        let hands = match raw.hands.as_deref() {
            None | Some("dominant") => Hands::Dominant,
            Some("both") => Hands::Both,
            Some("symmetric") => Hands::Symmetric,
            Some(h) => {
                return Err(err(format!(
                    "hands {h:?}: expected dominant, both or symmetric"
                )))
            }
        };
        let field = |source: SignFieldError| GenerateError::Description {
            sign: name.clone(),
            path: path.to_string(),
            source,
        };
        let dominant = parse_hand(&raw.hand).map_err(|e| field(e.into()))?;
        let nondominant = match (hands, &raw.nondominant) {
            (Hands::Both, Some(nd)) => {
                Some(parse_hand(nd).map_err(|e| field(SignFieldError::Nondominant(e)))?)
            }
            (Hands::Both, None) => {
                return Err(err("hands = \"both\" needs a [nondominant] table".into()))
            }
            (_, Some(_)) => return Err(err("a [nondominant] table needs hands = \"both\"".into())),
            (Hands::Symmetric, None) => Some(mirrored(&dominant)),
            (Hands::Dominant, None) => None,
        };
        let duration = raw.duration.unwrap_or(0.6);
        if !(0.1..=5.0).contains(&duration) {
            return Err(err(format!("duration {duration} s is outside 0.1..5")));
        }
        if let Some(h) = raw.hold {
            if !(0.0..=1.0).contains(&h) {
                return Err(err(format!("hold {h} s is outside 0..1")));
            }
        }
        let nonmanual = super::nonmanual::parse_nonmanual(
            raw.face.as_deref(),
            raw.mouth.as_deref(),
            raw.head.as_deref(),
        )
        .map_err(|e| field(e.into()))?;
        Ok((
            name.clone(),
            SignDescription {
                name,
                source: raw.source,
                hands,
                dominant,
                nondominant,
                duration,
                hold: raw.hold,
                nonmanual,
            },
        ))
    }
}

pub fn load_signs(path: &Path) -> Result<Vec<(String, SignDescription)>, GenerateError> {
    let text = std::fs::read_to_string(path).map_err(|source| GenerateError::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse_signs(&text, &path.display().to_string())
}

/// Synonyms (word → the sign's word) and function words that are not signed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LexiconExtras {
    pub synonyms: Vec<(String, String)>,
    pub function_words: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLexicon {
    #[serde(default)]
    synonyms: BTreeMap<String, String>,
    #[serde(default)]
    function_words: Vec<String>,
}

pub fn parse_lexicon_extras(text: &str, path: &str) -> Result<LexiconExtras, GenerateError> {
    let raw: RawLexicon = toml::from_str(text).map_err(|e| GenerateError::Toml {
        path: path.to_string(),
        message: e.to_string(),
    })?;
    Ok(LexiconExtras {
        synonyms: raw.synonyms.into_iter().collect(),
        function_words: raw.function_words,
    })
}

pub fn load_lexicon_extras(path: &Path) -> Result<LexiconExtras, GenerateError> {
    let text = std::fs::read_to_string(path).map_err(|source| GenerateError::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse_lexicon_extras(&text, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_a_sign_and_reports_bad_fields() {
        let text = r#"
[signs."你好"]
source = "test"
handshape = "finger2"
location = "chest near"
palm = "down"
direction = "out-left"
movement = "straight out small repeat 2"
duration = 0.8
"#;
        let signs = parse_signs(text, "t.toml").unwrap();
        let s = &signs[0].1;
        assert_eq!(s.hands, Hands::Dominant);
        assert_eq!(s.dominant.location.distance, Distance::Near);
        assert_eq!(s.dominant.movement.repeat, 2);
        assert!((s.dominant.direction - DVec3::new(1.0, 0.0, 1.0).normalize()).length() < 1e-12);
        let bad = text.replace("\"down\"", "\"sideways\"");
        let e = parse_signs(&bad, "t.toml").unwrap_err().to_string();
        assert!(e.contains("你好") && e.contains("sideways"), "{e}");
        let bad = text.replace("\"out-left\"", "\"down\"");
        assert!(parse_signs(&bad, "t.toml").is_err());
        let bad = text.replace("straight out small", "zigzag");
        assert!(parse_signs(&bad, "t.toml").is_err());
    }

    /// A bad field gives a typed error that keeps the parser's reason as its source, and the
    /// same one-line message the string errors gave (the CLI and `signpack check` print it).
    #[test]
    fn field_errors_are_typed_with_their_messages() {
        let text = r#"
[signs."你好"]
source = "test"
hands = "both"
handshape = "finger2"
location = "chest near"
palm = "down"
direction = "out-left"
movement = "straight out small"
[signs."你好".nondominant]
handshape = "flat"
location = "belly"
palm = "up"
direction = "out"
"#;
        assert!(parse_signs(text, "t.toml").is_ok());
        let fail = |from: &str, to: &str| {
            let bad = text.replacen(from, to, 1);
            match parse_signs(&bad, "t.toml").unwrap_err() {
                GenerateError::Description { sign, path, source } => {
                    assert_eq!((sign.as_str(), path.as_str()), ("你好", "t.toml"));
                    let message = GenerateError::Description {
                        sign,
                        path,
                        source: source.clone(),
                    }
                    .to_string();
                    (source, message)
                }
                e => panic!("{bad}: {e}"),
            }
        };
        let (e, message) = fail("palm = \"down\"", "palm = \"sideways\"");
        assert_eq!(
            e,
            SignFieldError::Hand(HandError::Palm(DirectionError::Unknown("sideways".into())))
        );
        assert_eq!(
            message,
            "sign \"你好\": t.toml: palm: \"sideways\" is not a direction (up, down, left, right, \
             out, in, joined by '-')"
        );
        let (e, message) = fail("\"out-left\"", "\"down\"");
        assert!(matches!(
            e,
            SignFieldError::Hand(HandError::Parallel { .. })
        ));
        assert!(
            message.ends_with("palm \"down\" and finger direction \"down\" are (nearly) parallel"),
            "{message}"
        );
        let (e, message) = fail("straight out small", "zigzag");
        assert_eq!(
            e,
            SignFieldError::Hand(HandError::Movement(MovementError::Unknown("zigzag".into())))
        );
        assert!(
            message.ends_with(
                ": \"zigzag\": movement is none | straight|arc|circle <direction> \
                 [small|medium|large] | wiggle, optionally with repeat N"
            ),
            "{message}"
        );
        let (e, message) = fail("straight out small", "straight up-down");
        assert_eq!(
            e,
            SignFieldError::Hand(HandError::Movement(MovementError::Direction(
                DirectionError::Repeated("up-down".into())
            )))
        );
        assert!(
            message.ends_with(": direction \"up-down\" repeats or opposes an axis"),
            "{message}"
        );
        let (e, message) = fail("location = \"belly\"", "location = \"knee\"");
        assert_eq!(
            e,
            SignFieldError::Nondominant(HandError::Location(LocationError::UnknownPlace(
                "knee".into()
            )))
        );
        assert!(
            message.ends_with(&format!(
                ": nondominant: \"knee\" is not a place ({})",
                PLACES.join(", ")
            )),
            "{message}"
        );
        let (e, _) = fail("movement = \"straight out small\"", "face = \"grin\"");
        assert_eq!(
            e,
            SignFieldError::NonManual(NonManualError::Face("grin".into()))
        );
        // The source chain reaches the parser's reason.
        let err = parse_signs(&text.replacen("\"down\"", "\"sideways\"", 1), "t.toml").unwrap_err();
        let reason = std::error::Error::source(&err)
            .and_then(std::error::Error::source)
            .expect("the direction's reason");
        assert_eq!(
            reason.to_string(),
            DirectionError::Unknown("sideways".into()).to_string()
        );
    }

    #[test]
    fn symmetric_signs_mirror_the_dominant_hand() {
        let text = r#"
[signs.x]
source = "test"
hands = "symmetric"
handshape = "flat"
location = "neutral"
palm = "left"
direction = "out"
movement = "straight right small"
"#;
        let s = &parse_signs(text, "t").unwrap()[0].1;
        let nd = s.nondominant.as_ref().unwrap();
        assert_eq!(nd.palm, DVec3::NEG_X);
        assert_eq!(nd.movement.path, Path3::Straight(DVec3::X, Size::Small));
    }
}
