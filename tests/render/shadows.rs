//! Shadows where the scene casts them, against the f64 reference that casts
//! a ray from every sample to every light through a mesh finer than any the
//! GPU draws: the tube's coils (a light in view space, a sun in the world),
//! per fragment in f32 and f16 and per vertex, and a model. A flipped
//! bias and a light whose shadow was forgotten would fail by far; no
//! shadow pass runs for a sphere or a plane, and a still frame draws its
//! maps once.

use glam::Vec3;

use phongmix::accuracy::image_error;
use phongmix::mask::BlendMask;
use phongmix::scene::{Light, LightKind, LightSpace, Scene};
use phongmix::shading::{Features, ReferenceOptions, render_reference};

const SIZE: u32 = 256;

fn reference(scene: &Scene, mask: &BlendMask) -> image::RgbaImage {
    render_reference(scene, mask, SIZE, SIZE, ReferenceOptions::default()).unwrap().to_rgba8()
}

/// The seed tube lit by a shadow-casting light in view space and a sun in the world.
pub(crate) fn shadowed_tube() -> Scene {
    let mut scene = Scene::default();
    scene.lights[0].shadow = true;
    scene.lights.push(Light {
        kind: LightKind::Directional,
        position: Vec3::new(-0.4, 0.6, 1.0),
        color: Vec3::new(0.9, 0.8, 0.6),
        intensity: 0.7,
        space: LightSpace::World,
        shadow: true,
        ..Light::default()
    });
    scene
}

fn shadowed_model() -> Scene {
    let mut scene = crate::support::knot_scene();
    scene.lights[0].shadow = true;
    scene
}

/// The share of pixels lit in one image and at least `step` darker in the other.
pub(crate) fn darkened_share(lit: &image::RgbaImage, other: &image::RgbaImage, step: u8) -> f64 {
    let darker = lit.pixels().zip(other.pixels()).filter(|(a, b)| {
        let sum = |p: &image::Rgba<u8>| p.0[..3].iter().map(|c| u32::from(*c)).sum::<u32>();
        sum(a) > sum(b) + 3 * u32::from(step)
    });
    darker.count() as f64 / f64::from(lit.width() * lit.height())
}

#[test]
fn shadows_match_the_ray_cast_reference() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    for (name, scene) in [("tube", shadowed_tube()), ("model", shadowed_model())] {
        assert!(Features::of(&scene, &mask).shadow, "{name} casts shadows");
        let unshadowed = {
            let mut s = scene.clone();
            s.lights.iter_mut().for_each(|l| l.shadow = false);
            reference(&s, &mask)
        };
        for quality in crate::support::LIGHTING_QUALITIES {
            let Some(scene) = crate::support::at_lighting_quality(&offscreen, &scene, quality) else { continue };
            let gpu = offscreen.render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap_or_else(|e| panic!("{e}"));
            let exact = reference(&scene, &mask);
            let error = image_error(&exact, &gpu).flip_mean;
            let shown = image_error(&unshadowed, &gpu).flip_mean;
            println!("{name} {quality}: FLIP {error:.4} against the reference, {shown:.4} against it unshadowed");
            assert!(error <= 0.012, "{name} {quality}: FLIP {error}");
            assert!(shown > 2.0 * error, "{name} {quality}: the shadows show ({shown} vs {error})");
            let acne = darkened_share(&exact, &gpu, 24);
            assert!(acne < 0.01, "{name} {quality}: {:.2} % of the image wrongly in shadow", acne * 100.0);
        }
    }
}

/// The injected bug "shadow bias sign flipped": the lookup pushed into the
/// surface instead of off it shadows lit faces (acne), far outside the bound.
#[test]
fn a_flipped_shadow_bias_would_fail_the_comparison() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    let scene = shadowed_tube();
    let exact = reference(&scene, &mask);
    offscreen.renderer.set_shadow_offset(-1.0);
    let flipped = offscreen.render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap();
    offscreen.renderer.set_shadow_offset(1.0);
    let right = offscreen.render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap();
    let (bad, good) = (darkened_share(&exact, &flipped, 24), darkened_share(&exact, &right, 24));
    println!("wrongly shadowed: {:.2} % flipped, {:.2} % right", bad * 100.0, good * 100.0);
    assert!(bad > 5.0 * good.max(0.002), "acne: {bad} vs {good}");
}

/// No shadow pass runs where nothing can be shadowed (the sphere and plane
/// presets, whose lights are made to cast shadows), and a still frame
/// draws its maps once; orbiting redraws them for a light that moves with
/// the camera, not for one fixed in the world.
#[test]
fn shadow_passes_run_only_where_shadows_fall_and_only_when_they_change() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    for preset in ["glossy-sphere", "glossy-plane", "single-material-copper"] {
        let built_in = phongmix::preset::LIBRARY.iter().find(|p| p.name == preset).unwrap();
        let mut scene = built_in.load().unwrap().scene;
        scene.lights.iter_mut().for_each(|l| l.shadow = true);
        let before = offscreen.renderer.stats().shadow_layers;
        offscreen.render_rgba8(&scene, &mask, (64, 64)).unwrap();
        assert!(!offscreen.renderer.features().unwrap().shadow, "{preset}: no shadow switch");
        assert_eq!(offscreen.renderer.stats().shadow_layers, before, "{preset}: no shadow pass");
    }
    let mut scene = shadowed_tube();
    let layers = offscreen_layers(&scene);
    let count = |o: &phongmix::gpu::OffscreenRenderer| o.renderer.stats().shadow_layers;
    let start = count(&offscreen);
    offscreen.render_rgba8(&scene, &mask, (64, 64)).unwrap();
    assert_eq!(count(&offscreen) - start, layers, "one layer per light");
    offscreen.render_rgba8(&scene, &mask, (64, 64)).unwrap();
    assert_eq!(count(&offscreen) - start, layers, "a still frame draws no map");
    scene.camera.yaw_deg += 10.0;
    offscreen.render_rgba8(&scene, &mask, (64, 64)).unwrap();
    assert_eq!(count(&offscreen) - start, layers + 1, "orbiting: the view light's map alone (the world light's stays)");
    scene.lights[0].muted = true;
    offscreen.render_rgba8(&scene, &mask, (64, 64)).unwrap();
    let after = count(&offscreen);
    scene.camera.yaw_deg += 10.0;
    offscreen.render_rgba8(&scene, &mask, (64, 64)).unwrap();
    assert_eq!(count(&offscreen), after, "orbiting: the world light's map stays");
}

fn offscreen_layers(scene: &Scene) -> u64 {
    phongmix::shading::shadows::shadowed_lights(scene).iter().filter(|on| **on).count() as u64
}

/// The shadow hard cases (grazing light, a light inside the coils or on
/// the surface, coincident faces): finite, within their FLIP bound, and no
/// acne: under 1 % of the image darker than the reference by 24/255 or more.
#[test]
fn the_shadow_hard_cases_have_no_acne_band() {
    let mut offscreen = crate::support::offscreen();
    let cases: Vec<_> =
        phongmix::accuracy::hard_cases::catalogue().into_iter().filter(|c| c.name.starts_with("shadow:")).collect();
    assert_eq!(cases.len(), 4);
    for case in cases {
        let gpu = offscreen.render_rgba8(&case.scene, case.layers(), (SIZE, SIZE)).unwrap();
        let exact =
            render_reference(&case.scene, case.layers(), SIZE, SIZE, ReferenceOptions::default()).unwrap().to_rgba8();
        let acne = darkened_share(&exact, &gpu, 24);
        let error = image_error(&exact, &gpu).flip_mean;
        println!("{}: FLIP {error:.4}, {:.3} % wrongly shadowed", case.name, acne * 100.0);
        assert!(error <= case.flip_bound, "{}: FLIP {error}", case.name);
        assert!(acne < 0.01, "{}: {:.2} % wrongly shadowed", case.name, acne * 100.0);
    }
}

/// The reference's shadow rays ask the memory budget for their mesh and
/// BVH before building them, and a refusal names them. (In a process of
/// its own: the budget is process-wide.)
#[test]
fn the_shadow_rays_mesh_is_asked_of_the_budget() {
    let name = "the_shadow_rays_mesh_is_asked_of_the_budget";
    crate::support::in_own_process(&crate::support::test_path(module_path!(), name), || {
        phongmix::budget::set_limit(8 << 20);
        let err = render_reference(&shadowed_tube(), &BlendMask::default(), 32, 32, ReferenceOptions::default())
            .expect_err("a 2400 × 128 occluder mesh does not fit in 8 MiB");
        assert!(err.to_string().contains("shadow rays"), "{err}");
        let mut unshadowed = shadowed_tube();
        unshadowed.lights.iter_mut().for_each(|l| l.shadow = false);
        assert!(render_reference(&unshadowed, &BlendMask::default(), 32, 32, ReferenceOptions::default()).is_ok());
    });
}
