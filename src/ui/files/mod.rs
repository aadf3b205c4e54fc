//! File operations of the editor: New, Open, Save, Save As, Open Recent,
//! importing a mask, drag & drop and the "unsaved changes" confirmation
//! (the dialogs themselves: [`crate::ui::files::dialogs`]).

pub(in crate::ui) mod browser;
pub(in crate::ui) mod dialogs;
pub(in crate::ui) mod file_dialog;
pub(in crate::ui) mod folder_listing;
pub(in crate::ui) mod kinds;
pub(in crate::ui) mod loading;
pub use kinds::{Banner, DialogKind};
use std::path::{Path, PathBuf};

use eframe::egui;

use crate::editor::Document;
use crate::fsio::shown;
use crate::mask::{BlendMask, PaintLayer};
use crate::preset;
use crate::scene::Scene;
use crate::ui::EditorApp;
use crate::ui::actions::Action;

/// How long a confirmation such as "Saved FILE" shows.
const NOTICE_SECONDS: f64 = 4.0;

/// Something that would discard unsaved changes, waiting for the user's answer.
#[derive(Clone, Debug, PartialEq)]
pub enum Pending {
    /// File → New.
    New,
    /// Open a given file (recent, browser, drop or command line).
    Open(PathBuf),
    /// Open a built-in preset (read-only: saving it asks for a new file).
    OpenBuiltIn(&'static str),
    /// File → Open… (the dialog comes after the answer).
    OpenDialog,
    /// Closing the window.
    Quit,
}

/// What the file operations have in flight: a native dialog, a file being
/// read, an action waiting for the "unsaved changes" answer (and one to run
/// after the save it asked for), and whether closing is confirmed.
pub struct FileFlow {
    pub(in crate::ui) loading: Option<crate::ui::files::loading::Loading>,
    pub(in crate::ui) pending: Option<Pending>,
    pub(in crate::ui) after_save: Option<Pending>,
    pub(in crate::ui) dialog: Option<crate::ui::files::dialogs::NativeDialog>,
    pub(in crate::ui) built_in_dialog: Option<crate::ui::files::file_dialog::FileDialog>,
    pub(in crate::ui) dialog_source: crate::ui::files::dialogs::DialogSource,
    pub(in crate::ui) native_dialog: crate::ui::files::dialogs::NativeDialogFn,
    pub(in crate::ui) allow_close: bool,
}

impl Default for FileFlow {
    fn default() -> Self {
        Self {
            loading: None,
            pending: None,
            after_save: None,
            dialog: None,
            built_in_dialog: None,
            dialog_source: crate::ui::files::dialogs::DialogSource::default(),
            native_dialog: crate::ui::files::dialogs::rfd_dialog,
            allow_close: false,
        }
    }
}

/// The answers of the "unsaved changes" question.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Answer {
    /// Save first, then go on.
    Save,
    /// Go on without saving.
    DontSave,
    /// Do nothing.
    Cancel,
}

fn is_image(path: &Path) -> bool {
    let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase());
    matches!(ext.as_deref(), Some("png" | "jpg" | "jpeg"))
}

impl EditorApp {
    /// Shows `error` in the banner (the scene stays as it is); returns false, for `… => self.report_error(e)`.
    pub(in crate::ui) fn report_error(&mut self, error: impl std::fmt::Display) -> bool {
        self.banner = Some(Banner { message: error.to_string(), is_error: true });
        false
    }

    /// Opens the preset at `path` now, on this thread (tests; the editor's
    /// own actions read in the background through [`EditorApp::start_open`]).
    /// On failure the current scene stays as it was and the banner names the
    /// file, line:column and field.
    pub fn open_path(&mut self, path: &Path) -> bool {
        let path = &std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned());
        self.apply_loaded(path, preset::load(path))
    }

    /// Saves to `path` (scene, its mask and, if anything is painted, its
    /// paint layer), with one commit point; on failure the old files are
    /// intact and the banner says why.
    pub fn save_to(&mut self, path: &Path) -> bool {
        self.end_stroke();
        self.take_edits();
        match preset::save(path, &self.scene, self.document.layers()) {
            Ok(()) => {
                let path = &std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned());
                self.document.mark_saved(path);
                self.session.remember(path);
                self.banner = None;
                self.thumbnails.invalidate(path);
                self.notify(format!("Saved {}", shown(path)));
                true
            }
            Err(e) => self.report_error(e),
        }
    }

    /// Opens the built-in preset `name` as an untitled, read-only document
    /// (Save asks where to put the copy); false if there is no such preset.
    pub fn open_built_in_preset(&mut self, name: &str) -> bool {
        let Some(built_in) = preset::LIBRARY.iter().find(|p| p.name == name) else {
            return self.report_error(format!("no built-in preset is called `{name}`"));
        };
        match built_in.load() {
            Ok(loaded) => {
                self.end_stroke();
                self.document = Document::from_built_in(&loaded.scene, loaded.mask, loaded.paint, built_in.name);
                self.scene = loaded.scene;
                self.adopt_paint_density();
                self.banner = None;
                true
            }
            Err(e) => self.report_error(e),
        }
    }

    /// A short confirmation in the status bar ("Saved FILE"), for a few seconds.
    pub(in crate::ui) fn notify(&mut self, message: String) {
        self.notice = Some((message, self.now + NOTICE_SECONDS));
    }

    /// The status bar's confirmation and the banner: what the editor says now.
    pub(in crate::ui) fn said(&self) -> (Option<String>, Option<Banner>) {
        (self.notice().map(str::to_owned), self.banner.clone())
    }

    /// The status bar's confirmation, while it shows.
    pub fn notice(&self) -> Option<&str> {
        self.notice.as_ref().map(|(message, _)| message.as_str())
    }

    /// Uses the image at `path` as the target layer (the blend mask, β from
    /// the chosen channel; or the paint layer), an undoable edit.
    pub fn import_mask(&mut self, path: &Path) -> bool {
        self.import_into_layer(path, self.paint_tool.import_channel)
    }

    pub(in crate::ui) fn replace_document(
        &mut self,
        scene: Scene,
        mask: BlendMask,
        paint: Option<PaintLayer>,
        path: Option<PathBuf>,
    ) {
        self.end_stroke();
        self.document = Document::with_paint(&scene, mask, paint, path);
        self.scene = scene;
        self.adopt_paint_density();
    }

    /// True once closing the window has been confirmed (nothing unsaved is lost).
    pub fn quit_confirmed(&self) -> bool {
        self.flow.allow_close
    }

    /// True when there are unsaved changes.
    pub fn is_dirty(&self) -> bool {
        self.document.is_dirty() || self.document.differs(&self.scene)
    }

    /// Runs `action` now, or asks first when it would discard unsaved changes.
    pub(in crate::ui) fn request(&mut self, ctx: &egui::Context, action: Pending) {
        if self.is_dirty() { self.flow.pending = Some(action) } else { self.perform(ctx, action) }
    }

    pub(in crate::ui) fn perform(&mut self, ctx: &egui::Context, action: Pending) {
        match action {
            Pending::New => {
                self.replace_document(Scene::default(), BlendMask::default(), None, None);
                self.frame_pending = true;
            }
            Pending::Open(path) => self.start_open(ctx, &path),
            Pending::OpenBuiltIn(name) => {
                self.open_built_in_preset(name);
            }
            Pending::OpenDialog => self.spawn_dialog(ctx, DialogKind::Open),
            Pending::Quit => {
                self.flow.allow_close = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }

    /// File → Save: to the document's file, or through Save As for an untitled one.
    pub(in crate::ui) fn save(&mut self, ctx: &egui::Context) -> bool {
        match self.document.path().map(Path::to_owned) {
            Some(path) => self.save_to(&path),
            None => {
                self.spawn_dialog(ctx, DialogKind::SaveAs);
                false
            }
        }
    }

    /// Files dropped on the window: a `.ron` opens (asking first if dirty),
    /// an image goes into the layer the Mask tab paints, a model is shaded.
    pub(in crate::ui) fn handle_drops(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| i.raw.dropped_files.iter().map(|f| f.path().to_owned()).collect());
        for path in dropped {
            if path.extension().is_some_and(|e| e == preset::EXTENSION) {
                self.request(ctx, Pending::Open(path));
            } else if is_image(&path) {
                self.start_import_mask(ctx, &path, self.paint_tool.import_channel);
            } else if crate::model::ModelFormat::of(&path).is_some() {
                self.start_import_model(ctx, &path);
            } else {
                self.report_error(format!(
                    "`{}`: drop a preset (.ron), a mask image (.png, .jpg) or a model (.obj, .gltf, .glb)",
                    shown(&path)
                ));
            }
        }
    }

    /// Turns a window close into a question while there are unsaved changes.
    pub(in crate::ui) fn guard_close(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested()) && !self.flow.allow_close && self.is_dirty() {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.flow.pending = Some(Pending::Quit);
        }
    }

    /// The "save changes?" modal while an action waits for an answer.
    pub(in crate::ui) fn confirm_modal(&mut self, ctx: &egui::Context) {
        let Some(action) = self.flow.pending.clone() else { return };
        let name = self.document.name();
        let mut answer = ctx.input(|i| {
            if i.key_pressed(egui::Key::Enter) {
                Some(Answer::Save)
            } else if i.key_pressed(egui::Key::Escape) {
                Some(Answer::Cancel)
            } else {
                None
            }
        });
        egui::Modal::new(egui::Id::unique("unsaved changes")).show(ctx, |ui| {
            ui.heading("Unsaved changes");
            ui.label(format!("Save the changes to {} first?", name.as_deref().unwrap_or("the untitled preset")));
            ui.horizontal(|ui| {
                for (label, choice, hint) in [
                    ("Save", Answer::Save, "Enter"),
                    ("Don't save", Answer::DontSave, "Discard the changes"),
                    ("Cancel", Answer::Cancel, "Esc"),
                ] {
                    if ui.button(label).on_hover_text(hint).clicked() {
                        answer = Some(choice);
                    }
                }
            });
        });
        match answer {
            Some(Answer::Save) => {
                self.flow.pending = None;
                if self.document.path().is_some() {
                    if self.save(ctx) {
                        self.perform(ctx, action);
                    }
                } else {
                    self.flow.after_save = Some(action);
                    self.save(ctx);
                }
            }
            Some(Answer::DontSave) => {
                self.flow.pending = None;
                self.perform(ctx, action);
            }
            Some(Answer::Cancel) => self.flow.pending = None,
            None => {}
        }
    }

    /// The File menu.
    pub(in crate::ui) fn file_menu(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        ui.menu_button("File", |ui| {
            for action in [Action::New, Action::Open] {
                if action.menu_button(ui, true) {
                    self.run_action(&ctx, action);
                }
            }
            ui.menu_button("Open Recent", |ui| {
                if self.session.recent.is_empty() {
                    ui.label("(none yet)");
                }
                for path in self.session.recent.clone() {
                    if ui.button(shown(&path)).clicked() {
                        self.request(&ctx, Pending::Open(path));
                    }
                }
            });
            ui.separator();
            for action in [Action::Save, Action::SaveAs] {
                if action.menu_button(ui, true) {
                    self.run_action(&ctx, action);
                }
            }
            ui.separator();
            let into = "An image into the layer the Mask tab paints: the paint layer, or the pattern when \"Paint the pattern\" is ticked";
            if ui.button("Import image…").on_hover_text(into).clicked() {
                self.spawn_dialog(&ctx, DialogKind::ImportMask);
            }
            let model = "Shade your own model (Wavefront OBJ, glTF 2.0) with both materials";
            if ui.button("Import model…").on_hover_text(model).clicked() {
                self.spawn_dialog(&ctx, DialogKind::ImportModel);
            }
            if ui.button("Export image…").on_hover_text("Render the view to a PNG or JPEG file").clicked() {
                self.open_export();
            }
            ui.separator();
            if ui.button("Quit").clicked() {
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        });
    }
}
