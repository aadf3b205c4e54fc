//! The preset browser: the built-in library (read-only, inside the binary),
//! the user's own presets (duplicate, rename, delete) and recent files, each
//! with a thumbnail rendered offscreen by the shared `Renderer` on a worker
//! thread at the screen's pixels per point, or read back from the
//! thumbnail cache when nothing it shows has changed.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, Sender};

use eframe::egui;

use crate::gpu::OffscreenRenderer;
use crate::preset::{self, LIBRARY, LoadedPreset, PresetError};
use crate::ui::files::thumbnail_cache::{self, ThumbnailCache};

/// Thumbnail size in points (rendered at the screen's pixels per point).
pub const THUMBNAIL_SIZE: (u32, u32) = (96, 72);

/// A preset the browser lists: built into the binary, or a file.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum PresetRef {
    /// A built-in preset, by name (read-only).
    BuiltIn(&'static str),
    /// A preset file.
    File(PathBuf),
}

impl PresetRef {
    /// Reads the preset (the built-in one from memory, a file from disk).
    pub fn load(&self) -> Result<LoadedPreset, PresetError> {
        match self {
            Self::BuiltIn(name) => match preset::LIBRARY.iter().find(|p| p.name == *name) {
                Some(built_in) => built_in.load(),
                None => Err(PresetError::NotFound { path: PathBuf::from(name), built_in: String::new() }),
            },
            Self::File(path) => preset::load(path),
        }
    }
}

/// What the user asked for in the browser.
#[derive(Clone, Debug, PartialEq)]
pub enum BrowserAction {
    /// Open this preset.
    Open(PresetRef),
    /// A file operation finished: say so (false) or report an error (true).
    Said(String, bool),
    /// A preset of the user's was deleted.
    Deleted(PathBuf),
    /// A preset file was renamed (the open document may follow it).
    Renamed(PathBuf, PathBuf),
}

enum Thumb {
    Pending,
    /// The thumbnail and the preset's description.
    Ready(egui::TextureHandle, String),
    Failed(String),
}

type Request = (PresetRef, (u32, u32));
type Rendered = (PresetRef, Result<Made, String>);

/// A thumbnail the worker made: its pixels, the preset's description, and
/// whether it was rendered (else read from the cache).
struct Made {
    image: image::RgbaImage,
    description: String,
    rendered: bool,
}

/// The thread that renders thumbnails, with its own headless device.
struct Worker {
    requests: Option<Sender<Request>>,
    results: Receiver<Rendered>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Drop for Worker {
    /// Ends the thread and waits for it, so its device is gone before the
    /// process exits (a GPU driver torn down under a live device can crash).
    fn drop(&mut self) {
        self.requests = None;
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// A rename or delete waiting for the user's answer.
enum Managing {
    Rename { path: PathBuf, name: String },
    Delete(PathBuf),
}

/// Thumbnails by preset, the worker that renders missing ones, and the
/// user's presets folder.
#[derive(Default)]
pub struct Thumbnails {
    thumbs: HashMap<PresetRef, Thumb>,
    worker: Option<Worker>,
    mine: Option<Vec<PathBuf>>,
    managing: Option<Managing>,
    pixels_per_point: f32,
    /// Thumbnails were asked for on the first frame, before the worker
    /// (and its own GPU device) may start.
    deferred: bool,
    /// Where rendered thumbnails are kept between sessions (none: not kept).
    cache: Option<ThumbnailCache>,
    /// Thumbnails rendered so far (not read from the cache).
    rendered: usize,
}

/// Makes one thumbnail: from the cache when it holds this content at this
/// size, else rendered (the device is started on the first render) and kept.
fn make_one(
    renderer: &mut Option<Result<OffscreenRenderer, String>>,
    cache: Option<&ThumbnailCache>,
    (preset, size): &Request,
) -> Result<Made, String> {
    let loaded = preset.load().map_err(|e| e.to_string())?;
    let key = cache.map(|_| thumbnail_cache::key(&loaded, *size));
    let description = loaded.scene.description.clone();
    if let Some(image) = cache.zip(key).and_then(|(cache, key)| cache.get(key, *size)) {
        return Ok(Made { image, description, rendered: false });
    }
    let renderer = renderer.get_or_insert_with(|| OffscreenRenderer::new().map_err(|e| e.to_string()));
    let renderer = renderer.as_mut().map_err(|e| e.clone())?;
    let image = renderer.render_rgba8(&loaded.scene, loaded.layers(), *size).map_err(|e| e.to_string())?;
    if let Some((cache, key)) = cache.zip(key) {
        cache.put(key, &image);
    }
    Ok(Made { image, description, rendered: true })
}

fn spawn_worker(ctx: egui::Context, cache: Option<ThumbnailCache>) -> Worker {
    let (request_tx, request_rx) = std::sync::mpsc::channel::<Request>();
    let (result_tx, result_rx) = std::sync::mpsc::channel();
    let thread = std::thread::spawn(move || {
        let mut renderer = None;
        for request in request_rx {
            let image = make_one(&mut renderer, cache.as_ref(), &request);
            if result_tx.send((request.0, image)).is_err() {
                break;
            }
            ctx.request_repaint();
        }
    });
    Worker { requests: Some(request_tx), results: result_rx, thread: Some(thread) }
}

/// The thumbnail's size in physical pixels at `pixels_per_point`.
pub fn thumbnail_pixels(pixels_per_point: f32) -> (u32, u32) {
    let scale = |points: u32| ((points as f32 * pixels_per_point).round() as u32).clamp(1, 4 * points);
    (scale(THUMBNAIL_SIZE.0), scale(THUMBNAIL_SIZE.1))
}

impl Thumbnails {
    /// Keeps rendered thumbnails in `cache` from now on (none: not kept);
    /// a worker of another cache ends and the thumbnails are made again.
    pub fn set_cache(&mut self, cache: Option<ThumbnailCache>) {
        if cache != self.cache {
            self.cache = cache;
            self.worker = None;
            self.thumbs.clear();
        }
    }

    /// Thumbnails rendered so far (those read from the cache not counted).
    pub fn rendered(&self) -> usize {
        self.rendered
    }

    /// Forgets the thumbnail of `path` (it was saved) so it is rendered again.
    pub fn invalidate(&mut self, path: &Path) {
        self.thumbs.remove(&PresetRef::File(path.to_owned()));
        self.mine = None;
    }

    /// True while a requested thumbnail has not arrived.
    pub fn pending(&self) -> bool {
        self.deferred || self.thumbs.values().any(|t| matches!(t, Thumb::Pending))
    }

    /// The description the browser shows for `preset`, once its thumbnail is in.
    pub fn description(&self, preset: &PresetRef) -> Option<&str> {
        match self.thumbs.get(preset) {
            Some(Thumb::Ready(_, description)) => Some(description),
            _ => None,
        }
    }

    /// The size in pixels of the thumbnail of `preset`, once rendered.
    pub fn texture_size(&self, preset: &PresetRef) -> Option<[usize; 2]> {
        match self.thumbs.get(preset) {
            Some(Thumb::Ready(texture, _)) => Some(texture.size()),
            _ => None,
        }
    }

    fn receive(&mut self, ctx: &egui::Context) {
        let ppp = ctx.pixels_per_point();
        if ppp != self.pixels_per_point {
            // A new screen scale: render every thumbnail again at its pixels.
            self.pixels_per_point = ppp;
            self.thumbs.clear();
        }
        let Some(worker) = &self.worker else { return };
        let wanted = thumbnail_pixels(ppp);
        for (preset, made) in worker.results.try_iter() {
            self.rendered += made.as_ref().is_ok_and(|m| m.rendered) as usize;
            let thumb = match made {
                // Rendered for an earlier screen scale: its new request is on the way.
                Ok(made) if made.image.dimensions() != wanted => continue,
                Ok(Made { image, description, .. }) => {
                    let size = [image.width() as usize, image.height() as usize];
                    let color = egui::ColorImage::from_rgba_unmultiplied(size, image.as_raw());
                    let name = format!("thumbnail {preset:?}");
                    Thumb::Ready(ctx.load_texture(name, color, egui::TextureOptions::LINEAR), description)
                }
                Err(e) => Thumb::Failed(e),
            };
            self.thumbs.insert(preset, thumb);
        }
    }

    /// The thumbnail of `preset` (rendered on the worker; a spinner until then).
    pub(in crate::ui) fn thumbnail(&mut self, ui: &mut egui::Ui, preset: &PresetRef) {
        // The worker starts its own device and compiles its pipelines: not
        // while the window's first frames (the panels, then the scene's
        // first image) are being made (2 cores share both).
        if self.worker.is_none() && ui.ctx().cumulative_frame_nr() <= crate::ui::viewport::SCENE_FIRST_FRAME {
            self.deferred = true;
            ui.ctx().request_repaint();
        } else if !self.thumbs.contains_key(preset) {
            self.deferred = false;
            let worker = self.worker.get_or_insert_with(|| spawn_worker(ui.ctx().clone(), self.cache.clone()));
            let request = (preset.clone(), thumbnail_pixels(self.pixels_per_point));
            if worker.requests.as_ref().is_some_and(|r| r.send(request).is_ok()) {
                self.thumbs.insert(preset.clone(), Thumb::Pending);
            }
        }
        let size = egui::vec2(THUMBNAIL_SIZE.0 as f32, THUMBNAIL_SIZE.1 as f32);
        match self.thumbs.get(preset) {
            Some(Thumb::Ready(texture, _)) => {
                ui.add(egui::Image::new(texture).fit_to_exact_size(size));
            }
            Some(Thumb::Failed(why)) => {
                ui.add_sized(size, egui::Label::new("no preview")).on_hover_text(why.as_str());
            }
            _ => {
                ui.add_sized(size, egui::Spinner::new());
            }
        }
    }

    /// One row: thumbnail, name (click opens) and, for the user's own files,
    /// a menu with Duplicate, Rename and Delete.
    fn row(&mut self, ui: &mut egui::Ui, preset: &PresetRef, name: &str, own: bool) -> Option<BrowserAction> {
        let mut action = None;
        ui.horizontal(|ui| {
            self.thumbnail(ui, preset);
            ui.vertical(|ui| {
                let hover = match preset {
                    PresetRef::BuiltIn(_) => {
                        "Built into phongmix (read-only): Save puts a copy in My presets".to_owned()
                    }
                    PresetRef::File(path) => path.display().to_string(),
                };
                let description = match self.thumbs.get(preset) {
                    Some(Thumb::Ready(_, description)) => description.clone(),
                    _ => String::new(),
                };
                let button = egui::Button::new(name).truncate();
                let tip = if description.is_empty() {
                    format!("{name}\n{hover}")
                } else {
                    format!("{name}: {description}\n{hover}")
                };
                if ui.add(button).on_hover_text(tip).clicked() {
                    action = Some(BrowserAction::Open(preset.clone()));
                }
                if !description.is_empty() {
                    ui.add(egui::Label::new(egui::RichText::new(&description).weak().small()).truncate());
                }
                if let (true, PresetRef::File(path)) = (own, preset) {
                    let more = ui.menu_button("More…", |ui| action = self.manage_menu(ui, path));
                    more.response.on_hover_text("Duplicate, rename or delete").accessible_name(format!("More: {name}"));
                }
            });
        });
        action
    }

    fn manage_menu(&mut self, ui: &mut egui::Ui, path: &Path) -> Option<BrowserAction> {
        if ui.button("Duplicate").clicked() {
            ui.close();
            self.mine = None;
            return Some(match preset::duplicate(path) {
                Ok(copy) => BrowserAction::Said(format!("Duplicated as {}", file_name(&copy)), false),
                Err(e) => BrowserAction::Said(e.to_string(), true),
            });
        }
        if ui.button("Rename…").clicked() {
            ui.close();
            let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            self.managing = Some(Managing::Rename { path: path.to_owned(), name });
        }
        if ui.button("Delete…").clicked() {
            ui.close();
            self.managing = Some(Managing::Delete(path.to_owned()));
        }
        None
    }

    /// The browser panel's content; returns what the user asked for.
    pub fn show(&mut self, ui: &mut egui::Ui, mine_dir: &Path, recent: &[PathBuf]) -> Option<BrowserAction> {
        self.receive(ui.ctx());
        let mine = self.mine.get_or_insert_with(|| preset::list(mine_dir)).clone();
        let mut action = None;
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.heading("Library").on_hover_text("Built into phongmix; read-only");
            for built_in in LIBRARY {
                action = self.row(ui, &PresetRef::BuiltIn(built_in.name), built_in.name, false).or(action.take());
            }
            ui.separator();
            ui.heading("My presets").on_hover_text(mine_dir.display().to_string());
            if mine.is_empty() {
                ui.label("Presets you save appear here.");
            }
            for path in &mine {
                action = self.row(ui, &PresetRef::File(path.clone()), &file_name(path), true).or(action.take());
            }
            if ui.small_button("Refresh").clicked() {
                self.mine = None;
                self.thumbs.clear();
            }
            ui.separator();
            ui.heading("Recent");
            if recent.is_empty() {
                ui.label("Presets you open or save appear here.");
            }
            for path in recent {
                action = self.row(ui, &PresetRef::File(path.clone()), &file_name(path), false).or(action.take());
            }
        });
        self.managing_modal(ui.ctx()).or(action)
    }

    /// The rename field or the delete confirmation, while one is open.
    fn managing_modal(&mut self, ctx: &egui::Context) -> Option<BrowserAction> {
        let managing = self.managing.as_mut()?;
        let (enter, escape) = ctx.input(|i| (i.key_pressed(egui::Key::Enter), i.key_pressed(egui::Key::Escape)));
        let mut confirmed = enter;
        let mut cancelled = escape;
        egui::Modal::new(egui::Id::unique("manage preset")).show(ctx, |ui| match managing {
            Managing::Rename { path, name } => {
                ui.heading(format!("Rename {}", file_name(path)));
                ui.text_edit_singleline(name).accessible_name("New name").request_focus();
                ui.horizontal(|ui| {
                    confirmed |= ui.button("Rename").clicked();
                    cancelled |= ui.button("Cancel").clicked();
                });
            }
            Managing::Delete(path) => {
                ui.heading(format!("Delete {}?", file_name(path)));
                ui.label("The preset and its mask are removed from My presets.");
                ui.horizontal(|ui| {
                    confirmed |= ui.button("Delete").clicked();
                    cancelled |= ui.button("Cancel").clicked();
                });
            }
        });
        if cancelled {
            self.managing = None;
            return None;
        }
        if !confirmed {
            return None;
        }
        self.mine = None;
        let result = match self.managing.take()? {
            Managing::Rename { path, name } => preset::rename(&path, &name).map(|new| {
                self.thumbs.remove(&PresetRef::File(path.clone()));
                BrowserAction::Renamed(path, new)
            }),
            Managing::Delete(path) => preset::delete(&path).map(|()| BrowserAction::Deleted(path)),
        };
        Some(result.unwrap_or_else(|e| BrowserAction::Said(e.to_string(), true)))
    }
}

fn file_name(path: &Path) -> String {
    path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
}
