//! File → Export image… writes what `phongmix render` writes for the same
//! scene, size and supersampling; Help lists the shortcuts; the view section
//! edits the field of view and the model scale.

use std::time::{Duration, Instant};

use crate::support::editor::{editor, settle};
use egui_kittest::kittest::Queryable;
use phongmix::ui::DialogKind;

#[test]
fn export_image_writes_the_file_the_cli_would() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("editor-export");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut harness = editor();
    harness.state_mut().use_built_in_dialogs("test");
    harness.get_by_label("Material 1 diffuse green").set_value_accesskit(0.6);
    settle(&mut harness);
    let preset = dir.join("look.ron");
    assert!(harness.state_mut().save_to(&preset));

    harness.get_by_label("File").click();
    harness.run();
    harness.get_by_label("Export image…").click();
    settle(&mut harness);
    harness.get_by_label("Export width").set_value_accesskit(160.0);
    harness.get_by_label("Export height").set_value_accesskit(120.0);
    harness.get_by_label("4").click(); // samples per pixel: 2 × 2
    settle(&mut harness);
    assert_eq!(harness.state_mut().export_settings_mut().supersample, 2);
    harness.get_by_label("Export…").click();
    settle(&mut harness);
    assert_eq!(harness.state().built_in_dialog(), Some(DialogKind::ExportImage));
    crate::support::editor::answer_built_in_dialog(&mut harness, &dir, "from-editor", "Save");
    finish_export(&mut harness);
    harness.get_by_label_contains("Exported"); // said in the status bar, not only kept in the state
    let exported = dir.join("from-editor.png");
    assert!(harness.state().notice().is_some_and(|n| n.contains("Exported")), "{:?}", harness.state().banner());
    let from_editor = image::open(&exported).expect("a PNG").to_rgba8();
    assert_eq!(from_editor.dimensions(), (160, 120));

    let from_cli = dir.join("from-cli.png");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_phongmix"))
        .args(["render", "--preset"])
        .arg(&preset)
        .args(["--size", "160x120", "--supersample", "2", "--out"])
        .arg(&from_cli)
        .output()
        .unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    let from_cli = image::open(&from_cli).unwrap().to_rgba8();
    let error = phongmix::accuracy::image_error(&from_cli, &from_editor);
    assert!(error.flip_mean < 1e-3, "the editor exports what the CLI renders: {error:?}");
}

#[test]
fn help_lists_the_shortcuts_and_the_view_section_edits_fov_and_scale() {
    let mut harness = editor();
    harness.get_by_label("Help").click();
    harness.run();
    harness.get_by_label("Keyboard shortcuts").click();
    settle(&mut harness);
    harness.get_by_label("Frame the shape");
    harness.get_by_label("Ctrl+Shift+Z or Ctrl+Y"); // both redo keys, from the action table
    harness.get_by_label("Reset it to its default"); // and the gestures after the keys
    harness.get_by_label("Field of view").set_value_accesskit(60.0);
    harness.get_by_label("Model scale z").set_value_accesskit(2.0);
    settle(&mut harness);
    let scene = harness.state().scene();
    assert_eq!((scene.camera.fov_y_deg, scene.model_scale.z), (60.0, 2.0));
}

/// Waits for the export in progress (and its dialog) to finish.
fn finish_export(harness: &mut egui_kittest::Harness<'static, phongmix::ui::EditorApp>) {
    let start = Instant::now();
    while harness.state().export_pending() || harness.state().built_in_dialog().is_some() {
        assert!(start.elapsed() < Duration::from_secs(120), "the export finishes");
        std::thread::sleep(Duration::from_millis(20));
        harness.step();
    }
    settle(harness);
}

#[test]
fn export_material_writes_the_glb_and_maps_the_cli_would() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("editor-export-material");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut harness = editor();
    harness.state_mut().use_built_in_dialogs("test");
    harness.get_by_label("Material 1 diffuse green").set_value_accesskit(0.3);
    settle(&mut harness);
    let preset = dir.join("look.ron");
    assert!(harness.state_mut().save_to(&preset));
    let maps = dir.join("maps");
    std::fs::create_dir_all(&maps).unwrap();
    for (entry, kind, folder, name) in [
        ("Export material…", DialogKind::ExportMaterial, &dir, "look"),
        ("Export material maps…", DialogKind::ExportMaterialMaps, &maps, "material.json"),
    ] {
        harness.get_by_label("File").click();
        harness.run();
        harness.get_by_label(entry).click();
        settle(&mut harness);
        assert_eq!(harness.state().built_in_dialog(), Some(kind));
        crate::support::editor::answer_built_in_dialog(&mut harness, folder, name, "Save");
        finish_export(&mut harness);
        assert!(harness.state().notice().is_some_and(|n| n.contains("Exported")), "{:?}", harness.state().banner());
    }
    assert!(maps.join("material.json").is_file() && maps.join("diffuse.png").is_file(), "the maps go into the folder");
    let from_cli = dir.join("cli.glb");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_phongmix"))
        .args(["export", "--preset"])
        .arg(&preset)
        .arg("--out")
        .arg(&from_cli)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (editor_glb, cli_glb) = (std::fs::read(dir.join("look.glb")).unwrap(), std::fs::read(&from_cli).unwrap());
    assert!(editor_glb == cli_glb, "the editor writes the GLB the CLI writes for the same preset");
}
