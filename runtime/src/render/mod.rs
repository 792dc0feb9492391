//! Drawing the avatar.
//!
//! Always compiled (no GL needed): [`reference`] (CPU dual-quaternion skinning, the oracle for
//! the GPU), [`linear_skin`] (CPU linear blend skinning, for tools), [`camera`], [`layout`] (the
//! uniform budget), [`batch`] (joint-count splitting), [`face_blend`] (the face shapes blended on
//! the CPU), [`font`] and [`synth`] (procedural test meshes).
//!
//! With the `render` feature (default): the miniquad renderer in `gpu` (the renderer itself, and
//! beside it the subtitle strip, vertex capture and offscreen targets) and its shaders.
//!
//! Typical frame:
//! ```ignore
//! ctx.begin_default_pass(PassAction::clear_color(0.9, 0.9, 0.9, 1.0));
//! renderer.draw(&mut *ctx, &palette, &camera, Viewport::full(w, h));
//! renderer.draw_subtitle(&mut *ctx, "HELLO", Viewport::full(w, h), &SubtitleStyle::default());
//! ctx.end_render_pass();
//! ctx.commit_frame();
//! ```

pub mod batch;
pub mod camera;
pub mod face_blend;
pub mod font;
pub mod layout;
pub mod linear_skin;
pub mod reference;
pub mod synth;

#[cfg(feature = "render")]
mod gpu;
#[cfg(feature = "render")]
pub mod shader;

pub use camera::{Camera, View};
pub use layout::{Lighting, MAX_GPU_JOINTS};
pub use linear_skin::skin_cpu;
pub use reference::{skin_cpu_dq, DualQuat};

#[cfg(feature = "render")]
pub use gpu::{
    render_offscreen, window_conf, Offscreen, RenderError, Renderer, SubtitleStyle, Viewport,
    CAPTURE_RANGE, MAX_SUBTITLE_CHARS,
};
