//! Offscreen targets: a colour + depth render pass (MSAA where the backend can resolve it) read
//! back as RGBA8 rows top to bottom, for headless export (`signrt play --headless`) and tests.

use super::{Renderer, SubtitleStyle, Viewport};
use crate::render::camera::Camera;
use crate::skeleton::Transform;
use miniquad::{
    FilterMode, PassAction, RenderPass, RenderingBackend, TextureFormat, TextureId, TextureParams,
};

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
        let subtitle = subtitle.map(|(text, style)| (text, 0..0, style));
        self.render_marked(ctx, renderer, palette, camera, clear, subtitle)
    }

    /// [`Offscreen::render`] with the subtitle's `mark` (a byte range of its text, what
    /// `subtitle::subtitle_line_marked` gives) in the style's highlight colour.
    pub fn render_marked(
        &mut self,
        ctx: &mut dyn RenderingBackend,
        renderer: &mut Renderer,
        palette: &[Transform],
        camera: &Camera,
        clear: [f32; 4],
        subtitle: Option<(&str, std::ops::Range<usize>, &SubtitleStyle)>,
    ) -> &[u8] {
        self.begin(ctx, clear);
        let vp = self.viewport();
        renderer.draw(ctx, palette, camera, vp);
        if let Some((text, mark, style)) = subtitle {
            renderer.draw_subtitle_marked(ctx, text, mark, vp, style);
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
