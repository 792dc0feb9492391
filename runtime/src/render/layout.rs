//! Uniform layout shared by the shaders and the CPU side, and the budget it must fit.
//!
//! GLES 2.0 guarantees `GL_MAX_VERTEX_UNIFORM_VECTORS >= 128` (and 16 fragment vectors). llvmpipe
//! reports 4096, so CI would never notice an overflow: the budget is asserted in a unit test over
//! the declared [`miniquad::ShaderMeta`] instead (see `shader.rs`).
//!
//! Skinning uniforms, in declaration order (each line is vec4 slots):
//! ```text
//! u_mvp      mat4                        4   model → clip (with the mirror flip)
//! u_key      vec4  dir to key light, I   1   model space
//! u_fill     vec4  dir to fill light, I  1
//! u_eye      vec4  eye position, rim I   1
//! u_ambient  vec4  sky, ground, spec, n  1
//! u_palette  vec4[2 × MAX_GPU_JOINTS]  112   per joint: real, dual quaternion
//!                                      ---
//!                                      120  ≤ 128
//! ```
//! Lighting is per vertex, so the vertex stage reads all 120 (the fragment stage none).

use super::camera::Camera;
use super::reference::DualQuat;
use crate::skeleton::Transform;
use glam::Vec3;

/// Joints one draw can address: 2 vec4 each. ≥ 53 for the MakeHuman rig; meshes that use more
/// are split into several draws at load time (`batch.rs`).
pub const MAX_GPU_JOINTS: usize = 56;
/// vec4 slots of the palette uniform.
pub const PALETTE_VEC4: usize = 2 * MAX_GPU_JOINTS;
/// The vertex uniform vectors GLES 2.0 guarantees.
pub const GLES2_MIN_VERTEX_UNIFORM_VECTORS: usize = 128;
/// The fragment uniform vectors GLES 2.0 guarantees.
pub const GLES2_MIN_FRAGMENT_UNIFORM_VECTORS: usize = 16;

// The avatar rig must fit one draw, and the palette must leave room for mvp + 4 light vectors.
const _: () = assert!(MAX_GPU_JOINTS >= 53);
const _: () = assert!(PALETTE_VEC4 + 8 <= GLES2_MIN_VERTEX_UNIFORM_VECTORS);
// Joint indices are u8 and a batch's local palette is indexed by them.
const _: () = assert!(MAX_GPU_JOINTS <= 256);

/// Three lights placed relative to the camera, so every view is lit alike, plus hemispherical
/// ambient. Directions point from the surface towards the light, in the camera frame
/// (x right, y up, z towards the viewer).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lighting {
    pub key_dir: Vec3,
    pub key: f32,
    pub fill_dir: Vec3,
    pub fill: f32,
    /// Fresnel-like rim term: outlines fingers against the body and the background.
    pub rim: f32,
    pub sky: f32,
    pub ground: f32,
    pub specular: f32,
    pub shininess: f32,
}

impl Default for Lighting {
    fn default() -> Self {
        Lighting {
            key_dir: Vec3::new(-0.45, 0.6, 0.65).normalize(),
            key: 0.85,
            fill_dir: Vec3::new(0.7, 0.1, 0.7).normalize(),
            fill: 0.30,
            rim: 0.22,
            sky: 0.28,
            ground: 0.10,
            specular: 0.12,
            shininess: 24.0,
        }
    }
}

/// The skinning shader's uniforms, laid out as declared (floats, no padding).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SkinUniforms {
    pub mvp: [f32; 16],
    pub key: [f32; 4],
    pub fill: [f32; 4],
    pub eye: [f32; 4],
    pub ambient: [f32; 4],
    pub palette: [[f32; 4]; PALETTE_VEC4],
}

impl SkinUniforms {
    pub fn new(camera: &Camera, aspect: f32, light: &Lighting) -> SkinUniforms {
        let key = camera.camera_to_model_dir(light.key_dir);
        let fill = camera.camera_to_model_dir(light.fill_dir);
        let eye = camera.eye();
        SkinUniforms {
            mvp: camera.view_proj(aspect).to_cols_array(),
            key: key.extend(light.key).to_array(),
            fill: fill.extend(light.fill).to_array(),
            eye: eye.extend(light.rim).to_array(),
            ambient: [light.sky, light.ground, light.specular, light.shininess],
            palette: identity_palette(),
        }
    }
}

/// Every slot the identity dual quaternion.
pub fn identity_palette() -> [[f32; 4]; PALETTE_VEC4] {
    let mut p = [[0.0; 4]; PALETTE_VEC4];
    for j in 0..MAX_GPU_JOINTS {
        p[2 * j] = [0.0, 0.0, 0.0, 1.0];
    }
    p
}

/// Fill a batch's palette slots: slot `l` gets `palette[joint_map[l]]` (identity when the
/// skeleton palette is shorter). Allocates nothing.
pub fn fill_palette(out: &mut [[f32; 4]; PALETTE_VEC4], palette: &[Transform], joint_map: &[u8]) {
    for (l, &j) in joint_map.iter().take(MAX_GPU_JOINTS).enumerate() {
        let dq = palette
            .get(j as usize)
            .map(DualQuat::from_transform)
            .unwrap_or(DualQuat::IDENTITY);
        let [r, d] = dq.to_uniform();
        out[2 * l] = r;
        out[2 * l + 1] = d;
    }
}

/// The vertex-capture shader's uniforms.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct CaptureUniforms {
    /// x: row within the block (0..4), y: target width, z: target height, w: position range (m).
    pub params: [f32; 4],
    pub palette: [[f32; 4]; PALETTE_VEC4],
}

/// The subtitle shader's uniforms.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct SubtitleUniforms {
    /// x: 2 / viewport width, y: 2 / viewport height (pixels → clip).
    pub screen: [f32; 4],
}
