//! Files are read off the UI thread: a preset to open or an image to use as
//! the mask loads on a worker while the window keeps drawing, with a spinner
//! and Cancel. Whatever the file is, the editor cannot freeze on it (the
//! guarded read refuses FIFOs and devices and caps sizes anyway).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, TryRecvError};

use eframe::egui;

use crate::cancel::Cancel;
use crate::fsio::shown;
use crate::geometry::StoredModel;
use crate::mask::{BlendMask, ImportChannel, MaskError, NormalMap, PaintLayer};
use crate::model::ModelError;
use crate::preset::{self, LoadedPreset, PresetError};
use crate::ui::files::FileDesk;
use crate::ui::files::kinds::Banner;
use crate::ui::painting::PaintTarget;

/// What a worker read.
enum Loaded {
    Preset(Box<Result<LoadedPreset, PresetError>>),
    Mask(Result<BlendMask, MaskError>),
    Paint(Result<PaintLayer, MaskError>),
    Model(Result<Arc<StoredModel>, ModelError>),
    NormalMap(usize, Result<NormalMap, MaskError>),
}

/// A file being read on a worker thread. Dropping it (Cancel, another
/// file opened instead, the editor closing) asks the worker to stop: an
/// import stops within a fraction of a second instead of finishing
/// minutes of work nobody waits for.
pub struct Loading {
    path: PathBuf,
    answer: Receiver<Loaded>,
    cancel: Cancel,
}

impl Loading {
    fn spawn(ctx: &egui::Context, path: &Path, read: impl FnOnce(&Path) -> Loaded + Send + 'static) -> Self {
        let (tx, rx) = std::sync::mpsc::channel();
        let (ctx, owned, cancel) = (ctx.clone(), path.to_owned(), Cancel::new());
        let request = cancel.clone();
        std::thread::spawn(move || {
            let loaded = crate::cancel::scope(&request, || read(&owned));
            // The receiver is gone when the user cancelled: nothing to do.
            let _ = tx.send(loaded);
            ctx.request_repaint();
        });
        Self { path: path.to_owned(), answer: rx, cancel }
    }
}

impl Drop for Loading {
    fn drop(&mut self) {
        self.cancel.cancel();
    }
}

impl FileDesk<'_> {
    /// Starts reading the preset at `path` in the background; it replaces the
    /// document when it has loaded (the current one stays until then, and if
    /// loading fails).
    pub fn start_open(&mut self, ctx: &egui::Context, path: &Path) {
        let path = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned());
        self.flow.loading = Some(Loading::spawn(ctx, &path, |p| Loaded::Preset(Box::new(preset::load(p)))));
    }

    /// Starts reading the image at `path` into the target layer: the new
    /// mask (β from `channel`), or the new paint layer (grey and alpha).
    pub fn start_import_mask(&mut self, ctx: &egui::Context, path: &Path, channel: ImportChannel) {
        let loading = match self.tool.target {
            PaintTarget::Pattern => {
                Loading::spawn(ctx, path, move |p| Loaded::Mask(BlendMask::load_channel(p, channel)))
            }
            PaintTarget::Surface => Loading::spawn(ctx, path, |p| Loaded::Paint(PaintLayer::load(p))),
        };
        self.flow.loading = Some(loading);
    }

    /// Starts importing the model at `path` in the background (reading,
    /// checking, deriving what it lacks); the current scene stays until the
    /// model is ready, then the model replaces the shape as one undo step.
    pub fn start_import_model(&mut self, ctx: &egui::Context, path: &Path) {
        self.flow.loading = Some(Loading::spawn(ctx, path, |p| Loaded::Model(crate::geometry::import_model(p))));
    }

    /// Starts reading the normal map at `path` for material `material`; it
    /// becomes that material's map as one undo step once read.
    pub fn start_import_normal_map(&mut self, ctx: &egui::Context, path: &Path, material: usize) {
        let loading = Loading::spawn(ctx, path, move |p| Loaded::NormalMap(material, NormalMap::load(p)));
        self.flow.loading = Some(loading);
    }

    /// Gives material `material` the normal map `map`, as one undo step.
    pub fn use_normal_map(&mut self, material: usize, map: NormalMap) {
        self.work.settle();
        let Some(target) = self.work.scene.materials.get_mut(material) else { return };
        let message = format!("Normal map {} ({}×{}) on material {material}", map.name(), map.width(), map.height());
        target.normal_map.image = crate::scene::NormalMapRef::new(Arc::new(map));
        self.work.document.edit_apart(&self.work.scene, self.work.now);
        self.say.notify(self.work.now, message);
    }

    /// Applies what a worker read, once it has.
    pub(in crate::ui) fn poll_loading(&mut self) {
        let Some(loading) = &self.flow.loading else { return };
        let loaded = match loading.answer.try_recv() {
            Ok(loaded) => loaded,
            Err(TryRecvError::Empty) => return,
            Err(TryRecvError::Disconnected) => {
                let message = format!("reading `{}` stopped unexpectedly", shown(&loading.path));
                self.flow.loading = None;
                self.say.error(message);
                return;
            }
        };
        let path = loading.path.clone();
        self.flow.loading = None;
        match loaded {
            Loaded::Preset(result) => {
                self.apply_loaded(&path, *result);
            }
            Loaded::Mask(Ok(mask)) => self.painting().replace_mask(mask),
            Loaded::Model(Ok(model)) => self.use_model(model),
            Loaded::Model(Err(e)) => {
                self.say.error(e);
            }
            Loaded::Paint(Ok(layer)) => self.painting().replace_paint(layer),
            Loaded::NormalMap(material, Ok(map)) => self.use_normal_map(material, map),
            Loaded::Mask(Err(e)) | Loaded::Paint(Err(e)) | Loaded::NormalMap(_, Err(e)) => {
                self.say.error(e);
            }
        }
    }

    /// Shades `model`: the shape becomes the model (the previous shape's
    /// parameters kept for switching back), framed, as one undo step.
    pub fn use_model(&mut self, model: Arc<StoredModel>) {
        self.work.settle();
        let shape = crate::scene::ModelShape::of(&model);
        self.work.scene.shape_memory.keep(&self.work.scene.shape);
        self.work.scene.shape = crate::scene::Shape::Model(shape.clone());
        self.work.scene.shape_memory.model = Some(shape);
        self.work.frame_shape();
        self.work.document.edit_apart(&self.work.scene, self.work.now);
        let data = &model.data;
        self.say.notify(self.work.now, format!("Imported {}: {} triangles", data.name, data.triangle_count()));
        if let Some(message) = data.report.banner() {
            self.say.warn(format!("{}: {message}", data.name));
        }
    }

    /// Makes a loaded preset the document, or reports why it could not load.
    pub(in crate::ui) fn apply_loaded(&mut self, path: &Path, result: Result<LoadedPreset, PresetError>) -> bool {
        match result {
            Ok(loaded) => {
                let problems: Vec<String> = loaded.problems().map(|p| format!("{}:{p}", shown(path))).collect();
                self.say.banner =
                    (!problems.is_empty()).then(|| Banner { message: problems.join("\n"), is_error: false });
                if problems.is_empty() {
                    preset::tidy_folder(path, &loaded.files());
                }
                self.replace_document(loaded.scene, loaded.mask, loaded.paint, Some(path.to_owned()));
                self.session.remember(path);
                true
            }
            Err(e) => self.say.error(e),
        }
    }

    /// Makes a recovery copy the document: unsaved, titled after the file it is a copy of.
    pub(in crate::ui) fn restore(&mut self, loaded: LoadedPreset, meta: crate::preset::recovery::RecoveryMeta) {
        self.replace_document(loaded.scene, loaded.mask, loaded.paint, meta.document);
        self.work.document.mark_unsaved();
        self.say.notify(self.work.now, format!("Restored {} from its recovery copy (not saved yet)", meta.title));
    }

    /// The "Loading…" window with a spinner and Cancel while a file is read.
    pub(in crate::ui) fn loading_window(&mut self, ctx: &egui::Context) {
        let Some(loading) = &self.flow.loading else { return };
        let mut cancel = false;
        egui::Window::new("Loading")
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    ui.spinner();
                    let what = match crate::model::ModelFormat::of(&loading.path) {
                        Some(_) => "Importing (reading, checking, deriving normals and tangents)",
                        None => "Reading",
                    };
                    ui.label(format!("{what} {}…", shown(&loading.path)));
                });
                cancel = ui.button("Cancel").clicked();
            });
        if cancel {
            self.flow.loading = None;
        }
    }
}
