//! Converts the MakeHuman / MPFB2 CC0 base body (`shared/data/avatar/mpfb2`) into the runtime's
//! [`Avatar`]: skeleton (the 53-bone game-engine rig), inverse bind pose and a decimated,
//! recoloured skinned mesh.
//!
//! # Frames
//! `base.obj` is Y-up in decimetres and faces +Z (its toes and nose have the largest z). The rig's
//! `default_position`s are in Blender's Z-up frame in metres (`blender = (x, -z, y) / 10` of the
//! OBJ). Joint positions come from the OBJ's vertices (MEAN of listed vertices, or the mean of a
//! `joint-*` cube for CUBE), so they are in OBJ space; everything is then scaled to metres and
//! shifted so the soles lie at y = 0. The runtime frame is the OBJ frame: Y up, facing +Z, the
//! avatar's left (`*_l` bones) on +X.
//!
//! # Bone frames
//! As Blender builds them (`vec_roll_to_mat3`): the bone's Y axis runs head → tail, the frame is
//! the shortest-arc rotation of Blender's Y axis onto that direction followed by `roll` about it,
//! all in Blender's frame; the result is then carried into the runtime frame (−90° about X). So a
//! bone's local axes are the ones Blender (and motion retargeted in Blender) uses.
//!
//! # Proportions
//! MPFB2's base body has a short upper arm: 0.228 m for a stature of 1.666 m (0.137 of it), where
//! Drillis & Contini's segment table has 0.186 (0.310 m); a hanging elbow stopped at the lowest
//! ribs. Each upper arm is lengthened to the table's length ([`UPPER_ARM_PER_STATURE`]): the
//! elbow joint and every joint below it move along the bone, and the mesh follows by its skin
//! weights and its projection on the bone (`ArmLengthening`), so the sleeve stretches evenly
//! from the armpit to the elbow and the hand keeps its shape. The forearm, the hand and the
//! shoulder joints' breadth are within 7 % of the table and kept (the constant's notes).
//!
//! # Mesh
//! The OBJ group `body` plus the two eyeball helpers (`helper-l-eye`, `helper-r-eye`, weighted to
//! `head` in the weights file): without them the eye sockets are see-through holes, and the face
//! carries meaning in signing; and the tongue, which fills an open mouth. All other `helper-*` and `joint-*` groups are dropped. Quads are
//! split into triangles; vertices are welded by position (UVs are dropped) and get smooth,
//! area-weighted normals computed on the full-resolution mesh.
//!
//! # Decimation
//! The kept groups have 27,484 triangles after the cuts (the body 13,378 quads); the phone budget is
//! [`AvatarOptions::max_triangles`] (12,000). Hands and face carry the meaning of a sign, so
//! the decimation runs in two passes of meshoptimizer's quadric simplifier:
//! 1. hands (dominant bone on the hand or a finger), eyes and the face (head vertices less than
//!    [`FACE_DEPTH`] behind the eyes and below the hairline) are *locked*, and the rest (torso,
//!    limbs, feet, scalp, ears, neck) is simplified down to [`BODY_SHARE`] of its triangles;
//! 2. everything is unlocked, hands and face marked *priority* (meshopt then adds a strong
//!    penalty for moving them), and the whole mesh is simplified to the budget.
//!
//! Both passes carry the vertex colours as attributes so the part boundaries (cuffs, hairline,
//! neckline) stay where they were. The committed asset has 12,000 triangles and 6,066 vertices, of
//! which 9,424 triangles touch a hand or face vertex (14,865 before); 52 face shapes with 18,157
//! vertex offsets in all.
//!
//! # Colours and seams
//! By the dominant bone: skin for hands, head and neck; one dark plain suit for torso, arms,
//! legs and feet (the convention for signers on screen: the hands stand out); hair for head
//! vertices above a hairline plane (MakeHuman's hair helper is a long-hair shell, no use for a
//! scalp); iris and white on the eyeballs; the tongue. Where skin meets suit or hair the
//! boundary is not the painted weights' jagged one: the full-resolution mesh is **cut** along a
//! plane (the neckline, a cuff across each forearm, the hairline), every crossed triangle split
//! and the new vertices doubled, one per side, so each triangle has one colour and the boundary
//! is a straight seam the simplifier keeps. Lips and brows are painted over the skin from masks
//! made of the face units' offsets (`mouthRollUpper/Lower`, `browDownLeft/Right`).
//!
//! # Face shapes
//! The 52 Face Units (`../faceunits01`, ARKit names) are offsets of OBJ vertices; every working
//! vertex remembers the OBJ vertices it stands for (two, weighted, for a vertex made by a cut),
//! so each kept vertex gets its offset per channel. Offsets under [`FACE_MIN_OFFSET`] are dropped.
//!
//! # Skin weights
//! The painted weights change from one bone to the next within millimetres at the armpit, the
//! elbow, the thumb's web and the wrist; Laplacian smoothing there ([`WEIGHT_SMOOTHING_PASSES`],
//! [`THUMB_SMOOTHING_PASSES`], [`WRIST_SMOOTHING_PASSES`]) spreads the change (measured by
//! `signpack skinning`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use glam::{Quat, Vec3};
use meshopt::{SimplifyOptions, SimplifyVertex};
use serde::Deserialize;
use signrt::face::FACE_CHANNELS;
use signrt::face_shapes::{FaceShape, FaceShapes};
use signrt::mesh::{SkinnedMesh, MAX_INFLUENCES};
use signrt::skeleton::SkeletonError;
use signrt::{Avatar, Skeleton, Transform};

/// Share of the non-hand, non-face triangles kept by the first decimation pass.
pub const BODY_SHARE: f32 = 0.22;

/// Options for [`convert`]: the triangle budget, the colour scheme and where the face units are.
#[derive(Clone, Debug, PartialEq)]
pub struct AvatarOptions {
    /// Most triangles in the output mesh.
    pub max_triangles: usize,
    /// Hands, face, neck (sRGB, alpha 255).
    pub skin: [u8; 4],
    /// The suit: torso, arms, legs and feet, one dark plain colour (the convention for signers on
    /// screen: the hands stand out against it).
    pub suit: [u8; 4],
    /// Scalp (head vertices above a sloping hairline).
    pub hair: [u8; 4],
    /// Lips and brows, painted over the skin by masks from the face units.
    pub lips: [u8; 4],
    pub brows: [u8; 4],
    /// Front of the eyeballs, and the rest of them.
    pub iris: [u8; 4],
    pub eye_white: [u8; 4],
    pub tongue: [u8; 4],
    /// The Face Units folder (`*.target` per ARKit channel); default: `faceunits01` beside the
    /// MPFB2 folder.
    pub face_units: Option<PathBuf>,
    /// The upper arm's length (shoulder joint → elbow joint) as a share of the stature
    /// ([`UPPER_ARM_PER_STATURE`]); `None` keeps the source's.
    pub upper_arm_per_stature: Option<f32>,
}

impl Default for AvatarOptions {
    fn default() -> Self {
        AvatarOptions {
            max_triangles: 12_000,
            skin: [224, 172, 140, 255],
            suit: [36, 38, 44, 255],
            hair: [58, 40, 30, 255],
            lips: [178, 96, 92, 255],
            brows: [70, 50, 38, 255],
            iris: [50, 36, 28, 255],
            eye_white: [230, 228, 220, 255],
            tongue: [168, 82, 82, 255],
            face_units: None,
            upper_arm_per_stature: Some(UPPER_ARM_PER_STATURE),
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum AvatarError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: {source}")]
    Json {
        path: PathBuf,
        source: serde_json::Error,
    },
    #[error("{path}:{line}: {what}")]
    Obj {
        path: PathBuf,
        line: usize,
        what: String,
    },
    #[error("rig bone {bone:?}: {what}")]
    Rig { bone: String, what: String },
    #[error("weights: {0}")]
    Weights(String),
    #[error("skeleton: {0}")]
    Skeleton(#[from] SkeletonError),
    #[error("mesh: {0}")]
    Mesh(String),
}

/// What the conversion did, for the log and the tests.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConvertReport {
    /// Vertices and triangles of the `body` group after triangulation.
    pub source_vertices: usize,
    pub source_triangles: usize,
    pub vertices: usize,
    pub triangles: usize,
    /// Triangles with a hand or face vertex, before and after decimation.
    pub detail_triangles_before: usize,
    pub detail_triangles_after: usize,
    /// Vertices that had no weight and were bound to the nearest joint head.
    pub unweighted_vertices: usize,
    /// Vertices that had more than four influences (the smallest were dropped).
    pub truncated_influences: usize,
    /// meshopt's relative error of the final pass.
    pub simplify_error: f32,
    /// Face shapes stored (channels with at least one kept vertex moved), and their vertex
    /// offsets in all.
    pub face_shapes: usize,
    pub face_offsets: usize,
    /// The body's height (soles to the top of the head), and the upper arm's length (shoulder
    /// joint → elbow joint, both arms alike) in the source and in the avatar, metres.
    pub stature: f32,
    pub upper_arm_source: f32,
    pub upper_arm: f32,
}

#[derive(Deserialize)]
struct RigPoint {
    strategy: String,
    default_position: [f32; 3],
    #[serde(default)]
    vertex_indices: Vec<usize>,
    #[serde(default)]
    cube_name: Option<String>,
}

#[derive(Deserialize)]
struct RigBone {
    head: RigPoint,
    tail: RigPoint,
    parent: String,
    roll: f32,
}

#[derive(Deserialize)]
struct WeightsFile {
    weights: BTreeMap<String, Vec<(usize, f32)>>,
}

fn read(path: &Path) -> Result<String, AvatarError> {
    std::fs::read_to_string(path).map_err(|source| AvatarError::Io {
        path: path.to_owned(),
        source,
    })
}

fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, AvatarError> {
    serde_json::from_str(&read(path)?).map_err(|source| AvatarError::Json {
        path: path.to_owned(),
        source,
    })
}

/// The OBJ groups kept: the body, the two eyeballs (without them the eye sockets are holes), and
/// the tongue (an open mouth shows it, not the head's inside; `jawOpen` moves it). The teeth
/// helpers are left out: they show between closed lips and through the chin of an open jaw.
const KEPT_GROUPS: [&str; 4] = ["body", "helper-l-eye", "helper-r-eye", "helper-tongue"];

/// The OBJ's vertices (all groups) and the kept groups' faces (quads and triangles, 0-based
/// position indices; UVs are dropped), each with the index of its group in [`KEPT_GROUPS`].
struct Obj {
    vertices: Vec<Vec3>,
    faces: Vec<(usize, Vec<u32>)>,
}

fn parse_obj(path: &Path) -> Result<Obj, AvatarError> {
    let text = read(path)?;
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    let mut group = None;
    let err = |line: usize, what: String| AvatarError::Obj {
        path: path.to_owned(),
        line: line + 1,
        what,
    };
    for (ln, line) in text.lines().enumerate() {
        let mut it = line.split_ascii_whitespace();
        match it.next() {
            Some("v") => {
                let mut c = [0f32; 3];
                for v in &mut c {
                    *v = it
                        .next()
                        .and_then(|s| s.parse().ok())
                        .ok_or_else(|| err(ln, "bad vertex".into()))?;
                }
                vertices.push(Vec3::from(c));
            }
            Some("g") => {
                let name = it.next();
                group = KEPT_GROUPS.iter().position(|g| Some(*g) == name);
            }
            Some("f") if group.is_some() => {
                let face = it
                    .map(|t| {
                        t.split('/')
                            .next()
                            .and_then(|s| s.parse::<u32>().ok())
                            .filter(|&i| i >= 1)
                            .map(|i| i - 1)
                            .ok_or_else(|| err(ln, format!("bad face corner {t:?}")))
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                if face.len() < 3 {
                    return Err(err(ln, "face with fewer than 3 corners".into()));
                }
                if face.iter().any(|&i| i as usize >= vertices.len()) {
                    return Err(err(ln, "face refers to a later vertex".into()));
                }
                faces.push((group.unwrap_or(0), face));
            }
            _ => {}
        }
    }
    if !faces.iter().any(|f| f.0 == 0) {
        return Err(err(0, "no faces in group \"body\"".into()));
    }
    Ok(Obj { vertices, faces })
}

/// Blender's `vec_roll_to_mat3`: shortest arc from +Y to `dir` (with Blender's special case
/// near −Y), then `roll` about `dir`. Both in Blender's frame.
fn blender_bone_rotation(dir: Vec3, roll: f32) -> Quat {
    let arc = if 1.0 + dir.y > 6.1e-3 || dir.x * dir.x + dir.z * dir.z > 2.5e-4 * 2.5e-4 {
        Quat::from_rotation_arc(Vec3::Y, dir)
    } else {
        Quat::from_rotation_z(std::f32::consts::PI)
    };
    (Quat::from_axis_angle(dir, roll) * arc).normalize()
}

/// Blender (Z up, −Y forward) → runtime (Y up, +Z forward): (x, y, z) ↦ (x, z, −y).
fn blender_to_runtime() -> Quat {
    Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2)
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Part {
    Hand,
    Face,
    Neck,
    Torso,
    Legs,
    Feet,
    /// Eyeballs (iris or white by direction).
    EyeWhite,
    Tongue,
}

fn bone_part(name: &str) -> Part {
    let fingers = ["hand_", "thumb_", "index_", "middle_", "ring_", "pinky_"];
    if fingers.iter().any(|f| name.starts_with(f)) {
        Part::Hand
    } else if name == "head" {
        Part::Face
    } else if name == "neck_01" {
        Part::Neck
    } else if ["pelvis", "thigh_", "calf_"]
        .iter()
        .any(|f| name.starts_with(f))
    {
        Part::Legs
    } else if name.starts_with("foot_") || name.starts_with("ball_") {
        Part::Feet
    } else {
        Part::Torso
    }
}

/// Converts the MPFB2 directory (`base.obj`, `rig.game_engine.json`, `weights.game_engine.json`,
/// `basemesh_vertex_groups.json`) into an avatar.
pub fn convert(dir: &Path, options: &AvatarOptions) -> Result<Avatar, AvatarError> {
    convert_with_report(dir, options).map(|(a, _)| a)
}

/// [`convert`], also telling what it did. The stages run in order, each a function below: read
/// the sources, fix the frame, build the skeleton, build the full-resolution working mesh with
/// its normals, bind and smooth the skin weights, mark the body parts and cut the seams, paint,
/// quantise the weights, decimate, and put the vertices in fetch order with their face shapes.
pub fn convert_with_report(
    dir: &Path,
    options: &AvatarOptions,
) -> Result<(Avatar, ConvertReport), AvatarError> {
    let sources = Sources::read(dir)?;
    let mut report = ConvertReport::default();
    let frame = Frame::of(&sources.obj);
    let joints = build_skeleton(&sources, &frame, options, &mut report)?;

    let (mut w, remap) = working_mesh(&sources.obj, &frame);
    report.source_vertices = w.positions.len();
    report.source_triangles = w.indices.len() / 3;
    bind_skin_weights(
        &mut w,
        &sources.weights,
        &joints.index_of,
        &remap,
        &joints.source_heads,
        &mut report,
    )?;
    smooth_skin_weights(&mut w, &joints.skeleton);
    // The upper arms' mesh stretched along the bone with the skeleton (see `ArmLengthening`),
    // then the normals of the mesh in its new proportions.
    for l in &joints.lengthenings {
        l.stretch(&joints.skeleton, &mut w.positions, &w.influences);
    }
    smooth_normals(&mut w);

    assign_parts(&mut w, &joints.skeleton);
    let eyes = cut_seams(&mut w, &sources, &frame, &joints)?;
    let nv = w.positions.len();

    let units = read_face_units(&face_units_dir(dir, options))?;
    let offset_of = |channel: usize, v: usize| face_offset(&units, &w.source[v], channel);
    let (lips, brows) = face_masks(nv, &offset_of);
    let (colors, is_face_detail) = paint(&w, &eyes, &lips, &brows, options);

    let (skin_joints, skin_weights) = quantise_skin_weights(&mut w.influences, &mut report);
    let positions: Vec<[f32; 3]> = w.positions.iter().map(|p| p.to_array()).collect();
    let normals: Vec<[f32; 3]> = w.normals.iter().map(|n| n.to_array()).collect();
    let detail: Vec<bool> = (0..nv)
        .map(|v| {
            is_face_detail[v] || matches!(w.part[v], Part::Hand | Part::EyeWhite | Part::Tongue)
        })
        .collect();
    let indices = decimate(
        w.indices.clone(),
        &positions,
        &colors,
        &detail,
        options,
        &mut report,
    )?;

    // --- Vertex cache then fetch order: also drops the vertices no triangle uses.
    let indices = meshopt::optimize_vertex_cache(&indices, nv);
    let (order, slot) = fetch_order(&indices, nv)?;
    let pick = |v: &[[u8; 4]]| slot.iter().map(|&o| v[o]).collect::<Vec<_>>();
    let face = face_shapes(&slot, &offset_of);
    report.face_shapes = face.len();
    report.face_offsets = face.shapes.iter().map(|s| s.vertices.len()).sum();
    let mesh = SkinnedMesh {
        positions: slot.iter().map(|&o| positions[o]).collect(),
        normals: slot.iter().map(|&o| normals[o]).collect(),
        colors: pick(&colors),
        joints: pick(&skin_joints),
        weights: pick(&skin_weights),
        indices: indices.iter().map(|&i| order[i as usize] as u16).collect(),
        face,
    };
    report.vertices = mesh.vertex_count();
    report.triangles = mesh.triangle_count();
    Ok((
        Avatar {
            skeleton: joints.skeleton,
            inverse_bind: joints.inverse_bind,
            mesh,
        },
        report,
    ))
}

/// The four MPFB2 source files, parsed.
struct Sources {
    obj: Obj,
    rig: BTreeMap<String, RigBone>,
    weights: WeightsFile,
    /// The base mesh's vertex groups (`joint-*` cubes, `helper-*`), as inclusive index ranges.
    groups: BTreeMap<String, Vec<[usize; 2]>>,
}

impl Sources {
    /// Reads `base.obj`, `rig.game_engine.json`, `weights.game_engine.json` and
    /// `basemesh_vertex_groups.json` from `dir`.
    fn read(dir: &Path) -> Result<Sources, AvatarError> {
        let obj = parse_obj(&dir.join("base.obj"))?;
        let rig: BTreeMap<String, RigBone> = read_json(&dir.join("rig.game_engine.json"))?;
        let weights: WeightsFile = read_json(&dir.join("weights.game_engine.json"))?;
        let groups: BTreeMap<String, Vec<[usize; 2]>> =
            read_json(&dir.join("basemesh_vertex_groups.json"))?;
        Ok(Sources {
            obj,
            rig,
            weights,
            groups,
        })
    }
}

/// The runtime frame from the OBJ's: which OBJ vertices the kept groups use, and the floor the
/// soles stand on (OBJ decimetres).
struct Frame {
    /// `used[v]`: the kept group (index into KEPT_GROUPS) of the faces using vertex v.
    used: Vec<Option<usize>>,
    floor: f32,
}

impl Frame {
    /// Frame: decimetres → metres, soles at y = 0 (the lowest vertex of the body group).
    fn of(obj: &Obj) -> Frame {
        let mut used: Vec<Option<usize>> = vec![None; obj.vertices.len()];
        for (g, f) in &obj.faces {
            for &i in f {
                used[i as usize] = Some(*g);
            }
        }
        let floor = obj
            .vertices
            .iter()
            .zip(&used)
            .filter(|(_, u)| **u == Some(0))
            .map(|(v, _)| v.y)
            .fold(f32::MAX, f32::min);
        Frame { used, floor }
    }

    /// An OBJ point in the runtime frame (metres, soles at y = 0).
    fn to_metres(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.x, v.y - self.floor, v.z) * 0.1
    }
}

/// The skeleton and what the later stages need of it.
struct Joints<'r> {
    skeleton: Skeleton,
    inverse_bind: Vec<Transform>,
    /// Each joint's head (its rest position), in skeleton order.
    heads: Vec<Vec3>,
    /// The same as the source has them, before the upper arms are lengthened: the skin weights
    /// of unweighted vertices are bound by these, on the source mesh.
    source_heads: Vec<Vec3>,
    /// The upper arms' lengthening, for the mesh to follow once it is weighted.
    lengthenings: Vec<ArmLengthening>,
    /// Bone name → joint index.
    index_of: BTreeMap<&'r str, usize>,
}

impl Joints<'_> {
    /// A joint by name, or a typed error naming it.
    fn joint(&self, n: &str) -> Result<usize, AvatarError> {
        self.index_of
            .get(n)
            .copied()
            .ok_or_else(|| AvatarError::Rig {
                bone: n.into(),
                what: "missing".into(),
            })
    }
}

/// Joints: parents first (depth first from the roots, children by name), each placed from the
/// OBJ's vertices ([`joint_position`]) and oriented as Blender builds its bones; the local rest
/// transforms, the skeleton and its inverse bind pose.
fn build_skeleton<'r>(
    sources: &'r Sources,
    frame: &Frame,
    options: &AvatarOptions,
    report: &mut ConvertReport,
) -> Result<Joints<'r>, AvatarError> {
    let rig = &sources.rig;
    let b2r = blender_to_runtime();
    let mut order: Vec<&str> = Vec::new();
    let mut stack: Vec<&str> = rig
        .iter()
        .filter(|(_, b)| b.parent.is_empty())
        .map(|(n, _)| n.as_str())
        .rev()
        .collect();
    while let Some(n) = stack.pop() {
        order.push(n);
        stack.extend(
            rig.iter()
                .filter(|(_, b)| b.parent == n)
                .map(|(c, _)| c.as_str())
                .rev(),
        );
    }
    if order.len() != rig.len() {
        let lost = rig.keys().find(|k| !order.contains(&k.as_str()));
        return Err(AvatarError::Rig {
            bone: lost.cloned().unwrap_or_default(),
            what: "parent missing or cyclic".into(),
        });
    }
    let index_of: BTreeMap<&str, usize> = order.iter().enumerate().map(|(i, n)| (*n, i)).collect();

    let point = |bone: &str, p: &RigPoint| joint_position(bone, p, sources, frame);
    // --- Proportions: each upper arm lengthened to its anthropometric share of the stature
    // (see `ArmLengthening`); the elbow joint and every joint below it move along the bone.
    let stature = sources
        .obj
        .vertices
        .iter()
        .zip(&frame.used)
        .filter(|(_, u)| **u == Some(0))
        .map(|(v, _)| frame.to_metres(*v).y)
        .fold(0.0, f32::max);
    report.stature = stature;
    let mut lengthenings = Vec::new();
    for side in ["l", "r"] {
        let bone = |n: String| {
            rig.get(&n).map(|b| (n.clone(), b)).ok_or(AvatarError::Rig {
                bone: n,
                what: "missing".into(),
            })
        };
        let (upper_name, upper) = bone(format!("upperarm_{side}"))?;
        let (lower_name, lower) = bone(format!("lowerarm_{side}"))?;
        let shoulder = point(&upper_name, &upper.head)?;
        let elbow = point(&lower_name, &lower.head)?;
        let length = shoulder.distance(elbow);
        report.upper_arm_source = length;
        let target = options
            .upper_arm_per_stature
            .map_or(length, |r| r * stature);
        report.upper_arm = target;
        lengthenings.push(ArmLengthening {
            upperarm: index_of[upper_name.as_str()],
            lowerarm: index_of[lower_name.as_str()],
            shoulder,
            dir: (elbow - shoulder) / length,
            length,
            delta: target - length,
        });
    }
    let mut names = Vec::new();
    let mut parents: Vec<Option<usize>> = Vec::new();
    let mut world = Vec::new();
    let mut heads = Vec::new();
    let mut source_heads = Vec::new();
    for &name in &order {
        let b = &rig[name];
        let j = index_of[name];
        let parent = (!b.parent.is_empty()).then(|| index_of[b.parent.as_str()]);
        let (mut head, mut tail) = (point(name, &b.head)?, point(name, &b.tail)?);
        source_heads.push(head);
        for l in &lengthenings {
            // Parents come first, so this bone's ancestors are in `parents` already.
            let below =
                std::iter::successors(Some(j), |&k| if k == j { parent } else { parents[k] })
                    .any(|k| k == l.lowerarm);
            if below {
                head += l.dir * l.delta;
            }
            if below || j == l.upperarm {
                tail += l.dir * l.delta;
            }
        }
        let dir_rt = (tail - head).normalize_or_zero();
        if dir_rt == Vec3::ZERO {
            return Err(AvatarError::Rig {
                bone: name.into(),
                what: "head and tail coincide".into(),
            });
        }
        let rot = (b2r * blender_bone_rotation(b2r.inverse() * dir_rt, b.roll)).normalize();
        world.push(Transform {
            rotation: rot,
            translation: head,
        });
        heads.push(head);
        names.push(name.to_owned());
        parents.push(parent);
    }
    let local: Vec<Transform> = world
        .iter()
        .zip(&parents)
        .map(|(w, p)| match p {
            Some(p) => {
                let mut t = world[*p].inverse().mul(w);
                t.rotation = t.rotation.normalize();
                t
            }
            None => *w,
        })
        .collect();
    let skeleton = Skeleton::new(names, parents, local)?;
    let mut fk = vec![Transform::IDENTITY; skeleton.len()];
    skeleton.rest_world(&mut fk);
    let inverse_bind: Vec<Transform> = fk.iter().map(Transform::inverse).collect();
    Ok(Joints {
        skeleton,
        inverse_bind,
        heads,
        source_heads,
        lengthenings,
        index_of,
    })
}

/// A bone's head or tail in the runtime frame: the mean of the OBJ vertices the rig lists
/// (MEAN) or of a `joint-*` cube's (CUBE); failing that, the rig's Blender-frame default
/// position carried over.
fn joint_position(
    bone: &str,
    p: &RigPoint,
    sources: &Sources,
    frame: &Frame,
) -> Result<Vec3, AvatarError> {
    let (obj, groups, floor) = (&sources.obj, &sources.groups, frame.floor);
    let to_metres = |v: Vec3| frame.to_metres(v);
    let mean = |ix: &[usize]| -> Option<Vec3> {
        if ix.is_empty() || ix.iter().any(|&i| i >= obj.vertices.len()) {
            return None;
        }
        Some(ix.iter().map(|&i| obj.vertices[i]).sum::<Vec3>() / ix.len() as f32)
    };
    let found = match p.strategy.as_str() {
        "MEAN" => mean(&p.vertex_indices),
        "CUBE" => p
            .cube_name
            .as_ref()
            .and_then(|c| groups.get(c))
            .and_then(|r| {
                let ix: Vec<usize> = r.iter().flat_map(|&[a, b]| a..=b).collect();
                mean(&ix)
            }),
        _ => None,
    };
    let v = match found {
        Some(v) => to_metres(v),
        None => {
            let d = Vec3::from(p.default_position);
            let r = Vec3::new(d.x, d.z, -d.y) - Vec3::new(0.0, floor * 0.1, 0.0);
            if !r.is_finite() {
                return Err(AvatarError::Rig {
                    bone: bone.into(),
                    what: "no usable position".into(),
                });
            }
            r
        }
    };
    Ok(v)
}

/// Vertices of the kept groups, compacted in OBJ order; triangles (quads split a-b-c, a-c-d).
/// Each vertex remembers the OBJ vertices it stands for (one, or two after a cut). Returns the
/// working mesh (positions, groups, sources and indices set) and the OBJ → working vertex map
/// (`u32::MAX` for dropped vertices).
fn working_mesh(obj: &Obj, frame: &Frame) -> (Work, Vec<u32>) {
    let (used, to_metres) = (&frame.used, |v: Vec3| frame.to_metres(v));
    let mut remap = vec![u32::MAX; obj.vertices.len()];
    let mut w = Work::default();
    for (i, v) in obj.vertices.iter().enumerate() {
        if let Some(g) = used[i] {
            remap[i] = w.positions.len() as u32;
            w.positions.push(to_metres(*v));
            w.group.push(g);
            w.source.push(vec![(i as u32, 1.0)]);
        }
    }
    for (_, f) in &obj.faces {
        for k in 1..f.len() - 1 {
            w.indices
                .extend([f[0], f[k], f[k + 1]].map(|i| remap[i as usize]));
        }
    }
    (w, remap)
}

/// Smooth normals on the full-resolution mesh (area weighted, seams ignored): computed before
/// the decimation so the simplified mesh keeps the full mesh's shading.
fn smooth_normals(w: &mut Work) {
    let nv0 = w.positions.len();
    let mut normals = vec![Vec3::ZERO; nv0];
    for t in w.indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| w.positions[i as usize]);
        let n = (b - a).cross(c - a);
        for &i in t {
            normals[i as usize] += n;
        }
    }
    w.normals = normals.iter().map(|n| n.normalize_or(Vec3::Y)).collect();
}

/// Skin weights (all influences, as floats, until quantisation) from the weights file, each
/// vertex's normalised to sum 1; a vertex with none is bound to the nearest joint head (counted
/// in the report).
fn bind_skin_weights(
    w: &mut Work,
    weights: &WeightsFile,
    index_of: &BTreeMap<&str, usize>,
    remap: &[u32],
    heads: &[Vec3],
    report: &mut ConvertReport,
) -> Result<(), AvatarError> {
    let nv0 = w.positions.len();
    w.influences = vec![Vec::new(); nv0];
    for (bone, list) in &weights.weights {
        let j = *index_of
            .get(bone.as_str())
            .ok_or_else(|| AvatarError::Weights(format!("bone {bone:?} is not in the rig")))?;
        for &(vi, wt) in list {
            if vi < remap.len() && remap[vi] != u32::MAX && wt > 0.0 && wt.is_finite() {
                w.influences[remap[vi] as usize].push((j, wt));
            }
        }
    }
    for (v, inf) in w.influences.iter_mut().enumerate() {
        if inf.is_empty() {
            report.unweighted_vertices += 1;
            let p = w.positions[v];
            let nearest = (0..heads.len())
                .min_by(|&a, &b| {
                    p.distance_squared(heads[a])
                        .total_cmp(&p.distance_squared(heads[b]))
                })
                .unwrap_or(0);
            inf.push((nearest, 1.0));
        }
        let sum: f32 = inf.iter().map(|x| x.1).sum();
        for x in inf.iter_mut() {
            x.1 /= sum;
        }
    }
    Ok(())
}

/// Smooths the painted weights where they change from one bone to the next within millimetres:
/// the shoulders and elbows ([`WEIGHT_SMOOTHING_PASSES`]), the thumb's web
/// ([`THUMB_SMOOTHING_PASSES`]) and the wrist ([`WRIST_SMOOTHING_PASSES`]).
fn smooth_skin_weights(w: &mut Work, skeleton: &Skeleton) {
    let name = |j: usize| skeleton.name(j);
    let joints = skeleton.len();
    // A vertex touched by a bone named `touched` and weighted to bones named `only` alone.
    let between = |inf: &[(usize, f32)], touched: &str, only: &[&str]| {
        inf.iter().any(|&(j, _)| name(j).starts_with(touched))
            && inf
                .iter()
                .all(|&(j, _)| only.iter().any(|o| name(j).starts_with(o)))
    };
    // Shoulders and elbows: the painted weights change from one bone to the next within a few
    // millimetres at the armpit and the elbow crease, so a raised arm stretched those edges up
    // to 6× (see `skin_quality.rs`). Smoothing the weights there spreads the change out.
    let arm_joint = |j: usize| {
        [
            "clavicle_",
            "upperarm_",
            "lowerarm_",
            "spine_02",
            "spine_03",
        ]
        .iter()
        .any(|p| name(j).starts_with(p))
    };
    smooth_band(w, joints, WEIGHT_SMOOTHING_PASSES, |inf| {
        inf.iter().any(|&(j, _)| arm_joint(j))
            && inf.iter().all(|&(j, _)| bone_part(name(j)) != Part::Hand)
    });
    // The thumb's web: the change from the palm to the thumb's first two bones.
    smooth_band(w, joints, THUMB_SMOOTHING_PASSES, |inf| {
        between(inf, "thumb_0", &["hand_", "thumb_01", "thumb_02"])
    });
    // The wrist: the painted weights pass from the forearm to the hand within a centimetre, so
    // a bent wrist stretched the edges there most of all (`hand_r` led the stretched edges);
    // spreading the change over the wrist's band took the default archive's stretch p99 from
    // 0.4115 to 0.4065 and its inverted triangles from 222 to 217 (4 passes: 0.4075; 12: no better).
    smooth_band(w, joints, WRIST_SMOOTHING_PASSES, |inf| {
        between(inf, "hand_", &["hand_", "lowerarm_"])
    });
}

/// [`smooth_weights`] over the vertices whose influences `band` selects.
fn smooth_band(w: &mut Work, joints: usize, passes: usize, band: impl Fn(&[(usize, f32)]) -> bool) {
    let selected: Vec<bool> = w.influences.iter().map(|inf| band(inf)).collect();
    smooth_weights(&mut w.influences, &w.indices, &selected, joints, passes);
}

/// The joint of the largest influence (the lower index among equals).
fn dominant(inf: &[(usize, f32)]) -> usize {
    inf.iter()
        .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
        .map_or(0, |x| x.0)
}

/// Body parts by dominant bone (the eyeballs and the tongue by their group), and no vertex on
/// any side of a cut yet.
fn assign_parts(w: &mut Work, skeleton: &Skeleton) {
    let nv0 = w.positions.len();
    let joint_name = |j: usize| skeleton.name(j);
    w.part = (0..nv0)
        .map(|v| match KEPT_GROUPS[w.group[v]] {
            "body" => bone_part(joint_name(dominant(&w.influences[v]))),
            "helper-tongue" => Part::Tongue,
            _ => Part::EyeWhite,
        })
        .collect();
    w.sides = vec![[None; CUTS]; nv0];
}

/// The eyeballs' centres (left, right) and their midpoint, runtime frame.
struct Eyes {
    centres: Vec<Vec3>,
    mid: Vec3,
}

/// The three named regions' planes: cuts the neckline, a cuff across each forearm and the
/// hairline into the working mesh ([`Work::cut`]) so each colour boundary is a straight seam.
/// Returns the eyes, which place the hairline and paint the eyeballs.
fn cut_seams(
    w: &mut Work,
    sources: &Sources,
    frame: &Frame,
    joints: &Joints,
) -> Result<Eyes, AvatarError> {
    let (obj, groups, heads) = (&sources.obj, &sources.groups, &joints.heads);
    let to_metres = |v: Vec3| frame.to_metres(v);
    let eye_centres: Vec<Vec3> = ["helper-l-eye", "helper-r-eye"]
        .iter()
        .filter_map(|g| groups.get(*g))
        .map(|r| {
            let ix: Vec<usize> = r.iter().flat_map(|&[a, b]| a..=b).collect();
            ix.iter()
                .filter(|&&i| i < obj.vertices.len())
                .map(|&i| to_metres(obj.vertices[i]))
                .sum::<Vec3>()
                / ix.len().max(1) as f32
        })
        .collect();
    if eye_centres.len() != 2 {
        return Err(AvatarError::Mesh("eye helper groups missing".into()));
    }
    let eye_mid = (eye_centres[0] + eye_centres[1]) * 0.5;
    let joint = |n: &str| joints.joint(n);
    let in_body = |w: &Work, v: usize| w.group[v] == 0;
    let dominant_in =
        |w: &Work, v: usize, bones: &[usize]| bones.contains(&dominant(&w.influences[v]));
    // Neckline: a plane just above the neck's base joint, lower in front (a crew neck).
    let neck = heads[joint("neck_01")?];
    let neck_bones = [
        "head",
        "neck_01",
        "spine_03",
        "spine_02",
        "clavicle_l",
        "clavicle_r",
    ]
    .map(&joint)
    .into_iter()
    .collect::<Result<Vec<_>, _>>()?;
    w.cut(
        CUT_NECK,
        |w, v| in_body(w, v) && dominant_in(w, v, &neck_bones),
        Vec3::new(0.0, 1.0, NECKLINE_TILT).normalize(),
        neck + Vec3::new(0.0, NECKLINE_ABOVE_NECK, 0.0),
    );
    // Cuffs: planes across each forearm, CUFF_ABOVE_WRIST up from the wrist joint.
    for side in ["l", "r"] {
        let (lower, hand) = (
            joint(&format!("lowerarm_{side}"))?,
            joint(&format!("hand_{side}"))?,
        );
        let dir = (heads[hand] - heads[lower]).normalize();
        let bones = [lower, hand];
        w.cut(
            CUT_CUFF,
            |w, v| in_body(w, v) && dominant_in(w, v, &bones),
            dir,
            heads[hand] - dir * CUFF_ABOVE_WRIST,
        );
    }
    // Hairline: through the eyes' centre line, HAIRLINE_FRONT above it at the eyes and sloping
    // down towards the back (MakeHuman's hair helper is a long-hair shell, no use for a scalp).
    let head_bones = [joint("head")?, joint("neck_01")?];
    w.cut(
        CUT_HAIR,
        |w, v| in_body(w, v) && dominant_in(w, v, &head_bones),
        Vec3::new(0.0, 1.0, -HAIRLINE_SLOPE).normalize(),
        eye_mid + Vec3::new(0.0, HAIRLINE_FRONT, 0.0),
    );
    Ok(Eyes {
        centres: eye_centres,
        mid: eye_mid,
    })
}

/// A working vertex's face-unit offset at weight 1 on `channel` (metres): the weighted sum of
/// the offsets of the OBJ vertices it stands for (`source`).
fn face_offset(units: &[BTreeMap<u32, Vec3>], source: &[(u32, f32)], channel: usize) -> Vec3 {
    source
        .iter()
        .filter_map(|&(o, t)| units[channel].get(&o).map(|d| *d * t))
        .sum()
}

/// The lip and brow masks (0 to 1 per vertex): how far `mouthRollUpper/Lower` and
/// `browDownLeft/Right` move each vertex, relative to the most they move any, which paint the
/// lips and brows over the skin.
fn face_masks(nv: usize, offset_of: &impl Fn(usize, usize) -> Vec3) -> (Vec<f32>, Vec<f32>) {
    let channel = |n: &str| signrt::face::face_channel(n).expect("a face channel name");
    let magnitude = |names: &[&str], v: usize| -> f32 {
        names
            .iter()
            .map(|n| offset_of(channel(n), v).length())
            .fold(0.0, f32::max)
    };
    let region = |names: &[&str]| -> Vec<f32> {
        let m: Vec<f32> = (0..nv).map(|v| magnitude(names, v)).collect();
        let max = m.iter().copied().fold(1e-9, f32::max);
        m.iter().map(|x| x / max).collect()
    };
    let lips = region(&["mouthRollUpper", "mouthRollLower"]);
    let brows = region(&["browDownLeft", "browDownRight"]);
    (lips, brows)
}

/// Colours: each vertex's by its part and its sides of the cuts (skin, suit, hair, iris, eye
/// white, tongue), lips and brows mixed over the skin by their masks; and which vertices are
/// the face's detail for the decimation (the head's skin below the hairline, less than
/// [`FACE_DEPTH`] behind the eyes).
fn paint(
    w: &Work,
    eyes: &Eyes,
    lips: &[f32],
    brows: &[f32],
    options: &AvatarOptions,
) -> (Vec<[u8; 4]>, Vec<bool>) {
    let nv = w.positions.len();
    let (eye_centres, eye_mid) = (&eyes.centres, eyes.mid);
    let skin = |v: usize| match w.part[v] {
        Part::Hand | Part::Face | Part::Neck => true,
        Part::Torso | Part::Legs | Part::Feet => false,
        _ => false,
    };
    let mut is_face_detail = vec![false; nv];
    let colors: Vec<[u8; 4]> = (0..nv)
        .map(|v| {
            let pos = w.positions[v];
            match w.part[v] {
                Part::Tongue => return options.tongue,
                Part::EyeWhite => {
                    let c = if pos.distance_squared(eye_centres[0])
                        < pos.distance_squared(eye_centres[1])
                    {
                        eye_centres[0]
                    } else {
                        eye_centres[1]
                    };
                    return if (pos - c).normalize_or_zero().z > IRIS_COS {
                        options.iris
                    } else {
                        options.eye_white
                    };
                }
                _ => {}
            }
            let [neck_side, cuff_side, hair_side] = w.sides[v];
            let mut is_skin = skin(v);
            if let Some(above) = neck_side {
                is_skin = above;
            }
            if let Some(hand_side) = cuff_side {
                is_skin = hand_side;
            }
            if !is_skin {
                return options.suit;
            }
            if hair_side == Some(true) {
                return options.hair;
            }
            if w.part[v] == Part::Face && pos.z > eye_mid.z - FACE_DEPTH {
                is_face_detail[v] = true;
            }
            let lip = smoothstep(LIP_MASK.0, LIP_MASK.1, lips[v]);
            let brow =
                smoothstep(BROW_MASK.0, BROW_MASK.1, brows[v]) * (pos.y > eye_mid.y) as u8 as f32;
            let mix = |a: [u8; 4], b: [u8; 4], t: f32| {
                [0, 1, 2, 3].map(|k| (a[k] as f32 + (b[k] as f32 - a[k] as f32) * t).round() as u8)
            };
            mix(mix(options.skin, options.lips, lip), options.brows, brow)
        })
        .collect();
    (colors, is_face_detail)
}

/// Skin weights: ≤ 4 largest, renormalised, u8 summing to 255 ([`quantize_weights`]); the
/// joints and weights per vertex. Vertices that lost influences are counted in the report.
fn quantise_skin_weights(
    influences: &mut [Vec<(usize, f32)>],
    report: &mut ConvertReport,
) -> (Vec<[u8; 4]>, Vec<[u8; 4]>) {
    let nv = influences.len();
    let mut joints = Vec::with_capacity(nv);
    let mut skin_weights = Vec::with_capacity(nv);
    for inf in influences.iter_mut() {
        inf.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        inf.retain(|x| x.1 > 1e-4);
        if inf.len() > MAX_INFLUENCES {
            report.truncated_influences += 1;
            inf.truncate(MAX_INFLUENCES);
        }
        let (j, q) = quantize_weights(inf);
        joints.push(j);
        skin_weights.push(q);
    }
    (joints, skin_weights)
}

/// Decimation (see the module docs): the body without the `detail` vertices down to
/// [`BODY_SHARE`], then the whole mesh with them as priority down to the budget. Returns the
/// triangles; fills the report's detail counts and meshopt's error.
fn decimate(
    indices: Vec<u32>,
    positions: &[[f32; 3]],
    colors: &[[u8; 4]],
    detail: &[bool],
    options: &AvatarOptions,
    report: &mut ConvertReport,
) -> Result<Vec<u32>, AvatarError> {
    let count_detail = |ix: &[u32]| {
        ix.chunks_exact(3)
            .filter(|t| t.iter().any(|&i| detail[i as usize]))
            .count()
    };
    report.detail_triangles_before = count_detail(&indices);
    // Colours as simplifier attributes keep the part boundaries (cuffs, neckline) crisp.
    let color_attr: Vec<f32> = colors
        .iter()
        .flat_map(|c| [c[0], c[1], c[2]].map(|v| v as f32 / 255.0))
        .collect();
    let locks: Vec<SimplifyVertex> = detail
        .iter()
        .map(|&d| {
            if d {
                SimplifyVertex::Lock
            } else {
                SimplifyVertex::None
            }
        })
        .collect();
    let rest_tris = report.source_triangles - report.detail_triangles_before;
    let pass1_target =
        report.detail_triangles_before + (rest_tris as f32 * BODY_SHARE).round() as usize;
    let mut indices = if pass1_target < report.source_triangles {
        meshopt::simplify_with_attributes_and_locks_decoder(
            &indices,
            positions,
            &color_attr,
            &[COLOR_WEIGHT; 3],
            12,
            &locks,
            pass1_target * 3,
            1.0,
            SimplifyOptions::None,
            None,
        )
    } else {
        indices
    };
    let priority: Vec<SimplifyVertex> = detail
        .iter()
        .map(|&d| {
            if d {
                SimplifyVertex::Priority
            } else {
                SimplifyVertex::None
            }
        })
        .collect();
    let mut error = 0.0;
    if indices.len() / 3 > options.max_triangles {
        indices = meshopt::simplify_with_attributes_and_locks_decoder(
            &indices,
            positions,
            &color_attr,
            &[COLOR_WEIGHT; 3],
            12,
            &priority,
            options.max_triangles * 3,
            1.0,
            SimplifyOptions::None,
            Some(&mut error),
        );
    }
    if indices.len() / 3 > options.max_triangles {
        return Err(AvatarError::Mesh(format!(
            "could not simplify below {} triangles ({} left)",
            options.max_triangles,
            indices.len() / 3
        )));
    }
    report.simplify_error = error;
    report.detail_triangles_after = count_detail(&indices);
    Ok(indices)
}

/// Vertices in order of first use (what meshopt_optimizeVertexFetch does; the crate's remap
/// wrapper truncates its table, so it is done here): `order[old]` is the new index (`u32::MAX`
/// for a vertex no triangle uses), `slot[new]` the old one.
fn fetch_order(indices: &[u32], nv: usize) -> Result<(Vec<u32>, Vec<usize>), AvatarError> {
    let mut order = vec![u32::MAX; nv];
    let mut kept = 0usize;
    for &i in indices {
        if order[i as usize] == u32::MAX {
            order[i as usize] = kept as u32;
            kept += 1;
        }
    }
    if kept > signrt::avatar::MAX_VERTICES {
        return Err(AvatarError::Mesh(format!(
            "{kept} vertices do not fit u16 indices"
        )));
    }
    let mut slot = vec![usize::MAX; kept];
    for (old, &new) in order.iter().enumerate() {
        if new != u32::MAX {
            slot[new as usize] = old;
        }
    }
    Ok((order, slot))
}

/// Face shapes over the kept vertices (`slot[new]` = working vertex), each vertex's offset from
/// the OBJ vertices it stands for; offsets under FACE_MIN_OFFSET are dropped (invisible, and
/// they cost bytes).
fn face_shapes(slot: &[usize], offset_of: &impl Fn(usize, usize) -> Vec3) -> FaceShapes {
    FaceShapes {
        shapes: (0..FACE_CHANNELS)
            .filter_map(|c| {
                let (mut vertices, mut offsets) = (Vec::new(), Vec::new());
                for (new, &old) in slot.iter().enumerate() {
                    let d = offset_of(c, old);
                    if d.length() >= FACE_MIN_OFFSET {
                        vertices.push(new as u16);
                        offsets.push(d.to_array());
                    }
                }
                (!vertices.is_empty()).then_some(FaceShape {
                    channel: c as u8,
                    vertices,
                    offsets,
                })
            })
            .collect(),
    }
}

/// The upper arm's length as a share of the stature: Drillis & Contini's segment table
/// (R. Drillis, R. Contini, "Body segment parameters", Technical Report 1166-03, New York
/// University, 1966; Winter, "Biomechanics and Motor Control of Human Movement", fig. 4.1:
/// shoulder joint to elbow joint 0.186 H). MPFB2's base body has 0.137 H (0.228 m of 1.666 m),
/// so a hanging elbow stopped at the lowest ribs, 0.68 shoulder widths below the shoulder where
/// real signers' hang 0.99 below (MediaPipe landmarks of `../shared/data/pose`). Its other arm
/// segments are the table's within 7 %: the forearm 0.136 H (table 0.146 H; with the upper arm
/// lengthened the hanging wrist is at 0.483 H and the fingertips at 0.377 H, the table's 0.485 H
/// and 0.377 H), the hand (wrist joint to the middle fingertip) 0.106 H (0.108 H); the shoulder
/// joints 0.335 m apart inside a 0.41-0.45 m wide shoulder girdle (the table's biacromial
/// breadth, 0.259 H, is 0.431 m). Those are kept.
pub const UPPER_ARM_PER_STATURE: f32 = 0.186;

/// One upper arm lengthened by `delta` metres: the elbow joint and every joint below it move
/// along `dir` (shoulder → elbow), and the mesh follows, stretched along the bone.
#[derive(Clone, Copy, Debug)]
struct ArmLengthening {
    upperarm: usize,
    lowerarm: usize,
    /// The shoulder joint and the unit direction to the elbow joint, as the source has them.
    shoulder: Vec3,
    dir: Vec3,
    /// The source's upper-arm length, metres.
    length: f32,
    delta: f32,
}

impl ArmLengthening {
    /// How far along the lengthening a vertex moves (0: not at all, 1: with the elbow), from
    /// its skin weights: a bone below the elbow carries it whole; the upper and the lower arm
    /// carry it by the vertex's projection on the upper arm's bone (0 at the shoulder joint, 1
    /// at the elbow's), so the sleeve stretches evenly from the shoulder to the elbow, and the
    /// armpit and the elbow's crease, where the weights pass from one bone to the next, move
    /// by the same rule as the rest; other bones (the clavicle, the spine) do not move it.
    fn share(&self, skeleton: &Skeleton, p: Vec3, influences: &[(usize, f32)]) -> f32 {
        let along = ((p - self.shoulder).dot(self.dir) / self.length).clamp(0.0, 1.0);
        influences
            .iter()
            .map(|&(j, weight)| {
                let carried = if j == self.upperarm || j == self.lowerarm {
                    along
                } else if skeleton.is_descendant(j, self.lowerarm) {
                    1.0
                } else {
                    0.0
                };
                weight * carried
            })
            .sum()
    }

    /// Moves every vertex by its [`ArmLengthening::share`] of the lengthening.
    fn stretch(
        &self,
        skeleton: &Skeleton,
        positions: &mut [Vec3],
        influences: &[Vec<(usize, f32)>],
    ) {
        if self.delta == 0.0 {
            return;
        }
        for (p, inf) in positions.iter_mut().zip(influences) {
            *p += self.dir * (self.delta * self.share(skeleton, *p, inf));
        }
    }
}

/// The working mesh of the conversion, before decimation: full resolution, one entry per vertex
/// in every vector.
#[derive(Default)]
struct Work {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    /// Influences (joint, weight), summing to 1.
    influences: Vec<Vec<(usize, f32)>>,
    /// OBJ vertices this vertex stands for, with weights (two for a vertex made by a cut).
    source: Vec<Vec<(u32, f32)>>,
    /// Index into KEPT_GROUPS.
    group: Vec<usize>,
    part: Vec<Part>,
    /// Per cut ([`CUT_NECK`], [`CUT_CUFF`], [`CUT_HAIR`]): the vertex's side, for vertices of
    /// the cut's region.
    sides: Vec<[Option<bool>; CUTS]>,
    indices: Vec<u32>,
}

const CUTS: usize = 3;
const CUT_NECK: usize = 0;
const CUT_CUFF: usize = 1;
const CUT_HAIR: usize = 2;

impl Work {
    /// A new vertex at `t` from `a` to `b` (attributes interpolated, influences and sources
    /// merged), on `side` of cut `k`.
    fn push_between(&mut self, a: usize, b: usize, t: f32, k: usize, side: bool) -> u32 {
        let lerp = |x: Vec3, y: Vec3| x + (y - x) * t;
        self.positions
            .push(lerp(self.positions[a], self.positions[b]));
        self.normals
            .push(lerp(self.normals[a], self.normals[b]).normalize_or(self.normals[a]));
        let mut inf: Vec<(usize, f32)> = Vec::new();
        for (list, f) in [(&self.influences[a], 1.0 - t), (&self.influences[b], t)] {
            for &(j, w) in list {
                match inf.iter_mut().find(|x| x.0 == j) {
                    Some(x) => x.1 += w * f,
                    None => inf.push((j, w * f)),
                }
            }
        }
        self.influences.push(inf);
        let mut src: Vec<(u32, f32)> = Vec::new();
        for (list, f) in [(&self.source[a], 1.0 - t), (&self.source[b], t)] {
            src.extend(list.iter().map(|&(o, w)| (o, w * f)));
        }
        self.source.push(src);
        // The other attributes follow the endpoint on the same side.
        let near = if self.sides[a][k] == Some(side) { a } else { b };
        self.group.push(self.group[near]);
        self.part.push(self.part[near]);
        let mut sides = self.sides[near];
        sides[k] = Some(side);
        self.sides.push(sides);
        (self.positions.len() - 1) as u32
    }

    /// Cut every triangle of the region (all three vertices in it) that the plane through
    /// `point` with normal `normal` crosses, along the plane: the new vertices on the crossed
    /// edges come in pairs, one for each side, so the two sides meet in a seam that follows the
    /// plane exactly (and that the simplifier keeps as a seam). Region vertices get their side
    /// in `sides[k]` (true: the side `normal` points to).
    fn cut(&mut self, k: usize, region: impl Fn(&Work, usize) -> bool, normal: Vec3, point: Vec3) {
        let n0 = self.positions.len();
        let inside: Vec<bool> = (0..n0).map(|v| region(self, v)).collect();
        let dist: Vec<f32> = (0..n0)
            .map(|v| {
                let d = normal.dot(self.positions[v] - point);
                // Nothing exactly on the plane: no zero-area pieces.
                if d.abs() < 1e-6 {
                    1e-6
                } else {
                    d
                }
            })
            .collect();
        for v in 0..n0 {
            if inside[v] {
                self.sides[v][k] = Some(dist[v] > 0.0);
            }
        }
        let mut at_edge: BTreeMap<(u32, u32), (u32, u32)> = BTreeMap::new();
        let old = std::mem::take(&mut self.indices);
        let mut out = Vec::with_capacity(old.len() + 64);
        for t in old.chunks_exact(3) {
            let tri = [t[0], t[1], t[2]];
            let pos = tri.map(|v| dist[v as usize] > 0.0);
            if !tri.iter().all(|&v| inside[v as usize]) || pos[0] == pos[1] && pos[1] == pos[2] {
                out.extend(tri);
                continue;
            }
            // Rotate so that the lone vertex (on its own side) comes first.
            let lone = (0..3)
                .find(|&i| pos[i] != pos[(i + 1) % 3] && pos[i] != pos[(i + 2) % 3])
                .unwrap_or(0);
            let [l, m, n] = [tri[lone], tri[(lone + 1) % 3], tri[(lone + 2) % 3]];
            let mut split = |a: u32, b: u32, w: &mut Work| -> (u32, u32) {
                let key = (a.min(b), a.max(b));
                if let Some(&(p, q)) = at_edge.get(&key) {
                    return (p, q);
                }
                let (da, db) = (dist[a as usize], dist[b as usize]);
                let t = da / (da - db);
                let (a, b) = (a as usize, b as usize);
                let plus = w.push_between(a, b, t, k, true);
                let minus = w.push_between(a, b, t, k, false);
                at_edge.insert(key, (plus, minus));
                (plus, minus)
            };
            let lone_side = dist[l as usize] > 0.0;
            let pick = |pm: (u32, u32), side: bool| if side { pm.0 } else { pm.1 };
            let lm = split(l, m, self);
            let nl = split(n, l, self);
            out.extend([l, pick(lm, lone_side), pick(nl, lone_side)]);
            out.extend([pick(lm, !lone_side), m, n]);
            out.extend([pick(lm, !lone_side), n, pick(nl, !lone_side)]);
        }
        self.indices = out;
    }
}

/// Laplacian smoothing of the skin weights of the `selected` vertices over the mesh's edges:
/// each pass replaces a vertex's weights by the mean of its own and its neighbours' (neighbours
/// outside the selection are read, never changed). Weights stay normalised.
fn smooth_weights(
    influences: &mut [Vec<(usize, f32)>],
    indices: &[u32],
    selected: &[bool],
    joints: usize,
    passes: usize,
) {
    let nv = influences.len();
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); nv];
    for t in indices.chunks_exact(3) {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            neighbours[a as usize].push(b);
            neighbours[b as usize].push(a);
        }
    }
    for n in &mut neighbours {
        n.sort_unstable();
        n.dedup();
    }
    let mut dense: Vec<Vec<f32>> = influences
        .iter()
        .map(|inf| {
            let mut d = vec![0.0; joints];
            for &(j, w) in inf {
                d[j] += w;
            }
            d
        })
        .collect();
    for _ in 0..passes {
        let next: Vec<Option<Vec<f32>>> = (0..nv)
            .map(|v| {
                if !selected[v] || neighbours[v].is_empty() {
                    return None;
                }
                let mut acc = dense[v].clone();
                let k = neighbours[v].len() as f32;
                for &u in &neighbours[v] {
                    for (a, b) in acc.iter_mut().zip(&dense[u as usize]) {
                        *a += b / k;
                    }
                }
                let sum: f32 = acc.iter().sum();
                Some(acc.iter().map(|x| x / sum).collect())
            })
            .collect();
        for (v, n) in next.into_iter().enumerate() {
            if let Some(n) = n {
                dense[v] = n;
            }
        }
    }
    for (v, inf) in influences.iter_mut().enumerate() {
        if selected[v] {
            *inf = dense[v]
                .iter()
                .enumerate()
                .filter(|(_, &w)| w > 0.0)
                .map(|(j, &w)| (j, w))
                .collect();
        }
    }
}

fn face_units_dir(dir: &Path, options: &AvatarOptions) -> PathBuf {
    options
        .face_units
        .clone()
        .unwrap_or_else(|| dir.join("..").join("faceunits01"))
}

/// The Face Units targets, one map per channel (in `signrt::face` order): OBJ vertex → offset
/// at weight 1, metres (the files are in OBJ decimetres).
fn read_face_units(dir: &Path) -> Result<Vec<BTreeMap<u32, Vec3>>, AvatarError> {
    signrt::face::FACE_CHANNEL_NAMES
        .iter()
        .map(|name| {
            let path = dir.join(format!("{name}.target"));
            let text = read(&path)?;
            let mut map = BTreeMap::new();
            for (ln, line) in text.lines().enumerate() {
                let line = line.trim();
                if line.is_empty() || line.starts_with('#') {
                    continue;
                }
                let bad = || AvatarError::Obj {
                    path: path.clone(),
                    line: ln + 1,
                    what: "expected VERTEX DX DY DZ".into(),
                };
                let mut it = line.split_ascii_whitespace();
                let v: u32 = it.next().and_then(|s| s.parse().ok()).ok_or_else(bad)?;
                let mut d = [0f32; 3];
                for c in &mut d {
                    *c = it
                        .next()
                        .and_then(|s| s.parse().ok())
                        .filter(|x: &f32| x.is_finite())
                        .ok_or_else(bad)?;
                }
                map.insert(v, Vec3::from(d) * 0.1);
            }
            Ok(map)
        })
        .collect()
}

fn smoothstep(lo: f32, hi: f32, x: f32) -> f32 {
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Weight smoothing passes at the shoulders and elbows, and at the thumb's web.
pub const WEIGHT_SMOOTHING_PASSES: usize = 24;
pub const THUMB_SMOOTHING_PASSES: usize = 4;
/// Weight smoothing passes at the wrist (the forearm's and the hand's weights).
pub const WRIST_SMOOTHING_PASSES: usize = 8;
/// The neckline: this far above the neck's base joint at the side, lower in front by this slope
/// (metres of height per metre forward).
pub const NECKLINE_ABOVE_NECK: f32 = 0.005;
pub const NECKLINE_TILT: f32 = 0.45;
/// The sleeves end this far up the forearm from the wrist joint.
pub const CUFF_ABOVE_WRIST: f32 = 0.035;
/// Offsets of a face shape smaller than this (metres) are not stored.
pub const FACE_MIN_OFFSET: f32 = 0.0005;
/// Lip and brow masks: a face unit's offset, relative to its largest, from which the paint
/// starts and where it is full.
const LIP_MASK: (f32, f32) = (0.45, 0.7);
const BROW_MASK: (f32, f32) = (0.72, 0.9);

/// Weight of the colour attributes against meshopt's (relative) position error.
const COLOR_WEIGHT: f32 = 0.5;

/// Hairline height above the eyes' centre at the eyes (metres), and its slope down towards the
/// back of the head (metres of height per metre of depth).
pub const HAIRLINE_FRONT: f32 = 0.05;
pub const HAIRLINE_SLOPE: f32 = 0.45;
/// Head vertices more than this behind the eyes' centre are not "face" for the decimation.
pub const FACE_DEPTH: f32 = 0.1;
/// Eyeball vertices whose direction from the eye's centre is within acos(IRIS_COS) of +Z.
const IRIS_COS: f32 = 0.8;

/// Quantises influences sorted largest first (1 to 4 of them) to u8 weights summing to exactly
/// 255; the rounding remainder goes to the largest. Slots left empty (or rounded to 0) get
/// joint 0, weight 0.
pub fn quantize_weights(inf: &[(usize, f32)]) -> ([u8; 4], [u8; 4]) {
    let sum: f32 = inf.iter().map(|x| x.1).sum();
    let mut q = [0i32; 4];
    let mut j = [0u8; 4];
    for (k, &(joint, w)) in inf.iter().take(MAX_INFLUENCES).enumerate() {
        q[k] = (w / sum * 255.0).round() as i32;
        j[k] = joint as u8;
    }
    q[0] += 255 - q.iter().sum::<i32>();
    let mut w = [0u8; 4];
    for k in 0..4 {
        w[k] = q[k].clamp(0, 255) as u8;
        if w[k] == 0 {
            j[k] = 0;
        }
    }
    (j, w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::OnceLock;

    const SOURCE: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/data/avatar/mpfb2"
    );
    const ASSET: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/avatar/mpfb2-body.srav"
    );

    /// The converted avatar, built once for all tests; `None` (with a message) without the source.
    fn converted() -> Option<&'static (Avatar, ConvertReport)> {
        static CELL: OnceLock<Option<(Avatar, ConvertReport)>> = OnceLock::new();
        CELL.get_or_init(|| {
            if !Path::new(SOURCE).join("base.obj").exists() {
                eprintln!("skipped: MPFB2 source not found at {SOURCE}");
                return None;
            }
            Some(convert_with_report(Path::new(SOURCE), &AvatarOptions::default()).unwrap())
        })
        .as_ref()
    }

    #[test]
    fn rebuilds_the_committed_asset_byte_for_byte() {
        let Some((avatar, _)) = converted() else {
            return;
        };
        let committed = std::fs::read(ASSET).expect("committed avatar asset");
        assert!(
            avatar.encode() == committed,
            "assets/avatar/mpfb2-body.srav is stale: rerun the convert_avatar example"
        );
    }

    #[test]
    fn skeleton_is_the_game_engine_rig_parents_first() {
        let Some((a, _)) = converted() else { return };
        let s = &a.skeleton;
        assert_eq!(s.len(), 53);
        assert_eq!(s.name(0), "Root");
        assert_eq!(s.parent(0), None);
        for j in 1..s.len() {
            assert!(s.parent(j).is_some_and(|p| p < j), "{}", s.name(j));
        }
        for side in ["l", "r"] {
            let hand = s.find(&format!("hand_{side}")).unwrap();
            let mut fingers = 0;
            for f in ["thumb", "index", "middle", "ring", "pinky"] {
                for k in 1..=3 {
                    let j = s.find(&format!("{f}_0{k}_{side}")).unwrap();
                    assert!(s.is_descendant(j, hand));
                    fingers += 1;
                }
            }
            assert_eq!(fingers, 15);
            for n in [
                "clavicle", "upperarm", "lowerarm", "thigh", "calf", "foot", "ball",
            ] {
                assert!(s.find(&format!("{n}_{side}")).is_some(), "{n}_{side}");
            }
        }
        for n in [
            "pelvis", "spine_01", "spine_02", "spine_03", "neck_01", "head",
        ] {
            assert!(s.find(n).is_some(), "{n}");
        }
        assert_eq!(
            s.parent(s.find("lowerarm_l").unwrap()),
            s.find("upperarm_l")
        );
    }

    #[test]
    fn bones_point_from_head_to_tail_along_their_y_axis() {
        let Some((a, _)) = converted() else { return };
        let s = &a.skeleton;
        let mut world = vec![Transform::IDENTITY; s.len()];
        s.rest_world(&mut world);
        // The forearm's Y axis points at the hand's head, the upper spine's at the neck.
        for (bone, next) in [
            ("lowerarm_l", "hand_l"),
            ("upperarm_r", "lowerarm_r"),
            ("spine_03", "neck_01"),
        ] {
            let (b, n) = (s.find(bone).unwrap(), s.find(next).unwrap());
            let dir = (world[n].translation - world[b].translation).normalize();
            let y = world[b].rotation * Vec3::Y;
            assert!(y.dot(dir) > 0.98, "{bone}: {y} vs {dir}");
        }
        // The left arm is on +X, the head above the pelvis.
        assert!(world[s.find("hand_l").unwrap()].translation.x > 0.3);
        assert!(world[s.find("hand_r").unwrap()].translation.x < -0.3);
        assert!(world[s.find("head").unwrap()].translation.y > 1.4);
    }

    /// Drillis & Contini's segment lengths (shares of the stature): the upper arm as the table
    /// has it, the forearm and the hand within the 7 % they were already in, the shoulder
    /// joints where MPFB2 has them; hanging, the wrist at the table's height.
    #[test]
    fn the_arms_have_human_proportions() {
        let Some((a, r)) = converted() else { return };
        let s = &a.skeleton;
        let mut world = vec![Transform::IDENTITY; s.len()];
        s.rest_world(&mut world);
        let at = |n: &str| world[s.find(n).unwrap()].translation;
        let h = r.stature;
        assert!((1.6..1.75).contains(&h), "stature {h}");
        assert!((r.upper_arm_source - 0.2276).abs() < 1e-3, "{r:?}");
        for side in ["l", "r"] {
            let j = |n: &str| at(&format!("{n}_{side}"));
            let upper = j("upperarm").distance(j("lowerarm"));
            let fore = j("lowerarm").distance(j("hand"));
            let hand = j("hand").distance(j("middle_01"))
                + j("middle_01").distance(j("middle_02"))
                + j("middle_02").distance(j("middle_03"));
            assert!(
                (upper / h - UPPER_ARM_PER_STATURE).abs() < 0.001,
                "{side}: {upper}"
            );
            assert!(
                (fore / h / 0.146 - 1.0).abs() < 0.075,
                "{side}: forearm {fore}"
            );
            // The rig has no fingertip joint: the last phalanx (about 2 cm) is left out.
            assert!((0.085..0.105).contains(&(hand / h)), "{side}: hand {hand}");
            // Hanging straight, the wrist at the table's 0.485 of the stature, within 2 cm.
            let wrist = j("upperarm").y - upper - fore;
            assert!((wrist - 0.485 * h).abs() < 0.02, "{side}: wrist at {wrist}");
        }
        let breadth = at("upperarm_l").distance(at("upperarm_r"));
        assert!(
            (breadth - 0.3354).abs() < 1e-3,
            "shoulder joints {breadth} apart"
        );
    }

    /// The upper arm stretches evenly along its bone: a vertex moves by the lengthening times
    /// its projection on the bone where the upper and lower arm carry it, wholly below the
    /// elbow, not at all on the clavicle or the spine, and only along the bone.
    #[test]
    fn the_lengthening_stretches_the_sleeve_evenly_along_the_bone() {
        let s = Skeleton::new(
            ["spine", "clavicle", "upperarm", "lowerarm", "hand"]
                .map(String::from)
                .to_vec(),
            vec![None, Some(0), Some(1), Some(2), Some(3)],
            vec![Transform::IDENTITY; 5],
        )
        .unwrap();
        let l = ArmLengthening {
            upperarm: 2,
            lowerarm: 3,
            shoulder: Vec3::new(0.2, 1.3, 0.0),
            dir: Vec3::new(0.6, -0.8, 0.0),
            length: 0.25,
            delta: 0.05,
        };
        let along = |t: f32, side: f32| l.shoulder + l.dir * (l.length * t) + Vec3::Z * side;
        let share = |p: Vec3, inf: &[(usize, f32)]| l.share(&s, p, inf);
        for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
            assert!((share(along(t, 0.04), &[(2, 1.0)]) - t).abs() < 1e-6);
            // Weights passing to the forearm at the elbow's crease follow the same rule.
            assert!((share(along(t, -0.04), &[(2, 0.4), (3, 0.6)]) - t).abs() < 1e-6);
        }
        assert_eq!(share(along(1.4, 0.0), &[(3, 1.0)]), 1.0);
        assert_eq!(share(along(2.0, 0.0), &[(4, 1.0)]), 1.0);
        assert_eq!(share(along(-0.2, 0.0), &[(2, 1.0)]), 0.0);
        // The armpit: half on the spine, half on the upper arm, a fifth of the way along.
        assert!((share(along(0.2, 0.05), &[(0, 0.5), (2, 0.5)]) - 0.1).abs() < 1e-6);
        assert_eq!(share(along(0.5, 0.1), &[(1, 1.0)]), 0.0);
        let before = [along(0.5, 0.05), along(1.5, 0.0), along(0.3, 0.1)];
        let mut after = before;
        let influences = [vec![(2, 1.0)], vec![(4, 1.0)], vec![(1, 1.0)]];
        l.stretch(&s, &mut after, &influences);
        for (b, a) in before.iter().zip(&after) {
            let moved = *a - *b;
            assert!(moved.cross(l.dir).length() < 1e-6, "only along the bone");
        }
        assert!(((after[0] - before[0]).length() - 0.025).abs() < 1e-6);
        assert!(((after[1] - before[1]).length() - 0.05).abs() < 1e-6);
        assert_eq!(after[2], before[2]);
    }

    #[test]
    fn rest_pose_palette_is_identity() {
        let Some((a, _)) = converted() else { return };
        for p in a.rest_palette() {
            assert!(p.translation.length() < 1e-5, "{p:?}");
            assert!(p.rotation.angle_between(Quat::IDENTITY) < 1e-3, "{p:?}");
        }
    }

    #[test]
    fn skin_weights_are_valid() {
        let Some((a, r)) = converted() else { return };
        let m = &a.mesh;
        assert_eq!(r.unweighted_vertices, 0);
        for (j, w) in m.joints.iter().zip(&m.weights) {
            assert_eq!(w.iter().map(|&w| w as u32).sum::<u32>(), 255);
            assert!(j.iter().all(|&j| (j as usize) < a.skeleton.len()));
        }
    }

    #[test]
    fn mesh_fits_the_phone_budget_and_stands_on_the_floor() {
        let Some((a, r)) = converted() else { return };
        let m = &a.mesh;
        assert!(m.triangle_count() <= 12_000, "{}", m.triangle_count());
        assert_eq!(r.triangles, m.triangle_count());
        assert!(m.indices.iter().all(|&i| (i as usize) < m.vertex_count()));
        let (min, max) = signrt::avatar::bounds(&m.positions);
        let height = max[1] - min[1];
        assert!((1.6..=1.9).contains(&height), "height {height}");
        assert!(min[1].abs() < 0.005, "feet at {}", min[1]);
        assert!((max[0] + min[0]).abs() < 0.01, "centred on x");
        // The face looks towards +Z: the nose tip is the frontmost point of the head.
        let head = m
            .positions
            .iter()
            .filter(|p| p[1] > height - 0.25 && p[0].abs() < 0.1)
            .collect::<Vec<_>>();
        let nose = head.iter().max_by(|a, b| a[2].total_cmp(&b[2])).unwrap();
        let back = head.iter().min_by(|a, b| a[2].total_cmp(&b[2])).unwrap();
        assert!(
            nose[0].abs() < 0.01 && nose[2] > back[2] + 0.15,
            "nose {nose:?}"
        );
        // Normals point outwards: at the nose tip towards +Z.
        let k = m.positions.iter().position(|p| p == *nose).unwrap();
        assert!(m.normals[k][2] > 0.5, "{:?}", m.normals[k]);
    }

    #[test]
    fn hands_are_skin_and_the_torso_is_dark() {
        let Some((a, r)) = converted() else { return };
        let o = AvatarOptions::default();
        let s = &a.skeleton;
        let m = &a.mesh;
        let (mut hands, mut torso) = (0, 0);
        for v in 0..m.vertex_count() {
            let j = m.joints[v][0] as usize;
            if ["hand_l", "hand_r", "index_02_l", "thumb_03_r"].contains(&s.name(j)) {
                assert_eq!(m.colors[v], o.skin, "vertex {v} on {}", s.name(j));
                hands += 1;
            }
            if ["spine_02", "upperarm_l", "thigh_r"].contains(&s.name(j)) {
                assert_eq!(m.colors[v], o.suit, "vertex {v} on {}", s.name(j));
                torso += 1;
            }
        }
        assert!(hands > 200 && torso > 100, "{hands} {torso}");
        // Hands and face keep most of their detail and end up with most of the budget.
        assert!(
            r.detail_triangles_after * 100 > r.detail_triangles_before * 60,
            "{r:?}"
        );
        assert!(r.detail_triangles_after * 100 > r.triangles * 70, "{r:?}");
    }

    /// Where materials meet (neckline, cuffs, hairline) the mesh is cut along a plane, so no
    /// triangle blends the suit into the skin: every triangle with a suit-coloured corner has
    /// only suit corners.
    #[test]
    fn no_triangle_blends_suit_and_skin() {
        let Some((a, _)) = converted() else { return };
        let o = AvatarOptions::default();
        let m = &a.mesh;
        let mut mixed = 0;
        let mut suit_tris = 0;
        for t in m.indices.chunks_exact(3) {
            let suit = t
                .iter()
                .filter(|&&v| m.colors[v as usize] == o.suit)
                .count();
            if suit > 0 {
                suit_tris += 1;
            }
            if suit > 0 && suit < 3 {
                mixed += 1;
            }
        }
        assert!(suit_tris > 1000, "{suit_tris}");
        assert_eq!(
            mixed, 0,
            "{mixed} triangles mix the suit with another colour"
        );
    }

    /// All 52 face units map onto the avatar, each moving the part of the face it names, and
    /// the stored offsets match the source's within the quantisation step.
    #[test]
    fn face_units_map_onto_the_face() {
        let Some((a, r)) = converted() else { return };
        let m = &a.mesh;
        assert_eq!(r.face_shapes, signrt::face::FACE_CHANNELS);
        assert_eq!(m.face.len(), signrt::face::FACE_CHANNELS);
        m.face.validate(m.vertex_count()).unwrap();
        let head = a.skeleton.find("head").unwrap();
        let neck = a.skeleton.find("neck_01").unwrap();
        let centroid = |name: &str| {
            let s = m
                .face
                .shape(signrt::face::face_channel(name).unwrap())
                .unwrap();
            let mut c = Vec3::ZERO;
            let mut off_head = 0;
            for &v in &s.vertices {
                let w = m.weights[v as usize];
                if !(0..4)
                    .any(|k| [head, neck].contains(&(m.joints[v as usize][k] as usize)) && w[k] > 0)
                {
                    off_head += 1;
                }
                c += Vec3::from(m.positions[v as usize]);
            }
            // The jaw's shapes reach down the throat a little; nothing else leaves the head.
            assert!(
                off_head * 50 <= s.vertices.len(),
                "{name} moves {off_head} of {} vertices off the head and neck",
                s.vertices.len()
            );
            c / s.vertices.len() as f32
        };
        // The avatar's left is +X: a left blink moves the left eye's lid, the jaw is below both.
        let (bl, br, jaw, brow) = (
            centroid("eyeBlinkLeft"),
            centroid("eyeBlinkRight"),
            centroid("jawOpen"),
            centroid("browInnerUp"),
        );
        assert!(bl.x > 0.01 && br.x < -0.01, "{bl} {br}");
        assert!(jaw.y < bl.y - 0.04 && brow.y > bl.y, "{jaw} {brow} {bl}");
        // jawOpen moves the chin down by centimetres.
        let s = m
            .face
            .shape(signrt::face::face_channel("jawOpen").unwrap())
            .unwrap();
        let down = s.offsets.iter().map(|o| -o[1]).fold(0.0, f32::max);
        assert!((0.01..0.06).contains(&down), "jaw opens {down} m");
        let back = Avatar::decode(&a.encode()).unwrap();
        for (x, y) in m.face.shapes.iter().zip(&back.mesh.face.shapes) {
            assert_eq!(x.channel, y.channel);
            assert_eq!(x.vertices, y.vertices);
            let step = signrt::avatar::face_step(&x.offsets);
            for (p, q) in x.offsets.iter().zip(&y.offsets) {
                for k in 0..3 {
                    assert!((p[k] - q[k]).abs() <= step * 0.5 + 1e-7, "{p:?} {q:?}");
                }
            }
        }
    }

    #[test]
    fn encode_decode_round_trip_is_within_the_documented_bounds() {
        let Some((a, _)) = converted() else { return };
        let back = Avatar::decode(&a.encode()).unwrap();
        assert_eq!(back.skeleton, a.skeleton);
        assert_eq!(back.inverse_bind, a.inverse_bind);
        assert_eq!(back.mesh.indices, a.mesh.indices);
        assert_eq!(back.mesh.joints, a.mesh.joints);
        assert_eq!(back.mesh.weights, a.mesh.weights);
        assert_eq!(back.mesh.colors, a.mesh.colors);
        let (min, max) = signrt::avatar::bounds(&a.mesh.positions);
        for (p, q) in a.mesh.positions.iter().zip(&back.mesh.positions) {
            for k in 0..3 {
                let bound = signrt::avatar::position_error_bound(max[k] - min[k]);
                assert!((p[k] - q[k]).abs() <= bound, "{p:?} {q:?}");
            }
        }
        for (n, m) in a.mesh.normals.iter().zip(&back.mesh.normals) {
            let angle = Vec3::from(*n).angle_between(Vec3::from(*m));
            assert!(angle < signrt::avatar::NORMAL_MAX_ERROR_RAD, "{n:?} {m:?}");
        }
    }

    #[test]
    fn weight_quantisation_sums_to_255() {
        assert_eq!(
            quantize_weights(&[(3, 1.0)]),
            ([3, 0, 0, 0], [255, 0, 0, 0])
        );
        let (j, w) = quantize_weights(&[(1, 0.5), (2, 0.3), (3, 0.2)]);
        assert_eq!(j, [1, 2, 3, 0]);
        assert_eq!(w.iter().map(|&w| w as u32).sum::<u32>(), 255);
        let (_, w) = quantize_weights(&[(1, 0.334), (2, 0.333), (3, 0.333)]);
        assert_eq!(w, [85, 85, 85, 0]);
        let (j, w) = quantize_weights(&[(1, 0.999), (2, 0.001)]);
        assert_eq!((j, w), ([1, 0, 0, 0], [255, 0, 0, 0]));
    }

    #[test]
    fn blender_roll_convention() {
        // A bone along +Y with no roll keeps the identity frame; along −Y Blender turns it
        // 180° about Z; roll turns about the bone's own axis.
        assert!(blender_bone_rotation(Vec3::Y, 0.0).angle_between(Quat::IDENTITY) < 1e-6);
        let down = blender_bone_rotation(-Vec3::Y, 0.0);
        assert!((down * Vec3::X + Vec3::X).length() < 1e-6);
        let r = blender_bone_rotation(Vec3::Z, 0.5);
        assert!((r * Vec3::Y - Vec3::Z).length() < 1e-6);
        assert!((blender_to_runtime() * Vec3::Z - Vec3::Y).length() < 1e-6);
        assert!((blender_to_runtime() * Vec3::Y + Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn missing_source_is_a_typed_error() {
        let e = convert(Path::new("/nonexistent/mpfb2"), &AvatarOptions::default()).unwrap_err();
        assert!(matches!(e, AvatarError::Io { .. }), "{e}");
    }
}
