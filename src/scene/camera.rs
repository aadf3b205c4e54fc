//! The orbit camera: a target, yaw and pitch around it, a distance and a field of view.

use glam::{DMat4, DVec3, Vec3};
use serde::{Deserialize, Serialize};

use super::ShapeKind;

/// An orbit camera around `target`, with world +Z up.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    /// The point the camera looks at and orbits around.
    pub target: Vec3,
    /// Rotation around the world Z axis, degrees.
    pub yaw_deg: f32,
    /// Elevation above the XY plane, degrees, within ±89.
    pub pitch_deg: f32,
    /// Distance from the eye to `target`.
    pub distance: f32,
    /// Vertical field of view, degrees.
    pub fov_y_deg: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Self::framing(ShapeKind::Tube)
    }
}

/// The largest pitch the orbit allows; beyond it the view direction would meet the up axis.
pub const MAX_PITCH_DEG: f32 = 89.0;

/// How much larger than the bounding sphere a framed view is (room around it).
const FRAME_MARGIN: f64 = 1.08;

/// The standard views (Blender's numpad 1, 3 and 7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StandardView {
    /// Looking along +Y (from −Y), Z up.
    Front,
    /// Looking along −X (from +X), Z up.
    Side,
    /// Looking down −Z.
    Top,
}

impl Camera {
    /// A camera that shows the whole default shape of `kind`.
    pub fn framing(kind: ShapeKind) -> Self {
        let (yaw_deg, pitch_deg, distance) = match kind {
            ShapeKind::Tube => (-60.0, 42.0, 4.4),
            ShapeKind::Sphere | ShapeKind::Model => (-60.0, 20.0, 4.0),
            ShapeKind::Plane => (-75.0, 50.0, 3.2),
        };
        Self { target: Vec3::ZERO, yaw_deg, pitch_deg, distance, fov_y_deg: 40.0 }
    }

    /// [`Camera::framing`] at the distance where a sphere of `radius` around
    /// the target fits the view at `aspect` (width / height), with a margin.
    pub fn framed(kind: ShapeKind, radius: f32, aspect: f32) -> Self {
        let mut camera = Self::framing(kind);
        camera.frame(radius, aspect);
        camera
    }

    /// Moves the eye along its line of sight (and the target to the origin)
    /// so that a sphere of `radius` around the origin fits the view at
    /// `aspect`: the narrower of the vertical and horizontal fields decides.
    pub fn frame(&mut self, radius: f32, aspect: f32) {
        let half_v = f64::from(self.fov_y_deg).to_radians() / 2.0;
        let aspect = f64::from(aspect).clamp(1e-3, 1e3);
        let half_h = (half_v.tan() * aspect).atan();
        let half = half_v.min(half_h);
        let radius = f64::from(radius).clamp(1e-4, 1e5);
        self.target = Vec3::ZERO;
        self.distance = (radius * FRAME_MARGIN / half.sin()) as f32;
    }

    /// Turns the camera to a standard view, keeping target and distance.
    pub fn look_from(&mut self, view: StandardView) {
        (self.yaw_deg, self.pitch_deg) = match view {
            StandardView::Front => (-90.0, 0.0),
            StandardView::Side => (0.0, 0.0),
            StandardView::Top => (-90.0, MAX_PITCH_DEG),
        };
    }

    /// Moves the target (and the eye with it) in the view plane by a drag of
    /// `dx`, `dy` pixels in a view `height` pixels tall: the point under the
    /// cursor at the target's depth follows the cursor.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        let view = self.view_matrix();
        let right = DVec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x);
        let up = DVec3::new(view.x_axis.y, view.y_axis.y, view.z_axis.y);
        let world_per_pixel = 2.0 * f64::from(self.distance) * (f64::from(self.fov_y_deg).to_radians() / 2.0).tan()
            / f64::from(height.max(1.0));
        let shift = (-right * f64::from(dx) + up * f64::from(dy)) * world_per_pixel;
        self.target = (self.target.as_dvec3() + shift).as_vec3();
    }

    /// The eye position in world coordinates.
    pub fn eye(&self) -> DVec3 {
        let yaw = f64::from(self.yaw_deg).to_radians();
        let pitch = f64::from(self.pitch_deg).to_radians();
        let dir = DVec3::new(pitch.cos() * yaw.cos(), pitch.cos() * yaw.sin(), pitch.sin());
        self.target.as_dvec3() + f64::from(self.distance) * dir
    }

    /// The world-to-view matrix (right-handed, eye looks down −Z as in the seed).
    pub fn view_matrix(&self) -> DMat4 {
        DMat4::look_at_rh(self.eye(), self.target.as_dvec3(), DVec3::Z)
    }

    /// Distance of the near plane: a fixed fraction of the orbit distance.
    ///
    /// The projection is reversed-Z with an infinite far plane, so depth
    /// precision does not depend on a far distance and a small near is cheap.
    pub fn near(&self) -> f64 {
        f64::from(self.distance) * 1e-3
    }

    /// The view-to-clip matrix: reversed-Z, infinite far plane, depth in [0, 1].
    pub fn projection(&self, aspect: f64) -> DMat4 {
        DMat4::perspective_infinite_reverse_rh(f64::from(self.fov_y_deg).to_radians(), aspect, self.near())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest |NDC x| and |NDC y| of the points of a sphere of `radius` around the origin.
    fn extent(camera: &Camera, radius: f64, aspect: f64) -> f64 {
        let clip = camera.projection(aspect) * camera.view_matrix();
        let mut most: f64 = 0.0;
        for i in 0..64 {
            for j in 0..32 {
                let (phi, theta) = (i as f64 / 64.0 * std::f64::consts::TAU, j as f64 / 31.0 * std::f64::consts::PI);
                let p = DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()) * radius;
                let c = clip * p.extend(1.0);
                most = most.max((c.x / c.w).abs()).max((c.y / c.w).abs());
            }
        }
        most
    }

    #[test]
    fn a_framed_sphere_fits_wide_and_tall_views() {
        for aspect in [0.5_f32, 1.0, 1.6, 3.0] {
            for radius in [0.1_f32, 1.5, 40.0] {
                let camera = Camera::framed(ShapeKind::Tube, radius, aspect);
                let most = extent(&camera, f64::from(radius), f64::from(aspect));
                assert!(most < 1.0 && most > 0.7, "aspect {aspect}, radius {radius}: fills {most} of the view");
            }
        }
    }

    #[test]
    fn panning_moves_the_target_in_the_view_plane() {
        let mut camera = Camera::framing(ShapeKind::Sphere);
        let before = camera;
        camera.pan(100.0, 0.0, 500.0);
        let moved = camera.target - before.target;
        assert!(moved.length() > 0.1);
        let forward = (before.target.as_dvec3() - before.eye()).normalize().as_vec3();
        assert!(moved.dot(forward).abs() < 1e-5, "stays at the same depth");
        assert_eq!((camera.yaw_deg, camera.distance), (before.yaw_deg, before.distance));
        camera.look_from(StandardView::Top);
        assert_eq!(camera.pitch_deg, MAX_PITCH_DEG);
    }
}
