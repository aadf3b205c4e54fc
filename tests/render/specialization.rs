//! Scene-driven specialization: every feature combination renders the same
//! image as the full shader, and the renderer does only the work a change
//! asks for (compiles, mesh builds, mask bytes).

use glam::Vec3;
use phongmix::gpu::Specialization;
use phongmix::mask::{BlendLayers, BlendMask, PaintLayer, TexelRect};
use phongmix::scene::{Scene, ShadingMode, Shape, Tube};
use phongmix::shading::Features;

const SIZE: (u32, u32) = (160, 120);

/// A scene with the given effects switched on or off.
fn combination(
    shading: ShadingMode,
    distinct: bool,
    specular: bool,
    ambient: bool,
    shadow: bool,
    normal_map: bool,
) -> Scene {
    let mut scene = Scene { shading, ..Scene::default() };
    scene.lights[0].shadow = shadow;
    if normal_map {
        let heights: Vec<f32> = (0..256).map(|i| ((i * 7) % 13) as f32 / 13.0).collect();
        let map = phongmix::mask::NormalMap::from_heights(16, 16, &heights, 2.0, "bumps");
        scene.materials[0].normal_map.image = phongmix::scene::NormalMapRef::new(std::sync::Arc::new(map));
    }
    if !distinct {
        scene.materials[1] = scene.materials[0].clone();
    }
    if !specular {
        scene.materials.iter_mut().for_each(|m| m.specular = Vec3::ZERO);
    }
    if !ambient {
        scene.ambient_light = Vec3::ZERO;
    }
    scene
}

/// Every combination of the switches, the paint layer on or off (a painted
/// layer or none), a normal map on material 0 or none.
fn all_combinations() -> Vec<(String, Scene, BlendMask, Option<PaintLayer>)> {
    let mut out = Vec::new();
    let paint = crate::support::painted_layer(&Scene::default().shape);
    // The figure mask, drawn once (each of the 384 combinations used to draw its own).
    let figure = BlendMask::default();
    for shading in [ShadingMode::TwoMaterialPhong, ShadingMode::Modulated, ShadingMode::BlendMask] {
        for bits in 0..128u8 {
            let [m, d, s, a, p, h, n] = [0, 1, 2, 3, 4, 5, 6].map(|i| bits & (1 << i) != 0);
            let scene = combination(shading, d, s, a, h, n);
            let mask = if m { figure.clone() } else { BlendMask::filled(8, 8, 0.35) };
            let name =
                format!("{shading:?} mask={m} distinct={d} specular={s} ambient={a} paint={p} shadow={h} normal={n}");
            out.push((name, scene, mask, p.then(|| paint.clone())));
        }
    }
    out
}

fn layers<'a>(mask: &'a BlendMask, paint: &'a Option<PaintLayer>) -> BlendLayers<'a> {
    BlendLayers { pattern: mask, paint: paint.as_ref() }
}

#[test]
fn features_follow_the_combination() {
    for (name, scene, mask, paint) in all_combinations() {
        let f = Features::of(&scene, layers(&mask, &paint));
        assert_eq!(
            f.paint,
            paint.is_some()
                && (scene.shading != ShadingMode::TwoMaterialPhong || scene.materials[0] != scene.materials[1]),
            "{name}: {f}"
        );
        if scene.shading == ShadingMode::TwoMaterialPhong {
            let distinct = scene.materials[0] != scene.materials[1];
            let varying = mask.uniform_value().is_none() || paint.is_some();
            assert_eq!(f.mix, distinct && varying, "{name}: {f}");
            assert_eq!(f.specular, scene.materials.iter().any(|m| m.specular != Vec3::ZERO), "{name}: {f}");
            assert_eq!(f.ambient, scene.ambient_light != Vec3::ZERO, "{name}: {f}");
        }
        let shadowed = scene.lights[0].shadow && scene.shading != ShadingMode::BlendMask;
        assert_eq!(f.shadow, shadowed, "{name}: shadows where the tube's light casts them: {f}");
        let mapped = scene.materials[0].normal_map.map().is_some() && scene.shading == ShadingMode::TwoMaterialPhong;
        assert_eq!(f.normal_map, mapped, "{name}: the normal map where a material has one: {f}");
    }
}

#[test]
fn specialized_pipelines_render_what_the_full_shader_renders() {
    let mut specialized = crate::support::offscreen();
    let mut full = crate::support::offscreen();
    full.renderer.set_specialization(Specialization::Full);
    // Compared pixel for pixel with the full shader, which looks the shadow
    // maps up: so do the specialized frames (the cache's own tests hold it
    // to the maps).
    specialized.renderer.set_shadow_cache(false);
    let mut keys = std::collections::HashSet::new();
    for (name, scene, mask, paint) in all_combinations() {
        let a = specialized.render_rgba8(&scene, layers(&mask, &paint), SIZE).unwrap();
        let b = full.render_rgba8(&scene, layers(&mask, &paint), SIZE).unwrap();
        keys.insert(specialized.renderer.features().expect("prepared").to_string());
        let worst = a.pixels().zip(b.pixels()).flat_map(|(p, q)| (0..3).map(move |c| p.0[c].abs_diff(q.0[c]))).max();
        assert!(worst <= Some(1), "{name}: specialized differs from full by {worst:?}/255");
        let lit = a.pixels().filter(|p| p.0[..3].iter().any(|c| *c > 40)).count();
        assert!(lit > 500, "{name}: the tube is visible ({lit} px)");
    }
    assert!(keys.len() >= 40, "the combinations reach many distinct pipelines: {keys:?}");
    assert_eq!(full.renderer.stats().pipeline_compiles, 3, "the full shader: one pipeline per mode");
}

#[test]
fn toggling_a_feature_twice_compiles_once_and_material_edits_compile_nothing() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    let mut scene = Scene::default();
    offscreen.render_rgba8(&scene, &mask, SIZE).unwrap();
    let start = offscreen.renderer.stats();
    scene.materials[0].diffuse.x = 0.9;
    offscreen.render_rgba8(&scene, &mask, SIZE).unwrap();
    let edited = offscreen.renderer.stats();
    assert_eq!((edited.pipeline_compiles, edited.mesh_builds), (start.pipeline_compiles, start.mesh_builds));
    assert_eq!(edited.uniform_writes, start.uniform_writes + 1);
    assert_eq!(edited.mask_uploads, start.mask_uploads, "the mask did not change");
    let speculars = scene.materials.each_ref().map(|m| m.specular);
    for _ in 0..2 {
        scene.materials.iter_mut().for_each(|m| m.specular = Vec3::ZERO);
        offscreen.render_rgba8(&scene, &mask, SIZE).unwrap();
        for (m, s) in scene.materials.iter_mut().zip(speculars) {
            m.specular = s;
        }
        offscreen.render_rgba8(&scene, &mask, SIZE).unwrap();
    }
    assert_eq!(
        offscreen.renderer.stats().pipeline_compiles,
        start.pipeline_compiles + 1,
        "one new pipeline, then cached"
    );
}

#[test]
fn a_region_edit_uploads_only_its_rectangle() {
    let mut offscreen = crate::support::offscreen();
    let scene = Scene::default();
    let mut mask = BlendMask::filled(512, 512, 0.0);
    mask.values_mut()[0] = 1.0;
    let before = offscreen.render_rgba8(&scene, &mask, SIZE).unwrap();
    let start = offscreen.renderer.stats();
    assert_eq!(start.mask_bytes_uploaded, 512 * 512 * 2, "first upload: the whole R16Float mask");
    // A band a third of the mask high: with the 38 × 2 tiling it shows all along the tube.
    let rect = TexelRect { x: 64, y: 128, width: 320, height: 170 };
    let values = mask.values_mut_within(rect);
    for y in 128..298 {
        values[y * 512 + 64..y * 512 + 384].fill(1.0);
    }
    let image = offscreen.render_rgba8(&scene, &mask, SIZE).unwrap();
    let after = offscreen.renderer.stats();
    assert_eq!(after.mask_uploads, start.mask_uploads + 1);
    assert_eq!(after.mask_bytes_uploaded - start.mask_bytes_uploaded, 320 * 170 * 2, "only the rectangle");
    let changed = image.pixels().zip(before.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > (SIZE.0 * SIZE.1 / 40) as usize, "the edit is visible ({changed} pixels changed)");
    let mut fresh = crate::support::offscreen();
    assert_eq!(image, fresh.render_rgba8(&scene, &mask, SIZE).unwrap(), "same image as a full upload");
}

#[test]
fn a_shape_edit_with_the_same_grid_rewrites_the_buffers_in_place() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    let mut scene = Scene::default();
    offscreen.render_rgba8(&scene, &mask, SIZE).unwrap();
    scene.shape = Shape::Tube(Tube { radius: 0.2, ..Tube::default() });
    let image = offscreen.render_rgba8(&scene, &mask, SIZE).unwrap();
    assert_eq!(offscreen.renderer.stats().mesh_builds, 2);
    let mut fresh = crate::support::offscreen();
    assert_eq!(image, fresh.render_rgba8(&scene, &mask, SIZE).unwrap(), "same image as new buffers");
}

#[test]
fn each_switch_really_removes_its_effect() {
    let mask = BlendMask::default();
    let mut seed = Scene::default();
    seed.lights[0].shadow = true;
    let flat = seed.clone();
    let heights: Vec<f32> = (0..256).map(|i| ((i * 7) % 13) as f32 / 13.0).collect();
    let map = phongmix::mask::NormalMap::from_heights(16, 16, &heights, 2.0, "bumps");
    // Both materials share the map: without mixing, material 0 (premixed) keeps it.
    let map = phongmix::scene::NormalMapRef::new(std::sync::Arc::new(map));
    seed.materials.iter_mut().for_each(|m| m.normal_map.image = map.clone());
    let painted = Some(crate::support::painted_layer(&seed.shape));
    let mut forced = crate::support::offscreen();
    let mut plain = crate::support::offscreen();
    // Like the forced frames, the plain ones look the maps up (the shadow
    // cache's own tests hold it to the maps).
    plain.renderer.set_shadow_cache(false);
    let all = Features::of(&seed, layers(&mask, &painted));
    assert!(
        all.mask && all.mix && all.specular && all.ambient && all.paint && all.shadow && all.normal_map,
        "a painted, normal-mapped seed scene whose light casts shadows needs every switch: {all:?}"
    );
    let mut no_shadow = seed.clone();
    no_shadow.lights[0].shadow = false;
    let mut no_specular = seed.clone();
    no_specular.materials.iter_mut().for_each(|m| m.specular = Vec3::ZERO);
    let mut no_ambient = seed.clone();
    no_ambient.ambient_light = Vec3::ZERO;
    // Without the mask texture β is the constant 0 of a non-uniform mask;
    // without mixing, material 0 is the premixed material (at that β);
    // without the paint switch, the pattern alone.
    let black = BlendMask::filled(mask.width(), mask.height(), 0.0);
    let mut one_material = seed.clone();
    one_material.materials[1] = one_material.materials[0].clone();
    for (switch, features, expected, expected_mask, expected_paint) in [
        ("specular", Features { specular: false, ..all }, &no_specular, &mask, &painted),
        ("ambient", Features { ambient: false, ..all }, &no_ambient, &mask, &painted),
        ("mask", Features { mask: false, ..all }, &seed, &black, &painted),
        ("mix", Features { mix: false, ..all }, &one_material, &mask, &painted),
        ("paint", Features { paint: false, ..all }, &seed, &mask, &None),
        ("shadow", Features { shadow: false, ..all }, &no_shadow, &mask, &painted),
        ("normal map", Features { normal_map: false, ..all }, &flat, &mask, &painted),
    ] {
        forced.renderer.set_specialization(Specialization::Forced(features));
        let image = forced.render_rgba8(&seed, layers(&mask, &painted), SIZE).unwrap();
        let unforced = plain.render_rgba8(&seed, layers(&mask, &painted), SIZE).unwrap();
        assert_ne!(image, unforced, "{switch} off changes the image");
        let reference = plain.render_rgba8(expected, layers(expected_mask, expected_paint), SIZE).unwrap();
        let worst = image
            .pixels()
            .zip(reference.pixels())
            .flat_map(|(p, q)| (0..3).map(move |c| p.0[c].abs_diff(q.0[c])))
            .max();
        assert!(worst <= Some(1), "{switch} off = the scene without {switch} ({worst:?})");
    }
}

/// Painting uploads only the paint layer's dirty rectangle (both planes),
/// an empty layer uploads nothing and binds the stand-in, and erasing
/// everything switches the layer off again.
#[test]
fn the_paint_layer_uploads_only_what_a_stroke_changed() {
    use phongmix::geometry::surface_atlas;
    use phongmix::mask::Brush;
    let mut offscreen = crate::support::offscreen();
    let scene = Scene::default();
    let mask = BlendMask::default();
    let mut paint = PaintLayer::empty(1024, 48);
    offscreen.render_rgba8(&scene, BlendLayers::new(&mask, &paint), SIZE).unwrap();
    let start = offscreen.renderer.stats();
    assert_eq!(
        (start.paint_uploads, offscreen.renderer.features().map(|f| f.paint)),
        (0, Some(false)),
        "empty: no layer"
    );
    let atlas = surface_atlas(&scene.shape, &paint).expect("within the memory budget");
    let brush = Brush { radius: 6.0, hardness: 1.0, ..Brush::default() };
    paint.paint_stroke_on_surface(&atlas, &brush, &[(500.0, 24.0)]);
    offscreen.render_rgba8(&scene, BlendLayers::new(&mask, &paint), SIZE).unwrap();
    let first = offscreen.renderer.stats();
    assert_eq!(first.paint_bytes_uploaded, 2 * 1024 * 48 * 2, "the first stroke uploads both planes");
    paint.paint_stroke_on_surface(&atlas, &brush, &[(700.0, 24.0)]);
    offscreen.render_rgba8(&scene, BlendLayers::new(&mask, &paint), SIZE).unwrap();
    let second = offscreen.renderer.stats().paint_bytes_uploaded - first.paint_bytes_uploaded;
    let whole = first.paint_bytes_uploaded - start.paint_bytes_uploaded;
    assert!(second > 0 && second * 100 < whole, "one stamp's rectangle on each plane: {second} of {whole} bytes");
    assert!(offscreen.renderer.features().is_some_and(|f| f.paint));
    let eraser = Brush { radius: 20.0, mode: phongmix::mask::BrushMode::Erase, ..brush };
    paint.paint_stroke_on_surface(&atlas, &eraser, &[(500.0, 24.0), (700.0, 24.0)]);
    assert!(paint.is_empty());
    let erased = offscreen.render_rgba8(&scene, BlendLayers::new(&mask, &paint), SIZE).unwrap();
    assert!(offscreen.renderer.features().is_some_and(|f| !f.paint), "erased: the layer is off again");
    assert_eq!(erased, crate::support::offscreen().render_rgba8(&scene, &mask, SIZE).unwrap(), "the pattern alone");
}

#[test]
fn a_region_edit_with_a_mip_chain_rewrites_only_the_texels_above_it() {
    use phongmix::scene::MaskFilter;
    let mut offscreen = crate::support::offscreen();
    let mut scene = Scene::default();
    scene.quality.mask_filter = MaskFilter::Trilinear;
    let mut mask = BlendMask::filled(256, 256, 0.0);
    mask.values_mut()[0] = 1.0;
    offscreen.render_rgba8(&scene, &mask, SIZE).unwrap();
    let start = offscreen.renderer.stats();
    let full_chain: u64 = (0..9).map(|k| (256u64 >> k).pow(2) * 2).sum();
    assert_eq!(start.mask_bytes_uploaded, full_chain, "first upload: all nine levels");
    let rect = TexelRect { x: 64, y: 32, width: 16, height: 8 };
    mask.values_mut_within(rect)[35 * 256 + 70] = 1.0;
    let image = offscreen.render_rgba8(&scene, &mask, SIZE).unwrap();
    let uploaded = offscreen.renderer.stats().mask_bytes_uploaded - start.mask_bytes_uploaded;
    // 16×8, then 8×4, 4×2, 2×1, and one texel for each of the five levels above.
    assert_eq!(uploaded, (128 + 32 + 8 + 2 + 5) * 2);
    let mut fresh = crate::support::offscreen();
    assert!(image == fresh.render_rgba8(&scene, &mask, SIZE).unwrap(), "same image as a full upload");
}
