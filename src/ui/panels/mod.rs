//! The side panel: collapsible sections that edit every part of the scene live.

mod geometry;
mod material;

use eframe::egui;

use super::widgets::{color_row, drag_row, grid, vec3_row};
use crate::scene::{LightSpace, Lighting, MaskFilter, Precision, Scene, ShadingMode};

/// What the panels show besides the scene itself.
pub struct PanelInfo<'a> {
    /// Thumbnail of the blend mask.
    pub mask_thumbnail: Option<&'a egui::TextureHandle>,
}

/// All sections, top to bottom.
pub fn show(ui: &mut egui::Ui, scene: &mut Scene, info: &PanelInfo<'_>) {
    material::show(ui, scene);
    section(ui, "Texture", |ui| texture(ui, scene, info));
    section(ui, "Light", |ui| light(ui, scene));
    section(ui, "Geometry", |ui| geometry::show(ui, &mut scene.shape));
    section(ui, "Shading", |ui| shading(ui, scene));
}

/// A collapsible section, open by default.
pub(super) fn section(ui: &mut egui::Ui, title: &str, add: impl FnOnce(&mut egui::Ui)) {
    egui::CollapsingHeader::new(title).default_open(true).show(ui, add);
}

fn texture(ui: &mut egui::Ui, scene: &mut Scene, info: &PanelInfo<'_>) {
    let t = &mut scene.texture_transform;
    grid(ui, "texture", |ui| {
        drag_row(ui, "Tiling s", "Tiling s", &mut t.scale.x, -1e5..=1e5, 0.1);
        drag_row(ui, "Tiling t", "Tiling t", &mut t.scale.y, -1e5..=1e5, 0.05);
        drag_row(ui, "Offset s", "Offset s", &mut t.offset.x, -1e5..=1e5, 0.01);
        drag_row(ui, "Offset t", "Offset t", &mut t.offset.y, -1e5..=1e5, 0.01);
        ui.label("Rotation");
        ui.add(egui::Slider::new(&mut t.rotation_deg, -180.0..=180.0).suffix("°")).accessible_name("Rotation");
        ui.end_row();
        ui.label("Filter");
        ui.horizontal_wrapped(|ui| {
            let filter = &mut scene.quality.mask_filter;
            for f in MaskFilter::ALL {
                ui.radio_value(filter, f, f.label());
            }
        });
        ui.end_row();
    });
    if let Some(texture) = info.mask_thumbnail {
        ui.add(egui::Image::new(texture).fit_to_exact_size(egui::vec2(96.0, 96.0)))
            .on_hover_text("Blend mask (white = material 1)");
    }
}

fn light(ui: &mut egui::Ui, scene: &mut Scene) {
    grid(ui, "light", |ui| {
        vec3_row(ui, "Light position", "Position", &mut scene.light.position, 0.05);
        ui.label("Fixed in");
        ui.horizontal(|ui| {
            ui.radio_value(&mut scene.light.space, LightSpace::View, "View (seed)");
            ui.radio_value(&mut scene.light.space, LightSpace::World, "World");
        });
        ui.end_row();
        color_row(ui, "Light", "Color", &mut scene.light.color);
        color_row(ui, "Ambient light", "Ambient", &mut scene.ambient_light);
    });
}

fn shading(ui: &mut egui::Ui, scene: &mut Scene) {
    ui.radio_value(&mut scene.shading, ShadingMode::TwoMaterialPhong, "Two-material Phong (per fragment)");
    ui.radio_value(&mut scene.shading, ShadingMode::Modulated, "Modulated (per vertex × texel, seed §2)");
    ui.radio_value(&mut scene.shading, ShadingMode::BlendMask, "Blend mask β");
    ui.horizontal(|ui| {
        ui.label("MSAA");
        ui.radio_value(&mut scene.quality.msaa, 1, "1×");
        ui.radio_value(&mut scene.quality.msaa, 4, "4×");
    });
    ui.horizontal(|ui| {
        ui.label("Lighting");
        ui.radio_value(&mut scene.quality.lighting, Lighting::PerFragment, "per fragment");
        ui.radio_value(&mut scene.quality.lighting, Lighting::PerVertex, "per vertex");
    });
    ui.horizontal(|ui| {
        ui.label("Precision");
        ui.radio_value(&mut scene.quality.precision, Precision::F32, "f32");
        ui.radio_value(&mut scene.quality.precision, Precision::F16, "f16")
            .on_hover_text("Half-precision fragment lighting where the GPU has shader-f16");
    });
}
