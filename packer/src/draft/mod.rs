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

use read::{Dir, Extent, Facet, Fact, Form, Motion, Pair, ReadClause, Toward, Who};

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
    pub end_palm: Option<String>,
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
    let parts = split
        .parts
        .iter()
        .map(|text| {
            let clauses = read::read_part(text);
            let mut part = compose(&clauses);
            part.clauses = clauses;
            let key = normalise_part(text);
            if let Some(other) = ctx.parts_by_text.get(&key) {
                if other != word || split.parts.len() > 1 {
                    part.same_as = Some(other.clone());
                }
            }
            part
        })
        .collect();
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
    end_palm: Option<Dir>,
    still: bool,
    /// The part of the hand put at the place (拇指尖抵于…, 掌心贴于…).
    contact: Option<&'static str>,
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
        Form::Slanting => (Dir::OUT.add(across), Dir::DOWN),
        Form::SlantingUp => (Dir::UP.add(Dir::OUT), across),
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

/// The hand's (fingers, palm) from what the book says, with a signer's defaults for the rest.
fn facing(h: &HandFacts, shape: &str, right: bool) -> (Dir, Dir) {
    let across = if right { Dir::LEFT } else { Dir::RIGHT };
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
    let tips = tips.or(form_tips);
    let palm = palm.or(form_palm);
    let default_for_tips = |t: Dir| -> Dir {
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
    let default_for_palm = |p: Dir| -> Dir {
        let m = p.main_axis();
        if m.1 != 0 {
            Dir::OUT
        } else if m.2 != 0 {
            if fist_like(shape) {
                across.neg().neg()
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
        (None, None) => {
            if fist_like(shape) {
                (Dir::OUT, across)
            } else if matches!(
                shape,
                "flat" | "finger2345" | "curved" | "claw" | "cee" | "bunch"
            ) {
                (Dir::OUT, across)
            } else {
                (Dir::UP, Dir::OUT)
            }
        }
    };
    let p = if parallel(t, p) {
        default_for_tips(t)
    } else {
        p
    };
    (t, p)
}

/// The shape a hand bends into (弯动) from `shape`.
fn bent(shape: &str) -> &'static str {
    match shape {
        "finger2" | "L" => "hook2",
        "finger23" | "finger23spread" | "cross23" => "bent23",
        "flat" | "finger2345-thumbin" => "flat-bent",
        "finger2345" | "curved" => "claw",
        "thumb-out" => "fist",
        "finger234" | "finger345" => "claw",
        _ => "claw",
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
        "forehead" | "cheek" => Dir::OUT.add(side),
        "ear" | "earlobe" | "side" | "shoulder" => side,
        "head-top" => Dir::UP,
        p if p.starts_with("other-") => Dir::UP,
        _ => Dir::OUT,
    }
}

/// One movement in the description's words, for the hand on the right or the left at `place`.
fn motion_words(m: Motion, right: bool, place: &str) -> Option<String> {
    match m {
        Motion::Straight(t, e) => {
            let d = t.for_hand(right);
            (!d.is_zero()).then(|| format!("straight {} {}", d.words(), size_word(e)))
        }
        Motion::Arc(t, e) => {
            let d = t.for_hand(right);
            (!d.is_zero()).then(|| format!("arc {} {}", d.words(), size_word(e)))
        }
        Motion::Circle(axis, e) => {
            let a = if right { axis } else { axis.mirror() };
            Some(format!("circle {} {}", a.words(), size_word(e)))
        }
        // To and fro is the same either way: the left hand's mirrors the right's.
        Motion::Shake(axis) => {
            let a = if right { axis } else { axis.mirror() };
            Some(format!("straight {} small", a.words()))
        }
        Motion::Tap => Some(format!(
            "straight {} small",
            away_from(place, right).words()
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
        .or_else(|| other.and_then(|o| o.shape))
        .unwrap_or("flat");
    let (tips, palm) = facing(h, shape, right);
    let (place, touch) = h.place.unwrap_or(("neutral", false));
    let on_body = !matches!(
        place,
        "neutral" | "neutral-high" | "neutral-low" | "other-hand"
    ) && !place.starts_with("other-");
    let location = if place.starts_with("other-") {
        format!("{place} touch")
    } else if on_body {
        format!("{place} {}", if touch { "touch" } else { "near" })
    } else if place == "other-hand" {
        format!("other-hand {}", if touch { "touch" } else { "near" })
    } else {
        place.to_string()
    };
    let contact = match h.contact {
        Some("thumb") => Some("thumb"),
        Some("index") => Some("index"),
        Some("wrist") => Some("wrist"),
        Some("palm") => None,
        Some("tips") | None
            if (on_body && touch) || place.starts_with("other-") || h.end_place.is_some() =>
        {
            match shape {
                "finger2" | "hook2" | "L" | "c-index" | "finger23" | "finger23spread"
                | "bent23" | "cross23" | "horns" | "thumb-index-middle" | "thumb-index-pinky" => {
                    Some("index")
                }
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
    let mut end_location = h.end_place.map(|(p, _)| {
        if p.starts_with("other-") || !matches!(p, "neutral" | "neutral-high" | "neutral-low") {
            format!("{p} touch")
        } else {
            p.to_string()
        }
    });
    let repeat = h.repeat.unwrap_or(1).clamp(1, 6);
    let mut end_handshape = h.to_shape.filter(|s| *s != shape).map(str::to_string);
    match h.motion {
        _ if end_location.is_some() => {
            if matches!(h.motion, Some(Motion::Arc(..))) {
                movement.push("arc".to_string());
            }
        }
        Some(m) => movement.extend(motion_words(m, right, place)),
        None => {}
    }
    // Movements after the first, joined by `then` (a path to a place takes the first's slot).
    let first_is_path = !movement.is_empty() || end_location.is_some();
    let mut then = Vec::new();
    for (m, n) in &h.then {
        let words = motion_words(*m, right, place);
        match words {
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
            "bend" => bent(shape),
            "pinch" => "pinch",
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
    let end_palm = if h.turn {
        Some(h.end_palm.unwrap_or(palm.neg()).words())
    } else {
        None
    };
    if end_location.is_some() && movement.is_empty() && repeat == 1 {
        // A path to the place is the default movement.
    }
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
        end_palm,
        movement: movement.join(" "),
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
    let mut unplaced = Vec::new();
    for clause in clauses {
        for fact in &clause.facts {
            let hands: Vec<(&mut HandFacts, bool)> = match who {
                Who::One | Who::Right => vec![(&mut right, true)],
                Who::Left => vec![(&mut left, false)],
                Who::Both => vec![(&mut right, true), (&mut left, false)],
            };
            match fact {
                Fact::Subject(w) => {
                    who = *w;
                    match w {
                        Who::Both => named_both = true,
                        Who::Left => named_left = true,
                        _ => {}
                    }
                    for (h, _) in match who {
                        Who::One | Who::Right => vec![(&mut right, true)],
                        Who::Left => vec![(&mut left, false)],
                        Who::Both => vec![(&mut right, true), (&mut left, false)],
                    } {
                        h.used = true;
                    }
                }
                Fact::Shape(s) => {
                    for (h, _) in hands {
                        if h.shape.is_none() || h.motion.is_none() {
                            h.shape = Some(s);
                        } else {
                            h.to_shape = Some(s);
                        }
                    }
                }
                Fact::Form(f) => {
                    for (h, _) in hands {
                        h.form = Some(*f);
                    }
                }
                Fact::Facing(facet, t) => {
                    for (h, r) in hands {
                        let d = t.for_hand(r);
                        if h.turn
                            && h.end_palm.is_none()
                            && matches!(facet, Facet::Palm | Facet::Back)
                        {
                            h.end_palm = Some(if *facet == Facet::Back { d.neg() } else { d });
                            continue;
                        }
                        match facet {
                            Facet::Palm => h.palm = Some(d),
                            Facet::Back => h.palm = Some(d.neg()),
                            Facet::Tips => h.tips = Some(d),
                            Facet::Web => h.web = Some(d),
                        }
                    }
                }
                Fact::Pair(p) => {
                    right.used = true;
                    left.used = true;
                    pair_facts.push(*p);
                    apply_pair(*p, &mut right, &mut left);
                }
                Fact::Compose(shape) => {
                    right.used = true;
                    left.used = true;
                    compose_shape = Some(shape);
                }
                Fact::Place { place, touch } => {
                    for (h, r) in hands {
                        if place.starts_with("other-") && !r {
                            continue;
                        }
                        if h.place.is_none()
                            || h.place
                                .is_some_and(|p| p.0 == "other-hand" || p.0 == "neutral")
                        {
                            h.place = Some((place, *touch));
                        } else if h.motion.is_some() && h.end_place.is_none() {
                            h.end_place = Some((place, *touch));
                        }
                    }
                }
                Fact::EndPlace { place, touch } => {
                    for (h, r) in hands {
                        if place.starts_with("other-") && !r {
                            continue;
                        }
                        h.end_place = Some((place, *touch));
                    }
                }
                Fact::Move(m) => {
                    for (h, _) in hands {
                        if h.motion.is_none() {
                            h.motion = Some(*m);
                        } else if !matches!(m, Motion::Tap)
                            && h.then.last().map_or(h.motion, |t| Some(t.0)) != Some(*m)
                        {
                            h.then.push((*m, None));
                        }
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
                Fact::ToShape(s) => {
                    for (h, _) in hands {
                        h.to_shape = Some(s);
                    }
                }
                Fact::Flex(k) => {
                    for (h, _) in hands {
                        h.flex = Some(k);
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
                Fact::Together => together = true,
                Fact::Alternating => alternating = true,
                Fact::Still => {
                    for (h, _) in hands {
                        h.still = true;
                    }
                }
                Fact::Face(f) => face = Some(*f),
                Fact::Head(x) => head = Some(*x),
                Fact::Mouth(m) => mouth = Some(*m),
                Fact::Note => {}
            }
        }
        // A contact named as the clause's subject part: 拇指尖抵于…, 掌心贴于…, 手腕贴于….
        if clause
            .facts
            .iter()
            .any(|f| matches!(f, Fact::Place { touch: true, .. }))
        {
            let contact = if clause.text.contains("拇指尖") {
                Some("thumb")
            } else if clause.text.contains("食指尖") {
                Some("index")
            } else if clause.text.contains("指尖") {
                Some("tips")
            } else if clause.text.contains("掌心")
                || clause.text.contains("手掌")
                || clause.text.contains("手背")
            {
                Some("palm")
            } else if clause.text.contains("手腕") {
                Some("wrist")
            } else {
                None
            };
            if contact.is_some() {
                match who {
                    Who::Left => left.contact = left.contact.or(contact),
                    _ => right.contact = right.contact.or(contact),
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
    let two = left.used || named_both || named_left;
    let mut dominant = hand_of(&right, true, None, &mut unplaced);
    let part_hands;
    let mut nondominant = None;
    if two {
        let mut nd = hand_of(&left, false, Some(&right), &mut unplaced);
        // A base hand for a dominant hand placed on it: held where hands meet the other's.
        if dominant.location.starts_with("other-") && !dominant.location.starts_with("other-hand") {
            if nd.location.starts_with("other-hand") {
                nd.location = "neutral".into();
            }
            nd.movement.clear();
        }
        if alternating && !nd.movement.is_empty() {
            nd.movement.push_str(" alternating");
        }
        let mirrored = mirror_hand(&dominant);
        if named_both && !named_left && nd == mirrored && !together_parallel(&right, together) {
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
    let _ = pair_facts;
    DraftPart {
        hands: part_hands,
        dominant,
        nondominant,
        duration: (duration * 10.0).round() / 10.0,
        face,
        mouth,
        head,
        same_as: None,
        clauses: Vec::new(),
        unplaced,
    }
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
        Pair::PalmsUpDown => {
            right.palm = Some(Dir::DOWN);
            left.palm = Some(Dir::UP);
            meet(right, false);
            meet(left, false);
        }
        Pair::PalmsTogether => {
            right.palm = Some(Dir::LEFT);
            left.palm = Some(Dir::RIGHT);
            right.tips = right.tips.or(Some(Dir::UP));
            left.tips = left.tips.or(Some(Dir::UP));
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
        Pair::RightAbove | Pair::RightInFront => {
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
                h.shape = h.shape.or(Some("flat"));
                h.tips = Some(Dir::UP.add(side.neg()));
                h.palm = Some(Dir::DOWN.add(side.neg()));
                h.place = Some(("other-hand", true));
            }
        }
        "cross" => {
            for (h, r) in [(&mut *right, true), (&mut *left, false)] {
                let side = if r { Dir::RIGHT } else { Dir::LEFT };
                h.shape = h.shape.or(Some("finger2"));
                if h.tips.is_none() {
                    h.tips = Some(Dir::UP.add(side.neg()));
                }
                if h.palm.is_none() {
                    h.palm = Some(Dir::OUT);
                }
                h.place = Some(("other-hand", true));
            }
        }
        "vee" => {
            for (h, r) in [(&mut *right, true), (&mut *left, false)] {
                let side = if r { Dir::RIGHT } else { Dir::LEFT };
                h.shape = h.shape.or(Some("finger2"));
                h.tips = Some(Dir::UP.add(side));
                h.palm = Some(Dir::OUT);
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
    out.push(format!("palm = {}", quote(&h.palm)));
    out.push(format!("direction = {}", quote(&h.direction)));
    if let Some(p) = &h.end_palm {
        out.push(format!("end_palm = {}", quote(p)));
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
        let d = draft("x", &sign(1, "一手伸食指，指尖朝上，点两下太阳穴。"), &ctx);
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
            &sign(2, "左手横伸；右手伸拇、小指，从上向下移至左手掌心。"),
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
                "（一）一手伸食指，指一下自己。\n（二）双手平伸，掌心向下，同时向下按动一下。",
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
        out.push_str(&format!(
            "most frequent unread phrases (first 6 characters):\n"
        ));
        for (k, n) in list.into_iter().take(top) {
            out.push_str(&format!("{n:6}  {k}\n"));
        }
        let mut list: Vec<(String, usize)> = unplaced.into_iter().collect();
        list.sort_by(|a, b| b.1.cmp(&a.1));
        for (k, n) in list {
            out.push_str(&format!("{n:6}  not expressed: {k}\n"));
        }
    }
    out
}
