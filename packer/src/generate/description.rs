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

/// Places a hand can be put, resolved on the rest pose by [`super::body::Body::place`]; the
/// `other-…` places are points of the other hand where the dominant hand acts on it as on a base
/// ([`OTHER_HAND_POINTS`]).
pub const PLACES: [&str; 26] = [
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
    "other-palm",
    "other-back",
    "other-fingers",
    "other-tips",
    "other-thumb",
    "other-index",
    "other-wrist",
];

/// The places on the other hand (the base a dominant hand touches, strokes or moves on): its
/// palm, the back of the hand, the four fingers (their middle joints), the fingertips, the thumb,
/// the index finger and the wrist (its palm side, the pulse point).
pub const OTHER_HAND_POINTS: [&str; 7] = [
    "other-palm",
    "other-back",
    "other-fingers",
    "other-tips",
    "other-thumb",
    "other-index",
    "other-wrist",
];

/// Whether `place` is a point of the other hand ([`OTHER_HAND_POINTS`]).
pub fn on_other_hand(place: &str) -> bool {
    OTHER_HAND_POINTS.contains(&place)
}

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
    /// To the hand's `end_location`, bulging like an arc when `arc` (as written; the generator
    /// resolves it into a [`Path3::Line`] once both places are known).
    To {
        arc: bool,
    },
    /// Along an offset (world, metres): a resolved [`Path3::To`].
    Line {
        offset: DVec3,
        arc: bool,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Movement {
    pub path: Path3,
    /// Fingers flutter during the movement.
    pub wiggle: bool,
    /// Times the movement is made (a straight or arc repeat goes back between strokes).
    pub repeat: u32,
    /// This hand runs half a cycle against the other (交替): its path is the other's turned
    /// round, so one hand goes up while the other comes down. Set on the non-dominant hand only
    /// (a description may write `alternating` on either hand's movement).
    pub alternating: bool,
    /// Movements made after this one, in order (`straight right medium then straight down
    /// medium`): each a path and its repeat, starting where the one before ended.
    pub then: Vec<Movement>,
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
    /// Whether the description gives the palm (`palm = …`) and the fingers' direction; one it
    /// leaves out is the hand's natural one ([`natural_palm`], [`natural_direction`]), and
    /// orientation is measured only on what it gives.
    pub palm_given: bool,
    pub direction_given: bool,
    pub movement: Movement,
    pub contact: Contact,
    /// Where the movement ends (a movement from one place to another: the temple, then in
    /// front); the path is then [`Path3::To`].
    pub end_location: Option<Location>,
    /// The hand's orientation at the movement's end, (palm, fingers), unit: a wrist that turns
    /// (翻转), or turns back and forth with `repeat`.
    pub end_orientation: Option<(DVec3, DVec3)>,
}

impl HandSpec {
    /// Whether the hand changes its shape or its orientation over the movement.
    pub fn changes_state(&self) -> bool {
        self.end_handshape.is_some() || self.end_orientation.is_some()
    }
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
    /// The parts signed after this one (a compound: 医院 is 医生, then a roof), in order; each
    /// is a whole one-part description (its own `next` empty). This description's own fields are
    /// the first part.
    pub next: Vec<SignDescription>,
}

impl SignDescription {
    /// Whether nothing moves while the sign (this part) is made: no path, no wiggle, no change of
    /// handshape or orientation.
    pub fn is_static(&self) -> bool {
        std::iter::once(&self.dominant)
            .chain(&self.nondominant)
            .all(|h| {
                h.movement.path == Path3::None
                    && h.movement.then.is_empty()
                    && !h.movement.wiggle
                    && !h.changes_state()
            })
    }

    /// The parts in order: this one (as a one-part description) and then [`SignDescription::next`].
    pub fn parts(&self) -> Vec<&SignDescription> {
        std::iter::once(self).chain(&self.next).collect()
    }

    /// This part alone, without the parts after it.
    pub fn first_part(&self) -> SignDescription {
        SignDescription {
            next: Vec::new(),
            ..self.clone()
        }
    }

    /// How many parts the sign has.
    pub fn part_count(&self) -> usize {
        1 + self.next.len()
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    signs: BTreeMap<String, RawSign>,
}

/// A sign's table, and (with `sign` or without `source`) one of its `[[signs.X.part]]` tables:
/// one struct for both so a part takes exactly a sign's fields.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSign {
    source: Option<String>,
    /// In a part: the whole sign of this entry is the part.
    sign: Option<String>,
    /// The parts, signed one after the other (instead of this table's own hand fields).
    part: Option<Vec<RawSign>>,
    hands: Option<String>,
    handshape: Option<String>,
    end_handshape: Option<String>,
    location: Option<String>,
    end_location: Option<String>,
    palm: Option<String>,
    end_palm: Option<String>,
    direction: Option<String>,
    end_direction: Option<String>,
    movement: Option<String>,
    contact: Option<String>,
    duration: Option<f64>,
    hold: Option<f64>,
    nondominant: Option<RawHand>,
    note: Option<String>,
    face: Option<String>,
    mouth: Option<String>,
    head: Option<String>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHand {
    handshape: String,
    #[serde(default)]
    end_handshape: Option<String>,
    location: String,
    #[serde(default)]
    end_location: Option<String>,
    #[serde(default)]
    palm: Option<String>,
    #[serde(default)]
    end_palm: Option<String>,
    #[serde(default)]
    direction: Option<String>,
    #[serde(default)]
    end_direction: Option<String>,
    #[serde(default)]
    movement: Option<String>,
    #[serde(default)]
    contact: Option<String>,
}

impl RawSign {
    /// The dominant hand's fields as a hand, or the name of the first required one missing.
    fn hand(&self) -> Result<RawHand, &'static str> {
        Ok(RawHand {
            handshape: self.handshape.clone().ok_or("handshape")?,
            end_handshape: self.end_handshape.clone(),
            location: self.location.clone().ok_or("location")?,
            end_location: self.end_location.clone(),
            palm: self.palm.clone(),
            end_palm: self.end_palm.clone(),
            direction: self.direction.clone(),
            end_direction: self.end_direction.clone(),
            movement: self.movement.clone(),
            contact: self.contact.clone(),
        })
    }

    /// Whether any field of a one-part sign is set (a sign with parts must have none).
    fn has_part_fields(&self) -> bool {
        self.hands.is_some()
            || self.handshape.is_some()
            || self.end_handshape.is_some()
            || self.location.is_some()
            || self.end_location.is_some()
            || self.palm.is_some()
            || self.end_palm.is_some()
            || self.direction.is_some()
            || self.end_direction.is_some()
            || self.movement.is_some()
            || self.contact.is_some()
            || self.duration.is_some()
            || self.hold.is_some()
            || self.nondominant.is_some()
            || self.face.is_some()
            || self.mouth.is_some()
            || self.head.is_some()
    }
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
    #[error("{0:?}: movement is none | straight|arc|circle <direction> [small|medium|large] | wiggle, optionally with repeat N and alternating; movements made one after the other are joined by then")]
    Unknown(String),
    /// A path with a direction and an `end_location`, which sets the path itself.
    #[error("with an end_location the path goes to that place: write `straight` or `arc` without a direction, or no path")]
    PathAndEndLocation,
    /// A circle to an `end_location`.
    #[error("a circle cannot go to an end_location")]
    CircleTo,
    #[error("each movement joined by `then` needs a path")]
    ThenWithoutPath,
    #[error("at most {MAX_SEGMENTS} movements joined by `then`")]
    TooManySegments,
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
    #[error("end_palm: {0}")]
    EndPalm(#[source] DirectionError),
    #[error("end_direction: {0}")]
    EndDirection(#[source] DirectionError),
    #[error("end_location: {0}")]
    EndLocation(#[source] LocationError),
    #[error("the end's palm and finger direction are (nearly) parallel")]
    EndParallel,
    /// The non-dominant hand is the base the dominant hand acts on; it cannot be on itself.
    #[error("{0:?} is a point of the other hand: only the dominant hand can be placed there")]
    OnItself(String),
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
/// optional size), optionally `wiggle`, `repeat N` and `alternating`; several joined by `then`
/// are made one after the other.
pub fn parse_movement(text: &str) -> Result<Movement, MovementError> {
    parse_movement_for(text, false)
}

/// The most movements one `movement` field may chain with `then`.
pub const MAX_SEGMENTS: usize = 4;

/// [`parse_movement`] for a hand with an `end_location` (`to_place`): its path goes there, so a
/// bare `straight` or `arc` (no direction) says how, and no path is `straight`.
fn parse_movement_for(text: &str, to_place: bool) -> Result<Movement, MovementError> {
    let words: Vec<&str> = text.split_whitespace().collect();
    let mut segments = words.split(|w| *w == "then");
    let first = segments.next().unwrap_or(&[]);
    let mut m = parse_segment(first, to_place)?;
    for seg in segments {
        if seg.is_empty() {
            return Err(MovementError::Unknown("then".into()));
        }
        let next = parse_segment(seg, false)?;
        if next.path == Path3::None {
            return Err(MovementError::ThenWithoutPath);
        }
        m.wiggle |= next.wiggle;
        m.alternating |= next.alternating;
        m.then.push(Movement {
            wiggle: false,
            alternating: false,
            ..next
        });
    }
    if m.then.len() + 1 > MAX_SEGMENTS {
        return Err(MovementError::TooManySegments);
    }
    if !m.then.is_empty() && m.path == Path3::None {
        return Err(MovementError::ThenWithoutPath);
    }
    Ok(m)
}

/// One movement of a `then` chain.
fn parse_segment(words: &[&str], to_place: bool) -> Result<Movement, MovementError> {
    let mut m = Movement {
        path: Path3::None,
        wiggle: false,
        repeat: 1,
        alternating: false,
        then: Vec::new(),
    };
    let mut i = 0;
    while i < words.len() {
        match words[i] {
            "none" => i += 1,
            "wiggle" => {
                m.wiggle = true;
                i += 1;
            }
            "alternating" => {
                m.alternating = true;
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
            kind @ ("straight" | "arc") if to_place => {
                if m.path != Path3::None {
                    return Err(MovementError::TwoPaths);
                }
                if words.get(i + 1).is_some_and(|w| parse_direction(w).is_ok()) {
                    return Err(MovementError::PathAndEndLocation);
                }
                m.path = Path3::To { arc: kind == "arc" };
                i += 1;
            }
            "circle" if to_place => return Err(MovementError::CircleTo),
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
    if to_place && m.path == Path3::None {
        m.path = Path3::To { arc: false };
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

/// The palm a hand holds with its fingers along `direction` where the description does not say:
/// turned toward the midline and a little down, as a relaxed forearm carries it (the right hand's
/// palm faces left; `right` false mirrors it), made perpendicular to the fingers.
pub fn natural_palm(direction: DVec3, right: bool) -> DVec3 {
    let toward_midline = if right { DVec3::X } else { DVec3::NEG_X };
    for preferred in [
        toward_midline + DVec3::NEG_Y * 0.5,
        DVec3::NEG_Z,
        DVec3::NEG_Y,
    ] {
        let p = preferred - direction * preferred.dot(direction);
        if p.length() > 0.3 {
            return p.normalize();
        }
    }
    direction.any_orthonormal_vector()
}

/// The fingers' direction of a hand whose palm faces `palm` where the description does not say:
/// forward and a little up, in the palm's plane.
pub fn natural_direction(palm: DVec3) -> DVec3 {
    for preferred in [DVec3::Z + DVec3::Y * 0.3, DVec3::Y, DVec3::Z] {
        let d = preferred - palm * preferred.dot(palm);
        if d.length() > 0.3 {
            return d.normalize();
        }
    }
    palm.any_orthonormal_vector()
}

/// One hand's fields; `right` for the dominant (right) hand, which a natural palm faces left on.
fn parse_hand(raw: &RawHand, right: bool) -> Result<HandSpec, HandError> {
    let given_palm = raw
        .palm
        .as_deref()
        .map(parse_direction)
        .transpose()
        .map_err(HandError::Palm)?;
    let given_direction = raw
        .direction
        .as_deref()
        .map(parse_direction)
        .transpose()
        .map_err(HandError::Direction)?;
    let (palm, direction) = match (given_palm, given_direction) {
        (Some(p), Some(d)) => (p, d),
        (Some(p), None) => (p, natural_direction(p)),
        (None, Some(d)) => (natural_palm(d, right), d),
        (None, None) => (natural_palm(DVec3::Z, right), DVec3::Z),
    };
    if palm.dot(direction).abs() > 0.8 {
        return Err(HandError::Parallel {
            palm: raw.palm.clone().unwrap_or_default(),
            direction: raw.direction.clone().unwrap_or_default(),
        });
    }
    let contact = match raw.contact.as_deref() {
        None | Some("palm") => Contact::Palm,
        Some("wrist") => Contact::Wrist,
        Some(f) => Contact::Tip(
            super::handshape::finger_index(f).ok_or_else(|| HandError::Contact(f.to_string()))?,
        ),
    };
    let end_location = raw
        .end_location
        .as_deref()
        .map(parse_location)
        .transpose()
        .map_err(HandError::EndLocation)?;
    let end_palm = raw
        .end_palm
        .as_deref()
        .map(parse_direction)
        .transpose()
        .map_err(HandError::EndPalm)?;
    let end_direction = raw
        .end_direction
        .as_deref()
        .map(parse_direction)
        .transpose()
        .map_err(HandError::EndDirection)?;
    // A turned end given by one of its two directions keeps the other as near as it can: the
    // start's, made perpendicular to the new one.
    let end_orientation = match (end_palm, end_direction) {
        (None, None) => None,
        (p, d) => {
            let (p, d) = match (p, d) {
                (Some(p), Some(d)) => (p, d),
                (Some(p), None) => (p, (direction - p * direction.dot(p)).normalize_or_zero()),
                (None, Some(d)) => ((palm - d * palm.dot(d)).normalize_or_zero(), d),
                (None, None) => unreachable!(),
            };
            if p == DVec3::ZERO || d == DVec3::ZERO || p.dot(d).abs() > 0.8 {
                return Err(HandError::EndParallel);
            }
            Some((p, d))
        }
    };
    Ok(HandSpec {
        handshape: raw.handshape.clone(),
        end_handshape: raw.end_handshape.clone(),
        location: parse_location(&raw.location)?,
        palm,
        direction,
        movement: parse_movement_for(
            raw.movement.as_deref().unwrap_or("none"),
            end_location.is_some(),
        )?,
        contact,
        end_location,
        end_orientation,
        palm_given: given_palm.is_some(),
        direction_given: given_direction.is_some(),
    })
}

fn mirror(v: DVec3) -> DVec3 {
    DVec3::new(-v.x, v.y, v.z)
}

/// The dominant hand's spec mirrored across the midline, for `symmetric` signs.
pub fn mirrored(h: &HandSpec) -> HandSpec {
    HandSpec {
        palm: mirror(h.palm),
        direction: mirror(h.direction),
        movement: mirrored_movement(&h.movement),
        end_orientation: h.end_orientation.map(|(p, d)| (mirror(p), mirror(d))),
        ..h.clone()
    }
}

fn mirrored_movement(m: &Movement) -> Movement {
    let path = match &m.path {
        Path3::None => Path3::None,
        Path3::Straight(d, s) => Path3::Straight(mirror(*d), *s),
        Path3::Arc(d, s) => Path3::Arc(mirror(*d), *s),
        Path3::Circle(d, s) => Path3::Circle(mirror(*d), *s),
        Path3::To { arc } => Path3::To { arc: *arc },
        Path3::Line { offset, arc } => Path3::Line {
            offset: mirror(*offset),
            arc: *arc,
        },
    };
    Movement {
        path,
        then: m.then.iter().map(mirrored_movement).collect(),
        ..m.clone()
    }
}

/// Parses a sign file's text; `path` only names it in errors. Signs come sorted by name. A part
/// that names another sign (`sign = "医生"`) must name one of this file
/// ([`parse_sign_files`] resolves names across files).
pub fn parse_signs(
    text: &str,
    path: &str,
) -> Result<Vec<(String, SignDescription)>, GenerateError> {
    let mut files = parse_sign_files(&[(text, path)])?;
    Ok(files.remove(0))
}

/// Parses several sign files at once, `(text, path)` each, and returns each file's signs (sorted
/// by name) in the order given. Parts that name another sign are looked up in all of them (the
/// first file that describes a name wins; the dictionary reports a name described twice).
pub fn parse_sign_files(
    files: &[(&str, &str)],
) -> Result<Vec<Vec<(String, SignDescription)>>, GenerateError> {
    let (out, mut problems) = parse_sign_files_all(files);
    match problems.len() {
        0 => Ok(out),
        1 => Err(problems.remove(0)),
        _ => Err(GenerateError::Many(problems)),
    }
}

/// [`parse_sign_files`] that goes on past a file that does not parse: every file's good signs
/// (none for a file that is not TOML) and every problem.
pub fn parse_sign_files_all(
    files: &[(&str, &str)],
) -> (Vec<Vec<(String, SignDescription)>>, Vec<GenerateError>) {
    let mut problems = Vec::new();
    let mut raws: Vec<(&str, BTreeMap<String, RawSign>)> = Vec::with_capacity(files.len());
    for &(text, path) in files {
        match toml::from_str::<RawFile>(text) {
            Ok(file) => raws.push((path, file.signs)),
            Err(e) => {
                problems.push(GenerateError::Toml {
                    path: path.to_string(),
                    message: e.to_string(),
                });
                raws.push((path, BTreeMap::new()));
            }
        }
    }
    let mut named: BTreeMap<&str, (&RawSign, &str)> = BTreeMap::new();
    for (path, signs) in &raws {
        for (name, raw) in signs {
            named.entry(name.as_str()).or_insert((raw, path));
        }
    }
    let mut out = Vec::with_capacity(raws.len());
    for (path, signs) in &raws {
        let mut here = Vec::with_capacity(signs.len());
        for (name, raw) in signs {
            match parse_sign(name, raw, path, &named, &mut vec![name.clone()]) {
                Ok(sign) => here.push((name.clone(), sign)),
                Err(e) => problems.push(e),
            }
        }
        out.push(here);
    }
    (out, problems)
}

/// The most parts a sign may have (the dictionary's longest compounds have four).
pub const MAX_PARTS: usize = 6;

/// One sign of a sign file: its own fields (one part), or its parts, each inline or the whole
/// of another named sign (`named`), flattened in order. `stack` holds the signs being resolved,
/// to report a cycle.
fn parse_sign(
    name: &str,
    raw: &RawSign,
    path: &str,
    named: &BTreeMap<&str, (&RawSign, &str)>,
    stack: &mut Vec<String>,
) -> Result<SignDescription, GenerateError> {
    let err = |what: String| GenerateError::Sign {
        sign: name.to_string(),
        what: format!("{path}: {what}"),
    };
    let _ = &raw.note;
    let source = raw.source.clone().unwrap_or_default();
    if source.trim().is_empty() {
        return Err(err("`source` is empty".into()));
    }
    if raw.sign.is_some() {
        return Err(err(
            "`sign` names another sign only in a [[part]] table".into()
        ));
    }
    let Some(parts) = &raw.part else {
        let mut sign = parse_part(name, raw, path)?;
        sign.source = source;
        return Ok(sign);
    };
    if raw.has_part_fields() {
        return Err(err(
            "a sign with [[part]] tables describes its hands in the parts, not beside them".into(),
        ));
    }
    let mut flat: Vec<SignDescription> = Vec::new();
    for (k, part) in parts.iter().enumerate() {
        let where_ = |what: String| err(format!("part {}: {what}", k + 1));
        if part.source.is_some() || part.part.is_some() || part.note.is_some() {
            return Err(where_(
                "a part has no `source`, `note` or parts of its own".into(),
            ));
        }
        match &part.sign {
            Some(other) => {
                if part.has_part_fields() {
                    return Err(where_(format!(
                        "a part that is the sign {other:?} has no fields of its own"
                    )));
                }
                if stack.iter().any(|s| s == other) {
                    return Err(where_(format!(
                        "the parts come round to {other:?} again ({} → {other})",
                        stack.join(" → ")
                    )));
                }
                let (raw_other, other_path) = named
                    .get(other.as_str())
                    .ok_or_else(|| where_(format!("{other:?} is not a described sign")))?;
                stack.push(other.clone());
                let whole = parse_sign(other, raw_other, other_path, named, stack);
                stack.pop();
                let whole = whole?;
                for p in whole.parts() {
                    flat.push(p.first_part());
                }
            }
            None => flat.push(parse_part(&format!("{name}#{}", k + 1), part, path)?),
        }
    }
    if flat.len() < 2 {
        return Err(err(
            "[[part]] tables make a sign of two or more parts".into()
        ));
    }
    if flat.len() > MAX_PARTS {
        return Err(err(format!("{} parts: at most {MAX_PARTS}", flat.len())));
    }
    let mut first = flat.remove(0);
    first.name = name.to_string();
    first.source = source.clone();
    for p in &mut flat {
        p.source = source.clone();
    }
    first.next = flat;
    Ok(first)
}

/// One part's fields (a one-part sign's, or one [[part]] table's) as a description named `name`.
fn parse_part(name: &str, raw: &RawSign, path: &str) -> Result<SignDescription, GenerateError> {
    let err = |what: String| GenerateError::Sign {
        sign: name.to_string(),
        what: format!("{path}: {what}"),
    };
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
        sign: name.to_string(),
        path: path.to_string(),
        source,
    };
    let hand = raw
        .hand()
        .map_err(|missing| err(format!("missing field `{missing}`")))?;
    let mut dominant = parse_hand(&hand, true).map_err(|e| field(e.into()))?;
    let mut nondominant = match (hands, &raw.nondominant) {
        (Hands::Both, Some(nd)) => {
            let nd = parse_hand(nd, false).map_err(|e| field(SignFieldError::Nondominant(e)))?;
            for place in std::iter::once(&nd.location).chain(&nd.end_location) {
                if on_other_hand(&place.place) {
                    return Err(field(SignFieldError::Nondominant(HandError::OnItself(
                        place.place.clone(),
                    ))));
                }
            }
            Some(nd)
        }
        (Hands::Both, None) => {
            return Err(err("hands = \"both\" needs a [nondominant] table".into()))
        }
        (_, Some(_)) => return Err(err("a [nondominant] table needs hands = \"both\"".into())),
        (Hands::Symmetric, None) => {
            for place in std::iter::once(&dominant.location).chain(&dominant.end_location) {
                if on_other_hand(&place.place) {
                    return Err(err(format!(
                        "{:?} is a point of the other hand: a mirrored sign has no base hand",
                        place.place
                    )));
                }
            }
            Some(mirrored(&dominant))
        }
        (Hands::Dominant, None) => None,
    };
    let on_base = std::iter::once(&dominant.location)
        .chain(&dominant.end_location)
        .any(|l| on_other_hand(&l.place));
    if on_base && hands != Hands::Both {
        return Err(err(
            "a hand placed on the other hand needs hands = \"both\" and the other hand's table"
                .into(),
        ));
    }
    // Alternation runs the non-dominant hand half a cycle behind, whichever hand says it.
    if let Some(nd) = &mut nondominant {
        if dominant.movement.alternating || nd.movement.alternating {
            nd.movement.alternating = true;
        }
    } else if dominant.movement.alternating {
        return Err(err("`alternating` needs both hands".into()));
    }
    dominant.movement.alternating = false;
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
    Ok(SignDescription {
        name: name.to_string(),
        source: String::new(),
        hands,
        dominant,
        nondominant,
        duration,
        hold: raw.hold,
        nonmanual,
        next: Vec::new(),
    })
}

pub fn load_signs(path: &Path) -> Result<Vec<(String, SignDescription)>, GenerateError> {
    let text = std::fs::read_to_string(path).map_err(|source| GenerateError::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse_signs(&text, &path.display().to_string())
}

/// Reads and parses several sign files together ([`parse_sign_files_all`]): each file's good
/// signs (none for one that does not read or parse) and every problem.
pub fn load_sign_files(
    paths: &[std::path::PathBuf],
) -> (Vec<Vec<(String, SignDescription)>>, Vec<GenerateError>) {
    let mut texts = Vec::with_capacity(paths.len());
    let mut problems = Vec::new();
    for path in paths {
        match std::fs::read_to_string(path) {
            Ok(t) => texts.push(Some((t, path.display().to_string()))),
            Err(source) => {
                problems.push(GenerateError::Io {
                    path: path.display().to_string(),
                    source,
                });
                texts.push(None);
            }
        }
    }
    let files: Vec<(&str, &str)> = texts
        .iter()
        .flatten()
        .map(|(t, p)| (t.as_str(), p.as_str()))
        .collect();
    let (parsed, more) = parse_sign_files_all(&files);
    problems.extend(more);
    // Back in the order given, nothing for a file that did not read.
    let mut parsed = parsed.into_iter();
    let out = texts
        .iter()
        .map(|t| match t {
            Some(_) => parsed.next().unwrap_or_default(),
            None => Vec::new(),
        })
        .collect();
    (out, problems)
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
                 [small|medium|large] | wiggle, optionally with repeat N and alternating; \
                 movements made one after the other are joined by then"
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
