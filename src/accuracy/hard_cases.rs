//! The hard-case catalogue: named scenes where naive math breaks (zero
//! vectors, vanishing curvature, poles, extreme scales and exponents), each
//! with what phongmix does about it and the FLIP bound its render must meet.

use glam::{DVec2, Vec2, Vec3};

use crate::geometry;
use crate::mask::{BlendLayers, BlendMask, Brush, DEFAULT_DENSITY, PaintLayer};
use crate::scene::{Camera, LightSpace, Plane, Scene, Shape, ShapeKind, Sphere, TextureTransform, Tube, TubeFrame};

/// One hard case.
#[derive(Clone, Debug)]
pub struct HardCase {
    /// Short name (also the CLI's row label).
    pub name: &'static str,
    /// What phongmix does about it.
    pub handling: &'static str,
    /// The scene.
    pub scene: Scene,
    /// The blend mask.
    pub mask: BlendMask,
    /// The surface's paint layer, if the case paints one.
    pub paint: Option<PaintLayer>,
    /// Largest mean FLIP against the f64 reference the GPU image may have.
    pub flip_bound: f32,
    /// True when the renderer must refuse the scene with an error instead of drawing it.
    pub must_refuse: bool,
    /// What the image must show, so a NaN check or a FLIP bound is never
    /// passed by an empty picture.
    pub drawn: Drawn,
}

/// How much of the image a hard case must cover (GPU and reference alike).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drawn {
    /// At least this fraction of the pixels differ from the background.
    AtLeast(f32),
    /// At least `at_least` of the pixels differ from the background, and
    /// their luminance varies (standard deviation ≥ `spread`): not a flat fill.
    Varied {
        /// Fraction of pixels that must be covered.
        at_least: f32,
        /// Smallest standard deviation of pixel luminance (0…1).
        spread: f32,
    },
    /// No pixel may differ from the background, for the reason given.
    Nothing(&'static str),
}

/// A case with the usual bound (FLIP 0.05) and coverage (2 % drawn).
pub(super) fn case(name: &'static str, handling: &'static str, scene: Scene) -> HardCase {
    let drawn = Drawn::AtLeast(0.02);
    let mask = BlendMask::default();
    HardCase { name, handling, scene, mask, paint: None, flip_bound: 0.05, must_refuse: false, drawn }
}

impl HardCase {
    /// The pattern and the paint layer, as the renderers take them.
    pub fn layers(&self) -> BlendLayers<'_> {
        BlendLayers { pattern: &self.mask, paint: self.paint.as_ref() }
    }
}

fn tube(tube: Tube) -> Scene {
    Scene { shape: Shape::Tube(tube), ..Scene::default() }
}

fn looking_at(mut scene: Scene, target: Vec3, distance: f32) -> Scene {
    scene.camera = Camera { target, distance, ..scene.camera };
    scene
}

/// The tube scaled by `k` (curve, radius and camera distance alike).
fn scaled_tube(k: f32) -> Scene {
    let t = Tube::default();
    let mut scene = tube(Tube { a: t.a * k, b: t.b * k, radius: t.radius * k, ..t });
    scene.camera.distance *= k;
    for light in &mut scene.lights {
        light.position *= k;
    }
    scene
}

/// A float mask with β from −1 to 2 (clamped when shading).
fn out_of_range_mask() -> BlendMask {
    let values = (0..64 * 64).map(|i| ((i % 64) as f32 / 63.0) * 3.0 - 1.0).collect();
    BlendMask::from_values(64, 64, values)
}

fn curve_cases() -> Vec<HardCase> {
    let inflection = Tube { p: 1, q: 2, a: 1.0, b: 0.2, ..Tube::default() };
    vec![
        case(
            "Frenet inflection (p=1, q=2, b=0.2), auto frame",
            "the curvature vanishes and the Frenet normal flips; Auto switches to the twist-corrected rotation-minimizing frame",
            tube(inflection),
        ),
        HardCase {
            flip_bound: 0.1,
            ..case(
                "Frenet inflection, Frenet frame forced",
                "finite (fallback perpendicular where C′×C″ = 0) but the disc turns half a turn: visible seam",
                tube(Tube { frame: TubeFrame::Frenet, ..inflection }),
            )
        },
        case(
            "near-straight spiral (a=100, b=0)",
            "curvature 0.01: Frenet well defined; seen up close",
            looking_at(
                tube(Tube { p: 1, q: 0, a: 100.0, b: 0.0, radius: 0.3, ..Tube::default() }),
                Vec3::new(100.0, 0.0, 0.0),
                3.0,
            ),
        ),
        case(
            "p = 0 (a circle in a vertical plane)",
            "a circle: ordinary Frenet frame",
            tube(Tube { p: 0, q: 1, ..Tube::default() }),
        ),
        case("q = 0 (a flat ring)", "a circle: ordinary Frenet frame", tube(Tube { p: 1, q: 0, ..Tube::default() })),
        case(
            "b = 0 (the core circle)",
            "a circle: ordinary Frenet frame",
            tube(Tube { p: 1, q: 5, b: 0.0, ..Tube::default() }),
        ),
        HardCase {
            flip_bound: 0.0,
            drawn: Drawn::Nothing("every ring sits at the same point, so every triangle has zero area"),
            ..case(
                "p = q = 0 (the curve is a point)",
                "C′ = 0 everywhere: the tangent falls back to +X, the frame to a perpendicular; zero-area triangles, nothing NaN",
                tube(Tube { p: 0, q: 0, ..Tube::default() }),
            )
        },
        case(
            "N = 3, M = 3",
            "the coarsest grid validation allows: a triangular tube",
            tube(Tube { segments_along: 3, segments_around: 3, ..Tube::default() }),
        ),
    ]
}

/// The sphere `base` (its one light on the surface) under all eight lights:
/// the seed's, a directional light of zero direction, world and view
/// directional lights, coloured point lights and a bright one.
fn eight_lights(base: &Scene) -> Scene {
    use crate::scene::{Light, LightKind};
    let mut scene = base.clone();
    let directional =
        |position: Vec3, space| Light { kind: LightKind::Directional, position, space, ..Light::default() };
    let point = |position: Vec3, color: Vec3, intensity| Light { position, color, intensity, ..Light::default() };
    scene.lights.extend([
        Light::default(),
        directional(Vec3::ZERO, LightSpace::View),
        directional(Vec3::new(-1.0, 0.5, -2.0), LightSpace::World),
        directional(Vec3::new(0.0, -1.0, 0.2), LightSpace::View),
        point(Vec3::new(-3.0, 1.0, 0.5), Vec3::new(1.0, 0.4, 0.1), 0.7),
        point(Vec3::new(0.0, -4.0, -1.0), Vec3::new(0.1, 0.4, 1.0), 0.5),
        point(Vec3::new(1.0, 1.0, 8.0), Vec3::ONE, 900.0),
    ]);
    scene
}

fn shading_cases() -> Vec<HardCase> {
    let mut pole = Scene::with_shape(ShapeKind::Sphere);
    pole.shape = Shape::Sphere(Sphere { segments_around: 4096, segments_pole_to_pole: 2048, ..Sphere::default() });
    pole.camera.pitch_deg = 80.0;
    let mut light_on_surface = Scene::with_shape(ShapeKind::Sphere);
    light_on_surface.lights[0].position = light_on_surface.camera.eye().as_vec3().normalize();
    light_on_surface.lights[0].space = LightSpace::World;
    let eye_on_surface = looking_at(Scene::with_shape(ShapeKind::Sphere), Vec3::ZERO, 1.0);
    // Inside the tube on its centre line, looking along it: the inner wall
    // recedes over many tiles of the mask, so both materials show.
    let curve = crate::geometry::ToroidalSpiral::of(&Tube::default());
    let (eye, ahead) = (curve.position(0.0), curve.position(0.03));
    let back = (eye - ahead).normalize();
    let mut eye_inside = looking_at(Scene::default(), ahead.as_vec3(), (eye - ahead).length() as f32);
    eye_inside.camera.yaw_deg = back.y.atan2(back.x).to_degrees() as f32;
    eye_inside.camera.pitch_deg = back.z.asin().to_degrees() as f32;
    let eight_lights = eight_lights(&light_on_surface);
    let mut shininess_zero = Scene::default();
    shininess_zero.materials.iter_mut().for_each(|m| m.shininess = 0.0);
    let mut shininess_max = Scene::default();
    shininess_max.materials.iter_mut().for_each(|m| m.shininess = 1.0e4);
    vec![
        case(
            "sphere poles at 4096 × 2048",
            "∂P/∂φ vanishes at the poles: the tangent is its limit along each meridian; degenerate tangents fall back to Duff's basis in the shader",
            pole,
        ),
        case(
            "light on the surface",
            "L → 0 at that point: normalize falls back to N (fully lit), never 0/0",
            light_on_surface,
        ),
        HardCase {
            flip_bound: 0.1,
            ..case(
                "eye on the surface",
                "V → 0 where the eye touches: falls back to N; reversed-Z keeps depth at near = distance/1000",
                eye_on_surface,
            )
        },
        HardCase {
            flip_bound: 0.03,
            drawn: Drawn::Varied { at_least: 0.9, spread: 0.02 },
            ..case(
                "eye inside the tube, looking along it",
                "back faces drawn (no culling), V finite everywhere; the inner wall (lit from outside: ambient only) fills the view with both materials",
                eye_inside,
            )
        },
        HardCase {
            flip_bound: 0.1,
            ..case(
                "eight lights, one with no direction",
                "the light loop's full length: a directional light of zero direction comes along N, a point light on the surface falls back to N, HDR intensities sum without overflow",
                eight_lights,
            )
        },
        HardCase {
            flip_bound: 0.1,
            ..case(
                "shininess 0",
                "pow(0, 0) defined: constant specular where the light faces the surface (a hard step at the terminator, where GPU and reference differ by a pixel)",
                shininess_zero,
            )
        },
        case("shininess 10⁴", "a pinpoint highlight; pow of a number ≤ 1 never overflows", shininess_max),
        HardCase {
            mask: out_of_range_mask(),
            ..case(
                "β outside [0, 1] (float mask −1…2)",
                "the R16Float texture keeps the values; β is clamped before mixing",
                Scene::default(),
            )
        },
    ]
}

fn scale_cases() -> Vec<HardCase> {
    let mut tiling = Scene::with_shape(ShapeKind::Plane);
    tiling.texture_transform =
        TextureTransform { scale: Vec2::splat(1.0e5), offset: Vec2::new(12345.678, -9876.5), rotation_deg: 0.0 };
    let flat = Scene { model_scale: Vec3::new(1.0, 1.0, 0.0), ..Scene::default() };
    let giant_plane = |size: f32, pitch_deg: f32| {
        let mut scene = Scene::with_shape(ShapeKind::Plane);
        scene.shape = Shape::Plane(Plane { size, segments: 3 });
        scene.camera.pitch_deg = pitch_deg;
        scene.camera.distance = 0.001 / pitch_deg.to_radians().sin();
        scene
    };
    let mut too_large = Scene::default();
    too_large.shape = too_large.shape.with_resolution(65536, 65536);
    vec![
        HardCase {
            flip_bound: 0.25,
            ..case(
                "tiling 10⁵ with offset 12345.678",
                "the offset is reduced modulo 1 in f64; the mask aliases (10⁵ tiles on 16 segments): the bound only checks stability",
                tiling,
            )
        },
        HardCase {
            flip_bound: 0.12,
            ..case(
                "zero model scale on z",
                "the cofactor normal matrix stays finite: the flattened tube gets the plane's normal (its coplanar layers z-fight, differently in GPU and reference)",
                flat,
            )
        },
        case(
            "huge scene (a = 10⁴)",
            "reversed-Z with an infinite far plane: depth precision does not depend on the scale",
            scaled_tube(1.0e4),
        ),
        case("tiny scene (a = 10⁻⁴)", "the same: near = distance/1000 scales with the scene", scaled_tube(1.0e-4)),
        case(
            "plane 10⁵ in 3 segments, eye 0.001 above, looking down",
            "cells 10⁷× the eye's height are clipped to the view in f64 first: f32 clipping lost half the plane",
            giant_plane(1.0e5, 89.0),
        ),
        case(
            "plane 10⁶ in 3 segments, eye 0.001 above, toward the horizon",
            "the same at a grazing view: the horizon is where the reference puts it",
            giant_plane(1.0e6, 5.0),
        ),
        HardCase {
            must_refuse: true,
            ..case(
                "N × M = 65536² (past the buffer limit)",
                "refused before anything is built, with the sizes and the device's limit",
                too_large,
            )
        },
    ]
}

/// A paint layer on `shape` with one hard stamp at texel `at`, painted as the editor paints.
fn stamped(shape: &Shape, at: (f32, f32), radius: f32) -> PaintLayer {
    let (w, h) = geometry::paint_layer_size(shape, DEFAULT_DENSITY);
    let mut layer = PaintLayer::empty(w, h);
    // Refused by a tiny memory budget: the case is drawn unpainted (and fails its coverage).
    if let Ok(atlas) = geometry::surface_atlas(shape, &layer) {
        let brush = Brush { radius, hardness: 0.8, ..Brush::default() };
        layer.paint_stroke_on_surface(&atlas, &brush, &[at]);
    }
    layer
}

/// The camera looking straight down the surface normal at `uv` from `distance`.
fn facing(mut scene: Scene, uv: DVec2, distance: f32) -> Scene {
    let point = geometry::eval(&scene.shape, uv);
    let n = point.normal.as_vec3();
    scene.camera = Camera {
        target: point.position.as_vec3(),
        distance,
        yaw_deg: n.y.atan2(n.x).to_degrees(),
        pitch_deg: n.z.clamp(-1.0, 1.0).asin().to_degrees().clamp(-89.0, 89.0),
        ..scene.camera
    };
    scene
}

fn paint_cases() -> Vec<HardCase> {
    let tube = facing(Scene::default(), DVec2::ZERO, 0.35);
    let sphere = facing(Scene::with_shape(ShapeKind::Sphere), DVec2::ZERO, 2.5);
    let painted = |case: HardCase, at: fn((u32, u32)) -> (f32, f32), radius: f32| {
        let (w, h) = geometry::paint_layer_size(&case.scene.shape, DEFAULT_DENSITY);
        let paint = Some(stamped(&case.scene.shape, at((w, h)), radius));
        HardCase { paint, drawn: Drawn::Varied { at_least: 0.2, spread: 0.02 }, ..case }
    };
    vec![
        painted(
            case(
                "paint stamp across both tube seams",
                "the stamp's window wraps at u = 0/1 and v = 0/1, each texel once; sampled with repeat on both axes",
                tube,
            ),
            |_| (0.0, 0.0),
            24.0,
        ),
        painted(
            case(
                "paint stamp at the sphere's pole",
                "a whole row of texels meets at the pole: stamps are round on the surface, the layer clamps in v",
                sphere,
            ),
            |(w, _)| (w as f32 * 0.25, 0.0),
            40.0,
        ),
    ]
}

/// Every hard case, in the order the report lists them.
pub fn catalogue() -> Vec<HardCase> {
    let mut all = curve_cases();
    all.extend(shading_cases());
    all.extend(scale_cases());
    all.extend(paint_cases());
    all.extend(super::shadow_cases::shadow_cases());
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_case_is_a_valid_scene() {
        for case in catalogue() {
            assert_eq!(case.scene.validate(), Ok(()), "{}", case.name);
        }
    }
}
