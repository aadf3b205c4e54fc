//! The shadow cache (`shading::shadow_cache`): a frame whose maps stay as
//! they are reads each light's visibility baked over the surface's uv. It
//! must show what the maps show (and so what the ray-cast reference
//! shows), for lights in either of its layers and for the shadow hard
//! cases; it is baked once per change of the maps and never for a model
//! or where caching is off.

use glam::Vec3;

use phongmix::accuracy::image_error;
use phongmix::gpu::OffscreenRenderer;
use phongmix::mask::BlendMask;
use phongmix::scene::{Light, LightKind, LightSpace, Scene};
use phongmix::shading::{ReferenceOptions, render_reference};

const SIZE: u32 = 256;

/// The shadowed tube with both of its lights fixed in the world.
fn world_lit_tube() -> Scene {
    let mut scene = super::shadows::shadowed_tube();
    scene.lights.iter_mut().for_each(|l| l.space = LightSpace::World);
    scene
}

/// Eight lights, only the last casting a shadow: its visibility lives in
/// the last channel of the cache's second layer.
fn last_light_shadowed() -> Scene {
    let mut scene = Scene::default();
    let dim = Light { intensity: 0.08, space: LightSpace::World, ..Light::default() };
    scene.lights = vec![dim; 7];
    scene.lights.push(Light {
        kind: LightKind::Directional,
        position: Vec3::new(-0.4, 0.6, 1.0),
        space: LightSpace::World,
        shadow: true,
        ..Light::default()
    });
    scene
}

/// The torus knot model (its texture coordinates one-to-one) under a
/// shadowed light fixed in the world.
fn world_lit_knot() -> Scene {
    let mut scene = crate::support::knot_scene();
    scene.lights[0].shadow = true;
    scene.lights[0].space = LightSpace::World;
    scene
}

/// The knot with its texture coordinates folded onto the square's left
/// half (the two halves of the surface on the same texels, as a mirrored
/// model's are).
fn folded_knot() -> Scene {
    use phongmix::scene::{ModelShape, Shape};
    let mut knot = phongmix::geometry::model_samples::torus_knot(240, 12);
    knot.uvs.iter_mut().flatten().for_each(|uv| uv.x = 1.0 - (2.0 * uv.x - 1.0).abs());
    let stored = std::sync::Arc::new(phongmix::model::StoredModel::new(knot));
    let mut scene = world_lit_knot();
    scene.shape = Shape::Model(ModelShape::of(&stored));
    scene
}

/// `scene` with its shadows looked up in the maps (caching off), and read
/// from the cache (baked on the first frame: its lights are in the world).
fn direct_and_cached(scene: &Scene) -> (image::RgbaImage, image::RgbaImage) {
    let mut direct = crate::support::offscreen();
    direct.renderer.set_shadow_cache(false);
    let looked_up = direct.render_rgba8(scene, &BlendMask::default(), (SIZE, SIZE)).unwrap();
    assert!(!direct.renderer.features().unwrap().shadow_cache, "caching off: looked up");
    let mut offscreen = crate::support::offscreen();
    let cached = offscreen.render_rgba8(scene, &BlendMask::default(), (SIZE, SIZE)).unwrap();
    assert!(offscreen.renderer.features().unwrap().shadow_cache, "world lights: read from the cache at once");
    (looked_up, cached)
}

fn reference(scene: &Scene) -> image::RgbaImage {
    render_reference(scene, &BlendMask::default(), SIZE, SIZE, ReferenceOptions::default()).unwrap().to_rgba8()
}

#[test]
fn the_cached_shadows_are_the_maps_shadows() {
    let cases =
        [("two lights", world_lit_tube()), ("the eighth light", last_light_shadowed()), ("a model", world_lit_knot())];
    for (name, scene) in cases {
        let (direct, cached) = direct_and_cached(&scene);
        let exact = reference(&scene);
        let unshadowed = {
            let mut s = scene.clone();
            s.lights.iter_mut().for_each(|l| l.shadow = false);
            reference(&s)
        };
        let (to_direct, to_exact, to_direct_exact) = (
            image_error(&direct, &cached).flip_mean,
            image_error(&exact, &cached).flip_mean,
            image_error(&exact, &direct).flip_mean,
        );
        let shown = image_error(&unshadowed, &cached).flip_mean;
        println!(
            "{name}: cached vs maps FLIP {to_direct:.4}; vs the reference {to_exact:.4} (maps {to_direct_exact:.4}); vs unshadowed {shown:.4}"
        );
        let worst =
            direct.pixels().zip(cached.pixels()).flat_map(|(p, q)| (0..3).map(move |c| p.0[c].abs_diff(q.0[c]))).max();
        println!("{name}: worst channel difference {worst:?}/255");
        assert!(to_direct <= 0.001, "{name}: the cache differs from the maps by FLIP {to_direct}");
        assert!(to_exact <= 0.012, "{name}: FLIP {to_exact} against the reference");
        assert!(shown > 2.0 * to_exact, "{name}: the cached shadows show ({shown} vs {to_exact})");
    }
}

/// Grazing light, a light inside the coils (six cube faces) or on the
/// surface, coincident faces: the cached frame keeps each case's bound and
/// has no acne either.
#[test]
fn the_shadow_hard_cases_hold_through_the_cache() {
    let cases: Vec<_> =
        phongmix::accuracy::hard_cases::catalogue().into_iter().filter(|c| c.name.starts_with("shadow:")).collect();
    for case in cases {
        let mut offscreen = crate::support::offscreen();
        offscreen.render_rgba8(&case.scene, case.layers(), (SIZE, SIZE)).unwrap();
        let cached = offscreen.render_rgba8(&case.scene, case.layers(), (SIZE, SIZE)).unwrap();
        let features = offscreen.renderer.features().unwrap();
        let exact =
            render_reference(&case.scene, case.layers(), SIZE, SIZE, ReferenceOptions::default()).unwrap().to_rgba8();
        let error = image_error(&exact, &cached).flip_mean;
        let acne = super::shadows::darkened_share(&exact, &cached, 24);
        println!(
            "{} (cache {}): FLIP {error:.4}, {:.3} % wrongly shadowed",
            case.name,
            features.shadow_cache,
            acne * 100.0
        );
        assert!(error <= case.flip_bound, "{}: FLIP {error}", case.name);
        assert!(acne < 0.01, "{}: {:.2} % wrongly shadowed", case.name, acne * 100.0);
    }
}

/// Lights fixed in the world: the first frame draws the maps and bakes
/// the cache, and orbiting then redraws and bakes nothing. One light edit
/// after a still frame redraws that light's map (not the other's) and
/// bakes again at once; dragging a light (its map redrawn frame after
/// frame) looks it alone up until it stops, the other read from the
/// cache, which is baked again when the drag ends. A model whose texture
/// coordinates are one-to-one bakes as the tube does; a lone light that
/// moves with the camera, a model whose texture coordinates overlap, or
/// caching off never bake.
#[test]
fn the_cache_is_baked_once_per_change_of_the_maps() {
    let mask = BlendMask::default();
    let mut offscreen = crate::support::offscreen();
    let counts = |o: &OffscreenRenderer| (o.renderer.stats().shadow_layers, o.renderer.stats().shadow_cache_layers);
    let frame = |o: &mut OffscreenRenderer, scene: &Scene| {
        o.render_rgba8(scene, &mask, (64, 64)).unwrap();
        (counts(o), o.renderer.features().unwrap().shadow_cache)
    };
    let mut scene = world_lit_tube();
    assert_eq!(frame(&mut offscreen, &scene), ((2, 1), true), "first frame: both maps and the cache");
    for _ in 0..3 {
        scene.camera.yaw_deg += 10.0;
        assert_eq!(frame(&mut offscreen, &scene), ((2, 1), true), "orbit: nothing redrawn");
    }
    scene.lights[1].position.x += 0.2;
    assert_eq!(frame(&mut offscreen, &scene), ((3, 2), true), "one light edit: its map alone, and the cache");
    scene.lights[1].position.x += 0.2;
    assert_eq!(frame(&mut offscreen, &scene), ((4, 2), true), "dragged on: its map, it alone looked up");
    scene.lights[1].position.x += 0.2;
    assert_eq!(frame(&mut offscreen, &scene), ((5, 2), true), "dragged on: the other still from the cache");
    scene.materials[0].diffuse *= 0.5;
    assert_eq!(frame(&mut offscreen, &scene), ((5, 3), true), "the drag ends: the cache is baked");
    scene.camera.yaw_deg += 10.0;
    assert_eq!(frame(&mut offscreen, &scene), ((5, 3), true), "and kept");

    let mut view_lit = super::shadows::shadowed_tube();
    view_lit.lights.truncate(1);
    let mut offscreen = crate::support::offscreen();
    for k in 0..3 {
        view_lit.camera.yaw_deg += 10.0;
        assert_eq!(frame(&mut offscreen, &view_lit), ((k + 1, 0), false), "a light moving with the camera");
    }

    let mut model = world_lit_knot();
    let mut offscreen = crate::support::offscreen();
    assert_eq!(frame(&mut offscreen, &model), ((1, 1), true), "a model whose uv is one-to-one: baked");
    model.camera.yaw_deg += 10.0;
    assert_eq!(frame(&mut offscreen, &model), ((1, 1), true), "and kept while orbiting");
    let mut folded = folded_knot();
    let mut offscreen = crate::support::offscreen();
    frame(&mut offscreen, &folded);
    folded.camera.yaw_deg += 10.0;
    assert_eq!(frame(&mut offscreen, &folded), ((1, 0), false), "a model whose uv overlaps: no cache");

    let mut offscreen = crate::support::offscreen();
    offscreen.renderer.set_shadow_cache(false);
    frame(&mut offscreen, &scene);
    assert_eq!(frame(&mut offscreen, &scene), ((4, 0), false), "caching off: maps every frame, no cache");
}

/// A light moving with the camera beside one fixed in the world, while
/// the camera orbits: the world light is read from the cache baked on the
/// first frame, the moving one looked up in its map, drawn anew each
/// frame; each frame shows what the maps alone show.
#[test]
fn a_light_moving_with_the_camera_is_looked_up_beside_the_cached_ones() {
    let mut scene = super::shadows::shadowed_tube();
    assert_eq!(scene.lights.iter().map(|l| l.space).collect::<Vec<_>>(), [LightSpace::View, LightSpace::World]);
    let mask = BlendMask::default();
    let (mut offscreen, mut direct) = (crate::support::offscreen(), crate::support::offscreen());
    direct.renderer.set_shadow_cache(false);
    for k in 0..4 {
        let cached = offscreen.render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap();
        let stats = offscreen.renderer.stats();
        assert_eq!(
            (stats.shadow_layers, stats.shadow_cache_layers),
            (2 + k, 1),
            "frame {k}: the moving light's map alone"
        );
        assert!(offscreen.renderer.features().unwrap().shadow_cache, "frame {k}: the world light from the cache");
        let looked_up = direct.render_rgba8(&scene, &mask, (SIZE, SIZE)).unwrap();
        let error = image_error(&looked_up, &cached).flip_mean;
        println!("frame {k}: against the maps alone FLIP {error:.5}");
        assert!(error <= 0.001, "frame {k}: FLIP {error} against the maps alone");
        scene.camera.yaw_deg += 20.0;
    }
}
