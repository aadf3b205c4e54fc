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

impl Camera {
    /// A camera that shows the whole default shape of `kind`.
    pub fn framing(kind: ShapeKind) -> Self {
        let (yaw_deg, pitch_deg, distance) = match kind {
            ShapeKind::Tube => (-60.0, 42.0, 4.4),
            ShapeKind::Sphere => (-60.0, 20.0, 4.0),
            ShapeKind::Plane => (-75.0, 50.0, 3.2),
        };
        Self { target: Vec3::ZERO, yaw_deg, pitch_deg, distance, fov_y_deg: 40.0 }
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
