//! The bench as a sequence of steps, one timed loop each, inside one GL context: what a front
//! end that shows progress between loops (the phone) drives, and what [`super::measure`] runs
//! to the end.

use miniquad::RenderingBackend;

use super::{
    allowed_cpus, measure_motion, sentence, timed, vm_hwm_kib, BenchError, Device, Figures, Motion,
    Profile, Run, SizeFigures, Timed, ROUNDS,
};
use crate::format::Archive;
use crate::render::Renderer;
use crate::signer::Signer;
use crate::text::TextPlan;

/// One loop of the schedule: a size (index into the profile's), a round, a loop kind.
#[derive(Clone, Copy, Debug)]
struct Slot {
    size: usize,
    round: usize,
    run: &'static Run,
    /// Index of `run` among the profile's loops.
    index: usize,
}

/// A bench in progress inside one GL context: the motion figures are taken when it is made,
/// then each [`Bench::step`] runs one timed loop.
pub struct Bench {
    profile: Profile,
    archive: &'static Archive<'static>,
    signer: Signer<'static>,
    renderer: Option<Renderer>,
    tp: TextPlan,
    text: String,
    sentence_words: usize,
    motion: Motion,
    schedule: Vec<Slot>,
    next: usize,
    per_round: usize,
    /// `[size][loop]`, merged over the rounds run so far.
    sums: Vec<Vec<Option<Timed>>>,
}

impl Bench {
    /// Plan the benchmark sentence, time decoding and posing (no GL), and upload the avatar.
    /// Call with a GL context current (inside miniquad's loop).
    pub fn new(
        ctx: &mut dyn RenderingBackend,
        archive: &'static Archive<'static>,
        profile: Profile,
    ) -> Result<Bench, BenchError> {
        let mut signer = Signer::new(archive)?;
        signer.text_options.mouthing = profile.mouthing;
        let (text, sentence_words) = sentence(archive);
        let tp = signer.plan_glossed(&text, 1.0)?;
        let motion = measure_motion(archive, &mut signer, &tp)?;
        let renderer = Renderer::new(ctx, &signer.avatar.mesh)?;
        let runs: Vec<&'static Run> = profile.runs().collect();
        let mut schedule = Vec::new();
        for size in 0..profile.sizes.len() {
            for round in 0..ROUNDS {
                for (index, &run) in runs.iter().enumerate() {
                    schedule.push(Slot {
                        size,
                        round,
                        run,
                        index,
                    });
                }
            }
        }
        let sums = profile
            .sizes
            .iter()
            .map(|_| vec![None; runs.len()])
            .collect();
        Ok(Bench {
            per_round: profile.frames.div_ceil(ROUNDS).max(1),
            profile,
            archive,
            signer,
            renderer: Some(renderer),
            tp,
            text,
            sentence_words,
            motion,
            schedule,
            next: 0,
            sums,
        })
    }

    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// Loops run, and loops in all.
    pub fn progress(&self) -> (usize, usize) {
        (self.next, self.schedule.len())
    }

    pub fn is_done(&self) -> bool {
        self.next >= self.schedule.len()
    }

    /// What the next step times: "render, MSAA 4, 480x800, round 2/3".
    pub fn next_loop(&self) -> Option<String> {
        let s = self.schedule.get(self.next)?;
        let (w, h) = self.profile.sizes[s.size];
        Some(format!(
            "{}, {w}x{h}, round {}/{ROUNDS}",
            s.run.label,
            s.round + 1
        ))
    }

    /// Run the next timed loop (nothing once all have run).
    pub fn step(&mut self, ctx: &mut dyn RenderingBackend) -> Result<(), BenchError> {
        let (Some(&slot), Some(renderer)) = (self.schedule.get(self.next), self.renderer.as_mut())
        else {
            return Ok(());
        };
        let t = timed(
            ctx,
            &mut self.signer,
            renderer,
            &self.tp,
            &self.text,
            slot.run,
            self.profile.sizes[slot.size],
            self.per_round,
            self.profile.pacing,
        )?;
        let sum = &mut self.sums[slot.size][slot.index];
        *sum = Some(match sum.take() {
            None => t,
            Some(s) => s.merge(slot.round, &t),
        });
        self.next += 1;
        Ok(())
    }

    /// Free the GPU resources and gather the figures (with the device and GL strings).
    pub fn finish(mut self, ctx: &mut dyn RenderingBackend) -> Result<Figures, BenchError> {
        let mut face_vertices = 0;
        if let Some(r) = self.renderer.take() {
            face_vertices = r.face_vertices();
            r.delete(ctx);
        }
        if !self.is_done() {
            return Err(BenchError::Unfinished(self.schedule.len() - self.next));
        }
        let sizes = self
            .profile
            .sizes
            .iter()
            .zip(self.sums)
            .map(|(&(width, height), runs)| SizeFigures {
                width,
                height,
                runs: runs.into_iter().flatten().collect(),
            })
            .collect();
        let archive = self.archive;
        let signer = &self.signer;
        let counting = crate::alloc_stats::allocations() > 0;
        Ok(Figures {
            archive_bytes: archive.byte_len(),
            clip_bytes: self.motion.clip_bytes,
            words: archive.clips().len(),
            motion_s: self.motion.motion_s,
            decode_us: self.motion.decode_us,
            pose_us: self.motion.pose_us,
            sentence_words: self.sentence_words,
            sentence_s: self.tp.plan.duration,
            sizes,
            frames: self.per_round * ROUNDS,
            vertices: signer.avatar.mesh.vertex_count(),
            triangles: signer.avatar.mesh.triangle_count(),
            face_shapes: signer.avatar.mesh.face.len(),
            face_vertices,
            renderer: ctx.info().gl_version_string.clone(),
            gl_renderer: gl_string(GL_RENDERER),
            gl_vendor: gl_string(miniquad::gl::GL_VENDOR),
            cpus: allowed_cpus(),
            device: Device::probe(),
            pinned_cpu: None,
            lp_num_threads: std::env::var("LP_NUM_THREADS").ok(),
            peak_heap: counting.then(crate::alloc_stats::peak),
            vm_hwm_kib: vm_hwm_kib(),
            joints_matched: signer.retarget.matched(),
            avatar_joints: signer.avatar.skeleton.len(),
            profile: self.profile,
        })
    }
}

/// `GL_RENDERER` (GLES 2 and desktop GL).
const GL_RENDERER: u32 = 0x1F01;

/// A `glGetString` value, trimmed; `None` if the driver gives none.
fn gl_string(name: u32) -> Option<String> {
    // SAFETY: a GL context is current on this thread (the front ends call the bench inside
    // miniquad's loop); glGetString returns null or a NUL-terminated string the driver owns.
    let s = unsafe {
        let p = miniquad::gl::glGetString(name);
        if p.is_null() {
            return None;
        }
        std::ffi::CStr::from_ptr(p.cast())
            .to_string_lossy()
            .into_owned()
    };
    let s = s.trim();
    (!s.is_empty()).then(|| s.to_string())
}
