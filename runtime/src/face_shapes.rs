//! The avatar's face blend shapes (morph targets) and the CPU job that blends them.
//!
//! A shape answers one face channel ([`crate::face`] order) and moves a few vertices of the
//! bind-pose mesh: `p = p_rest + Σ_shapes w[channel] · offset`. The blend runs on the CPU over
//! the vertices any shape moves (the face, teeth and tongue: GLES 2 has too few attributes and
//! uniforms to blend 52 shapes on the GPU); the renderer uploads the result into a dynamic vertex
//! buffer and skins it on the GPU like every other vertex. Stored in the avatar entry
//! (`runtime/FORMAT.md` §8.9).

use crate::face::{FaceWeights, FACE_CHANNELS};

/// Weights at or below this are treated as 0 (skipped by the blend).
pub const MIN_WEIGHT: f32 = 1e-4;

/// One shape: the channel it answers and the vertices it moves, ascending, with their offsets
/// (metres, model space) at weight 1.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaceShape {
    pub channel: u8,
    pub vertices: Vec<u16>,
    pub offsets: Vec<[f32; 3]>,
}

/// The avatar's shapes, at most one per channel, in channel order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaceShapes {
    pub shapes: Vec<FaceShape>,
}

impl FaceShapes {
    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }

    pub fn len(&self) -> usize {
        self.shapes.len()
    }

    /// Every vertex some shape moves, ascending, once.
    pub fn moved_vertices(&self) -> Vec<u16> {
        let mut v: Vec<u16> = self
            .shapes
            .iter()
            .flat_map(|s| s.vertices.iter().copied())
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    /// The shape of `channel`, if the avatar has one.
    pub fn shape(&self, channel: usize) -> Option<&FaceShape> {
        self.shapes.iter().find(|s| s.channel as usize == channel)
    }

    /// Check channels (< 52, ascending, unique), vertex order and lengths against a mesh of
    /// `vertex_count` vertices.
    pub fn validate(&self, vertex_count: usize) -> Result<(), &'static str> {
        let mut prev: Option<u8> = None;
        for s in &self.shapes {
            if s.channel as usize >= FACE_CHANNELS {
                return Err("face shape channel is not one of the 52");
            }
            if prev.is_some_and(|p| p >= s.channel) {
                return Err("face shapes are not in ascending channel order");
            }
            prev = Some(s.channel);
            if s.vertices.len() != s.offsets.len() {
                return Err("face shape vertex and offset counts differ");
            }
            if s.vertices.windows(2).any(|w| w[0] >= w[1]) {
                return Err("face shape vertices are not ascending");
            }
            if s.vertices
                .last()
                .is_some_and(|&v| v as usize >= vertex_count)
            {
                return Err("face shape vertex is past the mesh's vertices");
            }
            if s.offsets.iter().flatten().any(|v| !v.is_finite()) {
                return Err("face shape offset is not finite");
            }
        }
        Ok(())
    }
}

/// Blend into `out` (the rest positions of the vertices `local` maps, already copied in):
/// `out[local[v]] += w · offset` for every shape with weight above [`MIN_WEIGHT`]; vertices
/// `local` maps to `u16::MAX` are skipped. Allocates nothing.
pub fn blend_into(shapes: &FaceShapes, weights: &FaceWeights, local: &[u16], out: &mut [[f32; 3]]) {
    for s in &shapes.shapes {
        let w = weights[s.channel as usize];
        if w.abs() <= MIN_WEIGHT || !w.is_finite() {
            continue;
        }
        for (&v, o) in s.vertices.iter().zip(&s.offsets) {
            let Some(&l) = local.get(v as usize) else {
                continue;
            };
            if let Some(p) = out.get_mut(l as usize) {
                p[0] += w * o[0];
                p[1] += w * o[1];
                p[2] += w * o[2];
            }
        }
    }
}

/// Whether any weight is above [`MIN_WEIGHT`].
pub fn is_active(weights: &FaceWeights) -> bool {
    weights
        .iter()
        .any(|w| w.abs() > MIN_WEIGHT && w.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::{face_channel, NEUTRAL_FACE};

    #[test]
    fn blend_adds_weighted_offsets_of_active_shapes_only() {
        let jaw = face_channel("jawOpen").unwrap() as u8;
        let blink = face_channel("eyeBlinkLeft").unwrap() as u8;
        let shapes = FaceShapes {
            shapes: vec![
                FaceShape {
                    channel: blink,
                    vertices: vec![1],
                    offsets: vec![[0.0, -0.01, 0.0]],
                },
                FaceShape {
                    channel: jaw,
                    vertices: vec![0, 1],
                    offsets: vec![[0.0, -0.02, 0.0], [0.0, -0.01, 0.001]],
                },
            ],
        };
        shapes.validate(2).unwrap();
        assert_eq!(shapes.moved_vertices(), vec![0, 1]);
        let mut w = NEUTRAL_FACE;
        let mut out = [[0.0; 3]; 2];
        blend_into(&shapes, &w, &[0, 1], &mut out);
        assert_eq!(out, [[0.0; 3]; 2]);
        assert!(!is_active(&w));
        w[jaw as usize] = 0.5;
        w[blink as usize] = 1.0;
        blend_into(&shapes, &w, &[0, 1], &mut out);
        assert!((out[0][1] + 0.01).abs() < 1e-7);
        assert!((out[1][1] + 0.015).abs() < 1e-7);
        assert!((out[1][2] - 0.0005).abs() < 1e-7);
        // Unmapped vertices are skipped.
        let mut one = [[0.0; 3]; 1];
        blend_into(&shapes, &w, &[u16::MAX, 0], &mut one);
        assert!((one[0][1] + 0.015).abs() < 1e-7);
    }

    #[test]
    fn validation_rejects_bad_shapes() {
        let s = |channel, vertices: Vec<u16>| FaceShapes {
            shapes: vec![FaceShape {
                channel,
                offsets: vec![[0.0; 3]; vertices.len()],
                vertices,
            }],
        };
        assert!(s(52, vec![0]).validate(1).is_err());
        assert!(s(3, vec![1, 0]).validate(2).is_err());
        assert!(s(3, vec![5]).validate(2).is_err());
        assert!(s(3, vec![0, 1]).validate(2).is_ok());
    }
}
