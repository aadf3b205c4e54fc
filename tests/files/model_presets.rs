//! Presets that shade an imported model: saved with the model beside them
//! (an exact binary glTF under a content name, the same single commit point
//! as the mask), read back to the same scene; a missing, broken or
//! escaping model file opens the preset on the tube with the `model` field
//! named; the shipped model presets load from the library.

use phongmix::geometry::adopt_model;
use phongmix::geometry::model_samples as samples;
use phongmix::mask::BlendMask;
use phongmix::preset;
use phongmix::scene::{ModelShape, Scene, Shape, ShapeKind};

fn model_scene() -> Scene {
    let model = ModelShape::of(&adopt_model(samples::rounded_box(1.2, 0.2, 6)));
    let mut scene = Scene::with_shape(ShapeKind::Model);
    scene.shape = Shape::Model(ModelShape { crease_angle_deg: 45.0, ..model.clone() });
    scene.shape_memory.model = Some(ModelShape { crease_angle_deg: 45.0, ..model });
    scene
}

use crate::support::file_names as names;

#[test]
fn a_saved_model_reads_back_as_the_same_scene_and_is_replaced_in_one_commit() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mine.ron");
    let scene = model_scene();
    let mask = BlendMask::default();
    preset::save(&path, &scene, &mask).unwrap();
    let files = names(dir.path());
    assert_eq!(files.len(), 3, "{files:?}");
    assert!(files.iter().any(|n| n.starts_with("mine.model-") && n.ends_with(".glb")), "{files:?}");
    let loaded = preset::load(&path).unwrap();
    assert!(loaded.problems().next().is_none());
    assert_eq!(loaded.scene, scene, "the same model (same content key), crease angle and all");
    // Saving again writes nothing new; another model replaces the file after the commit.
    preset::save(&path, &scene, &mask).unwrap();
    assert_eq!(names(dir.path()), files);
    let other = ModelShape::of(&adopt_model(samples::torus_knot(64, 8)));
    let knot = Scene { shape: Shape::Model(other.clone()), ..scene.clone() };
    let knot = Scene {
        shape_memory: phongmix::scene::ShapeMemory { model: Some(other.clone()), ..knot.shape_memory },
        ..knot
    };
    preset::save(&path, &knot, &mask).unwrap();
    let after = names(dir.path());
    assert_eq!(after.len(), 3, "the old model file is gone: {after:?}");
    assert!(after.iter().all(|n| !files.contains(n) || !n.contains(".model-")), "{after:?}");
    assert_eq!(preset::load(&path).unwrap().scene, knot);
    // Back to the tube: the model is remembered (for switching back) and still saved.
    let mut tube = knot.clone();
    tube.switch_shape(ShapeKind::Tube);
    preset::save(&path, &tube, &mask).unwrap();
    let loaded = preset::load(&path).unwrap();
    assert_eq!(loaded.scene.shape.kind(), ShapeKind::Tube);
    assert_eq!(loaded.scene.shape_memory.model, Some(other));
}

#[test]
fn a_missing_broken_or_escaping_model_opens_on_the_tube_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mine.ron");
    preset::save(&path, &model_scene(), &BlendMask::default()).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let saved = names(dir.path()).into_iter().find(|n| n.ends_with(".glb")).unwrap();
    let cases = [
        ("gone.glb", "No such file", None),
        ("broken.glb", "broken.glb", Some(b"glTF\x02\0\0\0garbage".as_slice())),
        ("../outside.glb", "its own folder", None),
        ("notes.txt", "not a model", Some(b"hello".as_slice())),
    ];
    for (named, expected, content) in cases {
        if let Some(bytes) = content {
            std::fs::write(dir.path().join(named), bytes).unwrap();
        }
        let edited = dir.path().join("edited.ron");
        std::fs::write(&edited, text.replace(&saved, named)).unwrap();
        let loaded = preset::load(&edited).unwrap_or_else(|e| panic!("{named}: the preset still opens: {e}"));
        assert_eq!(loaded.scene.shape.kind(), ShapeKind::Tube, "{named}");
        let problem = loaded.model_problem.expect("says why").to_string();
        assert!(
            problem.contains("model") && problem.contains(expected) && problem.contains("tube"),
            "{named}: {problem}"
        );
        let report = preset::check(&edited).unwrap();
        assert!(report.problems.iter().any(|p| p.field == "model"), "check reports it too: {:?}", report.problems);
    }
    // A Model shape with no model file at all.
    let bare = dir.path().join("bare.ron");
    let without: String =
        text.lines().filter(|l| !l.trim_start().starts_with("model:")).map(|l| format!("{l}\n")).collect();
    std::fs::write(&bare, without).unwrap();
    let loaded = preset::load(&bare).unwrap();
    assert_eq!(loaded.scene.shape.kind(), ShapeKind::Tube);
    assert!(loaded.model_problem.is_some_and(|p| p.field == "scene.shape"));
}

#[test]
fn the_shipped_model_presets_load_from_the_library_and_from_their_files() {
    for name in ["painted-box", "torus-knot"] {
        let built_in = preset::LIBRARY.iter().find(|p| p.name == name).expect("in the library").load().unwrap();
        let file = preset::load(&preset::library_dir().join(format!("{name}.ron"))).unwrap();
        assert!(file.problems().next().is_none(), "{name}");
        assert_eq!(built_in.scene.shape, file.scene.shape, "{name}: the same model either way");
        let Shape::Model(m) = file.scene.shape else { panic!("{name} shades its model") };
        let stored = m.model.get().expect("loaded");
        assert!(stored.data.triangle_count() > 1000, "{name}");
    }
    assert!(
        preset::LIBRARY.iter().find(|p| p.name == "painted-box").unwrap().load().unwrap().paint.is_some(),
        "the box has its painted band"
    );
}
