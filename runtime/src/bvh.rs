//! The BVH (Biovision Hierarchy) document, its one writer, and the Euler angles BVH stores
//! rotations as.
//!
//! [`Bvh`] is what a BVH file holds: joints with their channels, a frame time and one row of
//! channel values per frame. The packer's reader (`signpack::import::bvh::parse`) fills it from a
//! file; [`Bvh::from_poses`] fills it from local poses on a [`Skeleton`]. [`Bvh::to_text`] writes
//! either, for `signpack export` (a decoded clip), `signrt export` (a planned message) and the
//! fuzz seeds. The conversions between rotations and Euler angles, [`euler_to_quat`] and
//! [`quat_to_euler`], take any of the six orders of three distinct axes.

use std::fmt::{self, Write};

use glam::DQuat;

use crate::skeleton::{Skeleton, Transform};

/// Metres → BVH centimetres.
const CM: f64 = 100.0;

/// One channel of a joint, as named in a `CHANNELS` line.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Channel {
    Xposition,
    Yposition,
    Zposition,
    Xrotation,
    Yrotation,
    Zrotation,
}

impl Channel {
    /// Every channel, positions first.
    pub const ALL: [Channel; 6] = [
        Channel::Xposition,
        Channel::Yposition,
        Channel::Zposition,
        Channel::Xrotation,
        Channel::Yrotation,
        Channel::Zrotation,
    ];

    /// The name as written in BVH files.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Xposition => "Xposition",
            Channel::Yposition => "Yposition",
            Channel::Zposition => "Zposition",
            Channel::Xrotation => "Xrotation",
            Channel::Yrotation => "Yrotation",
            Channel::Zrotation => "Zrotation",
        }
    }

    /// Parses a channel name; case-insensitive because some exporters write `XROTATION`.
    pub fn from_name(name: &str) -> Option<Channel> {
        Channel::ALL
            .into_iter()
            .find(|c| c.name().eq_ignore_ascii_case(name))
    }

    pub fn is_rotation(self) -> bool {
        matches!(
            self,
            Channel::Xrotation | Channel::Yrotation | Channel::Zrotation
        )
    }

    /// Axis index: 0 = X, 1 = Y, 2 = Z.
    pub fn axis(self) -> usize {
        match self {
            Channel::Xposition | Channel::Xrotation => 0,
            Channel::Yposition | Channel::Yrotation => 1,
            Channel::Zposition | Channel::Zrotation => 2,
        }
    }
}

impl fmt::Display for Channel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One `ROOT` or `JOINT` of the hierarchy.
#[derive(Clone, Debug, PartialEq)]
pub struct BvhJoint {
    pub name: String,
    /// Index into [`Bvh::joints`]; always smaller than the joint's own index.
    pub parent: Option<usize>,
    pub offset: [f64; 3],
    pub channels: Vec<Channel>,
    /// Offset of the `End Site` block inside this joint, if it has one.
    pub end_site: Option<[f64; 3]>,
}

/// A BVH file's content.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    /// Parents before children (depth-first, as in a file, after parsing).
    pub joints: Vec<BvhJoint>,
    /// Seconds per frame; always finite and > 0 after parsing.
    pub frame_time: f64,
    /// One row per frame, all channels of all joints in joint order
    /// (see [`Bvh::channel_offset`]).
    pub frames: Vec<Vec<f64>>,
}

/// How [`Bvh::to_text`] writes the offsets and channel values. The frame time is always written
/// exactly: its error would add up over the frames.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Numbers {
    /// The shortest text that reads back as exactly the same `f64`, so a parsed file written
    /// again parses to the same document; exponent form only for magnitudes under 1e-5 or from
    /// 1e16, where plain digits would run to hundreds.
    Exact,
    /// This many decimals, `-0` written as `0`: for sampled motion, where 1e-6 cm and 1e-6° are
    /// far below what any viewer shows and the exact binary value is noise.
    Fixed(usize),
}

impl Numbers {
    fn write(self, out: &mut String, v: f64) {
        match self {
            Numbers::Exact => {
                let a = v.abs();
                if a != 0.0 && !(1e-5..1e16).contains(&a) {
                    let _ = write!(out, "{v:e}");
                } else {
                    let _ = write!(out, "{v}");
                }
            }
            Numbers::Fixed(decimals) => {
                let _ = write!(out, "{:.decimals$}", if v == 0.0 { 0.0 } else { v });
            }
        }
    }

    fn write_vec3(self, out: &mut String, v: [f64; 3]) {
        for (k, c) in v.into_iter().enumerate() {
            if k > 0 {
                out.push(' ');
            }
            self.write(out, c);
        }
    }
}

/// The channels [`Bvh::from_poses`] gives every joint: the full local translation (which
/// replaces `OFFSET`, the rest translation, as in 6-channel motion-capture files), then the
/// rotation in the common Z X Y order of motion-capture exports.
pub const POSE_CHANNELS: [Channel; 6] = [
    Channel::Xposition,
    Channel::Yposition,
    Channel::Zposition,
    Channel::Zrotation,
    Channel::Xrotation,
    Channel::Yrotation,
];

/// The rotation order of [`POSE_CHANNELS`].
pub const POSE_ROTATION_ORDER: [Channel; 3] =
    [Channel::Zrotation, Channel::Xrotation, Channel::Yrotation];

impl Bvh {
    /// Values per frame row.
    pub fn channel_count(&self) -> usize {
        self.joints.iter().map(|j| j.channels.len()).sum()
    }

    /// Index of `joint`'s first channel in a frame row.
    pub fn channel_offset(&self, joint: usize) -> usize {
        self.joints[..joint].iter().map(|j| j.channels.len()).sum()
    }

    /// Local poses on `skeleton` (each at least `skeleton.len()` long), `frame_time` seconds
    /// apart, as a document: joints in the skeleton's order with [`POSE_CHANNELS`], positions
    /// in centimetres, rotations as [`POSE_ROTATION_ORDER`] angles of the full local rotation
    /// (BVH has no rest rotation), a zero-length `End Site` on each joint without children, and
    /// spaces in joint names (which BVH cannot hold) written as `_`.
    pub fn from_poses<P: AsRef<[Transform]>>(
        skeleton: &Skeleton,
        frames: impl IntoIterator<Item = P>,
        frame_time: f64,
    ) -> Bvh {
        let cm = |v: glam::Vec3| [v.x as f64 * CM, v.y as f64 * CM, v.z as f64 * CM];
        let has_children: Vec<bool> = (0..skeleton.len())
            .map(|j| (j + 1..skeleton.len()).any(|c| skeleton.parent(c) == Some(j)))
            .collect();
        let joints = (0..skeleton.len())
            .map(|j| BvhJoint {
                name: skeleton.name(j).replace(' ', "_"),
                parent: skeleton.parent(j),
                offset: cm(skeleton.rest()[j].translation),
                channels: POSE_CHANNELS.to_vec(),
                end_site: (!has_children[j]).then_some([0.0; 3]),
            })
            .collect();
        let frames = frames
            .into_iter()
            .map(|pose| {
                pose.as_ref()[..skeleton.len()]
                    .iter()
                    .flat_map(|p| {
                        let q = p.rotation;
                        let q = DQuat::from_xyzw(q.x as f64, q.y as f64, q.z as f64, q.w as f64)
                            .normalize();
                        let [a, b, c] = quat_to_euler(q, POSE_ROTATION_ORDER);
                        let [x, y, z] = cm(p.translation);
                        [x, y, z, a, b, c]
                    })
                    .collect()
            })
            .collect();
        Bvh {
            joints,
            frame_time,
            frames,
        }
    }

    /// Writes the document as BVH text; with [`Numbers::Exact`] it parses back to the same
    /// structure and values.
    ///
    /// Joints are written depth-first from the roots; if `joints` is not already in that
    /// order the frame columns are permuted to match, so the output is always consistent.
    /// Joints whose `parent` is not an earlier index are treated as roots. Values must be
    /// finite (as after parsing).
    ///
    /// # Panics
    /// If a frame row is shorter than [`Bvh::channel_count`].
    pub fn to_text(&self, numbers: Numbers) -> String {
        let n = self.joints.len();
        let mut children = vec![Vec::new(); n];
        let mut roots = Vec::new();
        for (i, j) in self.joints.iter().enumerate() {
            match j.parent {
                Some(p) if p < i => children[p].push(i),
                _ => roots.push(i),
            }
        }

        // Iterative, so that a deep hierarchy (a hostile file read back) cannot overflow the stack.
        enum Step {
            Open(usize, usize),
            Close(usize, usize),
        }
        let mut out = String::from("HIERARCHY\n");
        let mut order = Vec::with_capacity(n);
        let mut stack: Vec<Step> = roots.iter().rev().map(|&r| Step::Open(r, 0)).collect();
        while let Some(step) = stack.pop() {
            match step {
                Step::Open(i, depth) => {
                    let j = &self.joints[i];
                    let pad = "\t".repeat(depth);
                    let kind = if depth == 0 { "ROOT" } else { "JOINT" };
                    let _ = write!(out, "{pad}{kind} {}\n{pad}{{\n{pad}\tOFFSET ", j.name);
                    numbers.write_vec3(&mut out, j.offset);
                    let _ = write!(out, "\n{pad}\tCHANNELS {}", j.channels.len());
                    for c in &j.channels {
                        let _ = write!(out, " {c}");
                    }
                    out.push('\n');
                    order.push(i);
                    stack.push(Step::Close(i, depth));
                    stack.extend(children[i].iter().rev().map(|&c| Step::Open(c, depth + 1)));
                }
                Step::Close(i, depth) => {
                    let pad = "\t".repeat(depth);
                    if let Some(e) = self.joints[i].end_site {
                        let _ = write!(out, "{pad}\tEnd Site\n{pad}\t{{\n{pad}\t\tOFFSET ");
                        numbers.write_vec3(&mut out, e);
                        let _ = writeln!(out, "\n{pad}\t}}");
                    }
                    let _ = writeln!(out, "{pad}}}");
                }
            }
        }

        let _ = write!(out, "MOTION\nFrames: {}\nFrame Time: ", self.frames.len());
        Numbers::Exact.write(&mut out, self.frame_time);
        out.push('\n');
        let ranges: Vec<_> = order
            .iter()
            .map(|&i| {
                let start = self.channel_offset(i);
                start..start + self.joints[i].channels.len()
            })
            .collect();
        for row in &self.frames {
            for (k, v) in ranges.iter().flat_map(|r| &row[r.clone()]).enumerate() {
                if k > 0 {
                    out.push(' ');
                }
                numbers.write(&mut out, *v);
            }
            out.push('\n');
        }
        out
    }
}

/// A quaternion as (w, x, y, z), the arithmetic below in the order the packer has always done it
/// (the default archive's bytes depend on [`euler_to_quat`]'s rounding).
type Wxyz = [f64; 4];
type Mat3 = [[f64; 3]; 3];

fn quat_mul(a: Wxyz, b: Wxyz) -> Wxyz {
    let [aw, ax, ay, az] = a;
    let [bw, bx, by, bz] = b;
    [
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ]
}

/// The rotation of Euler angles in degrees, in channel order: R = R_c1 · R_c2 · R_c3 (column
/// vectors, v_parent = R v_local; intrinsic axes). Position channels are ignored, so a joint's
/// whole channel list can be passed; none is the identity.
pub fn euler_to_quat(angles: &[(Channel, f64)]) -> DQuat {
    let mut q = [1.0, 0.0, 0.0, 0.0];
    for &(c, deg) in angles.iter().filter(|(c, _)| c.is_rotation()) {
        let (s, w) = (deg.to_radians() * 0.5).sin_cos();
        let mut r = [w, 0.0, 0.0, 0.0];
        r[1 + c.axis()] = s;
        q = quat_mul(q, r);
    }
    DQuat::from_xyzw(q[1], q[2], q[3], q[0])
}

/// Rotation matrix of a (not necessarily unit, but non-zero) quaternion.
fn quat_to_mat(q: Wxyz) -> Mat3 {
    let [w, x, y, z] = q;
    let s = 2.0 / (w * w + x * x + y * y + z * z);
    [
        [
            1.0 - s * (y * y + z * z),
            s * (x * y - w * z),
            s * (x * z + w * y),
        ],
        [
            s * (x * y + w * z),
            1.0 - s * (x * x + z * z),
            s * (y * z - w * x),
        ],
        [
            s * (x * z - w * y),
            s * (y * z + w * x),
            1.0 - s * (x * x + y * y),
        ],
    ]
}

fn axis_mat(axis: usize, rad: f64) -> Mat3 {
    let (s, c) = rad.sin_cos();
    let (j, k) = ((axis + 1) % 3, (axis + 2) % 3);
    let mut m = [[0.0; 3]; 3];
    m[axis][axis] = 1.0;
    m[j][j] = c;
    m[k][k] = c;
    m[j][k] = -s;
    m[k][j] = s;
    m
}

fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for (r, row) in m.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| a[r][k] * b[k][c]).sum();
        }
    }
    m
}

/// Euler angles in degrees for `order` (three distinct rotation channels) such that
/// [`euler_to_quat`] of them gives the rotation `q` (need not be unit, must be non-zero). The
/// middle angle is in [-90, 90], the others in (-180, 180]. At gimbal lock (middle angle ±90°)
/// only the sum or difference of the outer two is defined; the split is arbitrary but the
/// rotation exact.
///
/// # Panics
/// If `order` is not three distinct rotation channels.
pub fn quat_to_euler(q: DQuat, order: [Channel; 3]) -> [f64; 3] {
    let [i, j, k] = order.map(Channel::axis);
    assert!(
        order.iter().all(|c| c.is_rotation()) && i != j && j != k && i != k,
        "quat_to_euler needs three distinct rotation channels, got {order:?}"
    );
    // s = +1 for cyclic orders (XYZ, YZX, ZXY); it flips the sign of the off-diagonal terms.
    let s = if j == (i + 1) % 3 { 1.0 } else { -1.0 };
    let r = quat_to_mat([q.w, q.x, q.y, q.z]);
    // Column k of R = Ri(a) Rj(b) e_k gives a (well defined unless cos b ~ 0).
    let a = (-s * r[j][k]).atan2(r[k][k]);
    // Peel a off and read b and c from M = Ri(-a) R = Rj(b) Rk(c). Near gimbal lock `a`
    // is noisy, but M then still has this form to rounding error, so b and c absorb the
    // noise and the rotation stays exact even though the angles are not unique.
    let m = mat_mul(&axis_mat(i, -a), &r);
    let b = (s * m[i][k]).atan2(m[k][k]);
    let c = (s * m[j][i]).atan2(m[j][j]);
    [a.to_degrees(), b.to_degrees(), c.to_degrees()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use Channel::*;

    fn xorshift(state: &mut u64) -> u64 {
        let mut x = *state;
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        *state = x;
        x
    }

    fn uniform(rng: &mut u64, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (xorshift(rng) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Angle in radians between two rotations, insensitive to quaternion sign and length.
    fn rotation_distance(a: DQuat, b: DQuat) -> f64 {
        let d = a.normalize().conjugate() * b.normalize();
        2.0 * d.xyz().length().atan2(d.w.abs())
    }

    const ORDERS: [[Channel; 3]; 6] = [
        [Xrotation, Yrotation, Zrotation],
        [Xrotation, Zrotation, Yrotation],
        [Yrotation, Xrotation, Zrotation],
        [Yrotation, Zrotation, Xrotation],
        [Zrotation, Xrotation, Yrotation],
        [Zrotation, Yrotation, Xrotation],
    ];

    fn quat_of(order: [Channel; 3], a: [f64; 3]) -> DQuat {
        euler_to_quat(&[(order[0], a[0]), (order[1], a[1]), (order[2], a[2])])
    }

    #[test]
    fn euler_to_quat_matches_matrix_product() {
        // Explicit textbook matrices, independent of axis_mat.
        fn m(c: Channel, deg: f64) -> Mat3 {
            let (s, co) = deg.to_radians().sin_cos();
            match c.axis() {
                0 => [[1.0, 0.0, 0.0], [0.0, co, -s], [0.0, s, co]],
                1 => [[co, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, co]],
                _ => [[co, -s, 0.0], [s, co, 0.0], [0.0, 0.0, 1.0]],
            }
        }
        let mut rng = 7u64;
        for order in ORDERS {
            for _ in 0..200 {
                let angles = [(); 3].map(|_| uniform(&mut rng, -180.0, 180.0));
                let q = quat_of(order, angles);
                let r = mat_mul(
                    &mat_mul(&m(order[0], angles[0]), &m(order[1], angles[1])),
                    &m(order[2], angles[2]),
                );
                for v in [glam::DVec3::X, glam::DVec3::Y, glam::DVec3::Z] {
                    let a = q * v;
                    let b = [0, 1, 2].map(|row| (0..3).map(|c| r[row][c] * v[c]).sum::<f64>());
                    for d in 0..3 {
                        assert!((a[d] - b[d]).abs() < 1e-12, "{order:?} {angles:?}");
                    }
                }
            }
        }
        // Position channels are ignored; no rotation channels is the identity.
        let with_pos = euler_to_quat(&[(Xposition, 5.0), (Zrotation, 30.0), (Yposition, 1.0)]);
        assert_eq!(with_pos, euler_to_quat(&[(Zrotation, 30.0)]));
        assert_eq!(euler_to_quat(&[]), DQuat::IDENTITY);
    }

    #[test]
    fn quat_to_euler_round_trips() {
        let mut rng = 0xDEAD_BEEF_u64;
        for order in ORDERS {
            for n in 0..1000 {
                let q = if n % 2 == 0 {
                    // Random rotation (not unit: quat_to_euler must not care).
                    let q = DQuat::from_array([(); 4].map(|_| uniform(&mut rng, -1.0, 1.0)));
                    if q.length_squared() < 1e-3 {
                        continue;
                    }
                    q
                } else {
                    // Middle angle at or near ±90°: gimbal lock and its neighbourhood.
                    let near = [0.0, 1e-12, 1e-9, 1e-6, 1e-3, 0.1, 1.0][n / 2 % 7];
                    let sign = if n % 4 == 1 { 1.0 } else { -1.0 };
                    let mid = sign * (90.0 - near * uniform(&mut rng, -1.0, 1.0));
                    let outer = [(); 2].map(|_| uniform(&mut rng, -180.0, 180.0));
                    quat_of(order, [outer[0], mid, outer[1]])
                };
                let e = quat_to_euler(q, order);
                assert!(e[1].abs() <= 90.0 && e[0].abs() <= 180.0 && e[2].abs() <= 180.0);
                let d = rotation_distance(q, quat_of(order, e));
                assert!(d < 1e-9, "{order:?} q={q:?} e={e:?} off by {d} rad");
            }
        }
    }

    #[test]
    fn quat_to_euler_recovers_angles_away_from_gimbal_lock() {
        let mut rng = 99u64;
        for order in ORDERS {
            for _ in 0..200 {
                let a = [
                    uniform(&mut rng, -179.0, 179.0),
                    uniform(&mut rng, -89.0, 89.0),
                    uniform(&mut rng, -179.0, 179.0),
                ];
                let e = quat_to_euler(quat_of(order, a), order);
                for d in 0..3 {
                    assert!((e[d] - a[d]).abs() < 1e-9, "{order:?} {a:?} -> {e:?}");
                }
            }
        }
    }

    /// Euler → quaternion → Euler with the middle angle at and near ±90°: the middle angle comes
    /// back, the outer two as the one combination gimbal lock leaves defined, and written again
    /// they are the same rotation.
    #[test]
    fn euler_round_trips_near_gimbal_lock() {
        let mut rng = 0x5EED_u64;
        for order in ORDERS {
            let [i, j, _] = order.map(Channel::axis);
            // Rj(90°) turns axis k onto axis i for cyclic orders (XYZ, YZX, ZXY), onto −i for
            // the others, so Ri(a) Rj(±90°) Rk(c) depends on a + c or a − c only.
            let cyclic = j == (i + 1) % 3;
            for near in [0.0, 1e-9, 1e-6, 1e-3] {
                for sign in [1.0, -1.0] {
                    let a = [
                        uniform(&mut rng, -170.0, 170.0),
                        sign * (90.0 - near),
                        uniform(&mut rng, -10.0, 10.0),
                    ];
                    let q = quat_of(order, a);
                    let e = quat_to_euler(q, order);
                    assert!((e[1] - a[1]).abs() < 1e-6, "{order:?} {a:?} -> {e:?}");
                    let locked = |x: [f64; 3]| {
                        if cyclic == (sign > 0.0) {
                            x[0] + x[2]
                        } else {
                            x[0] - x[2]
                        }
                    };
                    let dl = (locked(e) - locked(a) + 540.0).rem_euclid(360.0) - 180.0;
                    assert!(dl.abs() < 1e-6, "{order:?} {a:?} -> {e:?}");
                    let d = rotation_distance(q, quat_of(order, e));
                    assert!(d < 1e-9, "{order:?} {a:?} -> {e:?}: {d} rad");
                }
            }
        }
    }

    #[test]
    #[should_panic(expected = "three distinct rotation channels")]
    fn quat_to_euler_rejects_repeated_axes() {
        quat_to_euler(DQuat::IDENTITY, [Xrotation, Yrotation, Xrotation]);
    }

    /// Intrinsic Z, X, Y: the first channel is the outermost factor.
    #[test]
    fn pose_order_is_intrinsic_zxy() {
        let q = DQuat::from_rotation_z(0.3)
            * DQuat::from_rotation_x(-0.4)
            * DQuat::from_rotation_y(0.5);
        let e = quat_to_euler(q, POSE_ROTATION_ORDER);
        for (got, want) in e.iter().zip([0.3f64, -0.4, 0.5]) {
            assert!((got.to_radians() - want).abs() < 1e-12, "{e:?}");
        }
    }

    #[test]
    fn numbers_are_written_exact_or_fixed() {
        let text = |n: Numbers, v: f64| {
            let mut s = String::new();
            n.write(&mut s, v);
            s
        };
        for v in [0.1f32 as f64, 1.0 / 3.0, -2.5e-7, 3.5e200, 12.0] {
            assert_eq!(text(Numbers::Exact, v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(text(Numbers::Exact, 12.0), "12");
        assert_eq!(text(Numbers::Exact, 2.5e-7), "2.5e-7");
        assert_eq!(text(Numbers::Fixed(6), -0.0), "0.000000");
        assert_eq!(text(Numbers::Fixed(6), 1.0 / 3.0), "0.333333");
    }
}
