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
//! arm is abducted. RULA's bands are steps; the generator compares candidate elbows that differ by
//! a few degrees, so [`upper_arm_score`] runs linearly between the bands' middles (10°, 32.5°,
//! 67.5°, 112.5° score 1, 2, 3, 4; beyond, one more point per 22.5°) and ramps the abduction point
//! in from 20° to 45° out from the body's side. A hanging arm scores 1, one lifted to shoulder
//! height about 3.5. The generator trades these points against degrees of hand orientation at
//! [`ORIENTATION_DEG_PER_POINT`], so an elbow is lifted only where that buys the hand a lot.

use glam::DVec3;

/// The upper arm's angle from hanging (degrees) at which the continuous score is 1, 2, 3, 4:
/// the middles of RULA's upper-arm bands (0–20°, 20–45°, 45–90°, 90–135° taken for the last).
const BAND_MIDDLES_DEG: [f64; 4] = [10.0, 32.5, 67.5, 112.5];
/// Past the last middle, one more point per this many degrees.
const STEEP_DEG_PER_POINT: f64 = 22.5;
/// RULA's "+1 if the upper arm is abducted", ramped in over this range of the upper arm's angle
/// out from the body's side (degrees, in the front view).
const ABDUCTION_RAMP_DEG: (f64, f64) = (20.0, 45.0);
/// Degrees of hand orientation error one point of [`upper_arm_score`] is worth to the generator:
/// lifting the elbow from hanging (1) to 45° (about 2.4) must buy more than 40° of orientation.
pub const ORIENTATION_DEG_PER_POINT: f64 = 30.0;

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
    let m = BAND_MIDDLES_DEG;
    let raised = if elevation <= m[0] {
        1.0
    } else if elevation >= m[3] {
        4.0 + (elevation - m[3]) / STEEP_DEG_PER_POINT
    } else {
        let k = (0..3).find(|&k| elevation < m[k + 1]).unwrap_or(2);
        1.0 + k as f64 + (elevation - m[k]) / (m[k + 1] - m[k])
    };
    let (a0, a1) = ABDUCTION_RAMP_DEG;
    let abducted =
        ((upper_arm_abduction_deg(shoulder, elbow, side) - a0) / (a1 - a0)).clamp(0.0, 1.0);
    raised + abducted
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
        assert_eq!(upper_arm_score(s, at(0.0), -1.0), 1.0);
        assert_eq!(upper_arm_score(s, at(10.0), -1.0), 1.0);
        for (deg, band) in [(20.0, 1.0), (45.0, 2.0), (90.0, 3.0), (120.0, 4.0)] {
            // Within a point of RULA's own (stepped) score at that angle.
            let got = upper_arm_score(s, at(deg), -1.0);
            assert!((got - band).abs() <= 1.0, "{deg}°: {got}");
        }
        let mut last = 0.0;
        for deg in (0..=170).step_by(5) {
            let got = upper_arm_score(s, at(deg as f64), -1.0);
            assert!(got >= last, "{deg}°");
            last = got;
        }
        // Abduction adds up to one point (fully from 45° out).
        let a = 50f64.to_radians();
        let side_out = DVec3::new(-a.sin(), -a.cos(), 0.0) * 0.25;
        let forward = DVec3::new(0.0, -a.cos(), a.sin()) * 0.25;
        let d = upper_arm_score(s, side_out, -1.0) - upper_arm_score(s, forward, -1.0);
        assert!((d - 1.0).abs() < 1e-9, "{d}");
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
