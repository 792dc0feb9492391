//! Time → local pose and face, over a bounded cache of decoded clips: the sampling step.
//!
//! One frame is: the manual motion sampled from the plan's clips (joints by SLERP, face weights
//! linearly, transitions blending both), then the plan's mouthing
//! ([`crate::mouthing::Mouthing::apply`]) and non-manual layer ([`crate::nonmanual::apply`]), then — with [`Player::pose_live`] — the life layer
//! ([`crate::life`]). That local pose is the output; the face comes out in [`Player::face`],
//! clamped to 0 … 1. Playback retargets the local pose onto the avatar's rig and runs forward
//! kinematics and skinning there ([`crate::signer`]), so the player does neither by itself:
//! callers that want model-space matrices of the archive's own rig ask for them, as a step of its
//! own ([`Player::local_to_model`], [`Player::skin`]).
//!
//! The per-frame path ([`Player::pose_at`]) writes into fixed `[Transform; MAX_JOINTS]` buffers
//! made when the player is built and allocates nothing as long as the clips it needs are cached:
//! [`Player::prepare`] decodes them beforehand. A plan whose clips do not all fit in
//! [`CLIP_CACHE_BYTES`] still plays correctly: a missing clip is decoded on demand (allocating),
//! evicting the least recently used ones.

use crate::clip::{slerp_shortest, Clip};
use crate::face::{FaceWeights, NEUTRAL_FACE};
use crate::format::{Archive, ArchiveError};
use crate::life::Life;
use crate::nonmanual::BodyJoints;
use crate::plan::{ClipSource, HandJoints, ItemKind, Plan};
use crate::skeleton::{skinning_palette, Skeleton, Transform, MAX_JOINTS};
use glam::Vec3;

/// Budget of decoded clips held, by [`Clip::heap_bytes`]. A 1.5 s sign on a 53-joint rig with
/// all frames kept and 20 animated tracks is about 20 KiB, so a message of 16 such signs
/// fits whole. 512 KiB until issue #22: the 2,204-entry dictionary's
/// resident tables (index, inflated lexicon and anchors: 470 KB against the 581 entries' 168 KB)
/// took the difference within [`crate::CORE_HEAP_BUDGET_BYTES`]; a clip evicted is decoded
/// again when a later message needs it (about 0.1 ms), in [`Player::prepare`], not per frame.
pub const CLIP_CACHE_BYTES: usize = 320 * 1024;

#[derive(Debug, thiserror::Error)]
pub enum PlayerError {
    #[error("inverse bind pose has {found} transforms; the skeleton has {expected} joints")]
    InverseBindLength { found: usize, expected: usize },
}

struct Cached {
    index: usize,
    clip: Clip,
    bytes: usize,
    used: u64,
}

/// A least-recently-used cache of decoded clips, bounded by bytes. It may exceed the budget by
/// one clip when a single clip is larger than the whole budget (it is still needed to play).
struct ClipCache {
    entries: Vec<Cached>,
    bytes: usize,
    budget: usize,
    tick: u64,
    decodes: u64,
}

impl ClipCache {
    fn new(budget: usize) -> Self {
        ClipCache {
            entries: Vec::with_capacity(64),
            bytes: 0,
            budget,
            tick: 0,
            decodes: 0,
        }
    }

    fn get(&mut self, archive: &Archive, index: usize) -> Result<&Clip, ArchiveError> {
        self.tick += 1;
        let k = match self.entries.iter().position(|e| e.index == index) {
            Some(k) => k,
            None => {
                let clip = archive.decode_clip(index)?;
                self.decodes += 1;
                let bytes = clip.heap_bytes();
                while !self.entries.is_empty() && self.bytes + bytes > self.budget {
                    let lru = (0..self.entries.len())
                        .min_by_key(|&k| self.entries[k].used)
                        .unwrap_or(0);
                    let e = self.entries.swap_remove(lru);
                    self.bytes -= e.bytes;
                }
                self.bytes += bytes;
                self.entries.push(Cached {
                    index,
                    clip,
                    bytes,
                    used: 0,
                });
                self.entries.len() - 1
            }
        };
        let e = &mut self.entries[k];
        e.used = self.tick;
        Ok(&e.clip)
    }
}

/// What [`Player::prepare`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Prepared {
    /// Distinct clips the plan uses.
    pub clips: usize,
    /// Of those, decoded now (the rest were cached).
    pub decoded: usize,
    /// Whether all of them are in the cache now (else frames will decode on demand).
    pub all_cached: bool,
}

/// Plays plans on one archive's skeleton.
pub struct Player<'a> {
    archive: &'a Archive<'a>,
    cache: ClipCache,
    joints: usize,
    inverse_bind: [Transform; MAX_JOINTS],
    local: [Transform; MAX_JOINTS],
    target: [Transform; MAX_JOINTS],
    world: [Transform; MAX_JOINTS],
    palette: [Transform; MAX_JOINTS],
    face: FaceWeights,
    target_face: FaceWeights,
    body: BodyJoints,
    life: Life,
}

impl<'a> Player<'a> {
    /// `inverse_bind`: the mesh's inverse bind matrices, one per joint; `None` uses the inverse
    /// of the skeleton's rest world pose (right for BVH skeletons, whose rest pose is the bind).
    pub fn new(
        archive: &'a Archive<'a>,
        inverse_bind: Option<&[Transform]>,
    ) -> Result<Player<'a>, PlayerError> {
        Self::with_cache_bytes(archive, inverse_bind, CLIP_CACHE_BYTES)
    }

    /// As [`Player::new`] with another cache budget (tests, small devices).
    pub fn with_cache_bytes(
        archive: &'a Archive<'a>,
        inverse_bind: Option<&[Transform]>,
        cache_bytes: usize,
    ) -> Result<Player<'a>, PlayerError> {
        let skeleton = archive.skeleton();
        let n = skeleton.len();
        let mut inv = [Transform::IDENTITY; MAX_JOINTS];
        match inverse_bind {
            Some(b) if b.len() != n => {
                return Err(PlayerError::InverseBindLength {
                    found: b.len(),
                    expected: n,
                })
            }
            Some(b) => inv[..n].copy_from_slice(b),
            None => {
                let mut w = [Transform::IDENTITY; MAX_JOINTS];
                skeleton.rest_world(&mut w);
                for (i, w) in inv.iter_mut().zip(&w[..n]) {
                    *i = w.inverse();
                }
            }
        }
        let mut local = [Transform::IDENTITY; MAX_JOINTS];
        local[..n].copy_from_slice(skeleton.rest());
        Ok(Player {
            archive,
            cache: ClipCache::new(cache_bytes),
            joints: n,
            inverse_bind: inv,
            local,
            target: local,
            world: [Transform::IDENTITY; MAX_JOINTS],
            palette: [Transform::IDENTITY; MAX_JOINTS],
            face: NEUTRAL_FACE,
            target_face: NEUTRAL_FACE,
            body: BodyJoints::resolve(skeleton),
            life: Life::default(),
        })
    }

    pub fn archive(&self) -> &'a Archive<'a> {
        self.archive
    }

    pub fn skeleton(&self) -> &'a Skeleton {
        self.archive.skeleton()
    }

    /// Decodes every clip `plan` uses that is not cached. When they do not all fit, the ones
    /// the plan plays first are kept (they are touched last), so the first frames are hot.
    pub fn prepare(&mut self, plan: &Plan) -> Result<Prepared, ArchiveError> {
        let clips = plan.clips();
        let before = self.cache.decodes;
        for &c in clips.iter().rev() {
            self.cache.get(self.archive, c)?;
        }
        let all_cached = clips
            .iter()
            .all(|c| self.cache.entries.iter().any(|e| e.index == *c));
        Ok(Prepared {
            clips: clips.len(),
            decoded: (self.cache.decodes - before) as usize,
            all_cached,
        })
    }

    /// Clips decoded since the player was made.
    pub fn decode_count(&self) -> u64 {
        self.cache.decodes
    }

    /// Bytes of decoded clips held now.
    pub fn cached_bytes(&self) -> usize {
        self.cache.bytes
    }

    /// Whether clip `index` is in the cache.
    pub fn is_cached(&self, index: usize) -> bool {
        self.cache.entries.iter().any(|e| e.index == index)
    }

    /// Samples `plan` at `t` seconds (clamped to the plan: before 0 the first pose, after the
    /// end the last) into the local pose, which it returns, and the face, with the plan's
    /// mouthing and non-manual layer. Allocates nothing when the clips are cached. No life layer: the
    /// message's motion only. Model space is a further step: [`Player::local_to_model`].
    pub fn pose_at(&mut self, plan: &Plan, t: f32) -> Result<&[Transform], ArchiveError> {
        self.pose(plan, t, None)
    }

    /// [`Player::pose_at`] with the life layer (blinks, breathing) at `clock` seconds of the
    /// player's own clock (which, unlike `t`, runs on between messages). The life layer keeps
    /// state: call it with a clock that does not go back (one that does restarts the blinks).
    pub fn pose_live(
        &mut self,
        plan: &Plan,
        t: f32,
        clock: f32,
    ) -> Result<&[Transform], ArchiveError> {
        self.pose(plan, t, Some(clock))
    }

    /// Restarts the life layer (its blink schedule), as a new player would have it.
    pub fn reset_life(&mut self) {
        self.life.reset();
    }

    /// The life layer's state.
    pub fn life(&self) -> &Life {
        &self.life
    }

    fn pose(
        &mut self,
        plan: &Plan,
        t: f32,
        clock: Option<f32>,
    ) -> Result<&[Transform], ArchiveError> {
        let n = self.joints;
        let t = if t.is_finite() { t } else { 0.0 };
        self.sample_manual(plan, t)?;
        // The mouth under the grammar markers: both raise channels, the markers the brows and head.
        plan.mouthing.apply(t, &mut self.face);
        crate::nonmanual::apply(
            &plan.nonmanual,
            t,
            &self.body,
            &mut self.local[..n],
            &mut self.face,
        );
        if let Some(clock) = clock {
            self.life.apply(
                clock,
                crate::life::may_blink(plan, t),
                plan.is_signing(t),
                &self.body,
                &mut self.local[..n],
                &mut self.face,
            );
        }
        for w in &mut self.face {
            *w = w.clamp(0.0, 1.0);
        }
        Ok(&self.local[..n])
    }

    /// Forward kinematics of the last sampled local pose on the archive's rig: the model-space
    /// (world) pose, which it returns. Allocates nothing.
    pub fn local_to_model(&mut self) -> &[Transform] {
        let n = self.joints;
        self.archive
            .skeleton()
            .local_to_world(&self.local[..n], &mut self.world[..n]);
        &self.world[..n]
    }

    /// [`Player::local_to_model`], then the skinning palette of the archive's rig with the
    /// inverse bind pose the player was made with, which it returns. Allocates nothing.
    pub fn skin(&mut self) -> &[Transform] {
        let n = self.joints;
        self.local_to_model();
        skinning_palette(
            &self.world[..n],
            &self.inverse_bind[..n],
            &mut self.palette[..n],
        );
        &self.palette[..n]
    }

    /// The manual motion at `t`: the local pose and the face from the plan's clips.
    fn sample_manual(&mut self, plan: &Plan, t: f32) -> Result<(), ArchiveError> {
        let n = self.joints;
        let found = plan.item_at(t).or_else(|| {
            // Outside the plan: the end of the last timed item, or the start of the first.
            let timed = |it: &&crate::plan::PlanItem| it.dur > 0.0;
            if t <= 0.0 {
                plan.items.iter().position(|it| timed(&it))
            } else {
                plan.items.iter().rposition(|it| timed(&it))
            }
        });
        let rest = |local: &mut [Transform], face: &mut FaceWeights| {
            local[..n].copy_from_slice(self.archive.skeleton().rest());
            *face = NEUTRAL_FACE;
        };
        match found {
            None => rest(&mut self.local, &mut self.face),
            Some(i) => {
                let it = &plan.items[i];
                let u = (t - it.start).clamp(0.0, it.dur);
                match (it.clip, it.kind) {
                    (None, _) => rest(&mut self.local, &mut self.face),
                    (Some(c), ItemKind::Transition) => {
                        let mut a = if it.dur > 0.0 { u / it.dur } else { 1.0 };
                        if it.eased {
                            a = a * a * (3.0 - 2.0 * a);
                        }
                        let from = self.cache.get(self.archive, c)?;
                        from.sample(it.clip_from, &mut self.local);
                        from.sample_face(it.clip_from, &mut self.face);
                        let (tc, tt) = it.target.unwrap_or((c, it.clip_from));
                        let to = self.cache.get(self.archive, tc)?;
                        to.sample(tt, &mut self.target);
                        to.sample_face(tt, &mut self.target_face);
                        for (l, g) in self.local[..n].iter_mut().zip(&self.target[..n]) {
                            l.rotation = slerp_shortest(l.rotation, g.rotation, a);
                            l.translation = l.translation.lerp(g.translation, a);
                        }
                        // Face weights blend linearly (not by SLERP), with the joints' easing.
                        for (w, g) in self.face.iter_mut().zip(&self.target_face) {
                            *w += (g - *w) * a;
                        }
                    }
                    (Some(c), _) => {
                        let ct = if it.play > 0.0 && u < it.play {
                            it.clip_from + (it.clip_to - it.clip_from) * (u / it.play)
                        } else {
                            it.clip_to
                        };
                        let clip = self.cache.get(self.archive, c)?;
                        clip.sample(ct, &mut self.local);
                        clip.sample_face(ct, &mut self.face);
                    }
                }
            }
        }
        Ok(())
    }

    /// The face of the last [`Player::pose_at`] or [`Player::pose_live`] ([`crate::face`]
    /// channel order, each weight 0 … 1).
    pub fn face(&self) -> &FaceWeights {
        &self.face
    }

    /// The trunk, neck and head joints the layers turn.
    pub fn body_joints(&self) -> &BodyJoints {
        &self.body
    }

    /// The local pose of the last [`Player::pose_at`] or [`Player::pose_live`].
    pub fn local(&self) -> &[Transform] {
        &self.local[..self.joints]
    }
}

impl ClipSource for Player<'_> {
    fn skeleton(&self) -> &Skeleton {
        self.archive.skeleton()
    }

    fn clip_count(&self) -> usize {
        self.archive.clips().len()
    }

    fn clip_span(&self, clip: usize) -> (u16, u16) {
        self.archive.clips()[clip].span
    }

    fn clip_frame_time(&mut self, clip: usize) -> Result<f32, ArchiveError> {
        // From the stream header: planning must not decode clips it only needs the timing of.
        self.archive.clip_frame_time(clip)
    }

    fn sample_clip(
        &mut self,
        clip: usize,
        t: f32,
        out: &mut [Transform],
    ) -> Result<(), ArchiveError> {
        self.cache.get(self.archive, clip)?.sample(t, out);
        Ok(())
    }

    fn span_hands(&mut self, clip: usize, end: bool, hands: &HandJoints) -> Option<[Vec3; 4]> {
        self.archive.span_anchor(
            clip,
            end,
            [hands.elbow_l, hands.wrist_l, hands.elbow_r, hands.wrist_r],
        )
    }
}

#[cfg(all(test, feature = "write"))]
mod tests {
    use super::*;
    use crate::plan::Plan;
    use crate::plan::{plan, PlanInput, PlanOptions, SignKind};
    use crate::testkit;

    fn input(a: &Archive) -> Vec<PlanInput> {
        ["大家", "好", "我", "学习", "好", "大家"]
            .iter()
            .enumerate()
            .map(|(i, g)| PlanInput::Sign {
                clip: a.find_clip(g).unwrap(),
                src: i..i + 1,
                kind: SignKind::Sign,
            })
            .collect()
    }

    #[test]
    fn rest_pose_palette_is_identity_and_bad_bind_is_rejected() {
        let (s, bytes) = testkit::demo_archive();
        let a = Archive::open(&bytes).unwrap();
        let mut p = Player::new(&a, None).unwrap();
        let empty = plan(&mut p, &[], &PlanOptions::default()).unwrap();
        let local = p.pose_at(&empty, 0.0).unwrap();
        assert_eq!(local, s.rest(), "an empty plan samples the rest pose");
        let pal = p.skin();
        assert_eq!(pal.len(), s.len());
        for m in pal {
            assert!(m.translation.length() < 1e-6);
            assert!(m.rotation.angle_between(glam::Quat::IDENTITY) < 1e-3);
        }
        assert!(matches!(
            Player::new(&a, Some(&[Transform::IDENTITY; 3])),
            Err(PlayerError::InverseBindLength {
                found: 3,
                expected: 53
            })
        ));
        let ident = vec![Transform::IDENTITY; s.len()];
        let mut q = Player::new(&a, Some(&ident)).unwrap();
        q.pose_at(&empty, 0.0).unwrap();
        let world = q.local_to_model().to_vec();
        assert_eq!(
            q.skin(),
            &world[..],
            "identity inverse bind: palette = world"
        );
    }

    #[test]
    fn prepare_warms_the_cache_and_times_clamp() {
        let (_, bytes) = testkit::demo_archive();
        let a = Archive::open(&bytes).unwrap();
        let mut p = Player::new(&a, None).unwrap();
        let pl = plan(&mut p, &input(&a), &PlanOptions::default()).unwrap();
        assert!(a.has_anchors());
        assert_eq!(
            p.decode_count(),
            0,
            "the anchors entry spares planning every decode"
        );
        let prep = p.prepare(&pl).unwrap();
        assert_eq!(prep.clips, 4);
        assert_eq!(prep.decoded, 4);
        assert!(prep.all_cached);
        let decodes = p.decode_count();
        let first = p.pose_at(&pl, -1.0).unwrap().to_vec();
        assert_eq!(p.pose_at(&pl, 0.0).unwrap(), &first[..]);
        let last = p.pose_at(&pl, pl.duration).unwrap().to_vec();
        assert_eq!(p.pose_at(&pl, pl.duration + 5.0).unwrap(), &last[..]);
        assert_eq!(p.pose_at(&pl, f32::NAN).unwrap(), &first[..]);
        assert_eq!(p.decode_count(), decodes);
    }

    /// The player without the archive's anchors: the planner samples the clips instead.
    struct Sampling<'p, 'a>(&'p mut Player<'a>);

    impl ClipSource for Sampling<'_, '_> {
        fn skeleton(&self) -> &Skeleton {
            self.0.skeleton()
        }
        fn clip_count(&self) -> usize {
            self.0.clip_count()
        }
        fn clip_span(&self, clip: usize) -> (u16, u16) {
            self.0.clip_span(clip)
        }
        fn clip_frame_time(&mut self, clip: usize) -> Result<f32, ArchiveError> {
            self.0.clip_frame_time(clip)
        }
        fn sample_clip(
            &mut self,
            clip: usize,
            t: f32,
            out: &mut [Transform],
        ) -> Result<(), ArchiveError> {
            self.0.sample_clip(clip, t, out)
        }
    }

    #[test]
    fn stored_anchors_plan_as_sampling_does() {
        let (_, bytes) = testkit::demo_archive();
        let a = Archive::open(&bytes).unwrap();
        let mut p = Player::new(&a, None).unwrap();
        let with = plan(&mut p, &input(&a), &PlanOptions::default()).unwrap();
        let without = plan(&mut Sampling(&mut p), &input(&a), &PlanOptions::default()).unwrap();
        assert!(p.decode_count() > 0, "the sampling plan decoded clips");
        assert_eq!(with.items.len(), without.items.len());
        let mut transitions = 0;
        for (x, y) in with.items.iter().zip(&without.items) {
            assert_eq!((x.kind, x.clip, x.frames), (y.kind, y.clip, y.frames));
            assert_eq!((x.start, x.dur), (y.start, y.dur));
            // i16 quantisation over the archive's range: well under a millimetre per joint.
            assert!(
                (x.distance_cm - y.distance_cm).abs() < 0.05,
                "{} vs {}",
                x.distance_cm,
                y.distance_cm
            );
            transitions += (x.kind == ItemKind::Transition && x.distance_cm > 1.0) as usize;
        }
        assert!(transitions > 0, "the check saw real transitions");
    }

    #[test]
    fn faces_play_from_clips_and_blend_linearly_through_transitions() {
        use crate::testkit::{ArmFrame, TestClip};
        let s = testkit::skeleton();
        let f = |u: f32| ArmFrame {
            upper_l: u,
            lower_l: 0.0,
            upper_r: u,
            lower_r: 0.0,
        };
        let jaw = crate::face::face_channel("jawOpen").unwrap() as u8;
        let brow = crate::face::face_channel("browInnerUp").unwrap() as u8;
        let mut open = TestClip::new("open", testkit::ramp(f(0.0), f(0.1), 10));
        open.face = vec![(jaw, (0..10).map(|k| k as f32 / 9.0).collect())];
        let mut far = TestClip::new("far", testkit::ramp(f(1.2), f(1.3), 10));
        far.face = vec![(brow, vec![0.5; 10])];
        let bytes = testkit::archive(&s, &[open, far]);
        let a = Archive::open(&bytes).unwrap();
        let mut p = Player::new(&a, None).unwrap();
        let input = [
            PlanInput::Sign {
                clip: 0,
                src: 0..1,
                kind: SignKind::Sign,
            },
            PlanInput::Sign {
                clip: 1,
                src: 1..2,
                kind: SignKind::Sign,
            },
        ];
        let pl = plan(&mut p, &input, &PlanOptions::default()).unwrap();
        let (sign, tr) = (pl.items[0].clone(), pl.items[1].clone());
        assert_eq!(tr.kind, ItemKind::Transition);
        assert!(tr.eased && tr.dur > 0.1, "a long transition");
        // Within the sign, the clip's track: the jaw opens with the clip.
        p.pose_at(&pl, sign.start + 0.5 * sign.dur).unwrap();
        assert!((p.face()[jaw as usize] - 0.5).abs() < 0.01);
        // Through the transition: jaw 1 → 0 and brows 0 → 0.5, linearly in the eased weight.
        for k in 1..10 {
            let u = k as f32 / 10.0;
            p.pose_at(&pl, tr.start + u * tr.dur).unwrap();
            let a = u * u * (3.0 - 2.0 * u);
            let (j, b) = (p.face()[jaw as usize], p.face()[brow as usize]);
            assert!((j - (1.0 - a)).abs() < 2e-3, "jaw {j} at {u}");
            assert!((b - 0.5 * a).abs() < 2e-3, "brow {b} at {u}");
            for (c, w) in p.face().iter().enumerate() {
                assert!(c == jaw as usize || c == brow as usize || *w == 0.0);
            }
        }
        // The rest pose has a neutral face.
        p.pose_at(&Plan::empty(), 0.0).unwrap();
        assert_eq!(p.face(), &crate::face::NEUTRAL_FACE);
    }

    #[test]
    fn a_small_cache_evicts_and_still_plays_the_same() {
        let (_, bytes) = testkit::demo_archive();
        let a = Archive::open(&bytes).unwrap();
        let mut big = Player::new(&a, None).unwrap();
        let pl = plan(&mut big, &input(&a), &PlanOptions::default()).unwrap();
        big.prepare(&pl).unwrap();
        let largest = (0..a.clips().len())
            .map(|i| a.decode_clip(i).unwrap().heap_bytes())
            .max()
            .unwrap();
        // Room for one clip only: a transition needs two, so they take turns.
        let mut small = Player::with_cache_bytes(&a, None, largest).unwrap();
        let prep = small.prepare(&pl).unwrap();
        assert!(!prep.all_cached);
        let first_clip = pl.items[0].clip.unwrap();
        assert!(small.is_cached(first_clip), "the first clip played is kept");
        let before = small.decode_count();
        for k in 0..=(pl.duration * 60.0) as usize {
            let t = k as f32 / 60.0;
            let want = big.pose_at(&pl, t).unwrap().to_vec();
            let got = small.pose_at(&pl, t).unwrap();
            assert_eq!(got, &want[..], "t = {t}");
            assert!(small.cached_bytes() <= largest);
        }
        assert!(
            small.decode_count() > before,
            "clips were decoded on demand"
        );
        assert!(big.cached_bytes() <= CLIP_CACHE_BYTES);

        // A budget below any clip still plays (one clip over budget at a time).
        let mut tiny = Player::with_cache_bytes(&a, None, 1).unwrap();
        let t = pl.items[3].start + 0.01;
        let want = big.pose_at(&pl, t).unwrap().to_vec();
        assert_eq!(tiny.pose_at(&pl, t).unwrap(), &want[..]);
    }
}
