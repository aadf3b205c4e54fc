//! The editor's frame around the viewport: the menu bar, the status bar,
//! the side panel's tabs and browser actions, the banner and how drawing
//! problems reach it, and the panels' sizes for the window.

use eframe::egui;

use super::actions::{ACTIONS, Action, GESTURES};
use super::session::RightTab;
use super::{EditorApp, ViewportResources};
use crate::scene::camera::StandardView;
use crate::ui::files::browser::{BrowserAction, PresetRef};
use crate::ui::files::{Banner, DialogKind, Pending};
use crate::ui::viewport::view_controls;

impl EditorApp {
    /// Runs `action`: the one place every key and menu command lands.
    pub(super) fn run_action(&mut self, ctx: &egui::Context, action: Action) {
        match action {
            Action::New => self.request(ctx, Pending::New),
            Action::Open => self.request(ctx, Pending::OpenDialog),
            Action::Save => {
                self.save(ctx);
            }
            Action::SaveAs => self.spawn_dialog(ctx, DialogKind::SaveAs),
            Action::Undo => self.undo(),
            Action::Redo => self.redo(),
            Action::FrameShape => view_controls::frame(&mut self.scene, self.viewport_aspect),
            Action::FrontView => self.scene.camera.look_from(StandardView::Front),
            Action::SideView => self.scene.camera.look_from(StandardView::Side),
            Action::TopView => self.scene.camera.look_from(StandardView::Top),
            Action::ToggleTool => self.toggle_tool(),
            Action::BrushSmaller => self.step_brush(-1),
            Action::BrushLarger => self.step_brush(1),
        }
    }

    pub(super) fn menu(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            self.file_menu(ui);
            self.edit_menu(ui);
            ui.menu_button("View", |ui| {
                if ui.button("Reset view  (double-click)").clicked() {
                    self.scene.camera = self.scene.framed_camera(self.viewport_aspect);
                }
                if Action::FrameShape.menu_button(ui, true) {
                    self.run_action(ui.ctx(), Action::FrameShape);
                }
                ui.checkbox(&mut self.session.show_controls, "Controls panel (left)");
                ui.checkbox(&mut self.session.show_browser, "Side panel (Mask, Presets)");
                ui.checkbox(&mut self.session.show_debug, "Renderer statistics");
                ui.checkbox(&mut self.session.show_accuracy, "Accuracy ladder");
                ui.separator();
                for background in crate::gpu::ViewBackground::ALL {
                    ui.radio_value(&mut self.session.background, background, background.label());
                }
                ui.separator();
                for navigation in super::NavigationResolution::ALL {
                    ui.radio_value(&mut self.session.navigation, navigation, navigation.label());
                }
            });
            ui.menu_button("Help", |ui| {
                if ui.button("Keyboard shortcuts").clicked() {
                    self.show_shortcuts = true;
                    ui.close();
                }
            });
        });
    }

    /// Help → Keyboard shortcuts: every key and mouse gesture the editor knows.
    pub(super) fn shortcuts_window(&mut self, ctx: &egui::Context) {
        let mut open = self.show_shortcuts;
        egui::Window::new("Keyboard shortcuts").open(&mut open).collapsible(false).show(ctx, |ui| {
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
        self.show_shortcuts = open;
    }

    pub(super) fn status_bar(&mut self, ui: &mut egui::Ui, frame: &eframe::Frame) {
        if self.notice.as_ref().is_some_and(|(_, until)| self.now >= *until) {
            self.notice = None;
        }
        ui.horizontal(|ui| {
            if let Some((message, until)) = &self.notice {
                ui.label(egui::RichText::new(message).strong());
                ui.separator();
                ui.ctx().request_repaint_after(std::time::Duration::from_secs_f64((until - self.now).max(0.05)));
            }
            match &self.render_state {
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
            if self.meshes.is_building() {
                ui.spinner();
                ui.label("building the mesh…");
                ui.separator();
            }
            if let Some((vertices, triangles)) = self.drawn_mesh() {
                let build_ms = self.meshes.last_build().as_secs_f64() * 1000.0;
                ui.label(format!("{vertices} vertices, {triangles} triangles"))
                    .on_hover_text(format!("mesh built in {build_ms:.1} ms on the CPU"));
                ui.separator();
            }
            let Some(status) = self.with_viewport(ViewportResources::status) else { return };
            if let Some(features) = status.features {
                ui.label(features.key()).on_hover_text(format!("simulated effects: {features}"));
                ui.separator();
                if let Some((note, hover)) = self.auto_view.filter_note().filter(|_| features.mask) {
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
    /// The right panel: the Mask tab or the preset browser.
    pub(super) fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.selectable_value(&mut self.session.right_tab, RightTab::Mask, "Mask");
            ui.selectable_value(&mut self.session.right_tab, RightTab::Presets, "Presets");
        });
        ui.separator();
        match self.session.right_tab {
            RightTab::Mask => self.mask_panel(ui),
            RightTab::Presets => {
                let recent = self.session.recent.clone();
                let action = self.thumbnails.show(ui, &self.presets_dir, &recent);
                self.browser_action(ui.ctx(), action);
            }
        }
    }

    fn browser_action(&mut self, ctx: &egui::Context, action: Option<BrowserAction>) {
        match action {
            None => {}
            Some(BrowserAction::Open(PresetRef::BuiltIn(name))) => self.request(ctx, Pending::OpenBuiltIn(name)),
            Some(BrowserAction::Open(PresetRef::File(path))) => self.request(ctx, Pending::Open(path)),
            Some(BrowserAction::Said(message, true)) => {
                self.report_error(message);
            }
            Some(BrowserAction::Said(message, false)) => self.notify(message),
            Some(BrowserAction::Renamed(from, to)) => {
                self.session.recent.retain(|p| *p != from);
                if self.document.path() == Some(from.as_path()) {
                    self.document.moved_to(&to);
                }
                self.notify(format!("Renamed to {}", crate::fsio::shown(&to)));
            }
        }
    }

    /// The mesh to draw: the current shape's, or while it cannot be built
    /// (over the memory budget) the last one that could, with the reason in
    /// the banner.
    pub(super) fn scene_mesh(
        &mut self,
        shape: &crate::scene::Shape,
    ) -> Option<std::sync::Arc<crate::geometry::ShapeMesh>> {
        match self.meshes.request(shape) {
            Ok(mesh) => {
                self.mesh_problem = None;
                Some(mesh)
            }
            Err(e) => {
                self.mesh_problem = Some(format!("{e}; the last mesh that fits stays on screen"));
                self.meshes.current().cloned()
            }
        }
    }

    /// Vertices and triangles of the mesh on screen (the renderer's, else the cache's).
    pub(super) fn drawn_mesh(&self) -> Option<(usize, usize)> {
        self.with_viewport(|v| v.status().drawn_mesh)
            .flatten()
            .or_else(|| self.meshes.current().map(|m| (m.mesh.vertex_count(), m.mesh.triangle_count())))
    }

    /// Shows why the scene's mesh is not the one on screen (over the memory
    /// budget, or beyond the device's limits) in the banner, whole, and
    /// clears that banner once the problem is gone.
    pub(super) fn report_render_problem(&mut self) {
        let problem = self.mesh_problem.clone().or_else(|| self.with_viewport(|v| v.status().error).flatten());
        if problem == self.shown_problem {
            return;
        }
        if let Some(message) = &problem {
            self.banner = Some(Banner { message: message.clone(), is_error: true });
        } else if self.banner.as_ref().map(|b| &b.message) == self.shown_problem.as_ref() {
            self.banner = None;
        }
        self.shown_problem = problem;
    }

    /// The banner, over the bottom of the viewport `rect`: a message never
    /// takes layout space, so it never shrinks the view or moves it under
    /// the user.
    pub(super) fn show_banner(&mut self, ui: &egui::Ui, rect: egui::Rect) {
        let Some(banner) = &self.banner else { return };
        let color = if banner.is_error { ui.visuals().error_fg_color } else { ui.visuals().warn_fg_color };
        let mut close = false;
        let width = (rect.width() - 16.0).max(80.0);
        egui::Area::new(egui::Id::unique("banner"))
            .pivot(egui::Align2::LEFT_BOTTOM)
            .fixed_pos(rect.left_bottom() + egui::vec2(8.0, -8.0))
            .order(egui::Order::Middle)
            .show(ui.ctx(), |ui| {
                ui.set_max_width(width);
                egui::Frame::popup(ui.style()).fill(ui.visuals().extreme_bg_color).inner_margin(6.0).show(ui, |ui| {
                    ui.set_max_width(width - 12.0);
                    ui.horizontal(|ui| {
                        close = ui.button("Dismiss").clicked();
                        ui.add(egui::Label::new(egui::RichText::new(&banner.message).color(color)).wrap());
                    });
                });
            });
        if close {
            self.banner = None;
        }
    }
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
