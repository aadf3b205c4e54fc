//! Several lights on the GPU against the f64 reference: three lights (a
//! point light in view space, a directional light in the world, a coloured
//! point light in the world) on the tube, sphere, plane and a model, per
//! fragment in f32 and f16 and per vertex; a light the GPU ignored would
//! fail by far (checked: the reference without any one of them is several
//! bounds away); muted, dark and un-soloed lights are left out of the light
//! loop and change nothing.

use glam::Vec3;

use phongmix::accuracy::image_error;
use phongmix::mask::BlendMask;
use phongmix::scene::{Light, LightKind, LightSpace, Scene, ShapeKind};
use phongmix::shading::{Features, ReferenceOptions, render_reference};

const SIZE: u32 = 256;

/// The three lights every case here uses.
fn three_lights() -> Vec<Light> {
    vec![
        Light::default(),
        Light {
            kind: LightKind::Directional,
            position: Vec3::new(-1.0, -0.6, 0.8),
            color: Vec3::new(0.3, 0.5, 1.0),
            intensity: 0.8,
            space: LightSpace::World,
            ..Light::default()
        },
        Light {
            position: Vec3::new(1.5, -2.5, 1.2),
            color: Vec3::new(1.0, 0.5, 0.2),
            intensity: 1.5,
            space: LightSpace::World,
            ..Light::default()
        },
    ]
}

fn lit(mut scene: Scene) -> Scene {
    scene.lights = three_lights();
    scene
}

fn model_scene() -> Scene {
    lit(crate::support::knot_scene())
}

fn scenes() -> Vec<(&'static str, Scene)> {
    let mut scenes: Vec<(&str, Scene)> =
        ShapeKind::ALL.into_iter().map(|kind| (kind.name(), lit(Scene::with_shape(kind)))).collect();
    scenes.push(("model", model_scene()));
    scenes
}

fn reference(scene: &Scene, mask: &BlendMask) -> image::RgbaImage {
    render_reference(scene, mask, SIZE, SIZE, ReferenceOptions::default()).unwrap().to_rgba8()
}

#[test]
fn three_lights_match_the_reference_per_fragment_and_per_vertex() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    for (name, scene) in scenes() {
        for quality in crate::support::LIGHTING_QUALITIES {
            let bound = 0.01;
            let Some(scene) = crate::support::at_lighting_quality(&offscreen, &scene, quality) else { continue };
            assert_eq!(Features::of(&scene, &mask).lights, 3);
            let gpu = offscreen.render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap_or_else(|e| panic!("{e}"));
            let error = image_error(&reference(&scene, &mask), &gpu).flip_mean;
            println!("{name} {quality}, three lights: FLIP {error:.4} (bound {bound})");
            assert!(error <= bound, "{name} {quality}: FLIP {error} > {bound}");
        }
    }
}

/// The injected bug "a light ignored": the GPU's three-light image against
/// the reference without one of the lights is far outside the bound, for
/// each light, so the comparison above would catch it.
#[test]
fn a_light_the_gpu_ignored_would_fail_the_comparison() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    for (name, scene) in scenes() {
        let gpu = offscreen.render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap_or_else(|e| panic!("{e}"));
        for left_out in 0..3 {
            let mut without = scene.clone();
            without.lights.remove(left_out);
            let error = image_error(&reference(&without, &mask), &gpu).flip_mean;
            println!("{name} without light {}: FLIP {error:.4}", left_out + 1);
            assert!(error > 0.03, "{name}: leaving out light {} shows (FLIP {error})", left_out + 1);
        }
    }
}

/// Muted, dark and un-soloed lights are not in the light loop, and the
/// image is the one of the lights that shine, byte for byte.
#[test]
fn lights_that_do_not_shine_change_nothing() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    let base = lit(Scene::with_shape(ShapeKind::Sphere));
    let only = |keep: &[usize]| {
        let mut s = base.clone();
        s.lights = keep.iter().map(|&k| base.lights[k]).collect();
        s
    };
    let mut muted = base.clone();
    muted.lights[1].muted = true;
    let mut soloed = base.clone();
    soloed.lights[2].solo = true;
    soloed.lights[1].muted = true;
    let mut dark = base.clone();
    dark.lights[0].intensity = 0.0;
    dark.lights.push(Light { color: Vec3::ZERO, ..Light::default() });
    for (name, scene, same_as) in
        [("muted", muted, only(&[0, 2])), ("soloed", soloed, only(&[2])), ("dark", dark, only(&[1, 2]))]
    {
        assert_eq!(Features::of(&scene, &mask), Features::of(&same_as, &mask), "{name}: the same pipeline");
        let a = offscreen.render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap();
        let b = offscreen.render_rgba8(&same_as, &mask, (SIZE, SIZE)).unwrap();
        assert!(a == b, "{name}: the image of the lights that shine");
    }
    let mut none = base.clone();
    none.lights.iter_mut().for_each(|l| l.muted = true);
    let f = Features::of(&none, &mask);
    assert_eq!((f.lights, f.specular), (0, false), "all muted: ambient only");
    let gpu = offscreen.render_rgba8(&none, &mask, (SIZE, SIZE)).unwrap();
    let error = image_error(&reference(&none, &mask), &gpu).flip_mean;
    assert!(error <= 0.01, "ambient only matches the reference: FLIP {error}");
}
