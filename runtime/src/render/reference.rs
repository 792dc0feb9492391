//! Dual-quaternion skinning (DQS) on the CPU: the reference the GPU shader is tested against, and
//! a fallback where a device cannot run the GPU path.
//!
//! The arithmetic follows the vertex shader in `shader.rs` step for step (same blend order, same
//! sign alignment against the first influence, same normalisation, same translation extraction),
//! so that the two agree to float rounding. Compiled without the `render` feature.
//!
//! Why dual quaternions: linear blending of matrices (LBS) collapses a twisted wrist or forearm
//! towards its axis ("candy wrapper"); blending unit dual quaternions keeps the volume because the
//! blend stays a rigid transform.

use crate::mesh::SkinnedMesh;
use crate::skeleton::Transform;
use glam::{Quat, Vec3, Vec4};

/// A unit dual quaternion `real + ε dual` for a rigid transform: `real` is the rotation and
/// `dual = ½ (t, 0) · real`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualQuat {
    pub real: Vec4,
    pub dual: Vec4,
}

impl DualQuat {
    pub const IDENTITY: DualQuat = DualQuat {
        real: Vec4::new(0.0, 0.0, 0.0, 1.0),
        dual: Vec4::ZERO,
    };

    /// From a rigid transform (rotation, then translation).
    #[inline]
    pub fn from_transform(t: &Transform) -> DualQuat {
        let q = t.rotation;
        let tq = Quat::from_xyzw(t.translation.x, t.translation.y, t.translation.z, 0.0);
        let d = tq * q;
        DualQuat {
            real: Vec4::new(q.x, q.y, q.z, q.w),
            dual: Vec4::new(d.x, d.y, d.z, d.w) * 0.5,
        }
    }

    /// The two vec4 the shader reads for one joint: `[real, dual]`, each as `[x, y, z, w]`.
    #[inline]
    pub fn to_uniform(&self) -> [[f32; 4]; 2] {
        [self.real.to_array(), self.dual.to_array()]
    }

    /// Rotate and translate a point by a (possibly blended, then normalised) dual quaternion,
    /// exactly as the shader does: `p' = p + 2 v×(v×p + s p) + 2 (s d.xyz − d.w v + v×d.xyz)`.
    #[inline]
    pub fn transform_point(&self, p: Vec3) -> Vec3 {
        let v = self.real.truncate();
        let s = self.real.w;
        let dv = self.dual.truncate();
        let rotated = p + 2.0 * v.cross(v.cross(p) + s * p);
        let t = 2.0 * (s * dv - self.dual.w * v + v.cross(dv));
        rotated + t
    }

    /// Rotate a direction (the real part only).
    #[inline]
    pub fn transform_vector(&self, n: Vec3) -> Vec3 {
        let v = self.real.truncate();
        let s = self.real.w;
        n + 2.0 * v.cross(v.cross(n) + s * n)
    }
}

/// Blend up to four joints' dual quaternions with weights in 1/255 units, as the shader does:
/// each influence after the first is sign-aligned to the first (quaternions `q` and `−q` are the
/// same rotation, and blending across the sign flip would cancel), then the sum is divided by the
/// length of its real part.
#[inline]
pub fn blend(dq: &[DualQuat], joints: [u8; 4], weights: [u8; 4]) -> DualQuat {
    let get = |j: u8| dq.get(j as usize).copied().unwrap_or(DualQuat::IDENTITY);
    let w = Vec4::new(
        weights[0] as f32,
        weights[1] as f32,
        weights[2] as f32,
        weights[3] as f32,
    ) / 255.0;
    let q0 = get(joints[0]);
    let mut real = q0.real * w.x;
    let mut dual = q0.dual * w.x;
    for k in 1..4 {
        let q = get(joints[k]);
        let wk = if q0.real.dot(q.real) < 0.0 {
            -w[k]
        } else {
            w[k]
        };
        real += q.real * wk;
        dual += q.dual * wk;
    }
    let len = real.length();
    if len < 1e-8 {
        return DualQuat::IDENTITY;
    }
    DualQuat {
        real: real / len,
        dual: dual / len,
    }
}

/// Convert a skinning palette (world × inverse bind, see [`crate::skeleton::skinning_palette`])
/// into dual quaternions. Writes `min(palette.len(), out.len())` entries; allocates nothing.
pub fn palette_to_dq(palette: &[Transform], out: &mut [DualQuat]) {
    for (o, t) in out.iter_mut().zip(palette) {
        *o = DualQuat::from_transform(t);
    }
}

/// Dual-quaternion skin `mesh` with `palette` on the CPU into caller-owned buffers (each at least
/// `mesh.vertex_count()` long; `normals_out` may be empty to skip normals). Joints missing from the
/// palette count as identity. Allocates nothing when `scratch` holds at least `palette.len()`
/// entries; otherwise it grows `scratch` once.
pub fn skin_cpu_dq(
    mesh: &SkinnedMesh,
    palette: &[Transform],
    scratch: &mut Vec<DualQuat>,
    positions_out: &mut [[f32; 3]],
    normals_out: &mut [[f32; 3]],
) {
    if scratch.len() < palette.len() {
        scratch.resize(palette.len(), DualQuat::IDENTITY);
    }
    palette_to_dq(palette, scratch);
    let dq = &scratch[..palette.len()];
    let n = mesh.vertex_count();
    assert!(positions_out.len() >= n, "positions_out too small");
    let want_normals = !normals_out.is_empty();
    if want_normals {
        assert!(normals_out.len() >= n, "normals_out too small");
    }
    for i in 0..n {
        let b = blend(dq, mesh.joints[i], mesh.weights[i]);
        positions_out[i] = b.transform_point(Vec3::from(mesh.positions[i])).to_array();
        if want_normals {
            let nrm = mesh.normals.get(i).copied().unwrap_or([0.0, 1.0, 0.0]);
            normals_out[i] = b.transform_vector(Vec3::from(nrm)).to_array();
        }
    }
}

/// Linear blend skinning of one point, for comparisons with DQS (tests, error metrics).
pub fn skin_point_lbs(palette: &[Transform], joints: [u8; 4], weights: [u8; 4], p: Vec3) -> Vec3 {
    let mut out = Vec3::ZERO;
    for k in 0..4 {
        let t = palette
            .get(joints[k] as usize)
            .copied()
            .unwrap_or(Transform::IDENTITY);
        out += t.transform_point(p) * (weights[k] as f32 / 255.0);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::PI;

    fn tr(axis: Vec3, angle: f32, t: Vec3) -> Transform {
        Transform {
            rotation: Quat::from_axis_angle(axis.normalize(), angle),
            translation: t,
        }
    }

    #[test]
    fn single_joint_matches_rigid_transform() {
        let t = tr(Vec3::new(1.0, 2.0, -0.5), 1.1, Vec3::new(0.3, -0.2, 1.5));
        let dq = DualQuat::from_transform(&t);
        for p in [Vec3::ZERO, Vec3::X, Vec3::new(-0.4, 0.7, 0.2)] {
            assert!((dq.transform_point(p) - t.transform_point(p)).length() < 1e-5);
            assert!((dq.transform_vector(p) - t.rotation * p).length() < 1e-5);
        }
        let b = blend(&[dq], [0, 0, 0, 0], [255, 0, 0, 0]);
        assert!((b.transform_point(Vec3::Y) - t.transform_point(Vec3::Y)).length() < 1e-5);
    }

    #[test]
    fn sign_of_quaternion_does_not_matter() {
        let t = tr(Vec3::Z, 0.8, Vec3::new(0.1, 0.2, 0.3));
        let mut neg = t;
        neg.rotation = -t.rotation;
        let dq = [DualQuat::from_transform(&t), DualQuat::from_transform(&neg)];
        let b = blend(&dq, [0, 1, 0, 0], [128, 127, 0, 0]);
        let p = Vec3::new(0.5, -0.25, 0.1);
        assert!((b.transform_point(p) - t.transform_point(p)).length() < 1e-5);
    }

    #[test]
    fn twisted_wrist_keeps_its_radius_unlike_lbs() {
        // Two joints on the X axis; the second twisted 170° about X. A point on a ring of radius
        // 5 cm blended half-half: LBS pulls it to ~0.4 cm from the axis, DQS keeps 5 cm.
        let pal = [
            Transform::IDENTITY,
            tr(Vec3::X, 170f32.to_radians(), Vec3::ZERO),
        ];
        let mut dq = [DualQuat::IDENTITY; 2];
        palette_to_dq(&pal, &mut dq);
        let p = Vec3::new(0.0, 0.05, 0.0);
        let (j, w) = ([0u8, 1, 0, 0], [128u8, 127, 0, 0]);
        let radius = |q: Vec3| (q.y * q.y + q.z * q.z).sqrt();
        let dqs = blend(&dq, j, w).transform_point(p);
        let lbs = skin_point_lbs(&pal, j, w, p);
        assert!(
            (radius(dqs) - 0.05).abs() < 1e-4,
            "dqs radius {}",
            radius(dqs)
        );
        assert!(radius(lbs) < 0.01, "lbs radius {}", radius(lbs));
    }

    #[test]
    fn skin_cpu_dq_writes_every_vertex() {
        let mesh = SkinnedMesh {
            positions: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
            normals: vec![[0.0, 1.0, 0.0]; 2],
            colors: vec![[255; 4]; 2],
            joints: vec![[0, 0, 0, 0], [1, 0, 0, 0]],
            weights: vec![[255, 0, 0, 0], [255, 0, 0, 0]],
            indices: vec![],
            ..Default::default()
        };
        let pal = [
            tr(Vec3::Y, 0.0, Vec3::new(0.0, 1.0, 0.0)),
            tr(Vec3::Z, PI / 2.0, Vec3::ZERO),
        ];
        let mut scratch = Vec::new();
        let mut pos = [[0.0; 3]; 2];
        let mut nrm = [[0.0; 3]; 2];
        skin_cpu_dq(&mesh, &pal, &mut scratch, &mut pos, &mut nrm);
        assert!((Vec3::from(pos[0]) - Vec3::Y).length() < 1e-6);
        assert!((Vec3::from(pos[1]) - Vec3::Y).length() < 1e-6);
        assert!((Vec3::from(nrm[1]) - Vec3::new(-1.0, 0.0, 0.0)).length() < 1e-6);
    }
}
