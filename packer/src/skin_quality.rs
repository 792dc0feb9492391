//! Skinning quality: how much the skinned avatar's triangles deform against its rest pose, over
//! every frame of every clip of an archive, skinned exactly as the renderer does (dual
//! quaternions, `signrt::render::skin_cpu_dq`, the GPU shader's reference).
//!
//! - **Edge stretch** of an edge in a frame: `|L / L_rest − 1|` (0.25 = a quarter longer or
//!   shorter than at rest). Reported as p99 and max over all (edge, frame) pairs; the p99 comes
//!   from a histogram of [`STRETCH_BIN`] bins, so it is exact to half a bin.
//! - **Inverted triangles**: a triangle whose skinned face normal points against the mean of its
//!   skinned vertex normals, where at rest it agreed (folded skin: an armpit or elbow crease
//!   turned inside out). Counted per (triangle, frame) and as distinct triangles.
//!
//! `signpack skinning ARCHIVE [--avatar FILE] [--json]` prints these; a test in `tests/` holds
//! the default archive's figures.

use glam::Vec3;
use signrt::format::Archive;
use signrt::render::{skin_cpu_dq, DualQuat};
use signrt::retarget::Retarget;
use signrt::skeleton::{skinning_palette, Transform};
use signrt::Avatar;

/// Width of a stretch histogram bin.
pub const STRETCH_BIN: f32 = 0.001;
const BINS: usize = 4000;

#[derive(Debug, thiserror::Error)]
pub enum SkinQualityError {
    #[error("archive: {0}")]
    Archive(#[from] signrt::format::ArchiveError),
    #[error("the archive holds no avatar and none was given")]
    NoAvatar,
    #[error("avatar: {0}")]
    Avatar(#[from] signrt::avatar::AvatarError),
    #[error("no joint of the archive's skeleton matches the avatar's")]
    NoJointMatches,
}

/// The figures (see the module docs), and where the worst stretch happened.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinQuality {
    pub clips: usize,
    pub frames: usize,
    pub edges: usize,
    pub triangles: usize,
    pub stretch_p99: f32,
    pub stretch_max: f32,
    /// (triangle, frame) pairs inverted.
    pub inverted: usize,
    /// Triangles inverted in at least one frame.
    pub inverted_triangles: usize,
    /// Word, frame and the edge's dominant joint where the maximum stretch happened.
    pub worst: (String, usize, String),
    /// The worst edge's two vertices, each with its joints and weights.
    pub worst_edge: [(usize, [String; 4], [u8; 4]); 2],
    /// Per dominant joint of an edge's first vertex: (joint, edge-frames stretched > 25 %),
    /// largest first, the top ten.
    pub over_25_percent_by_joint: Vec<(String, usize)>,
}

impl SkinQuality {
    pub fn to_json(&self) -> String {
        serde_json::json!({
            "clips": self.clips,
            "frames": self.frames,
            "edges": self.edges,
            "triangles": self.triangles,
            "edge_stretch_p99": self.stretch_p99,
            "edge_stretch_max": self.stretch_max,
            "inverted_triangle_frames": self.inverted,
            "inverted_triangles": self.inverted_triangles,
            "worst": {"word": self.worst.0, "frame": self.worst.1, "joint": self.worst.2,
                      "edge": self.worst_edge.iter().map(|(v, j, w)| serde_json::json!({"vertex": v, "joints": j, "weights": w})).collect::<Vec<_>>()},
            "over_25_percent_by_joint": self.over_25_percent_by_joint,
        })
        .to_string()
    }

    pub fn to_table(&self) -> String {
        let mut s = format!(
            "clips {}, frames {}, edges {}, triangles {}\n\
             edge stretch p99 {:.4}, max {:.4} ({} frame {}, joint {})\n\
             inverted triangles {} (triangle-frames {})\n\
             edges stretched > 25 % by joint:",
            self.clips,
            self.frames,
            self.edges,
            self.triangles,
            self.stretch_p99,
            self.stretch_max,
            self.worst.0,
            self.worst.1,
            self.worst.2,
            self.inverted_triangles,
            self.inverted,
        );
        for (j, n) in &self.over_25_percent_by_joint {
            s.push_str(&format!(" {j} {n},"));
        }
        s.pop();
        s.push('\n');
        s
    }
}

/// Measures `avatar` (or the archive's own) under every frame of every clip of `archive`.
pub fn measure(archive: &[u8], avatar: Option<&Avatar>) -> Result<SkinQuality, SkinQualityError> {
    let archive = Archive::open(archive)?;
    let own;
    let avatar = match avatar {
        Some(a) => a,
        None => {
            let bytes = archive.avatar_bytes()?.ok_or(SkinQualityError::NoAvatar)?;
            own = Avatar::decode(&bytes)?;
            &own
        }
    };
    let retarget = Retarget::new(archive.skeleton(), &avatar.skeleton);
    if retarget.matched() == 0 {
        return Err(SkinQualityError::NoJointMatches);
    }
    let mesh = &avatar.mesh;
    let n = avatar.skeleton.len();
    let mut edges: Vec<(u16, u16)> = mesh
        .indices
        .chunks_exact(3)
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    let dist = |p: &[[f32; 3]], (a, b): (u16, u16)| {
        Vec3::from(p[a as usize]).distance(Vec3::from(p[b as usize]))
    };
    let rest_len: Vec<f32> = edges.iter().map(|&e| dist(&mesh.positions, e)).collect();
    let face_normal = |p: &[[f32; 3]], t: &[u16]| {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| Vec3::from(p[i as usize]));
        (b - a).cross(c - a)
    };
    let vertex_normal_sum =
        |nrm: &[[f32; 3]], t: &[u16]| t.iter().map(|&i| Vec3::from(nrm[i as usize])).sum::<Vec3>();
    // Triangles that agree with their vertex normals at rest (others are not judged).
    let judged: Vec<bool> = mesh
        .indices
        .chunks_exact(3)
        .map(|t| face_normal(&mesh.positions, t).dot(vertex_normal_sum(&mesh.normals, t)) > 0.0)
        .collect();
    let dominant = |v: usize| {
        let w = mesh.weights[v];
        let k = (0..4).max_by_key(|&k| w[k]).unwrap_or(0);
        mesh.joints[v][k] as usize
    };
    let edge_joint: Vec<usize> = edges.iter().map(|&(a, _)| dominant(a as usize)).collect();

    let mut hist = vec![0u64; BINS + 1];
    let mut over = vec![0usize; n];
    let mut max = (0.0f32, String::new(), 0usize, 0usize, (0u16, 0u16));
    let mut inverted = 0usize;
    let mut ever_inverted = vec![false; judged.len()];
    let mut frames = 0usize;
    let mut src_local = vec![Transform::IDENTITY; archive.skeleton().len()];
    let mut local = vec![Transform::IDENTITY; n];
    let mut world = vec![Transform::IDENTITY; n];
    let mut palette = vec![Transform::IDENTITY; n];
    let mut scratch: Vec<DualQuat> = Vec::new();
    let mut pos = vec![[0.0f32; 3]; mesh.vertex_count()];
    let mut nrm = vec![[0.0f32; 3]; mesh.vertex_count()];
    for (ci, info) in archive.clips().iter().enumerate() {
        let clip = archive.decode_clip(ci)?;
        for f in 0..clip.frame_count() {
            clip.sample_frame(f as f32, &mut src_local);
            retarget.apply(&src_local, &mut local);
            avatar.skeleton.local_to_world(&local, &mut world);
            skinning_palette(&world, &avatar.inverse_bind, &mut palette);
            skin_cpu_dq(mesh, &palette, &mut scratch, &mut pos, &mut nrm);
            for (k, &e) in edges.iter().enumerate() {
                let s = (dist(&pos, e) / rest_len[k].max(1e-9) - 1.0).abs();
                hist[((s / STRETCH_BIN) as usize).min(BINS)] += 1;
                if s > 0.25 {
                    over[edge_joint[k]] += 1;
                }
                if s > max.0 {
                    max = (s, info.gloss.clone(), f as usize, edge_joint[k], e);
                }
            }
            for (t, tri) in mesh.indices.chunks_exact(3).enumerate() {
                if judged[t] && face_normal(&pos, tri).dot(vertex_normal_sum(&nrm, tri)) < 0.0 {
                    inverted += 1;
                    ever_inverted[t] = true;
                }
            }
            frames += 1;
        }
    }
    let total: u64 = hist.iter().sum();
    let want = (total as f64 * 0.99).ceil() as u64;
    let mut acc = 0;
    let mut p99 = BINS;
    for (b, &c) in hist.iter().enumerate() {
        acc += c;
        if acc >= want {
            p99 = b;
            break;
        }
    }
    let mut by_joint: Vec<(String, usize)> = over
        .iter()
        .enumerate()
        .filter(|(_, &c)| c > 0)
        .map(|(j, &c)| (avatar.skeleton.name(j).to_owned(), c))
        .collect();
    by_joint.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    by_joint.truncate(10);
    Ok(SkinQuality {
        clips: archive.clips().len(),
        frames,
        edges: edges.len(),
        triangles: judged.len(),
        stretch_p99: (p99 as f32 + 0.5) * STRETCH_BIN,
        stretch_max: max.0,
        inverted,
        inverted_triangles: ever_inverted.iter().filter(|&&b| b).count(),
        worst: (
            max.1,
            max.2,
            avatar.skeleton.name(max.3.min(n - 1)).to_owned(),
        ),
        over_25_percent_by_joint: by_joint,
        worst_edge: [max.4 .0, max.4 .1].map(|v| {
            let v = v as usize;
            let j = mesh.joints[v].map(|j| avatar.skeleton.name(j as usize).to_owned());
            (v, j, mesh.weights[v])
        }),
    })
}
