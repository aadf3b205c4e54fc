//! The two material sections, with copy and swap.

use eframe::egui;

use super::section;
use crate::scene::{Material, Scene};
use crate::ui::widgets::{Field, color_row, grid};

/// Widest shininess the panel offers (the scene allows more).
const MAX_SHININESS: f32 = 10000.0;

/// Material 0 and material 1, then copy/swap buttons.
pub fn show(ui: &mut egui::Ui, scene: &mut Scene) {
    let defaults = Scene::default().materials;
    for (index, title) in [(0, "Material 0 (where the mask is black)"), (1, "Material 1 (where the mask is white)")] {
        section(ui, title, |ui| material(ui, index, &mut scene.materials[index], &defaults[index]));
    }
    ui.horizontal(|ui| {
        if ui.button("Copy 0 to 1").on_hover_text("Material 1 becomes a copy of material 0").clicked() {
            scene.materials[1] = scene.materials[0];
        }
        if ui.button("Copy 1 to 0").on_hover_text("Material 0 becomes a copy of material 1").clicked() {
            scene.materials[0] = scene.materials[1];
        }
        if ui.button("Swap").on_hover_text("Exchange the two materials").clicked() {
            scene.materials.swap(0, 1);
        }
    });
}

fn material(ui: &mut egui::Ui, index: usize, m: &mut Material, default: &Material) {
    let name = format!("Material {index}");
    grid(ui, &name, |ui| {
        let ambient = format!("{name} ambient");
        let help = "Colour reflected from the ambient light (materialAmbient)";
        color_row(ui, Field::new(&ambient, "Ambient", help), &mut m.ambient, default.ambient);
        let diffuse = format!("{name} diffuse");
        let help = "Colour reflected evenly in all directions (materialDiffuse)";
        color_row(ui, Field::new(&diffuse, "Diffuse", help), &mut m.diffuse, default.diffuse);
        let specular = format!("{name} specular");
        let help = "Colour of the highlight (materialSpecular)";
        color_row(ui, Field::new(&specular, "Specular", help), &mut m.specular, default.specular);
        shininess_row(ui, &format!("{name} shininess"), &mut m.shininess, default.shininess);
    });
}

/// A wide logarithmic slider; holding Shift while dragging moves it ten
/// times slower (in the slider's logarithmic terms) for fine adjustment.
fn shininess_row(ui: &mut egui::Ui, name: &str, shininess: &mut f32, default: f32) {
    let help = format!(
        "How tight the highlight is (materialShininess, the Phong exponent): higher is smaller and sharper.\n\
         Range 0 to {MAX_SHININESS}; default {default}. Shift+drag: fine. Right-click to reset."
    );
    ui.label("Shininess").on_hover_text(&help);
    let before = *shininess;
    let width = (ui.available_width() - 70.0).clamp(120.0, 260.0);
    ui.spacing_mut().slider_width = width;
    let slider = egui::Slider::new(shininess, 0.0..=MAX_SHININESS).logarithmic(true).smallest_positive(0.1);
    let response = ui.add(slider).on_hover_text(&help).accessible_name(name);
    if response.dragged() && ui.input(|i| i.modifiers.shift) {
        *shininess = fine(before, *shininess);
    }
    response.context_menu(|ui| {
        if ui.button(format!("Reset to default ({default})")).clicked() {
            *shininess = default;
            ui.close();
        }
    });
    ui.end_row();
}

/// A tenth of the step from `before` to `after`, in log(1 + n) terms.
fn fine(before: f32, after: f32) -> f32 {
    let (a, b) = ((before + 1.0).ln(), (after + 1.0).ln());
    ((a + 0.1 * (b - a)).exp() - 1.0).clamp(0.0, MAX_SHININESS)
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_fine_drag_moves_a_tenth_in_log_terms() {
        assert!((super::fine(6.0, 6.0) - 6.0).abs() < 1e-4);
        let step = super::fine(6.0, 8000.0);
        assert!(step > 6.0 && step < 15.0, "6 → 8000 becomes a small step: {step}");
        assert!(super::fine(100.0, 0.0) < 100.0);
    }
}
