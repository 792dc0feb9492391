//! Figures made without a GL context, for tests of what is done with them.

use super::{Device, Figures, Profile, SizeFigures, Timed, SENTENCE_WORDS};

impl Figures {
    /// Figures of the shape `profile` gives, with made-up numbers and device strings as long as
    /// phones report them, for tests of what is done with them (JSON, screen lines, log lines)
    /// without a GL context. Not a measurement.
    #[doc(hidden)]
    pub fn example(profile: Profile) -> Figures {
        // Padded to `n` characters: Adreno's GL_VERSION is 79, its CPU line with the SoC 66.
        let long =
            |what: &str, n: usize| format!("{what}{}", "x".repeat(n.saturating_sub(what.len())));
        let sizes = profile
            .sizes
            .iter()
            .map(|&(width, height)| SizeFigures {
                width,
                height,
                runs: profile
                    .runs()
                    .map(|run| Timed {
                        run,
                        samples: run.samples,
                        fps: 59.94,
                        sample_us: 123.456,
                        palette_us: 123.456,
                        face_us: 123.456,
                        prepare_us: 123.456,
                        submit_us: 12345.678,
                        finish_us: 12345.678,
                        frame_ms: vec![12.5, 16.25, 33.125],
                        cpu_frame_us: vec![20.0, 25.0, 900.0],
                        face_frame_us: vec![5.0, 6.0, 700.0],
                        missed: 12,
                    })
                    .collect(),
            })
            .collect();
        Figures {
            archive_bytes: 277_661,
            clip_bytes: 110_794,
            words: 581,
            motion_s: 518.528,
            decode_us: 19.2,
            pose_us: 0.86,
            sentence_words: SENTENCE_WORDS,
            sentence_s: 20.466,
            sizes,
            frames: profile.frames,
            vertices: 6006,
            triangles: 12000,
            face_shapes: 52,
            face_vertices: 2189,
            renderer: long("OpenGL ES 3.2 ", 100),
            gl_renderer: Some(long("Adreno (TM) 610 ", 40)),
            gl_vendor: Some(long("Qualcomm ", 20)),
            device: Device {
                os: "android",
                arch: "aarch64",
                model: Some(long("Xiaomi ", 40)),
                cpu_model: Some(long("4x Cortex-A53 + 4x Cortex-A73 ", 80)),
                cpus_online: Some(8),
            },
            pinned_cpu: None,
            cpus: Some(8),
            lp_num_threads: None,
            peak_heap: Some(12_345_678),
            vm_hwm_kib: Some(123_456),
            joints_matched: 53,
            avatar_joints: 53,
            profile,
        }
    }
}
