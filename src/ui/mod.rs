//! The eframe editor: panels that edit the scene live around a wgpu viewport.
//! The only egui code in phongmix.
//!
//! `docs/ARCHITECTURE.md` §2 follows one edit from a widget to the screen.

mod actions;
mod chrome;
mod files;
mod frame_cache;
mod painting;
mod panels;
mod session;
mod start;
mod undo;
mod viewport;
mod widgets;
mod windows;

pub use files::browser::{BrowserAction, PresetRef};
pub use files::dialogs::{DialogSource, NativeDialogFn};
pub use files::{Banner, DialogKind, Pending};
pub use frame_cache::FrameCacheStats;
pub use painting::{PaintTarget, PaintTool, StrokeEvent};
pub use session::Session;
pub use start::{StartError, run};
pub use viewport::view_controls::{NavigationResolution, ViewTool};
pub use viewport::{ViewportResources, ViewportStatus};
pub use windows::export::ExportSettings;

use std::path::{Path, PathBuf};

use eframe::{egui, egui_wgpu};

use crate::editor::Document;
use crate::geometry::MeshCache;
use crate::gpu::RenderStats;
use crate::mask::BlendMask;
use crate::scene::Scene;
use chrome::panel_sizes;

/// eframe storage key of the [`Session`].
const SESSION_KEY: &str = "phongmix-session";

/// Environment variable naming a file that receives each frame's CPU time
/// in ms, one per line (for the README's measurements).
pub const FRAME_LOG_VAR: &str = "PHONGMIX_FRAME_LOG";

/// Environment variable: `egui` leaves the panels to egui-wgpu's own
/// pipeline instead of [`crate::gpu::UiPainter`] (for comparisons).
pub const UI_PAINTER_VAR: &str = "PHONGMIX_UI_PAINTER";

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
    /// The adapter is a CPU rasterizer (e.g. Mesa's lavapipe).
    software_adapter: bool,
    /// Whether the panels are painted by [`crate::gpu::UiPainter`].
    interface_painter: bool,
    /// Frames whose panels [`crate::gpu::UiPainter`] painted.
    frames_through_painter: u64,
    /// Frames it was on for but had to leave to egui-wgpu's pipeline.
    frames_left_to_egui: u64,
    /// What the frame cache last painted (to redraw only what changed).
    frame_damage: frame_cache::DamageTracker,
    /// False: the frame cache redraws every frame whole (for comparisons).
    partial_redraws: bool,
    mask_image: painting::mask_view::MaskImage,
    paint_tool: PaintTool,
    frame_log: Option<std::fs::File>,
    session: Session,
    banner: Option<Banner>,
    flow: files::FileFlow,
    thumbnails: files::browser::Thumbnails,
    title: String,
    full_shader: bool,
    accuracy: windows::accuracy_panel::AccuracyPanel,
    /// What Auto tessellation and filtering chose for the view.
    auto_view: viewport::auto_view::AutoView,
    viewport_aspect: f32,
    /// The user's own presets ("My presets"; Save As starts here).
    presets_dir: PathBuf,
    /// A short confirmation in the status bar and when it disappears.
    notice: Option<(String, f64)>,
    /// Whether Help → Keyboard shortcuts is open.
    show_shortcuts: bool,
    /// File → Export image…: its settings and the export in progress.
    export: windows::export::ImageExport,
    /// Frame the shape once the viewport's size is known (a new document).
    frame_pending: bool,
    /// Whether the window was narrower than [`NARROW_WINDOW`] last frame.
    was_narrow: bool,
    /// The right panel was folded because the window became narrow.
    browser_folded_for_width: bool,
    /// Why the current shape's mesh could not be built, if it could not.
    mesh_problem: Option<String>,
    /// The drawing problem the banner shows (to clear it when it is gone).
    shown_problem: Option<String>,
}

/// Below this window width (points) the right panel starts folded away.
const NARROW_WINDOW: f32 = 1000.0;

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
        if let Some(why) = files::dialogs::native_unavailable() {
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
            frame_cache::InterfacePaintResources::install(render_state, &cc.egui_ctx, viewport::composited_region);
        }
        Self {
            document: Document::new(&scene, mask, None),
            scene,
            meshes: MeshCache::default(),
            now: 0.0,
            render_state: cc.wgpu_render_state.clone(),
            software_adapter: cc
                .wgpu_render_state
                .as_ref()
                .is_some_and(|s| s.adapter.get_info().device_type == eframe::wgpu::DeviceType::Cpu),
            interface_painter: std::env::var_os(UI_PAINTER_VAR).is_none_or(|v| v != "egui"),
            frames_through_painter: 0,
            frames_left_to_egui: 0,
            frame_damage: frame_cache::DamageTracker::default(),
            partial_redraws: true,
            mask_image: painting::mask_view::MaskImage::default(),
            paint_tool: PaintTool::default(),
            frame_log: std::env::var_os(FRAME_LOG_VAR).and_then(|p| std::fs::File::create(p).ok()),
            session: Session::default(),
            banner: None,
            flow: files::FileFlow::default(),
            thumbnails: files::browser::Thumbnails::default(),
            title: String::new(),
            full_shader: false,
            accuracy: windows::accuracy_panel::AccuracyPanel::default(),
            auto_view: viewport::auto_view::AutoView::default(),
            viewport_aspect: 1.5,
            presets_dir: default_presets_dir(),
            notice: None,
            show_shortcuts: false,
            export: windows::export::ImageExport::default(),
            frame_pending: true,
            was_narrow: false,
            browser_folded_for_width: false,
            mesh_problem: None,
            shown_problem: None,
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

    /// The painting tool's settings (brush, whether the view paints).
    pub fn paint_tool(&self) -> &PaintTool {
        &self.paint_tool
    }

    /// The blend mask being edited.
    pub fn mask(&self) -> &BlendMask {
        self.document.mask()
    }

    /// The open document (file and saved state).
    pub fn document(&self) -> &Document {
        &self.document
    }

    /// The session's view settings to change (as the View menu does).
    pub fn session_mut(&mut self) -> &mut Session {
        &mut self.session
    }

    /// The size in pixels the viewport's scene was last rendered at.
    pub fn viewport_target_size(&self) -> Option<(u32, u32)> {
        self.with_viewport(ViewportResources::target_size).flatten()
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

    /// The description the preset browser shows for `preset`, once loaded.
    pub fn preset_description(&self, preset: &PresetRef) -> Option<&str> {
        self.thumbnails.description(preset)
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
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.now = ctx.input(|i| i.time);
        if let (Some(log), Some(cpu)) = (&mut self.frame_log, frame.info().cpu_usage) {
            use std::io::Write;
            let _ = writeln!(log, "{:.3}", cpu * 1000.0);
        }
        let said = self.said();
        for action in actions::pressed(&ctx) {
            self.run_action(&ctx, action);
        }
        self.poll_dialog(&ctx);
        self.poll_loading();
        self.handle_drops(&ctx);
        self.guard_close(&ctx);
        egui::Panel::top("menu").show(ui, |ui| self.menu(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status_bar(ui, frame));
        let width = ctx.content_rect().width();
        let (left, right) = panel_sizes(width);
        // Entering a narrow window folds the right panel away (the user can
        // open it again); the viewport keeps about half the width. Leaving it
        // unfolds what it folded, and each panel keeps a width of its own in
        // narrow and in wide windows, so a window shrunk and widened again
        // gets back the panels it had.
        let narrow = width < NARROW_WINDOW;
        if narrow && !self.was_narrow && self.session.show_browser {
            self.session.show_browser = false;
            self.browser_folded_for_width = true;
        } else if !narrow && self.was_narrow && std::mem::take(&mut self.browser_folded_for_width) {
            self.session.show_browser = true;
        }
        self.was_narrow = narrow;
        let panel_id = |name: &str| if narrow { format!("{name} (narrow window)") } else { name.to_owned() };
        let mut show_browser = self.session.show_browser;
        egui::Panel::right(panel_id("side"))
            .resizable(true)
            .default_size(right.0)
            .size_range(right.1..=right.2)
            .show_collapsible(ui, &mut show_browser, |ui| self.side_panel(ui));
        self.session.show_browser = show_browser;
        let thumbnail = self.mask_image.sync(&ctx, self.document.mask());
        let mut show_controls = self.session.show_controls;
        egui::Panel::left(panel_id("controls"))
            .resizable(true)
            .default_size(left.0)
            .size_range(left.1..=left.2)
            .show_collapsible(ui, &mut show_controls, |ui| {
                egui::ScrollArea::both().show(ui, |ui| {
                    let drawn = self.drawn_mesh();
                    let info = panels::PanelInfo { mask_thumbnail: Some(&thumbnail), drawn, plan: self.auto_view.plan };
                    panels::show(ui, &mut self.scene, &info);
                });
            });
        self.session.show_controls = show_controls;
        egui::CentralPanel::no_frame().show(ui, |ui| {
            let drawn = self.auto_view.drawn_scene(&self.scene, self.document.layers());
            let mesh = self.scene_mesh(&drawn.shape);
            if self.meshes.is_building() {
                ui.ctx().request_repaint_after(std::time::Duration::from_millis(30));
            }
            let view = viewport::ViewSettings {
                tool: self.paint_tool.tool,
                background: self.session.background,
                moving_divisor: self.session.navigation.divisor(self.software_adapter),
                plan: self.auto_view.plan,
            };
            let response = viewport::show(ui, &mut self.scene, self.document.textures(), mesh, &view);
            self.show_banner(ui, response.rect);
            self.viewport_aspect = response.rect.width() / response.rect.height().max(1.0);
            self.auto_view.set_viewport(response.rect, ui.ctx().pixels_per_point());
            if std::mem::take(&mut self.frame_pending) {
                self.scene.camera = self.scene.framed_camera(self.viewport_aspect);
            }
            viewport::view_controls::toolbar(
                ui,
                response.rect,
                &mut self.paint_tool.tool,
                &mut self.scene,
                self.viewport_aspect,
            );
            self.accuracy_overlay(ui, response.rect);
            if self.paint_tool.tool == ViewTool::Paint {
                self.paint_on_model(ui, &response);
            }
        });
        self.report_render_problem();
        self.debug_window(&ctx);
        self.accuracy_window(&ctx);
        self.confirm_modal(&ctx);
        self.built_in_dialog_window(&ctx);
        self.export_window(&ctx);
        self.shortcuts_window(&ctx);
        self.loading_window(&ctx);
        self.take_edits();
        self.update_title(&ctx);
        // A message set after the status bar and the banner were drawn (a
        // worker's result: an export written, a file read) is shown by the
        // next frame, not whenever the pointer next moves.
        if self.said() != said {
            ctx.request_repaint();
        }
        if let Some(render_state) = &self.render_state
            && self.interface_painter
        {
            if !self.partial_redraws {
                self.frame_damage.reset();
            }
            match frame_cache::route(&ctx, render_state, &mut self.frame_damage) {
                true => self.frames_through_painter += 1,
                false => self.frames_left_to_egui += 1,
            }
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.session.document = self.document.path().map(ToOwned::to_owned);
        eframe::set_value(storage, SESSION_KEY, &self.session);
    }
}

impl EditorApp {
    fn update_title(&mut self, ctx: &egui::Context) {
        let title = self.document.title(self.is_dirty());
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }
}
