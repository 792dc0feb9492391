//! Camera presets that frame a signer's upper body, an orbit camera, and mirroring.
//!
//! Frame: metres, Y up, the avatar stands at the origin facing +Z. `yaw = 0` puts the eye in front
//! of the avatar (on +Z) looking back at it; positive yaw moves the eye towards +X, the signer's
//! left. Positive pitch looks down from above.

use glam::{Mat4, Vec3, Vec4};

/// Named viewpoints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// Straight in front, slightly from above: how a conversation partner sees the signer.
    Front,
    /// 35° towards the signer's right (dominant) hand: depth of hand movements reads better.
    ThreeQuarter,
    /// From the signer's right: shows movement towards and away from the body.
    Side,
}

/// A perspective orbit camera around `target`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The point looked at (model space).
    pub target: Vec3,
    /// Radians about +Y; 0 = in front of the avatar.
    pub yaw: f32,
    /// Radians; positive = eye above the target.
    pub pitch: f32,
    /// Eye-to-target distance in metres.
    pub distance: f32,
    /// Vertical field of view in radians.
    pub fov_y: f32,
    pub near: f32,
    pub far: f32,
    /// Mirror the picture left-right (a learner copying the signer sees their own hands on the
    /// same side). Implemented as a flip of X in the projection; the renderer flips the
    /// front-face winding to match so culling keeps working.
    pub mirror: bool,
}

/// Where the upper-body presets look, for a ~1.75 m avatar: mid-chest.
pub const UPPER_BODY_TARGET: Vec3 = Vec3::new(0.0, 1.30, 0.0);
/// Half of the vertical extent the presets show: from the hips (~0.75 m) to above the head.
pub const UPPER_BODY_HALF_HEIGHT: f32 = 0.55;
const DEFAULT_FOV_Y: f32 = 30.0 * std::f32::consts::PI / 180.0;

impl Camera {
    /// A preset view framing the upper body of a standard-height avatar.
    pub fn preset(view: View) -> Camera {
        let deg = |d: f32| d.to_radians();
        let (yaw, pitch) = match view {
            View::Front => (0.0, deg(5.0)),
            View::ThreeQuarter => (deg(-35.0), deg(8.0)),
            View::Side => (deg(-90.0), deg(5.0)),
        };
        Camera::orbit(yaw, pitch, 1.0).framing(UPPER_BODY_TARGET, UPPER_BODY_HALF_HEIGHT)
    }

    pub fn front() -> Camera {
        Camera::preset(View::Front)
    }

    pub fn three_quarter() -> Camera {
        Camera::preset(View::ThreeQuarter)
    }

    pub fn side() -> Camera {
        Camera::preset(View::Side)
    }

    /// An orbit camera around [`UPPER_BODY_TARGET`].
    pub fn orbit(yaw: f32, pitch: f32, distance: f32) -> Camera {
        Camera {
            target: UPPER_BODY_TARGET,
            yaw,
            pitch,
            distance,
            fov_y: DEFAULT_FOV_Y,
            near: 0.05,
            far: 50.0,
            mirror: false,
        }
    }

    /// Look at `target` from the distance at which `half_height` metres above and below it fill
    /// the picture vertically.
    pub fn framing(mut self, target: Vec3, half_height: f32) -> Camera {
        self.target = target;
        self.distance = half_height / (self.fov_y * 0.5).tan();
        self.near = (self.distance * 0.05).max(0.01);
        self.far = self.distance * 10.0;
        self
    }

    pub fn with_mirror(mut self, mirror: bool) -> Camera {
        self.mirror = mirror;
        self
    }

    /// The eye position in model space.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(sy * cp, sp, cy * cp)
    }

    pub fn view(&self) -> Mat4 {
        look_at(self.eye(), self.target, Vec3::Y)
    }

    /// GL clip space (z in −1..1). With `mirror`, X is negated after projection.
    pub fn projection(&self, aspect: f32) -> Mat4 {
        let p = perspective_gl(self.fov_y, aspect.max(1e-3), self.near, self.far);
        if self.mirror {
            Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)) * p
        } else {
            p
        }
    }

    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// A direction given in the camera's frame (x right, y up, z towards the viewer) in model
    /// space. Lights are placed this way so every view is lit alike.
    pub fn camera_to_model_dir(&self, d: Vec3) -> Vec3 {
        let inv = self.view().inverse();
        inv.transform_vector3(d).normalize_or_zero()
    }
}

/// Right-handed view matrix (camera looks down −Z, Y up). Written out rather than taken from
/// glam, whose camera helpers moved between releases.
fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Mat4 {
    let f = (target - eye).normalize();
    let s = f.cross(up).normalize();
    let u = s.cross(f);
    Mat4::from_cols(
        Vec4::new(s.x, u.x, -f.x, 0.0),
        Vec4::new(s.y, u.y, -f.y, 0.0),
        Vec4::new(s.z, u.z, -f.z, 0.0),
        Vec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

/// Right-handed perspective projection to GL clip space (NDC z in −1..1).
fn perspective_gl(fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let f = 1.0 / (fov_y * 0.5).tan();
    let nf = 1.0 / (near - far);
    Mat4::from_cols(
        Vec4::new(f / aspect, 0.0, 0.0, 0.0),
        Vec4::new(0.0, f, 0.0, 0.0),
        Vec4::new(0.0, 0.0, (far + near) * nf, -1.0),
        Vec4::new(0.0, 0.0, 2.0 * far * near * nf, 0.0),
    )
}

impl Default for Camera {
    fn default() -> Self {
        Camera::front()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_camera_frames_the_upper_body() {
        let c = Camera::front();
        let vp = c.view_proj(1.0);
        let ndc = |p: Vec3| vp.project_point3(p);
        // Chest centre near the middle; head top and hips inside; feet outside.
        assert!(ndc(UPPER_BODY_TARGET).truncate().length() < 1e-3);
        assert!(ndc(Vec3::new(0.0, 1.75, 0.0)).y.abs() < 1.0);
        assert!(ndc(Vec3::new(0.0, 0.85, 0.0)).y.abs() < 1.0);
        assert!(ndc(Vec3::new(0.0, 0.1, 0.0)).y < -1.0);
        // The eye is in front (+Z) of the avatar.
        assert!(c.eye().z > 1.0);
    }

    #[test]
    fn view_and_projection_are_conventional() {
        let c = Camera::orbit(0.0, 0.0, 2.0);
        // The target is 2 m in front of the eye: view z = −2, NDC centre, depth inside.
        let v = c.view().transform_point3(c.target);
        assert!((v - Vec3::new(0.0, 0.0, -2.0)).length() < 1e-5);
        let p = c.view_proj(1.0).project_point3(c.target);
        assert!(p.x.abs() < 1e-5 && p.y.abs() < 1e-5 && p.z > -1.0 && p.z < 1.0);
        // +X in the model (signer's left) appears on the right of a front view.
        assert!(c.view_proj(1.0).project_point3(c.target + Vec3::X * 0.1).x > 0.0);
        let near = c.view_proj(1.0).project_point3(c.eye() - Vec3::Z * c.near);
        assert!((near.z + 1.0).abs() < 1e-4);
    }

    #[test]
    fn mirror_flips_x_only() {
        let c = Camera::three_quarter();
        let m = c.with_mirror(true);
        let p = Vec3::new(0.2, 1.4, 0.1);
        let a = c.view_proj(1.5).project_point3(p);
        let b = m.view_proj(1.5).project_point3(p);
        assert!((a.x + b.x).abs() < 1e-5 && (a.y - b.y).abs() < 1e-5 && (a.z - b.z).abs() < 1e-5);
    }

    #[test]
    fn side_view_looks_from_the_signers_right() {
        let e = Camera::side().eye();
        assert!(e.x < -1.0 && e.z.abs() < 1e-3);
        let l = Camera::front().camera_to_model_dir(Vec3::Z);
        assert!((l - (Camera::front().eye() - UPPER_BODY_TARGET).normalize()).length() < 1e-4);
    }
}
