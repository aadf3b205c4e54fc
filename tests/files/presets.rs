//! Presets: the shipped library round-trips and renders as its golden image;
//! every kind of bad file is reported with its file, position and field.

use std::path::{Path, PathBuf};

use phongmix::mask::BlendMask;
use phongmix::preset::{self, FORMAT_VERSION, PresetError};
use phongmix::scene::Scene;

fn library() -> Vec<PathBuf> {
    let presets = preset::list(&Path::new(env!("CARGO_MANIFEST_DIR")).join("presets"));
    assert!(presets.len() >= 6, "the library ships at least six presets: {presets:?}");
    presets
}

fn temp_dir(name: &str) -> PathBuf {
    crate::support::temp_dir(&format!("presets-{name}"))
}

fn seed_text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/seed-tube.ron")).unwrap()
}

#[test]
fn every_shipped_preset_round_trips() {
    let dir = temp_dir("round-trip");
    for path in library() {
        let loaded = preset::load(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(loaded.mask_problem, None, "{} ships its mask", path.display());
        assert_eq!(loaded.paint_problem, None, "{} ships its paint layer", path.display());
        let copy = dir.join(path.file_name().unwrap());
        preset::save(&copy, &loaded.scene, loaded.layers()).unwrap();
        let again = preset::load(&copy).unwrap();
        assert_eq!(again.scene, loaded.scene, "{}", path.display());
        assert_eq!(again.mask, loaded.mask, "{}", path.display());
        assert_eq!(again.paint.is_some(), loaded.paint.is_some(), "{}", path.display());
        assert_eq!(again.paint, loaded.paint, "{}: the paint layer bit for bit", path.display());
        if loaded.paint.is_some() {
            let name = again.paint_path.as_ref().unwrap().file_name().unwrap().to_string_lossy().into_owned();
            assert!(name.contains(".paint-"), "{name}");
        }
        assert_eq!(again.mask_path.parent(), copy.parent(), "the mask is saved beside the preset");
        let name = again.mask_path.file_name().unwrap().to_string_lossy().into_owned();
        let stem = copy.file_stem().unwrap().to_string_lossy().into_owned();
        assert!(name.starts_with(&format!("{stem}.mask-")) && name.ends_with(".png"), "{name}");
    }
}

#[test]
fn shipped_presets_differ_from_each_other() {
    let scenes: Vec<Scene> = library().iter().map(|p| preset::load(p).unwrap().scene).collect();
    for (i, a) in scenes.iter().enumerate() {
        for b in &scenes[i + 1..] {
            assert_ne!(a, b);
        }
    }
}

/// Golden renders of each shipped preset; `PHONGMIX_BLESS=1` rewrites them.
#[test]
fn shipped_presets_match_their_golden_renders() {
    let golden_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let bless = std::env::var_os("PHONGMIX_BLESS").is_some();
    let mut offscreen = crate::support::offscreen();
    for path in library() {
        let loaded = preset::load(&path).unwrap();
        let image = offscreen.render_rgba8(&loaded.scene, loaded.layers(), (200, 150)).unwrap();
        let golden_path = golden_dir.join(format!("{}.png", path.file_stem().unwrap().to_string_lossy()));
        if bless {
            std::fs::create_dir_all(&golden_dir).unwrap();
            image.save(&golden_path).unwrap();
            continue;
        }
        let golden = image::open(&golden_path)
            .unwrap_or_else(|e| panic!("{}: {e} (PHONGMIX_BLESS=1 writes it)", golden_path.display()))
            .to_rgba8();
        let error = phongmix::accuracy::image_error(&image, &golden);
        // The renderer is deterministic on one driver; this leaves room for rasterization ties only.
        if error.flip_mean > 0.002 {
            let out = crate::support::artifact_dir().join(golden_path.file_name().unwrap());
            image.save(&out).unwrap();
            panic!("{}: FLIP {} vs golden (got {})", path.display(), error.flip_mean, out.display());
        }
    }
}

/// Every shipped preset against the f64 reference, so a golden that
/// recorded a bug of the renderer under test cannot hide it.
#[test]
fn shipped_presets_match_the_f64_reference() {
    use phongmix::shading::{ReferenceOptions, render_reference};
    let mut offscreen = crate::support::offscreen();
    let mut sensitive = 0;
    for path in library() {
        let loaded = preset::load(&path).unwrap();
        let gpu = offscreen.render_rgba8(&loaded.scene, loaded.layers(), (200, 150)).unwrap();
        let reference =
            render_reference(&loaded.scene, loaded.layers(), 200, 150, ReferenceOptions::default()).unwrap();
        let flip = phongmix::accuracy::image_error(&reference.to_rgba8(), &gpu).flip_mean;
        println!("{}: FLIP {flip:.4} against the reference", path.display());
        // Measured ≤ 0.0018 on lavapipe; with shadows (studio-lights) 0.0033:
        // the maps' filtered edges against the reference's exact ones.
        let shadowed = phongmix::shading::Features::of(&loaded.scene, loaded.layers()).shadow;
        let bound = if shadowed { SHADOWED_REFERENCE_BOUND } else { REFERENCE_BOUND };
        assert!(flip <= bound, "{}: FLIP {flip} > {bound}", path.display());
        // The bound is tight enough to see a doubled shininess.
        let mut doubled = loaded.scene.clone();
        doubled.materials.iter_mut().for_each(|m| m.shininess *= 2.0);
        let wrong = offscreen.render_rgba8(&doubled, loaded.layers(), (200, 150)).unwrap();
        let visible = phongmix::accuracy::image_error(&gpu, &wrong).flip_mean > REFERENCE_BOUND;
        let wrong_flip = phongmix::accuracy::image_error(&reference.to_rgba8(), &wrong).flip_mean;
        println!("  doubled shininess: FLIP {wrong_flip:.4} (visible in this view: {visible})");
        if visible {
            sensitive += 1;
            assert!(wrong_flip > REFERENCE_BOUND, "{}: a doubled shininess passes ({wrong_flip})", path.display());
        }
    }
    assert!(sensitive >= 5, "the check saw a doubled shininess in {sensitive} presets");
}

/// FLIP a shipped preset's GPU image may have against the f64 reference.
/// The bound where shadow maps are drawn.
const SHADOWED_REFERENCE_BOUND: f32 = 0.005;
const REFERENCE_BOUND: f32 = 0.003;

/// Writes `text` as a preset next to a valid mask and loads it.
fn load_text(dir: &Path, name: &str, text: &str) -> Result<preset::LoadedPreset, PresetError> {
    let path = dir.join(format!("{name}.ron"));
    std::fs::write(&path, text).unwrap();
    BlendMask::filled(4, 4, 0.5).save(&dir.join("seed-tube.mask.png")).unwrap();
    preset::load(&path)
}

/// A bad preset: its message names the file, the field and a line:column.
fn assert_rejected(text: &str, field: &str, what: &str) {
    let dir = temp_dir(&format!("bad-{}", field.replace(['[', ']', '.'], "_")));
    let err = load_text(&dir, "bad", text).map(|_| ()).unwrap_err();
    let message = err.to_string();
    assert!(message.contains("bad.ron"), "names the file: {message}");
    assert!(message.contains(what), "says `{what}`: {message}");
    let problem = err.problems().into_iter().find(|p| p.field == field);
    let problem = problem.unwrap_or_else(|| panic!("names field `{field}`: {message}"));
    assert!(problem.position.is_some(), "has a position: {message}");
}

#[test]
fn malformed_ron_reports_line_and_column() {
    let text = seed_text().replace("shininess: 90.0,", "shininess: 90.0,,");
    let dir = temp_dir("malformed");
    let err = load_text(&dir, "bad", &text).map(|_| ()).unwrap_err();
    let problem = &err.problems()[0];
    let line = text.lines().position(|l| l.contains("90.0,,")).unwrap() + 1;
    assert_eq!(problem.position.map(|p| p.line), Some(line), "{err}");
    assert!(err.to_string().contains(&format!("bad.ron:{line}:")), "{err}");
}

#[test]
fn unknown_and_missing_fields_are_named() {
    assert_rejected(&seed_text().replace("msaa: 1,", "msaa: 1, sparkle: 3,"), "scene.quality.sparkle", "sparkle");
    assert_rejected(&seed_text().replace("            shininess: 6.0,\n", ""), "scene.materials[1]", "shininess");
}

#[test]
fn out_of_range_values_are_named() {
    assert_rejected(&seed_text().replace("shininess: 6.0", "shininess: NaN"), "scene.materials[1].shininess", "finite");
    assert_rejected(
        &seed_text().replace("color: (1.0, 1.0, 1.0)", "color: (1.0, inf, 1.0)"),
        "scene.light.color.y",
        "finite",
    );
    assert_rejected(&seed_text().replace("shininess: 90.0", "shininess: -2.0"), "scene.materials[0].shininess", "[0,");
    let negative = seed_text().replace("diffuse: (0.1, 0.2, 0.75)", "diffuse: (0.1, -0.2, 0.75)");
    assert_rejected(&negative, "scene.materials[0].diffuse.y", "got -0.2");
    let resolution = seed_text().replace("segments_along: 600", "segments_along: 1000000");
    assert_rejected(&resolution, "scene.shape.Tube.segments_along", "65536");
}

#[test]
fn a_newer_version_is_refused_with_the_supported_one() {
    let dir = temp_dir("newer");
    let newer = FORMAT_VERSION + 1;
    let text = seed_text().replace("version: 3", &format!("version: {newer}"));
    let err = load_text(&dir, "future", &text).map(|_| ()).unwrap_err();
    assert!(matches!(err, PresetError::TooNew { version, supported: FORMAT_VERSION, .. } if version == newer), "{err}");
    assert!(err.to_string().contains("future.ron") && err.to_string().contains("newer"), "{err}");
    // `check` says so too, at the version's line: a file it cannot read is never "ok".
    let report = phongmix::preset::check(&dir.join("future.ron")).unwrap();
    assert_eq!(report.problems.len(), 1, "{report:?}");
    assert_eq!(report.problems[0].field, "version");
    assert_eq!(report.problems[0].position.map(|p| p.line), Some(3), "{report:?}");
    let says = format!("format {newer} was written by a newer phongmix");
    assert!(report.problems[0].problem.contains(&says), "{report:?}");
}

#[test]
fn version_1_migrates_with_defaults_for_newer_fields() {
    let dir = temp_dir("v1");
    let text = without_description(&seed_text())
        .replace("version: 3", "version: 1")
        .replace("            space: View,\n", "")
        .replace("        model_scale: (1.0, 1.0, 1.0),\n", "");
    let quality = text.find("        quality: (").unwrap();
    let end = quality + text[quality..].find("        ),\n").unwrap() + "        ),\n".len();
    let text = format!("{}{}", &text[..quality], &text[end..]);
    let loaded = load_text(&dir, "old", &text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.scene, Scene::default());
}

/// The text without its `description` line (versions 1 and 2 have none).
fn without_description(text: &str) -> String {
    text.lines().filter(|l| !l.trim_start().starts_with("description:")).map(|l| format!("{l}\n")).collect()
}

#[test]
fn version_2_migrates_with_no_description_and_default_shape_memory() {
    let dir = temp_dir("v2");
    let text = without_description(&seed_text()).replace("version: 3", "version: 2");
    let loaded = load_text(&dir, "v2", &text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.scene, Scene::default());
    assert_eq!(loaded.scene.description, "");
    let current = preset::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/seed-tube.ron")).unwrap();
    assert!(current.scene.description.contains("toroidal-spiral"), "version 3 keeps the description");
}

#[test]
fn each_shapes_parameters_survive_a_save() {
    let dir = temp_dir("shape-memory");
    let mut scene = Scene::default();
    if let phongmix::scene::Shape::Tube(tube) = &mut scene.shape {
        tube.p = 3;
        tube.segments_along = 900;
    }
    scene.switch_shape(phongmix::scene::ShapeKind::Sphere);
    scene.description = "a sphere that remembers its tube".to_owned();
    let path = dir.join("memory.ron");
    preset::save(&path, &scene, &BlendMask::default()).unwrap();
    let mut loaded = preset::load(&path).unwrap().scene;
    assert_eq!(loaded, scene);
    loaded.switch_shape(phongmix::scene::ShapeKind::Tube);
    let phongmix::scene::Shape::Tube(tube) = loaded.shape else { panic!("a tube") };
    assert_eq!((tube.p, tube.segments_along), (3, 900), "the tube comes back as it was");
    let text = std::fs::read_to_string(&path).unwrap();
    let bad = text.replacen("radius: 1.0", "radius: -1.0", 1);
    let e = preset::parse(&path, &bad).unwrap_err().to_string();
    assert!(e.contains("shape_memory.sphere.radius") || e.contains("shape.Sphere.radius"), "{e}");
}

/// The 1-based line of the first line starting with `prefix`.
fn text_line_of(text: &str, prefix: &str) -> usize {
    text.lines().position(|l| l.starts_with(prefix)).expect("the line") + 1
}

fn mask_warning(dir: &Path, mask_bytes: Option<&[u8]>) -> String {
    let text = seed_text().replace("seed-tube.mask.png", "broken.mask.png");
    let path = dir.join("m.ron");
    std::fs::write(&path, text).unwrap();
    if let Some(bytes) = mask_bytes {
        std::fs::write(dir.join("broken.mask.png"), bytes).unwrap();
    }
    let loaded = preset::load(&path).unwrap_or_else(|e| panic!("the rest still loads: {e}"));
    assert_eq!(Scene { description: String::new(), ..loaded.scene.clone() }, Scene::default());
    assert_eq!(loaded.mask, BlendMask::default(), "falls back to the built-in mask");
    let problem = loaded.mask_problem.expect("says so");
    assert_eq!(problem.field, "mask");
    let mask_line = text_line_of(&seed_text(), "    mask:");
    assert_eq!(problem.position.map(|p| p.line), Some(mask_line), "the line of `mask:`");
    problem.problem
}

#[test]
fn missing_corrupt_or_huge_masks_fall_back_and_say_so() {
    let dir = temp_dir("masks");
    assert!(mask_warning(&dir, None).contains("broken.mask.png"));
    assert!(mask_warning(&dir, Some(b"\x89PNG\r\n\x1a\n garbage")).contains("not a valid image"));
    let mut huge = Vec::new();
    image::GrayImage::new(9000, 1).write_to(&mut std::io::Cursor::new(&mut huge), image::ImageFormat::Png).unwrap();
    let message = mask_warning(&dir, Some(&huge));
    assert!(message.contains("9000×1") && message.contains("8192"), "states the limit: {message}");
}

#[test]
fn a_failed_save_leaves_the_old_files_intact() {
    let dir = temp_dir("failed-save");
    let path = dir.join("keep.ron");
    let mask = BlendMask::filled(8, 8, 0.25);
    preset::save(&path, &Scene::default(), &mask).unwrap();
    let mask = preset::load(&path).unwrap().mask; // as its 16-bit PNG holds it
    let before = folder_contents(&dir);
    let mut edited = Scene::default();
    edited.materials[0].shininess = 5.0;
    // A full disk at each step of the save in turn: the old document stays whole.
    for failing_step in 0..8 {
        // Each failure on its own: what an earlier one left (an unreferenced mask) goes first.
        for name in folder_contents(&dir).iter().filter(|f| !before.contains(f)) {
            std::fs::remove_file(dir.join(name)).unwrap();
        }
        let mut step = 0;
        let mut writer = phongmix::fsio::Writer::with_hook(|_| {
            step += 1;
            if step > failing_step { Err(std::io::Error::from_raw_os_error(28)) } else { Ok(()) }
        });
        let result = preset::save_with(&mut writer, &path, &edited, &BlendMask::filled(8, 8, 0.75));
        let err = result.expect_err("the injected failure is reported");
        assert!(err.to_string().contains("unchanged") && err.to_string().contains("No space left"), "{err}");
        let loaded = preset::load(&path).unwrap();
        assert_eq!((loaded.scene, loaded.mask), (Scene::default(), mask.clone()), "step {failing_step}");
        let after = folder_contents(&dir);
        let new_files: Vec<_> = after.iter().filter(|f| !before.contains(f)).collect();
        // Before the commit only the new, unreferenced mask may be left; the next save removes it.
        assert!(
            new_files.iter().all(|f| f.contains(".mask-")),
            "step {failing_step}: no temporary file left: {new_files:?}"
        );
    }
    preset::save(&path, &edited, &BlendMask::filled(8, 8, 0.75)).unwrap();
    assert_eq!(
        folder_contents(&dir).len(),
        2,
        "the save removes the masks no preset names: {:?}",
        folder_contents(&dir)
    );
}

fn folder_contents(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

#[test]
fn saving_into_a_missing_folder_says_why() {
    let path = temp_dir("missing").join("no/such/dir/x.ron");
    let err = preset::save(&path, &Scene::default(), &BlendMask::default()).unwrap_err();
    assert!(err.to_string().contains("x.ron") && err.to_string().contains("No such file"), "{err}");
}

/// A paint layer is saved beside the mask (16-bit grey + alpha) only while
/// anything is painted; a missing or corrupt one is reported with its file
/// and the `paint` field, and the preset opens without it.
#[test]
fn the_paint_layer_is_saved_only_when_painted_and_reported_when_broken() {
    use phongmix::mask::{BlendLayers, PaintLayer};
    let dir = temp_dir("paint");
    let path = dir.join("doc.ron");
    let mask = BlendMask::filled(4, 4, 0.0);
    let empty = PaintLayer::empty(64, 8);
    preset::save(&path, &Scene::default(), BlendLayers::new(&mask, &empty)).unwrap();
    let names = || -> Vec<String> {
        let mut n: Vec<String> =
            std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into()).collect();
        n.sort();
        n
    };
    assert!(!names().iter().any(|n| n.contains(".paint")), "an empty layer writes no file: {:?}", names());
    assert!(!std::fs::read_to_string(&path).unwrap().contains("paint"), "and the text names none");
    let painted = PaintLayer::from_straight(2, 1, &[0.5, 0.0], &[1.0, 0.0]);
    preset::save(&path, &Scene::default(), BlendLayers::new(&mask, &painted)).unwrap();
    let loaded = preset::load(&path).unwrap();
    assert_eq!(loaded.paint.as_ref(), Some(&painted));
    let paint_file = loaded.paint_path.clone().unwrap();
    std::fs::write(&paint_file, b"\x89PNG\r\n\x1a\nbroken").unwrap();
    let broken = preset::load(&path).unwrap();
    let problem = broken.paint_problem.expect("reported");
    assert_eq!(problem.field, "paint");
    assert!(problem.position.is_some(), "at its line:column");
    let file_name = paint_file.file_name().unwrap().to_string_lossy().into_owned();
    assert!(problem.problem.contains(&file_name) && problem.problem.contains("without the paint layer"), "{problem}");
    assert!(broken.paint.is_none() && broken.mask_problem.is_none(), "the preset still opens, with its mask");
    std::fs::remove_file(&paint_file).unwrap();
    assert!(preset::load(&path).unwrap().paint_problem.unwrap().problem.contains(&file_name), "a missing file too");
    let report = preset::check(&path).unwrap();
    assert!(report.problems.iter().any(|p| p.field == "paint"), "check reports it: {report:?}");
    // Dropping the paint layer removes its file after the commit.
    preset::save(&path, &Scene::default(), BlendLayers::new(&mask, &painted)).unwrap();
    assert!(names().iter().any(|n| n.contains(".paint-")));
    preset::save(&path, &Scene::default(), &mask).unwrap();
    assert!(!names().iter().any(|n| n.contains(".paint")), "{:?}", names());
}
