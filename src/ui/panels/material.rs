//! The two material sections, with copy and swap.

use eframe::egui;

use super::section;
use crate::scene::{Material, Scene};
use crate::ui::widgets::{color_row, grid};

/// Material 0 and material 1, then copy/swap buttons.
pub fn show(ui: &mut egui::Ui, scene: &mut Scene) {
    for (index, title) in [(0, "Material 0 (β = 0)"), (1, "Material 1 (β = 1)")] {
        section(ui, title, |ui| material(ui, index, &mut scene.materials[index]));
    }
    ui.horizontal(|ui| {
        if ui.button("Copy 0 to 1").clicked() {
            scene.materials[1] = scene.materials[0];
        }
        if ui.button("Copy 1 to 0").clicked() {
            scene.materials[0] = scene.materials[1];
        }
        if ui.button("Swap").clicked() {
            scene.materials.swap(0, 1);
        }
    });
}

fn material(ui: &mut egui::Ui, index: usize, m: &mut Material) {
    let name = format!("Material {index}");
    grid(ui, &name, |ui| {
        color_row(ui, &format!("{name} ambient"), "Ambient", &mut m.ambient);
        color_row(ui, &format!("{name} diffuse"), "Diffuse", &mut m.diffuse);
        color_row(ui, &format!("{name} specular"), "Specular", &mut m.specular);
        ui.label("Shininess");
        let slider = egui::Slider::new(&mut m.shininess, 0.0..=10000.0).logarithmic(true).smallest_positive(0.1);
        ui.add(slider).accessible_name(format!("{name} shininess"));
        ui.end_row();
    });
}
