//! The Accuracy window: runs the quality ladder on the current scene on a
//! worker thread (its own headless device), shows progress with a Cancel
//! button, plots FLIP error against frame time with the Pareto front, applies
//! a level on click, and overlays a level's FLIP map on the viewport.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError};

use eframe::egui;
use egui_plot::{Line, Plot, PlotPoint, Points};

use super::EditorApp;
use crate::accuracy::ladder::{self, Level, LevelResult};
use crate::gpu::OffscreenRenderer;
use crate::mask::BlendMask;
use crate::scene::Scene;

/// Image width the editor measures at (the height follows the viewport's
/// aspect, so the FLIP map overlays it; the CLI's `bench` takes any size).
const MEASURE_WIDTH: u32 = 256;

enum Message {
    Progress(usize, usize, String),
    Done(Result<Vec<LevelResult>, String>, Vec<String>),
}

/// A ladder run in progress.
struct Job {
    messages: Receiver<Message>,
    cancel: Arc<AtomicBool>,
    progress: (usize, usize, String),
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Drop for Job {
    /// Cancels the run and waits for its thread, so its device is gone
    /// before the process exits.
    fn drop(&mut self) {
        self.cancel.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// The Accuracy window's state.
#[derive(Default)]
pub struct AccuracyPanel {
    job: Option<Job>,
    results: Vec<LevelResult>,
    skipped: Vec<String>,
    error: Option<String>,
    /// The level whose FLIP map overlays the viewport.
    overlay: Option<usize>,
    overlay_texture: Option<(usize, egui::TextureHandle)>,
    size: (u32, u32),
}

fn spawn(ctx: egui::Context, scene: Scene, mask: BlendMask, size: (u32, u32)) -> Job {
    let (tx, rx) = std::sync::mpsc::channel();
    let cancel = Arc::new(AtomicBool::new(false));
    let stop = Arc::clone(&cancel);
    let thread = std::thread::spawn(move || {
        let result = OffscreenRenderer::new().map_err(|e| e.to_string()).map(|mut offscreen| {
            let (levels, skipped) = ladder::levels(&scene, offscreen.renderer.supports_f16());
            let mut progress = |done: usize, total: usize, name: &str| {
                let _ = tx.send(Message::Progress(done, total, name.to_owned()));
                ctx.request_repaint();
                !stop.load(Ordering::Relaxed)
            };
            let results = ladder::run(&mut offscreen, &scene, &mask, size, &levels, &mut progress);
            (results.map_err(|e| e.to_string()), skipped)
        });
        let message = match result {
            Ok((results, skipped)) => Message::Done(results, skipped),
            Err(e) => Message::Done(Err(e), Vec::new()),
        };
        let _ = tx.send(message);
        ctx.request_repaint();
    });
    Job { messages: rx, cancel, progress: (0, 1, "starting".into()), thread: Some(thread) }
}

impl AccuracyPanel {
    /// True while a ladder run is in progress.
    pub fn is_running(&self) -> bool {
        self.job.is_some()
    }

    /// The measured levels of the last run.
    pub fn results(&self) -> &[LevelResult] {
        &self.results
    }

    fn poll(&mut self) {
        let Some(job) = &mut self.job else { return };
        loop {
            match job.messages.try_recv() {
                Ok(Message::Progress(done, total, name)) => job.progress = (done, total, name),
                Ok(Message::Done(result, skipped)) => {
                    match result {
                        Ok(results) => (self.results, self.error) = (results, None),
                        Err(e) => self.error = Some(e),
                    }
                    self.skipped = skipped;
                    self.job = None;
                    self.overlay_texture = None;
                    return;
                }
                Err(TryRecvError::Empty) => return,
                Err(TryRecvError::Disconnected) => {
                    self.job = None;
                    return;
                }
            }
        }
    }

    /// The level whose FLIP map is shown over the viewport, if any.
    pub fn overlay_level(&self) -> Option<usize> {
        self.overlay
    }

    /// The overlay texture of the chosen level's FLIP map, if the overlay is on.
    pub fn overlay(&mut self, ctx: &egui::Context) -> Option<egui::TextureHandle> {
        let k = self.overlay?;
        let result = self.results.get(k)?;
        if self.overlay_texture.as_ref().is_none_or(|(i, _)| *i != k) {
            let (w, h) = result.flip_map.dimensions();
            let image = egui::ColorImage::from_rgb([w as usize, h as usize], result.flip_map.as_raw());
            self.overlay_texture = Some((k, ctx.load_texture("flip map", image, egui::TextureOptions::LINEAR)));
        }
        self.overlay_texture.as_ref().map(|(_, t)| t.clone())
    }
}

/// The scatter plot; returns the level the user clicked.
fn plot(ui: &mut egui::Ui, results: &[LevelResult]) -> Option<usize> {
    let front = ladder::pareto_front(results);
    let point = |r: &LevelResult| [r.time_ms.max(1e-3).log10(), f64::from(r.flip_mean)];
    let mut front_points: Vec<[f64; 2]> =
        results.iter().zip(&front).filter(|(_, on)| **on).map(|(r, _)| point(r)).collect();
    front_points.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let response = Plot::new("accuracy plot")
        .height(240.0)
        .x_axis_label("frame time, log10(ms)")
        .y_axis_label("FLIP mean")
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .show(ui, |plot_ui| {
            plot_ui.line(Line::new("Pareto front", front_points).color(egui::Color32::RED));
            for (r, on) in results.iter().zip(&front) {
                let color = if *on { egui::Color32::RED } else { egui::Color32::LIGHT_BLUE };
                plot_ui.points(Points::new(r.level.name.clone(), vec![point(r)]).radius(5.0).color(color).filled(true));
            }
        });
    let clicked = response.response.clicked();
    let pos = response.response.interact_pointer_pos()?;
    if !clicked {
        return None;
    }
    let distance = |r: &LevelResult| {
        let [x, y] = point(r);
        response.transform.position_from_point(&PlotPoint::new(x, y)).distance(pos)
    };
    let (k, d) = results.iter().enumerate().map(|(k, r)| (k, distance(r))).min_by(|a, b| a.1.total_cmp(&b.1))?;
    (d < 12.0).then_some(k)
}

impl EditorApp {
    /// Applies a ladder level's quality (and resolution) to the scene.
    pub fn apply_level(&mut self, level: &Level) {
        self.scene = Scene { camera: self.scene.camera, ..level.apply(&self.scene) };
    }

    /// Starts measuring the ladder on the current scene (unless a run is on).
    pub fn run_accuracy(&mut self, ctx: &egui::Context) {
        if self.accuracy.job.is_none() {
            let height = (MEASURE_WIDTH as f32 / self.viewport_aspect.max(0.1)).round().clamp(16.0, 1024.0) as u32;
            self.accuracy.size = (MEASURE_WIDTH, height);
            self.accuracy.job =
                Some(spawn(ctx.clone(), self.scene.clone(), (**self.document.mask()).clone(), self.accuracy.size));
        }
    }

    /// The accuracy panel (for tests: results and whether it runs).
    pub fn accuracy(&self) -> &AccuracyPanel {
        &self.accuracy
    }

    /// The Accuracy window (View → Accuracy ladder).
    pub(super) fn accuracy_window(&mut self, ctx: &egui::Context) {
        self.accuracy.poll();
        let mut open = self.session.show_accuracy;
        let mut apply = None;
        let window = egui::Window::new("Accuracy").open(&mut open).default_width(420.0);
        window.default_pos(egui::pos2(560.0, 40.0)).show(ctx, |ui| {
            ui.label(format!(
                "Each level changes one quality setting of this scene; error is FLIP against the f64 reference \
                 (exact surface, 4×4 samples), measured at {} pixels wide with the viewport's camera.",
                MEASURE_WIDTH
            ));
            match &self.accuracy.job {
                Some(job) => {
                    let (done, total, name) = &job.progress;
                    ui.add(
                        egui::ProgressBar::new(*done as f32 / (*total).max(1) as f32)
                            .text(format!("{name} ({done}/{total})")),
                    );
                    if ui.button("Cancel").clicked() {
                        job.cancel.store(true, Ordering::Relaxed);
                    }
                }
                None => {
                    if ui.button("Measure the quality ladder").clicked() {
                        self.run_accuracy(ctx);
                    }
                }
            }
            if let Some(e) = &self.accuracy.error {
                ui.colored_label(ui.visuals().error_fg_color, e);
            }
            for reason in &self.accuracy.skipped {
                ui.weak(format!("skipped: {reason}"));
            }
            if self.accuracy.results.is_empty() {
                return;
            }
            apply = plot(ui, &self.accuracy.results);
            let clock = match self.accuracy.results[0].clock {
                ladder::Clock::GpuTimestamps => "GPU timestamps",
                ladder::Clock::WallClock => "wall clock (submit + wait)",
            };
            ui.weak(format!(
                "Time: median of {} frames, {clock}. Red: the Pareto front. Click a point to apply it.",
                ladder::TIMED_FRAMES
            ));
            let mut overlay_on = self.accuracy.overlay.is_some();
            ui.checkbox(&mut overlay_on, "Show the FLIP error map over the viewport")
                .on_hover_text("Bright = large error. The map is of the camera at the time of the run.");
            egui::ScrollArea::vertical().max_height(220.0).show(ui, |ui| {
                egui::Grid::new("levels").striped(true).show(ui, |ui| {
                    for (k, r) in self.accuracy.results.iter().enumerate() {
                        let button = ui.button("Apply").accessible_name(format!("Apply {}", r.level.name));
                        if button.clicked() {
                            apply = Some(k);
                        }
                        ui.radio_value(&mut self.accuracy.overlay, Some(k), "map");
                        ui.label(&r.level.name);
                        ui.label(format!("FLIP {:.4}", r.flip_mean));
                        ui.label(format!("{:.2} ms", r.time_ms));
                        ui.end_row();
                    }
                });
            });
            if !overlay_on {
                self.accuracy.overlay = None;
            } else if self.accuracy.overlay.is_none() {
                self.accuracy.overlay = Some(0);
            }
        });
        self.session.show_accuracy = open;
        if let Some(level) = apply.and_then(|k| self.accuracy.results.get(k)).map(|r| r.level.clone()) {
            self.apply_level(&level);
        }
    }

    /// Draws the chosen FLIP map over the viewport, half transparent.
    pub(super) fn accuracy_overlay(&mut self, ui: &egui::Ui, rect: egui::Rect) {
        if let Some(texture) = self.accuracy.overlay(ui.ctx()) {
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            ui.painter().with_clip_rect(rect).image(texture.id(), rect, uv, egui::Color32::from_white_alpha(170));
        }
    }
}
