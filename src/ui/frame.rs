//! One frame of the editor: actions first (keys are taken before any
//! widget runs), then the workers' results, the menus, the status bar,
//! the side panels, the viewport and the windows, each given only the
//! rooms it needs; at the end the frame's edits go to the document and the
//! panels to the interface painter.

use eframe::egui;

use super::actions::{self, Action};
use super::chrome::{panel_sizes, shortcuts_window, status_bar};
use super::recovery::RecoveryChoice;
use super::session::RightTab;
use super::{EditorApp, SESSION_KEY, panels, viewport};
use crate::scene::camera::StandardView;
use crate::ui::viewport::view_controls::{self, ViewTool};
use crate::ui::windows::inspector;

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.work.now = ctx.input(|i| i.time);
        self.screen.log_frame(frame);
        let said = self.say.said();
        for action in actions::pressed(&ctx) {
            self.run_action(&ctx, action);
        }
        let focused = ctx.input(|i| i.events.iter().any(|e| matches!(e, egui::Event::WindowFocused(true))));
        let mut files = self.files();
        if focused {
            files.check_file();
        }
        files.poll_dialog(&ctx);
        files.poll_loading();
        files.handle_drops(&ctx);
        files.guard_close(&ctx);
        egui::Panel::top("menu").show(ui, |ui| self.menu(ui));
        egui::Panel::bottom("status").show(ui, |ui| status_bar(ui, frame, &self.work, &self.screen, &mut self.say));
        self.side_panels(ui);
        egui::CentralPanel::no_frame().show(ui, |ui| self.central(ui));
        let problem = self.work.mesh_problem.clone().or_else(|| self.screen.render_problem());
        self.say.show_problem(problem);
        self.windows(&ctx);
        self.work.take_edits();
        self.recovery.enabled &= self.session.autosave;
        self.recovery.tick(&ctx, &self.work, &mut self.say);
        self.screen.set_title(&ctx, self.work.document.title(self.work.is_dirty()));
        // A message set after the status bar and the banner were drawn (a
        // worker's result: an export written, a file read) is shown by the
        // next frame, not whenever the pointer next moves.
        if self.say.said() != said {
            ctx.request_repaint();
        }
        self.screen.route_interface(&ctx);
    }

    fn on_exit(&mut self) {
        self.recovery.quit();
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.session.document = self.work.document.path().map(ToOwned::to_owned);
        eframe::set_value(storage, SESSION_KEY, &self.session);
    }
}

impl EditorApp {
    /// Runs `action`: the one place every key and menu command lands.
    fn run_action(&mut self, ctx: &egui::Context, action: Action) {
        let camera = &mut self.work.scene.camera;
        match action {
            Action::New | Action::Open | Action::Save | Action::SaveAs => self.files().run(ctx, action),
            Action::Undo => self.step_history(false),
            Action::Redo => self.step_history(true),
            Action::FrameShape => view_controls::frame(&mut self.work.scene, self.work.viewport_aspect),
            Action::FrontView => camera.look_from(StandardView::Front),
            Action::SideView => camera.look_from(StandardView::Side),
            Action::TopView => camera.look_from(StandardView::Top),
            Action::ToggleTool => self.tool.toggle_tool(),
            Action::BrushSmaller => self.tool.step_brush(-1),
            Action::BrushLarger => self.tool.step_brush(1),
        }
    }

    /// Restores, restores and saves elsewhere, or discards an offered recovery copy.
    pub(super) fn answer_recovery(&mut self, ctx: &egui::Context, choice: RecoveryChoice) {
        let (RecoveryChoice::Restore(k) | RecoveryChoice::SaveAs(k) | RecoveryChoice::Discard(k)) = choice;
        if k >= self.recovery.offered.len() {
            return;
        }
        let orphan = self.recovery.offered.remove(k);
        if let RecoveryChoice::Discard(_) = choice {
            orphan.discard();
            return;
        }
        let loaded = orphan.load().map_err(|e| e.to_string());
        match (loaded, orphan.meta.as_ref().map_err(ToString::to_string)) {
            (Ok(loaded), Ok(meta)) => {
                self.files().restore(loaded, meta.clone());
                self.recovery.keep_until_copied(orphan);
                if let RecoveryChoice::SaveAs(_) = choice {
                    self.files().spawn_dialog(ctx, crate::ui::DialogKind::SaveAs);
                }
            }
            (Err(e), _) | (_, Err(e)) => {
                self.say.error(format!("{e} (the copy is still offered: Discard removes it)"));
                self.recovery.offered.insert(k, orphan);
            }
        }
    }

    /// Undo (`forward` false) or redo; a history that lost steps says so.
    pub(super) fn step_history(&mut self, forward: bool) {
        if let Err(lost) = self.work.step_history(forward) {
            self.say.warn(lost.to_string());
        }
        // Density… shows the density of the layer as it is now, not an undone one.
        self.tool.adopt_density(&self.work);
    }

    fn menu(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            self.files().file_menu(ui);
            ui.menu_button("Edit", |ui| {
                let work = &self.work;
                let (undo, redo) =
                    (work.document.has_undo() || work.document.differs(&work.scene), work.document.has_redo());
                if Action::Undo.menu_button(ui, undo) {
                    self.step_history(false);
                }
                if Action::Redo.menu_button(ui, redo) {
                    self.step_history(true);
                }
            });
            ui.menu_button("View", |ui| self.view_menu(ui));
            ui.menu_button("Help", |ui| {
                if ui.button("Keyboard shortcuts").clicked() {
                    self.windows.show_shortcuts = true;
                    ui.close();
                }
            });
        });
    }

    fn view_menu(&mut self, ui: &mut egui::Ui) {
        if ui.button("Reset view  (double-click)").clicked() {
            self.work.frame_shape();
        }
        if Action::FrameShape.menu_button(ui, true) {
            self.run_action(ui.ctx(), Action::FrameShape);
        }
        let session = &mut self.session;
        ui.checkbox(&mut session.show_controls, "Controls panel (left)");
        ui.checkbox(&mut session.show_browser, "Side panel (Mask, Presets)");
        ui.checkbox(&mut session.show_debug, "Renderer statistics");
        ui.checkbox(&mut session.show_accuracy, "Accuracy ladder");
        ui.checkbox(&mut self.windows.inspector.open, "Pixel inspector")
            .on_hover_text("Click a pixel of the view to see each term of the reference and the GPU there");
        ui.checkbox(&mut session.autosave, "Recovery copies of unsaved work")
            .on_hover_text("Copies unsaved changes every few seconds so a crash loses almost nothing (takes effect next start when turned on)");
        ui.separator();
        for background in crate::gpu::ViewBackground::ALL {
            ui.radio_value(&mut session.background, background, background.label());
        }
        ui.separator();
        for navigation in super::NavigationResolution::ALL {
            ui.radio_value(&mut session.navigation, navigation, navigation.label());
        }
    }

    /// The right panel (Mask tab or preset browser) and the left one (the
    /// scene's fields), sized for the window.
    fn side_panels(&mut self, ui: &mut egui::Ui) {
        let width = ui.ctx().content_rect().width();
        let (left, right) = panel_sizes(width);
        let narrow = self.screen.fold_for_width(width, &mut self.session);
        let panel_id = |name: &str| if narrow { format!("{name} (narrow window)") } else { name.to_owned() };
        let mut show_browser = self.session.show_browser;
        egui::Panel::right(panel_id("side"))
            .resizable(true)
            .default_size(right.0)
            .size_range(right.1..=right.2)
            .show_collapsible(ui, &mut show_browser, |ui| self.right_panel(ui));
        self.session.show_browser = show_browser;
        let thumbnail = self.tool.mask_image.sync(ui.ctx(), self.work.document.mask());
        let mut show_controls = self.session.show_controls;
        egui::Panel::left(panel_id("controls"))
            .resizable(true)
            .default_size(left.0)
            .size_range(left.1..=left.2)
            .show_collapsible(ui, &mut show_controls, |ui| {
                egui::ScrollArea::both().show(ui, |ui| {
                    let drawn = self.screen.drawn_mesh(&self.work.meshes);
                    let plan = self.screen.auto_view.plan;
                    let info = panels::PanelInfo { mask_thumbnail: Some(&thumbnail), drawn, plan };
                    let outcome = panels::show(ui, &mut self.work.scene, &info);
                    if outcome.apart {
                        self.work.document.edit_apart(&self.work.scene, self.work.now);
                    }
                    if let Some(material) = outcome.load_normal_map {
                        self.files().spawn_dialog(ui.ctx(), crate::ui::DialogKind::ImportNormalMap(material));
                    }
                });
            });
        self.session.show_controls = show_controls;
    }

    /// The right panel: the Mask tab or the preset browser.
    fn right_panel(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.selectable_value(&mut self.session.right_tab, RightTab::Mask, "Mask");
            ui.selectable_value(&mut self.session.right_tab, RightTab::Presets, "Presets");
        });
        ui.separator();
        match self.session.right_tab {
            RightTab::Mask => {
                if let Some(kind) = self.painting().mask_panel(ui) {
                    self.files().spawn_dialog(ui.ctx(), kind);
                }
            }
            RightTab::Presets => {
                let recent = self.session.recent.clone();
                let action = self.flow.thumbnails.show(ui, &self.flow.presets_dir, &recent);
                self.files().browser_action(ui.ctx(), action);
            }
        }
    }

    /// The viewport, its banner, toolbar and error map, and painting on the model.
    fn central(&mut self, ui: &mut egui::Ui) {
        // Shared images (Arcs): the clone copies no pixels.
        let textures = self.tool.generator.view_textures(self.work.document.textures()).clone();
        let drawn = self.screen.auto_view.drawn_scene(&self.work.scene, textures.layers());
        let mesh = self.work.scene_mesh(&drawn.shape);
        if self.work.meshes.is_building() {
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(30));
        }
        let view = viewport::ViewSettings {
            tool: self.tool.tool,
            background: self.session.background,
            moving_divisor: self.session.navigation.divisor(self.screen.software_adapter),
            plan: self.screen.auto_view.plan,
        };
        let response = viewport::show(ui, &mut self.work.scene, &textures, mesh, &view);
        self.say.show_banner(ui, response.rect);
        self.work.viewport_aspect = response.rect.width() / response.rect.height().max(1.0);
        self.screen.auto_view.set_viewport(response.rect, ui.ctx().pixels_per_point());
        if std::mem::take(&mut self.work.frame_pending) {
            self.work.frame_shape();
        }
        let aspect = self.work.viewport_aspect;
        view_controls::toolbar(ui, response.rect, &mut self.tool.tool, &mut self.work.scene, aspect);
        self.accuracy_desk().overlay(ui, response.rect);
        if self.tool.tool == ViewTool::Paint {
            self.painting().paint_on_model(ui, &response);
        }
        if let Some(pos) = response.hover_pos().filter(|_| !response.dragged())
            && self.windows.inspector.open
            && self.tool.tool == ViewTool::Orbit
        {
            let (pixel, size) = inspector::pixel_at(pos, response.rect, ui.ctx().pixels_per_point());
            self.windows.inspector.hover(ui.ctx(), &drawn, &textures, size, pixel);
        }
        if let Some(pos) = response.interact_pointer_pos().filter(|_| response.clicked())
            && self.windows.inspector.open
            && self.tool.tool == ViewTool::Orbit
        {
            let (pixel, size) = inspector::pixel_at(pos, response.rect, ui.ctx().pixels_per_point());
            self.windows.inspector.start(ui.ctx(), drawn, textures, size, pixel);
        }
        self.windows.inspector.mark(ui, response.rect);
    }

    /// The windows over the view and the file flow's modal and dialogs.
    fn windows(&mut self, ctx: &egui::Context) {
        self.screen.debug_window(ctx, &mut self.session.show_debug);
        let mut show_accuracy = self.session.show_accuracy;
        self.accuracy_desk().window(ctx, &mut show_accuracy);
        self.session.show_accuracy = show_accuracy;
        let mut files = self.files();
        files.changed_on_disk_modal(ctx);
        files.confirm_modal(ctx);
        files.built_in_dialog_window(ctx);
        if self.windows.export.window(ctx, &mut self.say, self.work.now) {
            self.files().spawn_dialog(ctx, crate::ui::DialogKind::ExportImage);
        }
        shortcuts_window(ctx, &mut self.windows.show_shortcuts);
        self.windows.inspector.window(ctx);
        if let Some(choice) = self.recovery.window(ctx, &mut self.flow.thumbnails) {
            self.answer_recovery(ctx, choice);
        }
        self.files().loading_window(ctx);
    }
}
