//! The built-in library and the file dialogs through egui_kittest: a dialog
//! always opens (the built-in one where the native one cannot), the shipped
//! presets cannot be overwritten, "My presets" can be managed.

use std::path::Path;
use std::time::{Duration, Instant};

use crate::support::editor::{editor, settle};
use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use phongmix::preset;
use phongmix::ui::{DialogKind, DialogSource, EditorApp, PresetRef};

/// Steps until the built-in dialog is open (the native one answers on a thread).
fn wait_for_built_in_dialog(harness: &mut Harness<'static, EditorApp>) -> DialogKind {
    let start = Instant::now();
    loop {
        harness.step();
        if let Some(kind) = harness.state().built_in_dialog() {
            return kind;
        }
        assert!(start.elapsed() < Duration::from_secs(20), "no dialog opened");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Clicks the browser row's "More…" menu of `name` (scrolled into view first).
fn more_menu(harness: &mut Harness<'static, EditorApp>, name: &str) {
    harness.get_by_label(&format!("More: {name}")).scroll_to_me();
    harness.run();
    harness.get_by_label(&format!("More: {name}")).click();
    harness.run();
}

fn save_in_dialog(harness: &mut Harness<'static, EditorApp>, name: &str) {
    harness.get_by_label("File name").set_text_value_accesskit(name);
    harness.run();
    harness.get_by_label("Save").click();
    settle(harness);
}

#[test]
fn a_native_dialog_that_cannot_open_gives_way_to_the_built_in_one() {
    let mut harness = editor();
    harness.state_mut().set_dialog_source(DialogSource::NativeFirst);
    harness.state_mut().set_native_dialog(|_, _, _| None);
    harness.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::S);
    assert_eq!(wait_for_built_in_dialog(&mut harness), DialogKind::SaveAs);
    assert!(matches!(harness.state().dialog_source(), DialogSource::BuiltIn(_)), "and it stays the choice");
    harness.run();
    harness.get_by_label("Save preset as");
    let mine = std::fs::canonicalize(harness.state().presets_dir()).unwrap();
    let (folder, _) = harness.state().built_in_dialog_listing().unwrap();
    assert_eq!(folder, mine, "an untitled preset is saved in My presets by default");

    save_in_dialog(&mut harness, "first");
    assert_eq!(harness.state().built_in_dialog(), None);
    assert_eq!(harness.state().document().path(), Some(mine.join("first.ron").as_path()));
    assert!(preset::load(&mine.join("first.ron")).is_ok());
    assert!(harness.state().notice().is_some_and(|n| n.contains("Saved") && n.contains("first.ron")));

    // The next dialog is the built-in one straight away, and lists the file.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    settle(&mut harness);
    assert_eq!(harness.state().built_in_dialog(), Some(DialogKind::Open));
    let (_, listed) = harness.state().built_in_dialog_listing().unwrap();
    assert_eq!(listed, ["first.ron"]);
    harness.key_press(egui::Key::Escape);
    settle(&mut harness);
    assert_eq!(harness.state().built_in_dialog(), None, "Esc cancels");
}

#[test]
fn saving_over_an_existing_file_asks_first() {
    let mut harness = editor();
    harness.state_mut().use_built_in_dialogs("test");
    let mine = harness.state().presets_dir().to_owned();
    preset::save(&mine.join("taken.ron"), &Default::default(), &Default::default()).unwrap();
    let before = std::fs::read(mine.join("taken.ron")).unwrap();
    harness.get_by_label("Material 0 diffuse red").set_value_accesskit(0.9);
    settle(&mut harness);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    settle(&mut harness);
    save_in_dialog(&mut harness, "taken");
    harness.get_by_label_contains("already exists. Replace it?");
    assert_eq!(std::fs::read(mine.join("taken.ron")).unwrap(), before, "nothing written before the answer");
    harness.get_by_label("Replace").click();
    settle(&mut harness);
    assert_eq!(preset::load(&mine.join("taken.ron")).unwrap().scene.materials[0].diffuse.x, 0.9);
}

#[test]
fn quitting_with_save_on_an_untitled_scene_saves_through_the_dialog_then_closes() {
    let mut harness = editor();
    harness.state_mut().use_built_in_dialogs("test");
    harness.get_by_label("Material 0 diffuse red").set_value_accesskit(0.8);
    settle(&mut harness);
    harness.input_mut().viewports.entry(egui::ViewportId::ROOT).or_default().events.push(egui::ViewportEvent::Close);
    settle(&mut harness);
    harness.key_press(egui::Key::Enter); // Enter answers "Save"
    settle(&mut harness);
    assert_eq!(harness.state().built_in_dialog(), Some(DialogKind::SaveAs));
    save_in_dialog(&mut harness, "before-quit");
    let saved = harness.state().presets_dir().join("before-quit.ron");
    assert_eq!(preset::load(&saved).unwrap().scene.materials[0].diffuse.x, 0.8);
    assert!(!harness.state().is_dirty());
    assert!(harness.state().quit_confirmed(), "after the save the window closes");
}

#[test]
fn a_built_in_preset_is_read_only_and_saving_it_makes_a_copy_in_my_presets() {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/seed-tube.ron");
    let shipped_before = std::fs::read(&shipped).unwrap();
    let mut harness = editor();
    harness.state_mut().use_built_in_dialogs("test");
    harness.get_by_label("seed-tube").click();
    settle(&mut harness);
    assert_eq!(harness.state().document().built_in(), Some("seed-tube"));
    assert_eq!(harness.state().document().path(), None);
    assert_eq!(harness.state().title(), "seed-tube (built-in, read-only) — phongmix");
    let shipped_preset = preset::LIBRARY.iter().find(|p| p.name == "seed-tube").unwrap();
    assert_eq!(harness.state().scene(), &shipped_preset.load().unwrap().scene);

    harness.get_by_label("Material 1 diffuse red").set_value_accesskit(0.2);
    settle(&mut harness);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    settle(&mut harness);
    assert_eq!(harness.state().built_in_dialog(), Some(DialogKind::SaveAs), "Save on a built-in preset asks where");
    harness.key_press(egui::Key::Enter); // the suggested name: seed-tube.ron in My presets
    settle(&mut harness);
    let copy = harness.state().presets_dir().join("seed-tube.ron");
    assert_eq!(preset::load(&copy).unwrap().scene.materials[1].diffuse.x, 0.2);
    assert_eq!(std::fs::read(&shipped).unwrap(), shipped_before, "the shipped file is untouched");
    harness.get_by_label("My presets");
    assert!(harness.query_all_by_label("seed-tube").count() >= 2, "listed under Library and My presets");
}

#[test]
fn my_presets_can_be_duplicated_renamed_and_deleted() {
    let mut harness = editor();
    let mine = harness.state().presets_dir().to_owned();
    preset::save(&mine.join("mine.ron"), &Default::default(), &Default::default()).unwrap();
    harness.state_mut().set_presets_dir(mine.clone());
    settle(&mut harness);
    more_menu(&mut harness, "mine");
    harness.get_by_label("Duplicate").click();
    settle(&mut harness);
    assert!(mine.join("mine copy.ron").is_file());
    assert!(harness.state().notice().is_some_and(|n| n.contains("mine copy")));

    more_menu(&mut harness, "mine");
    harness.get_by_label("Rename…").click();
    harness.run();
    harness.get_by_label("Rename mine").rect();
    harness.key_press(egui::Key::Escape);
    settle(&mut harness);
    assert!(mine.join("mine.ron").is_file(), "Esc cancels the rename");

    more_menu(&mut harness, "mine copy");
    harness.get_by_label("Delete…").click();
    harness.run();
    harness.get_by_label("Delete").click();
    settle(&mut harness);
    assert!(!mine.join("mine copy.ron").exists(), "{:?} {:?}", harness.state().notice(), harness.state().banner());
    assert_eq!(preset::list(&mine).len(), 1);
}

#[test]
fn thumbnails_are_rendered_at_the_screens_pixels() {
    // Twice the pixels of the usual window: at scale 2 it is as many points.
    let mut harness = crate::support::editor::editor_sized(2200.0, 1440.0);
    harness.set_pixels_per_point(2.0);
    settle(&mut harness);
    let size = harness.state().thumbnail_texture_size(&PresetRef::BuiltIn("seed-tube")).expect("rendered");
    assert_eq!(size, [192, 144], "96×72 points at 2 pixels per point");
    let description = harness.state().preset_description(&PresetRef::BuiltIn("seed-tube")).expect("loaded");
    assert!(description.contains("toroidal-spiral"), "the browser shows the description: {description}");
    harness.get_by_label(description);
}

/// The part of the window showing the browser thumbnail of the row named `name`.
fn thumbnail_pixels(harness: &mut Harness<'static, EditorApp>, name: &str) -> image::RgbaImage {
    let row = harness.get_by_label(name).rect();
    let image = harness.render().unwrap_or_else(|e| panic!("render: {e}"));
    let (w, h) = (phongmix::ui::THUMBNAIL_SIZE.0, phongmix::ui::THUMBNAIL_SIZE.1);
    let x = (row.min.x as u32).saturating_sub(w + 4);
    image::imageops::crop_imm(&image, x, row.min.y as u32, w, h).to_image()
}

/// Thumbnails are kept by what they show: a second session on the same
/// cache renders none of the library's and shows the same pixels; a preset
/// of the user's saved with other content is rendered again.
#[test]
fn thumbnails_are_kept_by_content_between_sessions() {
    let cache = crate::support::temp_dir("editor-thumbnails-kept");
    let session = |cache: &Path| {
        let mut harness = editor();
        let before = harness.state().thumbnails_rendered();
        harness.state_mut().set_thumbnail_cache(Some(cache.to_owned()));
        settle(&mut harness);
        let rendered = harness.state().thumbnails_rendered() - before;
        (harness, rendered)
    };
    let (mut first, rendered) = session(&cache);
    assert_eq!(rendered, phongmix::preset::LIBRARY.len(), "an empty cache: every library thumbnail is rendered");
    let (mut second, rendered) = session(&cache);
    assert_eq!(rendered, 0, "the next session reads them all back");
    for built_in in phongmix::preset::LIBRARY.iter().take(3) {
        let shown = PresetRef::BuiltIn(built_in.name);
        assert_eq!(first.state().thumbnail_texture_size(&shown), second.state().thumbnail_texture_size(&shown));
        assert_eq!(first.state().preset_description(&shown), second.state().preset_description(&shown));
    }
    let (a, b) = (thumbnail_pixels(&mut first, "seed-tube"), thumbnail_pixels(&mut second, "seed-tube"));
    assert!(a.pixels().any(|p| p.0 != a.get_pixel(0, 0).0), "the crop shows a picture");
    assert!(a == b, "the kept thumbnail shows what the rendered one did");

    let mine = second.state().presets_dir().join("look.ron");
    let saved = |harness: &mut Harness<'static, EditorApp>| {
        assert!(harness.state_mut().save_to(&mine));
        let before = harness.state().thumbnails_rendered();
        settle(harness);
        harness.state().thumbnails_rendered() - before
    };
    assert_eq!(saved(&mut second), 1, "a new preset of the user's is rendered");
    second.state_mut().scene_mut().materials[0].diffuse.x = 1.0;
    assert_eq!(saved(&mut second), 1, "saved with other content, it is rendered again");
}

/// A folder of thousands of presets lists off the UI thread and shows at
/// most 2 000 rows, saying how many there are; typing part of a name
/// narrows them.
#[test]
fn a_huge_folder_is_listed_in_part_and_narrowed_by_the_name() {
    let mut harness = editor();
    harness.state_mut().use_built_in_dialogs("test");
    let mine = harness.state().presets_dir().to_owned();
    std::fs::create_dir_all(&mine).unwrap();
    for k in 0..2500 {
        std::fs::write(mine.join(format!("preset-{k:04}.ron")), "").unwrap();
    }
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    assert_eq!(wait_for_built_in_dialog(&mut harness), DialogKind::Open);
    let start = Instant::now();
    while harness.state().built_in_dialog_listing().is_none_or(|(_, listed)| listed.len() < 2500) {
        assert!(start.elapsed() < Duration::from_secs(20), "the folder is listed");
        harness.step();
        std::thread::sleep(Duration::from_millis(5));
    }
    harness.run();
    harness.get_by_label_contains("showing 2000 of 2500 entries");
    harness.get_by_label("File name").set_text_value_accesskit("preset-2499");
    harness.run();
    harness.get_by_label("preset-2499.ron");
    assert!(harness.query_by_label("preset-0000.ron").is_none(), "the typed name narrows the rows");
}
