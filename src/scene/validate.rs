//! `Scene::validate`: every number a user or a file can set is checked
//! against its range in the field table, and each problem names the field
//! it is in.

use thiserror::Error;

use super::fields;
use super::{MAX_LIGHTS, Scene};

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

impl Scene {
    /// Checks every field and the number of lights; the error lists each
    /// invalid one by its path.
    pub fn validate(&self) -> Result<(), InvalidScene> {
        let count = self.lights.len();
        let lights = (!(1..=MAX_LIGHTS).contains(&count)).then(|| FieldProblem {
            field: "lights".to_owned(),
            problem: format!("must hold 1 to {MAX_LIGHTS} lights (got {count})"),
        });
        let problems: Vec<FieldProblem> = lights
            .into_iter()
            .chain(fields::problems(self).into_iter().map(|(field, problem)| FieldProblem { field, problem }))
            .collect();
        if problems.is_empty() { Ok(()) } else { Err(InvalidScene { problems }) }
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
    fn a_scene_holds_one_to_eight_lights() {
        let mut scene = Scene::default();
        scene.lights.clear();
        let err = scene.validate().unwrap_err();
        assert_eq!((err.problems[0].field.as_str(), err.problems.len()), ("lights", 1), "{err}");
        scene.lights = vec![crate::scene::Light::default(); 9];
        assert!(scene.validate().unwrap_err().to_string().contains("1 to 8 lights (got 9)"));
        scene.lights.truncate(8);
        scene.lights[7].intensity = -1.0;
        assert_eq!(scene.validate().unwrap_err().problems[0].field, "lights[7].intensity");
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
        scene.lights[0].position.x = f32::INFINITY;
        let fields: Vec<String> = scene.validate().unwrap_err().problems.into_iter().map(|p| p.field).collect();
        assert_eq!(fields, ["lights[0].position.x", "camera.distance"]);
    }
}
