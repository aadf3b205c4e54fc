//! Auto tessellation and Auto mask filtering: the plan meets its pixel
//! bound against the brute-force geometric error at that camera, keeps its
//! grid while the view does not ask for another, and picks the filter the
//! texel density calls for; the renderer draws an Auto scene exactly as the
//! scene with the plan's choices.

use std::path::Path;

use phongmix::accuracy::geometric::measured_screen_error;
use phongmix::geometry::auto::{self, ScreenView, Textures, ViewPlanner};
use phongmix::geometry::{self};
use phongmix::mask::BlendLayers;
use phongmix::preset;
use phongmix::scene::{MaskFilter, Scene, ShapeKind, Tessellation, TextureTransform};

const VIEW: (u32, u32) = (640, 480);
const TEXTURES: Textures = Textures { mask: (256, 256), paint: None };

fn auto_scene(kind: ShapeKind, distance: f32) -> Scene {
    let mut scene = Scene::with_shape(kind);
    scene.quality.tessellation = Tessellation::auto();
    scene.camera.distance = distance;
    scene
}

#[test]
fn auto_tessellation_meets_its_pixel_bound_at_several_distances() {
    for kind in [ShapeKind::Tube, ShapeKind::Sphere] {
        let mut last_cells = u64::MAX;
        for distance in [1.6f32, 3.0, 4.4, 12.0] {
            let scene = auto_scene(kind, distance);
            let plan = auto::plan_once(&scene, VIEW, TEXTURES).tessellation.expect("a grid shape has a plan");
            let drawn = auto::resolve(&scene, &auto::ViewPlan { tessellation: Some(plan), filter: None });
            assert_eq!(drawn.shape.resolution(), plan.resolution);
            let mesh = geometry::build(&drawn.shape);
            let brute = measured_screen_error(&drawn.shape, &mesh, &ScreenView::new(&scene, VIEW), 4);
            println!(
                "{kind:?} at {distance}: {:?}, predicted {:.3} px, brute force {brute:.3} px",
                plan.resolution, plan.predicted_px
            );
            assert!(plan.reachable && plan.predicted_px <= 0.5, "{kind:?} at {distance}: {plan:?}");
            assert!(brute <= 0.5 * 1.05, "{kind:?} at {distance}: the mesh is {brute} px from the surface");
            // Not wastefully fine either: the brute force error is near the
            // plan's aim (80 % of the target).
            assert!(brute >= 0.25, "{kind:?} at {distance}: {brute} px, far finer than asked");
            let cells = u64::from(plan.resolution.0) * u64::from(plan.resolution.1);
            assert!(cells < last_cells, "{kind:?}: farther away needs fewer cells ({cells} after {last_cells})");
            last_cells = cells;
        }
    }
}

#[test]
fn a_coarser_grid_than_the_plan_misses_the_target() {
    let scene = auto_scene(ShapeKind::Tube, 4.4);
    let plan = auto::plan_once(&scene, VIEW, TEXTURES).tessellation.unwrap();
    let (n, m) = plan.resolution;
    let field =
        auto::ErrorField::new(&geometry::surface_of(&scene.shape).view_samples(), &ScreenView::new(&scene, VIEW));
    assert!(field.error_px(n, m) <= 0.4 + 1e-9);
    // The plan aims at 80 % of the target; a grid with fewer cells that
    // is at least as fine both ways does not exist.
    for (nn, mm) in [(n - 1, m), (n, m - 1), (n * 9 / 10, m), (n, m * 9 / 10)] {
        assert!(field.error_px(nn, mm) > 0.4, "{nn}×{mm} also meets it: the plan is not the cheapest");
    }
}

#[test]
fn the_planner_keeps_its_grid_while_orbiting_and_replans_on_zoom() {
    let mut scene = auto_scene(ShapeKind::Tube, 4.4);
    let mut planner = ViewPlanner::default();
    let first = planner.plan(&scene, VIEW, TEXTURES).tessellation.unwrap();
    let mut grids = std::collections::BTreeSet::new();
    for step in 0..36 {
        scene.camera.yaw_deg += 1.0;
        let plan = planner.plan(&scene, VIEW, TEXTURES).tessellation.unwrap();
        assert!(plan.predicted_px <= 0.5, "step {step}: {plan:?}");
        grids.insert(plan.resolution);
    }
    // Planned 20 % under the target, the error stays in the band over
    // this orbit: the mesh is never rebuilt.
    assert_eq!(grids.into_iter().collect::<Vec<_>>(), [first.resolution], "an orbit of 36° rebuilt the mesh");
    // A small zoom out stays in the band too: the same grid, a smaller error.
    scene.camera.distance = 4.4 * 1.3;
    let out = planner.plan(&scene, VIEW, TEXTURES).tessellation.unwrap();
    assert_eq!(out.resolution, first.resolution, "a 30 % zoom out keeps the grid");
    assert!(out.predicted_px < first.predicted_px, "{out:?}");
    scene.camera.distance = 1.6;
    let near = planner.plan(&scene, VIEW, TEXTURES).tessellation.unwrap();
    assert!(near.resolution.0 > first.resolution.0 && near.predicted_px <= 0.5, "zooming in refines: {near:?}");
    scene.camera.distance = 12.0;
    let far = planner.plan(&scene, VIEW, TEXTURES).tessellation.unwrap();
    assert!(far.resolution.0 < first.resolution.0, "zooming out coarsens: {far:?}");
    // Fixed tessellation plans nothing and draws the shape's own grid.
    scene.quality.tessellation = Tessellation::Fixed;
    assert_eq!(planner.plan(&scene, VIEW, TEXTURES).tessellation, None);
}

fn filter_of(scene: &Scene, textures: Textures) -> auto::FilterPlan {
    let mut s = scene.clone();
    s.quality.mask_filter = MaskFilter::Auto;
    auto::plan_once(&s, VIEW, textures).filter.expect("Auto plans a filter")
}

#[test]
fn auto_filter_picks_bilinear_when_magnified_and_the_mip_chain_at_a_grazing_angle() {
    let mut close = Scene::with_shape(ShapeKind::Plane);
    close.texture_transform = TextureTransform::tiled(1.0, 1.0);
    close.camera.distance = 2.0;
    let magnified = filter_of(&close, TEXTURES);
    assert_eq!(magnified.filter, MaskFilter::Bilinear, "{magnified:?}");
    assert!(magnified.texels_per_px < 1.0);

    let checker = preset::load_file_or_built_in(Path::new("high-tiling-checker")).unwrap();
    let mask = checker.mask.clone();
    let textures = Textures::of(BlendLayers::from(&mask));
    let mut grazing = checker.scene.clone();
    grazing.camera.pitch_deg = 4.0;
    let plan = filter_of(&grazing, textures);
    assert_eq!(plan.filter, MaskFilter::Anisotropic16, "{plan:?}");
    assert!(plan.texels_per_px > 4.0 && plan.anisotropy > 4.0, "{plan:?}");
    let mut above = checker.scene.clone();
    above.camera.pitch_deg = 89.0;
    let plan = filter_of(&above, textures);
    assert!(plan.filter.uses_mipmaps(), "seen from above the checker is minified: {plan:?}");
}

#[test]
fn auto_filter_on_a_model_reads_its_triangles() {
    let loaded = preset::load_file_or_built_in(Path::new("painted-box")).unwrap();
    let layers = BlendLayers { pattern: &loaded.mask, paint: loaded.paint.as_ref() };
    let mut scene = loaded.scene.clone();
    scene.quality.tessellation = Tessellation::auto();
    scene.quality.mask_filter = MaskFilter::Auto;
    let plan = auto::plan_once(&scene, VIEW, Textures::of(layers));
    assert_eq!(plan.tessellation, None, "an imported model is drawn as its file gives it");
    let filter = plan.filter.expect("the model's triangles give a footprint");
    assert!(filter.texels_per_px.is_finite() && filter.texels_per_px > 0.0, "{filter:?}");
}

#[test]
fn the_renderer_draws_an_auto_scene_as_the_scene_with_the_plans_choices() {
    let mut offscreen = crate::support::offscreen();
    let checker = preset::load_file_or_built_in(Path::new("high-tiling-checker")).unwrap();
    let mut scene = checker.scene.clone();
    scene.camera.pitch_deg = 8.0;
    scene.quality.mask_filter = MaskFilter::Auto;
    let size = (320, 240);
    let plan = auto::plan_once(&scene, size, Textures::of(BlendLayers::from(&checker.mask)));
    let chosen = auto::resolve(&scene, &plan);
    assert_ne!(chosen.quality.mask_filter, MaskFilter::Auto);
    let drawn = offscreen.render_rgba8(&scene, &checker.mask, size).unwrap();
    let expected = offscreen.render_rgba8(&chosen, &checker.mask, size).unwrap();
    assert!(drawn == expected, "the Auto scene draws with the plan's filter");
    let mut bilinear = chosen.clone();
    bilinear.quality.mask_filter = MaskFilter::Bilinear;
    let other = offscreen.render_rgba8(&bilinear, &checker.mask, size).unwrap();
    assert!(other != drawn, "the choice matters for this view (else the test shows nothing)");

    let mut tube = auto_scene(ShapeKind::Tube, 3.0);
    tube.quality.mask_filter = MaskFilter::Auto;
    let mask = phongmix::mask::BlendMask::default();
    let plan = auto::plan_once(&tube, size, Textures::of(BlendLayers::from(&mask)));
    let drawn = offscreen.render_rgba8(&tube, &mask, size).unwrap();
    let expected = offscreen.render_rgba8(&auto::resolve(&tube, &plan), &mask, size).unwrap();
    assert!(drawn == expected, "the Auto grid is the one drawn");
}

#[test]
fn auto_settings_round_trip_through_a_preset_and_a_bad_target_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("auto.ron");
    let mut scene = auto_scene(ShapeKind::Sphere, 4.0);
    scene.quality.mask_filter = MaskFilter::Auto;
    scene.quality.tessellation = Tessellation::Auto { target_px: 1.25 };
    preset::save(&path, &scene, &phongmix::mask::BlendMask::default()).unwrap();
    let loaded = preset::load(&path).unwrap();
    assert_eq!(loaded.scene.quality, scene.quality);
    let text = std::fs::read_to_string(&path).unwrap();
    for bad in ["0.0", "NaN", "1000.0", "-1.0"] {
        let broken = text.replace("target_px: 1.25", &format!("target_px: {bad}"));
        assert_ne!(broken, text);
        std::fs::write(&path, broken).unwrap();
        let err = preset::load(&path).unwrap_err().to_string();
        assert!(err.contains("quality.tessellation.Auto.target_px") && err.contains("auto.ron"), "{bad}: {err}");
    }
}

#[test]
fn an_unreachable_target_keeps_the_finest_grid_over_an_orbit_and_stays_finite() {
    // Close to the tube where the curve starts (C(0) = (a + b, 0, 0)).
    let mut scene = auto_scene(ShapeKind::Tube, 0.15);
    scene.camera.target = glam::Vec3::new(1.38, 0.0, 0.0);
    scene.quality.tessellation = Tessellation::Auto { target_px: 0.05 };
    let mut planner = ViewPlanner::default();
    let first = planner.plan(&scene, VIEW, TEXTURES).tessellation.unwrap();
    assert!(!first.reachable && first.predicted_px.is_finite() && first.predicted_px > 0.05, "{first:?}");
    let cells = u64::from(first.resolution.0) * u64::from(first.resolution.1);
    assert!(cells <= auto::MAX_AUTO_CELLS, "{first:?}");
    for _ in 0..12 {
        scene.camera.yaw_deg += 3.0;
        scene.camera.pitch_deg -= 2.0;
        let plan = planner.plan(&scene, VIEW, TEXTURES).tessellation.unwrap();
        assert_eq!(plan.resolution, first.resolution, "the finest grid is not rebuilt every frame");
        assert!(plan.predicted_px.is_finite());
    }
    // The eye inside the tube: whatever is planned is finite and within the limits.
    let mut inside = auto_scene(ShapeKind::Tube, 4.4);
    inside.camera.target = glam::Vec3::new(1.38, 0.0, 0.0);
    inside.camera.distance = 0.01;
    let plan = auto::plan_once(&inside, VIEW, TEXTURES).tessellation.unwrap();
    assert!(plan.predicted_px.is_finite() && plan.resolution.0 >= 3 && plan.resolution.1 >= 3, "{plan:?}");
}

#[test]
fn what_the_view_does_not_show_asks_for_nothing() {
    // The camera looks past the tube: it lies in front of the eye but
    // outside the view, so no sample counts.
    let mut scene = auto_scene(ShapeKind::Tube, 4.4);
    scene.quality.mask_filter = MaskFilter::Auto;
    scene.camera.target = glam::Vec3::new(0.0, 0.0, 30.0);
    scene.camera.distance = 40.0;
    scene.camera.fov_y_deg = 10.0;
    let view = ScreenView::new(&scene, VIEW);
    let samples = geometry::surface_of(&scene.shape).view_samples();
    let in_front = samples.iter().filter(|s| {
        let eye = scene.camera.eye();
        (s.position - eye).dot(scene.camera.target.as_dvec3() - eye) > 0.0
    });
    assert!(in_front.count() > samples.len() / 2, "the tube is in front of the eye");
    assert!(samples.iter().all(|s| view.pixels_per_unit(s.position).is_none()), "and off screen");
    let plan = auto::plan_once(&scene, VIEW, TEXTURES);
    assert_eq!(plan.tessellation.unwrap().resolution, (3, 3), "{plan:?}");
    let filter = plan.filter.unwrap();
    assert_eq!((filter.filter, filter.minified_share), (MaskFilter::Bilinear, 0.0), "{filter:?}");
}

#[test]
fn the_finest_auto_grid_fits_a_small_memory_budget() {
    // Next to the tube with a tiny target, Auto asks for the finest grid it
    // builds; under a 16 MiB budget that grid must still fit (CPU and GPU copy).
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("close.ron");
    let mut scene = auto_scene(ShapeKind::Tube, 0.15);
    scene.camera.target = glam::Vec3::new(1.38, 0.0, 0.0);
    scene.quality.tessellation = Tessellation::Auto { target_px: 0.05 };
    preset::save(&path, &scene, &phongmix::mask::BlendMask::default()).unwrap();
    let out = dir.path().join("close.png");
    let result = std::process::Command::new(env!("CARGO_BIN_EXE_phongmix"))
        .args(["render", "--memory-budget", "16M", "--size", "640x480", "--preset"])
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&result.stdout), String::from_utf8_lossy(&result.stderr));
    assert!(result.status.success(), "{stdout}{stderr}");
    assert!(stdout.contains("not reachable"), "the target is out of reach: {stdout}");
    let grid = stdout.split("tessellation ").nth(1).and_then(|t| t.split(' ').next()).unwrap();
    let (n, m) = grid.split_once('×').map(|(n, m)| (n.parse::<u64>().unwrap(), m.parse::<u64>().unwrap())).unwrap();
    let bytes = (n + 1) * (m + 1) * 44 + n * m * 24;
    assert!(2 * bytes <= 16 << 20, "{n}×{m} ({bytes} bytes) over the budget");
    assert!(out.exists());
}
