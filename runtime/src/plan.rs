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
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_zero_below_theta_and_growing_with_distance() {
        assert_eq!(transition_frames(0.0, MAX_TRANSITION_FRAMES), 0);
        assert_eq!(transition_frames(7.14, MAX_TRANSITION_FRAMES), 0);
        assert_eq!(transition_frames(f32::NAN, MAX_TRANSITION_FRAMES), 0);
        assert_eq!(transition_frames(7.15, MAX_TRANSITION_FRAMES), 1);
        assert_eq!(transition_frames(7.15 + 6.0, MAX_TRANSITION_FRAMES), 2);
        assert_eq!(transition_frames(7.15 + 6.1, MAX_TRANSITION_FRAMES), 3);
        let mut prev = 0;
        for d in 0..400 {
            let f = transition_frames(d as f32, MAX_TRANSITION_FRAMES);
            assert!(f >= prev && f <= MAX_TRANSITION_FRAMES);
            prev = f;
        }
        assert_eq!(prev, MAX_TRANSITION_FRAMES);
        assert_eq!(transition_frames(1e9, MAX_LETTER_TRANSITION_FRAMES), 5);
    }

    #[test]
    fn distance_weights_elbows_and_wrists() {
        let a = [Vec3::ZERO; 4];
        let mut b = a;
        b[0].x = 0.01; // left elbow 1 cm
        assert!((transition_distance_cm(&a, &b) - 0.67).abs() < 1e-5);
        b[3].y = 0.02; // right wrist 2 cm
        assert!((transition_distance_cm(&a, &b) - (0.67 + 0.66)).abs() < 1e-5);
    }
}

#[cfg(all(test, feature = "write"))]
mod archive_tests {
    use super::*;
    use crate::clip::rotation_angle;
    use crate::format::Archive;
    use crate::player::Player;
    use crate::testkit::{self, ArmFrame, TestClip};

    fn sign(clip: usize, src: Range<usize>) -> PlanInput {
        PlanInput::Sign {
            clip,
            src,
            kind: SignKind::Sign,
        }
    }

    /// The demo sentence: signs, a synonym, a comma, an omitted word, a spelled word with a
    /// missing letter, a question mark; src ranges contiguous with gaps filled by Skip.
    fn sentence(a: &Archive) -> Vec<PlanInput> {
        let c = |g: &str| a.find_clip(g).unwrap();
        vec![
            sign(c("大家"), 0..6),
            PlanInput::Sign {
                clip: c("好"),
                src: 6..9,
                kind: SignKind::Synonym,
            },
            PlanInput::Pause {
                long: false,
                question: false,
                src: 9..12,
            },
            sign(c("我"), 12..15),
            PlanInput::Omit { src: 15..18 },
            PlanInput::Skip { src: 18..19 },
            sign(c("学习"), 19..25),
            PlanInput::Spell {
                letters: vec![Some(c("A")), None, Some(c("B")), Some(c("A"))],
                src: 25..29,
            },
            PlanInput::Pause {
                long: true,
                question: true,
                src: 29..32,
            },
        ]
    }

    fn with_demo<R>(f: impl FnOnce(&Archive, &mut Player) -> R) -> R {
        let (_, bytes) = testkit::demo_archive();
        let a = Archive::open(&bytes).unwrap();
        let mut p = Player::new(&a, None).unwrap();
        f(&a, &mut p)
    }

    #[test]
    fn transition_frames_follow_end_start_distance() {
        let s = testkit::skeleton();
        let f = |u: f32, l: f32| ArmFrame {
            upper_l: u,
            lower_l: l,
            upper_r: u,
            lower_r: l,
        };
        let clips = [
            TestClip::new("a", testkit::ramp(f(0.0, 0.0), f(0.2, 0.3), 10)),
            TestClip::new("near", testkit::ramp(f(0.205, 0.31), f(0.0, 0.0), 10)),
            TestClip::new("mid", testkit::ramp(f(0.5, 0.6), f(0.0, 0.0), 10)),
            TestClip::new("far", testkit::ramp(f(1.2, 1.5), f(0.0, 0.0), 10)),
        ];
        let bytes = testkit::archive(&s, &clips);
        let a = Archive::open(&bytes).unwrap();
        let mut player = Player::new(&a, None).unwrap();
        let mut last = (0.0, 0);
        for (k, name) in ["near", "mid", "far"].iter().enumerate() {
            let input = [sign(0, 0..1), sign(a.find_clip(name).unwrap(), 1..2)];
            let p = plan(&mut player, &input, &PlanOptions::default()).unwrap();
            assert_eq!(p.items.len(), 3);
            let tr = &p.items[1];
            assert_eq!(tr.kind, ItemKind::Transition);
            assert!(tr.distance_cm > last.0, "{name}: D grows");
            if k == 0 {
                assert!(tr.distance_cm < TRANSITION_THETA_CM, "{}", tr.distance_cm);
                assert_eq!(tr.frames, 0);
                assert!(!tr.eased);
                assert!((tr.dur - 1.0 / TRANSITION_FPS).abs() < 1e-6);
            } else {
                assert!(tr.frames > last.1, "{name}: frames grow ({})", tr.frames);
                assert!(tr.eased);
                assert_eq!(
                    tr.frames,
                    transition_frames(tr.distance_cm, MAX_TRANSITION_FRAMES)
                );
                assert!((tr.dur - (tr.frames as f32 + 1.0) / TRANSITION_FPS).abs() < 1e-6);
            }
            last = (tr.distance_cm, tr.frames);
        }
    }

    /// Max per-step change of either wrist's world position when the plan is sampled at 240 Hz.
    fn max_wrist_step_cm(player: &mut Player, p: &Plan) -> f32 {
        let hands = HandJoints::resolve(player.skeleton()).unwrap();
        let steps = (p.duration * 240.0).ceil() as usize;
        let mut prev: Option<[Vec3; 4]> = None;
        let mut worst = 0.0f32;
        for k in 0..=steps {
            player.pose_at(p, k as f32 / 240.0).unwrap();
            let h = hands.positions(player.local_to_model());
            if let Some(q) = prev {
                worst = worst
                    .max((h[1] - q[1]).length() * 100.0)
                    .max((h[3] - q[3]).length() * 100.0);
            }
            prev = Some(h);
        }
        worst
    }

    /// Bound: no wrist moves more than 2 cm per 1/240 s (4.8 m/s) anywhere in the sentence at any
    /// speed, seams included, and not more than 1.25 cm (3 m/s) at speed ≤ 1. Without
    /// transitions the demo's 好 would jump about 50 cm in one step. (Measured: 0.98 cm at speed
    /// 1, in the eased middle of the long transition into 好.)
    #[test]
    fn no_pose_jump_at_seams() {
        with_demo(|a, player| {
            // Two one-letter words A A: between words the D rule alone, so a bare seam.
            let mut input = sentence(a);
            let letter_a = a.find_clip("A").unwrap();
            for src in [32..33, 33..34] {
                input.push(PlanInput::Spell {
                    letters: vec![Some(letter_a)],
                    src,
                });
            }
            for speed in [0.5, 1.0, 2.0] {
                let opts = PlanOptions {
                    speed,
                    ..PlanOptions::default()
                };
                let p = plan(player, &input, &opts).unwrap();
                let tr = |i: &&PlanItem| i.kind == ItemKind::Transition;
                assert!(
                    p.items.iter().filter(tr).any(|i| i.frames > 5),
                    "a long one"
                );
                assert!(
                    p.items.iter().filter(tr).any(|i| i.frames == 0),
                    "a bare seam"
                );
                let worst = max_wrist_step_cm(player, &p);
                eprintln!("speed {speed}: worst wrist step {worst:.3} cm per 1/240 s");
                assert!(worst <= 2.0, "speed {speed}: wrist step {worst} cm");
                if speed <= 1.0 {
                    assert!(worst <= 1.25, "speed {speed}: wrist step {worst} cm");
                }
            }
        });
    }

    #[test]
    fn transition_slerps_the_short_way() {
        let s = testkit::skeleton();
        let deg = |d: f32| d.to_radians();
        let f = |u: f32| ArmFrame {
            upper_l: u,
            lower_l: 0.0,
            upper_r: 0.0,
            lower_r: 0.0,
        };
        let clips = [
            TestClip::new("up", vec![f(deg(170.0)); 3]),
            TestClip::new("over", vec![f(deg(-170.0)); 3]),
        ];
        let bytes = testkit::archive(&s, &clips);
        let a = Archive::open(&bytes).unwrap();
        let mut player = Player::new(&a, None).unwrap();
        let p = plan(
            &mut player,
            &[sign(0, 0..1), sign(1, 1..2)],
            &PlanOptions::default(),
        )
        .unwrap();
        let tr = p.items[1].clone();
        assert_eq!(tr.kind, ItemKind::Transition);
        let j = s.find("UpperArm_L").unwrap();
        player.pose_at(&p, tr.start).unwrap();
        let q0 = player.local()[j].rotation;
        player.pose_at(&p, tr.end()).unwrap();
        let q1 = player.local()[j].rotation;
        assert!((rotation_angle(q0, q1) - deg(20.0)).abs() < 1e-3);
        for k in 0..=20 {
            player
                .pose_at(&p, tr.start + tr.dur * k as f32 / 20.0)
                .unwrap();
            let q = player.local()[j].rotation;
            let via = rotation_angle(q0, q) + rotation_angle(q, q1);
            assert!(
                via < deg(20.0) + 1e-3,
                "step {k}: went the long way ({via})"
            );
        }
    }

    #[test]
    fn clips_are_trimmed_to_their_useful_span() {
        with_demo(|a, player| {
            let c = a.find_clip("学习").unwrap();
            let p = plan(player, &[sign(c, 0..1)], &PlanOptions::default()).unwrap();
            let it = &p.items[0];
            assert_eq!(a.clips()[c].span, (5, 34));
            // The archive stores the frame time in whole microseconds.
            let ft = player.clip_frame_time(c).unwrap();
            assert!((ft - 1.0 / 30.0).abs() < 1e-6);
            assert_eq!(it.clip_from, 5.0 * ft);
            assert_eq!(it.clip_to, 34.0 * ft);
            assert!((it.dur - 29.0 * ft).abs() < 1e-6);
            assert!((p.duration - it.dur).abs() < 1e-6);
        });
    }

    #[test]
    fn speed_scales_signs_by_root_and_the_rest_linearly() {
        with_demo(|a, player| {
            let input: Vec<_> = sentence(a)
                .into_iter()
                .filter(|i| !matches!(i, PlanInput::Spell { .. }))
                .collect();
            let base = plan(player, &input, &PlanOptions::default()).unwrap();
            let (mut signs, mut other) = (0.0, 0.0);
            for it in &base.items {
                match it.kind {
                    ItemKind::Sign | ItemKind::Synonym => signs += it.dur,
                    _ => other += it.dur,
                }
            }
            assert!(signs > 0.0 && other > 0.0);
            for (asked, used) in [(0.5, 0.5), (1.5, 1.5), (2.0, 2.0), (9.0, 2.0), (0.1, 0.5)] {
                let opts = PlanOptions {
                    speed: asked,
                    ..PlanOptions::default()
                };
                let p = plan(player, &input, &opts).unwrap();
                assert_eq!(p.speed, used);
                let want = signs / f32::sqrt(used) + other / used;
                assert!(
                    (p.duration - want).abs() < 1e-4,
                    "{asked}: {} vs {want}",
                    p.duration
                );
            }
            let nan = PlanOptions {
                speed: f32::NAN,
                ..PlanOptions::default()
            };
            assert!(matches!(
                plan(player, &input, &nan),
                Err(PlanError::BadSpeed)
            ));
            let bad = PlanOptions {
                pause_long: -1.0,
                ..PlanOptions::default()
            };
            assert!(matches!(
                plan(player, &input, &bad),
                Err(PlanError::BadOption {
                    name: "pause_long",
                    ..
                })
            ));
        });
    }

    #[test]
    fn planning_is_deterministic() {
        let one = with_demo(|a, player| plan(player, &sentence(a), &PlanOptions::default()));
        let two = with_demo(|a, player| {
            // A warm cache and an unrelated plan in between change nothing.
            plan(player, &[sign(1, 0..1)], &PlanOptions::default()).unwrap();
            plan(player, &sentence(a), &PlanOptions::default())
        });
        assert_eq!(one.unwrap(), two.unwrap());
    }

    #[test]
    fn source_ranges_are_covered_in_order() {
        with_demo(|a, player| {
            let input = sentence(a);
            let p = plan(player, &input, &PlanOptions::default()).unwrap();
            let concat = |r: &mut dyn Iterator<Item = Range<usize>>| -> Vec<usize> {
                r.flat_map(|r| r.collect::<Vec<_>>()).collect()
            };
            let want = concat(&mut input.iter().map(|i| i.src().clone()));
            let got = concat(&mut p.items.iter().map(|i| i.src.clone()));
            assert_eq!(got, want);
            assert_eq!(want, (0..32).collect::<Vec<_>>());
            // Times are contiguous and ordered.
            let mut t = 0.0;
            for it in &p.items {
                assert_eq!(it.start, t);
                assert!(it.dur >= 0.0);
                t = it.end();
            }
            assert_eq!(t, p.duration);
            for k in [ItemKind::Omit, ItemKind::Skip] {
                assert!(p.items.iter().filter(|i| i.kind == k).all(|i| i.dur == 0.0));
            }
        });
    }

    #[test]
    fn pauses_hold_the_last_pose_for_their_length() {
        with_demo(|a, player| {
            let p = plan(player, &sentence(a), &PlanOptions::default()).unwrap();
            let pauses: Vec<_> = p
                .items
                .iter()
                .filter(|i| i.kind == ItemKind::Pause)
                .collect();
            assert_eq!(pauses.len(), 2);
            assert!((pauses[0].dur - 0.25).abs() < 1e-6 && !pauses[0].question);
            assert!((pauses[1].dur - 0.6).abs() < 1e-6 && pauses[1].question);
            let fast = plan(
                player,
                &sentence(a),
                &PlanOptions {
                    speed: 2.0,
                    ..PlanOptions::default()
                },
            )
            .unwrap();
            let fast_pause = fast
                .items
                .iter()
                .find(|i| i.kind == ItemKind::Pause)
                .unwrap();
            assert!((fast_pause.dur - 0.125).abs() < 1e-6);

            // The comma holds the end of 好.
            let k = p
                .items
                .iter()
                .position(|i| i.kind == ItemKind::Pause)
                .unwrap();
            let before = p.items[k - 1].clone();
            assert_eq!(before.kind, ItemKind::Synonym);
            player.pose_at(&p, before.end() - 1e-4).unwrap();
            let end: Vec<_> = player.local_to_model().to_vec();
            for u in [0.1, 0.5, 0.9] {
                player
                    .pose_at(&p, p.items[k].start + u * p.items[k].dur)
                    .unwrap();
                for (x, y) in end.iter().zip(player.local_to_model()) {
                    assert!((x.translation - y.translation).length() < 1e-3);
                }
            }
            // After the comma comes the transition into 我.
            assert_eq!(p.items[k + 1].kind, ItemKind::Transition);
        });
    }

    #[test]
    fn a_pause_before_any_sign_holds_the_first_pose() {
        with_demo(|a, player| {
            let c = a.find_clip("好").unwrap();
            let input = [
                PlanInput::Pause {
                    long: false,
                    question: false,
                    src: 0..1,
                },
                sign(c, 1..2),
            ];
            let p = plan(player, &input, &PlanOptions::default()).unwrap();
            assert_eq!(p.items[0].clip, Some(c));
            assert_eq!(p.items[0].clip_from, p.items[1].clip_from);
            assert_eq!(p.items.len(), 2, "no transition before the first sign");
            // With no sign at all a pause has no clip: the rest pose.
            let only = plan(player, &input[..1], &PlanOptions::default()).unwrap();
            assert_eq!(only.items[0].clip, None);
        });
    }

    #[test]
    fn letters_are_held_long_enough_to_read() {
        with_demo(|a, player| {
            let p = plan(player, &sentence(a), &PlanOptions::default()).unwrap();
            let letters: Vec<_> = p
                .items
                .iter()
                .filter(|i| i.kind == ItemKind::Spell)
                .collect();
            assert_eq!(letters.len(), 3);
            for l in &letters {
                assert!(l.dur >= 0.2 - 1e-6, "{}", l.dur);
                assert!(
                    l.play < l.dur,
                    "the letter clip is short: the rest is a hold"
                );
            }
            // The missing letter is a zero-time Skip between them.
            let first = p
                .items
                .iter()
                .position(|i| i.kind == ItemKind::Spell)
                .unwrap();
            assert_eq!(
                p.items[first].src,
                25..29,
                "the word's src goes to its first letter"
            );
            assert_eq!(p.items[first + 1].kind, ItemKind::Skip);
            assert_eq!(p.items[first + 1].dur, 0.0);
            // Transitions between letters of one word are short, but give the handshape time
            // to change.
            let mut between = 0;
            for w in p.items[first..].windows(2) {
                if w[1].kind == ItemKind::Spell && w[0].kind == ItemKind::Transition {
                    between += 1;
                    assert!(w[0].frames <= MAX_LETTER_TRANSITION_FRAMES);
                    assert!(w[0].frames >= MIN_LETTER_TRANSITION_FRAMES);
                    assert!(w[0].eased && w[0].dur <= 0.2 + 1e-6 && w[0].dur >= 0.16);
                }
            }
            assert!(between >= 1);
        });
    }

    #[test]
    fn long_messages_stop_at_the_budget_with_a_skip() {
        with_demo(|_, player| {
            let n = MAX_PLAN_ITEMS + 500;
            let input: Vec<_> = (0..n)
                .map(|i| {
                    if i % 2 == 0 {
                        sign(i % 4, i..i + 1)
                    } else {
                        PlanInput::Omit { src: i..i + 1 }
                    }
                })
                .collect();
            let p = plan(player, &input, &PlanOptions::default()).unwrap();
            assert!(p.truncated);
            assert!(p.items.len() <= MAX_PLAN_ITEMS);
            let last = p.items.last().unwrap();
            assert_eq!(last.kind, ItemKind::Skip);
            assert_eq!(last.src.end, n);
            let covered: usize = p.items.iter().map(|i| i.src.len()).sum();
            assert_eq!(covered, n);
            let short = plan(player, &input[..10], &PlanOptions::default()).unwrap();
            assert!(!short.truncated);
        });
    }

    #[test]
    fn unknown_clips_are_reported_with_their_source() {
        with_demo(|_, player| {
            let input = [
                sign(0, 0..3),
                PlanInput::Spell {
                    letters: vec![Some(99)],
                    src: 3..5,
                },
            ];
            match plan(player, &input, &PlanOptions::default()) {
                Err(PlanError::UnknownClip {
                    input: 1,
                    src,
                    clip: 99,
                    ..
                }) => assert_eq!(src, 3..5),
                other => panic!("{other:?}"),
            }
        });
    }
}
