//! The geometry section: shape, its parameters and resolution, and the counts.

use eframe::egui;

use super::rows::{field_row, field_widget};
use crate::geometry::CurveFrames;
use crate::geometry::auto::{MAX_AUTO_CELLS, TessellationPlan};
use crate::scene::field_table::{AUTO_TARGET, MODEL, PLANE, SPHERE, TUBE};
use crate::scene::fields::{FieldSpec, Widget};
use crate::scene::{ModelShape, Scene, Shape, ShapeKind, Tessellation, Tube, TubeFrame};
use crate::ui::widgets::grid;

/// Shape choice (each kind keeps its parameters), parameters, and the counts
/// of the mesh on screen.
pub fn show(ui: &mut egui::Ui, scene: &mut Scene, info: &super::PanelInfo<'_>) {
    ui.horizontal(|ui| {
        let has_model = scene.shape_memory.model.is_some() || scene.shape.kind() == ShapeKind::Model;
        for kind in ShapeKind::ALL.into_iter().chain(has_model.then_some(ShapeKind::Model)) {
            if ui.radio(scene.shape.kind() == kind, kind.label()).clicked() {
                scene.switch_shape(kind);
            }
        }
    });
    let model_scale = scene.model_scale;
    let fixed = scene.quality.tessellation == Tessellation::Fixed;
    grid(ui, "geometry", |ui| {
        match &mut scene.shape {
            Shape::Tube(t) => {
                shape_rows(ui, TUBE, t, fixed);
                frame_row(ui, t);
            }
            Shape::Sphere(s) => shape_rows(ui, SPHERE, s, fixed),
            Shape::Plane(p) => shape_rows(ui, PLANE, p, fixed),
            Shape::Model(m) => model(ui, m, model_scale),
        }
        if scene.shape.is_parametric() {
            resolution_mode(ui, &mut scene.quality.tessellation, info.plan.tessellation);
        }
    });
    match info.drawn {
        Some((vertices, triangles)) => {
            ui.label(format!("On screen: {vertices} vertices, {triangles} triangles"));
        }
        None => {
            ui.weak("No mesh on screen yet");
        }
    }
}

/// The rows of a shape's table; resolutions only with fixed tessellation.
fn shape_rows<T: Clone + Default>(ui: &mut egui::Ui, table: &[FieldSpec<T>], shape: &mut T, fixed: bool) {
    let defaults = T::default();
    for spec in table.iter().filter(|s| fixed || s.info.widget != Widget::Resolution) {
        field_row(ui, spec, None, shape, &defaults);
    }
}

/// Fixed segment counts or Auto from the screen-space error, with the
/// grid Auto chose and the error it predicts.
fn resolution_mode(ui: &mut egui::Ui, mode: &mut Tessellation, plan: Option<TessellationPlan>) {
    ui.label("Resolution").on_hover_text("How the mesh's segment counts are chosen");
    ui.vertical(|ui| {
        ui.horizontal(|ui| {
            let auto = mode.target_px().is_some();
            if ui.radio(!auto, "Fixed").on_hover_text("The segment counts above").clicked() {
                *mode = Tessellation::Fixed;
            }
            let help = "The coarsest mesh whose deviation from the exact surface stays under the target on \
                        screen, re-planned when the view changes enough";
            if ui.radio(auto, "Auto").on_hover_text(help).clicked() && !auto {
                *mode = Tessellation::auto();
            }
        });
        let Tessellation::Auto { target_px } = mode else { return };
        field_widget(ui, &AUTO_TARGET, AUTO_TARGET.info.name, target_px, &Tessellation::DEFAULT_TARGET_PX);
        match plan {
            Some(p) => {
                let (n, m) = p.resolution;
                ui.label(format!("Auto: {n} × {m}"));
                ui.weak(format!("predicted error {:.2} px", p.predicted_px));
                if !p.reachable {
                    ui.colored_label(
                        ui.visuals().warn_fg_color,
                        format!("the finest mesh Auto builds ({MAX_AUTO_CELLS} cells at most) misses the target"),
                    );
                }
            }
            None => {
                ui.weak("Auto plans at the next frame");
            }
        }
    });
    ui.end_row();
}

/// A grid cell of information: wrapped at the panel's edge, never cut off,
/// and whole in its tooltip.
fn info(ui: &mut egui::Ui, text: String) {
    ui.add(egui::Label::new(&text).wrap()).on_hover_text(text);
}

/// An imported model: what the file gave and what phongmix derived, its
/// size in the file's units, and the crease angle for derived normals.
fn model(ui: &mut egui::Ui, shape: &mut ModelShape, model_scale: glam::Vec3) {
    let Some(model) = shape.model.get().cloned() else {
        ui.label("Model");
        ui.weak("No model loaded: File → Import model…");
        ui.end_row();
        return;
    };
    let data = &model.data;
    ui.label("Model file");
    info(ui, data.name.clone());
    ui.end_row();
    let size = model.size;
    ui.label("Size").on_hover_text("The bounding box in the file's own units (phongmix centres the model)");
    info(
        ui,
        format!(
            "{:.3} × {:.3} × {:.3} units, scaled {:.3} × {:.3} × {:.3}",
            size.x, size.y, size.z, model_scale.x, model_scale.y, model_scale.z
        ),
    );
    ui.end_row();
    ui.label("From the file");
    let given = |present: bool, name: &str| if present { name.to_owned() } else { format!("no {name}") };
    info(
        ui,
        format!(
            "{}; {}; {}",
            given(data.normals.is_some(), "normals"),
            given(data.uvs.is_some(), "texture coordinates"),
            given(data.tangents.is_some(), "tangents")
        ),
    );
    ui.end_row();
    if data.normals.is_none() {
        shape_rows(ui, MODEL, shape, true);
    }
    ui.label("Facing").on_hover_text("Which side of the surface is shaded as its outside");
    ui.checkbox(&mut shape.flip_normals, "Flip normals").on_hover_text(
        "Reverse the normals and the winding: for a model whose file has them facing inward (it shades black)",
    );
    ui.end_row();
    if data.uvs.is_none() {
        ui.label("Texture coordinates");
        ui.weak("None in the file: a box projection, one atlas cell per axis direction");
        ui.end_row();
    }
    let report = &data.report;
    if report.skipped().is_some() || !report.notes.is_empty() || !report.warnings.is_empty() {
        ui.label("Import");
        ui.vertical(|ui| {
            if let Some(skipped) = report.skipped() {
                ui.weak(skipped);
            }
            for warning in &report.warnings {
                ui.colored_label(ui.visuals().warn_fg_color, warning);
            }
            for note in &report.notes {
                ui.weak(note);
            }
        });
        ui.end_row();
    }
    ui.label("Tessellation");
    ui.weak("Drawn as the file gives it (the accuracy ladder's tessellation levels do not apply)");
    ui.end_row();
}

/// The tube's frame choice; Auto says which frame it picked.
fn frame_row(ui: &mut egui::Ui, tube: &mut Tube) {
    ui.label("Frame").on_hover_text("How the disc is oriented as it sweeps along the curve");
    ui.vertical(|ui| {
        ui.horizontal_wrapped(|ui| frame_choice(ui, tube));
        if tube.frame == TubeFrame::Auto {
            // Cached per curve: deciding samples the whole curve.
            let id = egui::Id::unique(("auto frame", tube.p, tube.q, tube.a.to_bits(), tube.b.to_bits()));
            let rmf = ui.memory_mut(|m| {
                *m.data.get_temp_mut_or_insert_with(id, || CurveFrames::new(tube).is_rotation_minimizing())
            });
            ui.weak(if rmf { "Auto is using RMF" } else { "Auto is using Frenet" });
        }
    });
    ui.end_row();
}

fn frame_choice(ui: &mut egui::Ui, tube: &mut Tube) {
    ui.radio_value(&mut tube.frame, TubeFrame::Frenet, "Frenet")
        .on_hover_text("The assignment's frame: flips where the curvature vanishes");
    ui.radio_value(&mut tube.frame, TubeFrame::RotationMinimizing, "RMF")
        .on_hover_text("Rotation-minimizing (double reflection), closed without twist");
    ui.radio_value(&mut tube.frame, TubeFrame::Auto, "Auto")
        .on_hover_text("Frenet unless it degenerates somewhere on the curve, then RMF");
}
