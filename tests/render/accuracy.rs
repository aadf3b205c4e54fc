//! The quality ladder: the reference converges, error falls with
//! tessellation, the analytic geometric error matches a brute-force
//! measurement, per-fragment beats per-vertex, filtering beats nearest on a
//! high-tiling scene, and `phongmix bench` writes its three files.

use std::path::Path;

use phongmix::accuracy::geometric::{analytic_error, measured_error};
use phongmix::accuracy::image_error;
use phongmix::accuracy::ladder::{self, Dimension, LevelResult};
use phongmix::geometry;
use phongmix::mask::BlendMask;
use phongmix::preset;
use phongmix::scene::{Scene, Shape, Tube};
use phongmix::shading::{ReferenceOptions, render_reference};

const SIZE: (u32, u32) = (192, 144);

fn flip_of<'a>(results: &'a [LevelResult], name: &str) -> &'a LevelResult {
    results.iter().find(|r| r.level.name == name).unwrap_or_else(|| panic!("level {name}"))
}

#[test]
fn the_default_scene_ladder_behaves_as_expected() {
    let (scene, mask) = (Scene::default(), BlendMask::default());
    let mut offscreen = crate::support::offscreen();
    let (levels, skipped) = ladder::levels(&scene, offscreen.renderer.supports_f16());
    for reason in &skipped {
        println!("level skipped: {reason}");
    }
    let results = ladder::run(&mut offscreen, &scene, &mask, SIZE, &levels, &mut |_, _, _| true).unwrap();
    assert_eq!(results.len(), levels.len());

    // The reference converges: 2×2 against 4×4 supersampling is closer than
    // any level drawn at one shading sample per pixel.
    let (n, m) = (4096, 64);
    let coarse =
        render_reference(&scene, &mask, SIZE.0, SIZE.1, ReferenceOptions { supersample: 2, raster_grid: Some((n, m)) })
            .unwrap();
    let convergence = image_error(&ladder::reference_image(&scene, &mask, SIZE).unwrap(), &coarse.to_rgba8()).flip_mean;
    for r in results.iter().filter(|r| r.level.supersample == 1) {
        assert!(convergence < r.flip_mean, "reference 2×2 vs 4×4 ({convergence}) < {} ({})", r.level.name, r.flip_mean);
    }
    // More shading samples per pixel: closer to the reference.
    let [ss2, ss4] = ["supersample 2×2", "supersample 4×4"].map(|n| flip_of(&results, n).flip_mean);
    assert!(ss4 < ss2 && ss2 < flip_of(&results, "per-fragment lighting").flip_mean, "{ss2} {ss4}");

    // Identical frames under other names are measured once, and say so.
    for (k, r) in results.iter().enumerate() {
        match &r.same_as {
            Some(earlier) => {
                let e = flip_of(&results, earlier);
                assert!(e.same_as.is_none() && e.level.draws_as(&r.level, &scene), "{} = {earlier}", r.level.name);
                assert_eq!((e.flip_mean, e.time_ms), (r.flip_mean, r.time_ms), "{}: one measurement", r.level.name);
            }
            None => assert!(
                !results[..k].iter().any(|o| o.same_as.is_none() && o.level.draws_as(&r.level, &scene)),
                "{} was measured twice",
                r.level.name
            ),
        }
    }
    // The split by region sums to the whole, and each setting fixes its own
    // region: MSAA the edges, supersampling the β transitions.
    for r in &results {
        let parts = r.regions.unwrap_or_else(|| panic!("{}: split by region", r.level.name));
        let sum: f32 = parts.iter().sum();
        assert!(
            (sum - r.flip_mean).abs() <= 1e-4 + 1e-3 * r.flip_mean,
            "{}: {parts:?} vs {}",
            r.level.name,
            r.flip_mean
        );
    }
    let [one, msaa, ss4] =
        ["per-fragment lighting", "MSAA 4×", "supersample 4×4"].map(|n| flip_of(&results, n).regions.unwrap());
    assert!(msaa[0] < 0.9 * one[0], "MSAA lowers the edges' error: {msaa:?} vs {one:?}");
    assert!(ss4[2] < 0.5 * one[2], "supersampling lowers the β transitions': {ss4:?} vs {one:?}");
    let map = phongmix::accuracy::regions::RegionMap::of(&scene, &mask, SIZE).unwrap();
    assert!(map.shares().iter().all(|s| *s > 0.0), "the seed's view has every region: {:?}", map.shares());
    // An imported model's pixels are sampled from its triangles: its view splits too.
    let knot = crate::support::knot_scene();
    let shares = phongmix::accuracy::regions::RegionMap::of(&knot, &mask, SIZE).unwrap().shares();
    assert!(shares.iter().all(|s| *s > 0.0), "the knot's view has every region: {shares:?}");
    let once = results.iter().filter(|r| r.same_as.is_some()).count();
    assert!(once >= 3, "per-fragment lighting, MSAA 1×, mask bilinear and f32 lighting draw the same: {once}");

    // Error falls as tessellation rises until it reaches the image's sampling
    // floor (1 sample per pixel against 16); past it, it stays within 0.003.
    let tess: Vec<&LevelResult> = results.iter().filter(|r| r.level.dimension == Dimension::Tessellation).collect();
    for w in tess.windows(2) {
        assert!(w[1].flip_mean <= w[0].flip_mean + 0.003, "{} → {}", w[0].level.name, w[1].level.name);
        assert!(
            w[1].geometric_error < w[0].geometric_error,
            "geometric error falls: {} → {}",
            w[0].level.name,
            w[1].level.name
        );
    }
    assert!(tess[0].flip_mean > tess.last().unwrap().flip_mean * 1.5, "the coarsest mesh is clearly worse");
    let front = ladder::pareto_front(&results);
    assert!(front.iter().any(|on| *on) && !front.iter().all(|on| *on));
    for r in &results {
        assert!(r.time_ms > 0.0 && r.time_ms.is_finite(), "{}: measured time", r.level.name);
        assert!(r.time_spread >= 0.0 && r.time_spread.is_finite(), "{}: the rounds' spread", r.level.name);
        // Lavapipe renders on this process's threads: each frame costs it CPU time.
        let cpu = r.cpu_ms.expect("Linux says each thread's CPU time");
        assert!(cpu > 0.0 && cpu.is_finite(), "{}: whole-process CPU per frame {cpu}", r.level.name);
        assert_eq!(r.flip_map.dimensions(), SIZE);
    }
}

#[test]
fn per_fragment_lighting_beats_per_vertex_on_the_default_scene() {
    let (scene, mask) = (Scene::default(), BlendMask::default());
    let mut offscreen = crate::support::offscreen();
    let (levels, _) = ladder::levels(&scene, false);
    let shading: Vec<_> =
        levels.into_iter().filter(|l| matches!(l.dimension, Dimension::Shading | Dimension::Msaa)).collect();
    let results = ladder::run(&mut offscreen, &scene, &mask, (320, 240), &shading, &mut |_, _, _| true).unwrap();
    let (fragment, vertex) = (flip_of(&results, "per-fragment lighting"), flip_of(&results, "per-vertex lighting"));
    assert!(
        fragment.flip_mean < vertex.flip_mean,
        "per fragment {} < per vertex {}",
        fragment.flip_mean,
        vertex.flip_mean
    );
}

#[test]
fn analytic_geometric_error_matches_a_brute_force_measurement() {
    // From 256×16 up (a segment of the default curve turns under ~0.7 rad);
    // at 128×12 the second-order formula overestimates by about 10 %.
    for (n, m) in [(256, 16), (600, 32), (1024, 32), (2048, 48)] {
        let shape = Shape::Tube(Tube { segments_along: n, segments_around: m, ..Tube::default() });
        let mesh = geometry::build(&shape);
        let (analytic, measured) = (analytic_error(&shape), measured_error(&shape, &mesh, 4));
        let ratio = analytic / measured;
        assert!((ratio - 1.0).abs() < 0.05, "{n}×{m}: analytic {analytic:.3e} vs measured {measured:.3e}");
    }
}

#[test]
fn mipmapped_and_bilinear_filtering_beat_nearest_on_a_high_tiling_scene() {
    let loaded = preset::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/high-tiling-checker.ron")).unwrap();
    let mut offscreen = crate::support::offscreen();
    let (levels, _) = ladder::levels(&loaded.scene, false);
    let filters: Vec<_> = levels.into_iter().filter(|l| l.dimension == Dimension::Filtering).collect();
    let results =
        ladder::run(&mut offscreen, &loaded.scene, &loaded.mask, SIZE, &filters, &mut |_, _, _| true).unwrap();
    let nearest = flip_of(&results, "mask nearest").flip_mean;
    for name in ["mask bilinear", "mask trilinear", "mask anisotropic 16×"] {
        assert!(flip_of(&results, name).flip_mean < nearest, "{name} < nearest ({nearest})");
    }
}

#[test]
fn bench_writes_a_csv_a_report_and_a_plot() {
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bench-cli");
    let _ = std::fs::remove_dir_all(&out);
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_phongmix"))
        .args(["bench", "--size", "64x48", "--out"])
        .arg(&out)
        .output()
        .expect("run phongmix bench");
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut rows = csv.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    assert_eq!(header[0], "level");
    let rows: Vec<Vec<&str>> = rows.map(|l| l.split(',').collect()).collect();
    let mut offscreen = crate::support::offscreen();
    let (levels, _) = ladder::levels(&Scene::default(), offscreen.renderer.supports_f16());
    assert_eq!(rows.len(), levels.len(), "one row per level");
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no {name} column"));
    let (flip_at, floor_at, time_at) = (column("flip_mean"), column("reference_floor_flip"), column("time_ms"));
    let floor: f64 = rows[0][floor_at].parse().unwrap();
    assert!(floor > 0.0 && floor < 0.05, "the reference's own error: {floor}");
    for (row, level) in rows.iter().zip(&levels) {
        assert_eq!(row.len(), header.len());
        assert_eq!(row[0], level.name);
        let flip: f64 = row[flip_at].parse().unwrap();
        let time: f64 = row[time_at].parse().unwrap();
        assert!(flip > 0.0 && time > 0.0, "{row:?}");
        assert_eq!(row[floor_at].parse::<f64>().unwrap(), floor, "the floor beside every error");
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("| level | FLIP mean | reference floor |") && md.contains("Reference floor: FLIP"), "{md}");
    let plot = image::open(out.join("accuracy.png")).expect("a PNG plot");
    assert!(plot.width() > 400);
    let _ = &mut offscreen;
}

/// The ladder measures a painted scene with its paint layer: a level's image
/// is closer to the painted reference than to the one without the scratch,
/// and nearest filtering still loses to bilinear.
#[test]
fn the_ladder_measures_painted_scenes_with_their_paint_layer() {
    let loaded = preset::load_file_or_built_in(Path::new("scratched-tube")).unwrap();
    assert!(loaded.paint.is_some(), "the shipped preset paints its surface");
    let mut offscreen = crate::support::offscreen();
    let (levels, _) = ladder::levels(&loaded.scene, false);
    let filters: Vec<_> = levels.into_iter().filter(|l| l.dimension == Dimension::Filtering).collect();
    let results =
        ladder::run(&mut offscreen, &loaded.scene, loaded.layers(), SIZE, &filters, &mut |_, _, _| true).unwrap();
    let painted = ladder::reference_image(&loaded.scene, loaded.layers(), SIZE).unwrap();
    let unpainted = ladder::reference_image(&loaded.scene, &loaded.mask, SIZE).unwrap();
    let paint_shows = image_error(&painted, &unpainted).flip_mean;
    assert!(paint_shows > 0.002, "the scratch shows in the reference ({paint_shows})");
    let bilinear = filters.iter().find(|l| l.name == "mask bilinear").unwrap();
    let against_unpainted =
        ladder::measure(&mut offscreen, &loaded.scene, loaded.layers(), &unpainted, bilinear).unwrap();
    let against_painted = flip_of(&results, "mask bilinear").flip_mean;
    println!(
        "bilinear: FLIP {against_painted:.4} against the painted reference, {:.4} without",
        against_unpainted.flip_mean
    );
    assert!(against_painted < against_unpainted.flip_mean, "the level's image and the reference both have the paint");
    assert!(flip_of(&results, "mask bilinear").flip_mean < flip_of(&results, "mask nearest").flip_mean);
}

/// The ladder on an imported model: no tessellation levels (the UI says
/// why), every other level measured against the reference that shades the
/// model's own triangles (4 × 4 samples per pixel): per-fragment lighting
/// beats per-vertex, and 4× MSAA beats none (most of what is left is the
/// minified stripes' aliasing, which MSAA does not sample).
#[test]
fn the_ladder_runs_on_an_imported_model_without_tessellation_levels() {
    let loaded = preset::load_file_or_built_in(Path::new("torus-knot")).unwrap();
    let mut offscreen = crate::support::offscreen();
    let (levels, skipped) = ladder::levels(&loaded.scene, false);
    assert!(levels.iter().all(|l| l.dimension != Dimension::Tessellation));
    assert!(skipped.iter().any(|s| s.contains("imported model")), "{skipped:?}");
    let shading: Vec<_> =
        levels.into_iter().filter(|l| matches!(l.dimension, Dimension::Shading | Dimension::Msaa)).collect();
    let results =
        ladder::run(&mut offscreen, &loaded.scene, loaded.layers(), SIZE, &shading, &mut |_, _, _| true).unwrap();
    let (vertex, fragment) = (flip_of(&results, "per-vertex lighting"), flip_of(&results, "per-fragment lighting"));
    println!("torus knot: per-vertex FLIP {:.4}, per-fragment {:.4}", vertex.flip_mean, fragment.flip_mean);
    assert!(fragment.flip_mean < vertex.flip_mean);
    let (none, four) = (flip_of(&results, "MSAA 1×"), flip_of(&results, "MSAA 4×"));
    println!("torus knot: MSAA 1× FLIP {:.4}, 4× {:.4}", none.flip_mean, four.flip_mean);
    assert!(four.flip_mean < none.flip_mean, "antialiased silhouettes are closer to the reference");
}

/// The ladder reaches the reference: its best configuration (every pixel
/// shaded at the reference's 4 × 4 samples, the finest mesh, f32) measures
/// within twice the reference's own floor on the tube, sphere, plane and a
/// model.
#[test]
fn the_best_configuration_measures_within_twice_the_reference_floor() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    let mut scenes: Vec<(&str, Scene)> =
        phongmix::scene::ShapeKind::ALL.into_iter().map(|kind| (kind.name(), Scene::with_shape(kind))).collect();
    scenes.push(("model", crate::support::knot_scene()));
    for (name, scene) in scenes {
        let reference = ladder::reference_image(&scene, &mask, SIZE).unwrap();
        let floor = ladder::reference_floor(&scene, &mask, &reference).unwrap().flip_mean;
        let best = ladder::measure(&mut offscreen, &scene, &mask, &reference, &ladder::Level::best(&scene)).unwrap();
        println!("{name}: best FLIP {:.4} against a floor of {floor:.4} ({:.1} ms)", best.flip_mean, best.time_ms);
        assert!(best.flip_mean <= 2.0 * floor, "{name}: best {} > 2 × floor {floor}", best.flip_mean);
    }
}

#[test]
fn a_second_run_of_the_same_scene_reuses_the_reference_and_a_changed_one_does_not() {
    let (scene, mask) = (Scene::default(), BlendMask::default());
    let mut offscreen = crate::support::offscreen();
    let (levels, _) = ladder::levels(&scene, offscreen.renderer.supports_f16());
    let levels = &levels[..2];
    let size = (48, 36);
    let mut memo = phongmix::accuracy::ReferenceMemo::default();
    let mut run = |scene: &Scene, mask: &BlendMask, memo: &mut phongmix::accuracy::ReferenceMemo| {
        ladder::run_with_floor(&mut offscreen, scene, mask, size, levels, memo, &mut |_, _, _| true).unwrap()
    };
    let (first, floor) = run(&scene, &mask, &mut memo);
    let (again, floor_again) = run(&scene, &mask, &mut memo);
    assert_eq!(memo.computed(), 1, "the same scene, images and size: one reference");
    assert_eq!(floor, floor_again, "the floor is kept with it");
    for (a, b) in first.iter().zip(&again) {
        assert_eq!(a.flip_mean, b.flip_mean, "{}: the same reference, the same error", a.level.name);
    }
    // Another light, other images (a new revision), another size: each renders again.
    let mut lit = scene.clone();
    lit.lights[0].color = glam::Vec3::new(1.0, 0.5, 0.25);
    run(&lit, &mask, &mut memo);
    assert_eq!(memo.computed(), 2);
    let repainted = BlendMask::default();
    run(&lit, &repainted, &mut memo);
    assert_eq!(memo.computed(), 3, "a mask of another revision");
    let (_, lit_floor) = run(&lit, &repainted, &mut memo);
    assert_eq!(memo.computed(), 3);
    assert_ne!(lit_floor, floor, "the floor is the lit scene's, not the first one's");
}
