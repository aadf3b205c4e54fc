//! The Accuracy window: runs the quality ladder on the current scene on a
//! worker thread (its own headless device), shows progress with a Cancel
//! button, plots FLIP error against frame time with the Pareto front, applies
//! a level on click, and overlays a level's FLIP map on the viewport.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError};
use std::sync::{Arc, Mutex};

use eframe::egui;

use crate::accuracy::ladder::{self, Level, LevelResult};
use crate::accuracy::search::{self, Goal};
use crate::accuracy::{ImageError, ReferenceMemo};
use crate::gpu::OffscreenRenderer;
use crate::mask::{BlendLayers, SceneTextures, TexturesRevision};
use crate::scene::Scene;
use crate::ui::windows::accuracy_plot::{legend, plot};
use crate::ui::work::Work;

/// Image width the editor measures at (the height follows the viewport's
/// aspect, so the FLIP map overlays it; the CLI's `bench` takes any size).
const MEASURE_WIDTH: u32 = 256;

enum Message {
    Progress(usize, usize, String),
    Done(Result<Outcome, String>),
}

/// What a finished run measured.
struct Outcome {
    results: Vec<LevelResult>,
    skipped: Vec<String>,
    floor: ImageError,
    /// The goal and the choice, for an Auto quality search.
    search: Option<(Goal, Option<usize>, bool)>,
}

/// The ladder (no goal) or the quality search for `goal`, on `offscreen`.
fn measure(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    layers: BlendLayers<'_>,
    size: (u32, u32),
    goal: Option<Goal>,
    memo: &mut ReferenceMemo,
    progress: &mut dyn FnMut(usize, usize, &str) -> bool,
) -> Result<Outcome, crate::gpu::GpuError> {
    if let Some(goal) = goal {
        let found = search::search(offscreen, scene, layers, (size, goal), memo, progress)?;
        let search = Some((goal, found.chosen, found.met));
        return Ok(Outcome { results: found.results, skipped: Vec::new(), floor: found.floor, search });
    }
    let (levels, skipped) = ladder::levels(scene, offscreen.renderer.supports_f16());
    let (results, floor) = ladder::run_with_floor(offscreen, scene, layers, size, &levels, memo, progress)?;
    Ok(Outcome { results, skipped, floor, search: None })
}

/// A ladder run in progress.
struct Job {
    messages: Receiver<Message>,
    cancel: Arc<AtomicBool>,
    progress: (usize, usize, String),
    /// The search's goal (None: the ladder).
    goal: Option<Goal>,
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
    /// The scene (camera included) and the mask and paint revisions the results measured.
    measured: Option<(Scene, TexturesRevision)>,
    legend: Option<egui::TextureHandle>,
    /// The reference's own error in the last run.
    floor: Option<ImageError>,
    /// The last run's reference and floor, reused by the next run of the same scene.
    memo: Arc<Mutex<ReferenceMemo>>,
    /// Auto quality: the goal, the search's last choice and what it applied.
    pub(in crate::ui) auto: crate::ui::windows::auto_quality::AutoQuality,
}

/// What a run is asked to measure: the scene, its images, the size, the
/// goal (None: the ladder) and the reference kept from the last run.
struct Ask {
    scene: Scene,
    textures: SceneTextures,
    size: (u32, u32),
    goal: Option<Goal>,
    memo: Arc<Mutex<ReferenceMemo>>,
}

fn spawn(ctx: egui::Context, ask: Ask) -> Job {
    let Ask { scene, textures, size, goal, memo } = ask;
    let (tx, rx) = std::sync::mpsc::channel();
    let cancel = Arc::new(AtomicBool::new(false));
    let stop = Arc::clone(&cancel);
    let thread = std::thread::spawn(move || {
        let result = OffscreenRenderer::new().map_err(|e| e.to_string()).and_then(|mut offscreen| {
            let mut progress = |done: usize, total: usize, name: &str| {
                let _ = tx.send(Message::Progress(done, total, name.to_owned()));
                ctx.request_repaint();
                !stop.load(Ordering::Relaxed)
            };
            // One run at a time: the lock is the run's.
            let mut memo = memo.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
            measure(&mut offscreen, &scene, textures.layers(), size, goal, &mut memo, &mut progress)
                .map_err(|e| e.to_string())
        });
        let _ = tx.send(Message::Done(result));
        ctx.request_repaint();
    });
    Job { messages: rx, cancel, progress: (0, 1, "starting".into()), goal, thread: Some(thread) }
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
                Ok(Message::Done(result)) => {
                    match result {
                        Ok(outcome) => {
                            (self.results, self.error) = (outcome.results, None);
                            (self.skipped, self.floor) = (outcome.skipped, Some(outcome.floor));
                            self.auto.finished(outcome.search, &self.results);
                        }
                        Err(e) => self.error = Some(e),
                    }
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

/// What the Accuracy window works on: its panel and the document room it
/// measures and applies levels to.
pub(in crate::ui) struct AccuracyDesk<'a> {
    pub(in crate::ui) accuracy: &'a mut AccuracyPanel,
    pub(in crate::ui) work: &'a mut Work,
    /// File → Export image…'s settings: a supersampled level's samples go there.
    pub(in crate::ui) export: &'a mut crate::ui::ExportSettings,
}

impl AccuracyDesk<'_> {
    /// Applies a ladder level's quality (and resolution) to the scene; a
    /// supersampled level's samples per pixel become the export's (the
    /// viewport draws one shading sample per pixel).
    pub fn apply_level(&mut self, level: &Level) {
        self.work.scene = Scene { camera: self.work.scene.camera, ..level.apply(&self.work.scene) };
        if level.supersample > 1 {
            self.export.supersample = level.supersample;
        }
    }

    /// Starts measuring the ladder on the current scene (unless a run is on).
    pub fn run_accuracy(&mut self, ctx: &egui::Context) {
        self.start_measuring(ctx, None);
    }

    /// Starts the ladder (no goal) or the quality search for `goal` on the
    /// current scene, unless a run is on.
    pub(in crate::ui) fn start_measuring(&mut self, ctx: &egui::Context, goal: Option<Goal>) {
        if self.accuracy.job.is_none() {
            let height = (MEASURE_WIDTH as f32 / self.work.viewport_aspect.max(0.1)).round().clamp(16.0, 1024.0) as u32;
            self.accuracy.size = (MEASURE_WIDTH, height);
            let (scene, textures, size) =
                (self.work.scene.clone(), self.work.document.textures().clone(), self.accuracy.size);
            let memo = Arc::clone(&self.accuracy.memo);
            self.accuracy.job = Some(spawn(ctx.clone(), Ask { scene, textures, size, goal, memo }));
            self.accuracy.measured = Some((self.work.scene.clone(), self.work.textures_revision()));
        }
    }

    /// The Accuracy window (View → Accuracy ladder).
    pub(in crate::ui) fn window(&mut self, ctx: &egui::Context, open: &mut bool) {
        self.accuracy.poll();
        let mut apply = None;
        let stale = self.accuracy_is_stale();
        let window = egui::Window::new("Accuracy").open(open).default_width(760.0);
        window.default_pos(egui::pos2(320.0, 28.0)).auto_sized().show(ctx, |ui| {
            ui.set_max_width(760.0);
            ui.label(format!(
                "Each ladder level changes one quality setting; Auto quality measures whole configurations. Error: \
                 FLIP against the exact render (the true surface in double precision, 4×4 samples per pixel) at {} \
                 pixels wide, with the viewport's camera.",
                MEASURE_WIDTH
            ));
            match &self.accuracy.job {
                Some(job) => {
                    let (done, total, name) = &job.progress;
                    let counted = match job.goal {
                        Some(_) => format!("{done} of at most {total}"),
                        None => format!("{done}/{total}"),
                    };
                    ui.add(
                        egui::ProgressBar::new(*done as f32 / (*total).max(1) as f32)
                            .text(format!("{name} ({counted})")),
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
            ui.separator();
            self.auto_quality_section(ui, ctx);
            if self.accuracy.results.is_empty() {
                return;
            }
            ui.horizontal_top(|ui| {
                ui.vertical(|ui| {
                    ui.set_width(360.0);
                    apply = plot(ui, &self.accuracy.results);
                    self.results_notes(ui, ctx, stale);
                });
                // A search's many configurations scroll; the ladder's levels fit.
                let height = (ctx.content_rect().height() * 0.62).max(200.0);
                ui.vertical(|ui| {
                    egui::ScrollArea::vertical().max_height(height).show(ui, |ui| {
                        apply = self.level_table(ui).or(apply);
                    });
                });
            });
        });
        if let Some(level) = apply.and_then(|k| self.accuracy.results.get(k)).map(|r| r.level.clone()) {
            self.apply_level(&level);
        }
        if !*open {
            // The map goes with the window.
            self.accuracy.overlay = None;
        }
        self.apply_auto_choice();
    }

    /// Below the plot: how time was measured, staleness, the overlay switch and its colour scale.
    fn results_notes(&mut self, ui: &mut egui::Ui, ctx: &egui::Context, stale: bool) {
        let clock = match self.accuracy.results[0].clock {
            ladder::Clock::GpuTimestamps => "GPU timestamps",
            ladder::Clock::WallClock => "wall clock (submit + wait)",
        };
        ui.weak(format!(
            "Time: median of {} frames in interleaved rounds, {clock}. Red: the Pareto front. Click a point to apply it.",
            ladder::TIMED_FRAMES
        ));
        if let Some(floor) = self.accuracy.floor {
            ui.label(format!("Reference floor: FLIP {:.4}, below which no error means anything.", floor.flip_mean))
                .on_hover_text(
                    "The exact render (4×4 samples per pixel) against one with 8×8: how far it is from converged",
                );
        }
        if stale {
            ui.horizontal(|ui| {
                ui.colored_label(ui.visuals().warn_fg_color, "The scene or the view changed since this run.");
                if ui.button("Measure again").clicked() {
                    self.run_accuracy(ctx);
                }
            });
        }
        let mut overlay_on = self.accuracy.overlay.is_some();
        let hover = if stale {
            "The map is of an earlier scene or view: measure again to see this one's"
        } else {
            "Where the chosen level differs from the reference, as the run measured it"
        };
        ui.add_enabled(!stale, egui::Checkbox::new(&mut overlay_on, "Show the error map over the viewport"))
            .on_hover_text(hover)
            .on_disabled_hover_text(hover);
        legend(ui, &mut self.accuracy.legend);
        if !overlay_on {
            self.accuracy.overlay = None;
        } else if self.accuracy.overlay.is_none() {
            self.accuracy.overlay = Some(0);
        }
    }

    /// One row per level measured: Apply, its error map, name (and the
    /// levels that draw the same frames, in its tooltip), FLIP and time;
    /// returns the level to apply.
    fn level_table(&mut self, ui: &mut egui::Ui) -> Option<usize> {
        let mut apply = None;
        let stale = self.accuracy_is_stale();
        egui::Grid::new("levels").striped(true).spacing([6.0, 2.0]).show(ui, |ui| {
            let results = &self.accuracy.results;
            for (k, r) in results.iter().enumerate().filter(|(_, r)| r.same_as.is_none()) {
                let mut button = ui.small_button("Apply").accessible_name(format!("Apply {}", r.level.name));
                if r.level.supersample > 1 {
                    let k = r.level.supersample;
                    button = button.on_hover_text(format!(
                        "The view draws one shading sample per pixel; File → Export image… will use {}",
                        k * k
                    ));
                }
                if button.clicked() {
                    apply = Some(k);
                }
                let map = ui.add_enabled(!stale, egui::RadioButton::new(self.accuracy.overlay == Some(k), "map"));
                if map.clicked() {
                    self.accuracy.overlay = Some(k);
                }
                let alike: Vec<&str> = results
                    .iter()
                    .filter(|o| o.same_as.as_deref() == Some(r.level.name.as_str()))
                    .map(|o| o.level.name.as_str())
                    .collect();
                if alike.is_empty() {
                    ui.label(&r.level.name);
                } else {
                    let text = format!("{} (+{} alike)", r.level.name, alike.len());
                    ui.label(text).on_hover_text(format!("The same frames, measured once: {}", alike.join(", ")));
                }
                let flip = ui.label(format!("FLIP {:.4}", r.flip_mean));
                if let Some(parts) = r.regions {
                    let split: Vec<String> = crate::accuracy::regions::Region::ALL
                        .iter()
                        .zip(parts)
                        .map(|(region, v)| format!("{} {v:.4}", region.label()))
                        .collect();
                    flip.on_hover_text(format!("Where the error is: {}", split.join(", ")));
                }
                let cpu = r.cpu_ms.map_or(String::new(), |c| format!(" · CPU {c:.1} ms"));
                ui.label(format!("{:.2} ms ±{:.0}%{cpu}", r.time_ms, r.time_spread * 100.0)).on_hover_text(
                    "± the spread of the timing rounds' medians: how far one figure can be trusted. CPU: the \
                     whole process's CPU time per frame, all threads (on a software adapter, the rendering itself)",
                );
                ui.end_row();
            }
        });
        apply
    }

    /// True when results exist for a scene, view or mask other than the current
    /// ones (quality settings aside).
    fn accuracy_is_stale(&self) -> bool {
        // Applying a level or a choice changes only the quality: the results still describe the scene.
        let (now, revisions) = (&self.work.scene, self.work.textures_revision());
        self.accuracy.measured.as_ref().is_some_and(|(then, measured)| {
            !crate::ui::windows::auto_quality::same_content(then, now)
                || then.camera != now.camera
                || *measured != revisions
        })
    }

    /// Draws the chosen FLIP map over the viewport, half transparent. The
    /// map goes once it no longer describes what is on screen (the scene,
    /// the view or the images changed since the run), and with the window.
    pub(in crate::ui) fn overlay(&mut self, ui: &egui::Ui, rect: egui::Rect) {
        if self.accuracy.overlay.is_some() && self.accuracy_is_stale() {
            self.accuracy.overlay = None;
        }
        if let Some(texture) = self.accuracy.overlay(ui.ctx()) {
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            let painter = ui.painter().with_clip_rect(rect);
            painter.image(texture.id(), rect, uv, egui::Color32::from_white_alpha(170));
        }
    }
}
