//! File → Export image…: the scene as the viewport shows it (camera
//! included), rendered by the same function as `phongmix render` at a chosen
//! size and supersampling, on a worker thread, written atomically.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, TryRecvError};

use eframe::egui;

use crate::fsio::{Writer, shown};
use crate::gpu::{ImageKind, MAX_SUPERSAMPLE, OffscreenRenderer, render_image};
use crate::mask::BlendLayers;
use crate::scene::Scene;
use crate::ui::messages::Messages;
use crate::ui::work::Work;

/// What an export renders.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ExportSettings {
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// Samples per pixel along each axis.
    pub supersample: u32,
}

impl Default for ExportSettings {
    fn default() -> Self {
        Self { size: (1920, 1080), supersample: 2 }
    }
}

/// The Export image window and the export in progress.
#[derive(Default)]
pub struct ImageExport {
    /// The settings the next export uses.
    pub settings: ExportSettings,
    open: bool,
    job: Option<Receiver<Result<String, String>>>,
}

/// Renders, encodes and writes one image; the message to show when done.
fn export(scene: &Scene, layers: BlendLayers<'_>, path: &Path, settings: ExportSettings) -> Result<String, String> {
    let kind = ImageKind::of(path).ok_or_else(|| format!("`{}`: export as .png, .jpg or .jpeg", shown(path)))?;
    let mut offscreen = OffscreenRenderer::new().map_err(|e| e.to_string())?;
    let image =
        render_image(&mut offscreen, scene, layers, settings.size, settings.supersample).map_err(|e| e.to_string())?;
    let bytes = kind.encode(&image).map_err(|e| format!("`{}`: {e}", shown(path)))?;
    Writer::default().write(path, &bytes).map_err(|e| e.to_string())?;
    let (w, h) = settings.size;
    let spp = settings.supersample * settings.supersample;
    Ok(format!("Exported {} ({w}×{h}, {spp} samples per pixel)", shown(path)))
}

/// Bakes and writes the material; the message to show when done.
fn export_material(
    scene: &Scene,
    layers: BlendLayers<'_>,
    destination: &crate::export::Destination,
) -> Result<String, String> {
    use crate::export::Destination;
    let summary =
        crate::export::export(scene, layers, crate::export::BakeSize::Auto, destination).map_err(|e| e.to_string())?;
    let (w, h) = summary.size;
    Ok(match (destination, summary.fit) {
        (Destination::Glb(path), Some(fit)) => {
            format!("Exported {} ({w}×{h} texels; FLIP {:.3} from the Phong views)", shown(path), fit.fitted_flip)
        }
        (Destination::Glb(path) | Destination::Maps(path), _) => {
            format!("Exported the material maps into {} ({w}×{h} texels)", shown(path))
        }
    })
}

impl ImageExport {
    /// Starts exporting the view of `work` to `path` (PNG unless the name
    /// says JPEG) on a worker thread; the status bar says when it is written.
    pub(in crate::ui) fn start(&mut self, path: &Path, work: &Work) {
        let path: PathBuf = if ImageKind::of(path).is_some() { path.to_owned() } else { path.with_extension("png") };
        // The bundle, not its pixels: a stroke meanwhile copies the layer it paints.
        let (scene, textures, settings) = (work.scene.clone(), work.document.textures().clone(), self.settings);
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let _ = tx.send(export(&scene, textures.layers(), &path, settings));
        });
        self.job = Some(rx);
    }

    /// Starts exporting the material of `work` to `destination` on a worker thread.
    pub(in crate::ui) fn start_material(&mut self, destination: crate::export::Destination, work: &Work) {
        let (scene, textures) = (work.scene.clone(), work.document.textures().clone());
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let _ = tx.send(export_material(&scene, textures.layers(), &destination));
        });
        self.job = Some(rx);
    }

    /// True while an image export is in progress.
    pub(in crate::ui) fn is_pending(&self) -> bool {
        self.job.is_some()
    }

    /// Opens the Export image window, 1920 pixels wide at the viewport's `aspect`.
    pub(in crate::ui) fn open_for(&mut self, aspect: f32) {
        let height = (1920.0 / aspect.max(0.05)).round().clamp(16.0, 8192.0) as u32;
        self.settings.size = (1920, height);
        self.open = true;
    }

    /// The Export image window, and the result of an export once it is in
    /// (said at `now`); true when the user asked for the file to export to.
    pub(in crate::ui) fn window(&mut self, ctx: &egui::Context, say: &mut Messages, now: f64) -> bool {
        self.poll(ctx, say, now);
        if !self.open {
            return false;
        }
        let mut open = true;
        let mut start = false;
        egui::Window::new("Export image").open(&mut open).collapsible(false).resizable(false).show(ctx, |ui| {
            let s = &mut self.settings;
            ui.label("The view as the viewport shows it, rendered like `phongmix render`.");
            egui::Grid::new("export settings").num_columns(2).show(ui, |ui| {
                ui.label("Width");
                ui.add(egui::DragValue::new(&mut s.size.0).range(16..=8192).update_while_editing(false))
                    .accessible_name("Export width");
                ui.end_row();
                ui.label("Height");
                ui.add(egui::DragValue::new(&mut s.size.1).range(16..=8192).update_while_editing(false))
                    .accessible_name("Export height");
                ui.end_row();
                ui.label("Samples per pixel")
                    .on_hover_text("Rendered at k× the size and averaged down: smoother edges");
                ui.horizontal(|ui| {
                    for k in [1, 2, 4].into_iter().filter(|k| *k <= MAX_SUPERSAMPLE) {
                        ui.radio_value(&mut s.supersample, k, format!("{}", k * k));
                    }
                });
                ui.end_row();
            });
            if self.job.is_some() {
                ui.horizontal(|ui| {
                    ui.spinner();
                    ui.label("Exporting…");
                });
            } else {
                start = ui.button("Export…").clicked();
            }
        });
        self.open = open;
        start
    }

    fn poll(&mut self, ctx: &egui::Context, say: &mut Messages, now: f64) {
        let Some(job) = &self.job else { return };
        let result = match job.try_recv() {
            Ok(result) => result,
            Err(TryRecvError::Empty) => {
                ctx.request_repaint_after(std::time::Duration::from_millis(50));
                return;
            }
            Err(TryRecvError::Disconnected) => Err("the export stopped unexpectedly".to_owned()),
        };
        self.job = None;
        match result {
            Ok(message) => say.notify(now, message),
            Err(e) => {
                say.error(e);
            }
        }
    }
}
