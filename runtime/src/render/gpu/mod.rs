//! The miniquad renderer: mesh upload, GPU dual-quaternion skinning, lighting and the face's
//! blend, drawn into the current pass ([`Renderer::prepare`] on the CPU, [`Renderer::submit`] the
//! GL calls). Its other jobs are a module each: [`subtitle`] (the text strip across the bottom),
//! [`capture`] (GPU-skinned vertices read back, for tests and self checks) and [`offscreen`]
//! (colour + depth targets with read-back, for headless export and tests).
//!
//! Per frame nothing is allocated: uniforms are built on the stack, buffers and pipelines are
//! made in [`Renderer::new`] (the capture resources on first capture).

mod capture;
mod offscreen;
mod subtitle;

pub use capture::CAPTURE_RANGE;
pub use offscreen::{render_offscreen, Offscreen};
pub use subtitle::{SubtitleStyle, MAX_SUBTITLE_CHARS};

use capture::Capture;
use subtitle::Subtitle;

use super::batch::{self, BatchError};
use super::camera::Camera;
use super::face_blend::FaceBlend;
use super::layout::{fill_palette, Lighting, SkinUniforms, MAX_GPU_JOINTS};
use super::shader;
use crate::face::FaceWeights;
use crate::mesh::SkinnedMesh;
use crate::skeleton::Transform;
use miniquad::{
    BufferId, BufferLayout, BufferSource, BufferType, BufferUsage, Comparison, CullFace,
    FrontFaceOrder, Pipeline, PipelineParams, RenderingBackend, ShaderSource, UniformsSource,
    VertexAttribute, VertexFormat,
};

/// A pixel rectangle in GL convention (origin bottom-left).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Viewport {
    pub x: i32,
    pub y: i32,
    pub width: i32,
    pub height: i32,
}

impl Viewport {
    pub fn full(width: i32, height: i32) -> Viewport {
        Viewport {
            x: 0,
            y: 0,
            width,
            height,
        }
    }

    fn aspect(&self) -> f32 {
        self.width.max(1) as f32 / self.height.max(1) as f32
    }
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("mesh: {0}")]
    Mesh(#[from] BatchError),
    #[error("{what} shader: {message}")]
    Shader { what: &'static str, message: String },
    #[error("capture buffers hold {got} vertices, the mesh has {need}")]
    CaptureTooSmall { got: usize, need: usize },
}

/// The window configuration the renderer is meant for: 4× MSAA when the platform offers it,
/// GLX with EGL fallback on X11 (EGL/GLES elsewhere).
pub fn window_conf(title: &str, width: i32, height: i32) -> miniquad::conf::Conf {
    miniquad::conf::Conf {
        window_title: title.to_string(),
        window_width: width,
        window_height: height,
        sample_count: 4,
        ..Default::default()
    }
}

struct GpuBatch {
    /// positions, normals, colours, joints, weights
    buffers: [BufferId; 5],
    index: BufferId,
    index_count: i32,
    vertex_count: usize,
    joint_map: Vec<u8>,
    source_vertex: Vec<u16>,
    /// The face shapes over this batch's leading vertices (positions and normals buffers are
    /// dynamic then), and whether the blended prefix awaits upload.
    face: Option<FaceBlend>,
    face_dirty: bool,
    /// Capture: per-vertex source index as float, and a 0..n point index buffer.
    capture: Option<(BufferId, BufferId)>,
}

/// Draws one skinned mesh.
pub struct Renderer {
    /// cull back (CCW front), cull back (CW front: mirrored camera), no culling
    pipelines: [Pipeline; 3],
    batches: Vec<GpuBatch>,
    vertex_count: usize,
    subtitle: Subtitle,
    capture: Option<Capture>,
    /// Uniforms of the next [`Renderer::submit`], one per batch (made in [`Renderer::prepare`]).
    uniforms: Vec<SkinUniforms>,
    /// Pipeline index and viewport of the prepared frame; `None` until the first prepare.
    prepared: Option<(usize, Viewport)>,
    pub lighting: Lighting,
    /// Back-face culling (on by default; turn off for meshes with inconsistent winding).
    pub cull: bool,
}

fn new_program(
    ctx: &mut dyn RenderingBackend,
    what: &'static str,
    vertex: &str,
    fragment: &str,
    meta: miniquad::ShaderMeta,
) -> Result<miniquad::ShaderId, RenderError> {
    ctx.new_shader(ShaderSource::Glsl { vertex, fragment }, meta)
        .map_err(|e| RenderError::Shader {
            what,
            message: e.to_string(),
        })
}

/// Buffer layouts for `N` attributes, each in a buffer of its own (tightly packed, per vertex).
fn separate_buffers<const N: usize>() -> [BufferLayout; N] {
    std::array::from_fn(|_| BufferLayout::default())
}

fn vbuf<T>(ctx: &mut dyn RenderingBackend, data: &[T]) -> BufferId {
    ctx.new_buffer(
        BufferType::VertexBuffer,
        BufferUsage::Immutable,
        BufferSource::slice(data),
    )
}

const SKIN_ATTRIBUTES: [VertexAttribute; 5] = [
    VertexAttribute::with_buffer("in_pos", VertexFormat::Float3, 0),
    VertexAttribute::with_buffer("in_normal", VertexFormat::Float3, 1),
    VertexAttribute::with_buffer("in_color", VertexFormat::Byte4, 2),
    VertexAttribute::with_buffer("in_joints", VertexFormat::Byte4, 3),
    VertexAttribute::with_buffer("in_weights", VertexFormat::Byte4, 4),
];

impl Renderer {
    /// Upload `mesh` (split into draws of ≤ [`MAX_GPU_JOINTS`] joints if needed) and build the
    /// pipelines. Fails on an inconsistent mesh or a shader the driver rejects.
    pub fn new(
        ctx: &mut dyn RenderingBackend,
        mesh: &SkinnedMesh,
    ) -> Result<Renderer, RenderError> {
        let mut batches = batch::split(mesh, MAX_GPU_JOINTS)?;
        let faces: Vec<Option<FaceBlend>> = batches
            .iter_mut()
            .map(|b| {
                let count = batch::face_first(b, &mesh.face);
                FaceBlend::new(&b.mesh, count)
            })
            .collect();
        let shader = new_program(
            ctx,
            "avatar",
            &shader::avatar_vs(),
            shader::AVATAR_FS,
            shader::avatar_meta(),
        )?;
        let layouts = separate_buffers::<5>();
        let params = |cull_face, front_face_order| PipelineParams {
            cull_face,
            front_face_order,
            depth_test: Comparison::LessOrEqual,
            depth_write: true,
            ..Default::default()
        };
        let pipelines = [
            ctx.new_pipeline(
                &layouts,
                &SKIN_ATTRIBUTES,
                shader,
                params(CullFace::Back, FrontFaceOrder::CounterClockwise),
            ),
            ctx.new_pipeline(
                &layouts,
                &SKIN_ATTRIBUTES,
                shader,
                params(CullFace::Back, FrontFaceOrder::Clockwise),
            ),
            ctx.new_pipeline(
                &layouts,
                &SKIN_ATTRIBUTES,
                shader,
                params(CullFace::Nothing, FrontFaceOrder::CounterClockwise),
            ),
        ];
        let batches: Vec<GpuBatch> = batches
            .into_iter()
            .zip(faces)
            .map(|(b, face)| {
                let m = &b.mesh;
                // The face's vertices are re-uploaded when it moves: glBufferSubData of a prefix.
                let usage = if face.is_some() {
                    BufferUsage::Dynamic
                } else {
                    BufferUsage::Immutable
                };
                let buffers = [
                    ctx.new_buffer(
                        BufferType::VertexBuffer,
                        usage,
                        BufferSource::slice(&m.positions),
                    ),
                    ctx.new_buffer(
                        BufferType::VertexBuffer,
                        usage,
                        BufferSource::slice(&m.normals),
                    ),
                    vbuf(ctx, &m.colors),
                    vbuf(ctx, &m.joints),
                    vbuf(ctx, &m.weights),
                ];
                // An empty index buffer is not portable; give empty batches one dummy index.
                let idx: &[u16] = if m.indices.is_empty() {
                    &[0]
                } else {
                    &m.indices
                };
                let index = ctx.new_buffer(
                    BufferType::IndexBuffer,
                    BufferUsage::Immutable,
                    BufferSource::slice(idx),
                );
                GpuBatch {
                    buffers,
                    index,
                    index_count: m.indices.len() as i32,
                    vertex_count: m.positions.len(),
                    joint_map: b.joint_map,
                    source_vertex: b.source_vertex,
                    face,
                    face_dirty: false,
                    capture: None,
                }
            })
            .collect();
        let subtitle = Subtitle::new(ctx)?;
        let mut uniforms = Vec::new();
        uniforms.resize_with(batches.len(), || {
            SkinUniforms::new(&Camera::front(), 1.0, &Lighting::default())
        });
        Ok(Renderer {
            pipelines,
            uniforms,
            prepared: None,
            batches,
            vertex_count: mesh.vertex_count(),
            subtitle,
            capture: None,
            lighting: Lighting::default(),
            cull: true,
        })
    }

    /// The face for the next frames, a weight per channel of [`crate::face`] (what
    /// `Signer::face()` gives): the face shapes are blended on the CPU now, over the vertices
    /// they move only, and uploaded by the next [`Renderer::submit`]. Neutral until called; a
    /// repeated face costs a comparison. Allocates nothing.
    pub fn set_face(&mut self, weights: &FaceWeights) {
        for b in &mut self.batches {
            if let Some(f) = &mut b.face {
                b.face_dirty |= f.update(weights);
            }
        }
    }

    /// Vertices the face shapes move (0 for a mesh without face shapes).
    pub fn face_vertices(&self) -> usize {
        self.batches
            .iter()
            .filter_map(|b| b.face.as_ref())
            .map(FaceBlend::count)
            .sum()
    }

    fn upload_face(&mut self, ctx: &mut dyn RenderingBackend) {
        for b in &mut self.batches {
            if let (true, Some(f)) = (b.face_dirty, &b.face) {
                ctx.buffer_update(b.buffers[0], BufferSource::slice(f.positions()));
                ctx.buffer_update(b.buffers[1], BufferSource::slice(f.normals()));
                b.face_dirty = false;
            }
        }
    }

    /// How many draws one frame of this mesh takes (1 unless it uses > [`MAX_GPU_JOINTS`] joints).
    pub fn draw_count(&self) -> usize {
        self.batches.len()
    }

    /// Draw the mesh posed by `palette` (skeleton order, world × inverse bind) into the current
    /// pass, within `viewport`. Call between `begin_pass`/`begin_default_pass` and
    /// `end_render_pass`; the pass should clear depth. Same as [`Renderer::prepare`] then
    /// [`Renderer::submit`].
    pub fn draw(
        &mut self,
        ctx: &mut dyn RenderingBackend,
        palette: &[Transform],
        camera: &Camera,
        viewport: Viewport,
    ) {
        self.prepare(palette, camera, viewport);
        self.submit(ctx);
    }

    /// The CPU half of [`Renderer::draw`], no GL call: camera, lights and the palette as dual
    /// quaternions into the uniform blocks kept for [`Renderer::submit`].
    pub fn prepare(&mut self, palette: &[Transform], camera: &Camera, viewport: Viewport) {
        let base = SkinUniforms::new(camera, viewport.aspect(), &self.lighting);
        for (u, b) in self.uniforms.iter_mut().zip(&self.batches) {
            u.mvp = base.mvp;
            u.key = base.key;
            u.fill = base.fill;
            u.eye = base.eye;
            u.ambient = base.ambient;
            fill_palette(&mut u.palette, palette, &b.joint_map);
        }
        let p = match (self.cull, camera.mirror) {
            (false, _) => 2,
            (true, false) => 0,
            (true, true) => 1,
        };
        self.prepared = Some((p, viewport));
    }

    /// The GL half of [`Renderer::draw`]: the draw calls of the last [`Renderer::prepare`]
    /// (nothing before the first). With a software driver (llvmpipe) the vertex shading runs
    /// inside these calls.
    pub fn submit(&mut self, ctx: &mut dyn RenderingBackend) {
        let Some((p, viewport)) = self.prepared else {
            return;
        };
        self.upload_face(ctx);
        ctx.apply_viewport(viewport.x, viewport.y, viewport.width, viewport.height);
        ctx.apply_pipeline(&self.pipelines[p]);
        for (b, u) in self.batches.iter().zip(&self.uniforms) {
            if b.index_count == 0 {
                continue;
            }
            ctx.apply_bindings_from_slice(&b.buffers, b.index, &[]);
            ctx.apply_uniforms(UniformsSource::table(u));
            ctx.draw(0, b.index_count, 1);
        }
    }

    /// Free the GPU resources.
    pub fn delete(self, ctx: &mut dyn RenderingBackend) {
        for b in &self.batches {
            for buf in b.buffers {
                ctx.delete_buffer(buf);
            }
            ctx.delete_buffer(b.index);
            if let Some((a, c)) = b.capture {
                ctx.delete_buffer(a);
                ctx.delete_buffer(c);
            }
        }
        for p in self.pipelines {
            ctx.delete_pipeline(p);
        }
        self.subtitle.delete(ctx);
        if let Some(c) = self.capture {
            c.delete(ctx);
        }
    }
}
