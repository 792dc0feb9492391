//! Vertex capture: the mesh skinned by the GPU's own shader and read back, every source vertex's
//! position and normal packed into 16-bit fixed point in the pixels of a render target (four rows
//! a vertex). For tests (the GPU against the CPU oracle, [`crate::render::reference`]) and
//! start-up self checks, not per frame: its resources are made on the first capture.

use super::{new_program, separate_buffers, vbuf, RenderError, Renderer};
use crate::render::layout::{fill_palette, identity_palette, CaptureUniforms};
use crate::render::shader;
use crate::skeleton::Transform;
use miniquad::{
    BufferSource, BufferType, BufferUsage, FilterMode, PassAction, Pipeline, PipelineParams,
    PrimitiveType, RenderPass, RenderingBackend, TextureFormat, TextureId, TextureParams,
    UniformsSource, VertexAttribute, VertexFormat,
};

/// Range (± metres) of the 16-bit fixed point used by [`Renderer::capture_skinned`]:
/// resolution 8 m / 65535 ≈ 0.12 mm.
pub const CAPTURE_RANGE: f32 = 4.0;
const CAPTURE_MAX_WIDTH: usize = 1024;

pub(super) struct Capture {
    pipeline: Pipeline,
    target: TextureId,
    pass: RenderPass,
    width: usize,
    height: usize,
    bytes: Vec<u8>,
}

impl Renderer {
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
}

impl Capture {
    pub(super) fn new(ctx: &mut dyn RenderingBackend, n: usize) -> Result<Capture, RenderError> {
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
        let pipeline = ctx.new_pipeline(
            &separate_buffers::<5>(),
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

    pub(super) fn delete(self, ctx: &mut dyn RenderingBackend) {
        ctx.delete_render_pass(self.pass);
        ctx.delete_texture(self.target);
        ctx.delete_pipeline(self.pipeline);
    }
}
