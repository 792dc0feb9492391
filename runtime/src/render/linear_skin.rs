//! CPU linear blend skinning (LBS): the plain weighted sum of joint transforms. The GPU and its
//! oracle ([`super::reference`]) skin by dual quaternions; this is the simple skinner for tools
//! (`signpack`'s `preview_avatar` example) and for tests of the avatar's weights, which do not
//! depend on the blend.

use glam::Vec3;

use crate::mesh::{SkinnedMesh, MAX_INFLUENCES};
use crate::skeleton::Transform;

/// CPU linear blend skinning, the reference the GPU path is tested against:
/// `out[v] = Σ_k weight[v][k] / 255 · palette[joint[v][k]] · position[v]`.
/// Influences with weight 0 are skipped; a joint index past the palette's end counts as identity
/// (decoded meshes never have one). `out_positions` must hold `mesh.vertex_count()` entries.
pub fn skin_cpu(mesh: &SkinnedMesh, palette: &[Transform], out_positions: &mut [[f32; 3]]) {
    for (((out, p), j), w) in out_positions
        .iter_mut()
        .zip(&mesh.positions)
        .zip(&mesh.joints)
        .zip(&mesh.weights)
    {
        let p = Vec3::from(*p);
        let mut acc = Vec3::ZERO;
        let mut total = 0.0;
        for k in 0..MAX_INFLUENCES {
            if w[k] == 0 {
                continue;
            }
            let wk = w[k] as f32 / 255.0;
            let q = palette
                .get(j[k] as usize)
                .map_or(p, |t| t.transform_point(p));
            acc += q * wk;
            total += wk;
        }
        *out = if total > 0.0 {
            (acc / total).into()
        } else {
            p.into()
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::avatar::Avatar;
    use glam::Quat;

    /// The committed avatar asset (built by `signpack`'s `convert_avatar` example).
    const ASSET: &[u8] = include_bytes!("../../../assets/avatar/mpfb2-body.srav");

    fn load() -> Avatar {
        Avatar::decode(ASSET).expect("committed avatar decodes")
    }

    #[test]
    fn committed_asset_rest_pose_skins_to_itself() {
        let a = load();
        let pal = a.rest_palette();
        for p in &pal {
            assert!(p.translation.length() < 1e-5, "{p:?}");
            assert!(p.rotation.angle_between(Quat::IDENTITY) < 1e-3, "{p:?}");
        }
        let mut out = vec![[0.0; 3]; a.mesh.vertex_count()];
        skin_cpu(&a.mesh, &pal, &mut out);
        for (o, p) in out.iter().zip(&a.mesh.positions) {
            assert!((Vec3::from(*o) - Vec3::from(*p)).length() < 1e-5);
        }
    }

    #[test]
    fn rotating_the_left_forearm_moves_the_left_hand_only() {
        let a = load();
        let s = &a.skeleton;
        let lower = s.find("lowerarm_l").unwrap();
        let hand_l = s.find("hand_l").unwrap();
        let hand_r = s.find("hand_r").unwrap();
        let mut local = s.rest().to_vec();
        local[lower].rotation *= Quat::from_rotation_x(1.2);
        let mut world = vec![Transform::IDENTITY; s.len()];
        s.local_to_world(&local, &mut world);
        let mut pal = vec![Transform::IDENTITY; s.len()];
        crate::skeleton::skinning_palette(&world, &a.inverse_bind, &mut pal);
        let mut out = vec![[0.0; 3]; a.mesh.vertex_count()];
        skin_cpu(&a.mesh, &pal, &mut out);
        let dominant = |v: usize| {
            let w = a.mesh.weights[v];
            let k = (0..4).max_by_key(|&k| w[k]).unwrap();
            a.mesh.joints[v][k] as usize
        };
        let (mut left, mut right) = (0, 0);
        for (v, o) in out.iter().enumerate() {
            let moved = (Vec3::from(*o) - Vec3::from(a.mesh.positions[v])).length();
            let j = dominant(v);
            if s.is_descendant(j, hand_l) {
                assert!(moved > 0.02, "left hand vertex {v} moved only {moved} m");
                left += 1;
            }
            if s.is_descendant(j, hand_r) {
                assert!(moved < 1e-5, "right hand vertex {v} moved {moved} m");
                right += 1;
            }
        }
        assert!(left > 100 && right > 100, "{left} {right}");
    }
}
