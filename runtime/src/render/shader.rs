//! GLSL ES 1.00 (`#version 100`, the GLES 2.0 floor) sources and their miniquad metadata.
//!
//! Three programs: the skinned, lit avatar; the vertex capture used by tests to read GPU-skinned
//! positions back (same skinning code); and the subtitle strip. The skinning function is one
//! string shared by the first two, and `reference.rs` mirrors it on the CPU.

use super::layout::PALETTE_VEC4;
use miniquad::{ShaderMeta, UniformBlockLayout, UniformDesc, UniformType};

/// Dual-quaternion blend of four influences, sign-aligned to the first, normalised; then the
/// rigid transform of position and normal. Attribute joints and weights arrive as 0..255 floats
/// (miniquad passes `Byte4` un-normalised).
const SKIN_GLSL: &str = r#"
attribute vec3 in_pos;
attribute vec3 in_normal;
attribute vec4 in_joints;
attribute vec4 in_weights;
uniform vec4 u_palette[PALETTE_VEC4];

void skin(out vec3 pos, out vec3 nrm) {
    vec4 w = in_weights / 255.0;
    int j0 = int(in_joints.x + 0.5) * 2;
    int j1 = int(in_joints.y + 0.5) * 2;
    int j2 = int(in_joints.z + 0.5) * 2;
    int j3 = int(in_joints.w + 0.5) * 2;
    vec4 r0 = u_palette[j0];
    vec4 r = r0 * w.x;
    vec4 d = u_palette[j0 + 1] * w.x;
    vec4 q = u_palette[j1];
    float s = dot(r0, q) < 0.0 ? -w.y : w.y;
    r += q * s;
    d += u_palette[j1 + 1] * s;
    q = u_palette[j2];
    s = dot(r0, q) < 0.0 ? -w.z : w.z;
    r += q * s;
    d += u_palette[j2 + 1] * s;
    q = u_palette[j3];
    s = dot(r0, q) < 0.0 ? -w.w : w.w;
    r += q * s;
    d += u_palette[j3 + 1] * s;
    float len = length(r);
    r /= len;
    d /= len;
    vec3 v = r.xyz;
    float sw = r.w;
    pos = in_pos + 2.0 * cross(v, cross(v, in_pos) + sw * in_pos)
        + 2.0 * (sw * d.xyz - d.w * v + cross(v, d.xyz));
    nrm = in_normal + 2.0 * cross(v, cross(v, in_normal) + sw * in_normal);
}
"#;

/// Lighting per vertex, in model space: hemispherical ambient + key + fill (Lambert), a Blinn
/// highlight from the key, and a rim term. Colours are treated as gamma 2 (square in, square
/// root out) so shading falls off like light. Lit per vertex, not per pixel: under a software
/// rasteriser (llvmpipe) the per-pixel version of this cost ~15× the whole rest of the frame at
/// 480×800, and the avatar's ~6k vertices are dense enough for smooth Gouraud shading.
/// Back faces (only drawn with culling off) are lit as seen from the front.
const AVATAR_VS: &str = r#"
attribute vec4 in_color;
uniform mat4 u_mvp;
uniform vec4 u_key;
uniform vec4 u_fill;
uniform vec4 u_eye;
uniform vec4 u_ambient;
varying vec3 v_color;

void main() {
    vec3 p;
    vec3 n;
    skin(p, n);
    n = normalize(n);
    vec3 v = normalize(u_eye.xyz - p);
    vec3 c = in_color.rgb / 255.0;
    vec3 albedo = c * c;
    float hemi = mix(u_ambient.y, u_ambient.x, n.y * 0.5 + 0.5);
    float nk = dot(n, u_key.xyz);
    float key = max(nk, 0.0) * u_key.w;
    float fill = max(dot(n, u_fill.xyz), 0.0) * u_fill.w;
    float f = 1.0 - max(dot(n, v), 0.0);
    float rim = f * f * f * u_eye.w;
    vec3 h = normalize(u_key.xyz + v);
    float spec = nk > 0.0 ? pow(max(dot(n, h), 0.0), u_ambient.w) * u_ambient.z : 0.0;
    vec3 lit = albedo * (hemi + key + fill) + vec3(rim + spec);
    v_color = sqrt(clamp(lit, 0.0, 1.0));
    gl_Position = u_mvp * vec4(p, 1.0);
}
"#;

/// One varying, no arithmetic: the fragment stage is what a software rasteriser pays for per
/// pixel (and per sample with MSAA).
pub const AVATAR_FS: &str = r#"#version 100
precision mediump float;
varying vec3 v_color;

void main() {
    gl_FragColor = vec4(v_color, 1.0);
}
"#;

/// Capture: vertex `in_idx` becomes one pixel; a block of 4 rows per `width` vertices holds
/// x,y | z,1 | nx,ny | nz,1, each value as 16-bit fixed point in two 8-bit channels (positions
/// over ±range metres, normals over ±1). Packing happens in the vertex stage (highp is
/// guaranteed there, not in fragments); the fragment stage only passes exact k/255 values on.
const CAPTURE_VS: &str = r#"
attribute float in_idx;
uniform vec4 u_params;
varying vec4 v_packed;

vec2 pack16(float x, float range) {
    float u = clamp((x + range) / (2.0 * range), 0.0, 1.0);
    float q = floor(u * 65535.0 + 0.5);
    float hi = floor(q / 256.0);
    return vec2(hi, q - hi * 256.0) / 255.0;
}

void main() {
    vec3 p;
    vec3 n;
    skin(p, n);
    float row = u_params.x;
    float col = mod(in_idx, u_params.y);
    float y = floor(in_idx / u_params.y) * 4.0 + row;
    gl_Position = vec4((col + 0.5) / u_params.y * 2.0 - 1.0,
                       (y + 0.5) / u_params.z * 2.0 - 1.0, 0.0, 1.0);
    gl_PointSize = 1.0;
    if (row < 0.5) {
        v_packed = vec4(pack16(p.x, u_params.w), pack16(p.y, u_params.w));
    } else if (row < 1.5) {
        v_packed = vec4(pack16(p.z, u_params.w), 1.0, 1.0);
    } else if (row < 2.5) {
        v_packed = vec4(pack16(n.x, 1.0), pack16(n.y, 1.0));
    } else {
        v_packed = vec4(pack16(n.z, 1.0), 1.0, 1.0);
    }
}
"#;

pub const CAPTURE_FS: &str = r#"#version 100
precision mediump float;
varying vec4 v_packed;
void main() {
    gl_FragColor = v_packed;
}
"#;

pub const SUBTITLE_VS: &str = r#"#version 100
attribute vec2 in_pos;
attribute vec2 in_uv;
attribute vec4 in_color;
uniform vec4 u_screen;
varying vec2 v_uv;
varying vec4 v_color;
void main() {
    gl_Position = vec4(in_pos.x * u_screen.x - 1.0, 1.0 - in_pos.y * u_screen.y, 0.0, 1.0);
    v_uv = in_uv;
    v_color = in_color / 255.0;
}
"#;

pub const SUBTITLE_FS: &str = r#"#version 100
precision mediump float;
uniform sampler2D u_font;
varying vec2 v_uv;
varying vec4 v_color;
void main() {
    gl_FragColor = vec4(v_color.rgb, v_color.a * texture2D(u_font, v_uv).a);
}
"#;

fn with_skin(body: &str) -> String {
    format!(
        "#version 100\n{}{}",
        SKIN_GLSL.replace(
            "u_palette[PALETTE_VEC4]",
            &format!("u_palette[{PALETTE_VEC4}]")
        ),
        body
    )
}

/// The avatar vertex shader source.
pub fn avatar_vs() -> String {
    with_skin(AVATAR_VS)
}

/// The capture vertex shader source.
pub fn capture_vs() -> String {
    with_skin(CAPTURE_VS)
}

/// Uniforms of the avatar program, in the order of [`SkinUniforms`].
pub fn avatar_meta() -> ShaderMeta {
    ShaderMeta {
        uniforms: UniformBlockLayout {
            uniforms: vec![
                UniformDesc::new("u_mvp", UniformType::Mat4),
                UniformDesc::new("u_key", UniformType::Float4),
                UniformDesc::new("u_fill", UniformType::Float4),
                UniformDesc::new("u_eye", UniformType::Float4),
                UniformDesc::new("u_ambient", UniformType::Float4),
                UniformDesc::new("u_palette", UniformType::Float4).array(PALETTE_VEC4),
            ],
        },
        images: vec![],
    }
}

/// Uniforms of the capture program, in the order of [`CaptureUniforms`].
pub fn capture_meta() -> ShaderMeta {
    ShaderMeta {
        uniforms: UniformBlockLayout {
            uniforms: vec![
                UniformDesc::new("u_params", UniformType::Float4),
                UniformDesc::new("u_palette", UniformType::Float4).array(PALETTE_VEC4),
            ],
        },
        images: vec![],
    }
}

/// Uniforms of the subtitle program, in the order of [`SubtitleUniforms`].
pub fn subtitle_meta() -> ShaderMeta {
    ShaderMeta {
        uniforms: UniformBlockLayout {
            uniforms: vec![UniformDesc::new("u_screen", UniformType::Float4)],
        },
        images: vec!["u_font".to_string()],
    }
}

/// Uniform vectors a layout occupies under the GLSL ES 1.00 packing rules, worst case: every
/// scalar/vec2/vec3/vec4 element takes a whole row, a mat4 four.
pub fn vec4_count(meta: &ShaderMeta) -> usize {
    meta.uniforms
        .uniforms
        .iter()
        .map(|u| {
            let rows = match u.uniform_type {
                UniformType::Mat4 => 4,
                _ => 1,
            };
            rows * u.array_count
        })
        .sum()
}

/// Bytes a layout's uniform struct must have (what miniquad reads).
pub fn byte_size(meta: &ShaderMeta) -> usize {
    meta.uniforms
        .uniforms
        .iter()
        .map(|u| u.uniform_type.size() * u.array_count)
        .sum()
}

#[cfg(test)]
mod tests {
    use super::super::layout::{CaptureUniforms, SkinUniforms, SubtitleUniforms};
    use super::super::layout::{
        GLES2_MIN_FRAGMENT_UNIFORM_VECTORS, GLES2_MIN_VERTEX_UNIFORM_VECTORS,
    };
    use super::*;

    #[test]
    fn uniforms_fit_the_gles2_guarantee() {
        let avatar = vec4_count(&avatar_meta());
        let capture = vec4_count(&capture_meta());
        assert_eq!(avatar, 120);
        assert!(
            avatar <= GLES2_MIN_VERTEX_UNIFORM_VECTORS,
            "avatar uses {avatar} vec4"
        );
        assert!(
            capture <= GLES2_MIN_VERTEX_UNIFORM_VECTORS,
            "capture uses {capture} vec4"
        );
        // Every declared uniform is read by the vertex stage (lighting is per vertex), so all
        // 120 count against the vertex limit; the fragment stage declares none.
        for u in avatar_meta().uniforms.uniforms {
            assert!(
                avatar_vs().contains(&format!(" {};", u.name))
                    || avatar_vs().contains(&format!(" {}[", u.name)),
                "{} not in the vertex shader",
                u.name
            );
        }
        let fragment: usize = avatar_meta()
            .uniforms
            .uniforms
            .iter()
            .filter(|u| AVATAR_FS.contains(&u.name))
            .map(|u| u.array_count)
            .sum();
        assert_eq!(fragment, 0);
        assert!(fragment <= GLES2_MIN_FRAGMENT_UNIFORM_VECTORS);
    }

    #[test]
    fn uniform_structs_match_the_declared_layouts() {
        assert_eq!(
            byte_size(&avatar_meta()),
            std::mem::size_of::<SkinUniforms>()
        );
        assert_eq!(
            byte_size(&capture_meta()),
            std::mem::size_of::<CaptureUniforms>()
        );
        assert_eq!(
            byte_size(&subtitle_meta()),
            std::mem::size_of::<SubtitleUniforms>()
        );
    }

    #[test]
    fn sources_are_glsl_100_with_the_sized_palette() {
        for src in [avatar_vs(), capture_vs()] {
            assert!(src.starts_with("#version 100\n"));
            assert!(src.contains(&format!("uniform vec4 u_palette[{PALETTE_VEC4}];")));
            // Every declared uniform is in the source under the same name.
        }
        for u in avatar_meta().uniforms.uniforms {
            assert!(
                avatar_vs().contains(&u.name) || AVATAR_FS.contains(&u.name),
                "{}",
                u.name
            );
        }
        for src in [AVATAR_FS, CAPTURE_FS, SUBTITLE_VS, SUBTITLE_FS] {
            assert!(src.starts_with("#version 100\n"));
        }
    }
}
