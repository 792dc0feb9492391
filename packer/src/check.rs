//! `signpack check`: how an archive's signing looks, measured (issue #10).
//!
//! Per entry, over the frames of its useful span (what a sentence plays), front view:
//! - the [`posture`] measures of the arms: elbow rise (the figure, in shoulder widths) and
//!   upper-arm rise (in upper-arm lengths, independent of the body's proportions) — median over
//!   the dominant (right) arm, maximum over both — and the frames with an elbow above its shoulder;
//! - with the dictionary source (`--source`, which says where each hand should be and how it
//!   should be turned): at the start hold (the span's first frame) and the end hold (its last),
//!   the distance of each hand's contact point from its place (touch 0, near 4 cm, far 12 cm out
//!   from the body; at the end hold moved by the description's movement), and the angle between
//!   the hand's palm and finger directions and the described ones; whether a hand's palm (wrist,
//!   knuckles, palm centre: not a single finger) covers the eyes or the mouth at a hold;
//! - on the generator's rig (MakeHuman joint names): joint-limit violations ([`limits`]);
//! - the wrist's peak speed inside the sign.
//!
//! Over sentences (`--sentences FILE`, one message per line or one column of a TSV), planned and
//! played at 30 frames a second on the archive's own lexicon: frames with an elbow above the
//! shoulder, the wrist's speed and jerk at the planner's seams (transitions) against inside signs,
//! seconds of signing per Han character, and seconds per spelled letter (a letter with the
//! transition into it from the previous letter of its word).
//!
//! Real signers (`--real-pose FILE|DIR`, MediaPipe `.pose` files read by
//! [`crate::import::pose`]): the same arm measures on their landmarks, pixels, y down.
//!
//! [`Check::targets`] are the bounds issue #10 sets, each with its value; a test holds them on
//! the default archive.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{DQuat, DVec3};
use serde::Serialize;
use signrt::format::Archive;
use signrt::lexicon::Lexicon;
use signrt::plan::{HandJoints, ItemKind, PlanOptions};
use signrt::player::Player;
use signrt::text::plan_text;
use signrt::{Skeleton, Transform, MAX_JOINTS};

use crate::dictionary::Dictionary;
use crate::generate::body::{palm_points, Body, FaceFeature};
use crate::generate::description::{on_other_hand, Contact, HandSpec, SignDescription};
use crate::generate::hand_plan::{path_offset, HAND_HALF_THICKNESS_M};
use crate::generate::limits::limited_joints;
use crate::generate::motion::orientation_error;
use crate::generate::{Rig, Side};
use crate::import::pose::{mediapipe, PoseFile};
use crate::posture::{elbow_rise, quantile, shoulder_width, upper_arm_rise};

/// Frames per second at which sentences are played for the sentence figures.
pub const SENTENCE_FPS: f32 = 30.0;
/// A joint counts as past its limit beyond this many degrees: the archive's clips are decoded
/// within the codec's tolerance (1 mm on virtual vertices 3 cm out, up to 1.9° of a joint's
/// turn), so a generated pose on its limit may decode a little past it.
pub const LIMIT_TOLERANCE_DEG: f64 = 2.0;
/// Real signers' upper-arm length in shoulder widths (MediaPipe's shoulder points), the median
/// over the signing samples of `../shared/data/pose` (`dummy-lexicon/*.pose`, `mediapipe.pose`,
/// `mediapipe_long.pose`, `viewer-example.pose`; `signpack check --real-pose` prints it): the
/// issue's elbow-rise bounds were set beside real signers' figures, so divided by this they are
/// the same bounds in upper-arm lengths, which any body can be held to.
pub const REAL_UPPER_ARM_PER_SHOULDER_WIDTH: f64 = 0.99;
/// Where a contact point counts as at its place, metres.
pub const CONTACT_TOLERANCE_M: f64 = 0.02;

#[derive(Clone, Debug, Default)]
pub struct CheckOptions {
    /// The dictionary the archive was built from: places and orientations of the descriptions.
    pub source: Option<PathBuf>,
    /// Text corpora to plan and play, one message per line.
    pub sentences: Vec<PathBuf>,
    /// Take this column (1-based, tab-separated) of each line; `None`: the whole line.
    pub column: Option<usize>,
    /// Skip each corpus' first line (a header).
    pub header: bool,
    /// Plan at most this many messages of each corpus (evenly spread over it).
    pub max_sentences: Option<usize>,
    /// MediaPipe `.pose` files, or folders of them, of real signers.
    pub real_pose: Vec<PathBuf>,
    /// The national CSL dictionary (SQLite): every entry of `source` compared with the sign it
    /// cites ([`crate::check_reference`]).
    pub reference: Option<PathBuf>,
}

#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    #[error(transparent)]
    Archive(#[from] signrt::format::ArchiveError),
    #[error(transparent)]
    Dictionary(#[from] crate::dictionary::DictionaryError),
    #[error(transparent)]
    Plan(#[from] signrt::plan::PlanError),
    #[error(transparent)]
    Player(#[from] signrt::player::PlayerError),
    #[error(transparent)]
    Text(#[from] signrt::text::TextError),
    #[error(transparent)]
    Pose(#[from] crate::import::pose::PoseError),
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("the archive's skeleton has no {0}: the check needs both arms")]
    Skeleton(String),
    #[error("--sentences needs the archive's lexicon, and it has none")]
    NoLexicon,
    #[error("{0}")]
    Lexicon(String),
    #[error(transparent)]
    Reference(#[from] crate::reference::ReferenceError),
    #[error(
        "--reference compares the dictionary's descriptions with the reference: it needs --source"
    )]
    ReferenceWithoutSource,
}

/// What kind of entry: the manual alphabet and digits, or a word.
#[derive(Serialize, Clone, Copy, Debug, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum EntryKind {
    Letter,
    Digit,
    Word,
}

impl EntryKind {
    pub fn of(gloss: &str) -> EntryKind {
        if !gloss.is_empty() && gloss.chars().all(|c| c.is_ascii_uppercase()) {
            EntryKind::Letter
        } else if !gloss.is_empty() && gloss.chars().all(|c| c.is_ascii_digit()) {
            EntryKind::Digit
        } else {
            EntryKind::Word
        }
    }
}

/// One hand at one hold.
#[derive(Serialize, Clone, Debug)]
pub struct HoldCheck {
    /// `start` or `end`.
    pub hold: &'static str,
    /// Which part of a sign in parts (0 for the first, and for a one-part sign).
    pub part: usize,
    pub side: &'static str,
    pub place: String,
    /// The contact point's distance from its place; `None` for a dominant hand placed against
    /// the other hand (`other-hand`), which the generator puts on the other hand's surface.
    pub contact_cm: Option<f64>,
    pub orientation_deg: f64,
}

#[derive(Serialize, Clone, Debug)]
pub struct EntryCheck {
    pub word: String,
    pub kind: EntryKind,
    /// The dominant hand's place, when the source is known.
    pub place: Option<String>,
    pub frames: usize,
    pub elbow_rise_median: f64,
    pub elbow_rise_max: f64,
    pub upper_arm_rise_median: f64,
    pub upper_arm_rise_max: f64,
    /// Frames with either elbow above its shoulder.
    pub frames_elbow_above_shoulder: usize,
    pub holds: Vec<HoldCheck>,
    /// Frames × joints past an anatomical limit by more than [`LIMIT_TOLERANCE_DEG`], and the
    /// worst excess in degrees; `None` off the generator's rig.
    pub limit_violations: Option<usize>,
    pub worst_limit_excess_deg: Option<f64>,
    /// Whether a hand covers the eyes / the mouth at a hold.
    pub covers_eyes: bool,
    pub covers_mouth: bool,
    pub wrist_speed_max_mps: f64,
}

impl EntryCheck {
    /// The largest contact distance over the measured hands and both holds.
    pub fn worst_contact_cm(&self) -> Option<f64> {
        self.holds
            .iter()
            .filter_map(|h| h.contact_cm)
            .fold(None, |a, b| Some(a.map_or(b, |a: f64| a.max(b))))
    }

    /// The worse hand's orientation error at one hold (of any part).
    pub fn orientation_at(&self, hold: &str) -> Option<f64> {
        self.holds
            .iter()
            .filter(|h| h.hold == hold)
            .map(|h| h.orientation_deg)
            .fold(None, |a, b| Some(a.map_or(b, |a: f64| a.max(b))))
    }

    /// The worse hand's orientation error at one hold of each part: a sign in parts has a start
    /// and an end hold in each, each a sample of how the hands are turned.
    pub fn orientation_by_part(&self, hold: &str) -> Vec<f64> {
        let parts = self.holds.iter().map(|h| h.part + 1).max().unwrap_or(0);
        (0..parts)
            .filter_map(|k| {
                self.holds
                    .iter()
                    .filter(|h| h.hold == hold && h.part == k)
                    .map(|h| h.orientation_deg)
                    .fold(None, |a, b| Some(a.map_or(b, |a: f64| a.max(b))))
            })
            .collect()
    }
}

/// Totals over a group of entries.
#[derive(Serialize, Clone, Debug)]
pub struct GroupCheck {
    pub group: &'static str,
    pub entries: usize,
    pub elbow_rise_median: f64,
    pub elbow_rise_max: f64,
    pub upper_arm_rise_median: f64,
    pub upper_arm_rise_max: f64,
    pub entries_elbow_above_shoulder: usize,
    /// Those entries' words.
    pub above_shoulder: Vec<String>,
    pub frames: usize,
    pub frames_elbow_above_shoulder: usize,
}

/// The whole archive's hold and joint figures.
#[derive(Serialize, Clone, Debug)]
pub struct HoldTotals {
    /// Entries with at least one measured contact.
    pub entries_measured: usize,
    /// Of those, entries whose every measured contact is within [`CONTACT_TOLERANCE_M`].
    pub entries_contact_within_2cm: usize,
    pub contact_cm_median: f64,
    pub contact_cm_p90: f64,
    pub contact_cm_max: f64,
    pub orientation_start_median_deg: f64,
    pub orientation_start_p90_deg: f64,
    pub orientation_end_median_deg: f64,
    pub orientation_end_p90_deg: f64,
    pub orientation_max_deg: f64,
    /// Entries covering the eyes / the mouth at a hold whose place is not there.
    pub covers_eyes_elsewhere: Vec<String>,
    pub covers_mouth_elsewhere: Vec<String>,
    pub limit_violations: Option<usize>,
}

/// Sentences of one corpus, planned and played.
#[derive(Serialize, Clone, Debug)]
pub struct SentenceCheck {
    pub corpus: String,
    pub messages: usize,
    pub han_characters: usize,
    pub seconds: f64,
    /// `seconds / han_characters`; `None` unless at least half the text's characters (spaces
    /// aside) are Han.
    pub seconds_per_han: Option<f64>,
    /// Share of the signing time spent on fingerspelled letters and the transitions between them.
    pub spelling_share: f64,
    /// Of the Han characters, the shares signed (a sign or a synonym's), fingerspelled, and
    /// omitted (function words), by the items the planner made of them (`signrt plan --json`'s
    /// items, each character counted in the item whose source holds it).
    pub han_signed_share: f64,
    pub han_spelled_share: f64,
    pub han_omitted_share: f64,
    pub frames: usize,
    pub frames_elbow_above_shoulder: usize,
    pub upper_arm_rise_median: f64,
    /// Wrist speed (m/s) and jerk (m/s³), 95th percentile and maximum, in transitions (the
    /// planner's seams) and inside signs and letters.
    pub seam_wrist_speed_p95: f64,
    pub seam_wrist_speed_max: f64,
    pub sign_wrist_speed_p95: f64,
    pub sign_wrist_speed_max: f64,
    pub seam_wrist_jerk_p95: f64,
    pub sign_wrist_jerk_p95: f64,
    /// Letters following a letter of their word: the letter with the transition into it.
    pub letters_measured: usize,
    pub letter_seconds_median: Option<f64>,
    pub letter_seconds_mean: Option<f64>,
    pub letter_seconds_max: Option<f64>,
    /// The shortest time a letter's handshape is shown (its item, without the transitions).
    pub letter_hold_min_s: Option<f64>,
    /// Elbow travel between consecutive letters of a word, centimetres (both arms summed).
    pub letter_elbow_travel_cm_median: Option<f64>,
}

/// One real signer's file.
#[derive(Serialize, Clone, Debug)]
pub struct RealCheck {
    pub file: String,
    pub frames: usize,
    /// The arm whose wrist is higher on median (the signing arm).
    pub dominant: &'static str,
    pub elbow_rise_median: f64,
    pub upper_arm_rise_median: f64,
    pub frames_elbow_above_shoulder: usize,
    /// Upper-arm length in shoulder widths (95th percentile of its length in the picture).
    pub upper_arm_per_shoulder_width: f64,
}

/// All real signers' files together (frames pooled).
#[derive(Serialize, Clone, Debug)]
pub struct RealTotals {
    pub files: usize,
    pub frames: usize,
    pub elbow_rise_median: f64,
    pub upper_arm_rise_median: f64,
    pub frames_elbow_above_shoulder: usize,
    pub upper_arm_per_shoulder_width_median: f64,
}

/// One bound of issue #10 and where the archive stands.
#[derive(Serialize, Clone, Debug)]
pub struct Target {
    pub name: String,
    pub value: f64,
    /// `<=` or `>=`.
    pub relation: &'static str,
    pub bound: f64,
    pub met: bool,
}

#[derive(Serialize, Clone, Debug)]
pub struct Check {
    pub entries: Vec<EntryCheck>,
    pub groups: Vec<GroupCheck>,
    pub holds: Option<HoldTotals>,
    pub sentences: Vec<SentenceCheck>,
    pub real_signers: Vec<RealCheck>,
    pub real_total: Option<RealTotals>,
    /// Upper-arm length in shoulder widths on the archive's skeleton: a hanging elbow's rise.
    pub upper_arm_per_shoulder_width: f64,
    pub clip_bytes_per_word: f64,
    /// With `--reference`: the entries against the national dictionary.
    pub reference: Option<crate::check_reference::ReferenceCheck>,
    pub targets: Vec<Target>,
}

/// Joints the arm measures need, found by the usual names (the planner's).
#[derive(Clone, Copy, Debug)]
struct Arms {
    hands: HandJoints,
    /// `[left, right]` upper-arm joints (the elbows' parents).
    shoulders: [usize; 2],
    width: f64,
    upper_arm: f64,
}

impl Arms {
    fn new(skeleton: &Skeleton) -> Result<Arms, CheckError> {
        let hands =
            HandJoints::resolve(skeleton).map_err(|e| CheckError::Skeleton(e.to_string()))?;
        let parent = |j: usize, what: &str| {
            skeleton
                .parent(j)
                .ok_or_else(|| CheckError::Skeleton(format!("parent of the {what}")))
        };
        let shoulders = [
            parent(hands.elbow_l, "left elbow")?,
            parent(hands.elbow_r, "right elbow")?,
        ];
        let mut world = vec![Transform::IDENTITY; skeleton.len()];
        skeleton.rest_world(&mut world);
        let p = |j: usize| world[j].translation.as_dvec3();
        Ok(Arms {
            hands,
            shoulders,
            width: shoulder_width(p(shoulders[0]), p(shoulders[1])),
            upper_arm: p(shoulders[1]).distance(p(hands.elbow_r)),
        })
    }

    /// `[left, right]` (shoulder, elbow, wrist) world positions.
    fn joints(&self, world: &[Transform]) -> [(DVec3, DVec3, DVec3); 2] {
        let p = |j: usize| world[j].translation.as_dvec3();
        let h = &self.hands;
        [
            (p(self.shoulders[0]), p(h.elbow_l), p(h.wrist_l)),
            (p(self.shoulders[1]), p(h.elbow_r), p(h.wrist_r)),
        ]
    }
}

/// The description of each gloss whose motion is the described one (generated, or edited in its
/// handshape only, which moves no hand).
fn descriptions(path: &Path) -> Result<HashMap<String, SignDescription>, CheckError> {
    Ok(Dictionary::load(path)?
        .entries
        .into_iter()
        .filter(|e| {
            e.edits
                .iter()
                .all(|x| x.location.is_none() && x.orientation.is_none())
        })
        .filter_map(|e| e.generated.map(|d| (e.gloss, d)))
        .collect())
}

/// The point of the hand on `side` that an `other-…` place names
/// ([`crate::generate::description::OTHER_HAND_POINTS`]), on the bone line, in the world pose
/// `world`: the points the generator puts a dominant hand against.
pub fn other_hand_point(
    rig: &Rig,
    world: &crate::generate::World,
    side: Side,
    place: &str,
) -> Option<DVec3> {
    let arm = rig.arm(side);
    let joint = |f: usize, k: usize| world[arm.fingers[f][k]].1;
    Some(match place {
        "other-palm" | "other-back" => rig.palm_centre(world, side),
        "other-fingers" => joint(2, 1),
        "other-tips" => rig.tip_in(world, side, 2),
        "other-thumb" => 0.5 * (joint(0, 1) + rig.tip_in(world, side, 0)),
        "other-index" => joint(1, 1),
        "other-wrist" => world[arm.hand].1,
        _ => return None,
    })
}

fn contact_point(rig: &Rig, world: &crate::generate::World, side: Side, c: Contact) -> DVec3 {
    match c {
        Contact::Palm => rig.palm_centre(world, side),
        Contact::Tip(f) => rig.tip_in(world, side, f),
        Contact::Wrist => world[rig.arm(side).hand].1,
    }
}

/// The measures of one entry.
struct EntryContext<'a> {
    skeleton: &'a Skeleton,
    arms: Arms,
    rig: Option<&'a Rig>,
    body: Option<&'a Body>,
    limits: Option<[Vec<crate::generate::limits::LimitedJoint>; 2]>,
}

fn check_entry(
    archive: &Archive,
    index: usize,
    ctx: &EntryContext,
    description: Option<&SignDescription>,
    part_spans: Option<&[(usize, usize)]>,
) -> Result<EntryCheck, CheckError> {
    let info = &archive.clips()[index];
    let clip = archive.decode_clip(index)?;
    let (first, last) = (info.span.0 as usize, info.span.1 as usize);
    let mut local = vec![Transform::IDENTITY; ctx.skeleton.len()];
    let mut world = vec![Transform::IDENTITY; ctx.skeleton.len()];
    let (mut rise_r, mut ua_r) = (Vec::new(), Vec::new());
    let (mut rise_max, mut ua_max) = (f64::MIN, f64::MIN);
    let mut above = 0;
    let mut wrists: Vec<[DVec3; 2]> = Vec::new();
    let mut frames_f64: Vec<Vec<DQuat>> = Vec::new();
    for f in first..=last {
        clip.sample_frame(f as f32, &mut local);
        ctx.skeleton.local_to_world(&local, &mut world);
        let arms = ctx.arms.joints(&world);
        let mut up = false;
        for (k, &(s, e, _)) in arms.iter().enumerate() {
            let r = elbow_rise(s, e, ctx.arms.width);
            let u = upper_arm_rise(s, e);
            rise_max = rise_max.max(r);
            ua_max = ua_max.max(u);
            up |= e.y > s.y;
            if k == 1 {
                rise_r.push(r);
                ua_r.push(u);
            }
        }
        above += up as usize;
        wrists.push([arms[0].2, arms[1].2]);
        if ctx.rig.is_some() {
            frames_f64.push(
                local
                    .iter()
                    .map(|t| t.rotation.as_dquat().normalize())
                    .collect(),
            );
        }
    }
    let dt = clip.frame_time() as f64;
    let wrist_speed_max_mps = wrists
        .windows(2)
        .flat_map(|w| [w[1][0].distance(w[0][0]), w[1][1].distance(w[0][1])])
        .fold(0.0, f64::max)
        / dt.max(1e-9);

    let (mut limit_violations, mut worst_limit_excess_deg) = (None, None);
    if let (Some(rig), Some(limits)) = (ctx.rig, &ctx.limits) {
        let (mut n, mut worst) = (0usize, 0.0f64);
        for frame in &frames_f64 {
            for js in limits {
                for j in js {
                    let m = j.measure(rig, frame[j.joint]);
                    let l = &j.limits;
                    let past = |v: f64, r: crate::generate::limits::Range| (r.lo - v).max(v - r.hi);
                    let over = past(m.flexion, l.flexion)
                        .max(past(m.deviation, l.deviation))
                        .max(past(m.twist, l.twist));
                    if over > LIMIT_TOLERANCE_DEG {
                        n += 1;
                        worst = worst.max(over);
                    }
                }
            }
        }
        limit_violations = Some(n);
        worst_limit_excess_deg = Some(worst);
    }

    let mut holds = Vec::new();
    let (mut covers_eyes, mut covers_mouth) = (false, false);
    if let (Some(rig), Some(body), Some(sign)) = (ctx.rig, ctx.body, description) {
        // Each part's holds: its span's first and last frames (one part: the clip's ends).
        let spans = match part_spans {
            Some(s) if s.len() == sign.part_count() => s.to_vec(),
            _ => vec![(first, last)],
        };
        for (k, (part, &(part_first, part_last))) in
            sign.parts().into_iter().zip(&spans).enumerate()
        {
            // A base hand (the one the dominant hand acts on) is held where the generator holds
            // it for the dominant hand, not at its own described place: only the hand to hand
            // contact is measured.
            let dominant_on_base = std::iter::once(&part.dominant.location)
                .chain(&part.dominant.end_location)
                .any(|l| on_other_hand(&l.place));
            let mut hands: Vec<(Side, &HandSpec)> = vec![(Side::Right, &part.dominant)];
            if let Some(nd) = &part.nondominant {
                hands.push((Side::Left, nd));
            }
            for (hold, frame) in [("start", part_first - first), ("end", part_last - first)] {
                let frame = frame.min(frames_f64.len() - 1);
                let w = rig.fk(&frames_f64[frame]);
                for &(side, spec) in &hands {
                    let at_end = hold == "end";
                    let location = match (&spec.end_location, at_end) {
                        (Some(end), true) => end,
                        _ => &spec.location,
                    };
                    let place = &location.place;
                    let p = contact_point(rig, &w, side, spec.contact);
                    let contact_cm = if side == Side::Left && dominant_on_base {
                        None
                    } else if on_other_hand(place) {
                        // Hand to hand: the contact point the description's distance off the
                        // base hand's skin (both hands' skin a hand's half thickness from the
                        // bone line), wherever the base is now.
                        // At the end hold of a movement on the base (a tap, a stroke) the hand
                        // is where its path took it from there.
                        let moved = if at_end && spec.end_location.is_none() {
                            path_offset(spec, 1.0)
                        } else {
                            DVec3::ZERO
                        };
                        other_hand_point(rig, &w, Side::Left, place).map(|q| {
                            let want = 2.0 * HAND_HALF_THICKNESS_M + location.distance.offset();
                            ((p - moved).distance(q) - want).abs() * 100.0
                        })
                    } else {
                        let against_other = side == Side::Right && place == "other-hand";
                        match body.place_for_hand(place, side, spec.direction) {
                            Some((base, out)) if !against_other => {
                                let mut target = base + out * location.distance.offset();
                                if at_end && spec.end_location.is_none() {
                                    target += path_offset(spec, 1.0);
                                }
                                Some(p.distance(target) * 100.0)
                            }
                            _ => None,
                        }
                    };
                    let oriented = match (spec.end_orientation, at_end) {
                        (Some((palm, direction)), true) => HandSpec {
                            palm,
                            direction,
                            ..spec.clone()
                        },
                        _ => spec.clone(),
                    };
                    holds.push(HoldCheck {
                        hold,
                        part: k,
                        side: if side == Side::Right { "right" } else { "left" },
                        place: place.clone(),
                        contact_cm,
                        orientation_deg: orientation_error(
                            rig,
                            &frames_f64[frame],
                            side,
                            &oriented,
                        ),
                    });
                    for p in palm_points(rig, &w, side) {
                        match body.face_feature(p) {
                            Some(FaceFeature::Eyes) => covers_eyes = true,
                            Some(FaceFeature::Mouth) => covers_mouth = true,
                            None => {}
                        }
                    }
                }
            }
        }
    }
    Ok(EntryCheck {
        word: info.gloss.clone(),
        kind: EntryKind::of(&info.gloss),
        place: description.map(|d| d.dominant.location.place.clone()),
        frames: last + 1 - first,
        elbow_rise_median: quantile(&rise_r, 0.5),
        elbow_rise_max: rise_max,
        upper_arm_rise_median: quantile(&ua_r, 0.5),
        upper_arm_rise_max: ua_max,
        frames_elbow_above_shoulder: above,
        holds,
        limit_violations,
        worst_limit_excess_deg,
        covers_eyes,
        covers_mouth,
        wrist_speed_max_mps,
    })
}

/// Places at or above the eyes, where a signer's elbow may have to rise.
pub const HIGH_PLACES: [&str; 4] = ["head-top", "forehead", "eyes", "ear"];

fn group(name: &'static str, entries: &[&EntryCheck], medians: (&[f64], &[f64])) -> GroupCheck {
    let above: Vec<String> = entries
        .iter()
        .filter(|e| e.frames_elbow_above_shoulder > 0)
        .map(|e| e.word.clone())
        .collect();
    GroupCheck {
        group: name,
        entries: entries.len(),
        elbow_rise_median: quantile(medians.0, 0.5),
        elbow_rise_max: entries
            .iter()
            .map(|e| e.elbow_rise_max)
            .fold(f64::MIN, f64::max),
        upper_arm_rise_median: quantile(medians.1, 0.5),
        upper_arm_rise_max: entries
            .iter()
            .map(|e| e.upper_arm_rise_max)
            .fold(f64::MIN, f64::max),
        entries_elbow_above_shoulder: above.len(),
        above_shoulder: above,
        frames: entries.iter().map(|e| e.frames).sum(),
        frames_elbow_above_shoulder: entries.iter().map(|e| e.frames_elbow_above_shoulder).sum(),
    }
}

/// Reads a corpus: one message per line (its `column`, 1-based, when given), without a leading
/// byte-order mark or empty messages.
pub fn read_corpus(
    path: &Path,
    column: Option<usize>,
    header: bool,
) -> Result<Vec<String>, CheckError> {
    let text = std::fs::read_to_string(path).map_err(|source| CheckError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    Ok(text
        .lines()
        .skip(header as usize)
        .filter_map(|l| match column {
            Some(c) => l.split('\t').nth(c.saturating_sub(1)),
            None => Some(l),
        })
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(str::to_string)
        .collect())
}

fn is_han(c: char) -> bool {
    matches!(c, '\u{4e00}'..='\u{9fff}' | '\u{3400}'..='\u{4dbf}' | '\u{f900}'..='\u{faff}')
}

/// Plans and plays `messages` at speed 1.
fn check_sentences(
    archive: &Archive,
    arms: &Arms,
    corpus: String,
    messages: &[String],
) -> Result<SentenceCheck, CheckError> {
    let lexicon_bytes = archive.lexicon_bytes().ok_or(CheckError::NoLexicon)?;
    let lexicon = Lexicon::parse(lexicon_bytes).map_err(|e| CheckError::Lexicon(e.to_string()))?;
    let mut player = Player::new(archive, None)?;
    let options = PlanOptions::default();
    let dt = 1.0 / SENTENCE_FPS as f64;
    let (mut seconds, mut spelling, mut han, mut chars) = (0.0f64, 0.0f64, 0usize, 0usize);
    let (mut han_signed, mut han_spelled, mut han_omitted) = (0usize, 0usize, 0usize);
    let (mut frames, mut above) = (0usize, 0usize);
    let mut ua = Vec::new();
    let (mut seam_speed, mut sign_speed, mut seam_jerk, mut sign_jerk) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut letter_s, mut letter_hold, mut letter_travel) = (Vec::new(), Vec::new(), Vec::new());
    let mut world = [Transform::IDENTITY; MAX_JOINTS];
    for m in messages {
        han += m.chars().filter(|&c| is_han(c)).count();
        chars += m.chars().filter(|c| !c.is_whitespace()).count();
        let tp = plan_text(&mut player, &lexicon, archive, m, &options)?;
        let plan = &tp.plan;
        seconds += plan.duration as f64;
        for it in &plan.items {
            let n = m
                .get(it.src.clone())
                .map_or(0, |t| t.chars().filter(|&c| is_han(c)).count());
            match it.kind {
                ItemKind::Sign | ItemKind::Synonym => han_signed += n,
                ItemKind::Spell => han_spelled += n,
                ItemKind::Omit => han_omitted += n,
                _ => {}
            }
        }
        // Letters, and the transitions between letters of one word.
        let items = &plan.items;
        let signed = |i: usize| items[i].dur > 0.0;
        for (i, it) in items.iter().enumerate() {
            if it.kind != ItemKind::Spell {
                continue;
            }
            spelling += it.dur as f64;
            letter_hold.push(it.dur as f64);
            // A continuation letter has an empty src; before it a transition, and before that
            // (skipping zero-time items) a letter.
            let Some(t) = (0..i).rev().find(|&k| signed(k)) else {
                continue;
            };
            let before = (0..t).rev().find(|&k| signed(k));
            if items[t].kind == ItemKind::Transition
                && it.src.is_empty()
                && before.is_some_and(|b| items[b].kind == ItemKind::Spell)
            {
                spelling += items[t].dur as f64;
                letter_s.push((items[t].dur + it.dur) as f64);
                let at = |player: &mut Player, time: f32| -> Result<[DVec3; 2], CheckError> {
                    player.pose_at(plan, time)?;
                    let j = arms.joints(player.local_to_model());
                    Ok([j[0].1, j[1].1])
                };
                let a = at(&mut player, items[t].start)?;
                let b = at(&mut player, items[t].end())?;
                letter_travel.push((a[0].distance(b[0]) + a[1].distance(b[1])) * 100.0);
            }
        }
        // Frames at 30 per second.
        let n = (plan.duration as f64 / dt).ceil() as usize;
        // Each sample's wrist and the item playing; a step between two samples is at a seam
        // when a transition plays anywhere between them (a one-frame seam can fall between
        // two samples).
        let mut wrists: Vec<(DVec3, usize)> = Vec::with_capacity(n);
        for k in 0..n {
            let t = (k as f64 * dt) as f32;
            player.pose_at(plan, t)?;
            let model = player.local_to_model();
            world[..model.len()].copy_from_slice(model);
            let j = arms.joints(&world);
            frames += 1;
            if j.iter().any(|&(s, e, _)| e.y > s.y) {
                above += 1;
            }
            ua.push(upper_arm_rise(j[1].0, j[1].1));
            let item = plan
                .item_at(t)
                .unwrap_or(plan.items.len().saturating_sub(1));
            wrists.push((j[1].2, item));
        }
        let seam = |from: usize, to: usize| {
            let (a, b) = (wrists[from].1, wrists[to].1);
            plan.items[a.min(b)..=a.max(b)]
                .iter()
                .any(|it| it.kind == ItemKind::Transition)
        };
        for k in 1..wrists.len() {
            let v = wrists[k].0.distance(wrists[k - 1].0) / dt;
            if seam(k - 1, k) {
                seam_speed.push(v);
            } else {
                sign_speed.push(v);
            }
        }
        for k in 3..wrists.len() {
            let p = |i: usize| wrists[i].0;
            let jerk = ((p(k) - p(k - 3)) - 3.0 * (p(k - 1) - p(k - 2))).length() / (dt * dt * dt);
            if seam(k - 3, k) {
                seam_jerk.push(jerk);
            } else {
                sign_jerk.push(jerk);
            }
        }
    }
    let opt = |v: &[f64], q: f64| (!v.is_empty()).then(|| quantile(v, q));
    Ok(SentenceCheck {
        corpus,
        messages: messages.len(),
        han_characters: han,
        seconds,
        seconds_per_han: (han > 0 && 2 * han >= chars).then(|| seconds / han as f64),
        spelling_share: spelling / seconds.max(1e-9),
        han_signed_share: han_signed as f64 / han.max(1) as f64,
        han_spelled_share: han_spelled as f64 / han.max(1) as f64,
        han_omitted_share: han_omitted as f64 / han.max(1) as f64,
        frames,
        frames_elbow_above_shoulder: above,
        upper_arm_rise_median: quantile(&ua, 0.5),
        seam_wrist_speed_p95: quantile(&seam_speed, 0.95),
        seam_wrist_speed_max: quantile(&seam_speed, 1.0),
        sign_wrist_speed_p95: quantile(&sign_speed, 0.95),
        sign_wrist_speed_max: quantile(&sign_speed, 1.0),
        seam_wrist_jerk_p95: quantile(&seam_jerk, 0.95),
        sign_wrist_jerk_p95: quantile(&sign_jerk, 0.95),
        letters_measured: letter_s.len(),
        letter_seconds_median: opt(&letter_s, 0.5),
        letter_seconds_mean: (!letter_s.is_empty())
            .then(|| letter_s.iter().sum::<f64>() / letter_s.len() as f64),
        letter_seconds_max: opt(&letter_s, 1.0),
        letter_hold_min_s: opt(&letter_hold, 0.0),
        letter_elbow_travel_cm_median: opt(&letter_travel, 0.5),
    })
}

/// The `.pose` files named, folders searched (recursively), sorted.
fn pose_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, CheckError> {
    fn walk(p: &Path, out: &mut Vec<PathBuf>) -> Result<(), CheckError> {
        let io = |source| CheckError::Io {
            path: p.display().to_string(),
            source,
        };
        if p.is_dir() {
            let mut entries: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(io)?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .collect();
            entries.sort();
            for e in entries {
                if e.is_dir() || e.extension().is_some_and(|x| x == "pose") {
                    walk(&e, out)?;
                }
            }
        } else {
            out.push(p.to_path_buf());
        }
        Ok(())
    }
    let mut out = Vec::new();
    for p in paths {
        walk(p, &mut out)?;
    }
    Ok(out)
}

/// One real signer's file measured: its summary, each frame's `(elbow rise, upper-arm rise)` of
/// the signing arm, and the frames with an elbow above the shoulder.
struct RealSigner {
    summary: RealCheck,
    frames: Vec<(f64, f64)>,
    above: usize,
}

/// `None` for a file without MediaPipe's body points.
fn real_signer(path: &Path) -> Result<Option<RealSigner>, CheckError> {
    let pose = PoseFile::read(path)?;
    let Some(ix) = pose.point_indices(mediapipe::BODY, mediapipe::ARM_POINTS) else {
        return Ok(None);
    };
    // Pixels, y down → y up.
    let at = |fr: &[crate::import::pose::Landmark], i: usize| {
        DVec3::new(fr[i].x as f64, -(fr[i].y as f64), 0.0)
    };
    let frames: Vec<[DVec3; 6]> = pose
        .frames
        .iter()
        .filter(|fr| ix.iter().all(|&i| fr[i].present()))
        .map(|fr| std::array::from_fn(|k| at(fr, ix[k])))
        .collect();
    if frames.is_empty() {
        return Ok(None);
    }
    // The signing arm: the wrist higher on median.
    let wrist_h = |k: usize| {
        quantile(
            &frames
                .iter()
                .map(|f| f[4 + k].y - f[k].y)
                .collect::<Vec<_>>(),
            0.5,
        )
    };
    let d = if wrist_h(1) >= wrist_h(0) { 1 } else { 0 };
    let lengths: Vec<f64> = frames.iter().map(|f| f[d].distance(f[2 + d])).collect();
    let upper = quantile(&lengths, 0.95);
    let mut per_frame = Vec::new();
    let mut above = 0;
    let mut ratio = Vec::new();
    for f in &frames {
        let w = shoulder_width(f[0], f[1]);
        ratio.push(upper / w);
        let (s, e) = (f[d], f[2 + d]);
        let rise = elbow_rise(s, e, w);
        let ua = ((e.y - s.y) / upper).clamp(-1.0, 1.0);
        per_frame.push((rise, ua));
        if f[2].y > f[0].y || f[3].y > f[1].y {
            above += 1;
        }
    }
    let summary = RealCheck {
        file: path.display().to_string(),
        frames: frames.len(),
        dominant: if d == 1 { "right" } else { "left" },
        elbow_rise_median: quantile(&per_frame.iter().map(|p| p.0).collect::<Vec<_>>(), 0.5),
        upper_arm_rise_median: quantile(&per_frame.iter().map(|p| p.1).collect::<Vec<_>>(), 0.5),
        frames_elbow_above_shoulder: above,
        upper_arm_per_shoulder_width: quantile(&ratio, 0.5),
    };
    Ok(Some(RealSigner {
        summary,
        frames: per_frame,
        above,
    }))
}

/// Measures `bytes` (an archive).
pub fn check(bytes: &[u8], options: &CheckOptions) -> Result<Check, CheckError> {
    let archive = Archive::open(bytes)?;
    let skeleton = archive.skeleton();
    let arms = Arms::new(skeleton)?;
    let rig = Rig::new(skeleton).ok();
    let body = rig.as_ref().map(|r| Body::new(r, &r.fk(&r.rest_rotation)));
    let limits = rig.as_ref().map(|r| {
        [
            limited_joints(r, Side::Left),
            limited_joints(r, Side::Right),
        ]
    });
    let described = match &options.source {
        Some(p) => descriptions(p)?,
        None => HashMap::new(),
    };
    let ctx = EntryContext {
        skeleton,
        arms,
        rig: rig.as_ref(),
        body: body.as_ref(),
        limits,
    };
    let mut entries = Vec::new();
    let lib = crate::generate::HandshapeLibrary::builtin();
    for i in 0..archive.clips().len() {
        let gloss = &archive.clips()[i].gloss;
        let description = described.get(gloss);
        // A compound's parts: where each one's holds lie in the stored clip, as the build made
        // it (generated again; the archive keeps only the whole span).
        let spans = match (description, &rig) {
            (Some(d), Some(r)) if d.part_count() > 1 => {
                crate::generate::generate_entry(d, skeleton, r, &lib, crate::build::GENERATED_FPS)
                    .ok()
                    .map(|(_, spans)| spans)
            }
            _ => None,
        };
        entries.push(check_entry(
            &archive,
            i,
            &ctx,
            description,
            spans.as_deref(),
        )?);
    }

    // Groups: medians over the pooled frames' values are not kept per frame, so a group's median
    // is the median of its entries' medians.
    let pick = |f: &dyn Fn(&EntryCheck) -> bool| -> Vec<&EntryCheck> {
        entries.iter().filter(|e| f(e)).collect()
    };
    let mut groups = Vec::new();
    for (name, members) in [
        ("letters and digits", pick(&|e| e.kind != EntryKind::Word)),
        ("words", pick(&|e| e.kind == EntryKind::Word)),
        ("all", pick(&|_| true)),
    ] {
        let r: Vec<f64> = members.iter().map(|e| e.elbow_rise_median).collect();
        let u: Vec<f64> = members.iter().map(|e| e.upper_arm_rise_median).collect();
        groups.push(group(name, &members, (&r, &u)));
    }

    let holds = (!described.is_empty() && rig.is_some()).then(|| {
        let measured: Vec<&EntryCheck> = entries
            .iter()
            .filter(|e| e.worst_contact_cm().is_some())
            .collect();
        let contacts: Vec<f64> = measured
            .iter()
            .filter_map(|e| e.worst_contact_cm())
            .collect();
        let orient = |hold: &str| -> Vec<f64> {
            entries
                .iter()
                .flat_map(|e| e.orientation_by_part(hold))
                .collect()
        };
        let (start, end) = (orient("start"), orient("end"));
        let places =
            |e: &EntryCheck| -> Vec<String> { e.holds.iter().map(|h| h.place.clone()).collect() };
        HoldTotals {
            entries_measured: measured.len(),
            entries_contact_within_2cm: contacts
                .iter()
                .filter(|&&c| c <= CONTACT_TOLERANCE_M * 100.0)
                .count(),
            contact_cm_median: quantile(&contacts, 0.5),
            contact_cm_p90: quantile(&contacts, 0.9),
            contact_cm_max: quantile(&contacts, 1.0),
            orientation_start_median_deg: quantile(&start, 0.5),
            orientation_start_p90_deg: quantile(&start, 0.9),
            orientation_end_median_deg: quantile(&end, 0.5),
            orientation_end_p90_deg: quantile(&end, 0.9),
            orientation_max_deg: start.iter().chain(&end).copied().fold(0.0, f64::max),
            covers_eyes_elsewhere: entries
                .iter()
                .filter(|e| e.covers_eyes && !places(e).iter().any(|p| p == "eyes"))
                .map(|e| e.word.clone())
                .collect(),
            covers_mouth_elsewhere: entries
                .iter()
                .filter(|e| e.covers_mouth && !places(e).iter().any(|p| p == "mouth"))
                .map(|e| e.word.clone())
                .collect(),
            limit_violations: entries
                .iter()
                .map(|e| e.limit_violations)
                .sum::<Option<usize>>(),
        }
    });

    let mut sentences = Vec::new();
    for path in &options.sentences {
        let mut messages = read_corpus(path, options.column, options.header)?;
        if let Some(max) = options.max_sentences {
            if messages.len() > max && max > 0 {
                let step = messages.len() as f64 / max as f64;
                messages = (0..max)
                    .map(|k| messages[(k as f64 * step) as usize].clone())
                    .collect();
            }
        }
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        sentences.push(check_sentences(&archive, &arms, name, &messages)?);
    }

    let mut real_signers = Vec::new();
    let mut pooled = Vec::new();
    let mut pooled_above = 0;
    for f in pose_files(&options.real_pose)? {
        if let Some(r) = real_signer(&f)? {
            pooled.extend(r.frames);
            pooled_above += r.above;
            real_signers.push(r.summary);
        }
    }
    let real_total = (!real_signers.is_empty()).then(|| RealTotals {
        files: real_signers.len(),
        frames: pooled.len(),
        elbow_rise_median: quantile(&pooled.iter().map(|p| p.0).collect::<Vec<_>>(), 0.5),
        upper_arm_rise_median: quantile(&pooled.iter().map(|p| p.1).collect::<Vec<_>>(), 0.5),
        frames_elbow_above_shoulder: pooled_above,
        upper_arm_per_shoulder_width_median: quantile(
            &real_signers
                .iter()
                .map(|r| r.upper_arm_per_shoulder_width)
                .collect::<Vec<_>>(),
            0.5,
        ),
    });

    let reference = match (&options.reference, &options.source) {
        (None, _) => None,
        (Some(_), None) => return Err(CheckError::ReferenceWithoutSource),
        (Some(db), Some(source)) => {
            let reference = crate::reference::Reference::open(db)?;
            let dict = Dictionary::load(source)?;
            Some(crate::check_reference::ReferenceCheck::compute(
                &dict, &reference,
            ))
        }
    };
    let clip_bytes: usize = archive.clips().iter().map(|c| c.byte_len()).sum();
    let mut check = Check {
        reference,
        entries,
        groups,
        holds,
        sentences,
        real_signers,
        real_total,
        upper_arm_per_shoulder_width: arms.upper_arm / arms.width,
        clip_bytes_per_word: clip_bytes as f64 / archive.clips().len().max(1) as f64,
        targets: Vec::new(),
    };
    check.targets = check.evaluate_targets();
    Ok(check)
}

impl Check {
    fn group(&self, name: &str) -> Option<&GroupCheck> {
        self.groups.iter().find(|g| g.group == name)
    }

    /// Issue #10's bounds that this check's figures can be held to.
    fn evaluate_targets(&self) -> Vec<Target> {
        let mut out = Vec::new();
        fn at_most_in(out: &mut Vec<Target>, name: String, value: f64, bound: f64) {
            out.push(Target {
                name,
                value,
                relation: "<=",
                bound,
                met: value <= bound,
            })
        }
        macro_rules! at_most {
            ($name:expr, $value:expr, $bound:expr $(,)?) => {
                at_most_in(&mut out, String::from($name), $value, $bound)
            };
        }
        let per_upper_arm = |bound: f64| bound / REAL_UPPER_ARM_PER_SHOULDER_WIDTH;
        if let Some(g) = self.group("letters and digits") {
            at_most!(
                "letters and digits: median elbow rise (issue's figure; a hanging elbow measures minus the upper arm's length in shoulder widths)",
                g.elbow_rise_median,
                -0.70,
            );
            at_most!(
                "letters and digits: median upper-arm rise (the issue's bound in upper-arm lengths)",
                g.upper_arm_rise_median,
                per_upper_arm(-0.70),
            );
            at_most!(
                "letters and digits: frames with an elbow above the shoulder",
                g.frames_elbow_above_shoulder as f64,
                0.0,
            );
        }
        if let Some(g) = self.group("words") {
            at_most!(
                "words: median elbow rise (issue's figure)",
                g.elbow_rise_median,
                -0.60,
            );
            at_most!(
                "words: median upper-arm rise (the issue's bound in upper-arm lengths)",
                g.upper_arm_rise_median,
                per_upper_arm(-0.60),
            );
            at_most!(
                "words: share of entries lifting an elbow above the shoulder",
                g.entries_elbow_above_shoulder as f64 / g.entries.max(1) as f64,
                0.03,
            );
            let low = self
                .entries
                .iter()
                .filter(|e| e.kind == EntryKind::Word && e.frames_elbow_above_shoulder > 0)
                .filter(|e| !e.place.as_deref().is_some_and(|p| HIGH_PLACES.contains(&p)))
                .count();
            at_most!(
                "words: entries above the shoulder whose place is below the eyes",
                low as f64,
                0.0,
            );
        }
        for s in &self.sentences {
            at_most!(
                format!(
                    "{}: share of frames with an elbow above the shoulder",
                    s.corpus
                ),
                s.frames_elbow_above_shoulder as f64 / s.frames.max(1) as f64,
                0.01,
            );
            if let Some(v) = s.seconds_per_han {
                at_most!(format!("{}: seconds per Han character", s.corpus), v, 0.75);
                // Issue #22: the dictionary signs the corpus' characters rather than spells them.
                out.push(Target {
                    name: format!(
                        "{}: share of Han characters signed (a sign or a synonym)",
                        s.corpus
                    ),
                    value: s.han_signed_share,
                    relation: ">=",
                    bound: 0.85,
                    met: s.han_signed_share >= 0.85,
                });
                at_most!(
                    format!("{}: share of Han characters fingerspelled", s.corpus),
                    s.han_spelled_share,
                    0.08,
                );
            }
            if let Some(v) = s.letter_seconds_max {
                at_most!(
                    format!(
                        "{}: seconds per spelled letter with its transition (max)",
                        s.corpus
                    ),
                    v,
                    0.45,
                );
            }
            if let Some(v) = s.letter_hold_min_s {
                out.push(Target {
                    name: format!("{}: shortest letter hold, seconds", s.corpus),
                    value: v,
                    relation: ">=",
                    bound: 0.2,
                    met: v >= 0.2 - 1e-4,
                });
            }
        }
        if let Some(h) = &self.holds {
            let share = h.entries_contact_within_2cm as f64 / h.entries_measured.max(1) as f64;
            out.push(Target {
                name: "entries with the contact point within 2 cm of its place at both holds"
                    .into(),
                value: share,
                relation: ">=",
                bound: 0.95,
                met: share >= 0.95,
            });
            at_most!(
                "orientation error at the start hold, median (°)",
                h.orientation_start_median_deg,
                10.0
            );
            at_most!(
                "orientation error at the start hold, p90 (°)",
                h.orientation_start_p90_deg,
                35.0
            );
            at_most!(
                "orientation error at the end hold, median (°)",
                h.orientation_end_median_deg,
                10.0
            );
            at_most!(
                "orientation error at the end hold, p90 (°)",
                h.orientation_end_p90_deg,
                35.0
            );
            at_most!(
                "entries covering the eyes with their place elsewhere",
                h.covers_eyes_elsewhere.len() as f64,
                0.0,
            );
            at_most!(
                "entries covering the mouth with their place elsewhere",
                h.covers_mouth_elsewhere.len() as f64,
                0.0,
            );
            if let Some(v) = h.limit_violations {
                at_most!("joint-limit violations (frames × joints)", v as f64, 0.0);
            }
        }
        out.push(Target {
            name: "clip bytes per word".into(),
            value: self.clip_bytes_per_word,
            relation: "<=",
            bound: 300.0,
            met: self.clip_bytes_per_word <= 300.0,
        });
        if let Some(r) = &self.reference {
            for (name, value, bound) in r.targets() {
                out.push(Target {
                    name,
                    value,
                    relation: ">=",
                    bound,
                    met: value >= bound,
                });
            }
        }
        out
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    pub fn to_table(&self) -> String {
        let f = |v: Option<f64>, p: usize| v.map_or("-".to_string(), |v| format!("{v:.p$}"));
        let mut s = format!(
            "{:<14} {:>6} {:<12} {:>6} {:>7} {:>7} {:>7} {:>7} {:>6} {:>6} {:>6} {:>5} {:>6}\n",
            "word",
            "kind",
            "place",
            "frames",
            "rise",
            "rise↑",
            "ua",
            "ua↑",
            "above",
            "cm",
            "start°",
            "end°",
            "limits"
        );
        for e in &self.entries {
            let kind = match e.kind {
                EntryKind::Letter => "letter",
                EntryKind::Digit => "digit",
                EntryKind::Word => "word",
            };
            let covers = match (e.covers_eyes, e.covers_mouth) {
                (true, true) => " covers eyes+mouth",
                (true, false) => " covers eyes",
                (false, true) => " covers mouth",
                _ => "",
            };
            s += &format!(
                "{:<14} {:>6} {:<12} {:>6} {:>7.2} {:>7.2} {:>7.2} {:>7.2} {:>6} {:>6} {:>6} {:>5} {:>6}{}\n",
                e.word,
                kind,
                e.place.as_deref().unwrap_or("-"),
                e.frames,
                e.elbow_rise_median,
                e.elbow_rise_max,
                e.upper_arm_rise_median,
                e.upper_arm_rise_max,
                e.frames_elbow_above_shoulder,
                f(e.worst_contact_cm(), 1),
                f(e.orientation_at("start"), 0),
                f(e.orientation_at("end"), 0),
                e.limit_violations.map_or("-".into(), |v| v.to_string()),
                covers
            );
        }
        s += "\ncolumns: rise = elbow rise ((elbow − shoulder height) / shoulder width), median of the right arm and max (↑) of both; ua = the same in upper-arm lengths; above = frames with an elbow above its shoulder; cm = worst contact distance from its place at the holds; start°/end° = orientation error at the holds\n";
        s += &format!(
            "upper arm = {:.2} shoulder widths on this skeleton (a hanging elbow's rise)\n\n",
            self.upper_arm_per_shoulder_width
        );
        for g in &self.groups {
            s += &format!(
                "{}: {} entries; elbow rise median {:.2}, max {:.2}; upper-arm rise median {:.2}, max {:.2}; {} entries ({:.1} %) and {} of {} frames with an elbow above the shoulder{}\n",
                g.group,
                g.entries,
                g.elbow_rise_median,
                g.elbow_rise_max,
                g.upper_arm_rise_median,
                g.upper_arm_rise_max,
                g.entries_elbow_above_shoulder,
                100.0 * g.entries_elbow_above_shoulder as f64 / g.entries.max(1) as f64,
                g.frames_elbow_above_shoulder,
                g.frames,
                if g.above_shoulder.is_empty() || g.group == "all" {
                    String::new()
                } else {
                    format!(": {}", g.above_shoulder.join(" "))
                }
            );
        }
        if let Some(h) = &self.holds {
            s += &format!(
                "holds: {} of {} entries with every contact within 2 cm of its place; contact median {:.1} cm, p90 {:.1}, max {:.1}; orientation start median {:.1}°, p90 {:.1}°, end median {:.1}°, p90 {:.1}°, max {:.1}°; joint-limit violations {}\n",
                h.entries_contact_within_2cm,
                h.entries_measured,
                h.contact_cm_median,
                h.contact_cm_p90,
                h.contact_cm_max,
                h.orientation_start_median_deg,
                h.orientation_start_p90_deg,
                h.orientation_end_median_deg,
                h.orientation_end_p90_deg,
                h.orientation_max_deg,
                h.limit_violations.map_or("-".into(), |v| v.to_string()),
            );
            s += &format!(
                "covering the eyes, place elsewhere: {} [{}]; covering the mouth, place elsewhere: {} [{}]\n",
                h.covers_eyes_elsewhere.len(),
                h.covers_eyes_elsewhere.join(" "),
                h.covers_mouth_elsewhere.len(),
                h.covers_mouth_elsewhere.join(" ")
            );
        }
        for c in &self.sentences {
            s += &format!(
                "sentences {}: {} messages, {:.0} s; {} per Han character ({} characters: {:.1} % signed, {:.1} % spelled, {:.1} % omitted); spelling {:.0} % of the time; {} of {} frames ({:.2} %) with an elbow above the shoulder; right upper-arm rise median {:.2}; wrist speed p95/max in transitions {:.2}/{:.2} m/s, inside signs {:.2}/{:.2} m/s; jerk p95 in transitions {:.0} m/s³, inside signs {:.0} m/s³; letters after a letter: {}, with the transition into them median {} s, mean {} s, max {} s; shortest letter {} s; elbow travel between letters median {} cm\n",
                c.corpus,
                c.messages,
                c.seconds,
                f(c.seconds_per_han, 3),
                c.han_characters,
                c.han_signed_share * 100.0,
                c.han_spelled_share * 100.0,
                c.han_omitted_share * 100.0,
                c.spelling_share * 100.0,
                c.frames_elbow_above_shoulder,
                c.frames,
                100.0 * c.frames_elbow_above_shoulder as f64 / c.frames.max(1) as f64,
                c.upper_arm_rise_median,
                c.seam_wrist_speed_p95,
                c.seam_wrist_speed_max,
                c.sign_wrist_speed_p95,
                c.sign_wrist_speed_max,
                c.seam_wrist_jerk_p95,
                c.sign_wrist_jerk_p95,
                c.letters_measured,
                f(c.letter_seconds_median, 3),
                f(c.letter_seconds_mean, 3),
                f(c.letter_seconds_max, 3),
                f(c.letter_hold_min_s, 3),
                f(c.letter_elbow_travel_cm_median, 1),
            );
        }
        for r in &self.real_signers {
            s += &format!(
                "real signer {}: {} frames, signing arm {}; elbow rise median {:.2}; upper-arm rise median {:.2}; {} frames with an elbow above the shoulder; upper arm {:.2} shoulder widths\n",
                r.file, r.frames, r.dominant, r.elbow_rise_median, r.upper_arm_rise_median, r.frames_elbow_above_shoulder, r.upper_arm_per_shoulder_width
            );
        }
        if let Some(r) = &self.real_total {
            s += &format!(
                "real signers: {} files, {} frames; elbow rise median {:.2}; upper-arm rise median {:.2}; {} frames ({:.1} %) with an elbow above the shoulder; upper arm {:.2} shoulder widths (median over files)\n",
                r.files,
                r.frames,
                r.elbow_rise_median,
                r.upper_arm_rise_median,
                r.frames_elbow_above_shoulder,
                100.0 * r.frames_elbow_above_shoulder as f64 / r.frames.max(1) as f64,
                r.upper_arm_per_shoulder_width_median
            );
        }
        if let Some(r) = &self.reference {
            s += "\n";
            s += &r.to_table();
        }
        s += "\ntargets (issues #10 and #22):\n";
        for t in &self.targets {
            s += &format!(
                "  [{}] {}: {:.3} (bound {} {})\n",
                if t.met { "met" } else { "NOT MET" },
                t.name,
                t.value,
                t.relation,
                t.bound
            );
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corpora_are_read_by_column_without_bom_header_or_blank_lines() {
        let dir = std::env::temp_dir().join(format!("signpack-check-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.tsv");
        std::fs::write(
            &path,
            "\u{feff}Label\tSMS\nham\t你好。\n\nspam\t \nham\tHi there\n",
        )
        .unwrap();
        let all = read_corpus(&path, Some(2), true).unwrap();
        assert_eq!(all, ["你好。", "Hi there"]);
        let lines = read_corpus(&path, None, false).unwrap();
        assert_eq!(lines[0], "Label\tSMS");
        assert!(matches!(
            read_corpus(&dir.join("missing.tsv"), None, false),
            Err(CheckError::Io { .. })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn entry_kinds_and_bad_archives() {
        assert_eq!(EntryKind::of("ZH"), EntryKind::Letter);
        assert_eq!(EntryKind::of("10"), EntryKind::Digit);
        assert_eq!(EntryKind::of("十"), EntryKind::Word);
        assert!(matches!(
            check(b"not an archive", &CheckOptions::default()),
            Err(CheckError::Archive(_))
        ));
        assert!(is_han('汉') && !is_han('a') && !is_han('。'));
    }
}
