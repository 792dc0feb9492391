//! The `skeleton` entry: joint count, then per joint its name, parent and rest transform.

use glam::{Quat, Vec3};

use super::bytes::Reader;
use super::{ArchiveError, ENTRY_SKELETON};
use crate::skeleton::{Skeleton, Transform, MAX_JOINTS};

pub(crate) fn decode(b: &[u8]) -> Result<Skeleton, ArchiveError> {
    let mut r = Reader::new(b, ENTRY_SKELETON);
    let n = r.u16()? as usize;
    if n > MAX_JOINTS {
        return Err(r.error("more joints than MAX_JOINTS"));
    }
    let (mut names, mut parents, mut rest) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..n {
        names.push(r.str8()?.to_owned());
        let p = r.i16()?;
        parents.push(if p < 0 { None } else { Some(p as usize) });
        let t = Vec3::new(r.f32()?, r.f32()?, r.f32()?);
        let q = Quat::from_xyzw(r.f32()?, r.f32()?, r.f32()?, r.f32()?);
        rest.push(Transform {
            rotation: q,
            translation: t,
        });
    }
    r.finish()?;
    Ok(Skeleton::new(names, parents, rest)?)
}

#[cfg(feature = "write")]
pub(crate) fn encode(s: &Skeleton) -> Vec<u8> {
    let mut w = super::bytes::Writer::default();
    w.u16(s.len() as u16);
    for j in 0..s.len() {
        w.str8(s.name(j));
        w.i16(s.parent(j).map_or(-1, |p| p as i16));
        let t = s.rest()[j];
        for v in t.translation.to_array() {
            w.f32(v);
        }
        for v in t.rotation.to_array() {
            w.f32(v);
        }
    }
    w.out
}
