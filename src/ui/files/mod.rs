//! File operations of the editor: New, Open, Save, Save As, Open Recent,
//! importing a mask, drag & drop and the "unsaved changes" confirmation
//! (the dialogs themselves: [`crate::ui::files::dialogs`]).

pub(in crate::ui) mod browser;
pub(in crate::ui) mod dialogs;
pub(in crate::ui) mod file_dialog;
pub(in crate::ui) mod folder_listing;
pub(in crate::ui) mod kinds;
pub(in crate::ui) mod loading;
pub(in crate::ui) mod thumbnail_cache;
pub(in crate::ui) mod watch;
pub use kinds::{Banner, DialogKind};
use std::path::{Path, PathBuf};

use eframe::egui;

use crate::editor::Document;
use crate::fsio::shown;
use crate::mask::{BlendMask, PaintLayer};
use crate::preset;
use crate::scene::Scene;
use crate::ui::actions::Action;
use crate::ui::messages::Messages;
use crate::ui::painting::{PaintTool, Painting};
use crate::ui::session::Session;
use crate::ui::windows::export::ImageExport;
use crate::ui::work::Work;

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

/// The files room: what the file operations have in flight (a native
/// dialog, a file being read, an action waiting for the "unsaved changes"
/// answer and one to run after the save it asked for, whether closing is
/// confirmed), the user's presets folder and the preset browser.
pub struct FileFlow {
    /// The user's presets folder ("My presets"; Save As starts here).
    pub(in crate::ui) presets_dir: PathBuf,
    pub(in crate::ui) thumbnails: crate::ui::files::browser::Thumbnails,
    /// The document's file as it was last read or written here.
    pub(in crate::ui) stamp: Option<watch::FileStamp>,
    /// The document's file was changed by another program: the question is open.
    pub(in crate::ui) changed_on_disk: Option<PathBuf>,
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
            presets_dir: crate::ui::default_presets_dir(),
            thumbnails: crate::ui::files::browser::Thumbnails::default(),
            stamp: None,
            changed_on_disk: None,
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

/// What the file operations work on: the files room, the session (recent
/// files), the document room they open into and save from, the painting
/// tool (imports go to its target layer), the image export and where they report.
pub(in crate::ui) struct FileDesk<'a> {
    pub(in crate::ui) flow: &'a mut FileFlow,
    pub(in crate::ui) session: &'a mut Session,
    pub(in crate::ui) work: &'a mut Work,
    pub(in crate::ui) tool: &'a mut PaintTool,
    pub(in crate::ui) say: &'a mut Messages,
    pub(in crate::ui) export: &'a mut ImageExport,
}

impl FileDesk<'_> {
    /// The painting room over the same document (layer imports and exports).
    pub(in crate::ui) fn painting(&mut self) -> Painting<'_> {
        Painting { tool: &mut *self.tool, work: &mut *self.work, say: &mut *self.say }
    }

    /// Runs a file action (New, Open, Save, Save As).
    pub(in crate::ui) fn run(&mut self, ctx: &egui::Context, action: Action) {
        match action {
            Action::New => self.request(ctx, Pending::New),
            Action::Open => self.request(ctx, Pending::OpenDialog),
            Action::SaveAs => self.spawn_dialog(ctx, DialogKind::SaveAs),
            Action::Save => {
                self.save(ctx);
            }
            _ => {}
        }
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
        self.work.settle();
        match preset::save(path, &self.work.scene, self.work.document.layers()) {
            Ok(()) => {
                let path = &std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned());
                self.work.document.mark_saved(path);
                self.stamp_file();
                self.session.remember(path);
                self.say.banner = None;
                self.flow.thumbnails.invalidate(path);
                self.say.notify(self.work.now, format!("Saved {}", shown(path)));
                true
            }
            Err(e) => self.say.error(e),
        }
    }

    /// Opens the built-in preset `name` as an untitled, read-only document
    /// (Save asks where to put the copy); false if there is no such preset.
    pub fn open_built_in_preset(&mut self, name: &str) -> bool {
        let Some(built_in) = preset::LIBRARY.iter().find(|p| p.name == name) else {
            return self.say.error(format!("no built-in preset is called `{name}`"));
        };
        match built_in.load() {
            Ok(loaded) => {
                self.work.end_stroke();
                self.work.document = Document::from_built_in(&loaded.scene, loaded.mask, loaded.paint, built_in.name);
                self.flow.stamp = None;
                self.work.scene = loaded.scene;
                self.tool.adopt_density(self.work);
                self.say.banner = None;
                true
            }
            Err(e) => self.say.error(e),
        }
    }

    /// Uses the image at `path` as the target layer (the blend mask, β from
    /// the chosen channel; or the paint layer), an undoable edit.
    pub fn import_mask(&mut self, path: &Path) -> bool {
        let channel = self.tool.import_channel;
        self.painting().import_into_layer(path, channel)
    }

    pub(in crate::ui) fn replace_document(
        &mut self,
        scene: Scene,
        mask: BlendMask,
        paint: Option<PaintLayer>,
        path: Option<PathBuf>,
    ) {
        self.work.end_stroke();
        self.work.document = Document::with_paint(&scene, mask, paint, path);
        self.work.scene = scene;
        self.tool.adopt_density(self.work);
        self.stamp_file();
    }

    /// Runs `action` now, or asks first when it would discard unsaved changes.
    pub(in crate::ui) fn request(&mut self, ctx: &egui::Context, action: Pending) {
        if self.work.is_dirty() { self.flow.pending = Some(action) } else { self.perform(ctx, action) }
    }

    pub(in crate::ui) fn perform(&mut self, ctx: &egui::Context, action: Pending) {
        match action {
            Pending::New => {
                self.replace_document(Scene::default(), BlendMask::default(), None, None);
                self.work.frame_pending = true;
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
        match self.work.document.path().map(Path::to_owned) {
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
                self.start_import_mask(ctx, &path, self.tool.import_channel);
            } else if crate::model::ModelFormat::of(&path).is_some() {
                self.start_import_model(ctx, &path);
            } else {
                self.say.error(format!(
                    "`{}`: drop a preset (.ron), a mask image (.png, .jpg) or a model (.obj, .gltf, .glb)",
                    shown(&path)
                ));
            }
        }
    }

    /// Does what the preset browser asked for: open (asking first if dirty),
    /// report, or follow a rename of the open preset.
    pub(in crate::ui) fn browser_action(&mut self, ctx: &egui::Context, action: Option<browser::BrowserAction>) {
        use browser::{BrowserAction, PresetRef};
        match action {
            None => {}
            Some(BrowserAction::Open(PresetRef::BuiltIn(name))) => self.request(ctx, Pending::OpenBuiltIn(name)),
            Some(BrowserAction::Open(PresetRef::File(path))) => self.request(ctx, Pending::Open(path)),
            Some(BrowserAction::Said(message, true)) => {
                self.say.error(message);
            }
            Some(BrowserAction::Said(message, false)) => self.say.notify(self.work.now, message),
            Some(BrowserAction::Deleted(path)) => {
                self.session.recent.retain(|p| *p != path);
                let name = path.file_name().map_or_else(|| shown(&path), |n| n.to_string_lossy().into_owned());
                if self.work.document.path() == Some(path.as_path()) {
                    self.work.document.lose_file();
                    self.say.warn(format!("Deleted {name}: the open document is unsaved now (Save asks where)"));
                } else {
                    self.say.notify(self.work.now, format!("Deleted {name}"));
                }
            }
            Some(BrowserAction::Renamed(from, to)) => {
                self.session.recent.retain(|p| *p != from);
                if self.work.document.path() == Some(from.as_path()) {
                    self.work.document.moved_to(&to);
                    self.stamp_file();
                }
                self.say.notify(self.work.now, format!("Renamed to {}", shown(&to)));
            }
        }
    }

    /// Turns a window close into a question while there are unsaved changes.
    pub(in crate::ui) fn guard_close(&mut self, ctx: &egui::Context) {
        if ctx.input(|i| i.viewport().close_requested()) && !self.flow.allow_close && self.work.is_dirty() {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.flow.pending = Some(Pending::Quit);
        }
    }

    /// The "save changes?" modal while an action waits for an answer.
    pub(in crate::ui) fn confirm_modal(&mut self, ctx: &egui::Context) {
        let Some(action) = self.flow.pending.clone() else { return };
        let name = self.work.document.name();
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
                if self.work.document.path().is_some() {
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
                    self.run(&ctx, action);
                }
            }
            ui.menu_button("Open Recent", |ui| {
                self.session.recent.retain(|p| p.exists());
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
                    self.run(&ctx, action);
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
                self.export.open_for(self.work.viewport_aspect);
            }
            let glb = "Bake the material after the mask and write it as a glTF binary (.glb) whose PBR material is fitted to it";
            if ui.button("Export material…").on_hover_text(glb).clicked() {
                self.spawn_dialog(&ctx, DialogKind::ExportMaterial);
            }
            let maps = "Bake the material after the mask into PNG maps and material.json, in the folder you choose";
            if ui.button("Export material maps…").on_hover_text(maps).clicked() {
                self.spawn_dialog(&ctx, DialogKind::ExportMaterialMaps);
            }
            ui.separator();
            if ui.button("Quit").clicked() {
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        });
    }
}
