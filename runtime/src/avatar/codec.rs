//! The avatar's compact binary encoding (`runtime/FORMAT.md` §8, the one archive specification,
//! documents every byte): `Avatar::encode` (feature `write`) and [`Avatar::decode`], with the
//! quantisation they share (positions to 16 bits within the bounds, octahedral normals in 2 × i8,
//! face-shape offsets in i8 steps).
//!
//! Decoding validates everything it reads and never panics on corrupt or truncated input.

use glam::{Quat, Vec3};

use super::Avatar;
use crate::face_shapes::{FaceShape, FaceShapes};
use crate::mesh::{SkinnedMesh, MAX_INFLUENCES};
use crate::skeleton::{Skeleton, SkeletonError, Transform, MAX_JOINTS};

/// First bytes of an encoded avatar.
pub const MAGIC: [u8; 4] = *b"SRAV";
/// The encoding's version: 2 adds the face shapes after the indices. The decoder reads 1 (no
/// face shapes) and 2 and refuses any other.
pub const VERSION: u16 = 2;
/// Face shape offsets are stored as `i8 × step` per axis, `step = max |offset| / 127` per
/// shape: each decoded offset is within half a step of the encoded one (see `face_step`).
pub const FACE_OFFSET_LEVELS: f32 = 127.0;
/// Most vertices a mesh may have: indices are u16.
pub const MAX_VERTICES: usize = u16::MAX as usize;
/// Unit normals come back within this angle (radians) of the encoded ones (octahedral, 2 × i8;
/// measured worst case about 1.1°, see `normal_error_bound_holds`).
pub const NORMAL_MAX_ERROR_RAD: f32 = 1.5 * std::f32::consts::PI / 180.0;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum AvatarError {
    #[error("not an avatar: magic bytes are not \"SRAV\"")]
    BadMagic,
    #[error("avatar format version {0} is not supported (this build reads {VERSION})")]
    UnsupportedVersion(u16),
    #[error("avatar truncated at byte {at} while reading {what}")]
    Truncated { at: usize, what: &'static str },
    #[error("avatar has {0} trailing bytes")]
    TrailingBytes(usize),
    #[error("avatar joint {index}: {what}")]
    BadJoint { index: usize, what: &'static str },
    #[error("avatar skeleton: {0}")]
    Skeleton(#[from] SkeletonError),
    #[error("avatar mesh: {0}")]
    BadMesh(&'static str),
    #[error("avatar vertex {vertex}: {what}")]
    BadVertex { vertex: usize, what: &'static str },
    #[error("avatar face shape {shape}: {what}")]
    BadFaceShape { shape: usize, what: &'static str },
    #[error("avatar index {index} is {value}, but there are {vertices} vertices")]
    IndexOutOfRange {
        index: usize,
        value: u16,
        vertices: usize,
    },
}

// ---------------------------------------------------------------------------------------------
// Quantisation helpers, shared by the encoder and the decoder.

/// Position quantisation: `q = round((p - min) / (max - min) * 65535)`; an axis with zero extent
/// stores 0.
#[cfg(feature = "write")]
fn quantize_axis(p: f32, min: f32, max: f32) -> u16 {
    let ext = max - min;
    if ext <= 0.0 {
        return 0;
    }
    (((p - min) / ext * 65535.0).round()).clamp(0.0, 65535.0) as u16
}

fn dequantize_axis(q: u16, min: f32, max: f32) -> f32 {
    min + (max - min) * (q as f32 / 65535.0)
}

/// Octahedral encoding of a unit vector into 2 × i8 (snorm: value / 127).
#[cfg(feature = "write")]
pub fn oct_encode(n: [f32; 3]) -> [i8; 2] {
    let v = Vec3::from(n);
    let l1 = v.x.abs() + v.y.abs() + v.z.abs();
    let v = if l1 > 0.0 { v / l1 } else { Vec3::Z };
    let (mut x, mut y) = (v.x, v.y);
    if v.z < 0.0 {
        let (ox, oy) = (x, y);
        x = (1.0 - oy.abs()) * if ox >= 0.0 { 1.0 } else { -1.0 };
        y = (1.0 - ox.abs()) * if oy >= 0.0 { 1.0 } else { -1.0 };
    }
    // Try the four neighbouring lattice points and keep the most accurate one.
    let base = [(x * 127.0).floor(), (y * 127.0).floor()];
    let mut best = [0i8; 2];
    let mut best_err = f32::MAX;
    for dx in 0..2 {
        for dy in 0..2 {
            let c = [
                (base[0] + dx as f32).clamp(-127.0, 127.0) as i8,
                (base[1] + dy as f32).clamp(-127.0, 127.0) as i8,
            ];
            let d = Vec3::from(oct_decode(c));
            let err = 1.0 - d.dot(Vec3::from(n).normalize_or(Vec3::Z));
            if err < best_err {
                best_err = err;
                best = c;
            }
        }
    }
    best
}

/// Inverse of [`oct_encode`]; always returns a unit vector.
pub fn oct_decode(e: [i8; 2]) -> [f32; 3] {
    let x = (e[0] as f32 / 127.0).clamp(-1.0, 1.0);
    let y = (e[1] as f32 / 127.0).clamp(-1.0, 1.0);
    let z = 1.0 - x.abs() - y.abs();
    let t = (-z).max(0.0);
    let x = x + if x >= 0.0 { -t } else { t };
    let y = y + if y >= 0.0 { -t } else { t };
    Vec3::new(x, y, z).normalize_or(Vec3::Z).into()
}

#[cfg(any(feature = "write", test))]
fn zigzag(d: i16) -> u16 {
    ((d << 1) ^ (d >> 15)) as u16
}

fn unzigzag(z: u16) -> i16 {
    ((z >> 1) as i16) ^ -((z & 1) as i16)
}

// ---------------------------------------------------------------------------------------------
// Encoder.

#[cfg(feature = "write")]
struct Writer(crate::bytes::Writer);

#[cfg(feature = "write")]
impl Writer {
    fn u8(&mut self, v: u8) {
        self.0.u8(v);
    }
    fn u16(&mut self, v: u16) {
        self.0.u16(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.u32(v);
    }
    fn f32(&mut self, v: f32) {
        self.0.f32(v);
    }
    fn transform(&mut self, t: &Transform) {
        for v in t.rotation.to_array() {
            self.0.f32(v);
        }
        for v in t.translation.to_array() {
            self.0.f32(v);
        }
    }
    /// Delta + zigzag coded u16 stream (wrapping arithmetic, so every input round-trips).
    fn delta_u16(&mut self, values: impl Iterator<Item = u16>) {
        let mut prev = 0u16;
        for v in values {
            self.u16(zigzag(v.wrapping_sub(prev) as i16));
            prev = v;
        }
    }
}

#[cfg(feature = "write")]
impl Avatar {
    /// The compact encoding (`runtime/FORMAT.md` §8). Deterministic: equal avatars give equal
    /// bytes. Panics only on an avatar that breaks the format's limits (more than
    /// [`MAX_VERTICES`] vertices, a joint name over 255 bytes): those are bugs of the caller.
    pub fn encode(&self) -> Vec<u8> {
        let m = &self.mesh;
        let s = &self.skeleton;
        let nv = m.vertex_count();
        assert!(nv <= MAX_VERTICES, "too many vertices for u16 indices");
        assert!(
            m.normals.len() == nv
                && m.colors.len() == nv
                && m.joints.len() == nv
                && m.weights.len() == nv,
            "mesh attribute lengths differ"
        );
        assert_eq!(
            self.inverse_bind.len(),
            s.len(),
            "one inverse bind per joint"
        );
        let mut w = Writer(crate::bytes::Writer::with_capacity(
            32 + nv * 20 + m.indices.len() * 2,
        ));
        w.0.bytes(&MAGIC);
        w.u16(VERSION);
        w.u8(s.len() as u8);
        w.u16(nv as u16);
        w.u32(m.indices.len() as u32);
        for j in 0..s.len() {
            let name = s.name(j).as_bytes();
            assert!(name.len() <= 255, "joint name too long");
            w.u8(name.len() as u8);
            w.0.bytes(name);
            w.u8(s.parent(j).map_or(0xFF, |p| p as u8));
            w.transform(&s.rest()[j]);
            w.transform(&self.inverse_bind[j]);
        }
        let (min, max) = bounds(&m.positions);
        for v in min.iter().chain(&max) {
            w.f32(*v);
        }
        for axis in 0..3 {
            w.delta_u16(
                m.positions
                    .iter()
                    .map(|p| quantize_axis(p[axis], min[axis], max[axis])),
            );
        }
        let oct: Vec<[i8; 2]> = m.normals.iter().map(|n| oct_encode(*n)).collect();
        for c in 0..2 {
            w.0.out.extend(oct.iter().map(|o| o[c] as u8));
        }
        for c in 0..4 {
            w.0.out.extend(m.colors.iter().map(|v| v[c]));
        }
        for c in 0..MAX_INFLUENCES {
            w.0.out.extend(m.joints.iter().map(|v| v[c]));
        }
        for c in 0..MAX_INFLUENCES {
            w.0.out.extend(m.weights.iter().map(|v| v[c]));
        }
        w.delta_u16(m.indices.iter().copied());
        m.face.validate(nv).expect("valid face shapes");
        assert!(m.face.len() <= u8::MAX as usize, "too many face shapes");
        w.u8(m.face.len() as u8);
        for s in &m.face.shapes {
            assert!(
                s.vertices.len() <= u16::MAX as usize,
                "face shape too large"
            );
            w.u8(s.channel);
            w.u16(s.vertices.len() as u16);
            let step = face_step(&s.offsets);
            w.f32(step);
            w.delta_u16(s.vertices.iter().copied());
            for axis in 0..3 {
                w.0.out.extend(s.offsets.iter().map(|o| {
                    let q = if step > 0.0 {
                        (o[axis] / step).round()
                    } else {
                        0.0
                    };
                    q.clamp(-FACE_OFFSET_LEVELS, FACE_OFFSET_LEVELS) as i8 as u8
                }));
            }
        }
        w.0.out
    }
}

/// The quantisation step of a face shape's offsets: its largest |component| / 127 (0 for a
/// shape that moves nothing).
pub fn face_step(offsets: &[[f32; 3]]) -> f32 {
    offsets.iter().flatten().fold(0.0f32, |m, v| m.max(v.abs())) / FACE_OFFSET_LEVELS
}

/// Axis-aligned bounds of the positions; both zero for an empty mesh.
pub fn bounds(positions: &[[f32; 3]]) -> ([f32; 3], [f32; 3]) {
    if positions.is_empty() {
        return ([0.0; 3], [0.0; 3]);
    }
    let mut min = [f32::MAX; 3];
    let mut max = [f32::MIN; 3];
    for p in positions {
        for a in 0..3 {
            min[a] = min[a].min(p[a]);
            max[a] = max[a].max(p[a]);
        }
    }
    (min, max)
}

/// The largest distance (per axis) between a position and its decoded value, for positions
/// within bounds of extent `extent` on that axis: half a quantisation step plus f32 rounding.
pub fn position_error_bound(extent: f32) -> f32 {
    extent / 65535.0 * 0.5 + extent.abs() * 4.0 * f32::EPSILON + 1e-7
}

// ---------------------------------------------------------------------------------------------
// Decoder.

/// [`crate::bytes::Reader`] with the avatar's errors: what was being read, and where.
struct Reader<'a>(crate::bytes::Reader<'a>);

impl<'a> Reader<'a> {
    fn new(bytes: &'a [u8]) -> Self {
        Reader(crate::bytes::Reader::new(bytes))
    }
    fn remaining(&self) -> usize {
        self.0.remaining()
    }
    fn take(&mut self, n: usize, what: &'static str) -> Result<&'a [u8], AvatarError> {
        self.0.take(n).map_err(|s| short(s, what))
    }
    fn u8(&mut self, what: &'static str) -> Result<u8, AvatarError> {
        self.0.u8().map_err(|s| short(s, what))
    }
    fn u16(&mut self, what: &'static str) -> Result<u16, AvatarError> {
        self.0.u16().map_err(|s| short(s, what))
    }
    fn u32(&mut self, what: &'static str) -> Result<u32, AvatarError> {
        self.0.u32().map_err(|s| short(s, what))
    }
    fn f32(&mut self, what: &'static str) -> Result<f32, AvatarError> {
        self.0.f32().map_err(|s| short(s, what))
    }
    fn transform(&mut self, what: &'static str) -> Result<Transform, AvatarError> {
        let mut r = [0f32; 4];
        for v in &mut r {
            *v = self.f32(what)?;
        }
        let mut t = [0f32; 3];
        for v in &mut t {
            *v = self.f32(what)?;
        }
        Ok(Transform {
            rotation: Quat::from_array(r),
            translation: Vec3::from(t),
        })
    }
    fn delta_u16(&mut self, n: usize, what: &'static str) -> Result<Vec<u16>, AvatarError> {
        let b = self.take(n * 2, what)?;
        let mut prev = 0u16;
        Ok(b.chunks_exact(2)
            .map(|c| {
                prev = prev.wrapping_add(unzigzag(u16::from_le_bytes([c[0], c[1]])) as u16);
                prev
            })
            .collect())
    }
}

fn short(s: crate::bytes::Short, what: &'static str) -> AvatarError {
    AvatarError::Truncated { at: s.at, what }
}

fn read_face_shapes(r: &mut Reader<'_>, nv: usize) -> Result<FaceShapes, AvatarError> {
    let count = r.u8("face shape count")? as usize;
    let mut shapes = Vec::with_capacity(count);
    for shape in 0..count {
        let channel = r.u8("face shape channel")?;
        let k = r.u16("face shape vertex count")? as usize;
        let step = r.f32("face shape step")?;
        if !(step.is_finite() && step >= 0.0) {
            return Err(AvatarError::BadFaceShape {
                shape,
                what: "step is not finite and ≥ 0",
            });
        }
        if r.remaining() < k * 5 {
            return Err(AvatarError::Truncated {
                at: r.0.pos() + r.remaining(),
                what: "face shape data",
            });
        }
        let vertices = r.delta_u16(k, "face shape vertices")?;
        let planes = [
            r.take(k, "face shape offsets")?,
            r.take(k, "face shape offsets")?,
            r.take(k, "face shape offsets")?,
        ];
        let offsets = (0..k)
            .map(|i| planes.map(|p| p[i] as i8 as f32 * step))
            .collect();
        shapes.push(FaceShape {
            channel,
            vertices,
            offsets,
        });
    }
    let face = FaceShapes { shapes };
    face.validate(nv)
        .map_err(|what| AvatarError::BadFaceShape { shape: 0, what })?;
    Ok(face)
}

fn transform_ok(t: &Transform) -> bool {
    t.translation.is_finite() && t.rotation.is_finite() && (t.rotation.length() - 1.0).abs() < 1e-3
}
impl Avatar {
    /// Decodes [`Avatar::encode`]'s bytes, checking every count, index, weight and float.
    pub fn decode(bytes: &[u8]) -> Result<Avatar, AvatarError> {
        let mut r = Reader::new(bytes);
        if r.take(4, "magic")? != MAGIC {
            return Err(AvatarError::BadMagic);
        }
        let version = r.u16("version")?;
        if version != VERSION && version != 1 {
            return Err(AvatarError::UnsupportedVersion(version));
        }
        let nj = r.u8("joint count")? as usize;
        if nj == 0 {
            return Err(SkeletonError::Empty.into());
        }
        if nj > MAX_JOINTS {
            return Err(SkeletonError::TooManyJoints(nj).into());
        }
        let nv = r.u16("vertex count")? as usize;
        let ni = r.u32("index count")? as usize;
        if !ni.is_multiple_of(3) {
            return Err(AvatarError::BadMesh("index count is not a multiple of 3"));
        }
        let mut names = Vec::with_capacity(nj);
        let mut parents = Vec::with_capacity(nj);
        let mut rest = Vec::with_capacity(nj);
        let mut inverse_bind = Vec::with_capacity(nj);
        for index in 0..nj {
            let len = r.u8("joint name length")? as usize;
            let name = std::str::from_utf8(r.take(len, "joint name")?).map_err(|_| {
                AvatarError::BadJoint {
                    index,
                    what: "name is not UTF-8",
                }
            })?;
            names.push(name.to_owned());
            let p = r.u8("joint parent")?;
            parents.push(if p == 0xFF { None } else { Some(p as usize) });
            rest.push(r.transform("joint rest transform")?);
            let ib = r.transform("joint inverse bind")?;
            if !transform_ok(&ib) {
                return Err(AvatarError::BadJoint {
                    index,
                    what: "inverse bind is not finite or its rotation is not unit",
                });
            }
            inverse_bind.push(ib);
        }
        let skeleton = Skeleton::new(names, parents, rest)?;

        let mut bmin = [0f32; 3];
        let mut bmax = [0f32; 3];
        for v in &mut bmin {
            *v = r.f32("bounds")?;
        }
        for v in &mut bmax {
            *v = r.f32("bounds")?;
        }
        if (0..3).any(|a| !bmin[a].is_finite() || !bmax[a].is_finite() || bmin[a] > bmax[a]) {
            return Err(AvatarError::BadMesh("bounds are not finite or min > max"));
        }
        // Check the whole size up front so a corrupt count cannot make us allocate much.
        let need = nv * (6 + 2 + 4 + 2 * MAX_INFLUENCES) + ni * 2;
        if r.remaining() < need {
            return Err(AvatarError::Truncated {
                at: bytes.len(),
                what: "vertex and index data",
            });
        }
        let qx = r.delta_u16(nv, "positions")?;
        let qy = r.delta_u16(nv, "positions")?;
        let qz = r.delta_u16(nv, "positions")?;
        let positions = (0..nv)
            .map(|i| {
                [
                    dequantize_axis(qx[i], bmin[0], bmax[0]),
                    dequantize_axis(qy[i], bmin[1], bmax[1]),
                    dequantize_axis(qz[i], bmin[2], bmax[2]),
                ]
            })
            .collect();
        let ox = r.take(nv, "normals")?;
        let oy = r.take(nv, "normals")?;
        let normals = ox
            .iter()
            .zip(oy)
            .map(|(&x, &y)| oct_decode([x as i8, y as i8]))
            .collect();
        let planes4 = |r: &mut Reader<'_>, what| -> Result<Vec<[u8; 4]>, AvatarError> {
            let p = [
                r.take(nv, what)?,
                r.take(nv, what)?,
                r.take(nv, what)?,
                r.take(nv, what)?,
            ];
            Ok((0..nv)
                .map(|i| [p[0][i], p[1][i], p[2][i], p[3][i]])
                .collect())
        };
        let colors = planes4(&mut r, "colours")?;
        let joints = planes4(&mut r, "joints")?;
        let weights = planes4(&mut r, "weights")?;
        for (vertex, (j, w)) in joints.iter().zip(&weights).enumerate() {
            if w.iter().map(|&w| w as u32).sum::<u32>() != 255 {
                return Err(AvatarError::BadVertex {
                    vertex,
                    what: "weights do not sum to 255",
                });
            }
            if j.iter().any(|&j| j as usize >= nj) {
                return Err(AvatarError::BadVertex {
                    vertex,
                    what: "joint index out of range",
                });
            }
        }
        let indices = r.delta_u16(ni, "indices")?;
        if let Some((index, &value)) = indices.iter().enumerate().find(|(_, &i)| i as usize >= nv) {
            return Err(AvatarError::IndexOutOfRange {
                index,
                value,
                vertices: nv,
            });
        }
        let face = if version >= 2 {
            read_face_shapes(&mut r, nv)?
        } else {
            FaceShapes::default()
        };
        if r.remaining() != 0 {
            return Err(AvatarError::TrailingBytes(r.remaining()));
        }
        Ok(Avatar {
            skeleton,
            inverse_bind,
            mesh: SkinnedMesh {
                positions,
                normals,
                colors,
                joints,
                weights,
                indices,
                face,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed avatar asset (built by `signpack`'s `convert_avatar` example).
    const ASSET: &[u8] = include_bytes!("../../../assets/avatar/mpfb2-body.srav");

    /// A small deterministic generator, so the tests need no dependency.
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> u32 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 33) as u32
        }
        fn unit(&mut self) -> f32 {
            self.next() as f32 / (1u64 << 31) as f32
        }
    }

    #[test]
    fn zigzag_round_trips() {
        for d in [i16::MIN, -2, -1, 0, 1, 2, i16::MAX] {
            assert_eq!(unzigzag(zigzag(d)), d);
        }
        assert_eq!(zigzag(-1), 1);
        assert_eq!(zigzag(1), 2);
    }

    #[test]
    fn oct_decode_is_unit_for_every_code() {
        for x in i8::MIN..=i8::MAX {
            for y in i8::MIN..=i8::MAX {
                let n = Vec3::from(oct_decode([x, y]));
                assert!((n.length() - 1.0).abs() < 1e-5);
            }
        }
    }

    fn load() -> Avatar {
        Avatar::decode(ASSET).expect("committed avatar decodes")
    }

    #[test]
    fn committed_asset_decodes_and_holds_the_budgets() {
        let a = load();
        assert_eq!(a.skeleton.len(), 53);
        assert_eq!(a.inverse_bind.len(), 53);
        assert!(a.mesh.triangle_count() <= 12_000);
        assert!(a.mesh.vertex_count() > 1000);
    }

    /// The avatar has no checksum of its own (the archive's CRC-32 covers it: see
    /// `format::tests::every_flip_in_an_entry_is_caught`); what its layout can tell, it must:
    /// every cut, every flip of the header (magic, version, counts: the exact length depends on
    /// them) and of the weight planes (each vertex's four sum to 255) is an error. A flip where
    /// every value is valid (positions, normals, colours) decodes, and changes nothing else.
    #[test]
    fn corruption_is_detected_where_the_layout_can_tell() {
        let mut rng = Lcg(7);
        for cut in (0..ASSET.len()).step_by(97).chain([ASSET.len() - 1]) {
            assert!(Avatar::decode(&ASSET[..cut]).is_err(), "cut at {cut}");
        }
        let good = load();
        let (nv, ni) = (good.mesh.vertex_count(), good.mesh.indices.len());
        // Header, then each joint's record (58 bytes and its name), then the mesh.
        let joints: usize = (0..good.skeleton.len())
            .map(|j| 58 + good.skeleton.name(j).len())
            .sum();
        let mesh_start = 13 + joints;
        assert!(ASSET.len() >= mesh_start + 24 + 20 * nv + 2 * ni);
        let plane = |k: usize| mesh_start + 24 + k * nv; // k-th V-byte plane after the bounds
        let flipped = |at: usize, bit: u32| {
            let mut b = ASSET.to_vec();
            b[at] ^= 1 << bit;
            Avatar::decode(&b)
        };
        for at in 0..13 {
            for bit in 0..8 {
                assert!(flipped(at, bit).is_err(), "header byte {at} bit {bit}");
            }
        }
        let weights = plane(6 + 2 + 4 + 4)..plane(6 + 2 + 4 + 4 + 4);
        for _ in 0..400 {
            let at = weights.start + rng.next() as usize % weights.len();
            assert!(
                matches!(
                    flipped(at, rng.next() % 8),
                    Err(AvatarError::BadVertex { .. })
                ),
                "weight byte {}",
                at - weights.start
            );
        }
        let same_but = |a: &Avatar, except: &str| {
            assert_eq!(a.skeleton, good.skeleton);
            assert_eq!(a.inverse_bind, good.inverse_bind);
            let m = (&a.mesh, &good.mesh);
            assert!(except == "positions" || m.0.positions == m.1.positions);
            assert!(except == "normals" || m.0.normals == m.1.normals);
            assert!(except == "colours" || m.0.colors == m.1.colors);
            assert_eq!(m.0.joints, m.1.joints);
            assert_eq!(m.0.weights, m.1.weights);
            assert_eq!(m.0.indices, m.1.indices);
        };
        for _ in 0..100 {
            // Positions: delta-coded, so the flipped vertex and those after it move.
            let at = plane(0) + rng.next() as usize % (6 * nv);
            let a = flipped(at, rng.next() % 8).expect("any position is valid");
            same_but(&a, "positions");
            let v = (at - plane(0)) % (2 * nv) / 2;
            assert_eq!(a.mesh.positions[..v], good.mesh.positions[..v]);
            assert_ne!(a.mesh.positions[v], good.mesh.positions[v]);
            // Normals and colours: one vertex each.
            for (what, first, planes) in [("normals", 6, 2), ("colours", 8, 4)] {
                let k = rng.next() as usize % (planes * nv);
                let a = flipped(plane(first) + k, rng.next() % 8).expect("any value is valid");
                same_but(&a, what);
                let v = k % nv;
                let changed = |x: usize| match what {
                    "normals" => a.mesh.normals[x] != good.mesh.normals[x],
                    _ => a.mesh.colors[x] != good.mesh.colors[x],
                };
                assert!(
                    (0..nv).all(|x| changed(x) == (x == v)),
                    "{what} of vertex {v}"
                );
            }
        }
        let mut extra = ASSET.to_vec();
        extra.push(0);
        assert_eq!(Avatar::decode(&extra), Err(AvatarError::TrailingBytes(1)));
        assert_eq!(Avatar::decode(b"SRAW\x01\x00"), Err(AvatarError::BadMagic));
        assert_eq!(
            Avatar::decode(b"SRAV\x03\x00"),
            Err(AvatarError::UnsupportedVersion(3))
        );
    }

    #[cfg(feature = "write")]
    mod write {
        use super::*;

        #[test]
        fn normal_error_bound_holds() {
            let mut rng = Lcg(1);
            let mut worst = 0f32;
            for _ in 0..200_000 {
                let z = rng.unit() * 2.0 - 1.0;
                let phi = rng.unit() * std::f32::consts::TAU;
                let r = (1.0 - z * z).max(0.0).sqrt();
                let n = Vec3::new(r * phi.cos(), r * phi.sin(), z).normalize();
                let d = Vec3::from(oct_decode(oct_encode(n.into())));
                worst = worst.max(n.angle_between(d));
            }
            assert!(
                worst < NORMAL_MAX_ERROR_RAD,
                "worst {}°",
                worst.to_degrees()
            );
        }

        #[test]
        fn round_trip_is_within_the_quantisation_bounds() {
            let mut rng = Lcg(3);
            let skeleton = Skeleton::new(
                vec!["root".into(), "a".into(), "b".into()],
                vec![None, Some(0), Some(1)],
                vec![
                    Transform::IDENTITY,
                    Transform {
                        rotation: Quat::from_rotation_y(0.3),
                        translation: Vec3::new(0.0, 1.0, 0.0),
                    },
                    Transform {
                        rotation: Quat::from_rotation_z(-0.7),
                        translation: Vec3::new(0.1, 0.5, 0.0),
                    },
                ],
            )
            .unwrap();
            let mut world = vec![Transform::IDENTITY; 3];
            skeleton.rest_world(&mut world);
            let inverse_bind = world.iter().map(Transform::inverse).collect();
            let nv = 500;
            let mut mesh = SkinnedMesh::default();
            for i in 0..nv {
                mesh.positions.push([
                    rng.unit() * 0.8 - 0.4,
                    rng.unit() * 1.8,
                    rng.unit() * 0.3 - 0.1,
                ]);
                let n = Vec3::new(rng.unit() - 0.5, rng.unit() - 0.5, rng.unit() - 0.5)
                    .normalize_or(Vec3::Y);
                mesh.normals.push(n.into());
                mesh.colors.push([i as u8, 2, 3, 255]);
                let a = (rng.next() % 256) as u8;
                mesh.joints.push([(i % 3) as u8, ((i + 1) % 3) as u8, 0, 0]);
                mesh.weights.push([a, 255 - a, 0, 0]);
            }
            for _ in 0..900 {
                mesh.indices.push((rng.next() % nv as u32) as u16);
            }
            let avatar = Avatar {
                skeleton,
                inverse_bind,
                mesh,
            };
            let bytes = avatar.encode();
            assert_eq!(bytes, avatar.encode(), "deterministic");
            assert_eq!(&bytes[..4], b"SRAV");
            let back = Avatar::decode(&bytes).unwrap();
            assert_eq!(back.skeleton, avatar.skeleton);
            assert_eq!(back.inverse_bind, avatar.inverse_bind);
            assert_eq!(back.mesh.indices, avatar.mesh.indices);
            assert_eq!(back.mesh.joints, avatar.mesh.joints);
            assert_eq!(back.mesh.weights, avatar.mesh.weights);
            assert_eq!(back.mesh.colors, avatar.mesh.colors);
            let (min, max) = bounds(&avatar.mesh.positions);
            for (p, q) in avatar.mesh.positions.iter().zip(&back.mesh.positions) {
                for a in 0..3 {
                    assert!((p[a] - q[a]).abs() <= position_error_bound(max[a] - min[a]));
                }
            }
            for (n, m) in avatar.mesh.normals.iter().zip(&back.mesh.normals) {
                assert!(Vec3::from(*n).angle_between(Vec3::from(*m)) < NORMAL_MAX_ERROR_RAD);
            }
        }
    }
}
