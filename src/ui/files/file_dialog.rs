//! The built-in file dialog, drawn with egui: what the editor shows where
//! no native dialog can open (no XDG desktop portal on plain window
//! managers, remote X, containers) or when the user prefers it. A folder
//! list, a path field, a filter by extension, recent folders and, for
//! saving, an overwrite confirmation. Enter confirms, Esc cancels.

use std::path::{Path, PathBuf};

use eframe::egui;

use crate::fsio::shown;
use crate::ui::files::folder_listing::{Entry, FolderListing, Listed};
use crate::ui::files::kinds::DialogKind;

/// The most rows the listing shows; past it, typing part of a name narrows them.
const MAX_SHOWN: usize = 2000;

/// What the dialog ended with.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DialogOutcome {
    /// The user chose this file.
    Picked(PathBuf),
    /// The user closed the dialog without choosing.
    Cancelled,
}

/// The built-in dialog's state while it is open.
pub struct FileDialog {
    kind: DialogKind,
    dir: PathBuf,
    dir_text: String,
    name: String,
    entries: Vec<Entry>,
    all_files: bool,
    error: Option<String>,
    confirm_overwrite: Option<PathBuf>,
    recent_dirs: Vec<PathBuf>,
    /// A folder still being listed on a worker (a large or slow one).
    pending: Option<FolderListing>,
    /// True until the first frame is drawn: the key that opened the dialog
    /// (Enter in the "unsaved changes" question) must not also confirm it.
    fresh: bool,
}

impl DialogKind {
    /// The dialog's title.
    pub fn title(self) -> &'static str {
        match self {
            Self::Open => "Open preset",
            Self::SaveAs => "Save preset as",
            Self::ImportMask => "Import image into the layer",
            Self::ExportMask => "Export the layer as PNG",
            Self::ExportImage => "Export image",
            Self::ImportModel => "Import model",
            Self::ImportNormalMap(0) => "Normal map for material 0",
            Self::ImportNormalMap(_) => "Normal map for material 1",
            Self::ExportMaterial => "Export material as glTF",
            Self::ExportMaterialMaps => "Export material maps (into material.json's folder)",
        }
    }

    /// The extensions its filter shows (lower case, no dot).
    pub fn extensions(self) -> &'static [&'static str] {
        match self {
            Self::Open | Self::SaveAs => &["ron"],
            Self::ImportMask => &["png", "jpg", "jpeg"],
            Self::ExportMask => &["png"],
            Self::ExportImage => &["png", "jpg", "jpeg"],
            Self::ImportModel => &["obj", "gltf", "glb"],
            Self::ImportNormalMap(_) => &["png"],
            Self::ExportMaterial => &["glb"],
            Self::ExportMaterialMaps => &["json"],
        }
    }

    /// True for the dialogs that choose a new file's name.
    pub fn saves(self) -> bool {
        matches!(
            self,
            Self::SaveAs | Self::ExportMask | Self::ExportImage | Self::ExportMaterial | Self::ExportMaterialMaps
        )
    }

    fn filter_label(self) -> &'static str {
        match self {
            Self::Open | Self::SaveAs => "phongmix presets (*.ron)",
            Self::ImportMask => "images (*.png, *.jpg, *.jpeg)",
            Self::ExportMask => "PNG images (*.png)",
            Self::ExportImage => "images (*.png, *.jpg, *.jpeg)",
            Self::ImportModel => "models (*.obj, *.gltf, *.glb)",
            Self::ImportNormalMap(_) => "normal maps (*.png)",
            Self::ExportMaterial => "glTF binaries (*.glb)",
            Self::ExportMaterialMaps => "the maps' sidecar (material.json)",
        }
    }
}

impl FileDialog {
    /// A dialog of `kind` showing `dir`, with `file_name` filled in (saving)
    /// and `recent_dirs` offered.
    pub fn new(kind: DialogKind, dir: &Path, file_name: &str, recent_dirs: Vec<PathBuf>) -> Self {
        let mut dialog = Self {
            kind,
            dir: PathBuf::new(),
            dir_text: String::new(),
            name: file_name.to_owned(),
            entries: Vec::new(),
            all_files: false,
            error: None,
            confirm_overwrite: None,
            recent_dirs,
            pending: None,
            fresh: true,
        };
        dialog.go_to(dir);
        dialog
    }

    /// Which dialog this is.
    pub fn kind(&self) -> DialogKind {
        self.kind
    }

    /// The folder shown.
    pub fn folder(&self) -> &Path {
        &self.dir
    }

    /// The names listed (folders end in `/`), as the user sees them.
    pub fn listed(&self) -> Vec<String> {
        self.entries.iter().map(|e| if e.is_dir { format!("{}/", e.name) } else { e.name.clone() }).collect()
    }

    /// Shows `dir` (or says why it cannot): at once when it lists quickly,
    /// else once its worker is done (the dialog shows the progress).
    fn go_to(&mut self, dir: &Path) {
        let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_owned());
        match FolderListing::start(&dir, self.kind.extensions(), self.all_files) {
            Ok(listed) => self.take_listing(dir, listed),
            Err(pending) => {
                self.dir_text = dir.display().to_string();
                self.pending = Some(pending);
            }
        }
    }

    fn take_listing(&mut self, dir: PathBuf, listed: Listed) {
        self.pending = None;
        match listed {
            Ok(entries) => {
                self.entries = entries;
                self.dir_text = dir.display().to_string();
                self.dir = dir;
                self.error = None;
            }
            Err(e) => self.error = Some(e),
        }
    }

    /// Takes a worker's finished listing; asks for frames while it runs.
    fn poll_listing(&mut self, ctx: &egui::Context) {
        let Some(pending) = &self.pending else { return };
        match pending.poll() {
            Some(listed) => {
                let dir = pending.dir.clone();
                self.take_listing(dir, listed);
            }
            None => ctx.request_repaint_after(std::time::Duration::from_millis(50)),
        }
    }

    /// The file the name field names: relative to the folder shown, with
    /// the dialog's extension added when saving a name without one.
    fn chosen(&self) -> Option<PathBuf> {
        let name = self.name.trim();
        if name.is_empty() {
            return None;
        }
        let path = self.dir.join(name);
        let add_extension = self.kind.saves() && path.extension().is_none();
        Some(if add_extension { path.with_extension(self.kind.extensions()[0]) } else { path })
    }

    /// Tries to finish: a folder is entered; an open needs an existing file;
    /// a save over an existing file asks first.
    fn confirm(&mut self) -> Option<DialogOutcome> {
        let Some(path) = self.chosen() else {
            self.error = Some("type or pick a file name".to_owned());
            return None;
        };
        if path.is_dir() {
            self.name.clear();
            self.go_to(&path);
            return None;
        }
        if self.kind.saves() {
            if path.exists() && self.confirm_overwrite.as_deref() != Some(&path) {
                self.confirm_overwrite = Some(path);
                return None;
            }
        } else if !path.is_file() {
            self.error = Some(format!("`{}` does not exist", shown(&path)));
            return None;
        }
        Some(DialogOutcome::Picked(path))
    }

    /// Draws the dialog; returns how it ended once it has.
    pub fn show(&mut self, ctx: &egui::Context) -> Option<DialogOutcome> {
        self.poll_listing(ctx);
        let keys = ctx.input(|i| (i.key_pressed(egui::Key::Enter), i.key_pressed(egui::Key::Escape)));
        let first_frame = std::mem::take(&mut self.fresh);
        let (enter, escape) = if first_frame { (false, false) } else { keys };
        let mut outcome = None;
        egui::Modal::new(egui::Id::unique("built-in file dialog")).show(ctx, |ui| {
            ui.set_width(520.0_f32.min(ctx.content_rect().width() - 40.0));
            ui.heading(self.kind.title());
            if self.confirm_overwrite.is_some() {
                outcome = self.overwrite_question(ui, enter, escape);
                return;
            }
            let typed_folder = self.folder_row(ui);
            let enter = enter && !typed_folder;
            self.listing(ui, &mut outcome);
            self.name_row(ui, first_frame);
            if let Some(error) = &self.error {
                ui.colored_label(ui.visuals().error_fg_color, error);
            }
            ui.horizontal(|ui| {
                let verb = if self.kind.saves() { "Save" } else { "Open" };
                if ui.button(verb).clicked() || enter {
                    outcome = outcome.take().or_else(|| self.confirm());
                }
                if ui.button("Cancel").clicked() || escape {
                    outcome = Some(DialogOutcome::Cancelled);
                }
            });
        });
        outcome
    }

    fn overwrite_question(&mut self, ui: &mut egui::Ui, enter: bool, escape: bool) -> Option<DialogOutcome> {
        let path = self.confirm_overwrite.clone()?;
        ui.label(format!("`{}` already exists. Replace it?", shown(&path)));
        let mut outcome = None;
        ui.horizontal(|ui| {
            if ui.button("Replace").clicked() || enter {
                outcome = Some(DialogOutcome::Picked(path.clone()));
            }
            if ui.button("Cancel").clicked() || escape {
                self.confirm_overwrite = None;
            }
        });
        outcome
    }

    /// The folder controls; true when Enter went to the folder field.
    fn folder_row(&mut self, ui: &mut egui::Ui) -> bool {
        let mut typed = false;
        ui.horizontal(|ui| {
            if ui.button("Up").on_hover_text("The folder above").clicked()
                && let Some(parent) = self.dir.parent().map(Path::to_owned)
            {
                self.go_to(&parent);
            }
            if let Some(home) = std::env::home_dir()
                && ui.button("Home").clicked()
            {
                self.go_to(&home);
            }
            let field = ui
                .add(egui::TextEdit::singleline(&mut self.dir_text).desired_width(f32::INFINITY))
                .accessible_name("Folder");
            if field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                typed = true;
                let dir = PathBuf::from(self.dir_text.trim());
                self.go_to(&dir);
            }
        });
        ui.horizontal(|ui| {
            let mut picked = None;
            let recent =
                egui::ComboBox::from_id_salt("recent folders").selected_text("Recent folders").show_ui(ui, |ui| {
                    if self.recent_dirs.is_empty() {
                        ui.label("(none yet)");
                    }
                    for dir in &self.recent_dirs {
                        if ui.button(shown(dir)).clicked() {
                            picked = Some(dir.clone());
                        }
                    }
                });
            recent.response.accessible_name("Recent folders");
            if let Some(dir) = picked {
                self.go_to(&dir);
            }
            let mut all = self.all_files;
            egui::ComboBox::from_id_salt("file filter")
                .selected_text(if all { "All files" } else { self.kind.filter_label() })
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut all, false, self.kind.filter_label());
                    ui.selectable_value(&mut all, true, "All files");
                })
                .response
                .accessible_name("File filter");
            if all != self.all_files {
                self.all_files = all;
                let dir = self.dir.clone();
                self.go_to(&dir);
            }
        });
        typed
    }

    fn listing(&mut self, ui: &mut egui::Ui, outcome: &mut Option<DialogOutcome>) {
        let mut enter = None;
        egui::Frame::group(ui.style()).show(ui, |ui| {
            if let Some(pending) = &self.pending {
                ui.horizontal(|ui| {
                    ui.spinner();
                    ui.label(format!("Listing `{}`… {} entries read", shown(&pending.dir), pending.seen()));
                });
                return;
            }
            let shown_entries = self.shown_entries();
            if shown_entries.len() < self.entries.len() {
                ui.weak(format!(
                    "showing {} of {} entries: type part of a name below to narrow them",
                    shown_entries.len(),
                    self.entries.len()
                ));
            }
            let row_height = ui.spacing().interact_size.y;
            let scroll = egui::ScrollArea::vertical().max_height(260.0).auto_shrink([false, true]);
            scroll.show_rows(ui, row_height, shown_entries.len().max(1), |ui, rows| {
                if self.entries.is_empty() {
                    ui.weak("(no matching files here)");
                }
                let mut select = None;
                for entry in rows.filter_map(|k| shown_entries.get(k)).map(|&k| &self.entries[k]) {
                    let label = if entry.is_dir { format!("{}/", entry.name) } else { entry.name.clone() };
                    let selected = !entry.is_dir && self.name == entry.name;
                    let row = ui.selectable_label(selected, label);
                    if row.double_clicked() || (entry.is_dir && row.clicked()) {
                        enter = Some(entry.clone());
                    } else if row.clicked() {
                        select = Some(entry.name.clone());
                    }
                }
                if let Some(name) = select {
                    self.name = name;
                }
            });
        });
        match enter {
            Some(Entry { name, is_dir: true }) => {
                let dir = self.dir.join(name);
                self.go_to(&dir);
            }
            Some(Entry { name, is_dir: false }) => {
                self.name = name;
                *outcome = self.confirm();
            }
            None => {}
        }
    }

    /// The entries the listing shows: all of them, or, past [`MAX_SHOWN`],
    /// the first that contain what the name field holds.
    fn shown_entries(&self) -> Vec<usize> {
        if self.entries.len() <= MAX_SHOWN {
            return (0..self.entries.len()).collect();
        }
        let typed = self.name.trim().to_lowercase();
        let matching = |k: &usize| self.entries[*k].name.to_lowercase().contains(&typed);
        (0..self.entries.len()).filter(matching).take(MAX_SHOWN).collect()
    }

    /// The file name field; when saving it has the keyboard from the start,
    /// with the name before the extension selected (typing replaces it).
    fn name_row(&mut self, ui: &mut egui::Ui, first_frame: bool) {
        ui.horizontal(|ui| {
            ui.label("File name:");
            let output = egui::TextEdit::singleline(&mut self.name).desired_width(f32::INFINITY).show(ui);
            let field = output.response.response.clone().accessible_name("File name");
            if self.kind.saves() && first_frame {
                field.request_focus();
                let stem = Path::new(&self.name).file_stem().map_or(0, |s| s.to_string_lossy().chars().count());
                let mut state = output.state;
                let range = egui::text::CCursorRange::two(egui::text::CCursor::new(0), egui::text::CCursor::new(stem));
                state.cursor.set_char_range(Some(range));
                state.store(ui.ctx(), field.id);
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("phongmix-dialog-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        for file in ["b.ron", "A.ron", "mask.png", "notes.txt", ".hidden.ron"] {
            std::fs::write(dir.join(file), "").unwrap();
        }
        dir
    }

    #[test]
    fn the_listing_shows_folders_then_matching_files() {
        let dir = folder("list");
        let dialog = FileDialog::new(DialogKind::Open, &dir, "", Vec::new());
        assert_eq!(dialog.listed(), ["sub/", "A.ron", "b.ron"]);
        let images = FileDialog::new(DialogKind::ImportMask, &dir, "", Vec::new());
        assert_eq!(images.listed(), ["sub/", "mask.png"]);
        let mut all = FileDialog::new(DialogKind::Open, &dir, "", Vec::new());
        all.all_files = true;
        all.go_to(&dir);
        assert_eq!(all.listed(), ["sub/", "A.ron", "b.ron", "mask.png", "notes.txt"]);
    }

    #[test]
    fn saving_adds_the_extension_and_asks_before_replacing() {
        let dir = folder("save");
        let mut dialog = FileDialog::new(DialogKind::SaveAs, &dir, "new", Vec::new());
        assert_eq!(dialog.confirm(), Some(DialogOutcome::Picked(dir.join("new.ron"))));
        dialog.name = "b".to_owned();
        assert_eq!(dialog.confirm(), None, "b.ron exists: the dialog asks first");
        assert_eq!(dialog.confirm_overwrite, Some(dir.join("b.ron")));
        assert_eq!(dialog.confirm(), Some(DialogOutcome::Picked(dir.join("b.ron"))), "asked once, then replaced");
    }

    #[test]
    fn opening_needs_an_existing_file_and_enters_folders() {
        let dir = folder("open");
        let mut dialog = FileDialog::new(DialogKind::Open, &dir, "missing.ron", Vec::new());
        assert_eq!(dialog.confirm(), None);
        assert!(dialog.error.as_deref().is_some_and(|e| e.contains("does not exist")));
        dialog.name = "sub".to_owned();
        assert_eq!(dialog.confirm(), None);
        assert_eq!(dialog.folder(), std::fs::canonicalize(dir.join("sub")).unwrap());
        dialog.go_to(&dir);
        dialog.name = "A.ron".to_owned();
        assert_eq!(dialog.confirm(), Some(DialogOutcome::Picked(std::fs::canonicalize(&dir).unwrap().join("A.ron"))));
    }

    #[test]
    fn an_unreadable_folder_is_said_and_the_listing_stays() {
        let dir = folder("missing");
        let mut dialog = FileDialog::new(DialogKind::Open, &dir, "", Vec::new());
        dialog.go_to(&dir.join("no-such-folder"));
        assert!(dialog.error.as_deref().is_some_and(|e| e.contains("cannot list")));
        assert_eq!(dialog.listed().len(), 3);
    }
}
