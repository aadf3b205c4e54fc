//! The preset browser: the shipped library and recent files, each with a
//! thumbnail rendered offscreen by the shared `Renderer` on a worker thread.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, Sender};

use eframe::egui;

use crate::gpu::OffscreenRenderer;
use crate::preset;

/// Thumbnail size in pixels.
pub const THUMBNAIL_SIZE: (u32, u32) = (96, 72);

enum Thumb {
    Pending,
    Ready(egui::TextureHandle),
    Failed(String),
}

type Rendered = (PathBuf, Result<image::RgbaImage, String>);

/// The thread that renders thumbnails, with its own headless device.
struct Worker {
    requests: Option<Sender<PathBuf>>,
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

/// Thumbnails by preset path, and the worker that renders missing ones.
#[derive(Default)]
pub struct Thumbnails {
    thumbs: HashMap<PathBuf, Thumb>,
    worker: Option<Worker>,
    library: Option<Vec<PathBuf>>,
}

fn render_one(renderer: &mut Result<OffscreenRenderer, String>, path: &Path) -> Result<image::RgbaImage, String> {
    let renderer = renderer.as_mut().map_err(|e| e.clone())?;
    let loaded = preset::load(path).map_err(|e| e.to_string())?;
    renderer.render_rgba8(&loaded.scene, &loaded.mask, THUMBNAIL_SIZE).map_err(|e| e.to_string())
}

fn spawn_worker(ctx: egui::Context) -> Worker {
    let (request_tx, request_rx) = std::sync::mpsc::channel::<PathBuf>();
    let (result_tx, result_rx) = std::sync::mpsc::channel();
    let thread = std::thread::spawn(move || {
        let mut renderer = OffscreenRenderer::new().map_err(|e| e.to_string());
        for path in request_rx {
            let image = render_one(&mut renderer, &path);
            if result_tx.send((path, image)).is_err() {
                break;
            }
            ctx.request_repaint();
        }
    });
    Worker { requests: Some(request_tx), results: result_rx, thread: Some(thread) }
}

impl Thumbnails {
    /// Forgets the thumbnail of `path` (it was saved) so it is rendered again.
    pub fn invalidate(&mut self, path: &Path) {
        self.thumbs.remove(path);
        self.library = None;
    }

    /// True while a requested thumbnail has not arrived.
    pub fn pending(&self) -> bool {
        self.thumbs.values().any(|t| matches!(t, Thumb::Pending))
    }

    fn receive(&mut self, ctx: &egui::Context) {
        let Some(worker) = &self.worker else { return };
        for (path, image) in worker.results.try_iter() {
            let thumb = match image {
                Ok(image) => {
                    let size = [image.width() as usize, image.height() as usize];
                    let color = egui::ColorImage::from_rgba_unmultiplied(size, image.as_raw());
                    let name = format!("thumbnail {}", path.display());
                    Thumb::Ready(ctx.load_texture(name, color, egui::TextureOptions::LINEAR))
                }
                Err(e) => Thumb::Failed(e),
            };
            self.thumbs.insert(path, thumb);
        }
    }

    fn thumbnail(&mut self, ui: &mut egui::Ui, path: &Path) {
        if !self.thumbs.contains_key(path) {
            let worker = self.worker.get_or_insert_with(|| spawn_worker(ui.ctx().clone()));
            if worker.requests.as_ref().is_some_and(|r| r.send(path.to_owned()).is_ok()) {
                self.thumbs.insert(path.to_owned(), Thumb::Pending);
            }
        }
        let size = egui::vec2(THUMBNAIL_SIZE.0 as f32, THUMBNAIL_SIZE.1 as f32);
        match self.thumbs.get(path) {
            Some(Thumb::Ready(texture)) => {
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

    /// One clickable row per preset; returns the one the user picked.
    fn list(&mut self, ui: &mut egui::Ui, paths: &[PathBuf]) -> Option<PathBuf> {
        let mut picked = None;
        for path in paths {
            ui.horizontal(|ui| {
                self.thumbnail(ui, path);
                let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
                let response = ui.button(name).on_hover_text(path.display().to_string());
                if response.clicked() {
                    picked = Some(path.clone());
                }
            });
        }
        picked
    }

    /// The browser panel's content; returns a preset to open.
    pub fn show(&mut self, ui: &mut egui::Ui, recent: &[PathBuf]) -> Option<PathBuf> {
        self.receive(ui.ctx());
        let library = self.library.get_or_insert_with(|| preset::list(&preset::library_dir())).clone();
        let mut picked = None;
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.heading("Library");
            if ui.small_button("Refresh").clicked() {
                self.library = None;
                self.thumbs.clear();
            }
            picked = self.list(ui, &library);
            ui.separator();
            ui.heading("Recent");
            if recent.is_empty() {
                ui.label("Presets you open or save appear here.");
            }
            picked = self.list(ui, recent).or(picked.take());
        });
        picked
    }
}
