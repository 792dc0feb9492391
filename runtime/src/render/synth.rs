//! Procedural skinned meshes for tests and demos until the converted avatar lands: a jointed
//! tube of any joint count (joint indices up to 63, blended up to four influences) and a box man
//! of human size (1.75 m) with arms, hands and a few fingers.
//!
//! All triangles wind counter-clockwise seen from outside.

use crate::mesh::SkinnedMesh;
use crate::skeleton::{skinning_palette, Skeleton, Transform};
use glam::{Quat, Vec3};

const SHIRT: [u8; 4] = [52, 64, 92, 255];
const SKIN: [u8; 4] = [224, 172, 140, 255];
const TROUSERS: [u8; 4] = [40, 40, 46, 255];

fn t(x: f32, y: f32, z: f32) -> Transform {
    Transform {
        rotation: Quat::IDENTITY,
        translation: Vec3::new(x, y, z),
    }
}

/// Append an axis-aligned (in bind pose) box with flat normals, rigidly bound to `joint`.
pub fn add_box(mesh: &mut SkinnedMesh, center: Vec3, half: Vec3, joint: u8, color: [u8; 4]) {
    // Each face: normal, and two tangent axes u, v with u × v = normal (so CCW from outside).
    let faces = [
        (Vec3::X, Vec3::Y, Vec3::Z),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::Z, Vec3::X),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::Y, Vec3::X),
    ];
    for (n, u, v) in faces {
        let base = mesh.positions.len() as u16;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let p = center + (n + u * su + v * sv) * half;
            mesh.positions.push(p.to_array());
            mesh.normals.push(n.to_array());
            mesh.colors.push(color);
            mesh.joints.push([joint, 0, 0, 0]);
            mesh.weights.push([255, 0, 0, 0]);
        }
        mesh.indices
            .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }
}

/// One ring of a tube: position along the axis (0..1) and its skinning influences.
#[derive(Clone, Copy, Debug)]
pub struct Ring {
    pub at: f32,
    pub joints: [u8; 4],
    pub weights: [u8; 4],
}

/// Append an open tube from `start` to `end` with `sides` sides and the given rings (sorted by
/// `at`), smooth normals.
pub fn add_tube(
    mesh: &mut SkinnedMesh,
    start: Vec3,
    end: Vec3,
    radius: f32,
    sides: usize,
    rings: &[Ring],
    color: [u8; 4],
) {
    let axis = (end - start).normalize();
    let b1 = axis.any_orthonormal_vector();
    let b2 = axis.cross(b1);
    let base = mesh.positions.len() as u16;
    for r in rings {
        let c = start.lerp(end, r.at);
        for s in 0..sides {
            let a = s as f32 / sides as f32 * std::f32::consts::TAU;
            let n = b1 * a.cos() + b2 * a.sin();
            mesh.positions.push((c + n * radius).to_array());
            mesh.normals.push(n.to_array());
            mesh.colors.push(color);
            mesh.joints.push(r.joints);
            mesh.weights.push(r.weights);
        }
    }
    // b1 × b2 = axis, so going round s increases counter-clockwise about the axis.
    let sides16 = sides as u16;
    for r in 0..rings.len().saturating_sub(1) as u16 {
        for s in 0..sides16 {
            let s1 = (s + 1) % sides16;
            let a = base + r * sides16 + s;
            let b = base + r * sides16 + s1;
            let c = base + (r + 1) * sides16 + s1;
            let d = base + (r + 1) * sides16 + s;
            mesh.indices.extend([a, b, c, a, c, d]);
        }
    }
}

/// Segment length of [`joint_chain`].
pub const CHAIN_SEGMENT: f32 = 0.05;

/// A tube along +X with one joint per 5 cm segment (`joints` ≤ 64). Rings at segment starts
/// blend four joints (i, i−1, i+1, i−2, clamped); mid-segment rings are rigid to joint i. Every
/// joint index from 0 to `joints − 1` is used.
pub fn joint_chain(joints: usize, sides: usize) -> (Skeleton, SkinnedMesh) {
    assert!((1..=64).contains(&joints));
    let names = (0..joints).map(|i| format!("j{i}")).collect();
    let parents = (0..joints).map(|i| i.checked_sub(1)).collect();
    let rest = (0..joints)
        .map(|i| t(if i == 0 { 0.0 } else { CHAIN_SEGMENT }, 0.0, 0.0))
        .collect();
    let skel = Skeleton::new(names, parents, rest).expect("valid chain");
    let last = joints as i32 - 1;
    let c = |i: i32| i.clamp(0, last) as u8;
    let mut rings = Vec::new();
    for i in 0..joints as i32 {
        rings.push(Ring {
            at: i as f32,
            joints: [c(i), c(i - 1), c(i + 1), c(i - 2)],
            weights: [120, 80, 35, 20],
        });
        rings.push(Ring {
            at: i as f32 + 0.5,
            joints: [c(i), 0, 0, 0],
            weights: [255, 0, 0, 0],
        });
    }
    rings.push(Ring {
        at: joints as f32,
        joints: [c(last), 0, 0, 0],
        weights: [255, 0, 0, 0],
    });
    let len = joints as f32 * CHAIN_SEGMENT;
    for r in &mut rings {
        r.at /= joints as f32;
    }
    let mut mesh = SkinnedMesh::default();
    add_tube(
        &mut mesh,
        Vec3::ZERO,
        Vec3::new(len, 0.0, 0.0),
        0.03,
        sides,
        &rings,
        SKIN,
    );
    (skel, mesh)
}

/// A pose of [`joint_chain`]: every joint bends about Z and Y and twists about X, by amounts
/// that vary with `phase` (radians).
pub fn chain_pose(skel: &Skeleton, phase: f32) -> Vec<Transform> {
    skel.rest()
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let f = i as f32;
            let rot = Quat::from_rotation_z(0.06 * (phase + 0.3 * f).sin())
                * Quat::from_rotation_y(0.05 * (0.7 * phase + 0.2 * f).cos())
                * Quat::from_rotation_x(0.35 * (phase + 0.1 * f).sin());
            Transform {
                rotation: rot,
                translation: r.translation,
            }
        })
        .collect()
}

/// Joints of [`box_man`].
pub mod joint {
    pub const PELVIS: usize = 0;
    pub const CHEST: usize = 1;
    pub const HEAD: usize = 2;
    pub const R_SHOULDER: usize = 3;
    pub const R_ELBOW: usize = 4;
    pub const R_WRIST: usize = 5;
    pub const R_INDEX: usize = 6;
    pub const R_MIDDLE: usize = 7;
    pub const R_THUMB: usize = 8;
    pub const L_SHOULDER: usize = 9;
    pub const L_ELBOW: usize = 10;
    pub const L_WRIST: usize = 11;
    pub const L_INDEX: usize = 12;
    pub const L_MIDDLE: usize = 13;
    pub const L_THUMB: usize = 14;
    pub const COUNT: usize = 15;
}

/// A 1.75 m box man in T-pose: box torso and head, tube arms blended across elbows and wrists,
/// box palms and two fingers plus a thumb per hand. The signer's right hand is at −X.
pub fn box_man() -> (Skeleton, SkinnedMesh) {
    use joint::*;
    let mut names = vec![String::new(); COUNT];
    let mut parents = vec![None; COUNT];
    let mut rest = vec![Transform::IDENTITY; COUNT];
    let mut set = |j: usize, name: &str, parent: Option<usize>, tr: Transform| {
        names[j] = name.to_string();
        parents[j] = parent;
        rest[j] = tr;
    };
    set(PELVIS, "pelvis", None, t(0.0, 1.0, 0.0));
    set(CHEST, "chest", Some(PELVIS), t(0.0, 0.25, 0.0));
    set(HEAD, "head", Some(CHEST), t(0.0, 0.30, 0.0));
    for (side, sh, el, wr, ix, md, th) in [
        (
            -1.0, R_SHOULDER, R_ELBOW, R_WRIST, R_INDEX, R_MIDDLE, R_THUMB,
        ),
        (
            1.0, L_SHOULDER, L_ELBOW, L_WRIST, L_INDEX, L_MIDDLE, L_THUMB,
        ),
    ] {
        let p = if side < 0.0 { "r_" } else { "l_" };
        set(
            sh,
            &format!("{p}shoulder"),
            Some(CHEST),
            t(side * 0.20, 0.18, 0.0),
        );
        set(el, &format!("{p}elbow"), Some(sh), t(side * 0.28, 0.0, 0.0));
        set(wr, &format!("{p}wrist"), Some(el), t(side * 0.26, 0.0, 0.0));
        set(
            ix,
            &format!("{p}index"),
            Some(wr),
            t(side * 0.09, 0.0, 0.022),
        );
        set(
            md,
            &format!("{p}middle"),
            Some(wr),
            t(side * 0.09, 0.0, -0.005),
        );
        set(
            th,
            &format!("{p}thumb"),
            Some(wr),
            t(side * 0.03, 0.0, 0.045),
        );
    }
    let skel = Skeleton::new(names, parents, rest).expect("valid box man");
    let mut world = vec![Transform::IDENTITY; COUNT];
    skel.rest_world(&mut world);
    let at = |j: usize| world[j].translation;

    let mut m = SkinnedMesh::default();
    // Legs/hips (only the top shows in upper-body views), torso, neck and head.
    add_box(
        &mut m,
        Vec3::new(0.0, 0.85, 0.0),
        Vec3::new(0.16, 0.15, 0.10),
        PELVIS as u8,
        TROUSERS,
    );
    add_box(
        &mut m,
        Vec3::new(0.0, 1.23, 0.0),
        Vec3::new(0.18, 0.24, 0.11),
        CHEST as u8,
        SHIRT,
    );
    add_box(
        &mut m,
        Vec3::new(0.0, 1.52, 0.0),
        Vec3::new(0.05, 0.05, 0.05),
        HEAD as u8,
        SKIN,
    );
    add_box(
        &mut m,
        Vec3::new(0.0, 1.66, 0.01),
        Vec3::new(0.085, 0.11, 0.10),
        HEAD as u8,
        SKIN,
    );
    for (sh, el, wr, ix, md, th) in [
        (R_SHOULDER, R_ELBOW, R_WRIST, R_INDEX, R_MIDDLE, R_THUMB),
        (L_SHOULDER, L_ELBOW, L_WRIST, L_INDEX, L_MIDDLE, L_THUMB),
    ] {
        let side = at(el).x.signum();
        let (s, e, w) = (sh as u8, el as u8, wr as u8);
        let r = |a: f32, j: [u8; 4], wt: [u8; 4]| Ring {
            at: a,
            joints: j,
            weights: wt,
        };
        // Upper arm + forearm as one tube: rigid runs blending over the elbow and the wrist.
        let start = at(sh) - Vec3::new(side * 0.04, 0.0, 0.0);
        let end = at(wr);
        let len = end.x - start.x;
        let frac = |x: f32| (x - start.x) / len;
        let rings = [
            r(0.0, [s, 0, 0, 0], [255, 0, 0, 0]),
            r(frac(at(el).x - side * 0.06), [s, 0, 0, 0], [255, 0, 0, 0]),
            r(frac(at(el).x - side * 0.02), [s, e, 0, 0], [170, 85, 0, 0]),
            r(frac(at(el).x + side * 0.02), [e, s, 0, 0], [170, 85, 0, 0]),
            r(frac(at(el).x + side * 0.06), [e, 0, 0, 0], [255, 0, 0, 0]),
            r(frac(at(wr).x - side * 0.10), [e, w, 0, 0], [200, 55, 0, 0]),
            r(frac(at(wr).x - side * 0.04), [e, w, 0, 0], [128, 127, 0, 0]),
            r(1.0, [w, e, 0, 0], [200, 55, 0, 0]),
        ];
        add_tube(&mut m, start, end, 0.04, 12, &rings, SHIRT);
        // Palm, two fingers, thumb.
        let hand = at(wr) + Vec3::new(side * 0.05, 0.0, 0.0);
        add_box(&mut m, hand, Vec3::new(0.045, 0.014, 0.04), w, SKIN);
        for (f, len, h) in [(ix, 0.08, 0.011), (md, 0.085, 0.011), (th, 0.05, 0.012)] {
            let c = at(f) + Vec3::new(side * len * 0.5, 0.0, 0.0);
            add_box(&mut m, c, Vec3::new(len * 0.5, h, h), f as u8, SKIN);
        }
    }
    (skel, m)
}

/// A signing-like pose of [`box_man`] at `phase` (radians): the right hand in front of the chest
/// with curled fingers and a twisted forearm, the left arm lowered, moving with the phase.
pub fn box_man_pose(skel: &Skeleton, phase: f32) -> Vec<Transform> {
    use joint::*;
    let mut local = skel.rest().to_vec();
    let rot = |j: usize, q: Quat, local: &mut Vec<Transform>| local[j].rotation = q;
    let s = phase.sin();
    // Right (−X) arm: lower and bring forward, bend the elbow up, twist the forearm.
    rot(
        R_SHOULDER,
        Quat::from_rotation_y(0.9 + 0.15 * s) * Quat::from_rotation_z(0.75),
        &mut local,
    );
    rot(
        R_ELBOW,
        Quat::from_rotation_y(1.3 + 0.2 * s) * Quat::from_rotation_x(0.6 * s + 0.4),
        &mut local,
    );
    rot(R_WRIST, Quat::from_rotation_z(-0.3 * s), &mut local);
    rot(R_INDEX, Quat::from_rotation_z(0.2), &mut local);
    rot(R_MIDDLE, Quat::from_rotation_z(1.2), &mut local);
    rot(R_THUMB, Quat::from_rotation_y(-0.6), &mut local);
    // Left (+X) arm: down by the side, slightly forward.
    rot(
        L_SHOULDER,
        Quat::from_rotation_z(-1.25) * Quat::from_rotation_y(-0.2),
        &mut local,
    );
    rot(L_ELBOW, Quat::from_rotation_y(-0.5), &mut local);
    rot(L_MIDDLE, Quat::from_rotation_z(-0.9), &mut local);
    rot(HEAD, Quat::from_rotation_y(0.15 * s), &mut local);
    local
}

/// World × inverse-bind palette of a local pose (allocating; for tests and demos).
pub fn palette(skel: &Skeleton, local: &[Transform]) -> Vec<Transform> {
    let n = skel.len();
    let mut rest = vec![Transform::IDENTITY; n];
    skel.rest_world(&mut rest);
    let inv: Vec<_> = rest.iter().map(Transform::inverse).collect();
    let mut world = vec![Transform::IDENTITY; n];
    skel.local_to_world(local, &mut world);
    let mut out = vec![Transform::IDENTITY; n];
    skinning_palette(&world, &inv, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(mesh: &SkinnedMesh, joints: usize) {
        crate::render::batch::validate(mesh).unwrap();
        for (j, w) in mesh.joints.iter().zip(&mesh.weights) {
            assert_eq!(w.iter().map(|&w| w as u32).sum::<u32>(), 255);
            assert!(j.iter().all(|&j| (j as usize) < joints));
        }
    }

    #[test]
    fn chain_and_box_man_are_well_formed() {
        let (s, m) = joint_chain(56, 6);
        check(&m, s.len());
        assert!(m.joints.iter().any(|j| j[0] == 55));
        let (s, m) = box_man();
        check(&m, s.len());
        assert!(m.triangle_count() > 100);
    }

    #[test]
    fn rest_pose_palette_is_identity() {
        let (s, _) = box_man();
        for p in palette(&s, s.rest()) {
            assert!(p.translation.length() < 1e-5);
        }
    }
}
