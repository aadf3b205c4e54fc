//! The editor's frame around the viewport: the status bar, the keyboard
//! shortcuts window and the panels' sizes for the window (the menus and the
//! frame's layout: [`crate::ui::frame`]).

use eframe::egui;

use crate::ui::actions::{ACTIONS, GESTURES};
use crate::ui::messages::Messages;
use crate::ui::screen::Screen;
use crate::ui::viewport::ViewportResources;
use crate::ui::work::Work;

/// Help → Keyboard shortcuts: every key and mouse gesture the editor knows.
pub(in crate::ui) fn shortcuts_window(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("Keyboard shortcuts").open(open).collapsible(false).show(ctx, |ui| {
        egui::Grid::new("shortcuts").num_columns(2).striped(true).show(ui, |ui| {
            for spec in ACTIONS {
                ui.label(egui::RichText::new(spec.action.keys_text(ctx)).strong());
                ui.label(spec.label);
                ui.end_row();
            }
            for (gesture, what) in GESTURES {
                ui.label(egui::RichText::new(*gesture).strong());
                ui.label(*what);
                ui.end_row();
            }
        });
    });
}

/// The status bar: the confirmation, the adapter, the frame's CPU time,
/// the mesh and what the viewport simulates.
pub(in crate::ui) fn status_bar(
    ui: &mut egui::Ui,
    frame: &eframe::Frame,
    work: &Work,
    screen: &Screen,
    say: &mut Messages,
) {
    ui.horizontal(|ui| {
        if let Some((message, until)) = say.notice_at(work.now) {
            ui.label(egui::RichText::new(message).strong());
            ui.separator();
            ui.ctx().request_repaint_after(std::time::Duration::from_secs_f64((until - work.now).max(0.05)));
        }
        match &screen.render_state {
            Some(state) => {
                let info = state.adapter.get_info();
                ui.label(format!("{} ({:?})", info.name, info.backend));
            }
            None => {
                ui.colored_label(ui.visuals().error_fg_color, "no wgpu backend: the viewport cannot draw");
            }
        }
        ui.separator();
        if let Some(cpu) = frame.info().cpu_usage {
            ui.label(format!("frame {:.2} ms (CPU)", cpu * 1000.0));
            ui.separator();
        }
        if work.meshes.is_building() {
            ui.spinner();
            ui.label("building the mesh…");
            ui.separator();
        }
        if let Some((vertices, triangles)) = screen.drawn_mesh(&work.meshes) {
            let build_ms = work.meshes.last_build().as_secs_f64() * 1000.0;
            ui.label(format!("{vertices} vertices, {triangles} triangles"))
                .on_hover_text(format!("mesh built in {build_ms:.1} ms on the CPU"));
            ui.separator();
        }
        let Some(status) = screen.with_viewport(ViewportResources::status) else { return };
        if let Some(features) = status.features {
            ui.label(features.key()).on_hover_text(format!("simulated effects: {features}"));
            ui.separator();
            if let Some((note, hover)) = screen.auto_view.filter_note().filter(|_| features.mask) {
                ui.label(note).on_hover_text(hover);
                ui.separator();
            }
        }
        let stats = status.stats;
        ui.label(format!(
            "{}, {}",
            plural(stats.frames, "frame drawn", "frames drawn"),
            plural(stats.mesh_builds, "mesh build", "mesh builds")
        ));
        if status.error.is_some() {
            ui.separator();
            ui.colored_label(ui.visuals().error_fg_color, "the mesh on screen is an older one (see the message)");
        }
    });
}
/// The (default, smallest, largest) widths of the left and right panels in
/// a window `width` points wide: the viewport keeps about half the window
/// from 800 points up, and stays usable at 640.
pub(super) fn panel_sizes(width: f32) -> ((f32, f32, f32), (f32, f32, f32)) {
    // Wide enough for a row of three numbers (label, swatch, 3 × 46 points)
    // from 800 points up; the viewport keeps more than half the window.
    let left = ((0.27 * width).clamp(330.0, 360.0).min(0.45 * width), 160.0, (0.45 * width).max(170.0));
    let right = ((0.2 * width).clamp(150.0, 260.0), 140.0, (0.35 * width).max(150.0));
    (left, right)
}

/// "1 frame drawn", "2 frames drawn".
fn plural(n: u64, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}
