//! A normal map from the Material section: Load… opens the file dialog, the
//! map arrives as one undo step (the status bar's feature key says
//! `normal map`), its strength and green rows appear, and Clear takes it
//! away as another.

use std::time::{Duration, Instant};

use crate::support::editor::{editor, settle};
use egui_kittest::kittest::Queryable;
use phongmix::mask::NormalMap;
use phongmix::scene::GreenConvention;
use phongmix::ui::DialogKind;

#[test]
fn a_normal_map_loads_from_the_material_section_as_one_undo_step() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("editor-normal-map");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let heights: Vec<f32> = (0..64).map(|i| ((i * 5) % 9) as f32 / 9.0).collect();
    let png = NormalMap::from_heights(8, 8, &heights, 3.0, "dents.png").to_png();
    std::fs::write(dir.join("dents.png"), &png).unwrap();
    let map = NormalMap::decode_png(std::path::Path::new("dents.png"), &png).unwrap();

    let mut harness = editor();
    harness.state_mut().use_built_in_dialogs("test");
    let load = harness.get_by_label("Material 0 normal map load");
    load.scroll_to_me();
    load.click();
    settle(&mut harness);
    assert_eq!(harness.state().built_in_dialog(), Some(DialogKind::ImportNormalMap(0)));
    crate::support::editor::answer_built_in_dialog(&mut harness, &dir, "dents.png", "Open");
    let start = Instant::now();
    while harness.state().loading_pending() || harness.state().built_in_dialog().is_some() {
        assert!(start.elapsed() < Duration::from_secs(30), "the map loads");
        std::thread::sleep(Duration::from_millis(10));
        harness.step();
    }
    settle(&mut harness);
    let loaded = harness.state().scene().materials[0].normal_map.map().map(|m| m.key());
    assert_eq!(loaded, Some(map.key()), "material 0 has the file's pixels");
    assert!(harness.state().notice().is_some_and(|n| n.contains("Normal map dents.png")), "said in the status bar");
    harness.get_by_label_contains("ambient·normal map"); // the feature key names the switch
    assert!(harness.state().is_dirty());

    harness.get_by_label("Material 0 normal strength").set_value_accesskit(2.5);
    harness.get_by_label("DirectX (Y−)").click();
    settle(&mut harness);
    let mapping = &harness.state().scene().materials[0].normal_map;
    assert_eq!((mapping.strength, mapping.green), (2.5, GreenConvention::DirectX));

    // The settings' edits are undone first (one step or two, as they merged) …
    for _ in 0..2 {
        if harness.state().scene().materials[0].normal_map.has_default_settings() {
            break;
        }
        harness.state_mut().undo();
        settle(&mut harness);
    }
    let mapping = &harness.state().scene().materials[0].normal_map;
    assert!(mapping.has_default_settings() && mapping.map().is_some(), "the map stays while its settings go back");
    harness.state_mut().undo();
    settle(&mut harness);
    assert!(harness.state().scene().materials[0].normal_map.map().is_none(), "loading the map is one step");
    harness.state_mut().redo();
    settle(&mut harness);
    assert!(harness.state().scene().materials[0].normal_map.map().is_some());

    harness.get_by_label("Material 0 normal map clear").click();
    settle(&mut harness);
    assert!(harness.state().scene().materials[0].normal_map.map().is_none(), "Clear takes it away");
    harness.state_mut().undo();
    settle(&mut harness);
    assert!(harness.state().scene().materials[0].normal_map.map().is_some(), "and is a step of its own");
}
