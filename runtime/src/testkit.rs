//! Synthetic skeletons and archives for tests and benchmarks (feature `testkit`, which only
//! dev-dependencies enable): a 53-joint upper-body rig named like the BVH data (`LowerArm_L`,
//! `Hand_L`, …), clips built from per-frame arm rotations, and the CI helpers the tests share.
//! Not part of the device API; no library module imports it.

use glam::{Quat, Vec3};

use crate::codec::{encode_clip, quantize_rotation, QuantTrack, QuantizedClip};
use crate::format::{ArchiveWriter, ClipRecord};
use crate::skeleton::{Skeleton, Transform};

/// Quantisation step exponent of the test clips: 2^(−56/4) ≈ 6e-5 rad.
const STEP_EXPONENT: u8 = 56;
/// Step exponent of test face tracks: 2^-10 of a weight.
const FACE_STEP_EXPONENT: u8 = 40;

/// Joints a test clip animates, by name.
pub const ARM_JOINTS: [&str; 4] = ["UpperArm_L", "LowerArm_L", "UpperArm_R", "LowerArm_R"];

/// A 53-joint rig in metres, Y up, facing +Z: spine and head (5), per side shoulder, upper arm,
/// lower arm, hand (8), and per hand five fingers of three joints plus a tip (40).
pub fn skeleton() -> Skeleton {
    let mut names: Vec<String> = Vec::new();
    let mut parents = Vec::new();
    let mut rest = Vec::new();
    let mut add = |name: String, parent: Option<usize>, t: Vec3| {
        names.push(name);
        parents.push(parent);
        rest.push(Transform {
            rotation: Quat::IDENTITY,
            translation: t,
        });
        names.len() - 1
    };
    let hips = add("Hips".into(), None, Vec3::new(0.0, 1.0, 0.0));
    let spine = add("Spine".into(), Some(hips), Vec3::new(0.0, 0.15, 0.0));
    let chest = add("Chest".into(), Some(spine), Vec3::new(0.0, 0.2, 0.0));
    let neck = add("Neck".into(), Some(chest), Vec3::new(0.0, 0.15, 0.0));
    add("Head".into(), Some(neck), Vec3::new(0.0, 0.1, 0.0));
    for (side, x) in [("L", 1.0f32), ("R", -1.0)] {
        let sh = add(
            format!("Shoulder_{side}"),
            Some(chest),
            Vec3::new(0.04 * x, 0.12, 0.0),
        );
        let up = add(
            format!("UpperArm_{side}"),
            Some(sh),
            Vec3::new(0.14 * x, 0.0, 0.0),
        );
        let low = add(
            format!("LowerArm_{side}"),
            Some(up),
            Vec3::new(0.28 * x, 0.0, 0.0),
        );
        let hand = add(
            format!("Hand_{side}"),
            Some(low),
            Vec3::new(0.25 * x, 0.0, 0.0),
        );
        for (f, finger) in ["Thumb", "Index", "Middle", "Ring", "Pinky"]
            .iter()
            .enumerate()
        {
            let mut p = hand;
            for k in 1..=4 {
                let t = if k == 1 {
                    Vec3::new(0.08 * x, 0.0, 0.02 * (f as f32 - 2.0))
                } else {
                    Vec3::new(0.03 * x, 0.0, 0.0)
                };
                p = add(format!("{finger}{k}_{side}"), Some(p), t);
            }
        }
    }
    Skeleton::new(names, parents, rest).expect("test skeleton is valid")
}

/// Arm rotations of one frame: shoulder (upper arm) and elbow (lower arm) angles in radians
/// about Z (raising the arm) for the left and right side.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ArmFrame {
    pub upper_l: f32,
    pub lower_l: f32,
    pub upper_r: f32,
    pub lower_r: f32,
}

impl ArmFrame {
    pub fn lerp(a: ArmFrame, b: ArmFrame, t: f32) -> ArmFrame {
        let l = |x: f32, y: f32| x + (y - x) * t;
        ArmFrame {
            upper_l: l(a.upper_l, b.upper_l),
            lower_l: l(a.lower_l, b.lower_l),
            upper_r: l(a.upper_r, b.upper_r),
            lower_r: l(a.lower_r, b.lower_r),
        }
    }

    fn rotations(&self) -> [Quat; 4] {
        [
            Quat::from_rotation_z(self.upper_l),
            Quat::from_rotation_z(self.lower_l),
            Quat::from_rotation_z(-self.upper_r),
            Quat::from_rotation_z(-self.lower_r),
        ]
    }
}

/// Encodes a clip whose arm joints follow `frames` (everything else at rest). Also twists
/// `Index2_L` a little so that a finger track is animated too.
pub fn encode_arm_clip(skeleton: &Skeleton, frame_time: f32, frames: &[ArmFrame]) -> Vec<u8> {
    encode_test_clip(skeleton, frame_time, frames, &[])
}

/// [`encode_arm_clip`] with face tracks: `(channel, one weight per frame)`, channels ascending.
pub fn encode_test_clip(
    skeleton: &Skeleton,
    frame_time: f32,
    frames: &[ArmFrame],
    face: &[(u8, Vec<f32>)],
) -> Vec<u8> {
    let n = skeleton.len();
    let mut rotations = vec![QuantTrack::default(); n];
    let step = crate::codec::step(STEP_EXPONENT);
    let arm: Vec<usize> = ARM_JOINTS
        .iter()
        .map(|j| skeleton.find(j).expect("arm joint"))
        .collect();
    for (k, &j) in arm.iter().enumerate() {
        let rest = skeleton.rest()[j].rotation;
        rotations[j] = QuantTrack {
            step_exponent: STEP_EXPONENT,
            values: frames
                .iter()
                .map(|f| {
                    let q = rest * f.rotations()[k];
                    quantize_rotation(rest, [q.w as f64, q.x as f64, q.y as f64, q.z as f64], step)
                        .expect("in range")
                })
                .collect(),
        };
    }
    if let Some(j) = skeleton.find("Index2_L") {
        let rest = skeleton.rest()[j].rotation;
        rotations[j] = QuantTrack {
            step_exponent: STEP_EXPONENT,
            values: (0..frames.len())
                .map(|f| {
                    let q = rest * Quat::from_rotation_y(0.02 * f as f32);
                    quantize_rotation(rest, [q.w as f64, q.x as f64, q.y as f64, q.z as f64], step)
                        .expect("in range")
                })
                .collect(),
        };
    }
    encode_clip(&QuantizedClip {
        frame_time,
        kept: vec![true; frames.len()],
        rotations,
        translations: vec![QuantTrack::default(); n],
        face: face
            .iter()
            .map(|(channel, weights)| crate::codec::FaceTrack {
                channel: *channel,
                step_exponent: FACE_STEP_EXPONENT,
                values: weights
                    .iter()
                    .map(|&w| {
                        crate::codec::quantize_face(
                            w as f64,
                            crate::codec::step(FACE_STEP_EXPONENT),
                        )
                        .expect("test weights in range")
                    })
                    .collect(),
            })
            .collect(),
    })
}

/// A clip moving linearly from `a` to `b` over `frames` frames.
pub fn ramp(a: ArmFrame, b: ArmFrame, frames: usize) -> Vec<ArmFrame> {
    (0..frames)
        .map(|f| ArmFrame::lerp(a, b, f as f32 / (frames.max(2) - 1) as f32))
        .collect()
}

/// One clip of a test archive.
pub struct TestClip {
    pub gloss: String,
    pub frame_time: f32,
    pub frames: Vec<ArmFrame>,
    /// Useful span (source frames, inclusive); `None` for the whole clip.
    pub span: Option<(u16, u16)>,
    /// Face tracks: `(channel, one weight per frame)`, channels ascending.
    pub face: Vec<(u8, Vec<f32>)>,
}

impl TestClip {
    pub fn new(gloss: &str, frames: Vec<ArmFrame>) -> TestClip {
        TestClip {
            gloss: gloss.into(),
            frame_time: 1.0 / 30.0,
            frames,
            span: None,
            face: Vec::new(),
        }
    }
}

/// Archive bytes holding `clips` on `skeleton`.
pub fn archive(skeleton: &Skeleton, clips: &[TestClip]) -> Vec<u8> {
    archive_writer(skeleton, clips)
        .to_bytes()
        .expect("test archive")
}

/// A writer holding `clips` on `skeleton` (add a lexicon or avatar before writing).
pub fn archive_writer(skeleton: &Skeleton, clips: &[TestClip]) -> ArchiveWriter {
    let mut w = ArchiveWriter::new(skeleton.clone());
    for c in clips {
        let count = c.frames.len() as u16;
        w.clips.push(ClipRecord {
            gloss: c.gloss.clone(),
            part_of_speech: String::new(),
            frame_count: count,
            span: c.span.unwrap_or((0, count - 1)),
            data: encode_test_clip(skeleton, c.frame_time, &c.frames, &c.face),
        });
    }
    w
}

/// The clips of [`demo_archive`].
pub fn demo_clips() -> (Skeleton, Vec<TestClip>) {
    let s = skeleton();
    let f = |ul: f32, ll: f32, ur: f32, lr: f32| ArmFrame {
        upper_l: ul,
        lower_l: ll,
        upper_r: ur,
        lower_r: lr,
    };
    let mut clips = vec![
        TestClip::new(
            "大家",
            ramp(f(0.0, 0.2, 0.0, 0.2), f(0.3, 0.5, 0.2, 0.4), 31),
        ),
        TestClip::new("好", ramp(f(1.2, 1.0, 1.1, 0.9), f(1.0, 1.3, 0.9, 1.2), 25)),
        TestClip::new(
            "我",
            ramp(f(0.32, 0.52, 0.21, 0.41), f(0.1, 0.3, 0.0, 0.2), 21),
        ),
        TestClip::new(
            "学习",
            ramp(f(-0.3, 0.6, -0.2, 0.5), f(0.2, 0.9, 0.3, 0.8), 40),
        ),
        TestClip::new("A", vec![f(0.8, 1.4, 0.0, 0.2); 3]),
        TestClip::new("B", vec![f(0.82, 1.42, 0.0, 0.2); 3]),
    ];
    // A trimmed sign: lead-in and lead-out frames outside the useful span.
    clips[3].span = Some((5, 34));
    (s, clips)
}

/// A small vocabulary: four slow signs in different places, two fingerspelling letters near each
/// other, used by the tests and the benchmark.
pub fn demo_archive() -> (Skeleton, Vec<u8>) {
    let (s, clips) = demo_clips();
    let bytes = archive(&s, &clips);
    (s, bytes)
}

/// A lexicon for [`demo_archive`]'s clips: 大家 0, 好 1, 我 2, 学习 3, letters A 4 and B 5; the
/// synonym 棒 (signed as 好), the function words 的 and 了, pinyin for a few characters (张 zhang,
/// 三 san, 李 li, 小 xiao, 学 xue, 习 xi), the traditional 學 → 学, and 坏 whose sign id (99)
/// is not a clip of the demo archive.
pub fn demo_lexicon() -> crate::lexicon::LexiconBuilder {
    use crate::lexicon::Letter;
    let mut b = crate::lexicon::LexiconBuilder::new();
    b.word("大家", 0, 20_000, Some("r"))
        .word("好", 1, 90_000, Some("a"))
        .word("我", 2, 300_000, Some("r"))
        .word("学习", 3, 40_000, Some("v"))
        .word("hello", 1, 1_000, Some("l"))
        .word("坏", 99, 5_000, Some("a"))
        .synonym("棒", "好", None)
        .function_word("的", 300_000)
        .function_word("了", 800_000);
    for (c, py) in [
        ('张', "zhang"),
        ('三', "san"),
        ('李', "li"),
        ('小', "xiao"),
        ('学', "xue"),
        ('习', "xi"),
    ] {
        b.pinyin(c, py);
    }
    b.traditional('學', '学');
    b.letter(Letter::A, 4).letter(Letter::B, 5);
    b
}

/// [`demo_archive`] with [`demo_lexicon`] in it: what `signrt` reads as a dictionary.
pub fn demo_archive_with_lexicon() -> (Skeleton, Vec<u8>) {
    let (s, clips) = demo_clips();
    let mut w = archive_writer(&s, &clips);
    w.lexicon = Some(demo_lexicon().build().expect("demo lexicon"));
    let bytes = w.to_bytes().expect("demo archive");
    (s, bytes)
}

/// Whether the tests run on CI: `CI` set to anything but empty, `0` or `false` (CI services set
/// `CI=true`). There a tool the tests need that is missing (Xvfb, Mesa) is a failure, not a skip:
/// a green run must have drawn its pixels.
pub fn on_ci() -> bool {
    ci_value(std::env::var("CI").ok().as_deref())
}

/// [`on_ci`] for a value of `CI` (`None`: unset).
pub fn ci_value(v: Option<&str>) -> bool {
    v.is_some_and(|v| !v.is_empty() && v != "0" && !v.eq_ignore_ascii_case("false"))
}

/// Asking to rewrite golden images on CI.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("UPDATE_GOLDEN=1 on CI: golden images are rewritten only on purpose, by hand")]
pub struct GoldenUpdateOnCi;

/// Whether golden images are to be rewritten: only with `UPDATE_GOLDEN=1` exactly (any other
/// value, `0` included, compares as usual), and never on CI, where asking for it is an error.
pub fn update_golden() -> Result<bool, GoldenUpdateOnCi> {
    update_golden_value(std::env::var("UPDATE_GOLDEN").ok().as_deref(), on_ci())
}

/// [`update_golden`] for a value of `UPDATE_GOLDEN` (`None`: unset) and whether CI is set.
pub fn update_golden_value(v: Option<&str>, ci: bool) -> Result<bool, GoldenUpdateOnCi> {
    match v {
        Some("1") if ci => Err(GoldenUpdateOnCi),
        v => Ok(v == Some("1")),
    }
}

/// A test that cannot run here: on CI a failure (panics with `why`), elsewhere a skip (prints
/// `skipped: why` and returns false).
pub fn skip_unless_ci(why: &str) -> bool {
    if on_ci() {
        panic!("{why} (CI is set: on CI this is a failure, not a skip)");
    }
    println!("skipped: {why}");
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ci_and_golden_updates_follow_their_variables() {
        for (v, ci) in [
            (None, false),
            (Some(""), false),
            (Some("0"), false),
            (Some("false"), false),
            (Some("FALSE"), false),
            (Some("true"), true),
            (Some("1"), true),
            (Some("yes"), true),
        ] {
            assert_eq!(ci_value(v), ci, "CI={v:?}");
        }
        assert_eq!(update_golden_value(None, false), Ok(false));
        assert_eq!(update_golden_value(Some("1"), false), Ok(true));
        for other in ["0", "", "true", "yes", "2", " 1"] {
            assert_eq!(
                update_golden_value(Some(other), false),
                Ok(false),
                "{other:?}"
            );
            assert_eq!(
                update_golden_value(Some(other), true),
                Ok(false),
                "{other:?}"
            );
        }
        assert_eq!(update_golden_value(Some("1"), true), Err(GoldenUpdateOnCi));
    }
}
