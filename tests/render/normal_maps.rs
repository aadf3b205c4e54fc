//! Normal maps on the GPU against the f64 reference: the shipped
//! hammered-metal-vs-rubber sphere and a normal-mapped model, per fragment
//! in f32 and f16; the injected bug "green channel flipped" fails by far;
//! a flat map changes no pixel; a map leaning up the image lights the side
//! of the surface that is up the texture (the convention, on the exact
//! surface and through MikkTSpace on a mesh of the same surface).

use std::sync::Arc;

use glam::{DVec2, Vec3};

use phongmix::accuracy::image_error;
use phongmix::mask::{BlendLayers, BlendMask, FLAT_TEXEL, NormalMap};
use phongmix::preset::LoadedPreset;
use phongmix::scene::{GreenConvention, LightSpace, NormalMapRef, Scene, ShapeKind};
use phongmix::shading::{Features, ReferenceOptions, render_reference};

const SIZE: (u32, u32) = (256, 192);

/// FLIP the GPU may differ from the reference by, per fragment (f32 and
/// f16): measured 0.0006 (sphere, f32) to 0.0019 (sphere, f16) on lavapipe.
const BOUND: f32 = 0.004;

fn hammered() -> LoadedPreset {
    phongmix::preset::LIBRARY.iter().find(|p| p.name == "hammered-metal-vs-rubber").expect("shipped").load().unwrap()
}

fn reference(scene: &Scene, layers: BlendLayers<'_>) -> image::RgbaImage {
    render_reference(scene, layers, SIZE.0, SIZE.1, ReferenceOptions::default()).unwrap().to_rgba8()
}

/// The sample torus knot with the hammered preset's materials (both maps).
fn mapped_knot(preset: &LoadedPreset) -> Scene {
    let mut scene = crate::support::knot_scene();
    scene.materials = preset.scene.materials.clone();
    scene.texture_transform = phongmix::scene::TextureTransform::tiled(24.0, 2.0);
    scene.camera = scene.framed_camera(SIZE.0 as f32 / SIZE.1 as f32);
    scene
}

fn cases(preset: &LoadedPreset) -> Vec<(&'static str, Scene)> {
    vec![("sphere", preset.scene.clone()), ("model", mapped_knot(preset))]
}

#[test]
fn normal_mapped_sphere_and_model_match_the_reference_in_f32_and_f16() {
    let mut offscreen = crate::support::offscreen();
    let preset = hammered();
    for (name, scene) in cases(&preset) {
        for quality in ["f32", "f16"] {
            let Some(scene) = crate::support::at_lighting_quality(&offscreen, &scene, quality) else { continue };
            assert!(Features::of(&scene, preset.layers()).normal_map, "{name}: the switch is on");
            let gpu = offscreen.render_rgba8(&scene, preset.layers(), SIZE).unwrap_or_else(|e| panic!("{e}"));
            let error = image_error(&reference(&scene, preset.layers()), &gpu).flip_mean;
            println!("{name} {quality}, normal-mapped: FLIP {error:.4} (bound {BOUND})");
            assert!(error <= BOUND, "{name} {quality}: FLIP {error} > {BOUND}");
        }
    }
}

/// The injected bug "the green channel flipped" (the GPU reads the maps
/// with the other convention): the comparison above would catch it.
#[test]
fn a_flipped_green_channel_is_far_outside_the_bound() {
    let mut offscreen = crate::support::offscreen();
    let preset = hammered();
    for (name, scene) in cases(&preset) {
        let mut flipped = scene.clone();
        flipped.materials.iter_mut().for_each(|m| m.normal_map.green = GreenConvention::DirectX);
        let gpu = offscreen.render_rgba8(&flipped, preset.layers(), SIZE).unwrap();
        let error = image_error(&reference(&scene, preset.layers()), &gpu).flip_mean;
        println!("{name}, green flipped: FLIP {error:.4}");
        assert!(error > 3.0 * BOUND, "{name}: a flipped green channel gives FLIP {error}, within reach of {BOUND}");
    }
}

/// A map of exactly (0, 0, 1) everywhere runs the normal-map shader and
/// gives the very pixels of no map at all (the seed's formulas are the
/// special case N = +Z, exactly).
#[test]
fn a_flat_map_changes_no_pixel() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    for kind in ShapeKind::ALL {
        let plain = Scene::with_shape(kind);
        let mut flat = plain.clone();
        let map = NormalMap::from_planes(4, 4, FLAT_TEXEL.map(|c| vec![c; 16]), "flat");
        flat.materials[1].normal_map.image = NormalMapRef::new(Arc::new(map));
        assert!(Features::of(&flat, &mask).normal_map && !Features::of(&plain, &mask).normal_map);
        let a = offscreen.render_rgba32f(&plain, &mask, SIZE).unwrap();
        let b = offscreen.render_rgba32f(&flat, &mask, SIZE).unwrap();
        assert!(a.as_raw() == b.as_raw(), "{}: a flat map moved pixels", kind.name());
    }
}

/// One texel leaning up the image (green > ½, OpenGL), on the plane lit
/// from the top of the texture (+y, v = 0) or from its bottom: up the
/// texture is brighter. The plane's v grows down the image like the
/// texture's rows, so this is the convention itself.
#[test]
fn a_map_leaning_up_the_image_faces_the_top_of_the_texture() {
    let lean = NormalMap::from_planes(1, 1, [vec![0.5], vec![0.8], vec![0.9]], "up");
    let mut scene = Scene::with_shape(ShapeKind::Plane);
    scene.camera.yaw_deg = 0.0;
    scene.camera.pitch_deg = 89.0;
    scene.materials[0].normal_map.image = NormalMapRef::new(Arc::new(lean));
    scene.materials[1] = scene.materials[0].clone();
    let brightness = |y: f32| {
        let mut lit = scene.clone();
        lit.lights[0].position = Vec3::new(0.0, y, 1.0);
        lit.lights[0].space = LightSpace::World;
        let mask = BlendMask::filled(1, 1, 0.0);
        let sample = phongmix::shading::reference_pixel(&lit, &mask, (64, 64), (32, 32)).unwrap().expect("plane");
        assert!((sample.dirs.normal.y > 0.3) && sample.uv.distance(DVec2::splat(0.5)) < 0.05, "{sample:?}");
        let image = render_reference(&lit, &mask, 64, 64, ReferenceOptions::default()).unwrap();
        image.pixels[32 * 64 + 32].x
    };
    let (top, bottom) = (brightness(2.0), brightness(-2.0));
    assert!(top > bottom + 0.1, "lit from the texture's top {top}, from its bottom {bottom}");
}

/// A map is uploaded the first frame that shows it, not again while it
/// stays (a strength edit is a uniform), and once more when it is replaced.
#[test]
fn a_map_uploads_once_and_a_strength_edit_uploads_nothing() {
    let mut offscreen = crate::support::offscreen();
    let preset = hammered();
    let mut scene = preset.scene.clone();
    offscreen.render_rgba8(&scene, preset.layers(), SIZE).unwrap();
    let first = offscreen.renderer.stats().normal_map_uploads;
    scene.materials[0].normal_map.strength = 0.5;
    offscreen.render_rgba8(&scene, preset.layers(), SIZE).unwrap();
    assert_eq!(offscreen.renderer.stats().normal_map_uploads, first, "nothing to upload");
    scene.materials[0].normal_map.image = preset.scene.materials[1].normal_map.image.clone();
    offscreen.render_rgba8(&scene, preset.layers(), SIZE).unwrap();
    assert_eq!(offscreen.renderer.stats().normal_map_uploads, first + 1, "the replaced map, once");
}
