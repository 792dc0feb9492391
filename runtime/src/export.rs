//! BVH export of a composed sentence, for inspection in BVH tools.
//!
//! Every joint gets the channels `Xposition Yposition Zposition Zrotation Xrotation Yrotation`.
//! Positions are the joint's full local translation in centimetres (they replace `OFFSET`, which
//! holds the rest translation, as 6-channel BVH files do). Rotations are intrinsic Z, X, Y Euler
//! angles in degrees: `R = Rz(z) · Rx(x) · Ry(y)`. BVH has no rest rotation, so the angles are of
//! the full local rotation. A joint without children gets a zero-length `End Site`. Several roots
//! are written as several `ROOT` blocks.

use std::fmt::Write;

use glam::{DMat3, DQuat};

use crate::format::ArchiveError;
use crate::plan::Plan;
use crate::player::Player;
use crate::skeleton::{Skeleton, Transform};

/// Metres → BVH centimetres.
const CM: f64 = 100.0;

/// Intrinsic ZXY Euler angles (radians) of `q`: `q = Rz(z)·Rx(x)·Ry(y)`, returned as `[z, x, y]`.
/// In f64, so the written angles round-trip to well below 1e-4 rad.
pub fn quat_to_zxy(q: glam::Quat) -> [f64; 3] {
    let q = DQuat::from_xyzw(q.x as f64, q.y as f64, q.z as f64, q.w as f64).normalize();
    let m = DMat3::from_quat(q);
    // m.col(c)[r] is row r, column c.
    let (m00, m01, m10, m11) = (m.x_axis.x, m.y_axis.x, m.x_axis.y, m.y_axis.y);
    let (m20, m21, m22) = (m.x_axis.z, m.y_axis.z, m.z_axis.z);
    let x = m21.clamp(-1.0, 1.0).asin();
    if m21.abs() < 1.0 - 1e-12 {
        [(-m01).atan2(m11), x, (-m20).atan2(m22)]
    } else {
        // Gimbal lock (x = ±90°): only z ± y is defined; put it all in z.
        [m10.atan2(m00), x, 0.0]
    }
}

/// The rotation of intrinsic ZXY angles `[z, x, y]` (radians).
pub fn zxy_to_quat(a: [f64; 3]) -> DQuat {
    DQuat::from_rotation_z(a[0]) * DQuat::from_rotation_x(a[1]) * DQuat::from_rotation_y(a[2])
}

fn children(skeleton: &Skeleton, j: usize) -> impl Iterator<Item = usize> + '_ {
    (j + 1..skeleton.len()).filter(move |&c| skeleton.parent(c) == Some(j))
}

fn write_joint(out: &mut String, skeleton: &Skeleton, j: usize, depth: usize) {
    let pad = "\t".repeat(depth);
    let kw = if skeleton.parent(j).is_none() {
        "ROOT"
    } else {
        "JOINT"
    };
    let o = skeleton.rest()[j].translation;
    let _ = writeln!(out, "{pad}{kw} {}", skeleton.name(j).replace(' ', "_"));
    let _ = writeln!(out, "{pad}{{");
    let _ = writeln!(
        out,
        "{pad}\tOFFSET {:.6} {:.6} {:.6}",
        o.x as f64 * CM,
        o.y as f64 * CM,
        o.z as f64 * CM
    );
    let _ = writeln!(
        out,
        "{pad}\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
    );
    let mut any = false;
    for c in children(skeleton, j) {
        any = true;
        write_joint(out, skeleton, c, depth + 1);
    }
    if !any {
        let _ = writeln!(out, "{pad}\tEnd Site\n{pad}\t{{\n{pad}\t\tOFFSET 0 0 0\n{pad}\t}}");
    }
    let _ = writeln!(out, "{pad}}}");
}

/// The hierarchy in BVH joint order (depth first from each root), which differs from the
/// skeleton's order when siblings' subtrees interleave.
fn bvh_order(skeleton: &Skeleton) -> Vec<usize> {
    fn visit(s: &Skeleton, j: usize, out: &mut Vec<usize>) {
        out.push(j);
        for c in children(s, j) {
            visit(s, c, out);
        }
    }
    let mut out = Vec::with_capacity(skeleton.len());
    for r in (0..skeleton.len()).filter(|&j| skeleton.parent(j).is_none()) {
        visit(skeleton, r, &mut out);
    }
    out
}

fn write_frame(out: &mut String, order: &[usize], pose: &[Transform]) {
    let mut first = true;
    for &j in order {
        let t = pose[j].translation;
        let [z, x, y] = quat_to_zxy(pose[j].rotation);
        for v in [
            t.x as f64 * CM,
            t.y as f64 * CM,
            t.z as f64 * CM,
            z.to_degrees(),
            x.to_degrees(),
            y.to_degrees(),
        ] {
            if !first {
                out.push(' ');
            }
            first = false;
            // Six decimals: 1e-6° and 1e-6 cm, far below what any viewer shows.
            let _ = write!(out, "{:.6}", if v == 0.0 { 0.0 } else { v });
        }
    }
    out.push('\n');
}

/// BVH text of `frames` (local poses on `skeleton`, each at least `skeleton.len()` long) at
/// `fps` frames per second.
pub fn write_bvh<P: AsRef<[Transform]>>(
    skeleton: &Skeleton,
    frames: impl IntoIterator<Item = P>,
    fps: f32,
) -> String {
    let order = bvh_order(skeleton);
    let mut motion = String::new();
    let mut count = 0usize;
    for f in frames {
        write_frame(&mut motion, &order, f.as_ref());
        count += 1;
    }
    let mut out = String::from("HIERARCHY\n");
    for r in (0..skeleton.len()).filter(|&j| skeleton.parent(j).is_none()) {
        write_joint(&mut out, skeleton, r, 0);
    }
    let _ = writeln!(out, "MOTION\nFrames: {count}");
    let _ = writeln!(out, "Frame Time: {:.8}", 1.0 / fps.max(1e-3) as f64);
    out.push_str(&motion);
    out
}

/// The number of frames [`export_plan_bvh`] writes: `floor(duration · fps) + 1` (frame 0 at
/// t = 0, the last at or before the end).
pub fn plan_frame_count(plan: &Plan, fps: f32) -> usize {
    (plan.duration as f64 * fps as f64 + 1e-6).floor() as usize + 1
}

/// The whole plan sampled at `fps` as BVH text (`signrt export`).
pub fn export_plan_bvh(player: &mut Player, plan: &Plan, fps: f32) -> Result<String, ArchiveError> {
    let fps = if fps.is_finite() && fps > 0.0 {
        fps
    } else {
        30.0
    };
    let n = plan_frame_count(plan, fps);
    let mut frames = Vec::with_capacity(n);
    for f in 0..n {
        player.pose_at(plan, f as f32 / fps)?;
        frames.push(player.local().to_vec());
    }
    Ok(write_bvh(player.skeleton(), frames, fps))
}
