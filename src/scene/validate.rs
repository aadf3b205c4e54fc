//! `Scene::validate`: every number a user or a file can set is checked, and
//! each problem names the field it is in.

use glam::{Vec2, Vec3};
use thiserror::Error;

use super::{Material, Plane, Scene, Shape, Sphere, Tube};
use crate::scene::camera::MAX_PITCH_DEG;

/// Largest segment count along any grid direction.
pub const MAX_SEGMENTS: u32 = 1 << 16;
/// Largest shininess exponent accepted.
pub const MAX_SHININESS: f32 = 1.0e4;
/// Largest color or reflectance component accepted (HDR values allowed).
pub const MAX_COLOR: f32 = 1.0e3;
/// Largest magnitude of a length, position or tiling factor.
pub const MAX_MAGNITUDE: f32 = 1.0e6;
/// Smallest Auto tessellation target, pixels (finer asks for more than any mesh limit gives).
pub const MIN_TARGET_PX: f32 = 0.05;
/// Largest Auto tessellation target, pixels.
pub const MAX_TARGET_PX: f32 = 50.0;

/// One invalid value: where it is and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldProblem {
    /// Path of the field, e.g. `materials[1].shininess`.
    pub field: String,
    /// What is wrong, e.g. `must be finite (got NaN)`.
    pub problem: String,
}

/// The list of problems that make a scene invalid.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("{}", render(.problems))]
pub struct InvalidScene {
    /// Every problem found, in field order.
    pub problems: Vec<FieldProblem>,
}

fn render(problems: &[FieldProblem]) -> String {
    let lines: Vec<String> = problems.iter().map(|p| format!("field `{}`: {}", p.field, p.problem)).collect();
    lines.join("; ")
}

/// Collects problems while walking a scene.
#[derive(Default)]
struct Checker {
    problems: Vec<FieldProblem>,
}

impl Checker {
    fn fail(&mut self, field: &str, problem: String) {
        self.problems.push(FieldProblem { field: field.to_owned(), problem });
    }

    fn range(&mut self, field: &str, value: f32, min: f32, max: f32) {
        if !value.is_finite() {
            self.fail(field, format!("must be finite (got {value})"));
        } else if value < min || value > max {
            self.fail(field, format!("must be in [{min}, {max}] (got {value})"));
        }
    }

    fn positive(&mut self, field: &str, value: f32, max: f32) {
        self.range(field, value, 0.0, max);
        if value == 0.0 {
            self.fail(field, "must be greater than 0".to_owned());
        }
    }

    fn vec3(&mut self, field: &str, v: Vec3, min: f32, max: f32) {
        for (axis, value) in ["x", "y", "z"].iter().zip(v.to_array()) {
            self.range(&format!("{field}.{axis}"), value, min, max);
        }
    }

    fn vec2(&mut self, field: &str, v: Vec2, min: f32, max: f32) {
        for (axis, value) in ["x", "y"].iter().zip(v.to_array()) {
            self.range(&format!("{field}.{axis}"), value, min, max);
        }
    }

    fn color(&mut self, field: &str, v: Vec3) {
        self.vec3(field, v, 0.0, MAX_COLOR);
    }

    fn segments(&mut self, field: &str, value: u32) {
        if !(3..=MAX_SEGMENTS).contains(&value) {
            self.fail(field, format!("must be in [3, {MAX_SEGMENTS}] (got {value})"));
        }
    }

    fn material(&mut self, field: &str, m: &Material) {
        self.color(&format!("{field}.ambient"), m.ambient);
        self.color(&format!("{field}.diffuse"), m.diffuse);
        self.color(&format!("{field}.specular"), m.specular);
        self.range(&format!("{field}.shininess"), m.shininess, 0.0, MAX_SHININESS);
    }

    fn shape(&mut self, shape: &Shape) {
        match shape {
            Shape::Tube(t) => self.tube("shape.Tube", t),
            Shape::Sphere(s) => self.sphere("shape.Sphere", s),
            Shape::Plane(p) => self.plane("shape.Plane", p),
            Shape::Model(m) => self.range("shape.Model.crease_angle_deg", m.crease_angle_deg, 0.0, 180.0),
        }
    }

    fn tube(&mut self, path: &str, t: &Tube) {
        let m = MAX_MAGNITUDE;
        for (name, turns) in [("p", t.p), ("q", t.q)] {
            if turns > 64 {
                self.fail(&format!("{path}.{name}"), format!("must be at most 64 (got {turns})"));
            }
        }
        self.range(&format!("{path}.a"), t.a, 0.0, m);
        self.range(&format!("{path}.b"), t.b, 0.0, m);
        self.positive(&format!("{path}.radius"), t.radius, m);
        self.segments(&format!("{path}.segments_along"), t.segments_along);
        self.segments(&format!("{path}.segments_around"), t.segments_around);
    }

    fn sphere(&mut self, path: &str, s: &Sphere) {
        self.positive(&format!("{path}.radius"), s.radius, MAX_MAGNITUDE);
        self.segments(&format!("{path}.segments_around"), s.segments_around);
        self.segments(&format!("{path}.segments_pole_to_pole"), s.segments_pole_to_pole);
    }

    fn plane(&mut self, path: &str, p: &Plane) {
        self.positive(&format!("{path}.size"), p.size, MAX_MAGNITUDE);
        self.segments(&format!("{path}.segments"), p.segments);
    }
}

impl Scene {
    /// Checks every field; the error lists each invalid one by its path.
    pub fn validate(&self) -> Result<(), InvalidScene> {
        let mut c = Checker::default();
        let m = MAX_MAGNITUDE;
        c.shape(&self.shape);
        c.tube("shape_memory.tube", &self.shape_memory.tube);
        c.sphere("shape_memory.sphere", &self.shape_memory.sphere);
        c.plane("shape_memory.plane", &self.shape_memory.plane);
        c.material("materials[0]", &self.materials[0]);
        c.material("materials[1]", &self.materials[1]);
        c.vec3("light.position", self.light.position, -m, m);
        c.color("light.color", self.light.color);
        c.color("ambient_light", self.ambient_light);
        c.vec2("texture_transform.scale", self.texture_transform.scale, -m, m);
        c.vec2("texture_transform.offset", self.texture_transform.offset, -m, m);
        c.range("texture_transform.rotation_deg", self.texture_transform.rotation_deg, -m, m);
        c.vec3("model_scale", self.model_scale, -m, m);
        c.vec3("camera.target", self.camera.target, -m, m);
        c.range("camera.yaw_deg", self.camera.yaw_deg, -m, m);
        c.range("camera.pitch_deg", self.camera.pitch_deg, -MAX_PITCH_DEG, MAX_PITCH_DEG);
        c.positive("camera.distance", self.camera.distance, m);
        c.range("camera.fov_y_deg", self.camera.fov_y_deg, 1.0, 170.0);
        if ![1, 4].contains(&self.quality.msaa) {
            c.fail("quality.msaa", format!("must be 1 or 4 (got {})", self.quality.msaa));
        }
        if let Some(target) = self.quality.tessellation.target_px() {
            c.range("quality.tessellation.Auto.target_px", target, MIN_TARGET_PX, MAX_TARGET_PX);
        }
        if c.problems.is_empty() { Ok(()) } else { Err(InvalidScene { problems: c.problems }) }
    }
}

#[cfg(test)]
mod tests {
    use crate::scene::{Scene, ShapeKind};

    #[test]
    fn defaults_are_valid() {
        for kind in ShapeKind::ALL {
            assert_eq!(Scene::with_shape(kind).validate(), Ok(()));
        }
    }

    #[test]
    fn nan_shininess_names_the_field() {
        let mut scene = Scene::default();
        scene.materials[1].shininess = f32::NAN;
        let err = scene.validate().unwrap_err();
        assert_eq!(err.problems.len(), 1);
        assert_eq!(err.problems[0].field, "materials[1].shininess");
        assert!(err.to_string().contains("must be finite"), "{err}");
    }

    #[test]
    fn negative_color_and_bad_resolution_are_both_reported() {
        let mut scene = Scene::default();
        scene.materials[0].diffuse.y = -0.5;
        scene.shape = scene.shape.with_resolution(2, 32);
        let fields: Vec<String> = scene.validate().unwrap_err().problems.into_iter().map(|p| p.field).collect();
        assert_eq!(fields, ["shape.Tube.segments_along", "materials[0].diffuse.y"]);
    }

    #[test]
    fn zero_distance_and_infinite_light_are_rejected() {
        let mut scene = Scene::default();
        scene.camera.distance = 0.0;
        scene.light.position.x = f32::INFINITY;
        let fields: Vec<String> = scene.validate().unwrap_err().problems.into_iter().map(|p| p.field).collect();
        assert_eq!(fields, ["light.position.x", "camera.distance"]);
    }
}
