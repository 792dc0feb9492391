//! The face: brows, blinks and the jaw from the face mesh, as weights of the ARKit channels the
//! avatar's face shapes use ([`signrt::face`]): the clip's face track
//! ([`crate::source::SourceClip::face`]).
//!
//! Each is a ratio of distances within the face, so it does not depend on the face's size or
//! place, measured against the signer's own neutral face in the clip (brows: their median
//! height; eyes: their open height, the 90th percentile; mouth: closed):
//!
//! - `eyeBlinkLeft` / `Right`: the lids' gap (159–145, 386–374) over the eye's width (33–133,
//!   263–362): 0 at the signer's open eye, 1 at a fifth of it. ARKit's Left is the signer's own
//!   left eye, as MediaPipe's 263/362/386/374 are.
//! - `browInnerUp`: the inner brows' (107, 336) height above the eyes' corners, over the face's
//!   height (forehead 10 to chin 152), above its median by up to [`BROW_RANGE`];
//!   `browOuterUpLeft` / `Right` the outer brows' (300, 70); `browDownLeft` / `Right` the middle
//!   of each brow (334, 105) below its median.
//! - `jawOpen`: the inner lips' gap (13–14) over the mouth's width (61–291): 0 closed, 1 at
//!   [`JAW_FULL`].
//!
//! Computed on the landmarks as read (a blink lasts three or four frames: the smoothing that
//! suits the hands would flatten it), then lightly smoothed as weights.

use signrt::face::{face_channel, FaceWeights, NEUTRAL_FACE};

use super::normalise::{face_point, median, Track};
use super::smooth::OneEuro;

/// How far (a share of the face's height) a brow moves from neutral to a full raise or frown.
pub const BROW_RANGE: f64 = 0.04;
/// The lips' gap over the mouth's width at which the jaw is fully open.
pub const JAW_FULL: f64 = 0.6;
/// The lids' gap, as a share of the signer's open eye, at which the eye counts as closed.
const CLOSED_SHARE: f64 = 0.2;

/// Smoothing of the weights (per second of a 0 … 1 weight): jitter out, blinks kept.
const WEIGHTS: OneEuro = OneEuro {
    min_cutoff: 3.0,
    beta: 1.0,
    speed_cutoff: 1.0,
};

/// The measures of one frame, before they are weights.
#[derive(Clone, Copy, Debug, Default)]
struct Measures {
    /// `[left, right]` lid gap over eye width.
    eye: [f64; 2],
    /// `[left, right]` inner, outer, middle brow heights over the face's height.
    brow_inner: [f64; 2],
    brow_outer: [f64; 2],
    brow_middle: [f64; 2],
    jaw: f64,
}

fn measure(p: &[glam::DVec3]) -> Measures {
    let at = |n: &str| p[face_point(n)];
    let d = |a: &str, b: &str| at(a).distance(at(b));
    let height = d("10", "152").max(1e-9);
    // "Up" in the face: from the chin to the forehead.
    let up = (at("10") - at("152")) / height;
    let eyes_line = |outer: &str, inner: &str| (at(outer) + at(inner)) * 0.5;
    let eye_centre = [eyes_line("263", "362"), eyes_line("33", "133")];
    let above = |n: &str, side: usize| (at(n) - eye_centre[side]).dot(up) / height;
    Measures {
        eye: [
            d("386", "374") / d("263", "362").max(1e-9),
            d("159", "145") / d("33", "133").max(1e-9),
        ],
        brow_inner: [above("336", 0), above("107", 1)],
        brow_outer: [above("300", 0), above("70", 1)],
        brow_middle: [above("334", 0), above("105", 1)],
        jaw: d("13", "14") / d("61", "291").max(1e-9),
    }
}

/// The face's channel weights on every frame of `face` (the face mesh as read). Frames without
/// the face are neutral.
pub fn face_weights(face: &Track, fps: f64) -> Vec<FaceWeights> {
    let frames = face.points.len();
    let m: Vec<Option<Measures>> = (0..frames)
        .map(|f| face.present[f].then(|| measure(&face.points[f])))
        .collect();
    let seen: Vec<&Measures> = m.iter().flatten().collect();
    if seen.is_empty() {
        return vec![NEUTRAL_FACE; frames];
    }
    let stat = |get: &dyn Fn(&Measures) -> f64, q: f64| {
        let mut v: Vec<f64> = seen.iter().map(|m| get(m)).collect();
        if q == 0.5 {
            median(&mut v)
        } else {
            v.sort_by(f64::total_cmp);
            v[((v.len() - 1) as f64 * q).round() as usize]
        }
    };
    let open = [stat(&|m| m.eye[0], 0.9), stat(&|m| m.eye[1], 0.9)];
    let inner = [
        stat(&|m| m.brow_inner[0], 0.5),
        stat(&|m| m.brow_inner[1], 0.5),
    ];
    let outer = [
        stat(&|m| m.brow_outer[0], 0.5),
        stat(&|m| m.brow_outer[1], 0.5),
    ];
    let middle = [
        stat(&|m| m.brow_middle[0], 0.5),
        stat(&|m| m.brow_middle[1], 0.5),
    ];
    let jaw_closed = stat(&|m| m.jaw, 0.1);
    let ch = |name: &str| face_channel(name).expect("an ARKit channel");
    let channels = [
        ch("eyeBlinkLeft"),
        ch("eyeBlinkRight"),
        ch("browInnerUp"),
        ch("browOuterUpLeft"),
        ch("browOuterUpRight"),
        ch("browDownLeft"),
        ch("browDownRight"),
        ch("jawOpen"),
    ];
    let unit = |x: f64| x.clamp(0.0, 1.0);
    // Per channel, the weights over the clip (neutral where the face is missing).
    let mut tracks: Vec<Vec<f64>> = vec![vec![0.0; frames]; channels.len()];
    for (f, m) in m.iter().enumerate() {
        let Some(m) = m else { continue };
        let blink = |s: usize| {
            let closed = CLOSED_SHARE * open[s];
            unit((open[s] - m.eye[s]) / (open[s] - closed).max(1e-9))
        };
        let values = [
            blink(0),
            blink(1),
            unit(
                ((m.brow_inner[0] - inner[0]) + (m.brow_inner[1] - inner[1])) / (2.0 * BROW_RANGE),
            ),
            unit((m.brow_outer[0] - outer[0]) / BROW_RANGE),
            unit((m.brow_outer[1] - outer[1]) / BROW_RANGE),
            unit((middle[0] - m.brow_middle[0]) / BROW_RANGE),
            unit((middle[1] - m.brow_middle[1]) / BROW_RANGE),
            unit((m.jaw - jaw_closed) / (JAW_FULL - jaw_closed).max(1e-9)),
        ];
        for (t, v) in tracks.iter_mut().zip(values) {
            t[f] = v;
        }
    }
    let dt = 1.0 / fps.max(1.0);
    let mut out = vec![NEUTRAL_FACE; frames];
    for (t, &c) in tracks.iter_mut().zip(&channels) {
        WEIGHTS.filter(t, dt);
        for (o, v) in out.iter_mut().zip(t.iter()) {
            o[c] = v.clamp(0.0, 1.0) as f32;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::pose_solve::normalise::FACE_POINTS;
    use glam::DVec3;

    /// A schematic face (front view, shoulder widths): eyes open, brows at rest, mouth closed;
    /// `blink` closes the left eye, `raise` lifts the inner brows, `open` opens the jaw.
    fn face(blink: f64, raise: f64, open: f64) -> Vec<DVec3> {
        FACE_POINTS
            .iter()
            .map(|&n| {
                let v = |x: f64, y: f64| DVec3::new(x, y, 0.0);
                match n {
                    "10" => v(0.0, 0.9),
                    "152" => v(0.0, 0.3),
                    "234" => v(-0.25, 0.65),
                    "454" => v(0.25, 0.65),
                    "33" => v(-0.18, 0.7),
                    "133" => v(-0.06, 0.7),
                    "263" => v(0.18, 0.7),
                    "362" => v(0.06, 0.7),
                    "159" => v(-0.12, 0.72),
                    "145" => v(-0.12, 0.68),
                    "386" => v(0.12, 0.72 - 0.04 * blink),
                    "374" => v(0.12, 0.68),
                    "13" => v(0.0, 0.47),
                    "14" => v(0.0, 0.47 - 0.12 * open),
                    "0" => v(0.0, 0.49),
                    "17" => v(0.0, 0.43 - 0.12 * open),
                    "61" => v(-0.1, 0.46),
                    "291" => v(0.1, 0.46),
                    "70" => v(-0.2, 0.76),
                    "105" => v(-0.12, 0.78),
                    "107" => v(-0.05, 0.77 + 0.03 * raise),
                    "300" => v(0.2, 0.76),
                    "334" => v(0.12, 0.78),
                    "336" => v(0.05, 0.77 + 0.03 * raise),
                    other => panic!("{other}"),
                }
            })
            .collect()
    }

    #[test]
    fn blinks_brows_and_jaw_come_from_the_face() {
        // 1 s at 25 fps: neutral, a blink of the left eye (frames 8–11), brows raised (14–19),
        // the mouth open (20–24).
        let frames: Vec<Vec<DVec3>> = (0..25)
            .map(|f| {
                let on = |r: std::ops::Range<usize>| if r.contains(&f) { 1.0 } else { 0.0 };
                face(on(8..12), on(14..20), on(20..25))
            })
            .collect();
        let track = Track {
            present: vec![true; frames.len()],
            points: frames,
            has_z: false,
        };
        let w = face_weights(&track, 25.0);
        let c = |n: &str| face_channel(n).unwrap();
        assert!(w[2][c("eyeBlinkLeft")] < 0.05 && w[2][c("eyeBlinkRight")] < 0.05);
        assert!(w[9][c("eyeBlinkLeft")] > 0.8, "{}", w[9][c("eyeBlinkLeft")]);
        assert!(w[9][c("eyeBlinkRight")] < 0.05);
        assert!(w[16][c("browInnerUp")] > 0.8, "{}", w[16][c("browInnerUp")]);
        assert!(w[5][c("browInnerUp")] < 0.1);
        assert!(w[22][c("jawOpen")] > 0.8 && w[5][c("jawOpen")] < 0.05);
        assert!(w
            .iter()
            .flatten()
            .all(|v| v.is_finite() && (0.0..=1.0).contains(v)));
    }
}
