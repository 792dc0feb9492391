//! Sentence planning: segmented text items → a timeline of clips, transitions, letters and
//! pauses.
//!
//! # Transitions
//! Between two consecutive signed items (signs, synonyms, fingerspelled letters; pauses, omitted
//! and skipped words in between do not break the pair) the planner measures the distance of the
//! reference method (the CAS paper, §1.3):
//!
//! `D = α·(|ΔE_l| + |ΔE_r|) + β·(|ΔW_l| + |ΔW_r|)`, α = [`TRANSITION_ALPHA`], β = [`TRANSITION_BETA`]
//!
//! where `ΔE`, `ΔW` are the moves of the elbow and wrist joints' world-space positions (forward
//! kinematics of the local poses) between the last frame of the useful span of one clip and the
//! first of the next, **in centimetres** (the paper does not state its unit; its avatar was
//! modelled in centimetres, and 7.15 cm of summed elbow/wrist travel is a plausible "barely
//! visible" step, whereas 7.15 m would never be reached). Then
//!
//! `frames = 0 if D < Θ else min(ceil((D − Θ) / K) + 1, cap)`, Θ = [`TRANSITION_THETA_CM`],
//! K = [`TRANSITION_CM_PER_FRAME`], cap = [`MAX_TRANSITION_FRAMES`]. Between two letters of one
//! fingerspelled word the arm barely moves (D is small) while the handshape and the hand's turn
//! change, which D does not see: there the frames are at least [`MIN_LETTER_TRANSITION_FRAMES`]
//! and at most [`MAX_LETTER_TRANSITION_FRAMES`],
//!
//! counted at [`TRANSITION_FPS`]. A transition lasts `(frames + 1) / TRANSITION_FPS` seconds at
//! speed 1: with no inserted frame the seam still takes the one frame interval that consecutive
//! frames of a clip have, so the step is a SLERP over one frame and never a jump. During it the
//! pose is the SLERP (shortest arc, per joint; translations lerp) from the last pose of the
//! previous clip to the first of the next, eased by smoothstep when frames were inserted (linear
//! over a bare seam, which behaves like one more clip frame). The rule is defined at a fixed
//! frame rate rather than the clips' own so that the same hand travel gives the same transition
//! time whatever rate a clip was captured at; the player samples continuously, so no frame grid
//! is needed at run time.
//!
//! # Speed
//! `speed` s is clamped to [[`MIN_SPEED`], [`MAX_SPEED`]] (NaN is an error). Signs' own motion
//! plays at rate s^[`SIGN_RATE_EXPONENT`] (= √s): their form is what carries meaning. Transitions,
//! letter holds and pauses scale by 1/s, so at 2× they shrink by half while signs shrink by 1/√2.
//!
//! # Other items
//! Letters play their clip's span and then hold its last frame until at least `letter_hold / s`
//! has passed: with the default 0.2 s and a letter clip of 0.2 s, a letter and the transition
//! from the one before take 0.37–0.4 s at speed 1, about 2.5 letters a second. Pauses hold the last pose (before the first sign: its first pose). Omit and Skip
//! items, and letters the dictionary lacks (as Skip), take no time but stay in the list so the
//! source coverage is complete: the non-empty `src` ranges of the items, in order, are the
//! input's. A fingerspelled word's whole `src` goes to its first item; later letters and every
//! transition get an empty range at the end of the item before them.
//!
//! # Budget
//! At most [`MAX_PLAN_ITEMS`] items. A longer message is planned up to the budget and the rest is
//! one final item of kind [`ItemKind::Skip`] whose `src` covers the unplanned inputs;
//! [`Plan::truncated`] says so. (An error would lose the part that fits.)

use std::ops::Range;

use glam::Vec3;

use crate::format::ArchiveError;
pub use crate::joints::{HandJoints, MissingJoint};
use crate::skeleton::{Skeleton, Transform, MAX_JOINTS};

/// Weight of the elbow distances in D (paper).
pub const TRANSITION_ALPHA: f32 = 0.67;
/// Weight of the wrist distances in D (paper).
pub const TRANSITION_BETA: f32 = 0.33;
/// Below this distance (centimetres) no frame is inserted (paper's Θ = 7.15, unit ours).
pub const TRANSITION_THETA_CM: f32 = 7.15;
/// Each further frame carries this much of D: with D ≈ 2 × the mean joint travel of a hand, one
/// frame at 30 fps moves a joint about 3 cm, i.e. 90 cm/s on average, 135 cm/s at the eased peak.
pub const TRANSITION_CM_PER_FRAME: f32 = 6.0;
/// The frame rate at which transition frames are counted.
pub const TRANSITION_FPS: f32 = 30.0;
/// At most this many inserted frames between signs (1 s at 30 fps).
pub const MAX_TRANSITION_FRAMES: u16 = 30;
/// At most this many between two letters of one fingerspelled word (0.2 s with the seam's own
/// frame interval).
pub const MAX_LETTER_TRANSITION_FRAMES: u16 = 5;
/// At least this many between two letters of one word (0.167 s): the fingers change shape even
/// where the wrist stays, and a handshape does not change in one frame.
pub const MIN_LETTER_TRANSITION_FRAMES: u16 = 4;
/// The most items a plan holds.
pub const MAX_PLAN_ITEMS: usize = 4096;
pub const MIN_SPEED: f32 = 0.5;
pub const MAX_SPEED: f32 = 2.0;
/// Signs' own motion plays at rate `speed^SIGN_RATE_EXPONENT`.
pub const SIGN_RATE_EXPONENT: f32 = 0.5;

/// Which kind of dictionary entry a sign came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SignKind {
    Sign,
    Synonym,
}

/// One segmented piece of text, as the lexicon's segmenter will hand it over. `src` is the byte
/// range in the source text and is passed through to the plan.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanInput {
    Sign {
        clip: usize,
        src: Range<usize>,
        kind: SignKind,
    },
    /// A word spelled letter by letter: one clip per letter, `None` where the dictionary lacks it.
    Spell {
        letters: Vec<Option<usize>>,
        src: Range<usize>,
    },
    /// Punctuation: a comma is short, a full stop or question mark long.
    Pause {
        long: bool,
        question: bool,
        src: Range<usize>,
    },
    /// A function word sign language leaves out.
    Omit { src: Range<usize> },
    /// Text that is not signed (spaces, unknown symbols).
    Skip { src: Range<usize> },
}

impl PlanInput {
    pub fn src(&self) -> &Range<usize> {
        match self {
            PlanInput::Sign { src, .. }
            | PlanInput::Spell { src, .. }
            | PlanInput::Pause { src, .. }
            | PlanInput::Omit { src }
            | PlanInput::Skip { src } => src,
        }
    }

    /// Items this input may add to a plan, at most.
    fn max_items(&self) -> usize {
        match self {
            PlanInput::Sign { .. } => 2,
            PlanInput::Spell { letters, .. } => (2 * letters.len()).max(1),
            _ => 1,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ItemKind {
    Sign,
    Synonym,
    /// One fingerspelled letter.
    Spell,
    Omit,
    Pause,
    Skip,
    Transition,
}

/// One entry of the timeline.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanItem {
    pub kind: ItemKind,
    /// The clip played or held; for a transition, the clip blended from. `None` for zero-time
    /// items and for pauses in a plan with no sign (rest pose).
    pub clip: Option<usize>,
    pub src: Range<usize>,
    /// Seconds from the start of the plan.
    pub start: f32,
    /// Seconds.
    pub dur: f32,
    /// Seconds of `dur` spent moving through the clip from `clip_from` to `clip_to`; the rest
    /// holds `clip_to`.
    pub play: f32,
    /// Seconds within the clip (from its useful span).
    pub clip_from: f32,
    pub clip_to: f32,
    /// Transitions: the clip and the time in it blended towards.
    pub target: Option<(usize, f32)>,
    /// Transitions: inserted frames at [`TRANSITION_FPS`].
    pub frames: u16,
    /// Transitions: the distance D in centimetres.
    pub distance_cm: f32,
    /// Transitions: smoothstep easing (when frames were inserted).
    pub eased: bool,
    /// Pauses: the sentence is a question.
    pub question: bool,
}

impl PlanItem {
    fn new(kind: ItemKind, src: Range<usize>, start: f32) -> PlanItem {
        PlanItem {
            kind,
            clip: None,
            src,
            start,
            dur: 0.0,
            play: 0.0,
            clip_from: 0.0,
            clip_to: 0.0,
            target: None,
            frames: 0,
            distance_cm: 0.0,
            eased: false,
            question: false,
        }
    }

    pub fn end(&self) -> f32 {
        self.start + self.dur
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    pub items: Vec<PlanItem>,
    /// Seconds.
    pub duration: f32,
    /// The speed used (after clamping).
    pub speed: f32,
    /// The input exceeded [`MAX_PLAN_ITEMS`]; the last item is a Skip over the rest.
    pub truncated: bool,
    /// Face and head markers over spans of the timeline, sorted by start
    /// ([`crate::nonmanual`]). [`plan`] leaves it empty; [`crate::text::plan_text`] fills it
    /// from the words of the message ([`crate::grammar`]).
    pub nonmanual: Vec<crate::nonmanual::NonManualSpan>,
    /// The mouth saying the signed words ([`crate::mouthing`]): empty from [`plan`]; filled by
    /// [`crate::text::plan_text`] from the words' pinyin as its options ask.
    pub mouthing: crate::mouthing::Mouthing,
}

impl Plan {
    /// A plan of nothing: the rest pose.
    pub fn empty() -> Plan {
        Plan {
            items: Vec::new(),
            duration: 0.0,
            speed: 1.0,
            truncated: false,
            nonmanual: Vec::new(),
            mouthing: Default::default(),
        }
    }

    /// The item playing at `t`: the first with `start ≤ t < end` (zero-time items are never
    /// playing); `None` before 0, at or after the end.
    pub fn item_at(&self, t: f32) -> Option<usize> {
        let i = self.items.partition_point(|it| it.end() <= t);
        (i < self.items.len() && self.items[i].start <= t && t >= 0.0).then_some(i)
    }

    /// Whether the plan is manually signing at `t` (a sign, a letter or a transition between
    /// them), as opposed to resting (pauses, the rest pose before and after).
    pub fn is_signing(&self, t: f32) -> bool {
        self.item_at(t).is_some_and(|i| {
            matches!(
                self.items[i].kind,
                ItemKind::Sign | ItemKind::Synonym | ItemKind::Spell | ItemKind::Transition
            )
        })
    }

    /// Clip indices the plan samples, in order of first use, without repeats.
    pub fn clips(&self) -> Vec<usize> {
        let mut out = Vec::new();
        for it in &self.items {
            for c in it.clip.into_iter().chain(it.target.map(|t| t.0)) {
                if !out.contains(&c) {
                    out.push(c);
                }
            }
        }
        out
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanOptions {
    /// Playback speed, clamped to [0.5, 2]; NaN is rejected.
    pub speed: f32,
    /// Shortest time a fingerspelled letter is shown at speed 1 (seconds).
    pub letter_hold: f32,
    /// Comma pause at speed 1 (seconds).
    pub pause_short: f32,
    /// Full stop / question pause at speed 1 (seconds).
    pub pause_long: f32,
    /// Elbow and wrist joints; `None` resolves them by name from the skeleton.
    pub hands: Option<HandJoints>,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            speed: 1.0,
            letter_hold: 0.2,
            pause_short: 0.25,
            pause_long: 0.6,
            hands: None,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    #[error("speed is not a number")]
    BadSpeed,
    #[error("plan option {name} = {value} must be finite and not negative")]
    BadOption { name: &'static str, value: f32 },
    #[error("input {input} (source bytes {src:?}): clip {clip} does not exist (the archive has {count})")]
    UnknownClip {
        input: usize,
        src: Range<usize>,
        clip: usize,
        count: usize,
    },
    #[error(transparent)]
    MissingJoint(#[from] MissingJoint),
    #[error("hand joint {0} is not in the skeleton")]
    BadJoint(usize),
    #[error(transparent)]
    Archive(#[from] ArchiveError),
}

/// The paper's distance between two hand configurations ([`HandJoints::positions`] order), in
/// centimetres.
pub fn transition_distance_cm(a: &[Vec3; 4], b: &[Vec3; 4]) -> f32 {
    let d = |i: usize| (a[i] - b[i]).length() * 100.0;
    TRANSITION_ALPHA * (d(0) + d(2)) + TRANSITION_BETA * (d(1) + d(3))
}

/// Inserted frames for distance `d_cm`, at most `cap`.
pub fn transition_frames(d_cm: f32, cap: u16) -> u16 {
    if d_cm.is_nan() || d_cm < TRANSITION_THETA_CM {
        return 0;
    }
    let f = ((d_cm - TRANSITION_THETA_CM) / TRANSITION_CM_PER_FRAME).ceil() + 1.0;
    f.min(cap as f32) as u16
}

/// What the planner needs of the clips: their timing and poses. [`crate::player::Player`]
/// implements it over its clip cache, so planning also warms the cache.
pub trait ClipSource {
    fn skeleton(&self) -> &Skeleton;
    fn clip_count(&self) -> usize;
    /// Useful span in source frames, both ends included.
    fn clip_span(&self, clip: usize) -> (u16, u16);
    /// Seconds between the clip's source frames.
    fn clip_frame_time(&mut self, clip: usize) -> Result<f32, ArchiveError>;
    /// The local pose of `clip` at `t` seconds.
    fn sample_clip(
        &mut self,
        clip: usize,
        t: f32,
        out: &mut [Transform],
    ) -> Result<(), ArchiveError>;
    /// The world positions of `hands` at the start (`end = false`) or end of `clip`'s useful
    /// span when they are known without sampling (an archive's `anchors` entry); `None` makes the
    /// planner sample the clip.
    fn span_hands(&mut self, clip: usize, end: bool, hands: &HandJoints) -> Option<[Vec3; 4]> {
        let _ = (clip, end, hands);
        None
    }
}

/// The last signed pose: which clip, when in it, and its hand positions.
#[derive(Clone, Copy)]
struct Anchor {
    clip: usize,
    time: f32,
    hands: [Vec3; 4],
    letter_of: Option<usize>,
}

struct Planner<'s, S: ClipSource> {
    source: &'s mut S,
    hands: HandJoints,
    speed: f32,
    sign_rate: f32,
    items: Vec<PlanItem>,
    t: f32,
    last: Option<Anchor>,
    /// Pauses planned before the first sign, to point at its first pose.
    early_pauses: Vec<usize>,
    local: [Transform; MAX_JOINTS],
    world: [Transform; MAX_JOINTS],
}

impl<S: ClipSource> Planner<'_, S> {
    /// Hand positions at one end of `clip`'s span (`t` seconds into the clip).
    fn hands_at(&mut self, clip: usize, end: bool, t: f32) -> Result<[Vec3; 4], ArchiveError> {
        if let Some(h) = self.source.span_hands(clip, end, &self.hands) {
            return Ok(h);
        }
        self.source.sample_clip(clip, t, &mut self.local)?;
        self.source
            .skeleton()
            .local_to_world(&self.local, &mut self.world);
        Ok(self.hands.positions(&self.world))
    }

    fn push(&mut self, item: PlanItem) {
        self.t = item.end();
        self.items.push(item);
    }

    /// The src for an item that carries none: empty, at the end of the item before.
    fn here(&self) -> Range<usize> {
        let e = self.items.last().map_or(0, |i| i.src.end);
        e..e
    }

    /// A signed item (sign, synonym or letter `letter_of` = the input index of its word), with
    /// the transition into it. Returns nothing; a letter's minimum time is `hold`.
    fn signed(
        &mut self,
        kind: ItemKind,
        clip: usize,
        src: Range<usize>,
        letter_of: Option<usize>,
        hold: f32,
    ) -> Result<(), ArchiveError> {
        let ft = self.source.clip_frame_time(clip)?;
        let span = self.source.clip_span(clip);
        let (from, to) = (span.0 as f32 * ft, span.1 as f32 * ft);
        let first = self.hands_at(clip, false, from)?;
        if let Some(prev) = self.last {
            let d = transition_distance_cm(&prev.hands, &first);
            let same_word = letter_of.is_some() && prev.letter_of == letter_of;
            let frames = if same_word {
                transition_frames(d, MAX_LETTER_TRANSITION_FRAMES).max(MIN_LETTER_TRANSITION_FRAMES)
            } else {
                transition_frames(d, MAX_TRANSITION_FRAMES)
            };
            let mut tr = PlanItem::new(ItemKind::Transition, self.here(), self.t);
            tr.clip = Some(prev.clip);
            tr.clip_from = prev.time;
            tr.clip_to = prev.time;
            tr.target = Some((clip, from));
            tr.frames = frames;
            tr.distance_cm = d;
            tr.eased = frames > 0;
            tr.dur = (frames as f32 + 1.0) / TRANSITION_FPS / self.speed;
            self.push(tr);
        } else {
            for &i in &self.early_pauses {
                let p = &mut self.items[i];
                p.clip = Some(clip);
                p.clip_from = from;
                p.clip_to = from;
            }
            self.early_pauses.clear();
        }
        let mut it = PlanItem::new(kind, src, self.t);
        it.clip = Some(clip);
        it.clip_from = from;
        it.clip_to = to;
        it.play = (to - from) / self.sign_rate;
        it.dur = it.play.max(hold);
        self.push(it);
        let hands = self.hands_at(clip, true, to)?;
        self.last = Some(Anchor {
            clip,
            time: to,
            hands,
            letter_of,
        });
        Ok(())
    }
}

/// Plans `input` over the clips of `source`. Deterministic: the same input, options and clips
/// give the same plan.
pub fn plan<S: ClipSource>(
    source: &mut S,
    input: &[PlanInput],
    options: &PlanOptions,
) -> Result<Plan, PlanError> {
    if options.speed.is_nan() {
        return Err(PlanError::BadSpeed);
    }
    for (name, value) in [
        ("letter_hold", options.letter_hold),
        ("pause_short", options.pause_short),
        ("pause_long", options.pause_long),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(PlanError::BadOption { name, value });
        }
    }
    let speed = options.speed.clamp(MIN_SPEED, MAX_SPEED);
    let hands = match options.hands {
        Some(h) => h,
        None => HandJoints::resolve(source.skeleton())?,
    };
    if let Some(j) = hands.outside(source.skeleton()) {
        return Err(PlanError::BadJoint(j));
    }
    let count = source.clip_count();
    for (i, inp) in input.iter().enumerate() {
        let bad = |clip: usize| PlanError::UnknownClip {
            input: i,
            src: inp.src().clone(),
            clip,
            count,
        };
        match inp {
            PlanInput::Sign { clip, .. } if *clip >= count => return Err(bad(*clip)),
            PlanInput::Spell { letters, .. } => {
                if let Some(c) = letters.iter().flatten().find(|&&c| c >= count) {
                    return Err(bad(*c));
                }
            }
            _ => {}
        }
    }

    let mut p = Planner {
        source,
        hands,
        speed,
        sign_rate: speed.powf(SIGN_RATE_EXPONENT),
        items: Vec::new(),
        t: 0.0,
        last: None,
        early_pauses: Vec::new(),
        local: [Transform::IDENTITY; MAX_JOINTS],
        world: [Transform::IDENTITY; MAX_JOINTS],
    };
    let mut truncated = false;
    for (i, inp) in input.iter().enumerate() {
        // Keep one slot for the Skip that reports the rest.
        if p.items.len() + inp.max_items() > MAX_PLAN_ITEMS - 1 {
            let start = inp.src().start;
            let end = input.last().map_or(start, |l| l.src().end).max(start);
            let it = PlanItem::new(ItemKind::Skip, start..end, p.t);
            p.push(it);
            truncated = true;
            break;
        }
        match inp {
            PlanInput::Sign { clip, src, kind } => {
                let kind = match kind {
                    SignKind::Sign => ItemKind::Sign,
                    SignKind::Synonym => ItemKind::Synonym,
                };
                p.signed(kind, *clip, src.clone(), None, 0.0)?;
            }
            PlanInput::Spell { letters, src } => {
                if letters.is_empty() {
                    let it = PlanItem::new(ItemKind::Skip, src.clone(), p.t);
                    p.push(it);
                }
                let hold = options.letter_hold / speed;
                for (k, letter) in letters.iter().enumerate() {
                    let s = if k == 0 { src.clone() } else { p.here() };
                    match letter {
                        Some(c) => p.signed(ItemKind::Spell, *c, s, Some(i), hold)?,
                        None => {
                            let it = PlanItem::new(ItemKind::Skip, s, p.t);
                            p.push(it);
                        }
                    }
                }
            }
            PlanInput::Pause {
                long,
                question,
                src,
            } => {
                let mut it = PlanItem::new(ItemKind::Pause, src.clone(), p.t);
                let secs = if *long || *question {
                    options.pause_long
                } else {
                    options.pause_short
                };
                it.dur = secs / speed;
                it.question = *question;
                match p.last {
                    Some(a) => {
                        it.clip = Some(a.clip);
                        it.clip_from = a.time;
                        it.clip_to = a.time;
                    }
                    None => p.early_pauses.push(p.items.len()),
                }
                p.push(it);
            }
            PlanInput::Omit { src } => {
                let it = PlanItem::new(ItemKind::Omit, src.clone(), p.t);
                p.push(it);
            }
            PlanInput::Skip { src } => {
                let it = PlanItem::new(ItemKind::Skip, src.clone(), p.t);
                p.push(it);
            }
        }
    }
    let duration = p.t;
    Ok(Plan {
        items: p.items,
        duration,
        speed,
        truncated,
        nonmanual: Vec::new(),
        mouthing: Default::default(),
    })
}

#[cfg(test)]
mod tests;
