//! The miniquad renderer: mesh upload, GPU dual-quaternion skinning, lighting, subtitle strip,
//! offscreen targets with read-back, and a vertex-capture path that reads GPU-skinned positions
//! back for tests.
//!
//! Per frame nothing is allocated: uniforms are built on the stack, buffers and pipelines are
//! made in [`Renderer::new`] (the capture resources on first capture).

use super::batch::{self, BatchError};
use super::camera::Camera;
use super::face_blend::FaceBlend;
use super::font;
use super::layout::{
    fill_palette, identity_palette, CaptureUniforms, Lighting, SkinUniforms, SubtitleUniforms,
    MAX_GPU_JOINTS,
};
use super::shader;
use crate::face::FaceWeights;
use crate::mesh::SkinnedMesh;
use crate::skeleton::Transform;
use miniquad::{
    BlendFactor, BlendState, BlendValue, BufferId, BufferLayout, BufferSource, BufferType,
    BufferUsage, Comparison, CullFace, Equation, FilterMode, FrontFaceOrder, PassAction, Pipeline,
    PipelineParams, PrimitiveType, RenderPass, RenderingBackend, ShaderSource, TextureFormat,
    TextureId, TextureParams, UniformsSource, VertexAttribute, VertexFormat,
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

/// Subtitle strip appearance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubtitleStyle {
    /// Text size as a pixel scale (the text is 8 × scale pixels high); 0 picks one from the
    /// viewport height (40 px at 800 px).
    pub scale: u32,
    pub text: [u8; 4],
    /// The marked part of the line (the letter on the hands while a word is spelled).
    pub highlight: [u8; 4],
    pub background: [u8; 4],
}

impl Default for SubtitleStyle {
    fn default() -> Self {
        SubtitleStyle {
            scale: 0,
            text: [255, 255, 255, 255],
            highlight: [255, 204, 0, 255],
            background: [0, 0, 0, 170],
        }
    }
}

/// Most characters one subtitle line shows; longer text is cut.
pub const MAX_SUBTITLE_CHARS: usize = 96;

/// Range (± metres) of the 16-bit fixed point used by [`Renderer::capture_skinned`]:
/// resolution 8 m / 65535 ≈ 0.12 mm.
pub const CAPTURE_RANGE: f32 = 4.0;
const CAPTURE_MAX_WIDTH: usize = 1024;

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

#[repr(C)]
#[derive(Clone, Copy)]
struct SubVertex {
    pos: [f32; 2],
    uv: [f32; 2],
    color: [u8; 4],
}

/// The subtitle's text size in pixels: the style's, or else the viewport height's (1/20),
/// shrunk until the whole line fits the width (a long spelled word and its tag shrink rather
/// than lose their end), never below 8 px.
pub(crate) fn subtitle_px(
    text: &str,
    vp: Viewport,
    style: &SubtitleStyle,
    atlas: &font::Atlas,
) -> f32 {
    let want = if style.scale > 0 {
        8.0 * style.scale as f32
    } else {
        (vp.height.max(1) as f32 / 20.0).clamp(8.0, 96.0)
    };
    let em: f32 = text
        .chars()
        .take(MAX_SUBTITLE_CHARS)
        .map(|c| atlas.advance(c))
        .sum::<f32>()
        / font::ATLAS_PX;
    let room = vp.width.max(1) as f32 * 0.96;
    if em * want <= room {
        want
    } else {
        (room / em.max(1e-3)).floor().max(8.0)
    }
}

struct Subtitle {
    pipeline: Pipeline,
    atlas: font::Atlas,
    font: TextureId,
    vbuf: BufferId,
    ibuf: BufferId,
    verts: Vec<SubVertex>,
    viewport: Viewport,
}

struct Capture {
    pipeline: Pipeline,
    target: TextureId,
    pass: RenderPass,
    width: usize,
    height: usize,
    bytes: Vec<u8>,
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
        let layouts = [
            BufferLayout::default(),
            BufferLayout::default(),
            BufferLayout::default(),
            BufferLayout::default(),
            BufferLayout::default(),
        ];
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

    /// Draw a one-line subtitle strip across the bottom of `viewport`, anti-aliased glyphs of
    /// the embedded fonts (ASCII and the dictionary's Han characters, see `font.rs`; show other
    /// characters as pinyin or gloss). Call after [`Renderer::draw`], in the same pass.
    pub fn draw_subtitle(
        &mut self,
        ctx: &mut dyn RenderingBackend,
        text: &str,
        viewport: Viewport,
        style: &SubtitleStyle,
    ) {
        self.subtitle.layout(text, 0..0, viewport, style);
        self.subtitle.submit(ctx);
    }

    /// [`Renderer::draw_subtitle`] with the characters of `mark` (a byte range of `text`, what
    /// `subtitle::subtitle_line_marked` gives) in the style's highlight colour.
    pub fn draw_subtitle_marked(
        &mut self,
        ctx: &mut dyn RenderingBackend,
        text: &str,
        mark: std::ops::Range<usize>,
        viewport: Viewport,
        style: &SubtitleStyle,
    ) {
        self.subtitle.layout(text, mark, viewport, style);
        self.subtitle.submit(ctx);
    }

    /// The CPU half of [`Renderer::draw_subtitle`] (glyph layout, no GL call).
    pub fn prepare_subtitle(&mut self, text: &str, viewport: Viewport, style: &SubtitleStyle) {
        self.subtitle.layout(text, 0..0, viewport, style);
    }

    /// The CPU half of [`Renderer::draw_subtitle_marked`].
    pub fn prepare_subtitle_marked(
        &mut self,
        text: &str,
        mark: std::ops::Range<usize>,
        viewport: Viewport,
        style: &SubtitleStyle,
    ) {
        self.subtitle.layout(text, mark, viewport, style);
    }

    /// The GL half of [`Renderer::draw_subtitle`]: upload and draw the last layout.
    pub fn submit_subtitle(&mut self, ctx: &mut dyn RenderingBackend) {
        self.subtitle.submit(ctx);
    }

    /// Skin on the GPU and read the results back: for every source vertex its skinned position
    /// (m) and normal, decoded from 16-bit fixed point (positions over ±[`CAPTURE_RANGE`]).
    /// Vertices no triangle uses come back as NaN. Needs its own render pass, so call it
    /// outside any other pass. Meant for tests and start-up self checks, not per frame.
    pub fn capture_skinned(
        &mut self,
        ctx: &mut dyn RenderingBackend,
        palette: &[Transform],
        positions: &mut [[f32; 3]],
        normals: &mut [[f32; 3]],
    ) -> Result<(), RenderError> {
        let n = self.vertex_count;
        if positions.len() < n || normals.len() < n {
            return Err(RenderError::CaptureTooSmall {
                got: positions.len().min(normals.len()),
                need: n,
            });
        }
        if self.capture.is_none() {
            self.capture = Some(Capture::new(ctx, n)?);
        }
        self.upload_face(ctx);
        let cap = self.capture.as_mut().expect("created above");
        for b in &mut self.batches {
            if b.capture.is_none() {
                let idx: Vec<f32> = b.source_vertex.iter().map(|&v| v as f32).collect();
                let mut points: Vec<u16> = (0..b.vertex_count as u16).collect();
                if points.is_empty() {
                    points.push(0);
                }
                let idx_buf = vbuf(ctx, if idx.is_empty() { &[0.0f32] } else { &idx });
                let points = ctx.new_buffer(
                    BufferType::IndexBuffer,
                    BufferUsage::Immutable,
                    BufferSource::slice(&points),
                );
                b.capture = Some((idx_buf, points));
            }
        }
        ctx.begin_pass(Some(cap.pass), PassAction::clear_color(0.0, 0.0, 0.0, 0.0));
        ctx.apply_viewport(0, 0, cap.width as i32, cap.height as i32);
        ctx.apply_pipeline(&cap.pipeline);
        let mut u = CaptureUniforms {
            params: [0.0, cap.width as f32, cap.height as f32, CAPTURE_RANGE],
            palette: identity_palette(),
        };
        for b in &self.batches {
            let Some((idx_buf, points)) = b.capture else {
                continue;
            };
            if b.vertex_count == 0 {
                continue;
            }
            fill_palette(&mut u.palette, palette, &b.joint_map);
            let bufs = [
                b.buffers[0],
                b.buffers[1],
                b.buffers[3],
                b.buffers[4],
                idx_buf,
            ];
            ctx.apply_bindings_from_slice(&bufs, points, &[]);
            for row in 0..4 {
                u.params[0] = row as f32;
                ctx.apply_uniforms(UniformsSource::table(&u));
                ctx.draw(0, b.vertex_count as i32, 1);
            }
        }
        ctx.end_render_pass();
        ctx.texture_read_pixels(cap.target, &mut cap.bytes);
        let (w, bytes) = (cap.width, &cap.bytes);
        let px = |x: usize, y: usize| {
            let o = (y * w + x) * 4;
            [bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]
        };
        let un = |hi: u8, lo: u8, range: f32| {
            let q = hi as f32 * 256.0 + lo as f32;
            q / 65535.0 * 2.0 * range - range
        };
        for i in 0..n {
            let (x, y) = (i % w, (i / w) * 4);
            let [a, b, c, d] = px(x, y);
            let [e, f, g, h] = px(x, y + 1);
            let [k, l, m, o] = px(x, y + 2);
            let [p, q, r, s] = px(x, y + 3);
            if g != 255 || h != 255 || r != 255 || s != 255 {
                positions[i] = [f32::NAN; 3];
                normals[i] = [f32::NAN; 3];
                continue;
            }
            let pr = CAPTURE_RANGE;
            positions[i] = [un(a, b, pr), un(c, d, pr), un(e, f, pr)];
            normals[i] = [un(k, l, 1.0), un(m, o, 1.0), un(p, q, 1.0)];
        }
        Ok(())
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
        ctx.delete_buffer(self.subtitle.vbuf);
        ctx.delete_buffer(self.subtitle.ibuf);
        ctx.delete_texture(self.subtitle.font);
        ctx.delete_pipeline(self.subtitle.pipeline);
        if let Some(c) = self.capture {
            ctx.delete_render_pass(c.pass);
            ctx.delete_texture(c.target);
            ctx.delete_pipeline(c.pipeline);
        }
    }
}

impl Capture {
    fn new(ctx: &mut dyn RenderingBackend, n: usize) -> Result<Capture, RenderError> {
        let shader = new_program(
            ctx,
            "capture",
            &shader::capture_vs(),
            shader::CAPTURE_FS,
            shader::capture_meta(),
        )?;
        let attrs = [
            VertexAttribute::with_buffer("in_pos", VertexFormat::Float3, 0),
            VertexAttribute::with_buffer("in_normal", VertexFormat::Float3, 1),
            VertexAttribute::with_buffer("in_joints", VertexFormat::Byte4, 2),
            VertexAttribute::with_buffer("in_weights", VertexFormat::Byte4, 3),
            VertexAttribute::with_buffer("in_idx", VertexFormat::Float1, 4),
        ];
        let layouts = [
            BufferLayout::default(),
            BufferLayout::default(),
            BufferLayout::default(),
            BufferLayout::default(),
            BufferLayout::default(),
        ];
        let pipeline = ctx.new_pipeline(
            &layouts,
            &attrs,
            shader,
            PipelineParams {
                primitive_type: PrimitiveType::Points,
                ..Default::default()
            },
        );
        // Power-of-two width keeps `idx / width` exact in the shader.
        let width = n.max(1).next_power_of_two().min(CAPTURE_MAX_WIDTH);
        let height = 4 * n.max(1).div_ceil(width);
        let target = ctx.new_render_texture(TextureParams {
            width: width as u32,
            height: height as u32,
            format: TextureFormat::RGBA8,
            min_filter: FilterMode::Nearest,
            mag_filter: FilterMode::Nearest,
            ..Default::default()
        });
        let pass = ctx.new_render_pass(target, None);
        Ok(Capture {
            pipeline,
            target,
            pass,
            width,
            height,
            bytes: vec![0; width * height * 4],
        })
    }
}

impl Subtitle {
    fn new(ctx: &mut dyn RenderingBackend) -> Result<Subtitle, RenderError> {
        let shader = new_program(
            ctx,
            "subtitle",
            shader::SUBTITLE_VS,
            shader::SUBTITLE_FS,
            shader::subtitle_meta(),
        )?;
        let pipeline = ctx.new_pipeline(
            &[BufferLayout::default()],
            &[
                VertexAttribute::new("in_pos", VertexFormat::Float2),
                VertexAttribute::new("in_uv", VertexFormat::Float2),
                VertexAttribute::new("in_color", VertexFormat::Byte4),
            ],
            shader,
            PipelineParams {
                color_blend: Some(BlendState::new(
                    Equation::Add,
                    BlendFactor::Value(BlendValue::SourceAlpha),
                    BlendFactor::OneMinusValue(BlendValue::SourceAlpha),
                )),
                // Alpha accumulates, so the strip is opaque on a transparent export too.
                alpha_blend: Some(BlendState::new(
                    Equation::Add,
                    BlendFactor::One,
                    BlendFactor::OneMinusValue(BlendValue::SourceAlpha),
                )),
                ..Default::default()
            },
        );
        let mut atlas = font::Atlas::build();
        // RGBA8 (white, coverage in alpha): miniquad's one-channel format is GL_R8 plus a
        // swizzle on native GL, which a GLES 2.0 device does not have. Uploaded in bands of
        // rows, so the RGBA copy never exists whole in memory.
        let font = ctx.new_texture(
            miniquad::TextureAccess::Static,
            miniquad::TextureSource::Empty,
            TextureParams {
                width: atlas.width as u32,
                height: atlas.height as u32,
                format: TextureFormat::RGBA8,
                min_filter: FilterMode::Linear,
                mag_filter: FilterMode::Linear,
                ..Default::default()
            },
        );
        const BAND: usize = 32;
        let mut band = Vec::with_capacity(atlas.width * BAND * 4);
        for (i, rows) in atlas.alpha.chunks(atlas.width * BAND).enumerate() {
            band.clear();
            band.extend(rows.iter().flat_map(|&a| [255, 255, 255, a]));
            let h = rows.len() / atlas.width;
            ctx.texture_update_part(
                font,
                0,
                (i * BAND) as i32,
                atlas.width as i32,
                h as i32,
                &band,
            );
        }
        // The glyph table stays; the pixels live on the GPU now.
        atlas.alpha = Vec::new();
        let quads = MAX_SUBTITLE_CHARS + 1;
        let vbuf = ctx.new_buffer(
            BufferType::VertexBuffer,
            BufferUsage::Dynamic,
            BufferSource::empty::<SubVertex>(quads * 4),
        );
        let indices: Vec<u16> = (0..quads as u16)
            .flat_map(|q| [0, 1, 2, 0, 2, 3].map(|k| q * 4 + k))
            .collect();
        let ibuf = ctx.new_buffer(
            BufferType::IndexBuffer,
            BufferUsage::Immutable,
            BufferSource::slice(&indices),
        );
        Ok(Subtitle {
            pipeline,
            atlas,
            font,
            vbuf,
            ibuf,
            verts: Vec::with_capacity(quads * 4),
            viewport: Viewport::full(1, 1),
        })
    }

    fn quad(&mut self, x0: f32, y0: f32, x1: f32, y1: f32, uv: [f32; 4], color: [u8; 4]) {
        let [u0, v0, u1, v1] = uv;
        for (pos, uv) in [
            ([x0, y0], [u0, v0]),
            ([x1, y0], [u1, v0]),
            ([x1, y1], [u1, v1]),
            ([x0, y1], [u0, v1]),
        ] {
            self.verts.push(SubVertex { pos, uv, color });
        }
    }

    /// One quad for the strip, one per glyph that fits, centred; the characters of `mark`
    /// (a byte range of `text`) in the highlight colour.
    fn layout(
        &mut self,
        text: &str,
        mark: std::ops::Range<usize>,
        vp: Viewport,
        style: &SubtitleStyle,
    ) {
        let (w, h) = (vp.width.max(1) as f32, vp.height.max(1) as f32);
        let px = subtitle_px(text, vp, style, &self.atlas);
        let k = px / font::ATLAS_PX;
        let (aw, ah) = (self.atlas.width as f32, self.atlas.height as f32);
        let (mut count, mut width) = (0usize, 0.0f32);
        for c in text.chars().take(MAX_SUBTITLE_CHARS) {
            let adv = self.atlas.advance(c) * k;
            if width + adv > w * 0.98 {
                break;
            }
            width += adv;
            count += 1;
        }
        let strip_h = (px * 1.5).round();
        self.verts.clear();
        let solid = [1.5 / aw, 1.5 / ah, 2.5 / aw, 2.5 / ah];
        self.quad(0.0, h - strip_h, w, h, solid, style.background);
        // Capitals and Han characters centred vertically in the strip.
        let baseline = (h - strip_h * 0.5 + self.atlas.cap_height * k * 0.5).round();
        let mut x = ((w - width) * 0.5).floor();
        for (at, c) in text.char_indices().take(count) {
            let Some(g) = self.atlas.glyph(c).copied() else {
                x += self.atlas.advance(c) * k;
                continue;
            };
            if g.w > 0 && g.h > 0 {
                let uv = [
                    g.x as f32 / aw,
                    g.y as f32 / ah,
                    (g.x + g.w) as f32 / aw,
                    (g.y + g.h) as f32 / ah,
                ];
                let x0 = x + g.xmin * k;
                let y1 = baseline - g.ymin * k;
                let y0 = y1 - g.h as f32 * k;
                let color = if mark.contains(&at) {
                    style.highlight
                } else {
                    style.text
                };
                self.quad(x0, y0, x0 + g.w as f32 * k, y1, uv, color);
            }
            x += g.advance * k;
        }
        self.viewport = vp;
    }

    fn submit(&mut self, ctx: &mut dyn RenderingBackend) {
        let vp = self.viewport;
        let (w, h) = (vp.width.max(1) as f32, vp.height.max(1) as f32);
        if self.verts.is_empty() {
            return;
        }
        ctx.buffer_update(self.vbuf, BufferSource::slice(&self.verts));
        ctx.apply_viewport(vp.x, vp.y, vp.width, vp.height);
        ctx.apply_pipeline(&self.pipeline);
        ctx.apply_bindings_from_slice(&[self.vbuf], self.ibuf, &[self.font]);
        ctx.apply_uniforms(UniformsSource::table(&SubtitleUniforms {
            screen: [2.0 / w, 2.0 / h, 0.0, 0.0],
        }));
        ctx.draw(0, (self.verts.len() / 4 * 6) as i32, 1);
    }
}

/// An offscreen colour + depth target with RGBA8 read-back, for headless export and tests.
/// With `samples > 1` and a backend that resolves multisampled passes (not GLES 2 / WebGL 1) it
/// renders with MSAA and resolves into the read-back texture; otherwise it falls back to 1.
pub struct Offscreen {
    pub width: u32,
    pub height: u32,
    samples: i32,
    color: TextureId,
    depth: TextureId,
    ms: Option<(TextureId, TextureId)>,
    pass: RenderPass,
    raw: Vec<u8>,
    rgba: Vec<u8>,
}

impl Offscreen {
    pub fn new(ctx: &mut dyn RenderingBackend, width: u32, height: u32, samples: i32) -> Offscreen {
        let (width, height) = (width.max(1), height.max(1));
        let tp = |format, sample_count| TextureParams {
            width,
            height,
            format,
            min_filter: FilterMode::Nearest,
            mag_filter: FilterMode::Nearest,
            sample_count,
            ..Default::default()
        };
        let color = ctx.new_render_texture(tp(TextureFormat::RGBA8, 1));
        let msaa = samples > 1 && ctx.info().features.resolve_attachments;
        let (depth, ms, pass, samples) = if msaa {
            let mc = ctx.new_render_texture(tp(TextureFormat::RGBA8, samples));
            let md = ctx.new_render_texture(tp(TextureFormat::Depth, samples));
            let pass = ctx.new_render_pass_mrt(&[mc], Some(&[color]), Some(md));
            (md, Some((mc, md)), pass, samples)
        } else {
            let depth = ctx.new_render_texture(tp(TextureFormat::Depth, 1));
            (depth, None, ctx.new_render_pass(color, Some(depth)), 1)
        };
        let bytes = (width * height * 4) as usize;
        Offscreen {
            width,
            height,
            samples,
            color,
            depth,
            ms,
            pass,
            raw: vec![0; bytes],
            rgba: vec![0; bytes],
        }
    }

    /// The sample count actually used.
    pub fn samples(&self) -> i32 {
        self.samples
    }

    pub fn viewport(&self) -> Viewport {
        Viewport::full(self.width as i32, self.height as i32)
    }

    /// Start a pass into this target, clearing colour to `clear` (alpha 0 for a transparent
    /// background) and depth.
    pub fn begin(&self, ctx: &mut dyn RenderingBackend, clear: [f32; 4]) {
        let [r, g, b, a] = clear;
        ctx.begin_pass(Some(self.pass), PassAction::clear_color(r, g, b, a));
    }

    /// End the pass and read it back: RGBA8, rows top to bottom.
    pub fn finish(&mut self, ctx: &mut dyn RenderingBackend) -> &[u8] {
        ctx.end_render_pass();
        ctx.texture_read_pixels(self.color, &mut self.raw);
        let row = self.width as usize * 4;
        let h = self.height as usize;
        for y in 0..h {
            let src = (h - 1 - y) * row;
            self.rgba[y * row..(y + 1) * row].copy_from_slice(&self.raw[src..src + row]);
        }
        &self.rgba
    }

    /// Render one frame (avatar, optional subtitle) and read it back.
    pub fn render(
        &mut self,
        ctx: &mut dyn RenderingBackend,
        renderer: &mut Renderer,
        palette: &[Transform],
        camera: &Camera,
        clear: [f32; 4],
        subtitle: Option<(&str, &SubtitleStyle)>,
    ) -> &[u8] {
        self.begin(ctx, clear);
        let vp = self.viewport();
        renderer.draw(ctx, palette, camera, vp);
        if let Some((text, style)) = subtitle {
            renderer.draw_subtitle(ctx, text, vp, style);
        }
        self.finish(ctx)
    }

    pub fn delete(self, ctx: &mut dyn RenderingBackend) {
        ctx.delete_render_pass(self.pass);
        ctx.delete_texture(self.color);
        ctx.delete_texture(self.depth);
        if let Some((c, _)) = self.ms {
            ctx.delete_texture(c);
        }
    }
}

/// One-shot offscreen render of `width × height` pixels: RGBA8, rows top to bottom. For
/// repeated frames keep an [`Offscreen`] instead.
pub fn render_offscreen(
    ctx: &mut dyn RenderingBackend,
    renderer: &mut Renderer,
    palette: &[Transform],
    camera: &Camera,
    width: u32,
    height: u32,
    clear: [f32; 4],
) -> Vec<u8> {
    let mut target = Offscreen::new(ctx, width, height, 1);
    let out = target
        .render(ctx, renderer, palette, camera, clear, None)
        .to_vec();
    target.delete(ctx);
    out
}

#[cfg(test)]
mod subtitle_tests {
    use super::*;

    #[test]
    fn long_lines_shrink_to_fit_and_short_ones_keep_the_height_size() {
        let atlas = font::Atlas::build();
        let vp = Viewport::full(480, 800);
        let style = SubtitleStyle::default();
        let width = |text: &str, px: f32| -> f32 {
            text.chars().map(|c| atlas.advance(c)).sum::<f32>() * px / font::ATLAS_PX
        };
        let short = subtitle_px("你好  (SIGNED)", vp, &style, &atlas);
        assert_eq!(short, 40.0, "800 px height picks 40 px text");
        let long = "ZH-A-NG  (SPELLED) ZH-A-NG  (SPELLED)";
        let px = subtitle_px(long, vp, &style, &atlas);
        assert!(px < short && width(long, px) <= 480.0, "{px}");
        // Nothing fits a 10 px strip: the floor is 8 px.
        assert_eq!(
            subtitle_px(long, Viewport::full(10, 800), &style, &atlas),
            8.0
        );
    }
}
