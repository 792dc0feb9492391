//! Grammar on the face and head, on the built-in dictionary: the planner's rules on a set of
//! sentences (Tatoeba's questions and negations among them), and the layer on the avatar — the
//! face and head change, the arms do not.

use signrt::face::face_channel;
use signrt::format::Archive;
use signrt::lexicon::Lexicon;
use signrt::nonmanual::NonManualKind::{self, *};
use signrt::plan::{ItemKind, Plan, PlanOptions};
use signrt::player::Player;
use signrt::signer::Signer;
use signrt::text::{plan_text, TextPlan};

static DICT: &[u8] = include_bytes!("../../assets/default.sign");

fn with_planner<R>(f: impl FnOnce(&Archive, &Lexicon, &mut Player) -> R) -> R {
    let archive = Archive::open(DICT).expect("built-in dictionary");
    let lexicon = Lexicon::parse(archive.lexicon_bytes().expect("lexicon")).expect("lexicon");
    let mut player = Player::new(&archive, None).expect("player");
    f(&archive, &lexicon, &mut player)
}

fn plan(archive: &Archive, lexicon: &Lexicon, player: &mut Player, text: &str) -> TextPlan {
    plan_text(player, lexicon, archive, text, &PlanOptions::default()).expect("plans")
}

fn kinds(p: &Plan) -> Vec<NonManualKind> {
    let mut k: Vec<_> = p.nonmanual.iter().map(|s| s.kind).collect();
    k.sort();
    k.dedup();
    k
}

/// The time of the (first) item whose source text is `word`.
fn item_time(tp: &TextPlan, text: &str, word: &str) -> (f32, f32) {
    let it = tp
        .plan
        .items
        .iter()
        .find(|it| it.kind != ItemKind::Transition && text.get(it.src.clone()) == Some(word))
        .unwrap_or_else(|| panic!("{word:?} in {text:?}"));
    (it.start, it.end())
}

#[test]
fn rules_mark_questions_negation_and_affirmation() {
    // (text, the kinds of span it gets). Sentences marked T are Tatoeba's.
    let cases: &[(&str, &[NonManualKind])] = &[
        ("你去吗？", &[BrowsUp, HeadForward]),
        ("你去吗", &[BrowsUp, HeadForward]),
        ("你去。", &[]),
        ("你去哪里？", &[BrowsDown]),
        ("你叫什么名字？", &[BrowsDown]), // T
        ("你能跳多高？", &[BrowsDown]),   // T
        ("这只表多少钱？", &[BrowsDown]), // T
        ("你知道他是谁吗？", &[BrowsUp, HeadForward]),
        ("你去不去？", &[BrowsUp, HeadForward]),
        ("他是不是老师？", &[BrowsUp, HeadForward]),
        ("你有没有钱？", &[BrowsUp, HeadForward]),
        ("我不喜欢吃肉。", &[HeadShake]),
        ("我不会游泳。", &[HeadShake]),
        ("我没有钱。", &[HeadShake]),
        ("别哭。", &[HeadShake]),
        ("你不去吗？", &[BrowsUp, HeadForward, HeadShake]),
        ("他为什么不来？", &[BrowsDown, HeadShake]),
        ("不客气。", &[]),
        ("没关系。", &[]),
        ("我很不错。", &[]),
        ("是，我去。", &[HeadNod]),
        ("好的。", &[HeadNod]),
        ("对！", &[HeadNod]),               // T
        ("当然，她是正确的。", &[HeadNod]), // T
        ("我是老师。", &[]),
        ("你好。", &[]),
        ("好吗？", &[BrowsUp, HeadForward]),
        ("我明天去北京。", &[]),
    ];
    with_planner(|archive, lexicon, player| {
        for (text, want) in cases {
            let tp = plan(archive, lexicon, player, text);
            assert_eq!(
                &kinds(&tp.plan)[..],
                *want,
                "{text}: {:?}",
                tp.plan.nonmanual
            );
            for s in &tp.plan.nonmanual {
                assert!(s.dur > 0.0 && s.start >= 0.0 && s.end() <= tp.plan.duration + 1e-4);
            }
            assert!(
                tp.plan
                    .nonmanual
                    .windows(2)
                    .all(|w| w[0].start <= w[1].start),
                "sorted"
            );
        }
    });
}

#[test]
fn spans_cover_what_they_scope() {
    with_planner(|archive, lexicon, player| {
        // A question over its clause, through the question mark's pause.
        let text = "我知道，你去吗？";
        let tp = plan(archive, lexicon, player, text);
        let up = tp
            .plan
            .nonmanual
            .iter()
            .find(|s| s.kind == BrowsUp)
            .unwrap();
        assert_eq!(
            up.start,
            item_time(&tp, text, "你").0,
            "from the clause's first sign"
        );
        assert!(
            (up.end() - tp.plan.duration).abs() < 1e-4,
            "to the end of the ？"
        );
        // A head shake over the negator and its predicate, not the object after it.
        let text = "我不去学校。";
        let tp = plan(archive, lexicon, player, text);
        let shake = tp.plan.nonmanual[0];
        assert_eq!(shake.start, item_time(&tp, text, "不").0);
        // A span's end is its start plus its length (f32): the verb's end to the last bit or so.
        assert_close(shake.end(), item_time(&tp, text, "去").1);
        // A negated predicate the dictionary signs as one word (不喜欢): over that word only.
        let text = "我不喜欢吃肉。";
        let tp = plan(archive, lexicon, player, text);
        let shake = tp.plan.nonmanual[0];
        assert_eq!(shake.start, item_time(&tp, text, "不喜欢").0);
        assert_close(shake.end(), item_time(&tp, text, "不喜欢").1);
        // Through a modal to the verb it carries.
        let text = "我不会游泳。";
        let tp = plan(archive, lexicon, player, text);
        assert_close(tp.plan.nonmanual[0].end(), item_time(&tp, text, "游泳").1);
        // A nod over the answer and its pause.
        let text = "是，我去。";
        let tp = plan(archive, lexicon, player, text);
        let nod = tp.plan.nonmanual[0];
        assert_eq!(nod.start, 0.0);
        assert_close(nod.end(), item_time(&tp, text, "，").1);
    });
}

/// Two times equal up to f32 rounding (a microsecond; a frame is 33 ms).
fn assert_close(a: f32, b: f32) {
    assert!((a - b).abs() < 1e-6 * b.abs().max(1.0), "{a} against {b}");
}

fn tatoeba() -> Option<Vec<String>> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/text/tatoeba-cmn-en.tsv");
    match std::fs::read_to_string(&path) {
        Ok(d) => Some(
            d.lines()
                .filter_map(|l| l.split('\t').nth(1))
                .map(str::to_string)
                .collect(),
        ),
        Err(_) => {
            println!("skipped: {} not found", path.display());
            None
        }
    }
}

/// ≥ 95 % of Tatoeba's Chinese sentences ending in ？ or 吗 get a question span; and what the
/// negation rule does over sentences with 不 or 没, as a figure.
#[test]
fn tatoeba_questions_get_a_question_span() {
    let Some(lines) = tatoeba() else { return };
    with_planner(|archive, lexicon, player| {
        let ends_as_question = |l: &str| {
            let l = l.trim_end();
            l.ends_with('？') || l.ends_with('?') || l.ends_with('吗')
        };
        let (mut questions, mut marked, mut wh) = (0usize, 0usize, 0usize);
        let mut missed = Vec::new();
        for l in lines.iter().filter(|l| ends_as_question(l)) {
            let tp = plan(archive, lexicon, player, l);
            let k = kinds(&tp.plan);
            questions += 1;
            if k.contains(&BrowsUp) || k.contains(&BrowsDown) {
                marked += 1;
                wh += k.contains(&BrowsDown) as usize;
            } else if missed.len() < 10 {
                missed.push(l.clone());
            }
        }
        let (mut negated, mut shaken) = (0usize, 0usize);
        for l in lines
            .iter()
            .filter(|l| l.contains('不') || l.contains('没'))
            .step_by(4)
        {
            let tp = plan(archive, lexicon, player, l);
            negated += 1;
            shaken += kinds(&tp.plan).contains(&HeadShake) as usize;
        }
        let share = marked as f64 / questions as f64;
        println!(
            "Tatoeba: {marked} of {questions} questions marked ({:.1} %; {wh} as wh-questions); \
             {shaken} of {negated} sentences with 不/没 (every 4th) get a head shake",
            100.0 * share
        );
        assert!(questions > 1000, "the corpus has its questions");
        assert!(share >= 0.95, "{:.3}; missed: {missed:?}", share);
        assert!(
            shaken as f64 >= 0.6 * negated as f64,
            "{shaken} of {negated}"
        );
    });
}

/// The avatar's arm joints: every joint below a clavicle.
fn arm_joints(s: &signrt::Skeleton) -> Vec<usize> {
    (0..s.len())
        .filter(|&j| {
            let mut a = Some(j);
            while let Some(k) = a {
                if s.name(k).to_ascii_lowercase().starts_with("clavicle") {
                    return true;
                }
                a = s.parent(k);
            }
            false
        })
        .collect()
}

/// Samples `tp` at 30 fps through the signer (as `signrt play` does): per frame the palette,
/// the face and the head joint's world rotation.
fn frames(
    signer: &mut Signer,
    plan: &Plan,
) -> Vec<(
    Vec<signrt::Transform>,
    signrt::face::FaceWeights,
    glam::Quat,
)> {
    let head = signer.avatar.skeleton.find("head").expect("head joint");
    let n = (plan.duration * 30.0).ceil() as usize;
    (0..n)
        .map(|k| {
            let t = k as f32 / 30.0;
            signer.set_clock(t);
            signer.sample(plan, t).unwrap();
            let palette = signer.skin().to_vec();
            // World rotation of the head from the palette and the bind pose.
            let bind = signer.avatar.inverse_bind[head].inverse();
            let world = palette[head].mul(&bind);
            (palette, *signer.face(), world.rotation)
        })
        .collect()
}

#[test]
fn the_layer_moves_face_and_head_and_leaves_the_arms() {
    let archive = Archive::open(DICT).unwrap();
    let mut signer = Signer::new(&archive).unwrap();
    let arms = arm_joints(&signer.avatar.skeleton);
    assert!(arms.len() > 30, "both arms and hands: {}", arms.len());
    let brow = face_channel("browInnerUp").unwrap();
    for text in ["你去吗？", "我不喜欢吃肉。", "是，我去。", "你叫什么名字？"]
    {
        let tp = signer.plan_glossed(text, 1.0).unwrap();
        assert!(!tp.plan.nonmanual.is_empty(), "{text}");
        let mut bare = tp.plan.clone();
        bare.nonmanual.clear();
        let with = frames(&mut signer, &tp.plan);
        let without = frames(&mut signer, &bare);
        let mut head_deg = 0.0f32;
        let mut face = 0.0f32;
        for (k, (a, b)) in with.iter().zip(&without).enumerate() {
            for &j in &arms {
                assert_eq!(a.0[j], b.0[j], "{text}: arm joint {j} at frame {k}");
            }
            head_deg = head_deg.max(a.2.angle_between(b.2).to_degrees());
            for (x, y) in a.1.iter().zip(&b.1) {
                face = face.max((x - y).abs());
            }
            assert!(a.1[brow] >= b.1[brow], "a layer raises, never lowers");
        }
        println!("{text}: head turns up to {head_deg:.1}° more, a face weight up to {face:.2}");
        let nods_or_shakes = tp
            .plan
            .nonmanual
            .iter()
            .any(|s| s.kind != BrowsUp && s.kind != BrowsDown);
        if nods_or_shakes {
            assert!(head_deg > 4.0, "{text}: the head moves ({head_deg}°)");
        }
        let brows = tp
            .plan
            .nonmanual
            .iter()
            .any(|s| s.kind == BrowsUp || s.kind == BrowsDown);
        if brows {
            assert!(face > 0.5, "{text}: the brows move ({face})");
        }
    }
}

/// What the pixel test of issue 13 checks on frames, on the weights and joints: 你去吗？ and 你去。
/// sign the same hands; the question raises the brows and tilts the head.
#[test]
fn a_question_differs_from_the_statement_only_in_face_and_head() {
    let archive = Archive::open(DICT).unwrap();
    let mut signer = Signer::new(&archive).unwrap();
    let arms = arm_joints(&signer.avatar.skeleton);
    let q = signer.plan_glossed("你去吗？", 1.0).unwrap();
    let s = signer.plan_glossed("你去。", 1.0).unwrap();
    assert_eq!(q.plan.duration, s.plan.duration, "the same manual timeline");
    let (fq, fs) = (frames(&mut signer, &q.plan), frames(&mut signer, &s.plan));
    let up = face_channel("browOuterUpLeft").unwrap();
    let (mut brows, mut head) = (0usize, 0usize);
    for (a, b) in fq.iter().zip(&fs) {
        for &j in &arms {
            assert_eq!(a.0[j], b.0[j], "arm joint {j}");
        }
        brows += (a.1[up] > b.1[up] + 0.3) as usize;
        head += (a.2.angle_between(b.2).to_degrees() > 5.0) as usize;
        assert!(b.1[up] == 0.0, "no brow raise in the statement");
    }
    println!(
        "{} frames: brows raised in {brows}, head forward > 5° in {head}",
        fq.len()
    );
    assert!(
        brows * 10 >= fq.len() * 7,
        "brows up over most of the question"
    );
    assert!(
        head * 10 >= fq.len() * 7,
        "head forward over most of the question"
    );
}
