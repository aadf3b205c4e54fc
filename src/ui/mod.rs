//! The eframe editor: panels that edit the scene live around a wgpu viewport.
//! The only egui code in phongmix.
//!
//! `docs/ARCHITECTURE.md` §2 follows one edit from a widget to the screen.

mod accuracy_panel;
mod browser;
mod debug;
mod dialogs;
mod file_dialog;
mod files;
mod loading;
mod mask_canvas;
mod mask_panel;
mod mask_view;
mod painting;
mod panels;
mod session;
mod undo;
mod viewport;
mod widgets;

pub use browser::{BrowserAction, PresetRef};
pub use dialogs::{DialogSource, NativeDialogFn};
pub use files::{Banner, DialogKind, Pending};
pub use painting::{PaintTool, StrokeEvent};
pub use session::Session;
pub use viewport::{ViewportResources, ViewportStatus};

use std::path::{Path, PathBuf};

use eframe::{egui, egui_wgpu};

use crate::editor::Document;
use crate::geometry::MeshCache;
use crate::gpu::RenderStats;
use crate::mask::BlendMask;
use crate::scene::{Camera, Scene};
use session::RightTab;

/// eframe storage key of the [`Session`].
const SESSION_KEY: &str = "phongmix-session";

/// Environment variable naming a file that receives each frame's CPU time
/// in ms, one per line (for the README's measurements).
pub const FRAME_LOG_VAR: &str = "PHONGMIX_FRAME_LOG";

/// The editor application: the document (content, history, file) and the
/// view and UI state around it.
pub struct EditorApp {
    /// The working copy the panels edit: the document's content plus the
    /// view's camera; changes become commands at the end of each frame.
    scene: Scene,
    document: Document,
    /// The current shape's mesh, shared by the viewport's upload and picking.
    meshes: MeshCache,
    /// The time of the current frame (seconds), for merging edits into steps.
    now: f64,
    render_state: Option<egui_wgpu::RenderState>,
    mask_image: mask_view::MaskImage,
    canvas_view: mask_canvas::CanvasView,
    paint_tool: PaintTool,
    frame_log: Option<std::fs::File>,
    session: Session,
    banner: Option<Banner>,
    flow: files::FileFlow,
    thumbnails: browser::Thumbnails,
    title: String,
    full_shader: bool,
    accuracy: accuracy_panel::AccuracyPanel,
    viewport_aspect: f32,
    /// The user's own presets ("My presets"; Save As starts here).
    presets_dir: PathBuf,
    /// A short confirmation in the status bar and when it disappears.
    notice: Option<(String, f64)>,
}

/// The user's presets folder: `PHONGMIX_PRESETS_DIR`, else `presets/` in
/// the platform's data folder (`~/.local/share/phongmix/presets` on Linux).
pub fn default_presets_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("PHONGMIX_PRESETS_DIR").filter(|d| !d.is_empty()) {
        return PathBuf::from(dir);
    }
    eframe::storage_dir("phongmix").map_or_else(|| PathBuf::from("phongmix-presets"), |d| d.join("presets"))
}

impl EditorApp {
    /// The editor as the `phongmix` binary starts it: `preset` if given, else
    /// the file open in the last session (restored from eframe storage), else the default scene.
    pub fn new(cc: &eframe::CreationContext<'_>, preset: Option<PathBuf>) -> Self {
        let session: Session = cc.storage.and_then(|s| eframe::get_value(s, SESSION_KEY)).unwrap_or_default();
        let mut app = Self::with_scene(cc, Scene::default(), BlendMask::default());
        app.session = session;
        if let Some(why) = dialogs::native_unavailable() {
            app.use_built_in_dialogs(&why);
        }
        match preset.or_else(|| app.session.document.clone()) {
            Some(path) if !path.exists() && crate::preset::LIBRARY.iter().any(|p| path == Path::new(p.name)) => {
                app.open_built_in_preset(&path.to_string_lossy());
            }
            Some(path) => app.start_open(&cc.egui_ctx, &path),
            None => {}
        }
        app
    }

    /// The editor on a given untitled scene and mask, with a fresh session.
    pub fn with_scene(cc: &eframe::CreationContext<'_>, scene: Scene, mask: BlendMask) -> Self {
        if let Some(render_state) = &cc.wgpu_render_state {
            ViewportResources::install(render_state);
        }
        Self {
            document: Document::new(&scene, mask, None),
            scene,
            meshes: MeshCache::default(),
            now: 0.0,
            render_state: cc.wgpu_render_state.clone(),
            mask_image: mask_view::MaskImage::default(),
            canvas_view: mask_canvas::CanvasView::default(),
            paint_tool: PaintTool::default(),
            frame_log: std::env::var_os(FRAME_LOG_VAR).and_then(|p| std::fs::File::create(p).ok()),
            session: Session::default(),
            banner: None,
            flow: files::FileFlow::default(),
            thumbnails: browser::Thumbnails::default(),
            title: String::new(),
            full_shader: false,
            accuracy: accuracy_panel::AccuracyPanel::default(),
            viewport_aspect: 1.5,
            presets_dir: default_presets_dir(),
            notice: None,
        }
    }

    /// Uses `dir` as the user's presets folder (tests: a temporary one).
    pub fn set_presets_dir(&mut self, dir: PathBuf) {
        self.thumbnails.invalidate(&dir);
        self.presets_dir = dir;
    }

    /// The user's presets folder.
    pub fn presets_dir(&self) -> &Path {
        &self.presets_dir
    }

    /// The blend mask being edited.
    pub fn mask(&self) -> &BlendMask {
        self.document.mask()
    }

    /// The open document (file and saved state).
    pub fn document(&self) -> &Document {
        &self.document
    }

    /// What will be restored next start (recent files, open file, panels).
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// The message shown across the viewport (errors and warnings), if any.
    pub fn banner(&self) -> Option<&Banner> {
        self.banner.as_ref()
    }

    /// The action waiting for the "unsaved changes" answer, if any.
    pub fn pending(&self) -> Option<&Pending> {
        self.flow.pending.as_ref()
    }

    /// True while a preset browser thumbnail is still being rendered.
    pub fn thumbnails_pending(&self) -> bool {
        self.thumbnails.pending()
    }

    /// The pixel size of a preset's browser thumbnail, once rendered.
    pub fn thumbnail_texture_size(&self, preset: &PresetRef) -> Option<[usize; 2]> {
        self.thumbnails.texture_size(preset)
    }

    /// The window title as last sent (file name, `*` when dirty).
    pub fn title(&self) -> &str {
        &self.title
    }

    /// The scene being edited.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Mutable access to the scene (for tests and scripted edits).
    pub fn scene_mut(&mut self) -> &mut Scene {
        &mut self.scene
    }

    /// How many meshes the editor has built for its shapes (the viewport and
    /// picking share each one).
    pub fn mesh_builds(&self) -> u64 {
        self.meshes.builds()
    }

    /// True while a large mesh is being built in the background (the
    /// viewport keeps showing the previous one).
    pub fn mesh_building(&self) -> bool {
        self.meshes.is_building()
    }

    /// The viewport renderer's work counters (None without a wgpu backend).
    pub fn render_stats(&self) -> Option<RenderStats> {
        self.with_viewport(ViewportResources::stats)
    }

    fn with_viewport<T>(&self, f: impl FnOnce(&ViewportResources) -> T) -> Option<T> {
        let state = self.render_state.as_ref()?;
        let renderer = state.renderer.read();
        renderer.callback_resources.get::<ViewportResources>().map(f)
    }

    fn menu(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            self.file_menu(ui);
            self.edit_menu(ui);
            ui.menu_button("View", |ui| {
                if ui.button("Reset camera").clicked() {
                    self.scene.camera = Camera::framing(self.scene.shape.kind());
                }
                ui.checkbox(&mut self.session.show_browser, "Side panel (Mask, Presets)");
                ui.checkbox(&mut self.session.show_debug, "Renderer statistics");
                ui.checkbox(&mut self.session.show_accuracy, "Accuracy ladder");
            });
        });
    }

    fn status_bar(&mut self, ui: &mut egui::Ui, frame: &eframe::Frame) {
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
            if let Some(shape_mesh) = self.meshes.current() {
                let (vertices, triangles) = (shape_mesh.mesh.vertex_count(), shape_mesh.mesh.triangle_count());
                let build_ms = self.meshes.last_build().as_secs_f64() * 1000.0;
                ui.label(format!("{vertices} vertices, {triangles} triangles"))
                    .on_hover_text(format!("mesh built in {build_ms:.1} ms on the CPU"));
                ui.separator();
            }
            let Some(status) = self.with_viewport(ViewportResources::status) else { return };
            if let Some(features) = status.features {
                ui.label(features.key()).on_hover_text(format!("simulated effects: {features}"));
                ui.separator();
            }
            let stats = status.stats;
            ui.label(format!("{} frames drawn, {} mesh builds", stats.frames, stats.mesh_builds));
            if let Some(error) = status.error {
                ui.separator();
                ui.colored_label(ui.visuals().error_fg_color, error);
            }
        });
    }
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.now = ctx.input(|i| i.time);
        if let (Some(log), Some(cpu)) = (&mut self.frame_log, frame.info().cpu_usage) {
            use std::io::Write;
            let _ = writeln!(log, "{:.3}", cpu * 1000.0);
        }
        self.undo_shortcuts(&ctx);
        self.file_shortcuts(&ctx);
        self.brush_keys(&ctx);
        self.poll_dialog(&ctx);
        self.poll_loading();
        self.handle_drops(&ctx);
        self.guard_close(&ctx);
        egui::Panel::top("menu").show(ui, |ui| self.menu(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status_bar(ui, frame));
        if self.session.show_browser {
            egui::Panel::right("side").resizable(true).default_size(260.0).show(ui, |ui| self.side_panel(ui));
        }
        let thumbnail = self.mask_image.sync(&ctx, self.document.mask());
        egui::Panel::left("controls").resizable(true).default_size(340.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                panels::show(ui, &mut self.scene, &panels::PanelInfo { mask_thumbnail: Some(&thumbnail) });
            });
        });
        egui::CentralPanel::no_frame().show(ui, |ui| {
            self.show_banner(ui);
            let mesh = self.meshes.request(&self.scene.shape).ok();
            if self.meshes.is_building() {
                ui.ctx().request_repaint_after(std::time::Duration::from_millis(30));
            }
            let response = viewport::show(ui, &mut self.scene, self.document.mask(), mesh, self.paint_tool.on_model);
            self.viewport_aspect = response.rect.width() / response.rect.height().max(1.0);
            self.accuracy_overlay(ui, response.rect);
            if self.paint_tool.on_model {
                self.paint_on_model(ui, &response);
            }
        });
        self.debug_window(&ctx);
        self.accuracy_window(&ctx);
        self.confirm_modal(&ctx);
        self.built_in_dialog_window(&ctx);
        self.loading_window(&ctx);
        self.take_edits();
        self.update_title(&ctx);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.session.document = self.document.path().map(ToOwned::to_owned);
        eframe::set_value(storage, SESSION_KEY, &self.session);
    }
}

impl EditorApp {
    /// The right panel: the Mask tab or the preset browser.
    fn side_panel(&mut self, ui: &mut egui::Ui) {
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

    fn update_title(&mut self, ctx: &egui::Context) {
        let title = self.document.title(self.is_dirty());
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }

    fn show_banner(&mut self, ui: &mut egui::Ui) {
        let Some(banner) = &self.banner else { return };
        let color = if banner.is_error { ui.visuals().error_fg_color } else { ui.visuals().warn_fg_color };
        let mut close = false;
        egui::Frame::new().fill(ui.visuals().extreme_bg_color).inner_margin(6.0).show(ui, |ui| {
            ui.horizontal(|ui| {
                close = ui.button("Dismiss").clicked();
                ui.add(egui::Label::new(egui::RichText::new(&banner.message).color(color)).wrap());
            });
        });
        if close {
            self.banner = None;
        }
    }
}

/// Why the editor could not start, in words for the user.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct StartError(String);

/// Opens the editor window on `preset` (or the last session's file); blocks until it closes.
pub fn run(preset: Option<PathBuf>) -> Result<(), StartError> {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"].iter().any(|v| std::env::var_os(v).is_some_and(|d| !d.is_empty()));
    if !has_display {
        return Err(StartError(
            "no display: neither DISPLAY nor WAYLAND_DISPLAY is set. Without a display, `phongmix render` draws \
             a preset to a PNG; `xvfb-run -a phongmix` runs the editor on a virtual display"
                .to_owned(),
        ));
    }
    run_window(preset)
        .map_err(|e| StartError(format!("the editor could not start: {}", without_source_paths(&e.to_string()))))
}

/// Drops the ` at /path/to/file.rs:123:45` locations some errors carry.
fn without_source_paths(message: &str) -> String {
    message
        .split(' ')
        .filter(|word| !(word.contains(".rs:") && word.contains('/')))
        .collect::<Vec<_>>()
        .join(" ")
        .replace(" at :", ":")
        .replace(" at ", " ")
}

fn run_window(preset: Option<PathBuf>) -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([1280.0, 800.0]).with_title("phongmix"),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    eframe::run_native("phongmix", options, Box::new(|cc| Ok(Box::new(EditorApp::new(cc, preset)))))
}
