//! The renderer window: what the viewport simulates (the feature key) and
//! the work counters, with a switch to the full shader for comparison; and
//! the renderer's and frame cache's switches and counters for tests and
//! comparisons.

use eframe::egui;

use crate::gpu::Specialization;
use crate::ui::frame_cache::{FrameCacheStats, InterfacePaintResources};
use crate::ui::screen::Screen;
use crate::ui::viewport::{ViewportResources, ViewportStatus};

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

impl Screen {
    /// The "Renderer" window (View → Renderer statistics).
    pub(in crate::ui) fn debug_window(&mut self, ctx: &egui::Context, open: &mut bool) {
        let Some(status) = self.with_viewport(ViewportResources::status) else { return };
        let window = egui::Window::new("Renderer").open(open).resizable(false);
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

    /// Sets the share of the window above which the frame cache redraws all
    /// of it (0.6; 1.0 or more: never, so a test sees every frame's areas
    /// redrawn in part, with nothing to hide a missing one).
    pub fn set_whole_window_share(&mut self, share: f32) {
        let Some(state) = self.render_state.as_ref() else { return };
        let mut renderer = state.renderer.write();
        if let Some(paint) = renderer.callback_resources.get_mut::<InterfacePaintResources>() {
            paint.set_whole_window_share(share);
        }
    }

    /// What the frame cache has redrawn (None: it is off or not installed).
    pub fn frame_cache_stats(&self) -> Option<FrameCacheStats> {
        let state = self.render_state.as_ref()?;
        let renderer = state.renderer.read();
        renderer.callback_resources.get::<InterfacePaintResources>()?.frame_cache_stats()
    }
}
