//! The hard cases of shadows: a light grazing the tube (where a shadow map
//! breeds acne), a point light inside the tube's coils (a cube of six
//! views), a light on the surface itself, and a model whose faces are
//! doubled (coincident depths in the map). Each is compared with the f64
//! reference's ray-cast shadows.

use glam::{DVec2, Vec3};

use super::hard_cases::{HardCase, case};
use crate::scene::{Light, LightKind, LightSpace, ModelShape, Scene, Shape, ShapeKind};

/// The seed tube lit only by `light`, which casts shadows.
fn lit_by(light: Light) -> Scene {
    Scene { lights: vec![Light { shadow: true, ..light }], ..Scene::default() }
}

/// The torus knot with every triangle twice (the second copy coincident).
fn doubled_knot() -> Scene {
    let mut data = crate::geometry::model_samples::torus_knot(180, 10);
    let copy = data.indices.clone();
    data.indices.extend(copy);
    let stored = std::sync::Arc::new(crate::model::StoredModel::new(data));
    let mut scene = Scene::with_shape(ShapeKind::Model);
    scene.shape = Shape::Model(ModelShape::of(&stored));
    scene.camera = scene.framed_camera(1.0);
    scene.lights[0].shadow = true;
    scene
}

/// The shadow cases, in the order the report lists them.
pub(super) fn shadow_cases() -> Vec<HardCase> {
    let grazing = lit_by(Light {
        kind: LightKind::Directional,
        position: Vec3::new(1.0, 0.3, 0.04),
        space: LightSpace::World,
        ..Light::default()
    });
    // The centre of the torus the curve winds around: coils on every side.
    let inside = lit_by(Light { position: Vec3::ZERO, space: LightSpace::World, ..Light::default() });
    let surface = crate::geometry::Surface::new(&Scene::default().shape);
    let on = surface.eval(DVec2::new(0.2, 0.3)).position.as_vec3();
    let on_surface = lit_by(Light { position: on, space: LightSpace::World, ..Light::default() });
    vec![
        HardCase {
            flip_bound: 0.03,
            ..case(
                "shadow: light grazing the tube",
                "a normal offset of a texel, more as the light grazes (up to 16), plus slope-scaled depth bias: no acne band on the lit faces",
                grazing,
            )
        },
        HardCase {
            flip_bound: 0.03,
            ..case(
                "shadow: point light inside the coils",
                "a light inside the bounding sphere gets six 90° cube faces; each lookup takes the face that holds the point",
                inside,
            )
        },
        HardCase {
            flip_bound: 0.05,
            ..case(
                "shadow: light on the surface",
                "L → 0 where the light touches: normalize falls back to N; the cube's near plane is 10⁻⁴ of the radius",
                on_surface,
            )
        },
        HardCase {
            flip_bound: 0.03,
            ..case(
                "shadow: model with coincident faces",
                "each triangle twice: both copies write the same depth; the lookup's offset keeps the surface out of its own shadow",
                doubled_knot(),
            )
        },
    ]
}
