//! What a bench measured: per loop ([`Timed`]), per size, and in all.

use super::{Device, Figures, Profile, Run, Timed};

impl Run {
    /// The loop's name in the JSON's `runs`: `render`, `render_msaa4`, `export`, …
    pub fn key(&self) -> &'static str {
        self.key
    }

    pub fn label(&self) -> &'static str {
        self.label
    }

    /// MSAA samples the loop asks for.
    pub fn samples(&self) -> i32 {
        self.samples
    }

    /// Whether each frame is read back (`glReadPixels`), as an export does.
    pub fn read_back(&self) -> bool {
        self.finish == super::Finish::ReadBack
    }
}

impl Timed {
    pub fn run(&self) -> &'static Run {
        self.run
    }

    /// MSAA samples the target got (1 where the backend cannot resolve: GLES 2).
    pub fn samples(&self) -> i32 {
        self.samples
    }

    /// Frames over the loop's wall time (paced loops: at most the vsync rate).
    pub fn fps(&self) -> f64 {
        self.fps
    }

    /// Each frame's work, ms, in the order they ran (all rounds).
    pub fn frame_ms(&self) -> &[f32] {
        &self.frame_ms
    }

    /// Vsync ticks that passed with no new frame (paced loops; 0 unpaced).
    pub fn missed(&self) -> u64 {
        self.missed
    }

    /// CPU per frame outside GL, µs (sampling + palette + preparation).
    pub fn cpu_us(&self) -> f64 {
        self.sample_us + self.palette_us + self.prepare_us
    }

    /// The `q`-quantile of the CPU time per frame outside GL, µs (0.5: the median).
    pub fn cpu_us_quantile(&self, q: f64) -> f64 {
        quantile(&self.cpu_frame_us, q)
    }

    /// The `q`-quantile of the face blend per frame, µs.
    pub fn face_us_quantile(&self, q: f64) -> f64 {
        quantile(&self.face_frame_us, q)
    }

    /// Milliseconds per frame from the frame rate (paced loops: the vsync interval or more).
    pub fn ms_per_frame(&self) -> f64 {
        1e3 / self.fps.max(1e-9)
    }

    /// Mean work per frame, ms: what the device needs for a frame, paced or not.
    pub fn frame_ms_mean(&self) -> f64 {
        let n = self.frame_ms.len().max(1) as f64;
        self.frame_ms.iter().map(|&x| x as f64).sum::<f64>() / n
    }

    /// The `q`-quantile of the work per frame, ms (`q` = 0.95: the 95th percentile).
    pub fn frame_ms_quantile(&self, q: f64) -> f64 {
        quantile(&self.frame_ms, q)
    }
}

/// The `q`-quantile of `values` (nearest rank; 0 for none).
fn quantile(values: &[f32], q: f64) -> f64 {
    let mut v = values.to_vec();
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f32::total_cmp);
    let i = ((v.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize;
    v[i] as f64
}

/// The loops at one picture size.
#[derive(Clone, Debug)]
pub struct SizeFigures {
    pub width: u32,
    pub height: u32,
    /// In the profile's loop order; the first is the headline (render, no MSAA).
    pub runs: Vec<Timed>,
}

impl SizeFigures {
    /// The loop named `key` (`render`, `export_msaa4`, …), if the profile ran it.
    pub fn run(&self, key: &str) -> Option<&Timed> {
        self.runs.iter().find(|t| t.run.key == key)
    }
}

impl Figures {
    /// The reference size's loops (480×800): the top-level JSON fields.
    pub fn reference(&self) -> &SizeFigures {
        &self.sizes[0]
    }

    /// Every size, in the profile's order (the first is the reference).
    pub fn sizes(&self) -> &[SizeFigures] {
        &self.sizes
    }

    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// Frames per loop, all rounds together.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// `GL_VERSION`.
    pub fn gl_version(&self) -> &str {
        &self.renderer
    }

    /// `GL_RENDERER`: the GPU, or the software rasteriser.
    pub fn gl_renderer(&self) -> Option<&str> {
        self.gl_renderer.as_deref()
    }

    pub fn device(&self) -> &Device {
        &self.device
    }

    /// Say that the front end pinned the process to `cpu` before the bench (low-end profile).
    pub fn set_pinned_cpu(&mut self, cpu: Option<usize>) {
        self.pinned_cpu = cpu;
    }
}
