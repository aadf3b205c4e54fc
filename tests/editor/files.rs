//! The editor's files through egui_kittest: save then open, drag & drop,
//! bad files keep the scene, closing with unsaved changes asks first.

use std::path::{Path, PathBuf};

use crate::support::editor::{drop_file, editor, settle};
use eframe::egui;
use egui_kittest::kittest::Queryable;
use phongmix::preset;
use phongmix::scene::Scene;

fn temp_dir(name: &str) -> PathBuf {
    crate::support::temp_dir(&format!("editor-files-{name}"))
}

fn library(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("presets").join(name)
}

/// A copy of a shipped preset under a new name in `dir`.
fn copy_preset(dir: &Path, from: &str, name: &str) -> PathBuf {
    let loaded = preset::load(&library(from)).unwrap();
    let path = dir.join(name);
    preset::save(&path, &loaded.scene, &loaded.mask).unwrap();
    path
}

#[test]
fn save_then_open_restores_the_scene() {
    let dir = temp_dir("save-open");
    let path = copy_preset(&dir, "seed-tube.ron", "my-look.ron");
    let mut harness = editor();
    assert!(harness.state_mut().open_path(&path));
    settle(&mut harness);
    assert_eq!(harness.state().title(), "my-look.ron — phongmix");

    harness.get_by_label("Material 1 diffuse red").set_value_accesskit(1.0);
    settle(&mut harness);
    assert_eq!(harness.state().title(), "my-look.ron* — phongmix", "unsaved changes show a star");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    settle(&mut harness);
    assert_eq!(harness.state().title(), "my-look.ron — phongmix", "saved");
    let saved = harness.state().scene().clone();
    assert_eq!(preset::load(&path).unwrap().scene, saved, "Ctrl+S wrote the edit");

    harness.get_by_label("Material 1 diffuse red").set_value_accesskit(0.3);
    settle(&mut harness);
    // Open it again from the browser's Recent list: it asks first, we discard.
    harness.get_by_label("my-look").scroll_to_me();
    harness.run();
    harness.get_by_label("my-look").click();
    settle(&mut harness);
    assert!(harness.state().pending().is_some(), "unsaved changes: asks before opening");
    harness.get_by_label("Don't save").click();
    settle(&mut harness);
    assert_eq!(harness.state().scene(), &saved, "open restores the saved scene");
    assert!(!harness.state().is_dirty());
}

#[test]
fn dropping_a_preset_loads_it_and_dropping_an_image_sets_the_mask() {
    let mut harness = editor();
    drop_file(&mut harness, &library("glossy-sphere.ron"));
    let expected = preset::load(&library("glossy-sphere.ron")).unwrap();
    assert_eq!(harness.state().scene(), &expected.scene);
    assert_eq!(harness.state().mask(), &expected.mask);
    assert_eq!(harness.state().title(), "glossy-sphere.ron — phongmix");

    // An image goes into the layer being painted: by default the surface's paint layer …
    drop_file(&mut harness, &library("high-tiling-checker.mask.png"));
    let checker = preset::load(&library("high-tiling-checker.ron")).unwrap().mask;
    assert_eq!(harness.state().mask(), &expected.mask, "the pattern is untouched");
    let paint = harness.state().paint_layer();
    assert_eq!((paint.width(), paint.height()), (checker.width(), checker.height()));
    assert_eq!(paint.values().values(), checker.values(), "grey becomes the painted value");
    assert_eq!(paint.coverage().uniform_value(), Some(1.0), "no alpha: painted everywhere");
    // … and with "Paint the pattern", the tiled mask.
    harness.state_mut().set_paint_target(phongmix::ui::PaintTarget::Pattern);
    drop_file(&mut harness, &library("high-tiling-checker.mask.png"));
    assert_eq!(harness.state().mask(), &checker);
    assert!(harness.state().is_dirty(), "a new mask is an unsaved change");
    assert_eq!(harness.state().scene(), &expected.scene, "the scene is untouched");
}

#[test]
fn bad_presets_keep_the_scene_and_name_the_field() {
    let dir = temp_dir("bad");
    let seed = std::fs::read_to_string(library("seed-tube.ron")).unwrap();
    let cases = [
        ("malformed", seed.replace("shininess: 90.0,", "shininess: 90.0,,"), "scene.materials[0]"),
        ("unknown", seed.replace("msaa: 1,", "msaa: 1, glow: 2,"), "scene.quality.glow"),
        ("nan", seed.replace("shininess: 6.0", "shininess: NaN"), "scene.materials[1].shininess"),
        ("negative", seed.replace("specular: (0.9, 0.9, 0.9)", "specular: (0.9, -1.0, 0.9)"), "specular.y"),
        ("resolution", seed.replace("segments_around: 32", "segments_around: 1"), "shape.Tube.segments_around"),
        ("future", seed.replace("version: 3", "version: 99"), "version 99"),
    ];
    let mut harness = editor();
    harness.get_by_label("Material 0 diffuse green").set_value_accesskit(0.9);
    settle(&mut harness);
    let before: Scene = harness.state().scene().clone();
    let view = harness.get_by_label("3D viewport").rect();
    for (name, text, field) in cases {
        let path = dir.join(format!("{name}.ron"));
        std::fs::write(&path, text).unwrap();
        harness.state_mut().open_path(&path);
        settle(&mut harness);
        let banner = harness.state().banner().expect("a message").clone();
        assert!(banner.is_error && banner.message.contains(&format!("{name}.ron")), "{banner:?}");
        assert!(banner.message.contains(field), "{name}: names `{field}`: {}", banner.message);
        assert_eq!(harness.state().scene(), &before, "{name}: the scene is untouched");
        assert_eq!(harness.state().document().path(), None, "{name}: still the untitled document");
        harness.get_by_label(&banner.message).rect(); // the message is on screen
        // Over the view, not above it: the view keeps its place and size (and so its framing).
        assert_eq!(harness.get_by_label("3D viewport").rect(), view, "{name}: the banner moved the view");
    }
}

#[test]
fn a_preset_with_a_missing_mask_loads_with_the_built_in_one_and_says_so() {
    let dir = temp_dir("missing-mask");
    let path = copy_preset(&dir, "candy-stripes.ron", "candy.ron");
    let mask_path = preset::load(&path).unwrap().mask_path;
    std::fs::remove_file(&mask_path).unwrap();
    let mut harness = editor();
    drop_file(&mut harness, &path);
    let banner = harness.state().banner().expect("a warning").clone();
    let mask_name = mask_path.file_name().unwrap().to_string_lossy().into_owned();
    assert!(!banner.is_error && banner.message.contains(&mask_name) && banner.message.contains("built-in"));
    assert_eq!(harness.state().scene(), &preset::load(&library("candy-stripes.ron")).unwrap().scene);
}

#[test]
fn closing_with_unsaved_changes_asks_first() {
    let mut harness = editor();
    harness.get_by_label("Material 0 diffuse red").set_value_accesskit(0.9);
    settle(&mut harness);
    harness.input_mut().viewports.entry(egui::ViewportId::ROOT).or_default().events.push(egui::ViewportEvent::Close);
    settle(&mut harness);
    assert!(harness.state().pending().is_some(), "the close waits for an answer");
    harness.get_by_label("Unsaved changes");
    harness.key_press(egui::Key::Escape);
    settle(&mut harness);
    assert!(harness.state().pending().is_none(), "Esc answers Cancel");
    harness.input_mut().viewports.entry(egui::ViewportId::ROOT).or_default().events.push(egui::ViewportEvent::Close);
    settle(&mut harness);
    harness.get_by_label("Cancel").click();
    settle(&mut harness);
    assert!(harness.state().pending().is_none());
    assert_eq!(harness.state().scene().materials[0].diffuse.x, 0.9, "cancel keeps the edit");
}

/// The quit question names the document as the title does: a built-in
/// preset by its name, not as "the untitled preset".
#[test]
fn the_save_question_names_the_document_as_the_title_does() {
    let mut harness = editor();
    assert!(harness.state_mut().open_built_in_preset("seed-tube"));
    settle(&mut harness);
    harness.get_by_label("Material 0 diffuse red").set_value_accesskit(0.9);
    settle(&mut harness);
    assert_eq!(harness.state().document().title(true), "seed-tube (built-in, read-only)* — phongmix");
    harness.input_mut().viewports.entry(egui::ViewportId::ROOT).or_default().events.push(egui::ViewportEvent::Close);
    settle(&mut harness);
    harness.get_by_label("Save the changes to seed-tube (built-in, read-only) first?");
}

#[test]
fn a_fifo_or_a_device_dropped_on_the_window_cannot_freeze_it() {
    let dir = temp_dir("fifo");
    let fifo = dir.join("pipe.ron");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let mut harness = editor();
    let before = harness.state().scene().clone();
    drop_file(&mut harness, &fifo);
    let banner = harness.state().banner().expect("an error").clone();
    assert!(banner.is_error && banner.message.contains("FIFO"), "{}", banner.message);
    assert_eq!(harness.state().scene(), &before, "the scene is kept");
    let zero = dir.join("zero.png");
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    drop_file(&mut harness, &zero);
    let banner = harness.state().banner().expect("an error").clone();
    assert!(banner.message.contains("character device"), "{}", banner.message);
    assert_eq!(harness.state().scene(), &before);
}
