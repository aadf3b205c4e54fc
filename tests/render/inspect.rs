//! The pixel inspector against the renderers it explains: the reference's
//! colour at a pixel is the f64 reference image's pixel (to 1e-9), the
//! GPU's is the float read-back's, and each side's terms sum to its colour,
//! on exact surfaces and on an imported model.

use glam::Vec3;

use phongmix::accuracy::inspect::{InspectError, Inspector};
use phongmix::mask::BlendMask;
use phongmix::scene::{Scene, ShadingMode, ShapeKind};
use phongmix::shading::{ReferenceOptions, render_reference};

const SIZE: (u32, u32) = (96, 72);

fn scenes() -> Vec<(&'static str, Scene)> {
    let tube = crate::shadows::shadowed_tube();
    let modulated = Scene { shading: ShadingMode::Modulated, ..Scene::with_shape(ShapeKind::Sphere) };
    vec![
        ("shadowed tube", tube),
        ("sphere", Scene::with_shape(ShapeKind::Sphere)),
        ("modulated sphere", modulated),
        ("knot model", crate::support::knot_scene()),
    ]
}

#[test]
fn each_side_of_a_pixel_is_what_its_renderer_draws_and_its_terms_sum_to_it() {
    let mut offscreen = crate::support::offscreen();
    let mut inspector = Inspector::default();
    let mask = BlendMask::default();
    for (name, scene) in scenes() {
        let reference = render_reference(&scene, &mask, SIZE.0, SIZE.1, ReferenceOptions::default()).unwrap();
        let gpu = offscreen.render_rgba32f(&scene, &mask, SIZE).unwrap();
        let (mut surface, mut background) = (0, 0);
        for (x, y) in (0..SIZE.1).step_by(9).flat_map(|y| (0..SIZE.0).step_by(11).map(move |x| (x, y))) {
            let seen = inspector.inspect(&mut offscreen, &scene, &mask, SIZE, (x, y)).unwrap();
            let alone = phongmix::accuracy::inspect::inspect_reference(&scene, &mask, SIZE, (x, y)).unwrap();
            assert_eq!((alone.0, &alone.1), (seen.surface, &seen.reference), "{name} ({x}, {y}): the hover's side");
            let exact = reference.pixels[(y * SIZE.0 + x) as usize];
            assert!(
                (seen.reference.color - exact).abs().max_element() < 1e-9,
                "{name} ({x}, {y}): {seen:?} vs {exact}"
            );
            let [r, g, b, _] = gpu.get_pixel(x, y).0;
            assert_eq!(seen.gpu.color, Vec3::new(r, g, b).as_dvec3(), "{name} ({x}, {y}): the read-back");
            if seen.surface.is_none() {
                background += 1;
                continue;
            }
            surface += 1;
            for (side, terms, tolerance) in [("reference", &seen.reference, 1e-12), ("GPU", &seen.gpu, 2e-3)] {
                let sum = terms.lights.iter().fold(terms.ambient, |s, l| s + l.diffuse + l.specular);
                let off = (sum - terms.color).abs().max_element();
                assert!(off <= tolerance, "{name} ({x}, {y}) {side}: terms sum to {sum}, colour {}", terms.color);
            }
            assert_eq!(seen.reference.lights.len(), scene.shining_lights().count());
            if scene.shading == ShadingMode::TwoMaterialPhong {
                let report = phongmix::accuracy::inspect::report(&seen, &scene);
                let mix = phongmix::shading::blend(&scene.materials, seen.reference.beta);
                let shown = format!("{:.4}", mix.diffuse.x);
                let line = report.lines().find(|l| l.starts_with("mix diffuse")).expect("the material mix");
                assert!(line.contains(&shown), "{name} ({x}, {y}): the reference's mix in {line}");
            }
            let beta = (seen.gpu.beta - seen.reference.beta).abs();
            assert!(beta < 0.05 || scene.shading == ShadingMode::Modulated, "{name} ({x}, {y}): β {beta}");
        }
        assert!(surface >= 5 && background >= 5, "{name}: both kinds of pixel looked at ({surface}, {background})");
    }
}

/// A kept view answers every pixel as a fresh inspection does, without
/// drawing; a changed scene, image, size or renderer setting is drawn again.
#[test]
fn another_pixel_of_the_same_view_is_read_from_the_kept_renders() {
    let mut offscreen = crate::support::offscreen();
    let mut inspector = Inspector::default();
    let scene = crate::shadows::shadowed_tube();
    let mut mask = BlendMask::default();
    let frames = |o: &phongmix::gpu::OffscreenRenderer| o.renderer.stats().frames;
    let first = inspector.inspect(&mut offscreen, &scene, &mask, SIZE, (48, 36)).unwrap();
    for pixel in [(48, 36), (10, 60), (70, 20)] {
        let drawn = frames(&offscreen);
        let kept = inspector.inspect(&mut offscreen, &scene, &mask, SIZE, pixel).unwrap();
        assert_eq!(frames(&offscreen), drawn, "{pixel:?}: read from the kept renders");
        let fresh = Inspector::default().inspect(&mut offscreen, &scene, &mask, SIZE, pixel).unwrap();
        assert_eq!(kept, fresh, "{pixel:?}: as a fresh one");
    }
    assert_eq!(inspector.inspect(&mut offscreen, &scene, &mask, SIZE, (48, 36)).unwrap(), first);
    let mut changes = 0;
    let mut drawn_again = |inspector: &mut Inspector,
                           offscreen: &mut phongmix::gpu::OffscreenRenderer,
                           scene: &Scene,
                           mask: &BlendMask,
                           size: (u32, u32)| {
        let before = frames(offscreen);
        inspector.inspect(offscreen, scene, mask, size, (48, 36)).unwrap();
        changes += 1;
        assert!(frames(offscreen) > before, "change {changes} is drawn again");
    };
    let turned = Scene {
        camera: phongmix::scene::Camera { yaw_deg: scene.camera.yaw_deg + 10.0, ..scene.camera },
        ..scene.clone()
    };
    drawn_again(&mut inspector, &mut offscreen, &turned, &mask, SIZE);
    drawn_again(&mut inspector, &mut offscreen, &scene, &mask, SIZE);
    mask.values_mut()[0] = 0.5;
    drawn_again(&mut inspector, &mut offscreen, &scene, &mask, SIZE);
    drawn_again(&mut inspector, &mut offscreen, &scene, &mask, (SIZE.0 + 1, SIZE.1));
    offscreen.renderer.set_specialization(phongmix::gpu::Specialization::Full);
    drawn_again(&mut inspector, &mut offscreen, &scene, &mask, (SIZE.0 + 1, SIZE.1));
}

#[test]
fn a_pixel_outside_the_view_is_refused_with_the_reason() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    let outside =
        Inspector::default().inspect(&mut offscreen, &Scene::default(), &mask, SIZE, (SIZE.0, 0)).unwrap_err();
    assert!(matches!(outside, InspectError::Outside(..)), "{outside}");
    assert!(outside.to_string().contains("outside the 96×72 view"), "{outside}");
    let corner = Inspector::default().inspect(&mut offscreen, &Scene::default(), &mask, SIZE, (0, 0)).unwrap();
    assert_eq!((corner.surface, corner.reference.color), (None, phongmix::scene::BACKGROUND.as_dvec3()));
}
