//! The GPU `Renderer` against the f64 reference, shape by shape and mode by mode.
//!
//! Tolerance: FLIP mean ≤ 0.01 per-fragment, ≤ 0.02 modulated (measured on
//! lavapipe: ≤ 0.002 and ≤ 0.004, so a real shading bug, e.g. swapped
//! materials or a wrong frame, fails by far). Both renderers
//! sample pixel centers of the same parameter grid, so what differs is f32 vs
//! f64 math, the f16 mask texture, the GPU's fixed-point filtering weights,
//! rasterization ties on silhouette pixels, and (per-fragment) interpolating
//! the TBN-space light/view vectors linearly across a triangle where the
//! reference evaluates them exactly; the modulated mode also interpolates the
//! lighting itself per vertex (Gouraud), which the reference does not.

use phongmix::accuracy::image_error;
use phongmix::mask::{BlendLayers, BlendMask};
use phongmix::scene::{Scene, ShadingMode, ShapeKind};
use phongmix::shading::{ReferenceOptions, render_reference};

const SIZE: u32 = 256;

/// Leaves a failing comparison's two images in the artifact folder.
fn keep_for_a_look(name: &str, gpu: &image::RgbaImage, reference: &image::RgbaImage) {
    let dir = crate::support::artifact_dir();
    let _ = gpu.save(dir.join(format!("{name}-gpu.png")));
    let _ = reference.save(dir.join(format!("{name}-reference.png")));
}

fn check(kind: ShapeKind, shading: ShadingMode, bound: f32) {
    let mut scene = Scene::with_shape(kind);
    scene.shading = shading;
    let mask = BlendMask::default();
    let gpu = crate::support::offscreen().render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap_or_else(|e| panic!("{e}"));
    let reference = render_reference(&scene, &mask, SIZE, SIZE, ReferenceOptions::default()).unwrap().to_rgba8();
    let error = image_error(&reference, &gpu);
    let name = format!("{}-{shading:?}", kind.name());
    println!("{name}: FLIP mean {:.4}, RMSE {:.4}", error.flip_mean, error.rmse);
    if error.flip_mean > bound {
        keep_for_a_look(&name, &gpu, &reference);
    }
    assert!(error.flip_mean <= bound, "{name}: FLIP mean {} > {bound}", error.flip_mean);
    let covered = gpu.pixels().filter(|p| p.0[2] > 40 || p.0[0] > 40).count();
    assert!(covered > (SIZE * SIZE / 20) as usize, "{name}: the surface covers the image ({covered} px)");
}

/// A painted scene: β from the pattern and the surface's paint layer (a
/// stroke across the u seam, a stamp at the v = 0 edge) on each shape, in
/// two-material Phong and in the β view, where a wrongly addressed or
/// combined layer shows most.
#[test]
fn painted_scenes_match_the_reference() {
    let mut gpu_renderer = crate::support::offscreen();
    for kind in [ShapeKind::Tube, ShapeKind::Sphere, ShapeKind::Plane] {
        for shading in [ShadingMode::TwoMaterialPhong, ShadingMode::BlendMask] {
            let scene = Scene { shading, ..Scene::with_shape(kind) };
            let (mask, paint) = (BlendMask::default(), crate::support::painted_layer(&scene.shape));
            let layers = BlendLayers::new(&mask, &paint);
            let gpu = gpu_renderer.render_rgba8(&scene, layers, (SIZE, SIZE)).unwrap_or_else(|e| panic!("{e}"));
            let reference =
                render_reference(&scene, layers, SIZE, SIZE, ReferenceOptions::default()).unwrap().to_rgba8();
            let unpainted =
                render_reference(&scene, &mask, SIZE, SIZE, ReferenceOptions::default()).unwrap().to_rgba8();
            let name = format!("painted-{}-{shading:?}", kind.name());
            let error = image_error(&reference, &gpu);
            let paint_shows = image_error(&unpainted, &gpu);
            println!(
                "{name}: FLIP {:.4} against the reference, {:.4} against the unpainted",
                error.flip_mean, paint_shows.flip_mean
            );
            if error.flip_mean > 0.01 {
                keep_for_a_look(&name, &gpu, &reference);
            }
            assert!(error.flip_mean <= 0.01, "{name}: FLIP mean {}", error.flip_mean);
            assert!(paint_shows.flip_mean > 2.0 * error.flip_mean.max(0.002), "{name}: the paint is visible");
        }
    }
}

/// The paint layer clamps at open edges (the plane's four sides) on the GPU
/// as in the reference: paint along the first column and row does not wrap
/// round into the last ones. With a repeating sampler, the far edges pick up
/// half a texel of paint from the opposite side (β up to 0.6 instead of 0.25).
#[test]
fn paint_at_an_open_edge_is_clamped_not_wrapped_on_the_gpu_as_in_the_reference() {
    let scene = Scene { shading: ShadingMode::BlendMask, ..Scene::with_shape(ShapeKind::Plane) };
    let side = 16u32;
    let edge = |k: u32| k.is_multiple_of(side) || k / side == 0; // column 0 and row 0
    let values: Vec<f32> = (0..side * side).map(|k| if edge(k) { 1.0 } else { 0.0 }).collect();
    let coverages = values.clone();
    let paint = phongmix::mask::PaintLayer::from_straight(side, side, &values, &coverages);
    let mask = BlendMask::filled(4, 4, 0.25);
    let layers = BlendLayers::new(&mask, &paint);
    let gpu = crate::support::offscreen().render_rgba8(&scene, layers, (SIZE, SIZE)).unwrap_or_else(|e| panic!("{e}"));
    let reference = render_reference(&scene, layers, SIZE, SIZE, ReferenceOptions::default()).unwrap().to_rgba8();
    // Inside the surface (β ≥ 0.25 there, grey ≥ 64), one pixel away from its silhouette.
    let surface = |x: u32, y: u32| reference.get_pixel(x, y).0[0] >= 40 && gpu.get_pixel(x, y).0[0] >= 40;
    let inside = |x: u32, y: u32| (x - 1..=x + 1).all(|i| (y - 1..=y + 1).all(|j| surface(i, j)));
    let mut compared = 0;
    let mut differing = 0;
    for y in 1..SIZE - 1 {
        for x in (1..SIZE - 1).filter(|&x| inside(x, y)) {
            compared += 1;
            let (g, r) = (gpu.get_pixel(x, y).0[0], reference.get_pixel(x, y).0[0]);
            differing += usize::from(g.abs_diff(r) > 48);
        }
    }
    assert!(compared > (SIZE * SIZE / 8) as usize, "the plane covers the image: {compared} pixels");
    if differing > 8 {
        keep_for_a_look("edge-paint", &gpu, &reference);
    }
    assert!(
        differing <= 8,
        "{differing} of {compared} pixels differ by more than 48/255: paint wrapped at an open edge?"
    );
}

#[test]
fn tube_phong_matches_reference() {
    check(ShapeKind::Tube, ShadingMode::TwoMaterialPhong, 0.01);
}

#[test]
fn sphere_phong_matches_reference() {
    check(ShapeKind::Sphere, ShadingMode::TwoMaterialPhong, 0.01);
}

#[test]
fn plane_phong_matches_reference() {
    check(ShapeKind::Plane, ShadingMode::TwoMaterialPhong, 0.01);
}

#[test]
fn tube_modulated_matches_reference() {
    check(ShapeKind::Tube, ShadingMode::Modulated, 0.02);
}

#[test]
fn sphere_modulated_matches_reference() {
    check(ShapeKind::Sphere, ShadingMode::Modulated, 0.02);
}

#[test]
fn plane_modulated_matches_reference() {
    check(ShapeKind::Plane, ShadingMode::Modulated, 0.02);
}

#[test]
fn blend_mask_view_matches_reference() {
    check(ShapeKind::Tube, ShadingMode::BlendMask, 0.01);
}

#[test]
fn msaa_4x_matches_the_supersampled_reference() {
    let mut scene = Scene::default();
    scene.quality.msaa = 4;
    let mask = BlendMask::default();
    let gpu = crate::support::offscreen().render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap_or_else(|e| panic!("{e}"));
    let options = ReferenceOptions { supersample: 4, raster_grid: None };
    let reference = render_reference(&scene, &mask, SIZE, SIZE, options).unwrap().to_rgba8();
    let error = image_error(&reference, &gpu);
    println!("tube msaa 4x vs reference 4x4: FLIP mean {:.4}", error.flip_mean);
    assert!(error.flip_mean <= 0.02, "FLIP mean {}", error.flip_mean);
}

#[test]
fn float_target_has_no_nan_or_inf_in_any_default_scene() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    for kind in ShapeKind::ALL {
        for shading in [ShadingMode::TwoMaterialPhong, ShadingMode::Modulated, ShadingMode::BlendMask] {
            let mut scene = Scene::with_shape(kind);
            scene.shading = shading;
            let image = offscreen.render_rgba32f(&scene, &mask, (64, 64)).unwrap_or_else(|e| panic!("{e}"));
            let bad = image.as_raw().iter().filter(|v| !v.is_finite()).count();
            assert_eq!(bad, 0, "{kind:?} {shading:?}: {bad} non-finite channels");
        }
    }
}

/// A plane lit from below at a grazing angle, seen from above on the far
/// side: over the whole plane the light is behind the surface (Lz < 0) while
/// the mirrored direction R = (−Lx, −Ly, Lz) still faces the eye (R·V > 0),
/// with a low shininess so an ungated specular term would be a broad, bright
/// highlight. The gate "specular only where the light is in front" is all
/// that keeps it dark; checked for f32 and f16 shading.
#[test]
fn back_lit_plane_has_no_specular_in_f32_and_f16() {
    use phongmix::scene::{LightSpace, Precision};
    let mut scene = Scene::with_shape(ShapeKind::Plane);
    scene.lights[0].position = glam::Vec3::new(-0.83, 3.1, -0.2);
    scene.lights[0].space = LightSpace::World;
    for material in &mut scene.materials {
        material.shininess = 2.0;
        material.specular = glam::Vec3::ONE;
    }
    // The premise, at the plane's centre: light behind, mirror direction towards the eye.
    let to_light = scene.lights[0].position.as_dvec3().normalize();
    let to_eye = scene.camera.eye().normalize();
    let mirrored = glam::DVec3::new(-to_light.x, -to_light.y, to_light.z);
    assert!(to_light.z < 0.0 && mirrored.dot(to_eye) > 0.3, "L·N {} R·V {}", to_light.z, mirrored.dot(to_eye));
    let mask = BlendMask::default();
    let reference = render_reference(&scene, &mask, SIZE, SIZE, ReferenceOptions::default()).unwrap().to_rgba8();
    let mut offscreen = crate::support::offscreen();
    for precision in [Precision::F32, Precision::F16] {
        if precision == Precision::F16 && !offscreen.renderer.supports_f16() {
            println!("f16 skipped: this adapter has no shader-f16");
            continue;
        }
        scene.quality.precision = precision;
        let gpu = offscreen.render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap_or_else(|e| panic!("{e}"));
        let error = image_error(&reference, &gpu);
        println!("back-lit plane {precision:?}: FLIP mean {:.4}", error.flip_mean);
        assert!(error.flip_mean <= 0.01, "{precision:?}: FLIP mean {}", error.flip_mean);
        let brightest = gpu.pixels().map(|p| p.0[0].max(p.0[1]).max(p.0[2])).max().unwrap_or(0);
        assert!(brightest < 160, "{precision:?}: no highlight (brightest channel {brightest})");
    }
}
