//! The planner's tests: the transition rule on its own, then plans of the demo archive played
//! back by the [`crate::player::Player`] (seams without jumps, the short way round, speed, pauses,
//! letters, the item budget, unknown clips).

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

/// Plans of the demo archive played back: seams, speed, pauses, letters, budget.
#[cfg(feature = "write")]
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
