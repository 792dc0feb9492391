//! The per-frame path allocates nothing: a counting global allocator (per test binary, hence its
//! own file) sees zero allocations while a prepared plan is sampled at 60 fps, with its
//! non-manual layer, the life layer and the face.
//!
//! It counts this thread's allocations only (`alloc_stats::thread_allocations`): the process
//! has other threads that allocate when they like, and the test harness's main thread does so
//! when it starts waiting for the test to finish. Counting every thread, that fell inside the
//! frame loop whenever the main thread was scheduled late (a loaded machine), and the test failed
//! now and then with an allocation the frame loop never made.

use signrt::format::Archive;
use signrt::nonmanual::{NonManualKind, NonManualSpan};
use signrt::plan::{plan, PlanInput, PlanOptions, SignKind};
use signrt::player::Player;

#[global_allocator]
static GLOBAL: signrt::alloc_stats::Counting = signrt::alloc_stats::Counting;

#[test]
fn pose_at_allocates_nothing_per_frame() {
    let (_, bytes) = signrt::testkit::demo_archive();
    let archive = Archive::open(&bytes).unwrap();
    let clip = |g: &str| archive.find_clip(g).unwrap();
    let sign = |g: &str, src: std::ops::Range<usize>| PlanInput::Sign {
        clip: clip(g),
        src,
        kind: SignKind::Sign,
    };
    let input = vec![
        sign("大家", 0..6),
        sign("好", 6..9),
        PlanInput::Pause {
            long: false,
            question: false,
            src: 9..12,
        },
        sign("我", 12..15),
        PlanInput::Omit { src: 15..18 },
        sign("学习", 18..24),
        PlanInput::Spell {
            letters: vec![Some(clip("A")), None, Some(clip("B"))],
            src: 24..27,
        },
        PlanInput::Pause {
            long: true,
            question: true,
            src: 27..30,
        },
    ];
    let mut player = Player::new(&archive, None).unwrap();
    let mut p = plan(&mut player, &input, &PlanOptions::default()).unwrap();
    // Every non-manual marker over the sentence, overlapping, so the layer runs each frame.
    p.nonmanual = NonManualKind::ALL
        .iter()
        .enumerate()
        .map(|(k, &kind)| NonManualSpan {
            kind,
            start: 0.2 * k as f32,
            dur: p.duration - 0.2 * k as f32,
        })
        .collect();
    // The mouth saying every syllable over the whole sentence, so the mouthing layer runs each
    // frame too (co-articulation blends included).
    let words: Vec<signrt::mouthing::MouthWord> =
        [("大家", &["da", "jia"][..]), ("好我", &["hao", "wo"])]
            .iter()
            .enumerate()
            .map(|(k, (chars, syllables))| signrt::mouthing::MouthWord {
                chars: chars.chars().collect(),
                syllables: syllables.iter().map(|s| s.to_string()).collect(),
                windows: vec![(
                    0.5 * p.duration * k as f32,
                    0.5 * p.duration * (k + 1) as f32,
                )],
            })
            .collect();
    p.mouthing = signrt::mouthing::Mouthing::build(&words, signrt::mouthing::MouthingMode::Full);
    assert_eq!(p.mouthing.syllables.len(), 4);
    let prepared = player.prepare(&p).unwrap();
    assert!(prepared.all_cached);
    let frames = (p.duration * 60.0).ceil() as usize + 30;
    assert!(frames > 60);

    let before = signrt::alloc_stats::thread_allocations();
    let mut checksum = 0.0f32;
    for f in 0..frames {
        let t = f as f32 / 60.0;
        let local = player.pose_at(&p, t).unwrap();
        checksum += local[10].translation.x;
        // The archive rig's model pose and skinning palette, the explicit steps after sampling.
        checksum += player.local_to_model()[12].translation.y;
        checksum += player.skin()[10].translation.x;
        // With the life layer (blinks, breathing) on the player's clock, and the face read out.
        let local = player.pose_live(&p, t, t + 100.0).unwrap();
        checksum += local[4].rotation.x;
        checksum += player.face().iter().sum::<f32>();
    }
    let in_loop = signrt::alloc_stats::thread_allocations() - before;

    assert!(checksum.is_finite());
    assert_eq!(in_loop, 0, "allocations in the frame loop");

    // The counter is live: one boxed value is one allocation.
    let before = signrt::alloc_stats::thread_allocations();
    let b = std::hint::black_box(Box::new(checksum));
    let boxed = signrt::alloc_stats::thread_allocations() - before;
    drop(b);
    assert_eq!(boxed, 1);
}

/// The renderer's CPU half of the face (`Renderer::set_face` runs it per frame, GL-free): the
/// default avatar's face blended incrementally over a face that changes every frame, rebases
/// and neutral frames included.
#[test]
fn face_blend_allocates_nothing_per_frame() {
    use signrt::face::{face_channel, NEUTRAL_FACE};
    use signrt::render::{batch, face_blend::FaceBlend, MAX_GPU_JOINTS};
    let bytes = include_bytes!("../../assets/default.sign");
    let archive = Archive::open(bytes).unwrap();
    let avatar = signrt::Avatar::decode(&archive.avatar_bytes().unwrap().unwrap()).unwrap();
    let mut batches = batch::split(&avatar.mesh, MAX_GPU_JOINTS).unwrap();
    let mut blends: Vec<FaceBlend> = batches
        .iter_mut()
        .filter_map(|b| {
            let n = batch::face_first(b, &avatar.mesh.face);
            FaceBlend::new(&b.mesh, n)
        })
        .collect();
    assert!(!blends.is_empty(), "the default avatar has a face");
    let ch = |n: &str| face_channel(n).unwrap();
    let frames = 3 * signrt::render::face_blend::REBASE_EVERY as usize;
    let before = signrt::alloc_stats::thread_allocations();
    let mut changed = 0;
    for f in 0..frames {
        let t = f as f32 / 60.0;
        let mut w = NEUTRAL_FACE;
        if f % 100 != 0 {
            w[ch("jawOpen")] = 0.5 + 0.5 * (3.0 * t).sin();
            w[ch("browInnerUp")] = 0.5 + 0.5 * (2.0 * t).cos();
            w[ch("eyeBlinkLeft")] = (f % 180 < 9) as u8 as f32;
        }
        for b in &mut blends {
            changed += b.update(&w) as usize;
        }
    }
    let in_loop = signrt::alloc_stats::thread_allocations() - before;
    assert!(changed > frames / 2, "the face moved: {changed} updates");
    assert_eq!(in_loop, 0, "allocations in the face blend");
}

/// What made the count deterministic: allocations of another thread, made while this one
/// counts, are in the process's count and not in this thread's.
#[test]
fn another_threads_allocations_are_not_counted_on_this_one() {
    let (before, all_before) = (
        signrt::alloc_stats::thread_allocations(),
        signrt::alloc_stats::allocations(),
    );
    std::thread::scope(|s| {
        s.spawn(|| {
            for k in 0..1000u32 {
                std::hint::black_box(Box::new(k));
            }
        });
    });
    let mine = signrt::alloc_stats::thread_allocations() - before;
    let all = signrt::alloc_stats::allocations() - all_before;
    // Spawning the thread allocates here (its handle and stack bookkeeping), a handful at most.
    assert!(mine < 20, "{mine} allocations counted on this thread");
    assert!(
        all >= 1000,
        "the process's count sees the other thread's {all}"
    );
}
