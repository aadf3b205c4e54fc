//! The two material sections (with each one's normal map), with copy and swap.

use eframe::egui;

use super::rows::{field_row, radio_row};
use super::section;
use crate::scene::field_table::{MATERIAL, NORMAL_MAP};
use crate::scene::{GreenConvention, NormalMapRef, NormalMapping, Scene};
use crate::ui::widgets::grid;

/// What the material sections ask of the editor besides the edit itself.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MaterialOutcome {
    /// The material whose "Load…" was pressed: pick a normal map for it.
    pub load_normal_map: Option<usize>,
    /// The edit is an undo step of its own (a map cleared, materials copied or swapped).
    pub apart: bool,
}

/// Material 0 and material 1, then copy/swap buttons.
pub fn show(ui: &mut egui::Ui, scene: &mut Scene) -> MaterialOutcome {
    let defaults = Scene::default().materials;
    let mut outcome = MaterialOutcome::default();
    for (index, title) in [(0, "Material 0 (where the mask is black)"), (1, "Material 1 (where the mask is white)")] {
        section(ui, title, |ui| {
            let name = format!("Material {index}");
            grid(ui, &name, |ui| {
                for spec in MATERIAL {
                    field_row(ui, spec, Some(&name), &mut scene.materials[index], &defaults[index]);
                }
                match normal_map_rows(ui, &name, &mut scene.materials[index].normal_map) {
                    Some(NormalMapAction::Load) => outcome.load_normal_map = Some(index),
                    Some(NormalMapAction::Apart) => outcome.apart = true,
                    None => {}
                }
            });
        });
    }
    ui.horizontal(|ui| {
        if ui
            .button("Copy 0 to 1")
            .on_hover_text("Material 1 becomes a copy of material 0 (its normal map too)")
            .clicked()
        {
            scene.materials[1] = scene.materials[0].clone();
            outcome.apart = true;
        }
        if ui
            .button("Copy 1 to 0")
            .on_hover_text("Material 0 becomes a copy of material 1 (its normal map too)")
            .clicked()
        {
            scene.materials[0] = scene.materials[1].clone();
            outcome.apart = true;
        }
        if ui.button("Swap").on_hover_text("Exchange the two materials").clicked() {
            scene.materials.swap(0, 1);
            outcome.apart = true;
        }
    });
    outcome
}

enum NormalMapAction {
    Load,
    Apart,
}

/// The normal-map rows of material `name`: the file and Load… / Clear,
/// then, with a map, its green convention and strength.
fn normal_map_rows(ui: &mut egui::Ui, name: &str, mapping: &mut NormalMapping) -> Option<NormalMapAction> {
    let mut action = None;
    ui.label("Normal map").on_hover_text(
        "A tangent-space normal map (PNG, 8 or 16 bit) that bends the normal, tiled like the mask; \
         blended with the other material's by β",
    );
    ui.horizontal(|ui| {
        let load = ui.button("Load…").on_hover_text("Choose a normal map PNG for this material");
        if load.accessible_name(format!("{name} normal map load")).clicked() {
            action = Some(NormalMapAction::Load);
        }
        if mapping.map().is_some() {
            let clear = ui.button("Clear").on_hover_text("Shade this material without a normal map");
            if clear.accessible_name(format!("{name} normal map clear")).clicked() {
                mapping.image = NormalMapRef::default();
                action = Some(NormalMapAction::Apart);
            }
        }
        // The file's name last, cut to the room left (whole in its tooltip).
        match mapping.map() {
            Some(map) => {
                let about = format!("{} — {}×{} texels", map.name(), map.width(), map.height());
                ui.add(egui::Label::new(map.name()).truncate()).on_hover_text(about);
            }
            None => {
                ui.weak("none");
            }
        }
    });
    ui.end_row();
    if mapping.map().is_some() {
        let [opengl, directx] = GreenConvention::ALL;
        radio_row(
            ui,
            ("Green", "Which way the map's green channel points: up the image (OpenGL) or down it (DirectX)"),
            &mut mapping.green,
            [
                (opengl, opengl.label(), "Blender, glTF, Substance's OpenGL export"),
                (directx, directx.label(), "Unreal, 3ds Max, Substance's DirectX export"),
            ],
        );
        for spec in NORMAL_MAP {
            field_row(ui, spec, Some(name), mapping, &NormalMapping::default());
        }
    }
    action
}
