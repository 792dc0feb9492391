//! Splitting a mesh into draw batches that each use at most [`MAX_GPU_JOINTS`] joints.
//!
//! GLES 2 guarantees only 128 vertex uniform vectors; the palette takes 2 per joint, so one draw
//! can see [`MAX_GPU_JOINTS`] joints. The avatar rig (53 joints) fits in one batch; a mesh that
//! references more is split here, once, at load time. Each batch carries its own vertices (with
//! joint indices remapped to the batch's local palette) and the map from local to skeleton joint.

use super::layout::MAX_GPU_JOINTS;
use crate::face_shapes::{FaceShape, FaceShapes};
use crate::mesh::SkinnedMesh;

/// One draw's worth of a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Batch {
    /// The batch's own vertices; `joints` are local indices into `joint_map`.
    pub mesh: SkinnedMesh,
    /// For each local vertex, its index in the source mesh (for read-back tests).
    pub source_vertex: Vec<u16>,
    /// Local palette slot → skeleton joint.
    pub joint_map: Vec<u8>,
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum BatchError {
    #[error("mesh attribute {0} has {1} entries but there are {2} positions")]
    AttributeLength(&'static str, usize, usize),
    #[error("triangle index {index} at position {at} is past the {count} vertices")]
    IndexOutOfRange { at: usize, index: u16, count: usize },
    #[error("index count {0} is not a multiple of 3")]
    NotTriangles(usize),
    #[error("a single triangle (first index at {0}) uses more than {MAX_GPU_JOINTS} joints")]
    TriangleTooWide(usize),
}

/// Check the mesh's attribute arrays agree and its indices are in range.
pub fn validate(mesh: &SkinnedMesh) -> Result<(), BatchError> {
    let n = mesh.positions.len();
    for (name, len) in [
        ("normals", mesh.normals.len()),
        ("colors", mesh.colors.len()),
        ("joints", mesh.joints.len()),
        ("weights", mesh.weights.len()),
    ] {
        if len != n {
            return Err(BatchError::AttributeLength(name, len, n));
        }
    }
    if !mesh.indices.len().is_multiple_of(3) {
        return Err(BatchError::NotTriangles(mesh.indices.len()));
    }
    if let Some((at, &index)) = mesh
        .indices
        .iter()
        .enumerate()
        .find(|(_, &i)| i as usize >= n)
    {
        return Err(BatchError::IndexOutOfRange {
            at,
            index,
            count: n,
        });
    }
    Ok(())
}

/// The joints a vertex really uses (weight > 0).
fn used_joints(mesh: &SkinnedMesh, v: usize) -> impl Iterator<Item = u8> + '_ {
    (0..4)
        .filter(move |&k| mesh.weights[v][k] > 0)
        .map(move |k| mesh.joints[v][k])
}

/// Split `mesh` into batches of at most `limit` joints (first-fit over triangles, in order). A
/// mesh whose joints all fit comes back as one batch identical to the input apart from unused
/// joint slots, which are pointed at local joint 0.
pub fn split(mesh: &SkinnedMesh, limit: usize) -> Result<Vec<Batch>, BatchError> {
    validate(mesh)?;
    let limit = limit.clamp(1, 256);
    // Joint sets as 256-bit masks.
    type Mask = [u64; 4];
    let add = |m: &mut Mask, j: u8| m[j as usize / 64] |= 1 << (j % 64);
    let count = |m: &Mask| m.iter().map(|w| w.count_ones() as usize).sum::<usize>();
    let union = |a: &Mask, b: &Mask| [a[0] | b[0], a[1] | b[1], a[2] | b[2], a[3] | b[3]];

    let mut sets: Vec<Mask> = Vec::new();
    let mut tris: Vec<Vec<usize>> = Vec::new();
    for (t, tri) in mesh.indices.chunks_exact(3).enumerate() {
        let mut m: Mask = [0; 4];
        for &v in tri {
            for j in used_joints(mesh, v as usize) {
                add(&mut m, j);
            }
        }
        if count(&m) > limit {
            return Err(BatchError::TriangleTooWide(t * 3));
        }
        match sets.iter().position(|s| count(&union(s, &m)) <= limit) {
            Some(b) => {
                sets[b] = union(&sets[b], &m);
                tris[b].push(t);
            }
            None => {
                sets.push(m);
                tris.push(vec![t]);
            }
        }
    }
    if sets.is_empty() {
        // No triangles: one empty batch keeps the renderer's bookkeeping uniform.
        sets.push([0; 4]);
        tris.push(Vec::new());
    }

    let mut out = Vec::with_capacity(sets.len());
    for (set, tris) in sets.iter().zip(&tris) {
        let joint_map: Vec<u8> = (0..=255u8)
            .filter(|&j| set[j as usize / 64] & (1 << (j % 64)) != 0)
            .collect();
        let mut local_of_joint = [0u8; 256];
        for (l, &j) in joint_map.iter().enumerate() {
            local_of_joint[j as usize] = l as u8;
        }
        let mut local_of_vertex = vec![u16::MAX; mesh.positions.len()];
        let mut b = Batch {
            mesh: SkinnedMesh::default(),
            source_vertex: Vec::new(),
            joint_map,
        };
        for &t in tris {
            for &v in &mesh.indices[t * 3..t * 3 + 3] {
                let v = v as usize;
                if local_of_vertex[v] == u16::MAX {
                    local_of_vertex[v] = b.mesh.positions.len() as u16;
                    b.source_vertex.push(v as u16);
                    b.mesh.positions.push(mesh.positions[v]);
                    b.mesh.normals.push(mesh.normals[v]);
                    b.mesh.colors.push(mesh.colors[v]);
                    let mut j = [0u8; 4];
                    for k in 0..4 {
                        if mesh.weights[v][k] > 0 {
                            j[k] = local_of_joint[mesh.joints[v][k] as usize];
                        }
                    }
                    b.mesh.joints.push(j);
                    b.mesh.weights.push(mesh.weights[v]);
                }
                b.mesh.indices.push(local_of_vertex[v]);
            }
        }
        out.push(b);
    }
    Ok(out)
}

/// Reorder `batch` so the vertices that `face` (over the source mesh) moves come first, and put
/// the shapes, remapped to the batch's vertices, into `batch.mesh.face`. Returns how many
/// vertices lead (the prefix the renderer re-uploads when the face moves).
pub fn face_first(batch: &mut Batch, face: &FaceShapes) -> usize {
    let moved = face.moved_vertices();
    let is_moved = |src: u16| moved.binary_search(&src).is_ok();
    let n = batch.source_vertex.len();
    // New order: moved vertices first, each group in its old order.
    let mut order: Vec<usize> = (0..n)
        .filter(|&l| is_moved(batch.source_vertex[l]))
        .collect();
    let count = order.len();
    order.extend((0..n).filter(|&l| !is_moved(batch.source_vertex[l])));
    let mut new_of_old = vec![0u16; n];
    for (new, &old) in order.iter().enumerate() {
        new_of_old[old] = new as u16;
    }
    let m = &mut batch.mesh;
    let permute = |v: &mut Vec<[f32; 3]>| *v = order.iter().map(|&o| v[o]).collect();
    permute(&mut m.positions);
    permute(&mut m.normals);
    let permute4 = |v: &mut Vec<[u8; 4]>| *v = order.iter().map(|&o| v[o]).collect();
    permute4(&mut m.colors);
    permute4(&mut m.joints);
    permute4(&mut m.weights);
    batch.source_vertex = order.iter().map(|&o| batch.source_vertex[o]).collect();
    for i in &mut m.indices {
        *i = new_of_old[*i as usize];
    }
    // Source vertex → batch vertex, for the shapes.
    let mut local_of_source = std::collections::BTreeMap::new();
    for (l, &s) in batch.source_vertex.iter().enumerate().take(count) {
        local_of_source.insert(s, l as u16);
    }
    m.face = FaceShapes {
        shapes: face
            .shapes
            .iter()
            .map(|s| {
                let mut pairs: Vec<(u16, [f32; 3])> = s
                    .vertices
                    .iter()
                    .zip(&s.offsets)
                    .filter_map(|(v, o)| local_of_source.get(v).map(|&l| (l, *o)))
                    .collect();
                pairs.sort_by_key(|p| p.0);
                FaceShape {
                    channel: s.channel,
                    vertices: pairs.iter().map(|p| p.0).collect(),
                    offsets: pairs.iter().map(|p| p.1).collect(),
                }
            })
            .filter(|s| !s.vertices.is_empty())
            .collect(),
    };
    count
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::synth;

    #[test]
    fn small_rig_is_one_batch() {
        let (_, mesh) = synth::joint_chain(53, 6);
        let b = split(&mesh, MAX_GPU_JOINTS).unwrap();
        assert_eq!(b.len(), 1);
        assert_eq!(b[0].mesh.indices.len(), mesh.indices.len());
        assert_eq!(b[0].joint_map.len(), 53);
    }

    #[test]
    fn wide_rig_splits_and_covers_every_triangle() {
        let (_, mesh) = synth::joint_chain(64, 6);
        let batches = split(&mesh, MAX_GPU_JOINTS).unwrap();
        assert!(batches.len() >= 2);
        let mut tris = 0;
        for b in &batches {
            assert!(b.joint_map.len() <= MAX_GPU_JOINTS);
            tris += b.mesh.triangle_count();
            for (lv, &sv) in b.source_vertex.iter().enumerate() {
                let sv = sv as usize;
                assert_eq!(b.mesh.positions[lv], mesh.positions[sv]);
                for k in 0..4 {
                    if mesh.weights[sv][k] > 0 {
                        assert_eq!(
                            b.joint_map[b.mesh.joints[lv][k] as usize],
                            mesh.joints[sv][k]
                        );
                    }
                }
            }
        }
        assert_eq!(tris, mesh.triangle_count());
    }

    #[test]
    fn bad_meshes_are_rejected() {
        let (_, mut mesh) = synth::joint_chain(3, 4);
        mesh.indices.push(9999);
        mesh.indices.extend([0, 1]);
        assert!(matches!(
            split(&mesh, MAX_GPU_JOINTS),
            Err(BatchError::IndexOutOfRange { index: 9999, .. })
        ));
        mesh.indices.truncate(mesh.indices.len() - 3);
        mesh.normals.pop();
        assert!(matches!(
            split(&mesh, MAX_GPU_JOINTS),
            Err(BatchError::AttributeLength("normals", ..))
        ));
    }

    #[test]
    fn face_first_puts_moved_vertices_first_and_keeps_the_triangles() {
        let (_, mut mesh) = synth::joint_chain(3, 4);
        let moved: Vec<u16> = vec![2, (mesh.vertex_count() - 1) as u16];
        mesh.face = FaceShapes {
            shapes: vec![FaceShape {
                channel: 24,
                vertices: moved.clone(),
                offsets: vec![[0.0, 0.1, 0.0], [0.0, 0.2, 0.0]],
            }],
        };
        let mut b = split(&mesh, MAX_GPU_JOINTS).unwrap().remove(0);
        let triangles = |b: &Batch| -> Vec<[[f32; 3]; 3]> {
            b.mesh
                .indices
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]].map(|i| b.mesh.positions[i as usize]))
                .collect()
        };
        let before = triangles(&b);
        let k = face_first(&mut b, &mesh.face);
        assert_eq!(k, 2);
        let mut lead: Vec<u16> = b.source_vertex[..2].to_vec();
        lead.sort();
        assert_eq!(lead, moved);
        let after = triangles(&b);
        assert_eq!(before, after, "same triangles after the reorder");
        let s = &b.mesh.face.shapes[0];
        for (&l, o) in s.vertices.iter().zip(&s.offsets) {
            let src = b.source_vertex[l as usize];
            let k = moved.iter().position(|&m| m == src).unwrap();
            assert_eq!(*o, mesh.face.shapes[0].offsets[k]);
        }
    }
}
