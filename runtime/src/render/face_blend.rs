//! The CPU half of the face: blend the face shapes of one draw batch into the positions and
//! normals of the vertices they move, which [`super::batch::face_first`] put first in the batch,
//! so the renderer uploads one prefix of its dynamic vertex buffers. GL-free; allocates nothing
//! per frame.
//!
//! Normals follow the shapes linearly: `n = n_rest + Σ w · Δn_shape` (the vertex shader
//! normalises after skinning, so the sum is uploaded as it is), where a shape's `Δn` at a vertex
//! is the change of the face normals around it at full weight (`N(p_rest + offset) − N(p_rest)`,
//! `N` the normalised area-weighted sum of the normals of the batch's triangles at the vertex),
//! computed once when the renderer is built. At weight 0 that is exactly the stored normal, so
//! the neutral face looks as before, and a closed eyelid or an open jaw is lit like the surface
//! it has become.
//!
//! **Incremental.** A frame's face differs from the last one in a few channels (a blink, a brow
//! ramp, the jaw), so [`FaceBlend::update`] adds only the change of the shapes whose weight
//! changed, `(w_new − w_old) · offset`, to what the buffers hold; a face that did not change
//! costs one comparison. Each such step rounds once more per shape a vertex takes part in, so
//! the buffers drift from `rest + Σ w · offset` by at most a few float roundings per step. They
//! are blended afresh from the rest mesh (a *rebase*, exact) when the face is neutral again, when
//! a fresh blend touches fewer offsets than the change would, and after every
//! [`REBASE_EVERY`] incremental steps, which bounds the drift ([`FaceBlend::drift_bound`]; the
//! test `incremental_blend_stays_within_its_tolerance_of_the_full_blend` holds it over a long
//! random face).
//!
//! **Layout.** Each offset is one [`Entry`] of 20 bytes: the vertex's place in the flat output
//! arrays, and its position offset and normal change as 4 lanes of `i16` (the 4th 0) in steps
//! of its shape (`max |component| / 32767`), so the inner loop streams little memory (the frame's
//! drawing has evicted it from the caches) and is two 4-wide widen–multiply–adds per entry; the
//! output arrays are flat `f32`s, 3 per vertex and one spare at the end for the 4th lane of the
//! last vertex (adding 0 to the next vertex's x changes nothing). The steps are the tolerance
//! against the shapes as decoded: each offset is within half a step, 1/65534 of its shape's
//! largest (the archive stores them as `i8` steps of `max / 127`, 258 times coarser), see
//! [`FaceBlend::quantisation_bound`]. Cost: `cargo bench -p signrt --bench face` (µs per frame
//! with warm and cold caches, instructions per frame by callgrind) and `signrt bench`
//! ("face blend").

use glam::Vec3;

use crate::face::{FaceWeights, NEUTRAL_FACE};
use crate::face_shapes::{FaceShape, MIN_WEIGHT};
use crate::mesh::SkinnedMesh;

/// Incremental steps between two fresh blends from the rest mesh (4 s at 60 frames per second
/// of a face that changes every frame); bounds the drift (see the module docs).
pub const REBASE_EVERY: u32 = 240;

/// One offset of one shape: where its vertex is in the flat output arrays and what it adds there
/// at weight 1, in steps of its [`Shape`].
#[derive(Clone, Copy, Debug, PartialEq)]
struct Entry {
    /// Position offset in `Shape::position_step`s, 4th lane 0.
    position: [i16; 4],
    /// Normal change in `Shape::normal_step`s, 4th lane 0.
    normal: [i16; 4],
    /// `3 × vertex`: the vertex's x in `positions` and `normals`.
    at: u32,
}

/// One shape: its channel, its entries and their steps.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Shape {
    channel: usize,
    start: usize,
    end: usize,
    /// Metres per unit of `Entry::position`.
    position_step: f32,
    /// Normal change per unit of `Entry::normal`.
    normal_step: f32,
}

/// Largest magnitude of an `i16` lane: steps are `max |component| / QUANT_MAX`.
const QUANT_MAX: f32 = 32767.0;

/// The step that puts `max_abs` on ±[`QUANT_MAX`] (1 for an all-zero shape).
fn quant_step(max_abs: f32) -> f32 {
    if max_abs > 0.0 {
        max_abs / QUANT_MAX
    } else {
        1.0
    }
}

/// `v` in steps of `step`, 4th lane 0.
fn quantise(v: [f32; 3], step: f32) -> [i16; 4] {
    let q = |x: f32| (x / step).round().clamp(-QUANT_MAX, QUANT_MAX) as i16;
    [q(v[0]), q(v[1]), q(v[2]), 0]
}

fn max_abs(v: &[f32; 3]) -> f32 {
    v.iter().fold(0.0f32, |m, x| m.max(x.abs()))
}

impl Shape {
    fn len(&self) -> usize {
        self.end - self.start
    }
}

/// Face state of one batch (see the module docs).
#[derive(Clone, Debug)]
pub struct FaceBlend {
    shapes: Vec<Shape>,
    entries: Vec<Entry>,
    /// Moved vertices (the prefix of the batch).
    count: usize,
    /// For [`FaceBlend::drift_bound`]: the most shapes one vertex takes part in, the largest
    /// |coordinate| a vertex reaches (its rest plus the sum of its shapes' |offsets|) and the
    /// largest |offset|, metres.
    max_shapes_per_vertex: usize,
    reach: f32,
    max_offset: f32,
    /// [`FaceBlend::quantisation_bound`]: positions (metres) and normals.
    quantisation: (f32, f32),
    rest_positions: Vec<f32>,
    rest_normals: Vec<f32>,
    /// The blended prefix, flat (3 floats per vertex, and one spare).
    positions: Vec<f32>,
    normals: Vec<f32>,
    /// The weights the output holds now (after [`effective`]).
    applied: FaceWeights,
    /// Incremental steps since the last fresh blend.
    since_rebase: u32,
}

/// A weight as blended: non-finite and tiny weights (≤ [`MIN_WEIGHT`]) count as 0.
#[inline]
fn effective(w: f32) -> f32 {
    if w.is_finite() && w.abs() > MIN_WEIGHT {
        w
    } else {
        0.0
    }
}

/// Adds `w × delta` to the 4 floats of `out` at `at` (the 4th lane of `delta` is 0).
#[inline(always)]
fn add4(out: &mut [f32], at: u32, w: f32, delta: &[i16; 4]) {
    // `at` is a u32, so `at + 4` does not overflow: one comparison with the length.
    let at = at as usize;
    if let Some(o) = out
        .get_mut(at..at + 4)
        .and_then(|s| <&mut [f32; 4]>::try_from(s).ok())
    {
        for k in 0..4 {
            o[k] += w * f32::from(delta[k]);
        }
    }
}

impl FaceBlend {
    /// For a batch whose first `count` vertices are the moved ones and whose `mesh.face` holds
    /// the shapes over them; `None` when nothing moves.
    pub fn new(mesh: &SkinnedMesh, count: usize) -> Option<FaceBlend> {
        if count == 0 || mesh.face.is_empty() || mesh.face.validate(count).is_err() {
            return None;
        }
        let mut deltas = NormalDeltas::new(mesh, count);
        let mut shapes = Vec::with_capacity(mesh.face.len());
        let mut entries =
            Vec::with_capacity(mesh.face.shapes.iter().map(|s| s.vertices.len()).sum());
        let mut per_vertex = vec![0usize; count];
        let mut reach: Vec<f32> = mesh.positions[..count].iter().map(max_abs).collect();
        // Per vertex, the sum over its shapes of half their steps (the quantisation bounds).
        let mut half_steps = vec![(0.0f32, 0.0f32); count];
        let mut max_offset = 0.0f32;
        for s in &mesh.face.shapes {
            let deltas = deltas.of(s);
            let position_step = quant_step(s.offsets.iter().map(max_abs).fold(0.0, f32::max));
            let normal_step = quant_step(deltas.iter().map(max_abs).fold(0.0, f32::max));
            let start = entries.len();
            for ((&v, o), n) in s.vertices.iter().zip(&s.offsets).zip(&deltas) {
                let v = v as usize;
                per_vertex[v] += 1;
                reach[v] += max_abs(o);
                max_offset = max_offset.max(max_abs(o));
                half_steps[v].0 += position_step / 2.0;
                half_steps[v].1 += normal_step / 2.0;
                entries.push(Entry {
                    position: quantise(*o, position_step),
                    normal: quantise(*n, normal_step),
                    at: 3 * v as u32,
                });
            }
            // Even vertices, then odd ones: consecutive entries never write overlapping lanes
            // (a 4-lane store followed by a load that overlaps it stalls store forwarding).
            entries[start..].sort_by_key(|e| (e.at / 3 % 2, e.at));
            shapes.push(Shape {
                channel: s.channel as usize,
                start,
                end: entries.len(),
                position_step,
                normal_step,
            });
        }
        let flat = |v: &[[f32; 3]]| -> Vec<f32> {
            let mut f: Vec<f32> = v[..count].iter().flatten().copied().collect();
            f.push(0.0);
            f
        };
        let rest_positions = flat(&mesh.positions);
        let rest_normals = flat(&mesh.normals);
        Some(FaceBlend {
            shapes,
            entries,
            count,
            max_shapes_per_vertex: per_vertex.iter().copied().max().unwrap_or(0),
            reach: reach.iter().copied().fold(0.0, f32::max),
            max_offset,
            quantisation: half_steps
                .iter()
                .fold((0.0, 0.0), |m, h| (m.0.max(h.0), m.1.max(h.1))),
            positions: rest_positions.clone(),
            normals: rest_normals.clone(),
            rest_positions,
            rest_normals,
            applied: NEUTRAL_FACE,
            since_rebase: 0,
        })
    }

    /// Moved vertices (the length of the uploaded prefix).
    pub fn count(&self) -> usize {
        self.count
    }

    /// The blended positions of the moved vertices, what the renderer uploads.
    pub fn positions(&self) -> &[[f32; 3]] {
        bytemuck::cast_slice(&self.positions[..3 * self.count])
    }

    /// The blended normals of the moved vertices.
    pub fn normals(&self) -> &[[f32; 3]] {
        bytemuck::cast_slice(&self.normals[..3 * self.count])
    }

    /// Blend `weights`; returns whether the output changed (and so needs uploading).
    pub fn update(&mut self, weights: &FaceWeights) -> bool {
        let mut target = NEUTRAL_FACE;
        for (t, &w) in target.iter_mut().zip(weights) {
            *t = effective(w);
        }
        if target == self.applied {
            return false;
        }
        // Offsets touched by adding the change, and by a fresh blend (plus the copy of the rest
        // prefix, counted as half an offset per vertex).
        let (mut changed, mut fresh) = (0usize, self.count / 2);
        for s in &self.shapes {
            if target[s.channel] != self.applied[s.channel] {
                changed += s.len();
            }
            if target[s.channel] != 0.0 {
                fresh += s.len();
            }
        }
        if target == NEUTRAL_FACE || self.since_rebase >= REBASE_EVERY || fresh <= changed {
            self.rebase(&target);
        } else {
            for k in 0..self.shapes.len() {
                let s = self.shapes[k];
                let d = target[s.channel] - self.applied[s.channel];
                if d != 0.0 {
                    self.add_shape(s, d);
                }
            }
            self.since_rebase += 1;
        }
        self.applied = target;
        true
    }

    /// Blend `target` afresh: the rest prefix, plus every shape at its weight.
    fn rebase(&mut self, target: &FaceWeights) {
        self.positions.copy_from_slice(&self.rest_positions);
        self.normals.copy_from_slice(&self.rest_normals);
        for k in 0..self.shapes.len() {
            let s = self.shapes[k];
            if target[s.channel] != 0.0 {
                self.add_shape(s, target[s.channel]);
            }
        }
        self.since_rebase = 0;
    }

    /// The inner loop: `w ×` the shape's offsets and normal changes onto the output.
    #[inline]
    fn add_shape(&mut self, s: Shape, w: f32) {
        let (wp, wn) = (w * s.position_step, w * s.normal_step);
        for e in &self.entries[s.start..s.end] {
            add4(&mut self.positions, e.at, wp, &e.position);
            add4(&mut self.normals, e.at, wn, &e.normal);
        }
    }

    /// Bound on how far (metres, per coordinate) float rounding takes the blended positions from
    /// `rest + Σ w · offset` of the quantised entries, for weights within [−1, 1] (add
    /// [`FaceBlend::quantisation_bound`] for the distance from the shapes as given). With `u` =
    /// 2⁻²⁴ (the unit roundoff of f32), `R` the largest |coordinate| a vertex can reach (its rest
    /// plus the sum of its shapes' |offsets|), `S` the most shapes one vertex takes part in and
    /// `o` the largest |offset|: a fresh blend rounds each sum once and each product `(w·step)·q`
    /// twice, `≤ (S + 1)·u·R + 2·S·u·o`; each incremental step adds, per shape of the vertex,
    /// one rounding of the sum (`≤ u·R`) and of the change and its products (`≤ 6·u·o`, the
    /// change being at most 2). At most [`REBASE_EVERY`] steps pass between fresh blends.
    pub fn drift_bound(&self) -> f32 {
        let u = f32::EPSILON * 0.5;
        let s = self.max_shapes_per_vertex as f32;
        let (r, o) = (self.reach, self.max_offset);
        u * ((s + 1.0) * r + 2.0 * s * o + REBASE_EVERY as f32 * s * (r + 6.0 * o))
    }

    /// How far (per coordinate) a fresh blend may be from `rest + Σ w · offset` of the shapes as
    /// given, from the quantisation of the entries alone, for weights within [−1, 1]: positions
    /// (metres) and normals. Each entry is within half its shape's step of the offset.
    pub fn quantisation_bound(&self) -> (f32, f32) {
        self.quantisation
    }

    /// Incremental steps since the last fresh blend (for tests).
    pub fn steps_since_rebase(&self) -> u32 {
        self.since_rebase
    }
}

/// The normal changes `Δn` (module docs) of the shapes of one batch whose first `count` vertices
/// are the moved ones, one shape at a time (so building the blend holds one shape's at once).
struct NormalDeltas<'a> {
    mesh: &'a SkinnedMesh,
    count: usize,
    triangles: Vec<[u16; 3]>,
    moved: Vec<[f32; 3]>,
    rest: Vec<Vec3>,
}

impl<'a> NormalDeltas<'a> {
    fn new(mesh: &'a SkinnedMesh, count: usize) -> NormalDeltas<'a> {
        let triangles: Vec<[u16; 3]> = mesh
            .indices
            .chunks_exact(3)
            .filter(|t| t.iter().any(|&v| (v as usize) < count))
            .map(|t| [t[0], t[1], t[2]])
            .collect();
        let moved = mesh.positions.clone();
        let rest = face_normals(&triangles, &moved, count);
        NormalDeltas {
            mesh,
            count,
            triangles,
            moved,
            rest,
        }
    }

    /// `Δn` at each vertex of `shape`, in its order.
    fn of(&mut self, shape: &FaceShape) -> Vec<[f32; 3]> {
        for (&v, o) in shape.vertices.iter().zip(&shape.offsets) {
            let p = &mut self.moved[v as usize];
            *p = (Vec3::from(*p) + Vec3::from(*o)).to_array();
        }
        let shaped = face_normals(&self.triangles, &self.moved, self.count);
        for &v in &shape.vertices {
            self.moved[v as usize] = self.mesh.positions[v as usize];
        }
        shape
            .vertices
            .iter()
            .map(|&v| (shaped[v as usize] - self.rest[v as usize]).to_array())
            .collect()
    }
}

/// `N` of the module docs for the first `count` vertices (all of them are in `positions`).
fn face_normals(triangles: &[[u16; 3]], positions: &[[f32; 3]], count: usize) -> Vec<Vec3> {
    let mut acc = vec![Vec3::ZERO; count];
    for t in triangles {
        let p = t.map(|v| Vec3::from(positions[v as usize]));
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        for &v in t {
            if let Some(a) = acc.get_mut(v as usize) {
                *a += n;
            }
        }
    }
    acc.iter().map(|n| n.normalize_or_zero()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::{face_channel, FACE_CHANNELS};
    use crate::face_shapes::FaceShapes;

    fn quad() -> SkinnedMesh {
        // Two triangles in the z = 0 plane facing +Z; vertex 0 moves.
        SkinnedMesh {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
            ],
            normals: vec![[0.0, 0.0, 1.0]; 4],
            colors: vec![[255; 4]; 4],
            joints: vec![[0; 4]; 4],
            weights: vec![[255, 0, 0, 0]; 4],
            indices: vec![0, 1, 2, 0, 2, 3],
            face: FaceShapes {
                shapes: vec![FaceShape {
                    channel: face_channel("jawOpen").unwrap() as u8,
                    vertices: vec![0],
                    offsets: vec![[0.0, 0.0, 0.5]],
                }],
            },
        }
    }

    #[test]
    fn neutral_is_the_rest_mesh_and_weights_move_positions_and_normals() {
        let mesh = quad();
        let mut f = FaceBlend::new(&mesh, 1).unwrap();
        assert_eq!(f.count(), 1);
        assert_eq!(f.positions(), &[[0.0, 0.0, 0.0]]);
        assert!(!f.update(&NEUTRAL_FACE), "nothing to do at neutral");
        let mut w = NEUTRAL_FACE;
        w[face_channel("jawOpen").unwrap()] = 1.0;
        assert!(f.update(&w));
        // Within the quantisation step (0.5 m / 32767 here) of the offset.
        let near = |a: [f32; 3], b: [f32; 3]| (Vec3::from(a) - Vec3::from(b)).abs().max_element();
        assert!(near(f.positions()[0], [0.0, 0.0, 0.5]) <= f.quantisation_bound().0 + 1e-7);
        let n = Vec3::from(f.normals()[0]).normalize();
        assert!(n.z < 0.99, "the normal tilts with the surface: {n}");
        assert!(!f.update(&w), "same weights: no new upload");
        w[face_channel("jawOpen").unwrap()] = 0.5;
        assert!(f.update(&w));
        assert!(
            near(f.positions()[0], [0.0, 0.0, 0.25]) <= f.quantisation_bound().0 + 1e-7,
            "the change only: {:?}",
            f.positions()
        );
        // Tiny and non-finite weights count as 0: back to neutral, exactly.
        w[face_channel("jawOpen").unwrap()] = MIN_WEIGHT / 2.0;
        w[face_channel("eyeBlinkLeft").unwrap()] = f32::NAN;
        assert!(f.update(&w));
        assert_eq!(f.positions()[0], [0.0, 0.0, 0.0]);
        assert_eq!(f.normals()[0], [0.0, 0.0, 1.0]);
        assert!(!f.update(&NEUTRAL_FACE), "that was neutral already");
    }

    #[test]
    fn a_mesh_without_shapes_has_no_face_state() {
        let mut mesh = quad();
        mesh.face = FaceShapes::default();
        assert!(FaceBlend::new(&mesh, 1).is_none());
    }

    /// The default avatar's face batch (the shapes over its leading vertices).
    fn avatar_batch() -> SkinnedMesh {
        let bytes = include_bytes!("../../../assets/default.sign");
        let archive = crate::format::Archive::open(bytes).unwrap();
        let avatar = crate::Avatar::decode(&archive.avatar_bytes().unwrap().unwrap()).unwrap();
        let mut batches =
            super::super::batch::split(&avatar.mesh, super::super::MAX_GPU_JOINTS).unwrap();
        let n = super::super::batch::face_first(&mut batches[0], &avatar.mesh.face);
        assert!(n > 1000 && batches.len() == 1, "{n} moved vertices");
        batches.remove(0).mesh
    }

    /// The full blend in f64 of the shapes as decoded (no quantisation, no rounding): positions
    /// `rest + Σ w · offset` and normals `n_rest + Σ w · Δn`, what the f32 output approximates.
    fn exact(mesh: &SkinnedMesh, count: usize, w: &FaceWeights) -> [Vec<[f64; 3]>; 2] {
        let start = |v: &[[f32; 3]]| -> Vec<[f64; 3]> {
            v[..count].iter().map(|p| p.map(f64::from)).collect()
        };
        let (mut p, mut n) = (start(&mesh.positions), start(&mesh.normals));
        let mut normal_deltas = NormalDeltas::new(mesh, count);
        for s in &mesh.face.shapes {
            let deltas = normal_deltas.of(s);
            let w = effective(w[s.channel as usize]) as f64;
            for ((&v, o), d) in s.vertices.iter().zip(&s.offsets).zip(&deltas) {
                for k in 0..3 {
                    p[v as usize][k] += w * o[k] as f64;
                    n[v as usize][k] += w * d[k] as f64;
                }
            }
        }
        [p, n]
    }

    /// Largest per-coordinate difference between the output and [`exact`].
    fn worst(out: &[[f32; 3]], exact: &[[f64; 3]]) -> f64 {
        out.iter()
            .zip(exact)
            .flat_map(|(a, b)| (0..3).map(move |i| (a[i] as f64 - b[i]).abs()))
            .fold(0.0, f64::max)
    }

    /// A seeded sequence of faces like the motion's: a few channels ramp or jump each frame,
    /// the rest hold; now and then a frame holds still, and now and then the face is neutral.
    fn faces(frames: usize, seed: u64) -> impl Iterator<Item = FaceWeights> {
        let mut rng = seed;
        let mut next = move || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (rng >> 33) as u32
        };
        let mut w = NEUTRAL_FACE;
        (0..frames).map(move |f| {
            if f % 997 == 996 {
                w = NEUTRAL_FACE;
            } else if next() % 10 != 0 {
                for _ in 0..1 + next() % 8 {
                    let c = next() as usize % FACE_CHANNELS;
                    w[c] = (next() % 1001) as f32 / 1000.0;
                }
            }
            w
        })
    }

    #[test]
    fn incremental_steps_equal_a_fresh_blend_and_neutral_is_exact() {
        let mesh = avatar_batch();
        let count = mesh.face.moved_vertices().len();
        let mut f = FaceBlend::new(&mesh, count).unwrap();
        let rest = f.positions().to_vec();
        let (mut steps, mut worst) = (0, 0.0f32);
        for (k, w) in faces(400, 7).enumerate() {
            f.update(&w);
            steps += (f.steps_since_rebase() > 0) as usize;
            let mut fresh = FaceBlend::new(&mesh, count).unwrap();
            fresh.update(&w);
            for (a, b) in f.positions().iter().zip(fresh.positions()) {
                for i in 0..3 {
                    worst = worst.max((a[i] - b[i]).abs());
                }
            }
            if w == NEUTRAL_FACE {
                assert_eq!(
                    f.positions(),
                    &rest[..],
                    "frame {k}: neutral is the rest mesh"
                );
            }
        }
        println!(
            "{steps} of 400 frames incremental; max difference from a fresh blend {worst:e} m"
        );
        assert!(
            steps > 200,
            "the change is added, not the whole face: {steps}"
        );
        assert!(worst <= f.drift_bound(), "{worst} > {}", f.drift_bound());
    }

    /// Over a long face (an hour at 60 fps would be 216,000 frames; 20,000 frames rebase 80
    /// times) the output stays within its stated tolerance of the full blend in f64 of the
    /// shapes as decoded: [`FaceBlend::quantisation_bound`] plus [`FaceBlend::drift_bound`].
    #[test]
    fn incremental_blend_stays_within_its_tolerance_of_the_full_blend() {
        let mesh = avatar_batch();
        let count = mesh.face.moved_vertices().len();
        let mut f = FaceBlend::new(&mesh, count).unwrap();
        let (mut worst_position, mut worst_normal, mut rebases) = (0.0f64, 0.0f64, 0);
        for (k, w) in faces(20_000, 11).enumerate() {
            let before = f.steps_since_rebase();
            if f.update(&w) && f.steps_since_rebase() == 0 && before > 0 {
                rebases += 1;
            }
            assert!(f.steps_since_rebase() <= REBASE_EVERY);
            // Right before a rebase the drift is largest: check then, and every 37th frame.
            if f.steps_since_rebase() == REBASE_EVERY || k % 37 == 0 {
                let [p, n] = exact(&mesh, count, &w);
                worst_position = worst_position.max(worst(f.positions(), &p));
                worst_normal = worst_normal.max(worst(f.normals(), &n));
            }
        }
        let (qp, qn) = f.quantisation_bound();
        let position_bound = (qp + f.drift_bound()) as f64;
        // Normals: their quantisation, and rounding of sums of |n| ≤ 1 + S·2 (far below it).
        let normal_bound = qn as f64 + 1e-5;
        println!(
            "20,000 frames, {rebases} rebases: positions within {:.3} um of the full blend \
             (tolerance {:.1} um: quantisation {:.2} + drift {:.2}), normals within {worst_normal:e} \
             (tolerance {normal_bound:e})",
            worst_position * 1e6,
            position_bound * 1e6,
            qp * 1e6,
            f.drift_bound() * 1e6,
        );
        assert!(
            rebases >= 20_000 / REBASE_EVERY as usize / 2,
            "{rebases} rebases"
        );
        assert!(
            worst_position <= position_bound,
            "{worst_position} over {position_bound}"
        );
        assert!(
            worst_normal <= normal_bound,
            "{worst_normal} over {normal_bound}"
        );
        // What that is on screen: the GPU capture resolves 0.12 mm, a pixel of the face at
        // 480x800 is about 1.5 mm.
        assert!(
            worst_position < 1e-5,
            "{worst_position} m is not negligible"
        );
        assert!(worst_normal < 1e-3, "normal error {worst_normal}");
    }
}
