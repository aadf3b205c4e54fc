//! The side panel: collapsible sections that edit every part of the scene live.

mod geometry;
mod material;

use eframe::egui;

use super::widgets::{Field, color_row, drag_row, grid, vec3_row};
use crate::scene::{Light, LightSpace, Lighting, MaskFilter, Precision, Scene, ShadingMode};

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

/// All sections, top to bottom.
pub fn show(ui: &mut egui::Ui, scene: &mut Scene, info: &PanelInfo<'_>) {
    material::show(ui, scene);
    section(ui, "Texture", |ui| texture(ui, scene, info));
    section(ui, "Light", |ui| light(ui, scene));
    section(ui, "Geometry", |ui| geometry::show(ui, scene, info));
    section(ui, "Camera and model", |ui| view(ui, scene));
    section(ui, "Shading", |ui| shading(ui, scene));
    egui::CollapsingHeader::new("Description").default_open(false).show(ui, |ui| {
        let edit = egui::TextEdit::multiline(&mut scene.description)
            .desired_rows(2)
            .hint_text("What this preset is for (shown in the preset browser)");
        ui.add(edit).accessible_name("Preset description");
    });
}

/// A collapsible section, open by default.
pub(super) fn section(ui: &mut egui::Ui, title: &str, add: impl FnOnce(&mut egui::Ui)) {
    egui::CollapsingHeader::new(title).default_open(true).show(ui, add);
}

fn texture(ui: &mut egui::Ui, scene: &mut Scene, info: &PanelInfo<'_>) {
    let d = Scene::with_shape(scene.shape.kind()).texture_transform;
    let t = &mut scene.texture_transform;
    grid(ui, "texture", |ui| {
        let help = "How many times the mask repeats along the surface (the texture matrix's s scale)";
        drag_row(ui, Field::new("Tiling s", "Repeats along (s)", help), &mut t.scale.x, d.scale.x, -1e5..=1e5, 0.1);
        let help = "How many times the mask repeats around the surface (t scale)";
        drag_row(ui, Field::new("Tiling t", "Repeats around (t)", help), &mut t.scale.y, d.scale.y, -1e5..=1e5, 0.05);
        let help = "Shifts the mask along the surface, in repeats";
        drag_row(ui, Field::new("Offset s", "Shift along (s)", help), &mut t.offset.x, d.offset.x, -1e5..=1e5, 0.01);
        let help = "Shifts the mask around the surface, in repeats";
        drag_row(ui, Field::new("Offset t", "Shift around (t)", help), &mut t.offset.y, d.offset.y, -1e5..=1e5, 0.01);
        ui.label("Rotation");
        let rotation = ui
            .add(egui::Slider::new(&mut t.rotation_deg, -180.0..=180.0).suffix("°"))
            .on_hover_text("Turns the mask on the surface. Range −180° to 180°; default 0°. Right-click to reset.")
            .accessible_name("Rotation");
        rotation.context_menu(|ui| {
            if ui.button(format!("Reset to default ({}°)", d.rotation_deg)).clicked() {
                t.rotation_deg = d.rotation_deg;
                ui.close();
            }
        });
        ui.end_row();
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

fn light(ui: &mut egui::Ui, scene: &mut Scene) {
    let d = Light::default();
    grid(ui, "light", |ui| {
        let help = "Where the point light is (light0Position), in the frame chosen below";
        vec3_row(ui, Field::new("Light position", "Position", help), &mut scene.light.position, d.position, 0.05);
        ui.label("Moves with").on_hover_text("Whether the light follows the camera or stays put in the world");
        ui.horizontal(|ui| {
            ui.radio_value(&mut scene.light.space, LightSpace::View, "Camera")
                .on_hover_text("Fixed relative to the eye, as in the assignment (view coordinates)");
            ui.radio_value(&mut scene.light.space, LightSpace::World, "Nothing (world)")
                .on_hover_text("Fixed in the world: it stays put while the camera orbits");
        });
        ui.end_row();
        let help = "Colour of the point light (light0Color)";
        color_row(ui, Field::new("Light", "Colour", help), &mut scene.light.color, d.color);
        let help = "Colour of the light that reaches everywhere (ambientLight)";
        let default_ambient = Scene::default().ambient_light;
        color_row(ui, Field::new("Ambient light", "Ambient", help), &mut scene.ambient_light, default_ambient);
    });
}

/// Field of view and model scale.
fn view(ui: &mut egui::Ui, scene: &mut Scene) {
    grid(ui, "view", |ui| {
        let help = "Vertical angle the camera sees: small is a telephoto, large a wide angle";
        let fov = Field::new("Field of view", "Field of view (°)", help);
        drag_row(ui, fov, &mut scene.camera.fov_y_deg, 40.0, 5.0..=120.0, 0.2);
        let help = "Stretches the model along x, y, z (the model matrix; 1 = as built, units of the scene)";
        vec3_row(ui, Field::new("Model scale", "Model scale", help), &mut scene.model_scale, glam::Vec3::ONE, 0.01);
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
        ui.label("Antialiasing").on_hover_text("Multisampling: 4× smooths edges at some cost");
        ui.radio_value(&mut scene.quality.msaa, 1, "1×");
        ui.radio_value(&mut scene.quality.msaa, 4, "4×");
    });
    ui.horizontal(|ui| {
        ui.label("Lighting").on_hover_text("Per pixel (exact Phong) or per vertex (Gouraud, cheaper)");
        ui.radio_value(&mut scene.quality.lighting, Lighting::PerFragment, "per fragment");
        ui.radio_value(&mut scene.quality.lighting, Lighting::PerVertex, "per vertex");
    });
    ui.horizontal(|ui| {
        ui.label("Precision").on_hover_text("Number format of the lighting maths");
        ui.radio_value(&mut scene.quality.precision, Precision::F32, "f32");
        ui.radio_value(&mut scene.quality.precision, Precision::F16, "f16")
            .on_hover_text("Half-precision fragment lighting where the GPU has shader-f16");
    });
}
