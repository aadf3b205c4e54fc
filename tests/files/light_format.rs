//! Format 8's `lights` list: files of formats 1 to 7 read as their one point
//! light of intensity 1, a saved file is format 8 and reads back equal, and
//! a list of no lights or of more than eight is refused at `scene.lights`
//! with its line; an old layout's mistake is named as the file spells it.

use std::path::Path;

use glam::Vec3;
use phongmix::preset::{self, FORMAT_VERSION, PresetError};
use phongmix::scene::{Light, LightKind, LightSpace, Scene};

fn shipped(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("presets").join(name)).unwrap()
}

fn parse(text: &str) -> Result<preset::PresetFile, PresetError> {
    preset::parse(Path::new("lights.ron"), text)
}

#[test]
fn a_one_light_file_reads_as_that_light_in_a_list() {
    let seed = shipped("seed-tube.ron");
    assert!(seed.contains("version: 3,") && seed.contains("\n        light: ("), "the seed preset is an old layout");
    let file = parse(&seed).unwrap();
    assert_eq!(file.version, FORMAT_VERSION);
    assert_eq!(file.scene.lights, vec![Light::default()], "the seed's light, a point of intensity 1");
    let world = seed.replace("space: View", "space: World").replace("(2.0, 3.0, 2.0)", "(-1.0, 4.0, 0.5)");
    let light = parse(&world).unwrap().scene.lights;
    let expected = Light { position: Vec3::new(-1.0, 4.0, 0.5), space: LightSpace::World, ..Light::default() };
    assert_eq!(light, vec![expected], "position and space kept");
    let text = preset::to_text(&file).unwrap();
    assert!(text.contains(&format!("version: {FORMAT_VERSION},")) && text.contains("lights: [("), "{text}");
    assert!(!text.lines().any(|l| l.trim_start().starts_with("light:")), "the old field is not written");
    assert!(!text.contains("muted") && !text.contains("solo"), "unset flags are left out");
    assert_eq!(parse(&text).unwrap(), file, "format 8 reads back equal");
}

#[test]
fn the_shipped_studio_preset_holds_three_lights() {
    let file = parse(&shipped("studio-lights.ron")).unwrap();
    let kinds: Vec<LightKind> = file.scene.lights.iter().map(|l| l.kind).collect();
    assert_eq!(kinds, [LightKind::Point, LightKind::Directional, LightKind::Directional]);
    assert_eq!(file.scene.shining_lights().count(), 3);
}

fn with_lights(count: usize) -> String {
    let mut file = parse(&shipped("seed-tube.ron")).unwrap();
    file.scene.lights = vec![Light::default(); count];
    preset::to_text(&file).unwrap()
}

#[test]
fn no_lights_or_more_than_eight_are_refused_at_the_list() {
    for count in [0, 9, 40] {
        let err = parse(&with_lights(count)).unwrap_err();
        let problems = err.problems();
        let problem = problems.iter().find(|p| p.field == "scene.lights").unwrap_or_else(|| panic!("{err}"));
        assert!(problem.problem.contains(&format!("1 to 8 lights (got {count})")), "{err}");
        assert!(problem.position.is_some(), "{count}: the list's line: {err}");
    }
    assert!(parse(&with_lights(8)).is_ok());
}

#[test]
fn a_mistake_is_named_as_the_file_spells_it() {
    // Format 3 says `light`; the value it holds is checked as lights[0] and named `light`.
    let old = shipped("seed-tube.ron").replace("color: (1.0, 1.0, 1.0)", "color: (1.0, -3.0, 1.0)");
    let err = parse(&old).unwrap_err();
    let problem = &err.problems()[0];
    assert_eq!(problem.field, "scene.light.color.y", "{err}");
    assert_eq!(problem.position.map(|p| p.line), Some(30), "{err}");
    // Format 8 says `lights`: the list's own path.
    let mut file = parse(&shipped("seed-tube.ron")).unwrap();
    file.scene.lights.push(Light { intensity: f32::NAN, ..Light::default() });
    let text = preset::to_text(&file).unwrap().replace("intensity: NaN", "intensity: -1.0");
    let err = parse(&text).unwrap_err();
    let problem = &err.problems()[0];
    assert_eq!(problem.field, "scene.lights[1].intensity", "{err}");
    assert!(problem.position.is_some(), "{err}");
    // The old field in a new file, and a light kind that does not exist.
    let mixed = text.replacen("lights: [", "light: [", 1);
    assert!(parse(&mixed).unwrap_err().to_string().contains("light"), "unknown field named");
    let kind = text.replacen("kind: Point", "kind: Spot", 1);
    let err = parse(&kind).unwrap_err();
    assert_eq!(err.problems()[0].field, "scene.lights[0].kind", "{err}");
}

#[test]
fn the_default_scene_is_the_seeds_one_light() {
    assert_eq!(Scene::default().lights, vec![Light::default()]);
    let light = Light::default();
    assert_eq!((light.position, light.color, light.intensity), (Vec3::new(2.0, 3.0, 2.0), Vec3::ONE, 1.0));
    assert_eq!((light.kind, light.space, light.muted, light.solo), (LightKind::Point, LightSpace::View, false, false));
}
