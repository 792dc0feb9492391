//! `signpack draft`: a sign description drafted from the national dictionary's 打法.
//!
//! A sign's description ([`crate::reference::RefSign`]) is cut into its parts
//! ([`crate::reference::split_description`]), each part's clauses are read into facts
//! ([`read`]), and the facts are composed into this project's description format
//! (`assets/signs/README.md`): one [`DraftPart`] a part, each with its hands, handshapes,
//! orientation, places, movement, repetition and face. Where the book is silent the draft takes
//! the default a signer would (a hand with no place is in the signing space; an index with no
//! direction points up), and [`Draft::to_toml`] writes the description with every clause it
//! could not read marked.
//!
//! A draft is where an entry starts, not where it ends: it is looked at against the drawing,
//! rendered, and corrected by hand. Its marks quote the book and must never be committed.
//!
//! [`SignFeatures`] are the few things `signpack check --reference` compares between an entry and
//! its sign: one hand or two, the place (head, trunk, the space in front), the handshape, the
//! repetition, the number of parts.

pub mod read;

use std::collections::{BTreeSet, HashMap};

use read::{Dir, Extent, Facet, Fact, Form, Motion, Pair, ReadClause, Side, Speed, Toward, Who};

use crate::reference::{split_description, RefSign};

/// One hand as the draft composes it, in the description's words.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DraftHand {
    pub handshape: String,
    pub end_handshape: Option<String>,
    /// `place [touch|near]`.
    pub location: String,
    pub end_location: Option<String>,
    pub contact: Option<String>,
    pub palm: String,
    pub direction: String,
    /// Whether the book gives the palm and the fingers' direction: one it leaves out is written
    /// out of the description (the generator takes the natural one).
    pub palm_given: bool,
    pub direction_given: bool,
    pub end_palm: Option<String>,
    pub end_direction: Option<String>,
    /// The `movement` field; empty for none.
    pub movement: String,
}

/// One part of a sign, drafted.
#[derive(Clone, Debug, PartialEq)]
pub struct DraftPart {
    pub hands: &'static str,
    pub dominant: DraftHand,
    pub nondominant: Option<DraftHand>,
    pub duration: f64,
    pub face: Option<&'static str>,
    pub mouth: Option<&'static str>,
    pub head: Option<&'static str>,
    /// The part is the whole of another entry's sign (its description is that sign's): the
    /// draft names it (`sign = "…"`).
    pub same_as: Option<String>,
    /// The clauses as read (their text is the book's: for the terminal only).
    pub clauses: Vec<ReadClause>,
    /// A one-part sign that is another entry's whole sign: drafted in full, and the marks say
    /// a synonym may serve instead.
    pub same_sign_as: Option<String>,
    /// What the composition could not place (a second movement after the first, a composed
    /// shape it has no form for): shown beside the unread clauses.
    pub unplaced: Vec<String>,
}

impl DraftPart {
    /// Whether every clause was read and everything read was placed.
    pub fn is_whole(&self) -> bool {
        self.clauses.iter().all(|c| c.unread.is_empty()) && self.unplaced.is_empty()
    }
}

/// A sign drafted from the reference.
#[derive(Clone, Debug, PartialEq)]
pub struct Draft {
    pub word: String,
    pub sign_id: u32,
    /// The variant (①②) of `word` this sign is, if the word has several.
    pub variant: Option<u32>,
    pub parts: Vec<DraftPart>,
    /// The book's notes on the sign's use (foreign signs, regional variants).
    pub notes: Vec<String>,
}

impl Draft {
    /// Every clause read, everything placed.
    pub fn is_whole(&self) -> bool {
        self.parts.iter().all(DraftPart::is_whole)
    }
    /// (clauses read whole, clauses in all).
    pub fn clause_counts(&self) -> (usize, usize) {
        let all: Vec<&ReadClause> = self.parts.iter().flat_map(|p| &p.clauses).collect();
        (
            all.iter().filter(|c| c.unread.is_empty()).count(),
            all.len(),
        )
    }
}

/// What the draft may name as a part's whole sign: the entries the dictionary describes, and for
/// each reference sign id the entry that follows it.
#[derive(Clone, Debug, Default)]
pub struct DraftContext {
    /// Reference part text → the entry whose whole one-part sign it is.
    pub parts_by_text: HashMap<String, String>,
}

impl DraftContext {
    /// Parts of the reference that are the one-part sign of a word in `entries`.
    pub fn new<'a>(
        reference: &crate::reference::Reference,
        entries: impl IntoIterator<Item = &'a str>,
    ) -> DraftContext {
        let mut parts_by_text = HashMap::new();
        let entries: BTreeSet<&str> = entries.into_iter().collect();
        for word in &entries {
            for sign in reference.signs_for(word).into_iter().take(1) {
                let split = sign.split();
                if split.parts.len() == 1 {
                    parts_by_text
                        .entry(normalise_part(&split.parts[0]))
                        .or_insert_with(|| word.to_string());
                }
            }
        }
        DraftContext { parts_by_text }
    }
}

fn normalise_part(text: &str) -> String {
    read::strip_alternatives(text)
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect::<String>()
        .trim_end_matches('。')
        .to_string()
}

/// Drafts `sign` for `word`.
pub fn draft(word: &str, sign: &RefSign, ctx: &DraftContext) -> Draft {
    let split = split_description(&sign.description);
    let mut parts: Vec<DraftPart> = split
        .parts
        .iter()
        .map(|text| {
            let clauses = read::read_part(text);
            let mut part = compose(&clauses);
            part.clauses = clauses;
            let key = normalise_part(text);
            // A part of a compound that is another entry's whole sign names it; a one-part sign
            // that is another entry's is drafted in full (the marks say a synonym may serve).
            if let Some(other) = ctx.parts_by_text.get(&key) {
                if other != word && split.parts.len() > 1 {
                    part.same_as = Some(other.clone());
                } else if other != word {
                    part.same_sign_as = Some(other.clone());
                }
            }
            part
        })
        .collect();
    // More parts than a description has: the draft keeps the first and says so.
    if parts.len() > crate::generate::description::MAX_PARTS {
        parts.truncate(crate::generate::description::MAX_PARTS);
        if let Some(last) = parts.last_mut() {
            last.unplaced
                .push("more parts than a description has (the rest left out)".into());
        }
    }
    Draft {
        word: word.to_string(),
        sign_id: sign.id,
        variant: sign.variant_for(word),
        parts,
        notes: split.notes,
    }
}

/// One hand's facts, gathered over a part.
#[derive(Clone, Debug, Default)]
struct HandFacts {
    used: bool,
    shape: Option<&'static str>,
    form: Option<Form>,
    palm: Option<Dir>,
    tips: Option<Dir>,
    web: Option<Dir>,
    place: Option<(&'static str, bool)>,
    end_place: Option<(&'static str, bool)>,
    motion: Option<Motion>,
    /// Movements after the first (先…再…, 然后…), each with its count.
    then: Vec<(Motion, Option<u32>)>,
    repeat: Option<u32>,
    to_shape: Option<&'static str>,
    flex: Option<&'static str>,
    wiggle: bool,
    turn: bool,
    /// The wrist turns the fingers this way (向下转腕).
    turn_toward: Option<Toward>,
    end_palm: Option<Dir>,
    /// The fingers' direction after a turn (翻转为指尖朝上).
    end_tips: Option<Dir>,
    /// The end was taken from a form word (然后直立): a facing said after it is more exact.
    end_soft: bool,
    /// The book has said 然后 / 再 since the hand was first described: what it says of the
    /// hand now is where it ends.
    later: bool,
    /// The side of the body named with the hand's place (左胸部).
    place_side: Option<Side>,
    still: bool,
    /// How big the movements are, where the book says (幅度要大些).
    size: Option<Extent>,
    /// The part of the hand put at the place (拇指尖抵于…, 掌心贴于…).
    contact: Option<&'static str>,
    /// The shape of the fingers the book names as acting (右手食指点…), for a hand it gives no
    /// shape.
    part_shape: Option<&'static str>,
}

impl HandFacts {
    /// Whether anything of the hand moves.
    fn moves(&self) -> bool {
        self.motion.is_some()
            || self.end_place.is_some()
            || self.flex.is_some()
            || self.wiggle
            || self.turn
            || self.to_shape.is_some()
    }
    /// Whether the hand goes anywhere (a path, not only a change of shape).
    fn moves_on_path(&self) -> bool {
        self.motion.is_some() || self.end_place.is_some()
    }
    /// Whether the fingertips are put on a place of the body (指尖抵于前额): they point at it.
    fn tips_on_place(&self) -> bool {
        matches!(self.contact, Some("tips" | "index" | "middle"))
            && self
                .place
                .is_some_and(|(p, touch)| touch && read::toward_place(p).is_some())
    }
    /// Adds a movement: the first, or one after it (先…再…).
    fn push_motion(&mut self, m: Motion) {
        if self.motion.is_none() && self.end_place.is_some() {
            // Gone to a place first (移至…，然后前后移动): this movement comes after the path.
            if self.then.last().map(|t| t.0) != Some(m) {
                self.then.push((m, None));
            }
        } else if self.motion.is_none() {
            self.motion = Some(m);
        } else if !matches!(m, Motion::Tap)
            && self.then.last().map_or(self.motion, |t| Some(t.0)) != Some(m)
        {
            self.then.push((m, None));
        }
    }
}

/// The facing a form gives the hand on the right (`right`) or the left: (fingers, palm).
fn form_facing(form: Form, right: bool) -> (Dir, Dir) {
    let across = if right { Dir::LEFT } else { Dir::RIGHT };
    match form {
        Form::Level => (Dir::OUT, Dir::DOWN),
        Form::Across => (across, Dir::DOWN),
        Form::Upright => (Dir::UP, Dir::OUT),
        Form::Sideways => (Dir::OUT, across),
        Form::AcrossUpright => (across, Dir::IN),
        Form::Slanting => (Dir::OUT.and(across), Dir::DOWN),
        Form::SlantingUp => (Dir::UP.and(Dir::OUT), across),
        Form::Hanging => (Dir::DOWN, Dir::IN),
    }
}

/// Shapes a fist-like hand has: its "fingers" are the hand's axis, the palm toward the midline.
fn fist_like(shape: &str) -> bool {
    matches!(
        shape,
        "fist"
            | "thumb-out"
            | "thumb-pinky"
            | "hollow"
            | "o"
            | "ring"
            | "pinch"
            | "pinch3"
            | "finger5"
    )
}

/// The palm from the fingers and the thumb's side (`web`) for the hand on the right or left.
fn palm_from(tips: Dir, web: Dir, right: bool) -> Dir {
    // Right hand: web = fingers × palm, so palm = web × fingers; the left hand mirrors it.
    if right {
        web.cross(tips)
    } else {
        tips.cross(web)
    }
}

fn tips_from(palm: Dir, web: Dir, right: bool) -> Dir {
    if right {
        palm.cross(web)
    } else {
        web.cross(palm)
    }
}

fn parallel(a: Dir, b: Dir) -> bool {
    let (la, lb) = (a.dot(a) as f64, b.dot(b) as f64);
    la == 0.0 || lb == 0.0 || (a.dot(b) as f64).abs() / (la * lb).sqrt() > 0.8
}

/// The hand's (fingers, palm) from what the book says, with a signer's defaults for the rest,
/// and whether the book gives each ((fingers, palm) given): a direction the book leaves out is
/// left out of the description too, so the generator takes the hand's natural one and the
/// check does not hold the hand to a default.
fn facing(h: &HandFacts, shape: &str, right: bool) -> (Dir, Dir, (bool, bool)) {
    let across = if right { Dir::LEFT } else { Dir::RIGHT };
    // Fingertips put on the face or the body with no direction said point at it.
    let tips_at = h
        .tips_on_place()
        .then(|| h.place.and_then(|(p, _)| read::toward_place(p)))
        .flatten()
        .map(|t| t.for_hand(right, Dir::OUT));
    let h = &HandFacts {
        tips: h
            .tips
            .or(if h.palm.is_none() && h.web.is_none() && h.form.is_none() {
                tips_at
            } else {
                None
            }),
        ..h.clone()
    };
    let (form_tips, form_palm) = match h.form {
        Some(f) => {
            let (t, p) = form_facing(f, right);
            (Some(t), Some(p))
        }
        None => (None, None),
    };
    let thumb_shape = shape == "thumb-out";
    // For a hand with only the thumb out, 指尖 is the thumb: its direction is the web's.
    let (tips_fact, web_fact) = if thumb_shape && h.tips.is_some() && h.web.is_none() {
        (None, h.tips)
    } else {
        (h.tips, h.web)
    };
    let mut tips = tips_fact;
    let mut palm = h.palm;
    if let (Some(w), None, Some(t)) = (web_fact, palm, tips) {
        let p = palm_from(t, w, right);
        if !p.is_zero() {
            palm = Some(p);
        }
    }
    if let (Some(w), Some(p), None) = (web_fact, palm, tips) {
        let t = tips_from(p, w, right);
        if !t.is_zero() {
            tips = Some(t);
        }
    }
    if let (Some(w), None, None) = (web_fact, palm, tips) {
        // Only the web: the fingers forward (or up, for a web facing forward or back).
        let t = if w.2 != 0 && w.0 == 0 && w.1 == 0 {
            Dir::UP
        } else {
            Dir::OUT
        };
        let t = if thumb_shape || fist_like(shape) {
            Dir::OUT
        } else {
            t
        };
        let p = palm_from(t, w, right);
        if !p.is_zero() {
            tips = Some(t);
            palm = Some(p);
        }
    }
    let tips_said = tips.is_some() || form_tips.is_some();
    let palm_said = palm.is_some() || form_palm.is_some() || h.turn;
    let tips = tips.or(form_tips);
    let palm = palm.or(form_palm);
    let default_palm_for = |t: Dir| -> Dir {
        if t.1 > 0 && t.0 == 0 && t.2 == 0 {
            if fist_like(shape) {
                across
            } else {
                Dir::OUT
            }
        } else if t.1 < 0 && t.0 == 0 && t.2 == 0 {
            Dir::IN
        } else if fist_like(shape) {
            across
        } else {
            Dir::DOWN
        }
    };
    let default_for_tips = |t: Dir| -> Dir {
        let first = default_palm_for(t);
        // A fist-like hand pointing across (指尖朝左) has its palm down, not across.
        if !parallel(first, t) {
            first
        } else if parallel(Dir::DOWN, t) {
            Dir::IN
        } else {
            Dir::DOWN
        }
    };
    let default_for_palm = |p: Dir| -> Dir {
        let m = p.main_axis();
        if m.1 != 0 {
            Dir::OUT
        } else if m.2 != 0 {
            if fist_like(shape) {
                across.opposite().opposite()
            } else {
                Dir::UP
            }
        } else {
            Dir::OUT
        }
    };
    let (t, p) = match (tips, palm) {
        (Some(t), Some(p)) if !parallel(t, p) => (t, p),
        (Some(t), Some(_)) => (t, default_for_tips(t)),
        (Some(t), None) => (t, default_for_tips(t)),
        (None, Some(p)) => (default_for_palm(p), p),
        // Nothing said: a fist or an open hand forward, its palm to the midline; fingers up.
        (None, None)
            if fist_like(shape)
                || matches!(
                    shape,
                    "flat" | "finger2345" | "curved" | "claw" | "cee" | "bunch"
                ) =>
        {
            (Dir::OUT, across)
        }
        (None, None) => (Dir::UP, Dir::OUT),
    };
    let conflict = matches!((tips, palm), (Some(t0), Some(p0)) if parallel(t0, p0));
    let p = if parallel(t, p) {
        default_for_tips(t)
    } else {
        p
    };
    // A hand whose only orientation is its fingers touching the face or the body keeps both
    // (the default palm is part of how it touches).
    (t, p, (tips_said, palm_said && !conflict))
}

/// The shape a hand bends into (弯动) from `shape`; `None` for a hand with no finger held out
/// to bend (a fist, a pinch).
fn bent(shape: &str) -> Option<&'static str> {
    Some(match shape {
        "finger2" => "hook2",
        // The thumb stays out while the index bends (有): a small C.
        "L" => "c-index",
        "finger23" | "finger23spread" | "cross23" => "bent23",
        "flat" | "finger2345-thumbin" => "flat-bent",
        "finger2345" | "curved" | "cee" => "claw",
        "thumb-out" | "finger5" | "thumb-pinky" | "horns" => "fist",
        "finger234" | "finger345" | "thumb-index-middle" | "thumb-index-pinky" => "claw",
        "c-index" => "pinch",
        _ => return None,
    })
}

/// The shape a hand opens into (弹开, 分开) from `shape`: a pinch or a fist flicks its fingers
/// open, two fingers spread.
fn opened(shape: &str) -> &'static str {
    match shape {
        "finger23" | "cross23" | "bent23" => "finger23spread",
        "hook2" => "finger2",
        "ring" => "c-index",
        _ => "finger2345",
    }
}

fn place_class(place: &str) -> PlaceClass {
    match place {
        "head-top" | "forehead" | "eyes" | "nose" | "mouth" | "chin" | "cheek" | "ear"
        | "earlobe" => PlaceClass::Head,
        "neck" | "shoulder" | "chest" | "belly" | "side" => PlaceClass::Trunk,
        _ => PlaceClass::Space,
    }
}

/// The three places `check --reference` tells apart.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PlaceClass {
    Head,
    Trunk,
    /// The space in front of the body (and the other hand).
    Space,
}

/// The direction away from a place, for a tap that starts on it.
fn away_from(place: &str, right: bool) -> Dir {
    let side = if right { Dir::RIGHT } else { Dir::LEFT };
    match place {
        "forehead" | "cheek" => Dir::OUT.and(side),
        "ear" | "earlobe" | "side" | "shoulder" => side,
        "head-top" => Dir::UP,
        // Two hands meeting (互碰): each off to its own side and back.
        "other-hand" => side,
        p if p.starts_with("other-") => Dir::UP,
        _ => Dir::OUT,
    }
}

/// Places whose point is on the hand's own side of the body (the description has no way to
/// put a hand on the other side's).
fn sided(place: &str) -> bool {
    matches!(
        place,
        "forehead"
            | "cheek"
            | "ear"
            | "earlobe"
            | "shoulder"
            | "side"
            | "neutral"
            | "neutral-high"
            | "neutral-low"
    )
}

const OTHER_SIDE: &str = "a place on the other side of the body (左肩 for the right hand)";

/// One movement in the description's words, for the hand on the right or the left at `place`,
/// its fingers pointing `tips`; `size` where the book says how big.
fn motion_words(
    m: Motion,
    right: bool,
    place: &str,
    tips: Dir,
    size: Option<Extent>,
) -> Option<String> {
    let sized = |e: Extent| size_word(size.unwrap_or(e));
    // 向外 from a place at the side of the head (the temple, the cheek, the ear) is away from the
    // head there: to the hand's side, not straight forward.
    let outward = |t: Toward| {
        let d = t.for_hand(right, tips);
        if t == Toward::Away
            && matches!(place, "forehead" | "cheek" | "ear" | "earlobe" | "shoulder")
        {
            away_from(place, right)
        } else {
            d
        }
    };
    match m {
        Motion::Straight(t, e) => {
            let d = outward(t);
            (!d.is_zero()).then(|| format!("straight {} {}", d.words(), sized(e)))
        }
        Motion::Arc(t, e) => {
            let d = outward(t);
            (!d.is_zero()).then(|| format!("arc {} {}", d.words(), sized(e)))
        }
        Motion::Circle(axis, e) => {
            let a = if right { axis } else { axis.mirror() };
            Some(format!("circle {} {}", a.words(), sized(e)))
        }
        // To and fro is the same either way: the left hand's mirrors the right's.
        Motion::Shake(axis) => {
            let a = if right { axis } else { axis.mirror() };
            Some(format!("straight {} {}", a.words(), sized(Extent::Small)))
        }
        Motion::Tap => Some(format!(
            "straight {} small",
            away_from(place, right).words()
        )),
        // Along the surface: toward the signer on the base hand, down the face and the body.
        Motion::Stroke => Some(format!(
            "straight {} small",
            if place.starts_with("other-") {
                Dir::IN
            } else {
                Dir::DOWN
            }
            .words()
        )),
        Motion::Away(e) => Some(format!(
            "straight {} {}",
            away_from(place, right).words(),
            sized(e)
        )),
    }
}

fn size_word(e: Extent) -> &'static str {
    match e {
        Extent::Small => "small",
        Extent::Medium => "medium",
        Extent::Large => "large",
    }
}

/// `v` turned about the axis `tips × to` by the angle from `tips` to `to` (a wrist turning the
/// fingers from `tips` to `to`), as the nearest direction.
fn turned(v: Dir, tips: Dir, to: Dir) -> Dir {
    let f = |d: Dir| [d.0 as f64, d.1 as f64, d.2 as f64];
    let norm = |a: [f64; 3]| {
        let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        [a[0] / l, a[1] / l, a[2] / l]
    };
    let (t, d, v) = (norm(f(tips)), norm(f(to)), f(v));
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let axis = cross(t, d);
    let s = dot(axis, axis).sqrt();
    let cos = dot(t, d);
    if s < 1e-9 {
        return Dir(v[0] as i8, v[1] as i8, v[2] as i8);
    }
    let k = [axis[0] / s, axis[1] / s, axis[2] / s];
    let kv = cross(k, v);
    let kd = dot(k, v);
    let r: Vec<f64> = (0..3)
        .map(|i| v[i] * cos + kv[i] * s + k[i] * kd * (1.0 - cos))
        .collect();
    let round = |x: f64| {
        if x > 0.38 {
            1
        } else if x < -0.38 {
            -1
        } else {
            0
        }
    };
    Dir(round(r[0]), round(r[1]), round(r[2]))
}

/// The hand's description from its facts, `right` for the dominant hand.
fn hand_of(
    h: &HandFacts,
    right: bool,
    other: Option<&HandFacts>,
    unplaced: &mut Vec<String>,
) -> DraftHand {
    let shape = h
        .shape
        .or_else(|| h.form.map(|_| "flat"))
        .or(h.part_shape)
        .or_else(|| other.and_then(|o| o.shape))
        .unwrap_or("flat");
    let (tips, palm, (tips_given, palm_given)) = facing(h, shape, right);
    let (place, touch) = h.place.unwrap_or(("neutral", false));
    let on_body = !matches!(
        place,
        "neutral" | "neutral-high" | "neutral-low" | "other-hand"
    ) && !place.starts_with("other-");
    let location = if place.starts_with("other-") && place != "other-hand" {
        format!("{place} touch")
    } else if on_body {
        format!("{place} {}", if touch { "touch" } else { "near" })
    } else if place == "other-hand" {
        format!("other-hand {}", if touch { "touch" } else { "near" })
    } else {
        place.to_string()
    };
    let on_base =
        place.starts_with("other-") || h.end_place.is_some_and(|(p, _)| p.starts_with("other-"));
    let contact = match h.contact {
        Some(c @ ("thumb" | "index" | "middle" | "ring" | "pinky" | "wrist")) => Some(c),
        Some("palm") => None,
        Some("tips") | None
            if (on_body && touch) || place.starts_with("other-") || h.end_place.is_some() =>
        {
            match shape {
                "finger2" | "hook2" | "L" | "c-index" | "finger23" | "finger23spread"
                | "bent23" | "cross23" | "horns" | "thumb-index-middle" | "thumb-index-pinky" => {
                    Some("index")
                }
                // The Y hand stands on a base on its little finger, and puts its thumb to the
                // face.
                "thumb-pinky" if on_base => Some("pinky"),
                "thumb-out" | "thumb-pinky" => Some("thumb"),
                "finger5" => Some("pinky"),
                "bunch" | "pinch" | "pinch3" | "ring" | "o" => Some("index"),
                _ if h.contact == Some("tips") => Some("middle"),
                _ => None,
            }
        }
        _ => None,
    };
    let mut movement = Vec::new();
    let mut end_location = h.end_place.map(|(p, touch)| {
        if p.starts_with("other-") && p != "other-hand" {
            format!("{p} touch")
        } else if matches!(p, "neutral" | "neutral-high" | "neutral-low") {
            p.to_string()
        } else if p == "other-hand" {
            format!("other-hand {}", if touch { "touch" } else { "near" })
        } else {
            format!("{p} {}", if touch { "touch" } else { "near" })
        }
    });
    let repeat = h.repeat.unwrap_or(1).clamp(1, 6);
    let mut end_handshape = h.to_shape.filter(|s| *s != shape).map(str::to_string);
    if end_location.as_deref() == Some(location.as_str()) {
        end_location = None;
    }
    // A movement onto a place with no start said (down onto the other palm): it starts off that place,
    // out from it where the hand comes from, not wherever the default place is.
    let mut location = location;
    if h.place.is_none() {
        if let Some((end, _)) = h.end_place {
            if end.starts_with("other-") && end != "other-hand"
                || !matches!(
                    end,
                    "neutral" | "neutral-high" | "neutral-low" | "other-hand"
                )
            {
                location = format!("{end} far");
            }
        }
    }
    let words = |m: Motion| motion_words(m, right, place, tips, h.size);
    match h.motion {
        _ if end_location.is_some() => {
            if matches!(h.motion, Some(Motion::Arc(..))) {
                movement.push("arc".to_string());
            }
        }
        Some(m) => movement.extend(words(m)),
        None => {}
    }
    // Movements after the first, joined by `then` (a path to a place takes the first's slot).
    let first_is_path = !movement.is_empty() || end_location.is_some();
    let mut then = Vec::new();
    for (m, n) in &h.then {
        match words(*m) {
            Some(w) if first_is_path || !then.is_empty() => {
                let n = n.unwrap_or(1).clamp(1, 6);
                then.push(if n > 1 { format!("{w} repeat {n}") } else { w });
            }
            Some(w) if movement.is_empty() => movement.push(w),
            _ => {}
        }
    }
    if then.len() + 1 > crate::generate::description::MAX_SEGMENTS {
        then.truncate(crate::generate::description::MAX_SEGMENTS - 1);
        unplaced.push("more movements than a description chains".into());
    }
    if let Some(kind) = h.flex {
        let to = match kind {
            "bend" => bent(shape).unwrap_or(shape),
            "pinch" => "pinch",
            "open" => opened(shape),
            _ => {
                if shape == "bunch" {
                    "finger2345"
                } else {
                    "bunch"
                }
            }
        };
        if to != shape {
            end_handshape = Some(to.to_string());
        }
    }
    if h.wiggle {
        movement.push("wiggle".into());
    }
    let shake_repeat = matches!(h.motion, Some(Motion::Shake(_))) && h.repeat.is_none();
    if repeat > 1 || shake_repeat {
        movement.push(format!("repeat {}", if shake_repeat { 2 } else { repeat }));
    }
    if !then.is_empty() && (!movement.is_empty() || end_location.is_some()) {
        if movement.is_empty() {
            movement.push("straight".into());
        }
        for t in then {
            movement.push(format!("then {t}"));
        }
    }
    let (end_palm, end_direction) = end_orientation(h, right, tips, palm);
    // A turn that ends where it started (再直立 of an upright hand) is no turn.
    let (end_palm, end_direction) =
        if end_palm.unwrap_or(palm) == palm && end_direction.unwrap_or(tips) == tips {
            (None, None)
        } else {
            (end_palm, end_direction)
        };
    if end_location.as_deref() == Some(location.as_str()) {
        end_location = None;
    }
    DraftHand {
        handshape: shape.to_string(),
        end_handshape,
        location,
        end_location,
        contact: contact.map(str::to_string),
        palm: palm.words(),
        direction: tips.words(),
        // A turn starts from a stated facing: both are kept where the hand turns.
        palm_given: palm_given || end_palm.is_some() || end_direction.is_some(),
        direction_given: tips_given || end_palm.is_some() || end_direction.is_some(),
        end_palm: end_palm.map(Dir::words),
        end_direction: end_direction.map(Dir::words),
        movement: movement.join(" "),
    }
}

/// Where a turning wrist leaves the hand: (palm, fingers) at the movement's end. A turn toward a
/// direction (向下转腕) takes the fingers there and the palm with them; a plain turn (翻转)
/// ends in the facing the book gives after it, or turns the palm over.
fn end_orientation(h: &HandFacts, right: bool, tips: Dir, palm: Dir) -> (Option<Dir>, Option<Dir>) {
    if !h.turn {
        return (None, None);
    }
    if let Some(t) = h.turn_toward {
        let to = t.for_hand(right, tips);
        if !to.is_zero() && !parallel(to, tips) {
            let p = turned(palm, tips, to);
            if !p.is_zero() && !parallel(p, to) {
                return (Some(p), Some(to));
            }
        }
        // Toward where the fingers already point (or the palm): the palm turns over.
        if !to.is_zero() && parallel(to, palm) {
            return (Some(to), None);
        }
    }
    match (h.end_palm, h.end_tips) {
        (Some(p), Some(t)) if !parallel(p, t) => (Some(p), Some(t)),
        (Some(p), _) if !parallel(p, tips) => (Some(p), None),
        (Some(p), _) => (Some(p), Some(turned(tips, palm, p))),
        (None, Some(t)) if !parallel(t, palm) => (None, Some(t)),
        (None, Some(t)) => (Some(turned(palm, tips, t)), Some(t)),
        // A turn made once turns the hand over; turned to and fro (翻动两下) it rocks a quarter
        // turn toward the midline and back, as a wrist does fast.
        (None, None) if h.repeat.unwrap_or(1) > 1 => {
            let quarter = if right {
                tips.cross(palm)
            } else {
                palm.cross(tips)
            };
            if quarter.is_zero() {
                (Some(palm.opposite()), None)
            } else {
                (Some(quarter), None)
            }
        }
        (None, None) => (Some(palm.opposite()), None),
    }
}

/// Which hands a clause's facts go to.
fn hands_of<'a>(
    who: Who,
    right: &'a mut HandFacts,
    left: &'a mut HandFacts,
) -> Vec<(&'a mut HandFacts, bool)> {
    match who {
        Who::One | Who::Right => vec![(right, true)],
        Who::Left => vec![(left, false)],
        Who::Both => vec![(right, true), (left, false)],
    }
}

/// Composes one part's clauses into its hands.
fn compose(clauses: &[ReadClause]) -> DraftPart {
    let mut right = HandFacts::default();
    let mut left = HandFacts::default();
    let mut who = Who::One;
    let mut face = None;
    let mut mouth = None;
    let mut head = None;
    let mut together = false;
    let mut alternating = false;
    let mut named_both = false;
    let mut named_left = false;
    let mut compose_shape: Option<&'static str> = None;
    let mut pair_facts: Vec<Pair> = Vec::new();
    let mut unplaced: Vec<String> = Vec::new();
    let mut speed = None;
    for clause in clauses {
        // The part of the hand the clause speaks of (食指尖抵于…): the contact of what it touches.
        let mut part: Option<&'static str> = None;
        let flutter = fingers_flutter(&clause.facts, who);
        for fact in &clause.facts {
            if flutter
                && matches!(
                    fact,
                    Fact::Alternating | Fact::Move(Motion::Tap) | Fact::Repeat(_)
                )
            {
                // One open hand, 交替点动: its fingers tapping in turn flutter.
                if let Fact::Move(_) = fact {
                    for (h, _) in hands_of(who, &mut right, &mut left) {
                        h.wiggle = true;
                    }
                }
                continue;
            }
            let hands = hands_of(who, &mut right, &mut left);
            match fact {
                Fact::Subject(w) => {
                    who = *w;
                    match w {
                        Who::Both => named_both = true,
                        Who::Left => named_left = true,
                        _ => {}
                    }
                    for (h, _) in hands_of(who, &mut right, &mut left) {
                        h.used = true;
                    }
                }
                Fact::Shape(s) => {
                    for (h, _) in hands {
                        // A shape named after the hand has been put somewhere or has moved
                        // (置于前额，然后伸小指) is the one it changes into.
                        if h.moves() || (h.shape.is_some() && (h.place.is_some() || h.later)) {
                            if h.shape != Some(s) {
                                h.to_shape = Some(s);
                            }
                        } else {
                            h.shape = Some(s);
                        }
                    }
                }
                Fact::Form(f) => {
                    for (h, r) in hands {
                        // A form after the hand has moved, or a second form (先平放于…，然后竖立
                        // 起来): the wrist turns the hand into it.
                        if h.moves() || h.later || (h.form.is_some() && h.place.is_some()) {
                            let (t, p) = form_facing(*f, r);
                            h.turn = true;
                            h.end_tips = Some(t);
                            h.end_palm = Some(p);
                            h.end_soft = true;
                        } else {
                            h.form = Some(*f);
                        }
                    }
                }
                Fact::Facing(facet, t) => {
                    for (h, r) in hands {
                        let d = t.for_hand(r, h.tips.unwrap_or(Dir::OUT));
                        // After the hand has moved (or after 然后), a facing it already had, or
                        // one its fingertips on a place rule out at the start (tips on the
                        // forehead, then 指尖朝前), is where it ends: the wrist turns.
                        let known = match facet {
                            Facet::Palm | Facet::Back => h.palm.is_some(),
                            Facet::Tips => h.tips.is_some() || h.tips_on_place(),
                            _ => false,
                        };
                        if (h.motion.is_some() || h.later) && known && !h.turn {
                            h.turn = true;
                        }
                        if h.turn {
                            match facet {
                                Facet::Palm | Facet::Back if h.end_palm.is_none() || h.end_soft => {
                                    let p = if *facet == Facet::Back {
                                        d.opposite()
                                    } else {
                                        d
                                    };
                                    h.end_palm = Some(p);
                                    if h.end_tips.is_some_and(|t| parallel(t, p)) {
                                        h.end_tips = None;
                                    }
                                    continue;
                                }
                                Facet::Tips if h.end_tips.is_none() || h.end_soft => {
                                    h.end_tips = Some(d);
                                    if h.end_palm.is_some_and(|p| parallel(p, d)) {
                                        h.end_palm = None;
                                    }
                                    continue;
                                }
                                _ => {}
                            }
                        }
                        match facet {
                            Facet::Palm => h.palm = Some(d),
                            Facet::Back => h.palm = Some(d.opposite()),
                            Facet::Tips => h.tips = Some(d),
                            Facet::Web => h.web = Some(d),
                            Facet::Edge => h.web = Some(d.opposite()),
                        }
                    }
                }
                Fact::Part { contact, shape, .. } => {
                    part = Some(contact);
                    for (h, _) in hands {
                        h.part_shape = h.part_shape.or(*shape);
                    }
                }
                Fact::Pair(p) => {
                    right.used = true;
                    left.used = true;
                    pair_facts.push(*p);
                    apply_pair(*p, &mut right, &mut left);
                    if let Some(c) = part.filter(|_| pair_touches(*p)) {
                        right.contact = right.contact.or(Some(c));
                        left.contact = left.contact.or(Some(c));
                    }
                }
                Fact::Compose(shape) => {
                    // 一手…搭成“十”字形: one hand's fingers; 双手… / 左手…与右手…: two.
                    let two_named = clause.facts.contains(&Fact::Subject(Who::Left))
                        && clause.facts.contains(&Fact::Subject(Who::Right));
                    if who == Who::Both || two_named {
                        right.used = true;
                        left.used = true;
                        compose_shape = Some(shape);
                    } else {
                        note(&mut unplaced, "a shape one hand's fingers form (搭成…形)");
                    }
                }
                Fact::Place { place, touch } => {
                    for (h, r) in hands {
                        if place.starts_with("other-") && !r {
                            // The left hand alone on "the other hand": on the right one.
                            if who == Who::Left {
                                note(&mut unplaced, read::LEFT_ON_RIGHT);
                            }
                            continue;
                        }
                        if h.place.is_some_and(|p| p.0 == *place) {
                            // The same place again (再碰一下左手拇指背): no new end.
                        } else if h.place.is_none()
                            || h.place
                                .is_some_and(|p| p.0 == "other-hand" || p.0 == "neutral")
                        {
                            h.place = Some((place, *touch));
                        } else if h.moves() && h.end_place.is_none() {
                            h.end_place = Some((place, *touch));
                        }
                        if *touch {
                            if let Some(c) = part {
                                h.contact = h.contact.or(Some(c));
                            }
                        }
                    }
                }
                Fact::EndPlace { place, touch } => {
                    for (h, r) in hands {
                        if place.starts_with("other-") && !r {
                            // The left hand alone on "the other hand": on the right one.
                            if who == Who::Left {
                                note(&mut unplaced, read::LEFT_ON_RIGHT);
                            }
                            continue;
                        }
                        h.end_place = Some((place, *touch));
                        if *touch {
                            if let Some(c) = part {
                                h.contact = h.contact.or(Some(c));
                            }
                        }
                    }
                }
                Fact::Side(side) => {
                    for (h, r) in hands {
                        let other = match side {
                            Side::Left => r,
                            Side::Right => !r,
                            Side::Opposite => true,
                        };
                        let last = h.end_place.or(h.place).map(|p| p.0);
                        if other && last.is_some_and(sided) {
                            note(&mut unplaced, OTHER_SIDE);
                        }
                        // 左胸部, then 右胸部: across the middle of the body.
                        match (h.place_side, side) {
                            (Some(Side::Left), Side::Right) => h.push_motion(Motion::Straight(
                                Toward::Abs(Dir::RIGHT),
                                Extent::Medium,
                            )),
                            (Some(Side::Right), Side::Left) => h.push_motion(Motion::Straight(
                                Toward::Abs(Dir::LEFT),
                                Extent::Medium,
                            )),
                            _ => {}
                        }
                        h.place_side = Some(*side);
                    }
                }
                Fact::Move(m) => {
                    for (h, _) in hands {
                        h.push_motion(*m);
                    }
                }
                Fact::Repeat(n) => {
                    for (h, _) in hands {
                        match h.then.last_mut() {
                            Some(last) if last.1.is_none() => last.1 = Some(*n),
                            Some(_) => {}
                            None => {
                                if h.repeat.is_none() {
                                    h.repeat = Some(*n);
                                }
                            }
                        }
                    }
                }
                Fact::RepeatMore(n) => {
                    for h in [&mut right, &mut left] {
                        if h.moves() {
                            repeat_more(h, *n, &mut unplaced);
                        }
                    }
                }
                Fact::ToShape(s) => {
                    for (h, _) in hands {
                        h.to_shape = Some(s);
                    }
                }
                Fact::Grip(s) => {
                    for (h, _) in hands {
                        // 先张开再相捏: the hand opened first, then pinches.
                        if h.shape.is_none() && h.to_shape.is_some() && !h.moves_on_path() {
                            h.shape = h.to_shape.take();
                        }
                        // A hand described before (一手直立…，其他四指…与拇指捏合) pinches at the
                        // end; one that only pinches, from the start.
                        let described = h.moves() || h.later;
                        // Fingers that bend to the pinch end in it.
                        if h.flex == Some("bend") {
                            h.flex = None;
                        }
                        if h.shape.is_none() && !described {
                            h.shape = Some(s);
                        } else if h.shape != Some(s) {
                            h.to_shape = Some(s);
                        }
                    }
                }
                Fact::Flex("bent") => {
                    for (h, _) in hands {
                        // 食、中、无名指弯曲 as the hand is first named: its shape; later, the
                        // shape it bends into.
                        let base = h.to_shape.or(h.shape).or(h.part_shape).unwrap_or("flat");
                        let b = bent(base).unwrap_or(base);
                        if h.shape.is_none() && !h.moves() {
                            h.shape = Some(b);
                        } else {
                            h.to_shape = Some(b);
                        }
                    }
                }
                Fact::Flex(k) => {
                    for (h, _) in hands {
                        h.flex = Some(k);
                    }
                }
                Fact::Bend(t) => {
                    for (h, _) in hands {
                        // 握拳，向内弯动: nothing to bend but the wrist.
                        if bent(h.shape.or(h.part_shape).unwrap_or("flat")).is_some() {
                            h.flex = Some("bend");
                        } else {
                            h.turn = true;
                            h.turn_toward = Some(*t);
                        }
                    }
                }
                Fact::Wiggle => {
                    for (h, _) in hands {
                        h.wiggle = true;
                    }
                }
                Fact::Turn => {
                    for (h, _) in hands {
                        h.turn = true;
                    }
                }
                Fact::TurnToward(t) => {
                    for (h, _) in hands {
                        h.turn = true;
                        h.turn_toward = Some(*t);
                    }
                }
                Fact::Size(e) => {
                    for h in [&mut right, &mut left] {
                        if h.moves() {
                            h.size = Some(*e);
                        }
                    }
                }
                Fact::Speed(s) => speed = Some(*s),
                Fact::Together => together = true,
                Fact::Alternating => alternating = true,
                Fact::Swap => {
                    right.used = true;
                    left.used = true;
                    // The right hand goes where the left was: down from above, in from in front,
                    // else across to the left; the left, alternating, the other way.
                    let d = if pair_facts.contains(&Pair::RightAbove) {
                        Dir::DOWN
                    } else if pair_facts.contains(&Pair::RightInFront) {
                        Dir::IN
                    } else {
                        Dir::LEFT
                    };
                    for h in [&mut right, &mut left] {
                        h.push_motion(Motion::Straight(Toward::Abs(d), Extent::Medium));
                    }
                    alternating = true;
                }
                Fact::Apart => {
                    drop(hands);
                    let two = who == Who::Both || (left.used && who != Who::Left);
                    if two {
                        right.used = true;
                        left.used = true;
                        let together = pair_facts.contains(&Pair::PalmsTogether);
                        for h in [&mut right, &mut left] {
                            // Hands palm to palm open like a book: they swing apart, the palms
                            // turning up (书, 贝).
                            h.push_motion(if together {
                                Motion::Arc(Toward::OWN_SIDE, Extent::Medium)
                            } else {
                                Motion::Straight(Toward::OWN_SIDE, Extent::Medium)
                            });
                            if together && !h.turn {
                                h.turn = true;
                                h.end_palm = Some(Dir::UP);
                            }
                        }
                    } else {
                        for (h, _) in hands_of(who, &mut right, &mut left) {
                            // 指尖稍分开 as the hand is named: its shape; later, a change.
                            let s = h.to_shape.or(h.shape).unwrap_or("flat");
                            if h.moves() || h.place.is_some() {
                                h.to_shape = Some(opened(s));
                            } else {
                                h.shape = Some(opened(s));
                            }
                        }
                    }
                }
                Fact::Still => {
                    for (h, _) in hands {
                        h.still = true;
                    }
                }
                Fact::Face(f) => face = Some(*f),
                Fact::Head(x) => head = Some(*x),
                Fact::Mouth(m) => mouth = Some(*m),
                Fact::Unexpressed(s) => note(&mut unplaced, s),
                Fact::OthersOut => {
                    for (h, _) in hands {
                        if matches!(h.shape, Some("ring" | "pinch" | "c-index")) {
                            h.shape = Some("OK");
                        }
                    }
                }
                Fact::Note => {}
                Fact::Then => {
                    for (h, _) in hands {
                        if h.shape.is_some() || h.form.is_some() || h.place.is_some() || h.moves() {
                            h.later = true;
                        }
                    }
                }
            }
        }
        if clause.ends_sentence && who == Who::Left {
            who = Who::One;
        }
    }
    if let Some(shape) = compose_shape {
        apply_composition(shape, &mut right, &mut left, &mut unplaced);
    }
    // A dominant hand on the other hand (在左手掌心上…) needs the other hand there as its base.
    let on_other = [right.place, right.end_place]
        .iter()
        .flatten()
        .any(|(p, _)| p.starts_with("other-"));
    let two = left.used || named_both || named_left || on_other;
    let mut dominant = hand_of(&right, true, None, &mut unplaced);
    let part_hands;
    let mut nondominant = None;
    if two {
        // A base whose palm (or back) the dominant hand comes onto faces it: 左手横伸；右手…移至
        // 左手掌心 shows the palm up (the drawing's), though 横伸 alone holds it down.
        let onto = |p: &str| {
            dominant.location.starts_with(p)
                || dominant
                    .end_location
                    .as_deref()
                    .is_some_and(|l| l.starts_with(p))
        };
        if left.palm.is_none() {
            if let Some(f) = left.form {
                let (_, form_palm) = form_facing(f, false);
                if onto("other-palm") && form_palm == Dir::DOWN {
                    left.palm = Some(Dir::UP);
                } else if onto("other-back") && form_palm == Dir::UP {
                    left.palm = Some(Dir::DOWN);
                }
            }
        }
        let mut nd = hand_of(&left, false, Some(&right), &mut unplaced);
        // A base hand for a dominant hand placed on it: held where hands meet the other's.
        if dominant.location.starts_with("other-") && !dominant.location.starts_with("other-hand") {
            if nd.location.starts_with("other-hand") {
                nd.location = "neutral".into();
            }
            if !left.moves() || left.still {
                nd.movement.clear();
            }
        }
        if alternating && !nd.movement.is_empty() && !nd.movement.contains("alternating") {
            nd.movement.push_str(" alternating");
        }
        let mirrored = mirror_hand(&dominant);
        let plain = |h: &DraftHand| DraftHand {
            movement: h.movement.replace(" alternating", ""),
            ..h.clone()
        };
        if named_both
            && !named_left
            && plain(&nd) == plain(&mirrored)
            && !together_parallel(&right, together)
        {
            part_hands = "symmetric";
            if alternating && !dominant.movement.is_empty() {
                dominant.movement.push_str(" alternating");
            }
        } else {
            part_hands = "both";
            nondominant = Some(nd);
        }
    } else {
        part_hands = "dominant";
    }
    let repeat = right.repeat.unwrap_or(1).max(left.repeat.unwrap_or(1));
    let moving = !dominant.movement.is_empty()
        || dominant.end_location.is_some()
        || dominant.end_handshape.is_some()
        || dominant.end_palm.is_some()
        || nondominant.as_ref().is_some_and(|n| !n.movement.is_empty());
    let circles = matches!(right.motion, Some(Motion::Circle(..)));
    let duration = if !moving {
        0.5
    } else if circles {
        0.7 + 0.3 * (repeat as f64 - 1.0)
    } else {
        0.5 + 0.2 * (repeat as f64 - 1.0)
    };
    // A wrist turning takes its time: about 0.3 s a stroke (half a turn at the generator's
    // 6 rad/s with its easing).
    let turning = |h: &DraftHand| h.end_palm.is_some() || h.end_direction.is_some();
    let duration = if turning(&dominant) || nondominant.as_ref().is_some_and(turning) {
        duration.max(0.3 * (2.0 * repeat as f64 - 1.0))
    } else {
        duration
    };
    // 快速 / 缓慢: the movement takes less or more time.
    let duration = match speed {
        Some(Speed::Fast) if moving => duration * 0.7,
        Some(Speed::Slow) if moving => duration * 1.5,
        _ => duration,
    };
    DraftPart {
        hands: part_hands,
        dominant,
        nondominant,
        duration: ((duration * 10.0).round() / 10.0).max(0.3),
        face,
        mouth,
        head,
        same_as: None,
        same_sign_as: None,
        clauses: Vec::new(),
        unplaced,
    }
}

/// 重复一次: a movement made `n` times more; a chain of movements (A then B) is written out
/// again where the description can chain that many.
fn repeat_more(h: &mut HandFacts, n: u32, unplaced: &mut Vec<String>) {
    if h.then.is_empty() {
        h.repeat = Some(h.repeat.unwrap_or(1) + n);
        return;
    }
    let Some(first) = h.motion else {
        return;
    };
    let chain: Vec<(Motion, Option<u32>)> = std::iter::once((first, h.repeat))
        .chain(h.then.iter().copied())
        .collect();
    if chain.len() * (n as usize + 1) > crate::generate::description::MAX_SEGMENTS {
        unplaced.push("a chain of movements repeated".into());
        return;
    }
    for _ in 0..n {
        h.then.extend(chain.iter().copied());
    }
}

/// Whether a clause's taps in turn (交替点动) are one hand's fingers fluttering: one hand, no
/// place tapped.
fn fingers_flutter(facts: &[Fact], who: Who) -> bool {
    let who = facts
        .iter()
        .find_map(|f| match f {
            Fact::Subject(w) => Some(*w),
            _ => None,
        })
        .unwrap_or(who);
    who != Who::Both
        && facts.contains(&Fact::Alternating)
        && facts.contains(&Fact::Move(Motion::Tap))
        && !facts.iter().any(|f| {
            matches!(
                f,
                Fact::Place { .. } | Fact::EndPlace { .. } | Fact::Pair(_)
            )
        })
}

/// Adds what the part says and the description cannot, once.
fn note(unplaced: &mut Vec<String>, s: &str) {
    if !unplaced.iter().any(|u| u == s) {
        unplaced.push(s.to_string());
    }
}

/// Pairs in which the hands touch (手腕交叉相搭: the wrists touch).
fn pair_touches(p: Pair) -> bool {
    matches!(
        p,
        Pair::PalmsTogether | Pair::TipsTouching | Pair::Crossed | Pair::Meet
    )
}

/// Whether both hands move the same way (同时向左移动), not mirrored.
fn together_parallel(right: &HandFacts, together: bool) -> bool {
    together
        && matches!(right.motion, Some(Motion::Straight(Toward::Abs(d), _)) | Some(Motion::Arc(Toward::Abs(d), _)) if d.0 != 0)
}

fn mirror_words(words: &str) -> String {
    words
        .split('-')
        .map(|w| match w {
            "left" => "right",
            "right" => "left",
            w => w,
        })
        .collect::<Vec<_>>()
        .join("-")
}

/// The dominant hand's draft mirrored, to tell a symmetric sign from two hands that differ.
fn mirror_hand(h: &DraftHand) -> DraftHand {
    let movement = h
        .movement
        .split(' ')
        .map(|w| {
            if w.contains('-') || matches!(w, "left" | "right") {
                mirror_words(w)
            } else {
                w.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(" ");
    DraftHand {
        palm: mirror_words(&h.palm),
        direction: mirror_words(&h.direction),
        end_palm: h.end_palm.as_deref().map(mirror_words),
        end_direction: h.end_direction.as_deref().map(mirror_words),
        movement,
        ..h.clone()
    }
}

fn apply_pair(p: Pair, right: &mut HandFacts, left: &mut HandFacts) {
    let meet = |h: &mut HandFacts, touch: bool| {
        if h.place.is_none() || h.place.is_some_and(|p| p.0 == "neutral") {
            h.place = Some(("other-hand", touch));
        }
    };
    match p {
        Pair::PalmsFacing => {
            right.palm = Some(Dir::LEFT);
            left.palm = Some(Dir::RIGHT);
        }
        Pair::PalmsFrontBack => {
            // The right hand in front (一前一后), its palm in toward the left's, palm out.
            right.palm = Some(Dir::IN);
            left.palm = Some(Dir::OUT);
            meet(right, false);
            meet(left, false);
        }
        Pair::PalmsUpDown => {
            right.palm = Some(Dir::DOWN);
            left.palm = Some(Dir::UP);
            meet(right, false);
            meet(left, false);
        }
        Pair::PalmsTogether => {
            right.palm = Some(Dir::LEFT);
            left.palm = Some(Dir::RIGHT);
            // Palm to palm, the fingers up (合十) unless a form says otherwise (侧立: forward).
            for h in [&mut *right, &mut *left] {
                if h.form.is_none() {
                    h.tips = h.tips.or(Some(Dir::UP));
                }
            }
            meet(right, true);
            meet(left, true);
        }
        Pair::BacksFacing => {
            right.palm = Some(Dir::RIGHT);
            left.palm = Some(Dir::LEFT);
        }
        Pair::TipsFacing => {
            right.tips = Some(Dir::LEFT);
            left.tips = Some(Dir::RIGHT);
        }
        Pair::TipsTouching => {
            right.tips = Some(Dir::LEFT);
            left.tips = Some(Dir::RIGHT);
            meet(right, true);
            meet(left, true);
        }
        Pair::WebsFacing => {
            right.web = Some(Dir::LEFT);
            left.web = Some(Dir::RIGHT);
        }
        Pair::RightAbove | Pair::RightInFront | Pair::SideBySide => {
            meet(right, false);
            meet(left, false);
        }
        Pair::Crossed | Pair::Meet => {
            meet(right, true);
            meet(left, true);
        }
    }
}

/// Two hands composing a shape (搭成“∧”形, “十”字形): the hands meet in it.
fn apply_composition(
    shape: &str,
    right: &mut HandFacts,
    left: &mut HandFacts,
    unplaced: &mut Vec<String>,
) {
    match shape {
        "roof" => {
            // Fingertips together above, the hands slanting down to each side.
            for (h, r) in [(&mut *right, true), (&mut *left, false)] {
                let side = if r { Dir::RIGHT } else { Dir::LEFT };
                h.shape = h.shape.or(h.part_shape).or(Some("flat"));
                h.tips = Some(Dir::UP.and(side.opposite()));
                // Flat hands lean their palms down onto the roof; fingers (人) hold their palms
                // as is natural.
                if fist_like(h.shape.unwrap_or("flat")) || h.shape == Some("flat") {
                    h.palm = Some(Dir::DOWN.and(side.opposite()));
                }
                h.place = Some(("other-hand", true));
            }
        }
        "cross" => {
            for (h, r) in [(&mut *right, true), (&mut *left, false)] {
                let side = if r { Dir::RIGHT } else { Dir::LEFT };
                h.shape = h.shape.or(h.part_shape).or(Some("finger2"));
                if h.tips.is_none() {
                    h.tips = Some(Dir::UP.and(side.opposite()));
                }
                h.place = Some(("other-hand", true));
            }
        }
        "vee" => {
            for (h, r) in [(&mut *right, true), (&mut *left, false)] {
                let side = if r { Dir::RIGHT } else { Dir::LEFT };
                h.shape = h.shape.or(h.part_shape).or(Some("finger2"));
                h.tips = Some(Dir::UP.and(side));
                h.place = Some(("other-hand", true));
            }
        }
        _ => {
            right.place = Some(("other-hand", true));
            left.place = Some(("other-hand", true));
            unplaced.push("a shape the two hands compose".into());
        }
    }
}

fn quote(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

fn hand_lines(h: &DraftHand, out: &mut Vec<String>, with_movement_line: bool) {
    out.push(format!("handshape = {}", quote(&h.handshape)));
    if let Some(e) = &h.end_handshape {
        out.push(format!("end_handshape = {}", quote(e)));
    }
    out.push(format!("location = {}", quote(&h.location)));
    if let Some(e) = &h.end_location {
        out.push(format!("end_location = {}", quote(e)));
    }
    if let Some(c) = &h.contact {
        out.push(format!("contact = {}", quote(c)));
    }
    if h.palm_given {
        out.push(format!("palm = {}", quote(&h.palm)));
    }
    if h.direction_given {
        out.push(format!("direction = {}", quote(&h.direction)));
    }
    if let Some(p) = &h.end_palm {
        out.push(format!("end_palm = {}", quote(p)));
    }
    if let Some(d) = &h.end_direction {
        out.push(format!("end_direction = {}", quote(d)));
    }
    if with_movement_line && !h.movement.is_empty() {
        out.push(format!("movement = {}", quote(&h.movement)));
    }
}

/// The fields of one part, without a table header.
fn part_lines(p: &DraftPart) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(other) = &p.same_as {
        out.push(format!("sign = {}", quote(other)));
        return out;
    }
    if p.hands != "dominant" {
        out.push(format!("hands = {}", quote(p.hands)));
    }
    hand_lines(&p.dominant, &mut out, true);
    if p.duration != 0.6 {
        out.push(format!("duration = {}", p.duration));
    }
    for (k, v) in [("face", p.face), ("mouth", p.mouth), ("head", p.head)] {
        if let Some(v) = v {
            out.push(format!("{k} = {}", quote(v)));
        }
    }
    out
}

impl Draft {
    /// The `source` line an entry drafted from this sign starts with: the sign it follows, by id.
    pub fn source_line(&self) -> String {
        let variant = self
            .variant
            .map(|v| format!(", variant {v}"))
            .unwrap_or_default();
        let parts = if self.parts.len() > 1 {
            format!(", {} parts", self.parts.len())
        } else {
            String::new()
        };
        format!(
            "ref = {}{variant}{parts} (《国家通用手语词典》); drafted by signpack draft, awaits review by Deaf signers",
            self.sign_id
        )
    }

    /// The draft as a sign table of the description format, with every unread clause marked
    /// by a comment that quotes it (`with_marks`; such comments quote the book and are for the
    /// terminal, never for a committed file).
    pub fn to_toml(&self, with_marks: bool) -> String {
        let mut out = Vec::new();
        let key = quote(&self.word);
        if with_marks {
            for (k, part) in self.parts.iter().enumerate() {
                for (i, c) in part.clauses.iter().enumerate() {
                    if !c.unread.is_empty() {
                        out.push(format!(
                            "# unread (part {}, clause {}): 「{}」 at 「{}」",
                            k + 1,
                            i + 1,
                            c.text,
                            c.unread
                        ));
                    }
                }
                for u in &part.unplaced {
                    out.push(format!("# not expressed (part {}): {u}", k + 1));
                }
                if let Some(other) = &part.same_sign_as {
                    out.push(format!(
                        "# the same sign as the entry {other}: a synonym (\"{}\" = \"{other}\" in lexicon.toml) may serve",
                        self.word
                    ));
                }
            }
            for n in &self.notes {
                out.push(format!("# note: （{n}）"));
            }
        }
        out.push(format!("[signs.{key}]"));
        out.push(format!("source = {}", quote(&self.source_line())));
        if self.parts.len() == 1 && self.parts[0].same_as.is_none() {
            let p = &self.parts[0];
            out.extend(part_lines(p));
            if let Some(nd) = &p.nondominant {
                out.push(format!("[signs.{key}.nondominant]"));
                let mut lines = Vec::new();
                hand_lines(nd, &mut lines, true);
                out.extend(lines);
            }
        } else {
            for p in &self.parts {
                out.push(format!("[[signs.{key}.part]]"));
                out.extend(part_lines(p));
                if p.same_as.is_none() {
                    if let Some(nd) = &p.nondominant {
                        out.push(format!("[signs.{key}.part.nondominant]"));
                        let mut lines = Vec::new();
                        hand_lines(nd, &mut lines, true);
                        out.extend(lines);
                    }
                }
            }
        }
        out.join("\n") + "\n"
    }

    /// What `check --reference` compares, read from the book through this draft.
    pub fn features(&self) -> SignFeatures {
        SignFeatures {
            parts: self
                .parts
                .iter()
                .map(|p| PartFeatures {
                    two_hands: p.hands != "dominant",
                    place: place_class(
                        p.dominant
                            .location
                            .split_whitespace()
                            .next()
                            .unwrap_or("neutral"),
                    ),
                    handshape: p.dominant.handshape.clone(),
                    repeat: repeat_of(&p.dominant.movement),
                })
                .collect(),
        }
    }
}

fn repeat_of(movement: &str) -> u32 {
    let w: Vec<&str> = movement.split_whitespace().collect();
    w.iter()
        .position(|x| *x == "repeat")
        .and_then(|i| w.get(i + 1))
        .and_then(|n| n.parse().ok())
        .unwrap_or(1)
}

/// The features of one part that `check --reference` compares.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct PartFeatures {
    pub two_hands: bool,
    pub place: PlaceClass,
    /// The dominant hand's handshape (a name of the generator's table).
    pub handshape: String,
    /// How many times the movement is made (1 for once or none).
    pub repeat: u32,
}

/// A sign's features, a part each.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct SignFeatures {
    pub parts: Vec<PartFeatures>,
}

impl SignFeatures {
    /// The features of an entry's description.
    pub fn of_description(d: &crate::generate::SignDescription) -> SignFeatures {
        use crate::generate::description::Hands;
        SignFeatures {
            parts: d
                .parts()
                .into_iter()
                .map(|p| PartFeatures {
                    two_hands: p.hands != Hands::Dominant,
                    place: place_class(&p.dominant.location.place),
                    handshape: p.dominant.handshape.clone(),
                    repeat: p.dominant.movement.repeat.max(1),
                })
                .collect(),
        }
    }
}

/// Handshapes that `check --reference` counts as one: the book's words for a shape and the
/// table's nearest shapes for it overlap (伸食、中指 is written both spread and together; 五指微曲
/// and 五指弯曲 differ by degree).
pub fn same_handshape(a: &str, b: &str) -> bool {
    const CLASSES: [&[&str]; 9] = [
        &["finger23", "finger23spread", "cross23"],
        &["curved", "claw", "cee", "finger2345"],
        &["flat", "flat-bent", "finger2345-thumbin"],
        &["fist", "hollow"],
        &["o", "ring", "pinch", "bunch", "pinch3"],
        &["hook2", "finger2"],
        &["c-index", "L"],
        &["finger234", "finger345"],
        &["thumb-index-pinky", "horns"],
    ];
    a == b || CLASSES.iter().any(|c| c.contains(&a) && c.contains(&b))
}

/// Coverage of the reader over signs: (signs drafted whole, signs, clauses read, clauses).
pub fn coverage<'a>(drafts: impl IntoIterator<Item = &'a Draft>) -> (usize, usize, usize, usize) {
    let mut out = (0, 0, 0, 0);
    for d in drafts {
        out.1 += 1;
        if d.is_whole() {
            out.0 += 1;
        }
        let (r, t) = d.clause_counts();
        out.2 += r;
        out.3 += t;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sign(id: u32, description: &str) -> RefSign {
        RefSign {
            id,
            headword: "x".into(),
            description: description.into(),
            image_path: String::new(),
            meanings: vec![crate::reference::Meaning {
                text: "x".into(),
                variant: None,
            }],
        }
    }

    /// The draft of a made-up description in the book's words parses as a sign of the format
    /// and says what was said: the hands, the place, the movement and its count.
    #[test]
    fn drafts_are_descriptions_of_the_format() {
        let ctx = DraftContext::default();
        let d = draft(
            "x",
            &sign(1, "一手伸食指，以指尖点太阳穴两下，指尖朝上。"),
            &ctx,
        );
        assert!(d.is_whole(), "{:?}", d.parts[0].clauses);
        let toml = d.to_toml(false);
        let signs =
            crate::generate::parse_signs(&toml, "draft").unwrap_or_else(|e| panic!("{e}\n{toml}"));
        let s = &signs[0].1;
        assert_eq!(s.dominant.handshape, "finger2");
        assert_eq!(s.dominant.location.place, "forehead");
        assert_eq!(s.dominant.movement.repeat, 2);
        assert!(s.source.contains("ref = 1"));

        let d = draft(
            "x",
            &sign(2, "右手伸拇、小指；左手横伸；右手由上往下移到左手掌心。"),
            &ctx,
        );
        let toml = d.to_toml(false);
        let s = &crate::generate::parse_signs(&toml, "draft")
            .unwrap_or_else(|e| panic!("{e}\n{toml}"))[0]
            .1;
        assert_eq!(s.hands, crate::generate::Hands::Both);
        assert_eq!(s.dominant.handshape, "thumb-pinky");
        assert_eq!(
            s.dominant.end_location.as_ref().unwrap().place,
            "other-palm"
        );
        assert_eq!(s.nondominant.as_ref().unwrap().handshape, "flat");

        let d = draft(
            "x",
            &sign(
                3,
                "（一）食指指向自己。\n（二）双手掌心向下平伸，同时按动一下。",
            ),
            &ctx,
        );
        let toml = d.to_toml(false);
        let s = &crate::generate::parse_signs(&toml, "draft")
            .unwrap_or_else(|e| panic!("{e}\n{toml}"))[0]
            .1;
        assert_eq!(s.part_count(), 2);
        assert_eq!(s.next[0].hands, crate::generate::Hands::Symmetric);
    }

    /// The first part of a made-up description as parsed.
    fn parsed(text: &str) -> (crate::generate::SignDescription, Draft) {
        let d = draft("x", &sign(9, text), &DraftContext::default());
        let toml = d.to_toml(false);
        let s = crate::generate::parse_signs(&toml, "draft")
            .unwrap_or_else(|e| panic!("{e}\n{toml}"))
            .remove(0)
            .1;
        (s, d)
    }

    #[test]
    fn what_is_read_is_composed() {
        // Wrists crossed, then the hands swap places: touching at the wrists, alternating.
        let (s, d) = parsed("两手伸拇指，腕部交叉相搭，再互换位置。");
        assert!(d.is_whole());
        let p = &d.parts[0];
        assert_eq!(p.dominant.location, "other-hand touch");
        assert_eq!(p.dominant.contact.as_deref(), Some("wrist"));
        assert_eq!(s.hands, crate::generate::Hands::Both);
        let nd = p.nondominant.as_ref().unwrap();
        assert_eq!(p.dominant.movement, "straight left medium");
        assert_eq!(nd.movement, "straight left medium alternating");

        // A pinch at the nose.
        let (s, _) = parsed("一手拇、食指捏鼻尖一下。");
        assert_eq!(s.dominant.handshape, "pinch");
        assert_eq!(s.dominant.location.place, "nose");

        // Into the other hand's thumb web.
        let (s, _) = parsed("左手握拳，右手指尖朝下插入左手的虎口。");
        assert_eq!(
            s.dominant.end_location.as_ref().unwrap().place,
            "other-thumb"
        );

        // A short flick up, made once more.
        let (s, d) = parsed("一手伸食指，向上一挑，重复一次。");
        assert_eq!(d.parts[0].dominant.movement, "straight up small repeat 2");
        assert_eq!(s.dominant.movement.repeat, 2);

        // A pinch that flicks open twice.
        let (s, _) = parsed("一手拇、食指先相捏，再弹动两下。");
        assert_eq!(s.dominant.handshape, "pinch");
        assert_eq!(s.dominant.end_handshape.as_deref(), Some("finger2345"));
        assert_eq!(s.dominant.movement.repeat, 2);

        // The wrist turns the fingers down: the palm comes in.
        let (_, d) = parsed("掌心向下，一手平伸，向下转腕。");
        let h = &d.parts[0].dominant;
        assert_eq!(h.end_direction.as_deref(), Some("down"));
        assert_eq!(h.end_palm.as_deref(), Some("in"));

        // Palm to palm, then open like a book.
        let (_, d) = parsed("双手直立，掌心相贴，再打开。");
        let h = &d.parts[0].dominant;
        assert_eq!(h.movement, "arc right medium");
        assert_eq!(h.end_palm.as_deref(), Some("up"));

        // 然后 and a form, a facing: where the hand ends.
        let (_, d) = parsed("一手伸食指抵颏部，然后手直立并贴耳部，掌心向内。");
        let h = &d.parts[0].dominant;
        assert_eq!(h.end_handshape.as_deref(), Some("flat"));
        assert_eq!(h.end_location.as_deref(), Some("ear touch"));
        assert_eq!(h.end_palm.as_deref(), Some("in"));

        // One hand's fingers forming a character: that hand's, not two hands'.
        let (s, d) = parsed("拇、食指搭成“丁”字形，一手放在胸前。");
        assert_eq!(s.hands, crate::generate::Hands::Dominant);
        assert_eq!(s.dominant.location.place, "neutral");
        assert!(!d.is_whole());

        // The movement large.
        let (_, d) = parsed("一手伸食指，向前移动，幅度大些。");
        assert_eq!(d.parts[0].dominant.movement, "straight out large");
    }

    #[test]
    fn what_the_format_cannot_say_is_not_expressed() {
        // The right hand on the left shoulder: the description has only its own side's.
        let (_, d) = parsed("右手按一下左肩。");
        assert!(!d.is_whole());
        assert!(d.parts[0].unplaced.iter().any(|u| u.contains("other side")));
        let (_, d) = parsed("闭眼，一手伸食指点太阳穴一下。");
        assert!(!d.is_whole());
        assert!(!d.to_toml(false).contains("unread"));
    }

    /// Cut-off and odd text, every prefix of some made-up clauses: the draft never panics and
    /// always parses (the fuzz target's checks).
    #[test]
    fn odd_text_drafts() {
        let texts = [
            "在头顶转动两下，重复一次",
            "打手指字母“C”“B”“A”的指式",
            "双手搭成“∨”形，再互换位置",
            "从左手掌心下抽出，指向左手拇指",
            "拇、食指捏鼻尖一下，再弹动两下，头同时微抬",
            "左手握住右手腕，右手向下转腕，边晃动边向前移",
            "（一）食指直立，一手绕脸部转动一圈。\n（二）双手打数字“1、2”的手势。",
        ];
        for t in texts {
            let chars: Vec<char> = t.chars().collect();
            for n in 0..=chars.len() {
                let s: String = chars[..n].iter().collect();
                crate::fuzz::draft(s.as_bytes());
            }
        }
    }

    /// Every sign of the dictionary, where the database is here, drafts into a description that
    /// parses, with handshapes of the table (nothing of the book is kept: only the verdict).
    #[test]
    fn every_reference_sign_drafts_a_description() {
        let Ok(reference) = crate::reference::Reference::open_default() else {
            return;
        };
        let lib = crate::generate::HandshapeLibrary::builtin();
        let ctx = DraftContext::default();
        let mut bad = Vec::new();
        for s in reference.signs() {
            let d = draft("x", s, &ctx);
            let toml = d.to_toml(false);
            let signs = match crate::generate::parse_signs(&toml, "draft") {
                Ok(signs) => signs,
                Err(e) => {
                    bad.push(format!("sign {}: {e}", s.id));
                    continue;
                }
            };
            for part in signs[0].1.parts() {
                for hand in std::iter::once(&part.dominant).chain(&part.nondominant) {
                    for shape in std::iter::once(&hand.handshape).chain(&hand.end_handshape) {
                        assert!(lib.get(shape).is_ok(), "sign {}: {shape}", s.id);
                    }
                }
            }
        }
        assert!(
            bad.is_empty(),
            "{} drafts do not parse:\n{}",
            bad.len(),
            bad.join("\n")
        );
    }

    #[test]
    fn unread_clauses_are_marked() {
        let d = draft(
            "x",
            &sign(4, "一手伸食指，做一个谁也读不懂的动作变化。"),
            &DraftContext::default(),
        );
        assert!(!d.is_whole());
        let marked = d.to_toml(true);
        assert!(marked.contains("# unread (part 1, clause 2)"), "{marked}");
        assert!(!d.to_toml(false).contains("unread"));
    }
}

/// Why `signpack draft` could not draft a word.
#[derive(Debug, thiserror::Error)]
pub enum DraftError {
    #[error("{word:?} is not a word of the national dictionary (no sign means it)")]
    NotInReference { word: String },
    #[error("{word:?} has {count} signs in the dictionary: variant {variant} is not one of them")]
    NoVariant {
        word: String,
        variant: u32,
        count: usize,
    },
}

/// Drafts `word`'s sign (variant `variant`, 1-based; the first where `None`), as `signpack
/// draft` prints it.
pub fn draft_word(
    reference: &crate::reference::Reference,
    word: &str,
    variant: Option<u32>,
    ctx: &DraftContext,
) -> Result<Draft, DraftError> {
    let signs = reference.signs_for(word);
    if signs.is_empty() {
        return Err(DraftError::NotInReference {
            word: word.to_string(),
        });
    }
    let k = variant.unwrap_or(1);
    let sign = signs
        .get(k.saturating_sub(1) as usize)
        .ok_or(DraftError::NoVariant {
            word: word.to_string(),
            variant: k,
            count: signs.len(),
        })?;
    Ok(draft(word, sign, ctx))
}

/// The reader's coverage over every sign of the reference, as `signpack draft --coverage` prints
/// it: signs drafted with no unread clause and clauses read, and the `top` most frequent unread
/// phrases (their first characters; the book's words, for the terminal only).
pub fn coverage_report(reference: &crate::reference::Reference, top: usize) -> String {
    let ctx = DraftContext::default();
    let drafts: Vec<Draft> = reference
        .signs()
        .iter()
        .map(|s| {
            let word = s
                .meanings
                .first()
                .map_or(s.headword.as_str(), |m| m.text.as_str());
            draft(word, s, &ctx)
        })
        .collect();
    let (whole, signs, read, clauses) = coverage(&drafts);
    let parts: usize = drafts.iter().map(|d| d.parts.len()).sum();
    let parts_whole: usize = drafts
        .iter()
        .flat_map(|d| &d.parts)
        .filter(|p| p.is_whole())
        .count();
    let pct = |a: usize, b: usize| 100.0 * a as f64 / b.max(1) as f64;
    let mut out = format!(
        "signs drafted with no unread clause: {whole} of {signs} ({:.1} %)\n\
         parts drafted whole: {parts_whole} of {parts} ({:.1} %)\n\
         clauses read: {read} of {clauses} ({:.1} %)\n",
        pct(whole, signs),
        pct(parts_whole, parts),
        pct(read, clauses)
    );
    if top > 0 {
        let mut unread: HashMap<String, usize> = HashMap::new();
        let mut unplaced: HashMap<String, usize> = HashMap::new();
        for d in &drafts {
            for p in &d.parts {
                for c in &p.clauses {
                    if !c.unread.is_empty() {
                        let head: String = c.unread.chars().take(6).collect();
                        *unread.entry(head).or_default() += 1;
                    }
                }
                for u in &p.unplaced {
                    *unplaced.entry(u.clone()).or_default() += 1;
                }
            }
        }
        let mut list: Vec<(String, usize)> = unread.into_iter().collect();
        list.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        out.push_str("most frequent unread phrases (first 6 characters):\n");
        for (k, n) in list.into_iter().take(top) {
            out.push_str(&format!("{n:6}  {k}\n"));
        }
        let mut list: Vec<(String, usize)> = unplaced.into_iter().collect();
        list.sort_by_key(|e| std::cmp::Reverse(e.1));
        for (k, n) in list {
            out.push_str(&format!("{n:6}  not expressed: {k}\n"));
        }
    }
    out
}
