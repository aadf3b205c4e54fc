//! Ceilings for the quality levels whose only other check is relative: the
//! per-vertex (Gouraud) path against its own f64 reference, the f16 fragment
//! path against f32, and every ladder level of the default scene against a
//! ceiling measured on lavapipe with a margin.

use phongmix::accuracy::image_error;
use phongmix::accuracy::ladder;
use phongmix::mask::BlendMask;
use phongmix::scene::{Lighting, Precision, Scene, ShapeKind};
use phongmix::shading::{ReferenceOptions, render_reference};

const SIZE: u32 = 256;

#[test]
fn per_vertex_lighting_matches_its_own_f64_reference() {
    let mask = BlendMask::default();
    let mut offscreen = crate::support::offscreen();
    for kind in ShapeKind::ALL {
        let mut scene = Scene::with_shape(kind);
        scene.quality.lighting = Lighting::PerVertex;
        let gpu = offscreen.render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap_or_else(|e| panic!("{e}"));
        let reference = render_reference(&scene, &mask, SIZE, SIZE, ReferenceOptions::default()).unwrap().to_rgba8();
        let flip = image_error(&reference, &gpu).flip_mean;
        println!("{kind:?} per-vertex vs its f64 reference: FLIP {flip:.4}");
        // Both interpolate the same vertex colours: only f32 and 8-bit rounding differ (measured 0.0000).
        assert!(flip <= 0.005, "{kind:?}: FLIP {flip}");
    }
}

#[test]
fn f16_fragment_lighting_stays_within_a_margin_of_f32() {
    let mut offscreen = crate::support::offscreen();
    if !offscreen.renderer.supports_f16() {
        println!("skipped: this adapter has no shader-f16, so the f16 path cannot run");
        return;
    }
    let mask = BlendMask::default();
    for kind in ShapeKind::ALL {
        let mut scene = Scene::with_shape(kind);
        let f32_image = offscreen.render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap();
        scene.quality.precision = Precision::F16;
        let f16_image = offscreen.render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap();
        let flip = image_error(&f32_image, &f16_image).flip_mean;
        println!("{kind:?} f16 vs f32: FLIP {flip:.4}");
        // Measured 0.0021 (tube), 0.0025 (sphere), 0.0030 (plane) on lavapipe.
        assert!(flip <= 0.006, "{kind:?}: FLIP {flip}");
    }
}

#[test]
fn every_ladder_level_stays_under_its_measured_ceiling() {
    let (scene, mask) = (Scene::default(), BlendMask::default());
    let mut offscreen = crate::support::offscreen();
    let (levels, skipped) = ladder::levels(&scene, offscreen.renderer.supports_f16());
    for reason in &skipped {
        println!("skipped level: {reason}");
    }
    let results = ladder::run(&mut offscreen, &scene, &mask, (192, 144), &levels, &mut |_, _, _| true).unwrap();
    // FLIP against the 4×4 f64 reference at 192×144, measured on lavapipe.
    const MEASURED: [(&str, f32); 21] = [
        ("per-vertex lighting", 0.0242),
        ("per-fragment lighting", 0.0240),
        ("frame per fragment", 0.0243),
        ("tessellation 64×8", 0.0514),
        ("tessellation 128×12", 0.0270),
        ("tessellation 256×16", 0.0223),
        ("tessellation 600×32", 0.0240),
        ("tessellation 1024×32", 0.0242),
        ("tessellation 2048×48", 0.0250),
        ("tessellation 4096×64", 0.0252),
        ("mask nearest", 0.0249),
        ("mask bilinear", 0.0240),
        ("mask trilinear", 0.0240),
        ("mask anisotropic 16×", 0.0210),
        ("MSAA 1×", 0.0240),
        ("MSAA 4×", 0.0219),
        ("supersample 2×2", 0.0075),
        ("supersample 4×4", 0.0046),
        ("best: 4×4 samples · finest mesh · frame per fragment · f32", 0.0002),
        ("f32 lighting", 0.0240),
        ("f16 lighting", 0.0244),
    ];
    for r in &results {
        let measured = MEASURED.iter().find(|(name, _)| *name == r.level.name).map(|(_, f)| *f);
        let measured = measured.unwrap_or_else(|| panic!("a ceiling for every level: {}", r.level.name));
        let ceiling = measured * 1.15 + 0.001;
        println!("{}: FLIP {:.4} (ceiling {ceiling:.4})", r.level.name, r.flip_mean);
        assert!(r.flip_mean <= ceiling, "{}: FLIP {} > {ceiling}", r.level.name, r.flip_mean);
    }
}
