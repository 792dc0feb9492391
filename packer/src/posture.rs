//! Arm posture, defined once (issue #10): the measures `signpack check` reports, the same
//! measures taken on real signers' landmarks, and the cost the generator weighs when it places an
//! elbow. Like [`crate::metric`] for the codec's error, nothing else defines them.
//!
//! # Measures
//! - **Elbow rise** (the figure): `(elbow height − shoulder height) / shoulder width`, the
//!   shoulder width being the distance between the two upper-arm joints in the front view (for
//!   MediaPipe landmarks: between the shoulder points). Negative: the elbow below the shoulder.
//!   It depends on the body's proportions: a hanging elbow measures minus the upper arm's length
//!   in shoulder widths, −0.68 on the default avatar (upper arm 0.228 m, shoulders 0.335 m apart)
//!   and about −0.98 on the real signers of `../shared/data/pose`.
//! - **Upper-arm rise**: `(elbow height − shoulder height) / upper-arm length`, the cosine of the
//!   upper arm's angle from straight up, negated: −1 hanging, 0 horizontal, 1 straight up. The
//!   same arm posture measures the same on any body, so this is the figure compared with real
//!   signers and held by the targets.
//!
//! # Cost
//! The upper-arm score of RULA (McAtamney & Corlett, "RULA: a survey method for the
//! investigation of work-related upper limb disorders", Applied Ergonomics 24(2), 1993): 1 for an
//! upper arm within 20° of hanging, 2 for 20–45°, 3 for 45–90°, 4 above 90°, one more when the
//! arm is abducted. Real signers work in the second band (their upper arm's median is about 30°
//! from hanging), so the first two bands are taken as one (see [`BAND_EDGES_DEG`]). RULA's bands
//! are steps; the generator compares candidate elbows a few degrees apart, so [`upper_arm_score`]
//! smooths each step over the 20° below its band edge (the abduction point likewise, up to 35°
//! out from the side), and adds a slope of one point per
//! [`SLOPE_DEG_PER_POINT`] degrees so that within a band the lower elbow still wins. A hanging arm
//! scores 1, one 30° forward 1.5, 40° forward 2.3, raised forward to shoulder height 4.0, out to
//! the side there 5.0.
//! The generator trades these points against degrees of hand orientation at
//! [`ORIENTATION_DEG_PER_POINT`]: lifting the elbow from 40° to 100° has to buy the hand more than
//! 70° of orientation, from hanging to 30° more than 20°.

use glam::DVec3;

/// RULA's upper-arm band edges counted: the upper arm's angle from hanging, degrees, past which
/// the score steps up by one. RULA's first edge (20°) is left out: real signers hold the upper
/// arm about 30° from hanging (upper-arm rise −0.88, the median of the signing samples of
/// `../shared/data/pose`, see `signpack check
/// --real-pose`), so signing's ordinary posture lies in RULA's second band, and a step at 20°
/// would pin the elbow to the side where a signer's rises a little.
const BAND_EDGES_DEG: [f64; 2] = [45.0, 90.0];
/// Each step of the score is a smooth ramp over twice this many degrees up to its edge: from the
/// edge on, the score is RULA's next band's, as RULA has it.
const STEP_HALF_WIDTH_DEG: f64 = 10.0;
/// RULA's "+1 if the upper arm is abducted": the upper arm's angle out from the body's side (in
/// the front view) from which the point is given whole, degrees (ramped in over the 20° before:
/// an elbow slightly out, as a relaxed arm hangs, costs nothing).
const ABDUCTION_EDGE_DEG: f64 = 35.0;
/// Within a band, one more point per this many degrees of elevation.
const SLOPE_DEG_PER_POINT: f64 = 90.0;
/// The elbow's distance lateral of its own sternoclavicular joint over which
/// [`across_midline_score`]'s point ramps in, metres.
const MIDLINE_RAMP_M: f64 = 0.06;
/// Degrees of hand orientation error one point of [`upper_arm_score`] is worth to the generator.
pub const ORIENTATION_DEG_PER_POINT: f64 = 40.0;

/// A smooth step 0 → 1 that ends at `edge` (smoothstep over the 2·[`STEP_HALF_WIDTH_DEG`]
/// before it).
fn step(x: f64, edge: f64) -> f64 {
    let u = ((x - edge) / (2.0 * STEP_HALF_WIDTH_DEG) + 1.0).clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}

/// The elbow rise: `(elbow height − shoulder height) / shoulder width` (+Y up).
pub fn elbow_rise(shoulder: DVec3, elbow: DVec3, shoulder_width: f64) -> f64 {
    (elbow.y - shoulder.y) / shoulder_width.max(1e-9)
}

/// The distance between the upper-arm joints in the front view (X and Y only).
pub fn shoulder_width(left: DVec3, right: DVec3) -> f64 {
    (left - right).truncate().length()
}

/// The elbow's height above the shoulder in upper-arm lengths: −cos of the upper arm's angle from
/// straight down (−1 hanging, 0 horizontal, 1 straight up).
pub fn upper_arm_rise(shoulder: DVec3, elbow: DVec3) -> f64 {
    let d = elbow - shoulder;
    d.y / d.length().max(1e-9)
}

/// The upper arm's angle from hanging straight down, degrees.
pub fn upper_arm_elevation_deg(shoulder: DVec3, elbow: DVec3) -> f64 {
    upper_arm_rise(shoulder, elbow)
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
        .mul_add(-1.0, 180.0)
}

/// How far the upper arm points out from the body's side in the front view, degrees (negative:
/// across the body). `side` is +1 for the left arm (+X), −1 for the right.
pub fn upper_arm_abduction_deg(shoulder: DVec3, elbow: DVec3, side: f64) -> f64 {
    let d = elbow - shoulder;
    (d.x * side).atan2(-d.y).to_degrees()
}

/// RULA's upper-arm score, continuous (see the module docs): 1 for a hanging arm, rising with
/// the upper arm's elevation, plus up to one point for abduction.
pub fn upper_arm_score(shoulder: DVec3, elbow: DVec3, side: f64) -> f64 {
    let elevation = upper_arm_elevation_deg(shoulder, elbow);
    let bands: f64 = BAND_EDGES_DEG.iter().map(|&e| step(elevation, e)).sum();
    let abducted = step(
        upper_arm_abduction_deg(shoulder, elbow, side),
        ABDUCTION_EDGE_DEG,
    );
    1.0 + bands + abducted + elevation / SLOPE_DEG_PER_POINT
}

/// RULA's "+1 if the arm works across the midline of the body" (its lower-arm adjustment), for
/// the elbow: a point when the elbow has crossed in front of its own sternoclavicular joint
/// (`pivot`) toward the other side, ramped in over the [`MIDLINE_RAMP_M`] before. An elbow
/// there lays the arm across the chest and, raised, across the face, which a signer keeps in
/// view. `side` is +1 for the left arm (+X), −1 for the right.
pub fn across_midline_score(pivot: DVec3, elbow: DVec3, side: f64) -> f64 {
    let lateral = (elbow.x - pivot.x) * side;
    let u = (1.0 - lateral / MIDLINE_RAMP_M).clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}

/// Values' `q` quantile by nearest rank (`q` in 0..=1); NaN for none.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let k = ((sorted.len() as f64 * q).ceil() as usize).clamp(1, sorted.len());
    sorted[k - 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measures_of_known_arms() {
        let s = DVec3::new(-0.17, 1.34, 0.0);
        let down = s + DVec3::new(0.0, -0.228, 0.0);
        assert!((elbow_rise(s, down, 0.335) + 0.228 / 0.335).abs() < 1e-12);
        assert!((upper_arm_rise(s, down) + 1.0).abs() < 1e-12);
        assert!(upper_arm_elevation_deg(s, down).abs() < 1e-9);
        let forward = s + DVec3::new(0.0, 0.0, 0.228);
        assert!(upper_arm_rise(s, forward).abs() < 1e-12);
        assert!((upper_arm_elevation_deg(s, forward) - 90.0).abs() < 1e-9);
        // The right arm out to its side (−X) is abducted; across the body it is not.
        let out = s + DVec3::new(-0.1, -0.2, 0.0);
        assert!(upper_arm_abduction_deg(s, out, -1.0) > 25.0);
        assert!(upper_arm_abduction_deg(s, out, 1.0) < -25.0);
        assert_eq!(
            shoulder_width(DVec3::new(0.17, 1.3, 0.1), DVec3::new(-0.17, 1.3, -0.2)),
            0.34
        );
    }

    #[test]
    fn the_score_follows_rulas_bands_and_rises_with_the_elbow() {
        let s = DVec3::ZERO;
        let at = |deg: f64| {
            let r = deg.to_radians();
            s + DVec3::new(0.0, -r.cos(), r.sin()) * 0.25
        };
        let score = |deg: f64| upper_arm_score(s, at(deg), -1.0);
        assert!((score(0.0) - 1.0).abs() < 1e-12);
        // Away from the band edges, RULA's own score (its first two bands as one) plus the slope.
        for (deg, band) in [(5.0, 1.0), (20.0, 1.0), (60.0, 2.0), (120.0, 3.0)] {
            let want = band + deg / SLOPE_DEG_PER_POINT;
            assert!((score(deg) - want).abs() < 1e-9, "{deg}°: {}", score(deg));
        }
        // The next band's score from each edge on, half of it 10° before, and never falling.
        for (deg, band) in [(45.0, 2.0), (35.0, 1.5), (90.0, 3.0), (80.0, 2.5)] {
            assert!(
                (score(deg) - band - deg / SLOPE_DEG_PER_POINT).abs() < 1e-9,
                "{deg}"
            );
        }
        let mut last = 0.0;
        for deg in 0..=170 {
            let got = score(deg as f64);
            assert!(got > last, "{deg}°");
            last = got;
        }
        // Abduction adds up to one point.
        let a = 50f64.to_radians();
        let side_out = DVec3::new(-a.sin(), -a.cos(), 0.0) * 0.25;
        let forward = DVec3::new(0.0, -a.cos(), a.sin()) * 0.25;
        let d = upper_arm_score(s, side_out, -1.0) - upper_arm_score(s, forward, -1.0);
        assert!((d - 1.0).abs() < 1e-9, "{d}");
    }

    #[test]
    fn an_elbow_across_the_midline_costs_a_point() {
        let pivot = DVec3::new(-0.02, 1.45, 0.0);
        let at = |x: f64| across_midline_score(pivot, DVec3::new(x, 1.3, 0.15), -1.0);
        // The right elbow out at its side costs nothing; in front of the sternum, a point.
        assert_eq!(at(-0.2), 0.0);
        assert_eq!(at(pivot.x - MIDLINE_RAMP_M), 0.0);
        assert_eq!(at(pivot.x), 1.0);
        assert_eq!(at(0.1), 1.0);
        assert!((at(pivot.x - MIDLINE_RAMP_M / 2.0) - 0.5).abs() < 1e-12);
        // Mirrored for the left arm.
        let left = DVec3::new(0.02, 1.45, 0.0);
        assert_eq!(
            across_midline_score(left, DVec3::new(0.2, 1.3, 0.1), 1.0),
            0.0
        );
        assert_eq!(
            across_midline_score(left, DVec3::new(-0.1, 1.3, 0.1), 1.0),
            1.0
        );
    }

    #[test]
    fn quantiles_by_nearest_rank() {
        let v = [5.0, 1.0, 3.0, 2.0, 4.0];
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert_eq!(quantile(&v, 0.9), 5.0);
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert!(quantile(&[], 0.5).is_nan());
    }
}
