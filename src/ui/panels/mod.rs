//! The side panel: collapsible sections that edit every part of the scene live.

mod geometry;
pub(in crate::ui) mod lights;
mod material;
pub(in crate::ui) mod rows;

use eframe::egui;

use super::widgets::grid;
use crate::scene::field_table::{
    FIELD_OF_VIEW, MODEL_SCALE, MSAA, OFFSET_S, OFFSET_T, ROTATION, SHADOW_RESOLUTION, TILING_S, TILING_T,
};
use crate::scene::{Lighting, MaskFilter, Precision, Scene, ShadingMode, ShadowFilter, Shadows};
use rows::field_row;

/// What the panels show besides the scene itself.
pub struct PanelInfo<'a> {
    /// Thumbnail of the blend mask.
    pub mask_thumbnail: Option<&'a egui::TextureHandle>,
    /// Vertices and triangles of the mesh on screen (the last one that
    /// could be built), if any.
    pub drawn: Option<(usize, usize)>,
    /// What Auto tessellation and filtering chose for the view.
    pub plan: crate::geometry::auto::ViewPlan,
}

/// What the panels asked for this frame besides the edit itself.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PanelOutcome {
    /// The edit is an undo step of its own (a light added, removed,
    /// soloed, muted, a normal map cleared…), never merged with the edit before it.
    pub apart: bool,
    /// The material whose normal map the user wants to load (a file dialog opens).
    pub load_normal_map: Option<usize>,
}

/// All sections, top to bottom, and what they asked for.
pub fn show(ui: &mut egui::Ui, scene: &mut Scene, info: &PanelInfo<'_>) -> PanelOutcome {
    let materials = material::show(ui, scene);
    let mut apart = materials.apart;
    section(ui, "Texture", |ui| texture(ui, scene, info));
    section(ui, "Lights", |ui| apart |= lights::show(ui, scene));
    section(ui, "Geometry", |ui| geometry::show(ui, scene, info));
    section(ui, "Camera and model", |ui| view(ui, scene));
    section(ui, "Shading", |ui| shading(ui, scene));
    egui::CollapsingHeader::new("Description").default_open(false).show(ui, |ui| {
        let edit = egui::TextEdit::multiline(&mut scene.description)
            .desired_rows(2)
            .hint_text("What this preset is for (shown in the preset browser)");
        ui.add(edit).accessible_name("Preset description");
    });
    PanelOutcome { apart, load_normal_map: materials.load_normal_map }
}

/// A collapsible section, open by default.
pub(super) fn section(ui: &mut egui::Ui, title: &str, add: impl FnOnce(&mut egui::Ui)) {
    egui::CollapsingHeader::new(title).default_open(true).show(ui, add);
}

fn texture(ui: &mut egui::Ui, scene: &mut Scene, info: &PanelInfo<'_>) {
    let defaults = Scene::with_shape(scene.shape.kind());
    grid(ui, "texture", |ui| {
        for spec in [TILING_S, TILING_T, OFFSET_S, OFFSET_T, ROTATION] {
            field_row(ui, &spec, None, scene, &defaults);
        }
        ui.label("Filter").on_hover_text("How the mask is sampled between and across texels");
        ui.horizontal_wrapped(|ui| {
            let filter = &mut scene.quality.mask_filter;
            for f in MaskFilter::ALL.into_iter().chain([MaskFilter::Auto]) {
                let help = match f {
                    MaskFilter::Nearest => "The nearest mask texel: blocky when magnified, shimmers when minified",
                    MaskFilter::Bilinear => "Blends the four nearest texels: smooth when magnified (default)",
                    MaskFilter::Trilinear => {
                        "Blends between mipmap levels too: no shimmer when the mask is small on screen"
                    }
                    MaskFilter::Anisotropic16 => "Trilinear, stretched along the footprint: sharp at grazing angles",
                    MaskFilter::Auto => {
                        "Chosen for the view from the mask texels per pixel: bilinear where the mask is \
                         magnified, trilinear or anisotropic where it is minified (the status bar shows the choice)"
                    }
                };
                ui.radio_value(filter, f, f.label()).on_hover_text(help);
            }
        });
        ui.end_row();
    });
    if let Some(texture) = info.mask_thumbnail {
        ui.add(egui::Image::new(texture).fit_to_exact_size(egui::vec2(96.0, 96.0)))
            .on_hover_text("Blend mask (white = material 1)");
    }
}

/// The shadow maps' size and filter, or no shadows.
fn shadows(ui: &mut egui::Ui, shadows: &mut Shadows) {
    ui.horizontal(|ui| {
        ui.label("Shadows").on_hover_text(
            "Shadow maps for the lights that cast shadows, drawn only where the surface can shadow itself",
        );
        let shown = match *shadows {
            Shadows::Off => "off".to_owned(),
            Shadows::Map { resolution, .. } => format!("{resolution}²"),
        };
        let filter = match *shadows {
            Shadows::Map { filter, .. } => filter,
            Shadows::Off => ShadowFilter::default(),
        };
        let combo = egui::ComboBox::from_id_salt("shadow map size").selected_text(shown).show_ui(ui, |ui| {
            ui.selectable_value(shadows, Shadows::Off, "off").on_hover_text("No shadows: lights reach every face");
            for resolution in Shadows::RESOLUTIONS {
                ui.selectable_value(shadows, Shadows::Map { resolution, filter }, format!("{resolution}²"))
                    .on_hover_text(SHADOW_RESOLUTION.info.help);
            }
        });
        combo.response.accessible_name(SHADOW_RESOLUTION.info.name);
        if let Shadows::Map { filter, .. } = shadows {
            ui.radio_value(filter, ShadowFilter::Bilinear, "bilinear")
                .on_hover_text("One bilinear comparison: sharp, stair-stepped shadow edges");
            ui.radio_value(filter, ShadowFilter::Pcf, "PCF 3×3")
                .on_hover_text("Nine bilinear comparisons: smooth shadow edges");
        }
    });
}

/// Field of view and model scale.
fn view(ui: &mut egui::Ui, scene: &mut Scene) {
    let defaults = Scene::with_shape(scene.shape.kind());
    grid(ui, "view", |ui| {
        field_row(ui, &FIELD_OF_VIEW, None, scene, &defaults);
        field_row(ui, &MODEL_SCALE, None, scene, &defaults);
    });
}

fn shading(ui: &mut egui::Ui, scene: &mut Scene) {
    ui.radio_value(&mut scene.shading, ShadingMode::TwoMaterialPhong, "Two materials, blended by the mask")
        .on_hover_text("Each pixel lit with both materials mixed by the mask (the assignment's main mode)");
    ui.radio_value(&mut scene.shading, ShadingMode::Modulated, "Lit corners × mask colour")
        .on_hover_text("Material 0 lit at the vertices, times the mask's colour per pixel (the assignment's §2 mode)");
    ui.radio_value(&mut scene.shading, ShadingMode::BlendMask, "Show the mask only")
        .on_hover_text("The blend mask β as grey: black = material 0, white = material 1");
    ui.horizontal(|ui| {
        ui.label(MSAA.info.label).on_hover_text(MSAA.info.help);
        for &samples in MSAA.info.choices {
            ui.radio_value(&mut scene.quality.msaa, samples, format!("{samples}×"));
        }
    });
    ui.horizontal(|ui| {
        ui.label("Lighting").on_hover_text("Per pixel (exact Phong) or per vertex (Gouraud, cheaper)");
        ui.radio_value(&mut scene.quality.lighting, Lighting::PerFragment, "per fragment");
        ui.radio_value(&mut scene.quality.lighting, Lighting::PerVertex, "per vertex");
        ui.radio_value(&mut scene.quality.lighting, Lighting::PerFragmentFrame, "frame per fragment").on_hover_text(
            "Per fragment, with the tangent frame interpolated and the light and view directions projected \
             per fragment (the seed projects them per vertex): exact on a coarse model",
        );
    });
    shadows(ui, &mut scene.quality.shadows);
    ui.horizontal(|ui| {
        ui.label("Precision").on_hover_text("Number format of the lighting maths");
        ui.radio_value(&mut scene.quality.precision, Precision::F32, "f32");
        ui.radio_value(&mut scene.quality.precision, Precision::F16, "f16")
            .on_hover_text("Half-precision fragment lighting where the GPU has shader-f16");
    });
}
