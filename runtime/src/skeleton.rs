//! Joints, parents and rest pose; forward kinematics into caller-owned buffers.
//!
//! Units: metres. Frame: right-handed, Y up, the avatar faces +Z.

use glam::{Quat, Vec3};

/// The most joints any skeleton may have: the avatar rig has 53, motion capture around 22-60.
/// Every per-frame buffer in the runtime is sized by this constant.
pub const MAX_JOINTS: usize = 64;

/// A rigid transform (no scale: signing skeletons do not scale bones).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub rotation: Quat,
    pub translation: Vec3,
}

impl Transform {
    pub const IDENTITY: Transform = Transform {
        rotation: Quat::IDENTITY,
        translation: Vec3::ZERO,
    };

    /// `self * other`: first `other`, then `self` (parent * local).
    #[inline]
    pub fn mul(&self, other: &Transform) -> Transform {
        Transform {
            rotation: self.rotation * other.rotation,
            translation: self.translation + self.rotation * other.translation,
        }
    }

    #[inline]
    pub fn transform_point(&self, p: Vec3) -> Vec3 {
        self.translation + self.rotation * p
    }

    #[inline]
    pub fn inverse(&self) -> Transform {
        let r = self.rotation.conjugate();
        Transform {
            rotation: r,
            translation: -(r * self.translation),
        }
    }
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SkeletonError {
    #[error("skeleton has {0} joints; at most {MAX_JOINTS} are supported")]
    TooManyJoints(usize),
    #[error("skeleton has no joints")]
    Empty,
    #[error("joint {index} ({name}): parent {parent} does not come before it")]
    BadParent {
        index: usize,
        name: String,
        parent: usize,
    },
    #[error("joint {index}: {what} lengths differ")]
    LengthMismatch { index: usize, what: &'static str },
    #[error("duplicate joint name {0:?}")]
    DuplicateName(String),
    #[error("joint {0}: rest transform is not finite or rotation not unit")]
    BadRest(String),
}

/// A joint hierarchy with its rest (bind) pose. Parents always come before children, so forward
/// kinematics is a single pass.
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    names: Vec<String>,
    parents: Vec<Option<u16>>,
    rest: Vec<Transform>,
}

impl Skeleton {
    pub fn new(
        names: Vec<String>,
        parents: Vec<Option<usize>>,
        rest: Vec<Transform>,
    ) -> Result<Self, SkeletonError> {
        let n = names.len();
        if n == 0 {
            return Err(SkeletonError::Empty);
        }
        if n > MAX_JOINTS {
            return Err(SkeletonError::TooManyJoints(n));
        }
        if parents.len() != n {
            return Err(SkeletonError::LengthMismatch {
                index: parents.len().min(n),
                what: "names and parents",
            });
        }
        if rest.len() != n {
            return Err(SkeletonError::LengthMismatch {
                index: rest.len().min(n),
                what: "names and rest transforms",
            });
        }
        for (i, p) in parents.iter().enumerate() {
            if let Some(p) = *p {
                if p >= i {
                    return Err(SkeletonError::BadParent {
                        index: i,
                        name: names[i].clone(),
                        parent: p,
                    });
                }
            }
        }
        for (i, a) in names.iter().enumerate() {
            if names[..i].contains(a) {
                return Err(SkeletonError::DuplicateName(a.clone()));
            }
        }
        for (name, t) in names.iter().zip(&rest) {
            let ok = t.translation.is_finite()
                && t.rotation.is_finite()
                && (t.rotation.length() - 1.0).abs() < 1e-3;
            if !ok {
                return Err(SkeletonError::BadRest(name.clone()));
            }
        }
        Ok(Skeleton {
            names,
            parents: parents.into_iter().map(|p| p.map(|p| p as u16)).collect(),
            rest,
        })
    }

    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    pub fn name(&self, joint: usize) -> &str {
        &self.names[joint]
    }

    pub fn names(&self) -> &[String] {
        &self.names
    }

    pub fn parent(&self, joint: usize) -> Option<usize> {
        self.parents[joint].map(usize::from)
    }

    pub fn rest(&self) -> &[Transform] {
        &self.rest
    }

    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Forward kinematics: `world[i] = world[parent(i)] * local[i]`. Both slices must hold at
    /// least `len()` transforms; nothing is allocated.
    pub fn local_to_world(&self, local: &[Transform], world: &mut [Transform]) {
        let n = self.len();
        assert!(
            local.len() >= n && world.len() >= n,
            "pose buffers too small"
        );
        for i in 0..n {
            world[i] = match self.parents[i] {
                Some(p) => world[p as usize].mul(&local[i]),
                None => local[i],
            };
        }
    }

    /// The rest pose in model space.
    pub fn rest_world(&self, world: &mut [Transform]) {
        self.local_to_world(&self.rest, world);
    }

    /// Whether `joint` is `ancestor` or lies below it.
    pub fn is_descendant(&self, joint: usize, ancestor: usize) -> bool {
        let mut j = Some(joint);
        while let Some(k) = j {
            if k == ancestor {
                return true;
            }
            j = self.parent(k);
        }
        false
    }
}

/// Skinning palette entry i = world[i] * inverse_bind[i]: moves a bind-pose vertex to its posed place.
pub fn skinning_palette(world: &[Transform], inverse_bind: &[Transform], out: &mut [Transform]) {
    for ((o, w), b) in out.iter_mut().zip(world).zip(inverse_bind) {
        *o = w.mul(b);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chain() -> Skeleton {
        let t = |x: f32| Transform {
            rotation: Quat::IDENTITY,
            translation: Vec3::new(x, 0.0, 0.0),
        };
        Skeleton::new(
            vec!["a".into(), "b".into(), "c".into()],
            vec![None, Some(0), Some(1)],
            vec![t(0.0), t(1.0), t(1.0)],
        )
        .unwrap()
    }

    #[test]
    fn forward_kinematics_composes_parent_rotations() {
        let s = chain();
        let mut local = s.rest().to_vec();
        local[0].rotation = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
        let mut world = vec![Transform::IDENTITY; 3];
        s.local_to_world(&local, &mut world);
        assert!((world[2].translation - Vec3::new(0.0, 2.0, 0.0)).length() < 1e-6);
    }

    #[test]
    fn rejects_bad_hierarchies() {
        let r = vec![Transform::IDENTITY; 2];
        assert!(matches!(
            Skeleton::new(vec!["a".into(), "b".into()], vec![Some(1), None], r.clone()),
            Err(SkeletonError::BadParent { .. })
        ));
        assert!(matches!(
            Skeleton::new(vec!["a".into(), "a".into()], vec![None, Some(0)], r),
            Err(SkeletonError::DuplicateName(_))
        ));
        let many = (0..MAX_JOINTS + 1)
            .map(|i| i.to_string())
            .collect::<Vec<_>>();
        let parents = (0..MAX_JOINTS + 1).map(|i| i.checked_sub(1)).collect();
        let rest = vec![Transform::IDENTITY; MAX_JOINTS + 1];
        assert_eq!(
            Skeleton::new(many, parents, rest),
            Err(SkeletonError::TooManyJoints(MAX_JOINTS + 1))
        );
    }

    #[test]
    fn palette_of_rest_pose_is_identity() {
        let s = chain();
        let mut world = vec![Transform::IDENTITY; 3];
        s.rest_world(&mut world);
        let inv: Vec<_> = world.iter().map(Transform::inverse).collect();
        let mut pal = vec![Transform::IDENTITY; 3];
        skinning_palette(&world, &inv, &mut pal);
        for p in pal {
            assert!(p.translation.length() < 1e-6);
            assert!(p.rotation.angle_between(Quat::IDENTITY) < 1e-6);
        }
    }
}
