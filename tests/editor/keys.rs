//! The action table's keys in the editor: Ctrl+Y redoes as Ctrl+Shift+Z
//! does, and no shortcut fires while a text field has the keyboard (typing
//! `0.1` into a field does not jump to the front view, `P` does not switch
//! the tool, Ctrl+Z is the field's own undo).

use crate::support::editor::{editor, settle};
use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use phongmix::ui::{EditorApp, ViewTool};

/// Types `text` as a keyboard does: each character's key press, its text
/// and its key release, one frame each.
fn type_on_keyboard(harness: &mut Harness<'static, EditorApp>, text: &str) {
    for c in text.chars() {
        let key = egui::Key::from_name(&c.to_string());
        let event = |pressed| {
            key.map(|key| egui::Event::Key {
                key,
                physical_key: None,
                pressed,
                repeat: false,
                modifiers: egui::Modifiers::NONE,
            })
        };
        harness.input_mut().events.extend(event(true));
        harness.input_mut().events.push(egui::Event::Text(c.to_string()));
        harness.step();
        harness.input_mut().events.extend(event(false));
        harness.step();
    }
}

#[test]
fn ctrl_y_redoes_like_ctrl_shift_z() {
    let mut harness = editor();
    let shininess = harness.state().scene().materials[0].shininess;
    harness.state_mut().scene_mut().materials[0].shininess = shininess + 10.0;
    settle(&mut harness);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(&mut harness);
    assert_eq!(harness.state().scene().materials[0].shininess, shininess, "Ctrl+Z undid the edit");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Y);
    settle(&mut harness);
    assert_eq!(harness.state().scene().materials[0].shininess, shininess + 10.0, "Ctrl+Y redid it");
}

#[test]
fn no_shortcut_fires_while_a_text_field_has_the_keyboard() {
    let mut harness = editor();
    let camera = harness.state().scene().camera;
    let tool = harness.state().paint_tool().tool;
    // A click on a number field edits it as text.
    harness.get_by_label("Material 0 diffuse red").click();
    settle(&mut harness);
    type_on_keyboard(&mut harness, "0.1");
    type_on_keyboard(&mut harness, "p37f");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(&mut harness);
    assert_eq!(harness.state().scene().camera, camera, "1, 3, 7 and F typed into a field leave the view alone");
    assert_eq!(harness.state().paint_tool().tool, tool, "P typed into a field keeps the tool");
    harness.key_press(egui::Key::Escape);
    settle(&mut harness);
    // With no field focused the same keys are shortcuts again.
    harness.key_press(egui::Key::Num7);
    harness.key_press(egui::Key::P);
    settle(&mut harness);
    assert_eq!(harness.state().scene().camera.pitch_deg, 89.0, "7: the top view");
    assert_ne!(harness.state().paint_tool().tool, tool, "P: the other tool");
    assert_ne!(tool, ViewTool::Paint, "the editor starts orbiting");
}
