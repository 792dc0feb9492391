//! The per-frame path allocates nothing: a counting global allocator (per test binary, hence its
//! own file) sees zero allocations while a prepared plan is sampled at 60 fps, with its
//! non-manual layer, the life layer and the face.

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
    let prepared = player.prepare(&p).unwrap();
    assert!(prepared.all_cached);
    let frames = (p.duration * 60.0).ceil() as usize + 30;
    assert!(frames > 60);

    let before = signrt::alloc_stats::allocations();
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
    let in_loop = signrt::alloc_stats::allocations() - before;

    assert!(checksum.is_finite());
    assert_eq!(in_loop, 0, "allocations in the frame loop");

    // The counter is live: one boxed value is one allocation.
    let before = signrt::alloc_stats::allocations();
    let b = std::hint::black_box(Box::new(checksum));
    let boxed = signrt::alloc_stats::allocations() - before;
    drop(b);
    assert_eq!(boxed, 1);
}
