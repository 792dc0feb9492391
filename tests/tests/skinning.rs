//! Skinning quality of the default avatar under every frame of every default entry
//! (`signpack skinning assets/default.sign` prints the same figures; see
//! `packer/src/skin_quality.rs` for the definitions).
//!
//! Before issue 11's weight work (painted MPFB2 weights): edge stretch p99 0.4605, max 5.228
//! (an armpit edge six times its rest length with the arm raised for 帽子), 320 inverted
//! triangles. After smoothing the shoulder, elbow and thumb-web weights: p99 0.4085, max 3.571,
//! 252 inverted triangles, over the 581 entries of then.
//!
//! The 2,204 entries that follow the national dictionary (issue #22) pose the avatar in more
//! ways: p99 0.4125 (0.4095 before the ways between the parts of a compound were quickened:
//! fewer frames in between poses, so the worst percent weighs more), max 3.843 (帽子's start
//! hold, its arm raised over the head as the book draws it, the armpit edge stretched; the 581
//! entries' 帽子 started lower), 296 triangles inverted in some frame (a count over every frame
//! of every clip, so it grows with the clips). The bounds hold those figures: the armpit's
//! weights are what to improve.

use signpack::skin_quality::measure;

const STRETCH_P99_MAX: f32 = 0.413;
const STRETCH_MAX: f32 = 3.85;
const INVERTED_TRIANGLES_MAX: usize = 296;

#[test]
fn default_avatar_skins_within_the_stretch_and_inversion_bounds() {
    let bytes = include_bytes!("../../assets/default.sign");
    let q = measure(bytes, None).expect("the default archive measures");
    print!("{}", q.to_table());
    assert!(q.frames > 10_000, "every frame of every clip: {}", q.frames);
    assert!(q.stretch_p99 <= STRETCH_P99_MAX, "p99 {}", q.stretch_p99);
    assert!(
        q.stretch_max <= STRETCH_MAX,
        "max {} at {:?}",
        q.stretch_max,
        q.worst
    );
    assert!(
        q.inverted_triangles <= INVERTED_TRIANGLES_MAX,
        "{} inverted triangles",
        q.inverted_triangles
    );
}

/// The measure notices a broken avatar: every vertex of the right forearm bound to the left
/// hand tears the arm apart.
#[test]
fn a_torn_avatar_fails_the_bounds() {
    let bytes = include_bytes!("../../assets/default.sign");
    let archive = signrt::format::Archive::open(bytes).unwrap();
    let mut avatar = signrt::Avatar::decode(&archive.avatar_bytes().unwrap().unwrap()).unwrap();
    let s = &avatar.skeleton;
    let (fore, hand) = (s.find("lowerarm_r").unwrap(), s.find("hand_l").unwrap());
    for (j, w) in avatar.mesh.joints.iter_mut().zip(&mut avatar.mesh.weights) {
        if j[0] as usize == fore {
            *j = [hand as u8, 0, 0, 0];
            *w = [255, 0, 0, 0];
        }
    }
    let q = measure(bytes, Some(&avatar)).unwrap();
    assert!(q.stretch_max > STRETCH_MAX * 2.0, "{}", q.stretch_max);
}
