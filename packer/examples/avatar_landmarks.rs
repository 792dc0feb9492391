//! Measures where a landmark model (MediaPipe Holistic) sees the avatar's shoulders and face, the
//! numbers in `signpack::import::pose_solve::avatar`. Three steps:
//!
//! ```sh
//! cargo run --release -p signpack --example avatar_landmarks -- write /tmp/idle.sign
//! xvfb-run -a target/release/signrt play --headless --dict /tmp/idle.sign --no-subtitle \
//!     --fps 5 --out /tmp/idle/ idle
//! /work/venv-pose/bin/python packer/examples/avatar_landmarks.py /tmp/idle/frame00002.png > /tmp/idle.json
//! cargo run --release -p signpack --example avatar_landmarks -- measure /tmp/idle.json
//! ```
//!
//! `write` makes an archive whose one word, `idle`, holds the rig's idle pose (arms hanging; with
//! `--rest` the rig's rest pose, the A-pose, and `measure ... --rest` measures that);
//! the picture is rendered at the player's default size (480×800) and front view; `measure`
//! unprojects the landmarks with that camera at the shoulders' depth (shoulders) and 10 cm in
//! front of the head joint (face), and prints them against the rig's joints.

use glam::{DVec3, Vec2, Vec3};
use signpack::generate::{Rig, Side};
use signpack::source::SourceClip;

const AVATAR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../assets/avatar/mpfb2-body.srav"
);
const SIZE: (f32, f32) = (480.0, 800.0);

fn rig() -> (Vec<u8>, signrt::Skeleton, Rig) {
    let bytes = std::fs::read(AVATAR).expect("the committed avatar");
    let skeleton = signrt::Avatar::decode(&bytes).expect("avatar").skeleton;
    let rig = Rig::new(&skeleton).expect("the generator's rig");
    (bytes, skeleton, rig)
}

fn write(out: &str, pose: &str) {
    let (bytes, skeleton, rig) = rig();
    let n = 10;
    let rotations = match pose {
        "rest" => rig.rest_rotation.clone(),
        _ => rig.idle_rotation(),
    };
    let clip = SourceClip {
        frame_time: 0.1,
        rotations: vec![rotations; n],
        translations: vec![rig.rest_translation.clone(); n],
        rotation_dofs: vec![Vec::new(); n],
        translation_channels: vec![false; rig.parents.len()],
        face: None,
    };
    let coded = signpack::compress::compress_clip(&skeleton, &clip, &Default::default())
        .expect("a still clip codes");
    let mut writer = signrt::format::ArchiveWriter::new(skeleton);
    writer.clips = vec![signrt::format::ClipRecord {
        gloss: "idle".into(),
        part_of_speech: String::new(),
        frame_count: n as u16,
        span: (0, n as u16 - 1),
        data: coded.bytes,
    }];
    let dict = signpack::dictionary::Dictionary {
        entries: vec![signpack::dictionary::Entry::recorded(
            "idle",
            std::path::PathBuf::new(),
            false,
        )],
        avatar: None,
        synonyms: Vec::new(),
        function_words: Vec::new(),
        review_path: None,
        reviews: Default::default(),
        recording_notes: Vec::new(),
    };
    writer.lexicon = Some(signpack::lexicon_build::build_lexicon(&dict).expect("lexicon"));
    writer.avatar = Some(bytes);
    std::fs::write(out, writer.to_bytes().expect("archive")).expect("writing the archive");
    eprintln!("wrote {out}: render its word `idle` and run avatar_landmarks.py on a frame");
}

/// The world point on the plane `z = z0` that the front camera shows at pixel `(x, y)`.
fn unproject(x: f32, y: f32, z0: f32) -> Vec3 {
    let camera = signrt::render::Camera::front();
    let inv = camera.view_proj(SIZE.0 / SIZE.1).inverse();
    let ndc = Vec2::new(x / SIZE.0 * 2.0 - 1.0, 1.0 - y / SIZE.1 * 2.0);
    let a = inv.project_point3(ndc.extend(-1.0));
    let b = inv.project_point3(ndc.extend(1.0));
    a + (b - a) * ((z0 - a.z) / (b.z - a.z))
}

fn measure(path: &str, rest: bool) {
    let (_, _, rig) = rig();
    let world = rig.fk(&if rest {
        rig.rest_rotation.clone()
    } else {
        rig.idle_rotation()
    });
    let text = std::fs::read_to_string(path).expect("the landmarks JSON");
    let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let at = |name: &str, z: f64| -> DVec3 {
        let p = &v[name];
        let (x, y) = (p[0].as_f64().expect("x"), p[1].as_f64().expect("y"));
        unproject(x as f32, y as f32, z as f32).as_dvec3()
    };
    let (l, r) = (
        world[rig.arm(Side::Left).upperarm].1,
        world[rig.arm(Side::Right).upperarm].1,
    );
    let mid = (l + r) * 0.5;
    let (ml, mr) = (at("LEFT_SHOULDER", l.z), at("RIGHT_SHOULDER", r.z));
    println!(
        "shoulder joints {:.4} m apart; MediaPipe's shoulders {:.4} m apart: share {:.3}, {:+.4} m \
         above the joints",
        l.distance(r),
        ml.distance(mr),
        ml.distance(mr) / l.distance(r),
        (ml.y + mr.y) * 0.5 - mid.y
    );
    let head = world[rig.head].1;
    println!(
        "head joint {:.4} m above the shoulders' midpoint",
        head.y - mid.y
    );
    for (what, points) in [
        ("chin", &["152"][..]),
        ("mouth", &["13", "14"]),
        ("eyes", &["33", "133", "263", "362"]),
        ("forehead", &["10"]),
    ] {
        let p = points
            .iter()
            .map(|k| at(&format!("face{k}"), head.z + 0.10))
            .sum::<DVec3>()
            / points.len() as f64;
        let d = p - head;
        println!(
            "{what:9} {points:?}: ({:.4}, {:.4}) m from the head joint",
            d.x, d.y
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["write", out] => write(out, "idle"),
        ["write", out, "--rest"] => write(out, "rest"),
        ["measure", json] => measure(json, false),
        ["measure", json, "--rest"] => measure(json, true),
        _ => {
            eprintln!(
                "usage: avatar_landmarks write OUT.sign [--rest] | measure LANDMARKS.json [--rest]"
            );
            std::process::exit(2);
        }
    }
}
