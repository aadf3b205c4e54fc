//! What tests and scripts call on the editor: each call reads a room or
//! lends the rooms an operation needs, as the frame does for a click.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use eframe::egui;

use super::windows::accuracy_panel::AccuracyPanel;
use super::windows::auto_quality::Choice;
use super::{
    Banner, DialogKind, DialogSource, EditorApp, ExportSettings, FrameCacheStats, NativeDialogFn, PaintTarget,
    PaintTool, Pending, PresetRef, RecoveryChoice, Session, StrokeEvent, ViewportResources,
};
use crate::accuracy::ladder::Level;
use crate::editor::Document;
use crate::geometry::StoredModel;
use crate::geometry::auto::ViewPlan;
use crate::gpu::RenderStats;
use crate::mask::{BlendMask, ImportChannel, PaintLayer};
use crate::preset::recovery::RecoveryMeta;
use crate::scene::Scene;

/// Reading the rooms.
impl EditorApp {
    /// The user's presets folder.
    pub fn presets_dir(&self) -> &Path {
        &self.flow.presets_dir
    }

    /// The painting tool's settings (brush, whether the view paints).
    pub fn paint_tool(&self) -> &PaintTool {
        &self.tool
    }

    /// The blend mask being edited.
    pub fn mask(&self) -> &BlendMask {
        self.work.document.mask()
    }

    /// The surface's paint layer being edited.
    pub fn paint_layer(&self) -> &PaintLayer {
        self.work.document.paint()
    }

    /// The open document (file and saved state).
    pub fn document(&self) -> &Document {
        &self.work.document
    }

    /// The scene being edited.
    pub fn scene(&self) -> &Scene {
        &self.work.scene
    }

    /// Mutable access to the scene (for tests and scripted edits).
    pub fn scene_mut(&mut self) -> &mut Scene {
        &mut self.work.scene
    }

    /// True when there are unsaved changes.
    pub fn is_dirty(&self) -> bool {
        self.work.is_dirty()
    }

    /// What will be restored next start (recent files, open file, panels).
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// The session's view settings to change (as the View menu does).
    pub fn session_mut(&mut self) -> &mut Session {
        &mut self.session
    }

    /// The message shown across the viewport (errors and warnings), if any.
    pub fn banner(&self) -> Option<&Banner> {
        self.say.banner.as_ref()
    }

    /// The status bar's confirmation, while it shows.
    pub fn notice(&self) -> Option<&str> {
        self.say.notice()
    }

    /// The window title as last sent (file name, `*` when dirty).
    pub fn title(&self) -> &str {
        &self.screen.title
    }

    /// The action waiting for the "unsaved changes" answer, if any.
    pub fn pending(&self) -> Option<&Pending> {
        self.flow.pending.as_ref()
    }

    /// True once closing the window has been confirmed (nothing unsaved is lost).
    pub fn quit_confirmed(&self) -> bool {
        self.flow.allow_close
    }

    /// True while a file is being read.
    pub fn loading_pending(&self) -> bool {
        self.flow.loading.is_some()
    }

    /// True while a preset browser thumbnail is still being rendered.
    pub fn thumbnails_pending(&self) -> bool {
        self.flow.thumbnails.pending()
    }

    /// The pixel size of a preset's browser thumbnail, once rendered.
    pub fn thumbnail_texture_size(&self, preset: &PresetRef) -> Option<[usize; 2]> {
        self.flow.thumbnails.texture_size(preset)
    }

    /// The description the preset browser shows for `preset`, once loaded.
    pub fn preset_description(&self, preset: &PresetRef) -> Option<&str> {
        self.flow.thumbnails.description(preset)
    }

    /// Which dialogs the editor uses now.
    pub fn dialog_source(&self) -> &DialogSource {
        &self.flow.dialog_source
    }

    /// The built-in dialog's kind while it is open.
    pub fn built_in_dialog(&self) -> Option<DialogKind> {
        self.flow.built_in_dialog()
    }

    /// The folder the built-in dialog shows and the names it lists (folders
    /// end in `/`), while it is open.
    pub fn built_in_dialog_listing(&self) -> Option<(PathBuf, Vec<String>)> {
        self.flow.built_in_dialog_listing()
    }

    /// How many meshes the editor has built for its shapes (the viewport and
    /// picking share each one).
    pub fn mesh_builds(&self) -> u64 {
        self.work.meshes.builds()
    }

    /// True while a large mesh is being built in the background (the
    /// viewport keeps showing the previous one).
    pub fn mesh_building(&self) -> bool {
        self.work.meshes.is_building()
    }

    /// Vertices and triangles of the mesh on screen, if any.
    pub fn mesh_on_screen(&self) -> Option<(usize, usize)> {
        self.screen.drawn_mesh(&self.work.meshes)
    }

    /// What Auto tessellation and filtering chose for the current view.
    pub fn view_plan(&self) -> ViewPlan {
        self.screen.auto_view.plan
    }

    /// The viewport renderer's work counters (None without a wgpu backend).
    pub fn render_stats(&self) -> Option<RenderStats> {
        self.screen.with_viewport(ViewportResources::stats)
    }

    /// The size in pixels the viewport's scene was last rendered at.
    pub fn viewport_target_size(&self) -> Option<(u32, u32)> {
        self.screen.with_viewport(ViewportResources::target_size).flatten()
    }

    /// The accuracy panel (for tests: results and whether it runs).
    pub fn accuracy(&self) -> &AccuracyPanel {
        &self.windows.accuracy
    }

    /// The last Auto quality choice, if any (for tests).
    pub fn auto_choice(&self) -> Option<&Choice> {
        self.windows.accuracy.auto.last.as_ref()
    }

    /// True when the scene (other than what the choice set), its mask or
    /// paint layer, or the view has changed enough since the search measured.
    pub fn auto_choice_is_stale(&self) -> bool {
        super::windows::auto_quality::choice_is_stale(&self.windows.accuracy, &self.work)
    }

    /// The Pixel inspector's last table, once an inspection is done, and
    /// whether one is running.
    pub fn pixel_inspection(&self) -> (Option<&str>, bool) {
        (self.windows.inspector.text(), self.windows.inspector.busy())
    }

    /// The pixel inspector's line for the pixel under the pointer (the f64 reference), once looked up.
    pub fn pixel_hover(&self) -> Option<&str> {
        self.windows.inspector.hover_text()
    }

    /// True while an image export is in progress.
    pub fn export_pending(&self) -> bool {
        self.windows.export.is_pending()
    }

    /// How many frames [`crate::gpu::UiPainter`] painted the panels of.
    pub fn frames_through_painter(&self) -> u64 {
        self.screen.frames_through_painter
    }

    /// How many frames, with the painter on, egui-wgpu's own pipeline had
    /// to paint (0 keeps that pipeline from ever being compiled).
    pub fn frames_left_to_egui(&self) -> u64 {
        self.screen.frames_left_to_egui
    }

    /// What the frame cache has redrawn (None: it is off or not installed).
    pub fn frame_cache_stats(&self) -> Option<FrameCacheStats> {
        self.screen.frame_cache_stats()
    }
}

/// Recovery copies and the document's file.
impl EditorApp {
    /// The folder recovery copies are kept under.
    pub fn recovery_root(&self) -> &Path {
        self.recovery.root()
    }

    /// This editor's own recovery folder (None while a copy is being
    /// written, or when copies are not kept).
    pub fn recovery_folder(&self) -> Option<&Path> {
        self.recovery.folder().map(crate::preset::recovery::RecoveryFolder::dir)
    }

    /// True while a recovery copy is being written.
    pub fn recovery_writing(&self) -> bool {
        self.recovery.writing()
    }

    /// The copies offered back on start: what each is of, or why it is broken.
    pub fn offered_recovery_copies(&self) -> Vec<Result<RecoveryMeta, String>> {
        self.recovery.offered.iter().map(|o| o.meta.as_ref().map(Clone::clone).map_err(ToString::to_string)).collect()
    }

    /// Answers an offered copy as its window's buttons do.
    pub fn answer_recovery_copy(&mut self, ctx: &egui::Context, choice: RecoveryChoice) {
        self.answer_recovery(ctx, choice);
    }

    /// Shortens the idle time and the bound of autosave (tests), in seconds.
    pub fn set_autosave_timing(&mut self, idle: f64, bound: f64) {
        self.recovery.timing = (idle, bound);
    }

    /// Looks at the document's file again, as the editor does when the window gains focus.
    pub fn check_document_file(&mut self) {
        self.files().check_file();
    }
}

/// Settings for tests and comparisons.
impl EditorApp {
    /// Uses `dir` as the user's presets folder (tests: a temporary one).
    pub fn set_presets_dir(&mut self, dir: PathBuf) {
        self.flow.thumbnails.invalidate(&dir);
        self.flow.presets_dir = dir;
    }

    /// Keeps the browser's rendered thumbnails in `dir` between sessions
    /// (none: renders them each session); [`EditorApp::new`] uses the user's cache folder.
    pub fn set_thumbnail_cache(&mut self, dir: Option<PathBuf>) {
        self.flow.thumbnails.set_cache(dir.map(crate::ui::files::thumbnail_cache::ThumbnailCache::new));
    }

    /// The browser thumbnails rendered so far (those read from the cache not counted).
    pub fn thumbnails_rendered(&self) -> usize {
        self.flow.thumbnails.rendered()
    }

    /// Chooses the built-in dialogs for the rest of the session, saying why.
    pub fn use_built_in_dialogs(&mut self, why: &str) {
        self.flow.use_built_in_dialogs(why);
    }

    /// Replaces the native dialog (tests: one that cannot open, to see the fallback).
    pub fn set_native_dialog(&mut self, native: NativeDialogFn) {
        self.flow.native_dialog = native;
    }

    /// Chooses which dialogs the editor uses (tests: the native one first, to see the fallback).
    pub fn set_dialog_source(&mut self, source: DialogSource) {
        self.flow.dialog_source = source;
    }

    /// The settings of the next image export (tests set them directly).
    pub fn export_settings_mut(&mut self) -> &mut ExportSettings {
        &mut self.windows.export.settings
    }

    /// Draws the viewport with the unspecialized shader (true) or the scene's features (false).
    pub fn set_full_shader(&mut self, full: bool) {
        self.screen.set_full_shader(full);
    }

    /// Paints the panels with [`crate::gpu::UiPainter`] (true, the default)
    /// or leaves them to egui-wgpu's pipeline (for comparisons).
    pub fn set_interface_painter(&mut self, on: bool) {
        self.screen.interface_painter = on;
    }

    /// Switches the frame cache's partial redraws (true, the default) or
    /// has it redraw every frame whole (for comparisons).
    pub fn set_partial_redraws(&mut self, on: bool) {
        self.screen.partial_redraws = on;
    }

    /// Sets the share of the window above which the frame cache redraws all
    /// of it (0.6; 1.0 or more: never, so a test sees every frame's areas
    /// redrawn in part, with nothing to hide a missing one).
    pub fn set_whole_window_share(&mut self, share: f32) {
        self.screen.set_whole_window_share(share);
    }
}

/// Editing, as the menus, panels and gestures do.
impl EditorApp {
    /// Steps back one edit (scene or mask); the camera stays where it is.
    pub fn undo(&mut self) {
        self.step_history(false);
    }

    /// Steps forward one undone edit.
    pub fn redo(&mut self) {
        self.step_history(true);
    }

    /// Applies a stroke event to the target layer; a stroke is one undo step.
    pub fn stroke(&mut self, event: StrokeEvent) {
        self.painting().stroke(event);
    }

    /// Chooses the layer the brush, the canvas and the layer operations act on.
    pub fn set_paint_target(&mut self, target: PaintTarget) {
        self.painting().set_paint_target(target);
    }

    /// Replaces the whole mask as one undo step (new, clear, invert, fill, import).
    pub fn replace_mask(&mut self, mask: BlendMask) {
        self.painting().replace_mask(mask);
    }

    /// Every texel of the mask set to `beta`.
    pub fn fill_mask(&mut self, beta: f32) {
        self.painting().fill_mask(beta);
    }

    /// β ↦ 1 − β everywhere on the mask.
    pub fn invert_mask(&mut self) {
        self.painting().invert_mask();
    }

    /// Uses the image at `path` as the mask, β from `channel`; errors go to the banner.
    pub fn import_mask_channel(&mut self, path: &Path, channel: ImportChannel) -> bool {
        self.painting().import_mask_channel(path, channel)
    }

    /// Replaces the whole paint layer as one undo step.
    pub fn replace_paint(&mut self, paint: PaintLayer) {
        self.painting().replace_paint(paint);
    }

    /// The target layer cleared: the pattern to β = 0, the paint layer to nothing painted.
    pub fn clear_layer(&mut self) {
        self.painting().clear_layer();
    }

    /// The target layer filled with `beta`: on the paint layer, painted everywhere.
    pub fn fill_layer(&mut self, beta: f32) {
        self.painting().fill_layer(beta);
    }

    /// β ↦ 1 − β on the target layer (on the paint layer: where it is painted).
    pub fn invert_layer(&mut self) {
        self.painting().invert_layer();
    }

    /// The image at `path` into the target layer, read now (tests; the
    /// editor reads in the background).
    pub fn import_into_layer(&mut self, path: &Path, channel: ImportChannel) -> bool {
        self.painting().import_into_layer(path, channel)
    }

    /// Writes the target layer as a PNG (atomically); errors go to the banner.
    pub fn export_layer(&mut self, path: &Path) -> bool {
        self.painting().export_layer(path)
    }

    /// The paint layer resampled to `density` texels per model unit on the
    /// current shape (one undo step); refused beyond the memory budget.
    pub fn set_paint_density(&mut self, density: f64) -> bool {
        self.painting().set_paint_density(density)
    }

    /// Applies a ladder level's quality (and resolution) to the scene.
    pub fn apply_level(&mut self, level: &Level) {
        self.accuracy_desk().apply_level(level);
    }

    /// Starts measuring the ladder on the current scene (unless a run is on).
    pub fn run_accuracy(&mut self, ctx: &egui::Context) {
        self.accuracy_desk().run_accuracy(ctx);
    }

    /// Starts an Auto quality search for a FLIP target (for tests and scripts).
    pub fn find_quality_for_flip(&mut self, ctx: &egui::Context, target: f32) {
        self.accuracy_desk().find_quality_for_flip(ctx, target);
    }
}

/// Files, as the File menu, the browser and drops do.
impl EditorApp {
    /// Opens the preset at `path` now, on this thread (tests; the editor's
    /// own actions read in the background through [`EditorApp::start_open`]).
    /// On failure the current scene stays as it was and the banner names the
    /// file, line:column and field.
    pub fn open_path(&mut self, path: &Path) -> bool {
        self.files().open_path(path)
    }

    /// Starts reading the preset at `path` in the background; it replaces the
    /// document when it has loaded (the current one stays until then, and if
    /// loading fails).
    pub fn start_open(&mut self, ctx: &egui::Context, path: &Path) {
        self.files().start_open(ctx, path);
    }

    /// Opens the built-in preset `name` as an untitled, read-only document
    /// (Save asks where to put the copy); false if there is no such preset.
    pub fn open_built_in_preset(&mut self, name: &str) -> bool {
        self.files().open_built_in_preset(name)
    }

    /// Saves to `path` (scene, its mask and, if anything is painted, its
    /// paint layer), with one commit point; on failure the old files are
    /// intact and the banner says why.
    pub fn save_to(&mut self, path: &Path) -> bool {
        self.files().save_to(path)
    }

    /// Uses the image at `path` as the target layer (the blend mask, β from
    /// the chosen channel; or the paint layer), an undoable edit.
    pub fn import_mask(&mut self, path: &Path) -> bool {
        self.files().import_mask(path)
    }

    /// Starts reading the image at `path` into the target layer in the background.
    pub fn start_import_mask(&mut self, ctx: &egui::Context, path: &Path, channel: ImportChannel) {
        self.files().start_import_mask(ctx, path, channel);
    }

    /// Starts importing the model at `path` in the background; the model
    /// replaces the shape as one undo step once it is ready.
    pub fn start_import_model(&mut self, ctx: &egui::Context, path: &Path) {
        self.files().start_import_model(ctx, path);
    }

    /// Shades `model`: the shape becomes the model (the previous shape's
    /// parameters kept for switching back), framed, as one undo step.
    pub fn use_model(&mut self, model: Arc<StoredModel>) {
        self.files().use_model(model);
    }

    /// Starts exporting the current view to `path` (PNG unless the name says
    /// JPEG) on a worker thread; the status bar says when it is written.
    pub fn start_export(&mut self, path: &Path) {
        self.windows.export.start(path, &self.work);
    }
}
