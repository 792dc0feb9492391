//! The avatar's skinned mesh as the renderer consumes it (decoded from the archive's mesh entry).

use crate::face_shapes::FaceShapes;

/// Most influences per vertex: GLES 2 attributes carry them as 4 × u8.
pub const MAX_INFLUENCES: usize = 4;

/// A skinned triangle mesh in the skeleton's bind pose, model space, metres, Y up, facing +Z.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SkinnedMesh {
    pub positions: Vec<[f32; 3]>,
    /// Unit normals.
    pub normals: Vec<[f32; 3]>,
    /// Per-vertex colour (sRGB, alpha 255): skin for hands and face, a dark top elsewhere.
    pub colors: Vec<[u8; 4]>,
    /// Joint indices into the skeleton; unused slots have weight 0.
    pub joints: Vec<[u8; MAX_INFLUENCES]>,
    /// Weights in 1/255 units; each vertex's weights sum to 255.
    pub weights: Vec<[u8; MAX_INFLUENCES]>,
    /// Triangle list.
    pub indices: Vec<u16>,
    /// Face blend shapes over these vertices (empty for meshes without a face).
    pub face: FaceShapes,
}

impl SkinnedMesh {
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}
