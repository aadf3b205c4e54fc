//! The two material sections, with copy and swap.

use eframe::egui;

use super::rows::field_row;
use super::section;
use crate::scene::field_table::MATERIAL;
use crate::scene::{Material, Scene};
use crate::ui::widgets::grid;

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
        for spec in MATERIAL {
            field_row(ui, spec, Some(&name), m, default);
        }
    });
}
