//! Normal maps beside a preset: saved under the single commit point with
//! the other files and read back as the same pixels; their settings round
//! trip; a missing, broken, grey or out-of-folder map is reported at its
//! field and the preset opens with that material flat; format 8 reads.

use std::path::Path;
use std::sync::Arc;

use phongmix::mask::{BlendMask, NormalMap};
use phongmix::preset;
use phongmix::scene::{GreenConvention, NormalMapRef, Scene};

/// A map as a file gives it (its channels k / 65535: a save keeps them exactly).
fn bumps(seed: u32) -> NormalMap {
    let heights: Vec<f32> = (0..256).map(|i| ((i * 37 + seed * 11) % 17) as f32 / 17.0).collect();
    let made = NormalMap::from_heights(16, 16, &heights, 2.0, "bumps.png");
    NormalMap::decode_png(Path::new("bumps.png"), &made.to_png()).unwrap()
}

use crate::support::file_names as names;

#[test]
fn normal_maps_and_their_settings_survive_a_save_and_go_with_it() {
    let dir = crate::support::temp_dir("normal-maps-save");
    let path = dir.join("doc.ron");
    let mask = BlendMask::filled(4, 4, 0.0);
    let mut scene = Scene::default();
    scene.materials[1].normal_map.image = NormalMapRef::new(Arc::new(bumps(1)));
    scene.materials[1].normal_map.green = GreenConvention::DirectX;
    scene.materials[1].normal_map.strength = 0.75;
    preset::save(&path, &scene, &mask).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains(&format!("version: {}", preset::FORMAT_VERSION)), "{text}");
    assert!(text.contains("normal_maps: (None, Some(\"doc.normal1-"), "{text}");
    let loaded = preset::load(&path).unwrap();
    assert_eq!(loaded.problems().count(), 0, "{:?}", loaded.problems().collect::<Vec<_>>());
    assert_eq!(loaded.scene.materials, scene.materials, "the same pixels (by key) and settings");
    assert!(loaded.scene.materials[0].normal_map.map().is_none());
    assert_eq!(loaded.normal_map_paths.len(), 1);
    // A second save of the same map writes nothing new; clearing it removes its file after the commit.
    preset::save(&path, &loaded.scene, &mask).unwrap();
    assert_eq!(names(&dir).iter().filter(|n| n.contains(".normal1-")).count(), 1, "{:?}", names(&dir));
    let mut cleared = loaded.scene.clone();
    cleared.materials[1].normal_map.image = NormalMapRef::default();
    preset::save(&path, &cleared, &mask).unwrap();
    assert!(!names(&dir).iter().any(|n| n.contains(".normal")), "{:?}", names(&dir));
    assert!(!std::fs::read_to_string(&path).unwrap().contains("normal_maps"), "no map, no field");
}

/// Each way a named map can be unusable, reported at `normal_maps[k]` with
/// its line and the file's name; the preset opens with that material flat.
#[test]
fn a_missing_broken_grey_or_outside_map_is_reported_at_its_field() {
    let dir = crate::support::temp_dir("normal-maps-hostile");
    let path = dir.join("doc.ron");
    let mask = BlendMask::filled(4, 4, 0.0);
    let mut scene = Scene::default();
    scene.materials[0].normal_map.image = NormalMapRef::new(Arc::new(bumps(2)));
    preset::save(&path, &scene, &mask).unwrap();
    let named = preset::load(&path).unwrap().normal_map_paths[0].clone();
    let file_name = named.file_name().unwrap().to_string_lossy().into_owned();
    let grey = image::GrayImage::new(4, 4);
    type Spoil<'a> = Box<dyn Fn() + 'a>;
    let cases: Vec<(&str, Spoil, &str)> = vec![
        ("broken", Box::new(|| std::fs::write(&named, b"\x89PNG\r\n\x1a\nbroken").unwrap()), "not a valid image"),
        ("grey", Box::new(|| grey.save(&named).unwrap()), "needs red, green and blue"),
        ("missing", Box::new(|| std::fs::remove_file(&named).unwrap()), &file_name),
    ];
    for (what, spoil, says) in cases {
        spoil();
        let loaded = preset::load(&path).unwrap_or_else(|e| panic!("{what}: the preset still opens: {e}"));
        let problem = loaded.normal_map_problems.first().unwrap_or_else(|| panic!("{what}: reported"));
        assert_eq!(problem.field, "normal_maps[0]", "{what}");
        assert!(problem.position.is_some(), "{what}: at its line:column");
        assert!(problem.problem.contains(says) && problem.problem.contains("without it"), "{what}: {problem}");
        assert!(loaded.scene.materials[0].normal_map.map().is_none() && loaded.mask_problem.is_none(), "{what}");
        let report = preset::check(&path).unwrap();
        assert!(report.problems.iter().any(|p| p.field == "normal_maps[0]"), "{what}: check says it: {report:?}");
    }
    let text = std::fs::read_to_string(&path).unwrap();
    let outside = text.replace(&file_name, "../elsewhere.png");
    std::fs::write(&path, outside).unwrap();
    let loaded = preset::load(&path).unwrap();
    let problem = &loaded.normal_map_problems[0];
    assert_eq!(problem.field, "normal_maps[0]");
    assert!(loaded.normal_map_paths.is_empty(), "a name outside the folder is never read: {problem}");
}

#[test]
fn the_shipped_normal_mapped_preset_reads_its_maps_from_the_library_and_the_folder() {
    let built_in = preset::LIBRARY.iter().find(|p| p.name == "hammered-metal-vs-rubber").expect("shipped");
    let from_binary = built_in.load().unwrap();
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/hammered-metal-vs-rubber.ron");
    let from_folder = preset::load(&file).unwrap();
    for loaded in [&from_binary, &from_folder] {
        let [metal, rubber] = &loaded.scene.materials;
        let (Some(a), Some(b)) = (metal.normal_map.map(), rubber.normal_map.map()) else {
            panic!("both materials have their maps")
        };
        assert_ne!(a.key(), b.key());
        assert!(rubber.normal_map.strength != 1.0, "the rubber's strength is set in the text");
    }
    assert_eq!(from_binary.scene.materials, from_folder.scene.materials, "the built-in copy is the folder's");
}

/// Format 8 files (no normal maps) read unchanged as format 9.
#[test]
fn a_format_8_file_reads_without_normal_maps() {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/studio-lights.ron"))
        .unwrap()
        .replacen(&format!("version: {}", preset::FORMAT_VERSION), "version: 8", 1);
    assert!(text.contains("version: 8"));
    let file = preset::parse(Path::new("old.ron"), &text).unwrap();
    assert_eq!(file.normal_maps, [None, None]);
    assert!(file.scene.materials.iter().all(|m| m.normal_map.map().is_none()));
}
