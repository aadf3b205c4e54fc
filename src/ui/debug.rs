//! The renderer window: what the viewport simulates (the feature key) and
//! the work counters, with a switch to the full shader for comparison.

use eframe::egui;

use super::EditorApp;
use super::viewport::{ViewportResources, ViewportStatus};
use crate::gpu::Specialization;

fn counters(ui: &mut egui::Ui, status: &ViewportStatus) {
    let s = status.stats;
    egui::Grid::new("renderer counters").num_columns(2).striped(true).show(ui, |ui| {
        for (name, value) in [
            ("frames rendered", s.frames),
            ("mesh builds", s.mesh_builds),
            ("pipeline compiles", s.pipeline_compiles),
            ("uniform writes", s.uniform_writes),
            ("mask uploads", s.mask_uploads),
            ("mask bytes uploaded", s.mask_bytes_uploaded),
        ] {
            ui.label(name);
            ui.label(value.to_string()).on_hover_text("since the editor started");
            ui.end_row();
        }
    });
}

impl EditorApp {
    /// The "Renderer" window (View → Renderer statistics).
    pub(super) fn debug_window(&mut self, ctx: &egui::Context) {
        let mut open = self.session.show_debug;
        let Some(status) = self.with_viewport(ViewportResources::status) else { return };
        let window = egui::Window::new("Renderer").open(&mut open).resizable(false);
        window.default_pos(egui::pos2(330.0, 40.0)).show(ctx, |ui| {
            let key = status.features.map_or_else(|| "nothing drawn yet".to_owned(), |f| f.to_string());
            ui.label(egui::RichText::new(key).monospace()).on_hover_text(
                "The effects the viewport's pipeline simulates; effects the scene does not call for are compiled out.",
            );
            let mut full = self.full_shader;
            if ui.checkbox(&mut full, "Full shader (no specialization)").changed() {
                self.set_full_shader(full);
            }
            ui.separator();
            counters(ui, &status);
        });
        self.session.show_debug = open;
    }

    /// Draws the viewport with the unspecialized shader (true) or the scene's features (false).
    pub fn set_full_shader(&mut self, full: bool) {
        self.full_shader = full;
        let specialization = if full { Specialization::Full } else { Specialization::ByScene };
        if let Some(state) = &self.render_state {
            let mut renderer = state.renderer.write();
            if let Some(viewport) = renderer.callback_resources.get_mut::<ViewportResources>() {
                viewport.set_specialization(specialization);
            }
        }
    }
}
