//! An orbit camera as plain math, shared by the editor's viewport and the
//! CLI's offscreen renders: it orbits a target (yaw about +Y, pitch above the
//! ground plane), pans the target in the view plane, dollies towards it, and
//! frames a bounding box.

use glam::{Mat4, Vec2, Vec3};

use greeble::Aabb;

/// The camera's state; angles in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    /// Turn about +Y; 0 looks from +Z towards -Z.
    pub yaw: f32,
    /// Angle above the XZ plane, kept inside (-pi/2, pi/2).
    pub pitch: f32,
    /// From the eye to the target.
    pub distance: f32,
    /// Vertical field of view.
    pub fov_y: f32,
}

/// How far pitch may go, short of looking straight down, so the view's up stays defined.
const PITCH_LIMIT: f32 = 1.54;
const MIN_DISTANCE: f32 = 1e-4;

impl Default for OrbitCamera {
    fn default() -> Self {
        OrbitCamera { target: Vec3::ZERO, yaw: 0.6, pitch: 0.45, distance: 6.0, fov_y: 40f32.to_radians() }
    }
}

impl OrbitCamera {
    /// A camera at (yaw, pitch, distance) around `target`.
    pub fn new(target: Vec3, yaw: f32, pitch: f32, distance: f32) -> Self {
        let mut camera = OrbitCamera { target, yaw, pitch, distance, ..Self::default() };
        camera.clamp();
        camera
    }

    /// The eye position.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(sy * cp, sp, cy * cp)
    }

    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Y)
    }

    /// Near and far planes that hold a scene of radius `scene_radius` around
    /// the target, at the camera's distance (depth precision stays useful).
    pub fn clip_planes(&self, scene_radius: f32) -> (f32, f32) {
        let far = (self.distance + 2.0 * scene_radius.max(1e-3)).max(1e-2);
        let near = (self.distance - 2.0 * scene_radius).max(far * 1e-4);
        (near, far)
    }

    /// The projection for wgpu's clip space (z in [0, 1]).
    pub fn projection(&self, aspect: f32, scene_radius: f32) -> Mat4 {
        let (near, far) = self.clip_planes(scene_radius);
        glam::camera::rh::proj::directx::perspective(self.fov_y, aspect.max(1e-4), near, far)
    }

    pub fn view_projection(&self, aspect: f32, scene_radius: f32) -> Mat4 {
        self.projection(aspect, scene_radius) * self.view()
    }

    /// Orbits by a drag of `delta` pixels (a full viewport height is half a turn).
    pub fn orbit(&mut self, delta: Vec2, viewport_height: f32) {
        let per_pixel = std::f32::consts::PI / viewport_height.max(1.0);
        self.yaw -= delta.x * per_pixel;
        self.pitch += delta.y * per_pixel;
        self.clamp();
    }

    /// Pans so that the point under the cursor follows a drag of `delta` pixels.
    pub fn pan(&mut self, delta: Vec2, viewport_height: f32) {
        let world_per_pixel = 2.0 * self.distance * (self.fov_y * 0.5).tan() / viewport_height.max(1.0);
        let forward = (self.target - self.eye()).normalize();
        let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
        let up = right.cross(forward);
        self.target += (-delta.x * right + delta.y * up) * world_per_pixel;
    }

    /// Moves towards the target: a factor below 1 comes closer.
    pub fn dolly(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).max(MIN_DISTANCE);
        }
    }

    /// Targets the box's centre from a distance at which its bounding sphere
    /// fills the view (keeping yaw and pitch).
    pub fn frame(&mut self, bounds: &Aabb, aspect: f32) {
        let radius = (bounds.extent().length() * 0.5).max(1e-3);
        let half_fov = (self.fov_y * 0.5).min((self.fov_y * 0.5).tan().atan2(1.0 / aspect.max(1e-4)).max(1e-3));
        self.target = bounds.centre();
        self.distance = radius / half_fov.sin() * 1.05;
    }

    fn clamp(&mut self) {
        self.pitch = self.pitch.clamp(-PITCH_LIMIT, PITCH_LIMIT);
        self.distance = if self.distance.is_finite() { self.distance.max(MIN_DISTANCE) } else { 6.0 };
        if !self.yaw.is_finite() {
            self.yaw = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_eye_orbits_the_target_at_its_distance() {
        let c = OrbitCamera::new(Vec3::new(1.0, 2.0, 3.0), 0.0, 0.0, 5.0);
        assert!(c.eye().abs_diff_eq(Vec3::new(1.0, 2.0, 8.0), 1e-5));
        let c = OrbitCamera::new(Vec3::ZERO, std::f32::consts::FRAC_PI_2, 0.0, 2.0);
        assert!(c.eye().abs_diff_eq(Vec3::new(2.0, 0.0, 0.0), 1e-5));
        // The target projects to the centre of the screen.
        let clip = c.view_projection(1.5, 1.0) * Vec3::ZERO.extend(1.0);
        assert!((clip.x / clip.w).abs() < 1e-5 && (clip.y / clip.w).abs() < 1e-5);
        let z = clip.z / clip.w;
        assert!((0.0..=1.0).contains(&z), "wgpu depth range: {z}");
    }

    #[test]
    fn orbit_clamps_pitch_and_dolly_stays_positive() {
        let mut c = OrbitCamera::default();
        c.orbit(Vec2::new(0.0, 1e6), 100.0);
        assert!(c.pitch <= PITCH_LIMIT);
        c.dolly(0.0);
        c.dolly(f32::NAN);
        assert!(c.distance > 0.0);
        c.dolly(0.5);
        assert!((c.distance - 3.0).abs() < 1e-5);
    }

    #[test]
    fn pan_moves_the_target_in_the_view_plane() {
        let mut c = OrbitCamera::new(Vec3::ZERO, 0.0, 0.0, 10.0);
        c.pan(Vec2::new(-100.0, 0.0), 100.0);
        // Looking down -Z, dragging left moves the target to +X.
        assert!(c.target.x > 0.0 && c.target.y.abs() < 1e-5 && c.target.z.abs() < 1e-5);
    }

    #[test]
    fn framing_puts_the_whole_box_in_view() {
        let bounds = Aabb { min: Vec3::new(-4.0, 0.0, -1.0), max: Vec3::new(6.0, 3.0, 1.0) };
        for aspect in [0.5, 1.0, 2.0] {
            let mut c = OrbitCamera::default();
            c.frame(&bounds, aspect);
            assert!(c.target.abs_diff_eq(bounds.centre(), 1e-5));
            let vp = c.view_projection(aspect, bounds.extent().length() * 0.5);
            for corner in 0..8 {
                let p = Vec3::new(
                    if corner & 1 == 0 { bounds.min.x } else { bounds.max.x },
                    if corner & 2 == 0 { bounds.min.y } else { bounds.max.y },
                    if corner & 4 == 0 { bounds.min.z } else { bounds.max.z },
                );
                let clip = vp * p.extend(1.0);
                let ndc = clip.truncate() / clip.w;
                assert!(
                    ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0 && (0.0..=1.0).contains(&ndc.z),
                    "aspect {aspect}: {ndc}"
                );
            }
        }
    }
}
