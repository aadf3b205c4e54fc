//! Where the file dialogs come from: the native one (rfd, on a worker
//! thread so the UI keeps drawing) where it can open, else the built-in
//! [`FileDialog`]. A dialog always opens: when the native one answers
//! "nothing" faster than a person could cancel, or no desktop portal is
//! reachable, the built-in one opens instead and stays the choice for the
//! session, and a line on stderr says why.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, TryRecvError};
use std::time::{Duration, Instant};

use eframe::egui;

use crate::preset;
use crate::ui::files::FileDesk;
use crate::ui::files::file_dialog::{DialogOutcome, FileDialog};
use crate::ui::files::kinds::DialogKind;
use crate::ui::painting::PaintTarget;

/// A native dialog that answers "cancelled" sooner than this never opened.
const NATIVE_FAILS_WITHIN: Duration = Duration::from_millis(400);

/// A native dialog running on its own thread.
pub struct NativeDialog {
    kind: DialogKind,
    started: Instant,
    answer: Receiver<Option<PathBuf>>,
}

/// Which dialogs the editor uses.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum DialogSource {
    /// The native dialog first, the built-in one if it cannot open.
    #[default]
    NativeFirst,
    /// The built-in dialog only, and why.
    BuiltIn(String),
}

/// Runs a native dialog of `kind` starting in `dir` (suggesting `name` when
/// saving) and waits for its answer: None when cancelled or when it could not open.
pub type NativeDialogFn = fn(DialogKind, PathBuf, String) -> Option<PathBuf>;

/// The native dialog through rfd (the XDG desktop portal on Linux).
pub fn rfd_dialog(kind: DialogKind, dir: PathBuf, name: String) -> Option<PathBuf> {
    let dialog = rfd::AsyncFileDialog::new().set_directory(dir).set_title(kind.title());
    let dialog = dialog.add_filter(kind.title(), kind.extensions());
    let picked = pollster::block_on(async {
        if kind.saves() { dialog.set_file_name(name).save_file().await } else { dialog.pick_file().await }
    });
    picked.map(|h| h.path().to_owned())
}

/// Why the native dialog cannot open here, if that is known beforehand:
/// on Linux and the BSDs it needs a D-Bus session bus (for the desktop portal).
pub fn native_unavailable() -> Option<String> {
    if std::env::var_os("PHONGMIX_FILE_DIALOG").is_some_and(|v| v == "builtin") {
        return Some("PHONGMIX_FILE_DIALOG=builtin".to_owned());
    }
    if !cfg!(any(target_os = "linux", target_os = "freebsd", target_os = "openbsd", target_os = "netbsd")) {
        return None;
    }
    let bus_named = std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some_and(|v| !v.is_empty());
    let bus_socket = std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|dir| Path::new(&dir).join("bus").exists());
    (!bus_named && !bus_socket).then(|| "no D-Bus session bus, so no desktop portal".to_owned())
}

impl FileDesk<'_> {
    /// Opens the file dialog of `kind` (unless one is open already).
    pub(in crate::ui) fn spawn_dialog(&mut self, ctx: &egui::Context, kind: DialogKind) {
        if self.flow.dialog.is_some() || self.flow.built_in_dialog.is_some() {
            return;
        }
        let (dir, name) = self.dialog_start(kind);
        if let DialogSource::BuiltIn(_) = self.flow.dialog_source {
            self.open_built_in(kind, &dir, &name);
            return;
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let (ctx, native) = (ctx.clone(), self.flow.native_dialog);
        std::thread::spawn(move || {
            let _ = tx.send(native(kind, dir, name));
            ctx.request_repaint();
        });
        self.flow.dialog = Some(NativeDialog { kind, started: Instant::now(), answer: rx });
    }

    /// Where a dialog of `kind` starts and the file name it suggests.
    fn dialog_start(&self, kind: DialogKind) -> (PathBuf, String) {
        let dir = match self.work.document.path().and_then(Path::parent) {
            Some(dir) => dir.to_owned(),
            None => {
                let _ = std::fs::create_dir_all(&self.flow.presets_dir);
                self.flow.presets_dir.clone()
            }
        };
        let stem = self
            .work
            .document
            .path()
            .and_then(Path::file_stem)
            .map(|s| s.to_string_lossy().into_owned())
            .or_else(|| self.work.document.built_in().map(str::to_owned))
            .unwrap_or_else(|| "untitled".to_owned());
        let name = match kind {
            DialogKind::SaveAs => format!("{stem}.{}", preset::EXTENSION),
            DialogKind::ExportMask if self.tool.target == PaintTarget::Surface => format!("{stem}-paint.png"),
            DialogKind::ExportMask => format!("{stem}-mask.png"),
            DialogKind::ExportImage => format!("{stem}.png"),
            DialogKind::ExportMaterial => format!("{stem}.glb"),
            DialogKind::ExportMaterialMaps => crate::export::maps::SIDECAR.to_owned(),
            DialogKind::Open | DialogKind::ImportMask | DialogKind::ImportModel | DialogKind::ImportNormalMap(_) => {
                String::new()
            }
        };
        (dir, name)
    }

    fn open_built_in(&mut self, kind: DialogKind, dir: &Path, name: &str) {
        let mut recent = vec![self.flow.presets_dir.clone()];
        recent.extend(self.session.recent_folders.iter().cloned());
        recent.dedup();
        self.flow.built_in_dialog = Some(FileDialog::new(kind, dir, name, recent));
    }

    /// Acts on a native dialog's answer once its thread has one; opens the
    /// built-in dialog when the native one could not open.
    pub(in crate::ui) fn poll_dialog(&mut self, ctx: &egui::Context) {
        let Some(dialog) = &self.flow.dialog else { return };
        let picked = match dialog.answer.try_recv() {
            Ok(picked) => picked,
            Err(TryRecvError::Empty) => return,
            Err(TryRecvError::Disconnected) => None,
        };
        let (kind, quick) = (dialog.kind, dialog.started.elapsed() < NATIVE_FAILS_WITHIN);
        self.flow.dialog = None;
        match picked {
            Some(path) => self.on_picked(ctx, kind, path),
            None if quick => {
                self.flow.use_built_in_dialogs("the native file dialog did not open");
                let (dir, name) = self.dialog_start(kind);
                self.open_built_in(kind, &dir, &name);
            }
            None => self.flow.after_save = None,
        }
    }

    /// Draws the built-in dialog while it is open and acts on its answer.
    pub(in crate::ui) fn built_in_dialog_window(&mut self, ctx: &egui::Context) {
        let Some(dialog) = &mut self.flow.built_in_dialog else { return };
        let kind = dialog.kind();
        match dialog.show(ctx) {
            None => {}
            Some(DialogOutcome::Cancelled) => {
                self.flow.built_in_dialog = None;
                self.flow.after_save = None;
            }
            Some(DialogOutcome::Picked(path)) => {
                self.flow.built_in_dialog = None;
                self.on_picked(ctx, kind, path);
            }
        }
    }

    /// Does what the dialog of `kind` was for, with the file the user chose.
    fn on_picked(&mut self, ctx: &egui::Context, kind: DialogKind, path: PathBuf) {
        if let Some(dir) = path.parent() {
            self.session.remember_folder(dir);
        }
        match kind {
            DialogKind::Open => self.start_open(ctx, &path),
            DialogKind::SaveAs => {
                let path = if path.extension().is_some() { path } else { path.with_extension(preset::EXTENSION) };
                if self.save_to(&path)
                    && let Some(next) = self.flow.after_save.take()
                {
                    self.perform(ctx, next);
                }
            }
            DialogKind::ImportMask => self.start_import_mask(ctx, &path, self.tool.import_channel),
            DialogKind::ExportMask => {
                let path = if path.extension().is_some() { path } else { path.with_extension("png") };
                self.painting().export_layer(&path);
            }
            DialogKind::ExportImage => self.export.start(&path, self.work),
            DialogKind::ExportMaterial => {
                let path = if path.extension().is_some() { path } else { path.with_extension("glb") };
                self.export.start_material(crate::export::Destination::Glb(path), self.work);
            }
            DialogKind::ExportMaterialMaps => {
                let folder = path.parent().map_or_else(|| PathBuf::from("."), Path::to_owned);
                self.export.start_material(crate::export::Destination::Maps(folder), self.work);
            }
            DialogKind::ImportModel => self.start_import_model(ctx, &path),
            DialogKind::ImportNormalMap(material) => self.start_import_normal_map(ctx, &path, material),
        }
    }
}

impl crate::ui::files::FileFlow {
    /// Chooses the built-in dialogs for the rest of the session, saying why.
    pub(in crate::ui) fn use_built_in_dialogs(&mut self, why: &str) {
        eprintln!("phongmix: using the built-in file dialog ({why})");
        self.dialog_source = DialogSource::BuiltIn(why.to_owned());
    }

    /// The folder the built-in dialog shows and the names it lists (folders
    /// end in `/`), while it is open.
    pub(in crate::ui) fn built_in_dialog_listing(&self) -> Option<(PathBuf, Vec<String>)> {
        self.built_in_dialog.as_ref().map(|d| (d.folder().to_owned(), d.listed()))
    }

    /// The built-in dialog's kind while it is open.
    pub(in crate::ui) fn built_in_dialog(&self) -> Option<DialogKind> {
        self.built_in_dialog.as_ref().map(FileDialog::kind)
    }
}
