//! The subtitle strip: one line of text across the bottom of the viewport, anti-aliased glyphs of
//! the embedded font atlas ([`super::super::font`]) on a translucent band, the marked part (the
//! word or letter on the hands, [`crate::subtitle`]) in the highlight colour. The [`Renderer`]
//! owns one and draws it after the avatar, in the same pass.
//!
//! A line that fits is centred. A longer one first shrinks, to [`MIN_SHRINK`] of the size the
//! style asks for, and then scrolls: the strip shows the part of the line around the mark, the
//! mark at about [`MARK_AT`] of the width so the next words are in view, and glyphs cut by an
//! edge are left out.

use super::{new_program, RenderError, Renderer, Viewport};
use crate::render::font;
use crate::render::layout::SubtitleUniforms;
use crate::render::shader;
use miniquad::{
    BlendFactor, BlendState, BlendValue, BufferId, BufferLayout, BufferSource, BufferType,
    BufferUsage, Equation, FilterMode, Pipeline, PipelineParams, RenderingBackend, TextureFormat,
    TextureId, TextureParams, UniformsSource, VertexAttribute, VertexFormat,
};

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

/// Most glyphs the strip draws at once (the visible part of a longer line).
pub const MAX_SUBTITLE_CHARS: usize = 96;

/// A long line shrinks to this share of the wanted text size, no further: beyond, it scrolls.
pub const MIN_SHRINK: f32 = 0.75;

/// Where the mark's start sits in a scrolled strip, as a share of its width.
pub const MARK_AT: f32 = 0.3;

#[repr(C)]
#[derive(Clone, Copy)]
struct SubVertex {
    pos: [f32; 2],
    uv: [f32; 2],
    color: [u8; 4],
}

/// The wanted text size: the style's, or else the viewport height's (1/20), 8 … 96 px.
fn wanted_px(vp: Viewport, style: &SubtitleStyle) -> f32 {
    if style.scale > 0 {
        8.0 * style.scale as f32
    } else {
        (vp.height.max(1) as f32 / 20.0).clamp(8.0, 96.0)
    }
}

/// The width of the strip that text may use, px.
fn room(vp: Viewport) -> f32 {
    vp.width.max(1) as f32 * 0.96
}

/// The subtitle's text size in pixels: the wanted size ([`wanted_px`]), shrunk until the whole
/// line fits the width but not below [`MIN_SHRINK`] of it (the line scrolls beyond) nor 8 px.
pub(crate) fn subtitle_px(
    text: &str,
    vp: Viewport,
    style: &SubtitleStyle,
    atlas: &font::Atlas,
) -> f32 {
    let want = wanted_px(vp, style);
    let em: f32 = text.chars().map(|c| atlas.advance(c)).sum::<f32>() / font::ATLAS_PX;
    let room = room(vp);
    if em * want <= room {
        want
    } else {
        (room / em.max(1e-3))
            .floor()
            .max((want * MIN_SHRINK).floor())
            .max(8.0)
    }
}

/// The horizontal shift of a line `width` px wide in a strip of `room` px, so that the mark
/// (from `mark_x0` to `mark_x1` px into the line) is in view: 0 when the line fits (it is
/// centred), else the mark's start at [`MARK_AT`] of the room, clamped to the line's ends; a
/// mark wider than the room shows its start.
pub(crate) fn scroll_offset(width: f32, room: f32, mark: Option<(f32, f32)>) -> f32 {
    if width <= room {
        return 0.0;
    }
    let Some((x0, x1)) = mark else {
        return 0.0;
    };
    let wanted = if x1 - x0 > room * (1.0 - MARK_AT) {
        x0
    } else {
        x0 - room * MARK_AT
    };
    wanted.clamp(0.0, width - room)
}

pub(super) struct Subtitle {
    pipeline: Pipeline,
    atlas: font::Atlas,
    font: TextureId,
    vbuf: BufferId,
    ibuf: BufferId,
    verts: Vec<SubVertex>,
    viewport: Viewport,
    /// What `verts` were laid out for: the line changes only when the word on the hands does,
    /// so most frames reuse the layout (the text is compared, not laid out again).
    laid_text: String,
    laid_mark: std::ops::Range<usize>,
    laid_for: Option<(Viewport, SubtitleStyle)>,
}

impl Renderer {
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
}

impl Subtitle {
    pub(super) fn new(ctx: &mut dyn RenderingBackend) -> Result<Subtitle, RenderError> {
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
            laid_text: String::with_capacity(4 * MAX_SUBTITLE_CHARS),
            laid_mark: 0..0,
            laid_for: None,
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

    /// One quad for the strip, one per glyph in view (centred, or scrolled to the mark: see the
    /// module docs); the characters of `mark` (a byte range of `text`) in the highlight colour.
    fn layout(
        &mut self,
        text: &str,
        mark: std::ops::Range<usize>,
        vp: Viewport,
        style: &SubtitleStyle,
    ) {
        if self.laid_for == Some((vp, *style)) && self.laid_mark == mark && self.laid_text == text {
            return;
        }
        self.laid_text.clear();
        self.laid_text.push_str(text);
        self.laid_mark = mark.clone();
        self.laid_for = Some((vp, *style));
        let (w, h) = (vp.width.max(1) as f32, vp.height.max(1) as f32);
        let px = subtitle_px(text, vp, style, &self.atlas);
        let k = px / font::ATLAS_PX;
        let (aw, ah) = (self.atlas.width as f32, self.atlas.height as f32);
        // The line's width and the mark's extent in it, px.
        let (mut width, mut mark_x) = (0.0f32, None::<(f32, f32)>);
        for (at, c) in text.char_indices() {
            let adv = self.atlas.advance(c) * k;
            if mark.contains(&at) {
                let (x0, _) = mark_x.unwrap_or((width, width));
                mark_x = Some((x0, width + adv));
            }
            width += adv;
        }
        let room = room(vp);
        let left = if width <= room {
            ((w - width) * 0.5).floor()
        } else {
            ((w - room) * 0.5 - scroll_offset(width, room, mark_x)).floor()
        };
        let (edge0, edge1) = ((w - room) * 0.5, (w + room) * 0.5);
        let strip_h = (px * 1.5).round();
        self.verts.clear();
        let solid = [1.5 / aw, 1.5 / ah, 2.5 / aw, 2.5 / ah];
        self.quad(0.0, h - strip_h, w, h, solid, style.background);
        // Capitals and Han characters centred vertically in the strip.
        let baseline = (h - strip_h * 0.5 + self.atlas.cap_height * k * 0.5).round();
        let mut x = left;
        let mut glyphs = 0;
        for (at, c) in text.char_indices() {
            let Some(g) = self.atlas.glyph(c).copied() else {
                x += self.atlas.advance(c) * k;
                continue;
            };
            let (x0, x1) = (x + g.xmin * k, x + g.xmin * k + g.w as f32 * k);
            x += g.advance * k;
            // Only whole glyphs inside the strip's text room.
            if g.w == 0 || g.h == 0 || x0 < edge0 - 0.5 || x1 > edge1 + 0.5 {
                continue;
            }
            if glyphs == MAX_SUBTITLE_CHARS {
                break;
            }
            glyphs += 1;
            let uv = [
                g.x as f32 / aw,
                g.y as f32 / ah,
                (g.x + g.w) as f32 / aw,
                (g.y + g.h) as f32 / ah,
            ];
            let y1 = baseline - g.ymin * k;
            let y0 = y1 - g.h as f32 * k;
            let color = if mark.contains(&at) {
                style.highlight
            } else {
                style.text
            };
            self.quad(x0, y0, x1, y1, uv, color);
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

    pub(super) fn delete(self, ctx: &mut dyn RenderingBackend) {
        ctx.delete_buffer(self.vbuf);
        ctx.delete_buffer(self.ibuf);
        ctx.delete_texture(self.font);
        ctx.delete_pipeline(self.pipeline);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_lines_shrink_a_little_then_scroll_and_short_ones_keep_the_height_size() {
        let atlas = font::Atlas::build();
        let vp = Viewport::full(480, 800);
        let style = SubtitleStyle::default();
        let width = |text: &str, px: f32| -> f32 {
            text.chars().map(|c| atlas.advance(c)).sum::<f32>() * px / font::ATLAS_PX
        };
        let short = subtitle_px("你好,我明天去北京.", vp, &style, &atlas);
        assert_eq!(short, 40.0, "800 px height picks 40 px text");
        let longer = "你好,我明天去北京看朋友.";
        let px = subtitle_px(longer, vp, &style, &atlas);
        assert!(
            px < short && px >= 30.0 && width(longer, px) <= 480.0,
            "{px}"
        );
        let long = "你好,我明天去北京看朋友,你想一起去吗? 我们坐火车去,早上八点出发.";
        let px = subtitle_px(long, vp, &style, &atlas);
        assert_eq!(px, 30.0, "shrunk to 3/4, no further: it scrolls");
        assert!(width(long, px) > 480.0);
        // Nothing fits a 10 px strip: the floor is 8 px.
        assert_eq!(
            subtitle_px(long, Viewport::full(10, 8), &style, &atlas),
            8.0
        );
    }

    #[test]
    fn a_scrolled_line_keeps_the_mark_in_view() {
        let room = 460.0;
        // Fits: centred, no shift.
        assert_eq!(scroll_offset(300.0, room, Some((250.0, 290.0))), 0.0);
        // Too long: no mark, the start; a mark at the start, the start; a mark further on, at
        // MARK_AT of the room; near the end, the end of the line at the strip's end.
        let width = 1500.0;
        assert_eq!(scroll_offset(width, room, None), 0.0);
        assert_eq!(scroll_offset(width, room, Some((20.0, 60.0))), 0.0);
        let s = scroll_offset(width, room, Some((800.0, 880.0)));
        assert!((800.0 - s - MARK_AT * room).abs() < 1e-3, "{s}");
        assert_eq!(
            scroll_offset(width, room, Some((1450.0, 1500.0))),
            width - room
        );
        for x0 in (0..1500).step_by(37) {
            let (x0, x1) = (x0 as f32, (x0 as f32 + 90.0).min(width));
            let s = scroll_offset(width, room, Some((x0, x1)));
            assert!(
                x0 - s >= 0.0 && x1 - s <= room + 1e-3,
                "mark {x0}..{x1} shifted {s}"
            );
        }
        // A mark wider than the room shows its start.
        assert_eq!(scroll_offset(width, room, Some((500.0, 1100.0))), 500.0);
    }
}
