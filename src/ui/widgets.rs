//! Small labelled editors shared by the panels. Every numeric field gets an
//! accessible name ("Material 1 diffuse red"), so screen readers and the GUI
//! tests find it.

use std::ops::RangeInclusive;

use eframe::egui;
use glam::Vec3;

/// A grid row: label, color button, then R, G, B drag values. Returns whether it changed.
pub fn color_row(ui: &mut egui::Ui, name: &str, label: &str, color: &mut Vec3) -> bool {
    ui.label(label);
    let mut changed = false;
    ui.horizontal(|ui| {
        let mut rgb = color.to_array().map(|c| c.clamp(0.0, 1.0));
        if ui.color_edit_button_rgb(&mut rgb).accessible_name(format!("{name} color")).changed() {
            *color = Vec3::from_array(rgb);
            changed = true;
        }
        for (channel, value) in ["red", "green", "blue"].iter().zip(color.as_mut()) {
            let drag = egui::DragValue::new(value).range(0.0..=10.0).speed(0.005).max_decimals(3);
            changed |= ui.add(drag).accessible_name(format!("{name} {channel}")).changed();
        }
    });
    ui.end_row();
    changed
}

/// A grid row: label and one f32 drag value.
pub fn drag_row(
    ui: &mut egui::Ui,
    name: &str,
    label: &str,
    value: &mut f32,
    range: RangeInclusive<f32>,
    speed: f64,
) -> bool {
    ui.label(label);
    let drag = egui::DragValue::new(value).range(range).speed(speed).max_decimals(4);
    let changed = ui.add(drag).accessible_name(name).changed();
    ui.end_row();
    changed
}

/// A grid row: label and one whole-number drag value.
pub fn count_row(ui: &mut egui::Ui, name: &str, label: &str, value: &mut u32, range: RangeInclusive<u32>) -> bool {
    ui.label(label);
    let changed = ui.add(egui::DragValue::new(value).range(range).speed(1.0)).accessible_name(name).changed();
    ui.end_row();
    changed
}

/// A grid row: label and x, y, z drag values.
pub fn vec3_row(ui: &mut egui::Ui, name: &str, label: &str, value: &mut Vec3, speed: f64) -> bool {
    ui.label(label);
    let mut changed = false;
    ui.horizontal(|ui| {
        for (axis, v) in ["x", "y", "z"].iter().zip(value.as_mut()) {
            let drag = egui::DragValue::new(v).range(-1e4..=1e4).speed(speed).prefix(format!("{axis} "));
            changed |= ui.add(drag).accessible_name(format!("{name} {axis}")).changed();
        }
    });
    ui.end_row();
    changed
}

/// A two-column grid with the given id.
pub fn grid(ui: &mut egui::Ui, id: &str, add: impl FnOnce(&mut egui::Ui)) {
    egui::Grid::new(id).num_columns(2).spacing([8.0, 4.0]).show(ui, add);
}
