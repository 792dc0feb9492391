//! Grammar on the face and head: the non-manual layer over the manual signs.
//!
//! Three parts, each used on its own:
//! - **Shapes** ([`face_shape`], [`head_angles`]): what a brow raise, a mouth gesture, a nod or a
//!   head shake is, as face-channel weights ([`crate::face`] order) and head angles. Defined once,
//!   here: the planner's layer uses them, and the packer writes the same shapes into the clips of
//!   signs whose description names a face, mouth or head gesture.
//! - **Rules** ([`grammar_spans`]): from the words of a message and its plan, the spans of time
//!   over which a non-manual marker is held (a yes/no question raises the brows over its clause,
//!   a negation shakes the head over the negator and its predicate, …). The README lists each rule
//!   with its source; they await review by Deaf signers.
//! - **Layer** ([`apply`]): at time `t`, the spans' face weights and head rotations on top of the
//!   sampled manual pose, with onset and offset ramps of [`RAMP_S`]. It touches only the face and
//!   the neck and head joints ([`BodyJoints`]), so the arms are the same with and without it.
//!   Allocates nothing.

use glam::{Quat, Vec3};

use crate::face::FaceWeights;
use crate::plan::{ItemKind, Plan, PlanInput};
use crate::skeleton::{Skeleton, Transform, MAX_JOINTS};

/// Onset and offset of a span: the marker rises over its first `RAMP_S` seconds and falls over
/// its last (less when the span is shorter than two ramps).
pub const RAMP_S: f32 = 0.15;

/// A non-manual marker the planner places over a span of the timeline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum NonManualKind {
    /// Raised brows (yes/no questions).
    BrowsUp,
    /// Lowered, drawn-together brows (wh-questions).
    BrowsDown,
    /// The head tilted forward (yes/no questions).
    HeadForward,
    /// Side-to-side head shake (negation).
    HeadShake,
    /// Nod (affirmation).
    HeadNod,
}

impl NonManualKind {
    pub const ALL: [NonManualKind; 5] = [
        NonManualKind::BrowsUp,
        NonManualKind::BrowsDown,
        NonManualKind::HeadForward,
        NonManualKind::HeadShake,
        NonManualKind::HeadNod,
    ];

    /// The name in the plan JSON (`"kind"`) and the text table.
    pub fn name(self) -> &'static str {
        match self {
            NonManualKind::BrowsUp => "brows-up",
            NonManualKind::BrowsDown => "brows-down",
            NonManualKind::HeadForward => "head-forward",
            NonManualKind::HeadShake => "head-shake",
            NonManualKind::HeadNod => "head-nod",
        }
    }

    /// The face shape it raises, if any.
    fn face(self) -> Option<&'static [(usize, f32)]> {
        match self {
            NonManualKind::BrowsUp => face_shape("brows-up"),
            NonManualKind::BrowsDown => face_shape("brows-down"),
            // The eyes stay on the person asked while the head tilts forward.
            NonManualKind::HeadForward => Some(&GAZE_UP),
            _ => None,
        }
    }

    /// The head motion it makes, if any.
    fn head(self) -> Option<HeadMotion> {
        match self {
            NonManualKind::HeadForward => Some(HeadMotion::Forward),
            NonManualKind::HeadShake => Some(HeadMotion::Shake),
            NonManualKind::HeadNod => Some(HeadMotion::Nod),
            _ => None,
        }
    }
}

/// One marker held from `start` for `dur` seconds of the plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NonManualSpan {
    pub kind: NonManualKind,
    pub start: f32,
    pub dur: f32,
}

impl NonManualSpan {
    pub fn end(&self) -> f32 {
        self.start + self.dur
    }
}

// ---------------------------------------------------------------------------------------------
// Shapes

/// The channel index of an ARKit name, at compile time (a typo does not build).
const fn ch(name: &str) -> usize {
    crate::face::face_channel_index(name)
}

/// Face expressions (`face = "…"` in a sign description; the first two are also the planner's
/// question markers), as channel weights.
pub const FACE_EXPRESSIONS: [(&str, &[(usize, f32)]); 6] = [
    (
        "brows-up",
        &[
            (ch("browInnerUp"), 0.8),
            (ch("browOuterUpLeft"), 0.7),
            (ch("browOuterUpRight"), 0.7),
            (ch("eyeWideLeft"), 0.25),
            (ch("eyeWideRight"), 0.25),
        ],
    ),
    (
        "brows-down",
        &[
            (ch("browDownLeft"), 0.8),
            (ch("browDownRight"), 0.8),
            (ch("eyeSquintLeft"), 0.3),
            (ch("eyeSquintRight"), 0.3),
        ],
    ),
    (
        "smile",
        &[
            (ch("mouthSmileLeft"), 0.7),
            (ch("mouthSmileRight"), 0.7),
            (ch("cheekSquintLeft"), 0.35),
            (ch("cheekSquintRight"), 0.35),
        ],
    ),
    (
        "frown",
        &[
            (ch("mouthFrownLeft"), 0.6),
            (ch("mouthFrownRight"), 0.6),
            (ch("browInnerUp"), 0.35),
            (ch("browDownLeft"), 0.35),
            (ch("browDownRight"), 0.35),
        ],
    ),
    (
        "squint",
        &[(ch("eyeSquintLeft"), 0.6), (ch("eyeSquintRight"), 0.6)],
    ),
    (
        "wide-eyes",
        &[
            (ch("eyeWideLeft"), 0.7),
            (ch("eyeWideRight"), 0.7),
            (ch("browInnerUp"), 0.4),
        ],
    ),
];

/// The eyes turned up by about the head's forward tilt, so the gaze stays level.
const GAZE_UP: [(usize, f32); 2] = [(ch("eyeLookUpLeft"), 0.3), (ch("eyeLookUpRight"), 0.3)];

/// Mouth gestures (`mouth = "…"` in a sign description), as channel weights.
pub const MOUTH_SHAPES: [(&str, &[(usize, f32)]); 7] = [
    ("open", &[(ch("jawOpen"), 0.45)]),
    (
        "pursed",
        &[(ch("mouthPucker"), 0.8), (ch("mouthFunnel"), 0.2)],
    ),
    (
        "closed",
        &[
            (ch("mouthPressLeft"), 0.5),
            (ch("mouthPressRight"), 0.5),
            (ch("mouthRollLower"), 0.2),
        ],
    ),
    ("puffed", &[(ch("cheekPuff"), 0.8), (ch("mouthClose"), 0.3)]),
    ("o", &[(ch("mouthFunnel"), 0.7), (ch("jawOpen"), 0.2)]),
    ("tongue", &[(ch("tongueOut"), 0.7), (ch("jawOpen"), 0.25)]),
    (
        "stretched",
        &[
            (ch("mouthStretchLeft"), 0.5),
            (ch("mouthStretchRight"), 0.5),
        ],
    ),
];

/// The channel weights of a face expression or mouth gesture by name.
pub fn face_shape(name: &str) -> Option<&'static [(usize, f32)]> {
    FACE_EXPRESSIONS
        .iter()
        .chain(MOUTH_SHAPES.iter())
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
}

/// A movement of the head (`head = "…"` in a sign description, and the planner's head markers).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeadMotion {
    /// Tilted forward and held.
    Forward,
    /// Nods: the head dips and comes back, [`NOD_HZ`] times a second (at least once).
    Nod,
    /// Shakes side to side, [`SHAKE_HZ`] cycles a second (at least one).
    Shake,
}

impl HeadMotion {
    pub const NAMES: [(&'static str, HeadMotion); 3] = [
        ("forward", HeadMotion::Forward),
        ("nod", HeadMotion::Nod),
        ("shake", HeadMotion::Shake),
    ];

    pub fn from_name(name: &str) -> Option<HeadMotion> {
        Self::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, m)| *m)
    }
}

/// Forward tilt of [`HeadMotion::Forward`], radians (neck and head together).
pub const HEAD_FORWARD_RAD: f32 = 9.0 * core::f32::consts::PI / 180.0;
/// Depth of a nod, radians.
pub const NOD_RAD: f32 = 12.0 * core::f32::consts::PI / 180.0;
pub const NOD_HZ: f32 = 2.0;
/// Half-width of a head shake (each side), radians.
pub const SHAKE_RAD: f32 = 12.0 * core::f32::consts::PI / 180.0;
pub const SHAKE_HZ: f32 = 2.0;
/// Share of a head angle turned at the neck; the head joint turns the rest.
pub const NECK_SHARE: f32 = 0.4;

/// The head's angles `[pitch (forward +), yaw (to the signer's left +), roll]` in radians, `u`
/// seconds into a motion lasting `dur`, onset and offset ramps included. Whole nods and shake
/// cycles fill the span, so each ends where it began.
pub fn head_angles(motion: HeadMotion, u: f32, dur: f32) -> [f32; 3] {
    let env = envelope(u, dur);
    if env == 0.0 {
        return [0.0; 3];
    }
    let cycles = |hz: f32| (dur * hz).round().max(1.0);
    let phase = |hz: f32| core::f32::consts::TAU * cycles(hz) * (u / dur.max(1e-6));
    match motion {
        HeadMotion::Forward => [HEAD_FORWARD_RAD * env, 0.0, 0.0],
        HeadMotion::Nod => [NOD_RAD * 0.5 * (1.0 - phase(NOD_HZ).cos()) * env, 0.0, 0.0],
        HeadMotion::Shake => [0.0, SHAKE_RAD * phase(SHAKE_HZ).sin() * env, 0.0],
    }
}

/// 0 … 1 over a span of `dur` seconds at `u` seconds into it: smoothstep up over the first
/// [`RAMP_S`], held, down over the last (ramps shortened to half the span when it is shorter).
pub fn envelope(u: f32, dur: f32) -> f32 {
    if !(u > 0.0 && u < dur) {
        return 0.0;
    }
    let ramp = RAMP_S.min(dur * 0.5);
    let x = (u / ramp).min((dur - u) / ramp).min(1.0);
    x * x * (3.0 - 2.0 * x)
}

// ---------------------------------------------------------------------------------------------
// Layer

/// A joint the layers turn, with the body's axes (X to the signer's left, Y up, Z forward) in its
/// parent's frame at rest, so that "pitch forward" is the same motion on any rig.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayerJoint {
    pub index: usize,
    axes: [Vec3; 3],
}

impl LayerJoint {
    fn new(skeleton: &Skeleton, rest_world: &[Transform], index: usize) -> LayerJoint {
        let parent = skeleton
            .parent(index)
            .map_or(Quat::IDENTITY, |p| rest_world[p].rotation);
        let inv = parent.conjugate();
        LayerJoint {
            index,
            axes: [inv * Vec3::X, inv * Vec3::Y, inv * Vec3::Z],
        }
    }

    /// Turns the joint by `angles` (pitch about the body's X, yaw about Y, roll about Z,
    /// radians) on top of its local rotation.
    #[inline]
    pub fn turn(&self, local: &mut [Transform], angles: [f32; 3]) {
        if angles == [0.0; 3] {
            return;
        }
        let q = Quat::from_axis_angle(self.axes[1], angles[1])
            * Quat::from_axis_angle(self.axes[0], angles[0])
            * Quat::from_axis_angle(self.axes[2], angles[2]);
        let l = &mut local[self.index];
        l.rotation = (q * l.rotation).normalize();
    }
}

/// The trunk, neck and head joints of a skeleton, found by name (`spine_01`…`spine_03`, `neck_01`,
/// `head` on the MakeHuman rig; `Spine`, `Chest`, `Neck`, `Head` on BVH rigs), through the
/// retargeter's name matching. Missing joints are `None`: their layers do nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyJoints {
    /// Lower to upper spine.
    pub spine: [Option<LayerJoint>; 3],
    pub neck: Option<LayerJoint>,
    pub head: Option<LayerJoint>,
}

impl BodyJoints {
    pub fn resolve(skeleton: &Skeleton) -> BodyJoints {
        let n = skeleton.len();
        let mut rest_world = [Transform::IDENTITY; MAX_JOINTS];
        skeleton.rest_world(&mut rest_world[..n]);
        let find = |want: &str| {
            skeleton
                .names()
                .iter()
                .position(|name| crate::retarget::normalize(name) == want)
                .map(|j| LayerJoint::new(skeleton, &rest_world[..n], j))
        };
        BodyJoints {
            spine: [find("spine1"), find("spine2"), find("spine3")],
            neck: find("neck1"),
            head: find("head"),
        }
    }

    /// Turns the head by `angles`, [`NECK_SHARE`] of it at the neck (all of it at whichever of
    /// the two the rig has).
    pub fn turn_head(&self, local: &mut [Transform], angles: [f32; 3]) {
        match (self.neck, self.head) {
            (Some(n), Some(h)) => {
                n.turn(local, angles.map(|a| a * NECK_SHARE));
                h.turn(local, angles.map(|a| a * (1.0 - NECK_SHARE)));
            }
            (Some(j), None) | (None, Some(j)) => j.turn(local, angles),
            (None, None) => {}
        }
    }
}

/// Raises `face` to at least `weight ×` each channel of `shape` (a layer never lowers what the
/// sign's own face does).
#[inline]
pub fn raise_face(face: &mut FaceWeights, shape: &[(usize, f32)], weight: f32) {
    for &(c, w) in shape {
        face[c] = face[c].max(w * weight);
    }
}

/// The non-manual layer at `t` seconds of the plan: the spans' face shapes raised into `face` and
/// their head angles added at the neck and head of `local`. Spans are sorted by start (as
/// [`grammar_spans`] makes them). Allocates nothing.
pub fn apply(
    spans: &[NonManualSpan],
    t: f32,
    body: &BodyJoints,
    local: &mut [Transform],
    face: &mut FaceWeights,
) {
    let mut angles = [0.0f32; 3];
    for s in spans {
        if s.start >= t {
            break;
        }
        let u = t - s.start;
        if u >= s.dur {
            continue;
        }
        if let Some(shape) = s.kind.face() {
            raise_face(face, shape, envelope(u, s.dur));
        }
        if let Some(m) = s.kind.head() {
            let a = head_angles(m, u, s.dur);
            for k in 0..3 {
                angles[k] += a[k];
            }
        }
    }
    body.turn_head(local, angles);
}

// ---------------------------------------------------------------------------------------------
// Rules

/// Sentence-final particle of a yes/no question.
const QUESTION_PARTICLE: &str = "吗";
/// Question words (whole words, or the first part of one: 什么时候, 哪里, 怎么样, 几点 …).
const WH_WORDS: [&str; 8] = ["什么", "谁", "哪", "怎么", "为什么", "几", "多少", "多久"];
/// 多 before one of these asks "how …" (多高 how tall, 多大 how old, 多远 how far).
const HOW_ADJECTIVES: [&str; 12] = [
    "高", "大", "远", "长", "重", "久", "快", "老", "深", "宽", "厚", "早",
];
/// Words that begin with a question word but ask nothing.
const NOT_WH: [&str; 5] = ["几乎", "哪怕", "怎么办法", "什么都", "谁都"];
/// Negators: head shake over them and the predicate they negate.
const NEGATORS: [&str; 13] = [
    "不",
    "没",
    "没有",
    "别",
    "不要",
    "不用",
    "不是",
    "不会",
    "不能",
    "不想",
    "不可以",
    "甭",
    "未",
];
/// Words beginning with 不 or 没 that are lexicalised, not a negation of what follows.
const NOT_NEGATION: [&str; 20] = [
    "不过",
    "不错",
    "不久",
    "不但",
    "不仅",
    "不管",
    "不论",
    "不然",
    "不如",
    "不少",
    "不断",
    "不得不",
    "不好意思",
    "不客气",
    "不同",
    "没关系",
    "不一定",
    "不停",
    "不必",
    "没事",
];
/// After a negator, a modal or auxiliary: the predicate is the word after it too.
const AUXILIARIES: [&str; 12] = [
    "会", "能", "想", "要", "可以", "应该", "敢", "愿意", "是", "在", "必须", "需要",
];
/// Answers that affirm: a nod when one stands alone as its clause.
const AFFIRMATIONS: [&str; 14] = [
    "是", "对", "好的", "可以", "是的", "对的", "好", "行", "嗯", "没错", "当然", "对啊", "好啊",
    "是啊",
];

fn is_wh(word: &str) -> bool {
    !NOT_WH.iter().any(|n| word.starts_with(n)) && WH_WORDS.iter().any(|w| word.starts_with(w))
}

fn is_negator(word: &str) -> bool {
    if NOT_NEGATION.contains(&word) {
        return false;
    }
    NEGATORS.contains(&word)
        || (word.chars().count() == 2 && (word.starts_with('不') || word.starts_with('没')))
}

/// A-not-A across words (去 不 去, 喜 不 喜欢; 有 没有, 要 不要 where the lexicon joins the
/// negator to the repeated word): a yes/no question, not a negation.
fn is_a_not_a(before: &str, negator: &str, after: &str) -> bool {
    if before.is_empty() {
        return false;
    }
    let joined = ["不", "没"]
        .iter()
        .any(|n| negator.strip_prefix(n) == Some(before));
    let split = (negator == "不" || negator == "没")
        && !after.is_empty()
        && (after.starts_with(before) || before.ends_with(after));
    joined || split
}

/// A-not-A inside one word (是不是, 好不好).
fn is_a_not_a_word(word: &str) -> bool {
    let c: Vec<char> = word.chars().collect();
    c.len() == 3 && (c[1] == '不' || c[1] == '没') && c[0] == c[2]
}

/// One word of the message as the rules see it.
#[derive(Clone, Debug)]
struct Word<'t> {
    text: &'t str,
    /// Time of its items in the plan, `(start, end)`; `None` when it was not planned (truncated).
    time: Option<(f32, f32)>,
    /// A sign or a spelled word (it carries meaning on the hands).
    signed: bool,
    pause: Option<Pause>,
}

impl Word<'_> {
    /// A word of the text (not punctuation, not blank).
    fn is_content(&self) -> bool {
        self.pause.is_none() && !self.text.is_empty()
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct Pause {
    long: bool,
    question: bool,
}

/// The non-manual spans of a planned message, sorted by start: `inputs` are the planner's inputs
/// for `text` and `item_input[k]` says which input produced plan item `k` (`None` for
/// transitions and the truncation item). The rules (README, "Grammar on the face"):
/// 1. A sentence ending in `？` or in the particle 吗, or holding an A-not-A form (去不去), is a
///    question over its last clause (from the clause's first word to the end of the question
///    mark's pause): a wh-question (brows down) when that clause holds a question word (or 多
///    before an adjective: 多高) and there is neither 吗 nor A-not-A, else a yes/no question
///    (brows up and head forward).
/// 2. A negator (不, 没, 没有, 别, 不要, … and two-character words beginning with 不 or 没 that are
///    not lexicalised) shakes the head from its start to the end of the predicate it negates: the
///    next signed word of its clause, and the one after when that is a modal or auxiliary. The
///    不 of an A-not-A question is not a negation.
/// 3. An affirmation (是, 对, 好的, 可以, …) that is the only word of the first clause of a
///    statement is an answer: a nod over it and the pause after it.
pub fn grammar_spans(
    text: &str,
    inputs: &[PlanInput],
    plan: &Plan,
    item_input: &[Option<usize>],
) -> Vec<NonManualSpan> {
    let mut words: Vec<Word> = inputs
        .iter()
        .map(|inp| {
            let (signed, pause) = match inp {
                PlanInput::Sign { .. } | PlanInput::Spell { .. } => (true, None),
                PlanInput::Pause { long, question, .. } => (
                    false,
                    Some(Pause {
                        long: *long || *question,
                        question: *question,
                    }),
                ),
                _ => (false, None),
            };
            Word {
                text: text.get(inp.src().clone()).unwrap_or("").trim(),
                time: None,
                signed,
                pause,
            }
        })
        .collect();
    for (item, input) in plan.items.iter().zip(item_input) {
        let Some(w) = input.and_then(|i| words.get_mut(i)) else {
            continue;
        };
        w.time = Some(match w.time {
            None => (item.start, item.end()),
            Some((s, _)) => (s, item.end()),
        });
    }
    let mut spans = Vec::new();
    // Sentences end after a long pause (。！？) or at the end of the text.
    let mut start = 0;
    for i in 0..words.len() {
        if words[i].pause.is_some_and(|p| p.long) || i + 1 == words.len() {
            sentence_spans(&words[start..=i], &mut spans);
            start = i + 1;
        }
    }
    spans.retain(|s| s.dur > 0.0);
    spans.sort_by(|a, b| a.start.total_cmp(&b.start).then(a.kind.cmp(&b.kind)));
    spans
}

/// Time from the first to the last timed word of `words`.
fn extent(words: &[Word]) -> Option<(f32, f32)> {
    let first = words.iter().find_map(|w| w.time)?;
    let last = words.iter().rev().find_map(|w| w.time).unwrap_or(first);
    Some((first.0, last.1))
}

fn push(spans: &mut Vec<NonManualSpan>, kind: NonManualKind, (start, end): (f32, f32)) {
    spans.push(NonManualSpan {
        kind,
        start,
        dur: end - start,
    });
}

fn sentence_spans(sentence: &[Word], spans: &mut Vec<NonManualSpan>) {
    // Clauses: split at every pause; the pause belongs to the clause it ends.
    let mut clauses: Vec<std::ops::Range<usize>> = Vec::new();
    let mut from = 0;
    for (i, w) in sentence.iter().enumerate() {
        if w.pause.is_some() || i + 1 == sentence.len() {
            clauses.push(from..i + 1);
            from = i + 1;
        }
    }
    let content = |c: &std::ops::Range<usize>| -> Vec<usize> {
        c.clone().filter(|&k| sentence[k].is_content()).collect()
    };
    // The 不 / 没 of A-not-A forms (by index in the sentence).
    let mut a_not_a = vec![false; sentence.len()];
    for c in &clauses {
        let idx = content(c);
        for k in 1..idx.len() {
            let (b, n) = (idx[k - 1], idx[k]);
            let a = idx.get(k + 1).map_or("", |&a| sentence[a].text);
            if is_a_not_a(sentence[b].text, sentence[n].text, a) {
                a_not_a[n] = true;
            }
        }
    }
    for (k, w) in sentence.iter().enumerate() {
        a_not_a[k] |= is_a_not_a_word(w.text);
    }
    let has_a_not_a = a_not_a.contains(&true);
    // Rule 1: questions, over the last clause that holds words.
    let question_mark = sentence.iter().any(|w| w.pause.is_some_and(|p| p.question));
    let particle = sentence
        .iter()
        .rev()
        .find(|w| w.is_content())
        .is_some_and(|w| w.text == QUESTION_PARTICLE);
    let question = question_mark || particle || has_a_not_a;
    if question {
        let clause = clauses.iter().rev().find(|c| !content(c).is_empty());
        if let Some(c) = clause {
            let words = &sentence[c.clone()];
            if let Some(time) = extent(words) {
                let how = |k: usize| {
                    words[k].text == "多"
                        && words[k + 1..]
                            .iter()
                            .find(|w| w.is_content())
                            .is_some_and(|w| HOW_ADJECTIVES.iter().any(|a| w.text.starts_with(a)))
                };
                let asks = (0..words.len()).any(|k| is_wh(words[k].text) || how(k));
                let wh = !particle && !has_a_not_a && asks;
                if wh {
                    push(spans, NonManualKind::BrowsDown, time);
                } else {
                    push(spans, NonManualKind::BrowsUp, time);
                    push(spans, NonManualKind::HeadForward, time);
                }
            }
        }
    }
    // Rule 2: negation, clause by clause.
    for c in &clauses {
        let idx = content(c);
        for (k, &i) in idx.iter().enumerate() {
            let w = &sentence[i];
            if !is_negator(w.text) || a_not_a[i] {
                continue;
            }
            let Some((t0, mut end)) = w.time else {
                continue;
            };
            let mut after = idx[k + 1..].iter().copied().filter(|&j| sentence[j].signed);
            if let Some(p) = after.next() {
                let through = if AUXILIARIES.contains(&sentence[p].text) {
                    after.next().unwrap_or(p)
                } else {
                    p
                };
                if let Some((_, e)) = sentence[through].time {
                    end = end.max(e);
                }
            }
            push(spans, NonManualKind::HeadShake, (t0, end));
        }
    }
    // Rule 3: an affirmation standing alone as the first clause of a statement.
    if !question {
        if let Some(first) = clauses.first() {
            if let [only] = content(first)[..] {
                let w = &sentence[only];
                if w.signed && AFFIRMATIONS.contains(&w.text) {
                    if let (Some(t), Some((_, e))) = (w.time, extent(&sentence[first.clone()])) {
                        push(spans, NonManualKind::HeadNod, (t.0, e));
                    }
                }
            }
        }
    }
}

/// Whether the plan is manually signing at `t` (a sign, a letter or a transition between them),
/// as opposed to resting (pauses, the rest pose before and after).
pub fn is_signing(plan: &Plan, t: f32) -> bool {
    plan.item_at(t).is_some_and(|i| {
        matches!(
            plan.items[i].kind,
            ItemKind::Sign | ItemKind::Synonym | ItemKind::Spell | ItemKind::Transition
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::FACE_CHANNELS;

    #[test]
    fn shapes_name_real_channels_and_stay_in_range() {
        for (name, shape) in FACE_EXPRESSIONS.iter().chain(MOUTH_SHAPES.iter()) {
            assert!(face_shape(name).is_some());
            assert!(!shape.is_empty(), "{name}");
            for &(c, w) in *shape {
                assert!(c < FACE_CHANNELS && w > 0.0 && w <= 1.0, "{name}");
            }
        }
        assert_eq!(ch("jawOpen"), crate::face::face_channel("jawOpen").unwrap());
        assert_eq!(face_shape("brows-up").unwrap()[0].0, 2);
        assert!(face_shape("grin").is_none());
    }

    #[test]
    fn envelope_ramps_in_and_out() {
        assert_eq!(envelope(0.0, 1.0), 0.0);
        assert_eq!(envelope(1.0, 1.0), 0.0);
        assert_eq!(envelope(-0.1, 1.0), 0.0);
        assert!((envelope(RAMP_S / 2.0, 1.0) - 0.5).abs() < 1e-6);
        assert_eq!(envelope(0.5, 1.0), 1.0);
        assert!((envelope(1.0 - RAMP_S / 2.0, 1.0) - 0.5).abs() < 1e-6);
        // A span shorter than two ramps peaks at its middle.
        assert_eq!(envelope(0.1, 0.2), 1.0);
        assert!(envelope(0.05, 0.2) < 1.0);
        assert_eq!(envelope(0.5, f32::NAN), 0.0);
    }

    #[test]
    fn nods_and_shakes_are_whole_and_bounded() {
        for dur in [0.3f32, 0.7, 1.0, 2.3] {
            let (mut max_pitch, mut max_yaw, mut min_yaw) = (0.0f32, 0.0f32, 0.0f32);
            for k in 0..=1000 {
                let u = dur * k as f32 / 1000.0;
                let nod = head_angles(HeadMotion::Nod, u, dur);
                let shake = head_angles(HeadMotion::Shake, u, dur);
                assert!(nod[0] >= 0.0 && nod[0] <= NOD_RAD + 1e-6);
                max_pitch = max_pitch.max(nod[0]);
                max_yaw = max_yaw.max(shake[1]);
                min_yaw = min_yaw.min(shake[1]);
            }
            assert!(max_pitch > 0.5 * NOD_RAD, "{dur}: the head dips");
            assert!(
                max_yaw > 0.3 * SHAKE_RAD && min_yaw < -0.3 * SHAKE_RAD,
                "{dur}: both sides"
            );
            for m in [HeadMotion::Nod, HeadMotion::Shake, HeadMotion::Forward] {
                assert_eq!(head_angles(m, 0.0, dur), [0.0; 3]);
                assert_eq!(head_angles(m, dur, dur), [0.0; 3]);
            }
        }
        assert_eq!(HeadMotion::from_name("nod"), Some(HeadMotion::Nod));
        assert_eq!(HeadMotion::from_name("bow"), None);
    }

    #[test]
    fn word_classes() {
        for w in [
            "什么",
            "什么时候",
            "谁",
            "哪里",
            "哪个",
            "怎么样",
            "为什么",
            "几",
            "几点",
            "多少",
        ] {
            assert!(is_wh(w), "{w}");
        }
        for w in ["几乎", "哪怕", "他", "吗", "好"] {
            assert!(!is_wh(w), "{w}");
        }
        for w in ["不", "没有", "别", "不要", "不好", "没去"] {
            assert!(is_negator(w), "{w}");
        }
        for w in ["不错", "不客气", "不同", "没关系", "不过", "好"] {
            assert!(!is_negator(w), "{w}");
        }
        assert!(is_a_not_a("去", "不", "去"));
        assert!(is_a_not_a("有", "没", "有"));
        assert!(is_a_not_a("喜", "不", "喜欢"));
        assert!(!is_a_not_a("我", "不", "去"));
        assert!(is_a_not_a("有", "没有", "钱") && is_a_not_a("要", "不要", ""));
        assert!(!is_a_not_a("我", "没有", "钱"));
        assert!(is_a_not_a_word("是不是") && is_a_not_a_word("有没有"));
        assert!(!is_a_not_a_word("不是") && !is_a_not_a_word("是不对"));
    }
}
