//! The CPU half of the face: blend the face shapes of one draw batch into the positions and
//! normals of the vertices they move, which [`super::batch::face_first`] put first in the batch,
//! so the renderer uploads one prefix of its dynamic vertex buffers. GL-free; allocates nothing
//! per frame.
//!
//! Normals follow the shapes by the change of the face normals around each vertex:
//! `n = normalize(n_rest + N(p) − N(p_rest))`, where `N` is the normalised area-weighted sum of
//! the normals of the batch's triangles at the vertex. At weight 0 that is exactly the stored
//! normal, so the neutral face looks as before, and a closed eyelid or an open jaw is lit like
//! the surface it has become.

use glam::Vec3;

use crate::face::{FaceWeights, NEUTRAL_FACE};
use crate::face_shapes::{blend_into, is_active, FaceShapes};
use crate::mesh::SkinnedMesh;

/// Face state of one batch (see the module docs).
#[derive(Clone, Debug)]
pub struct FaceBlend {
    /// The shapes over batch-local vertices `0..count`.
    shapes: FaceShapes,
    /// Identity map local vertex → output slot (`blend_into`'s `local`).
    local: Vec<u16>,
    rest_positions: Vec<[f32; 3]>,
    rest_normals: Vec<[f32; 3]>,
    /// Positions of every batch vertex the triangles below use beyond `count` (static).
    static_positions: Vec<[f32; 3]>,
    /// Triangles with a moved vertex (batch-local indices).
    triangles: Vec<[u16; 3]>,
    rest_face_normals: Vec<Vec3>,
    face_normals: Vec<Vec3>,
    /// The blended prefix, what the renderer uploads.
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    applied: FaceWeights,
}

impl FaceBlend {
    /// For a batch whose first `count` vertices are the moved ones and whose `mesh.face` holds
    /// the shapes over them; `None` when nothing moves.
    pub fn new(mesh: &SkinnedMesh, count: usize) -> Option<FaceBlend> {
        if count == 0 || mesh.face.is_empty() {
            return None;
        }
        let triangles: Vec<[u16; 3]> = mesh
            .indices
            .chunks_exact(3)
            .filter(|t| t.iter().any(|&v| (v as usize) < count))
            .map(|t| [t[0], t[1], t[2]])
            .collect();
        let mut f = FaceBlend {
            shapes: mesh.face.clone(),
            local: (0..count as u16).collect(),
            rest_positions: mesh.positions[..count].to_vec(),
            rest_normals: mesh.normals[..count].to_vec(),
            static_positions: mesh.positions.clone(),
            triangles,
            rest_face_normals: vec![Vec3::ZERO; count],
            face_normals: vec![Vec3::ZERO; count],
            positions: mesh.positions[..count].to_vec(),
            normals: mesh.normals[..count].to_vec(),
            applied: NEUTRAL_FACE,
        };
        f.sum_face_normals();
        f.rest_face_normals.clone_from(&f.face_normals);
        Some(f)
    }

    /// Moved vertices (the length of the uploaded prefix).
    pub fn count(&self) -> usize {
        self.local.len()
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
        blend_into(&self.shapes, weights, &self.local, &mut self.positions);
        self.sum_face_normals();
        for (i, n) in self.normals.iter_mut().enumerate() {
            let d = self.face_normals[i] - self.rest_face_normals[i];
            *n = (Vec3::from(self.rest_normals[i]) + d)
                .normalize_or(Vec3::from(self.rest_normals[i]))
                .to_array();
        }
        true
    }

    fn sum_face_normals(&mut self) {
        let count = self.positions.len();
        self.face_normals.fill(Vec3::ZERO);
        for t in &self.triangles {
            let p = t.map(|v| {
                let v = v as usize;
                Vec3::from(if v < count {
                    self.positions[v]
                } else {
                    self.static_positions[v]
                })
            });
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            for &v in t {
                if let Some(acc) = self.face_normals.get_mut(v as usize) {
                    *acc += n;
                }
            }
        }
        for n in &mut self.face_normals {
            *n = n.normalize_or_zero();
        }
    }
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
        assert!(f.normals[0][2] < 0.99, "the normal tilts with the surface");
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
