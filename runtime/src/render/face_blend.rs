//! The CPU half of the face: blend the face shapes of one draw batch into the positions and
//! normals of the vertices they move, which [`super::batch::face_first`] put first in the batch,
//! so the renderer uploads one prefix of its dynamic vertex buffers. GL-free; allocates nothing
//! per frame.
//!
//! Normals follow the shapes linearly: `n = n_rest + Σ w · Δn_shape` (the vertex shader
//! normalises after skinning, so the sum is uploaded as it is), where a
//! shape's `Δn` at a vertex is the change of the face normals around it at full weight
//! (`N(p_rest + offset) − N(p_rest)`, `N` the normalised area-weighted sum of the normals of the
//! batch's triangles at the vertex), computed once when the renderer is built. At weight 0 that
//! is exactly the stored normal, so the neutral face looks as before, and a closed eyelid or an
//! open jaw is lit like the surface it has become. Per frame the cost is a copy of the rest
//! prefix and one multiply-add of position and normal per vertex of each active shape
//! (`cargo bench -p signrt --bench face`; `signrt bench`: "face blend").

use glam::Vec3;

use crate::face::{FaceWeights, NEUTRAL_FACE};
use crate::face_shapes::{is_active, FaceShapes};
use crate::mesh::SkinnedMesh;

/// Face state of one batch (see the module docs).
#[derive(Clone, Debug)]
pub struct FaceBlend {
    /// The shapes over batch-local vertices `0..count`.
    shapes: FaceShapes,
    rest_positions: Vec<[f32; 3]>,
    rest_normals: Vec<[f32; 3]>,
    /// Per shape (as in `shapes`), the normal change at each of its vertices at weight 1.
    normal_deltas: Vec<Vec<[f32; 3]>>,
    /// The blended prefix, what the renderer uploads.
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    applied: FaceWeights,
}

impl FaceBlend {
    /// For a batch whose first `count` vertices are the moved ones and whose `mesh.face` holds
    /// the shapes over them; `None` when nothing moves.
    pub fn new(mesh: &SkinnedMesh, count: usize) -> Option<FaceBlend> {
        if count == 0 || mesh.face.is_empty() || mesh.face.validate(count).is_err() {
            return None;
        }
        let triangles: Vec<[u16; 3]> = mesh
            .indices
            .chunks_exact(3)
            .filter(|t| t.iter().any(|&v| (v as usize) < count))
            .map(|t| [t[0], t[1], t[2]])
            .collect();
        let mut moved = mesh.positions.clone();
        let rest = face_normals(&triangles, &moved, count);
        let normal_deltas = mesh
            .face
            .shapes
            .iter()
            .map(|s| {
                for (&v, o) in s.vertices.iter().zip(&s.offsets) {
                    let p = &mut moved[v as usize];
                    *p = (Vec3::from(*p) + Vec3::from(*o)).to_array();
                }
                let shaped = face_normals(&triangles, &moved, count);
                for &v in &s.vertices {
                    moved[v as usize] = mesh.positions[v as usize];
                }
                s.vertices
                    .iter()
                    .map(|&v| (shaped[v as usize] - rest[v as usize]).to_array())
                    .collect()
            })
            .collect();
        Some(FaceBlend {
            shapes: mesh.face.clone(),
            rest_positions: mesh.positions[..count].to_vec(),
            rest_normals: mesh.normals[..count].to_vec(),
            normal_deltas,
            positions: mesh.positions[..count].to_vec(),
            normals: mesh.normals[..count].to_vec(),
            applied: NEUTRAL_FACE,
        })
    }

    /// Moved vertices (the length of the uploaded prefix).
    pub fn count(&self) -> usize {
        self.positions.len()
    }

    /// Blend `weights`; returns whether the output changed (and so needs uploading).
    pub fn update(&mut self, weights: &FaceWeights) -> bool {
        if *weights == self.applied {
            return false;
        }
        self.applied = *weights;
        self.positions.copy_from_slice(&self.rest_positions);
        if !is_active(weights) {
            self.normals.copy_from_slice(&self.rest_normals);
            return true;
        }
        self.normals.copy_from_slice(&self.rest_normals);
        // The shapes are over local vertices 0..count (checked in `new`): direct indexing.
        for (s, deltas) in self.shapes.shapes.iter().zip(&self.normal_deltas) {
            let w = weights[s.channel as usize];
            if w.abs() <= crate::face_shapes::MIN_WEIGHT || !w.is_finite() {
                continue;
            }
            for ((&v, o), d) in s.vertices.iter().zip(&s.offsets).zip(deltas) {
                let v = v as usize;
                let p = &mut self.positions[v];
                p[0] += w * o[0];
                p[1] += w * o[1];
                p[2] += w * o[2];
                let n = &mut self.normals[v];
                n[0] += w * d[0];
                n[1] += w * d[1];
                n[2] += w * d[2];
            }
        }
        true
    }
}

/// `N` of the module docs for the first `count` vertices (all of them are in `positions`).
fn face_normals(triangles: &[[u16; 3]], positions: &[[f32; 3]], count: usize) -> Vec<Vec3> {
    let mut acc = vec![Vec3::ZERO; count];
    for t in triangles {
        let p = t.map(|v| Vec3::from(positions[v as usize]));
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        for &v in t {
            if let Some(a) = acc.get_mut(v as usize) {
                *a += n;
            }
        }
    }
    acc.iter().map(|n| n.normalize_or_zero()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::face_channel;
    use crate::face_shapes::FaceShape;

    fn quad() -> SkinnedMesh {
        // Two triangles in the z = 0 plane facing +Z; vertex 0 moves.
        SkinnedMesh {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
            ],
            normals: vec![[0.0, 0.0, 1.0]; 4],
            colors: vec![[255; 4]; 4],
            joints: vec![[0; 4]; 4],
            weights: vec![[255, 0, 0, 0]; 4],
            indices: vec![0, 1, 2, 0, 2, 3],
            face: FaceShapes {
                shapes: vec![FaceShape {
                    channel: face_channel("jawOpen").unwrap() as u8,
                    vertices: vec![0],
                    offsets: vec![[0.0, 0.0, 0.5]],
                }],
            },
        }
    }

    #[test]
    fn neutral_is_the_rest_mesh_and_weights_move_positions_and_normals() {
        let mesh = quad();
        let mut f = FaceBlend::new(&mesh, 1).unwrap();
        assert_eq!(f.count(), 1);
        assert!(!f.update(&NEUTRAL_FACE), "nothing to do at neutral");
        let mut w = NEUTRAL_FACE;
        w[face_channel("jawOpen").unwrap()] = 1.0;
        assert!(f.update(&w));
        assert_eq!(f.positions[0], [0.0, 0.0, 0.5]);
        let n = Vec3::from(f.normals[0]).normalize();
        assert!(n.z < 0.99, "the normal tilts with the surface: {n}");
        assert!(!f.update(&w), "same weights: no new upload");
        assert!(f.update(&NEUTRAL_FACE));
        assert_eq!(f.positions[0], [0.0, 0.0, 0.0]);
        assert_eq!(f.normals[0], [0.0, 0.0, 1.0]);
    }

    #[test]
    fn a_mesh_without_shapes_has_no_face_state() {
        let mut mesh = quad();
        mesh.face = FaceShapes::default();
        assert!(FaceBlend::new(&mesh, 1).is_none());
    }
}
