//! The Lights section through egui_kittest: add, duplicate, remove, solo
//! and mute are one undo step each, every light has a handle in the view,
//! the selected light's fields edit that light, and a scene holds at most
//! eight lights.

use crate::support::editor::{editor, settle};
use eframe::egui;
use egui_kittest::kittest::Queryable;
use phongmix::scene::MAX_LIGHTS;

type Harness = egui_kittest::Harness<'static, phongmix::ui::EditorApp>;

/// Scrolls the panel to the control, then clicks it.
fn click(harness: &mut Harness, label: &str) {
    harness.get_by_label(label).scroll_to_me();
    settle(harness);
    harness.get_by_label(label).click();
    settle(harness);
}

fn undo(harness: &mut Harness) {
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(harness);
}

/// (light count, muted lights, soloed lights) of the editor's scene.
fn state(harness: &Harness) -> (usize, Vec<usize>, Vec<usize>) {
    let lights = &harness.state().scene().lights;
    let which = |f: fn(&phongmix::scene::Light) -> bool| (0..lights.len()).filter(|&i| f(&lights[i])).collect();
    (lights.len(), which(|l| l.muted), which(|l| l.solo))
}

#[test]
fn each_list_action_is_one_undo_step_and_every_light_has_a_handle() {
    let mut harness = editor();
    let mut seen = vec![state(&harness)];
    for label in ["Add light", "Add light", "Duplicate light", "Mute light 1", "Solo light 2", "Remove light"] {
        click(&mut harness, label);
        seen.push(state(&harness));
    }
    let none = Vec::<usize>::new;
    assert_eq!(
        seen,
        [
            (1, none(), none()),
            (2, none(), none()),
            (3, none(), none()),
            (4, none(), none()),
            (4, vec![0], none()),
            (4, vec![0], vec![1]),
            (3, vec![0], vec![1])
        ],
        "each action did what it says"
    );
    let lights = harness.state().scene().lights.clone();
    assert_eq!(lights[2].intensity, 0.5, "the added lights are half-intensity fill lights");
    for n in 1..=3 {
        assert!(harness.query_by_label(&format!("Light {n} handle")).is_some(), "light {n} has a handle");
    }
    assert!(harness.query_by_label("Light 4 handle").is_none());
    for expected in seen.iter().rev().skip(1) {
        undo(&mut harness);
        assert_eq!(&state(&harness), expected, "one undo, one action back");
    }
}

#[test]
fn the_selected_lights_fields_edit_that_light_and_eight_is_the_most() {
    let mut harness = editor();
    click(&mut harness, "Add light");
    // The new light is selected: its row is "Light 2 …".
    assert!(harness.query_by_label("Light 2 intensity").is_some(), "the selected light's fields");
    let added = harness.state().scene().lights[1];
    assert_eq!(added.space, phongmix::scene::LightSpace::World, "a rig light stays put while the camera orbits");
    click(&mut harness, "Select light 1");
    assert!(harness.query_by_label("Light 1 intensity").is_some());
    click(&mut harness, "Directional");
    assert_eq!(harness.state().scene().lights[0].kind, phongmix::scene::LightKind::Directional);
    assert_eq!(harness.state().scene().lights[1].kind, phongmix::scene::LightKind::Point, "only the selected one");
    for _ in 2..MAX_LIGHTS {
        click(&mut harness, "Add light");
    }
    assert_eq!(harness.state().scene().lights.len(), MAX_LIGHTS);
    click(&mut harness, "Add light");
    click(&mut harness, "Duplicate light");
    assert_eq!(harness.state().scene().lights.len(), MAX_LIGHTS, "Add and Duplicate are off at eight");
    for _ in 1..MAX_LIGHTS {
        click(&mut harness, "Remove light");
    }
    click(&mut harness, "Remove light");
    assert_eq!(harness.state().scene().lights.len(), 1, "the last light stays");
}
