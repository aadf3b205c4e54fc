//! The Pixel inspector window: while it is open, the pixel under the
//! pointer (Orbit tool) is followed by the f64 reference on a worker (the
//! surface point, colour, β and the material mix), and a click inspects it
//! fully on another (its own headless device, kept between clicks, with
//! the last view's renders): each term of the f64 reference and of the GPU
//! (`accuracy::inspect`), shown as a table.

use std::sync::mpsc::{Receiver, TryRecvError};

use eframe::egui;

use crate::accuracy::inspect;
use crate::gpu::OffscreenRenderer;
use crate::mask::SceneTextures;
use crate::scene::Scene;

/// An inspection running on its worker: the channel its table (or why it
/// failed) comes back on, and the thread.
type Job = (Receiver<Result<String, String>>, std::thread::JoinHandle<()>);

/// The inspector's state.
#[derive(Default)]
pub struct PixelInspector {
    /// Whether the window is open (a click on the view inspects only then).
    pub open: bool,
    job: Option<Job>,
    /// The last inspection's text, or why it failed.
    shown: Option<Result<String, String>>,
    /// The pixel and view size of the last click.
    pixel: Option<((u32, u32), (u32, u32))>,
    /// The reference at the pixel under the pointer, on its worker.
    hover_job: Option<Job>,
    /// The pixel the pointer was last looked up at, and what was found.
    hovered: Option<Hovered>,
    /// The clicks' headless renderer (started on the first) and the
    /// inspector keeping the last view's renders: another click on the
    /// same view draws nothing, one on another view compiles nothing.
    gpu: std::sync::Arc<std::sync::Mutex<(Option<OffscreenRenderer>, inspect::Inspector)>>,
}

/// A pixel under the pointer, looked up or being looked up.
struct Hovered {
    pixel: (u32, u32),
    /// The view's size then.
    size: (u32, u32),
    /// The reference's summary there, or why it failed; None while it runs.
    found: Option<Result<String, String>>,
}

impl PixelInspector {
    /// Inspects `pixel` of `scene` seen at `size` on a worker (a click
    /// while one runs waits for the next).
    pub fn start(
        &mut self,
        ctx: &egui::Context,
        scene: Scene,
        textures: SceneTextures,
        size: (u32, u32),
        pixel: (u32, u32),
    ) {
        if self.job.is_some() {
            return;
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let ctx = ctx.clone();
        let gpu = self.gpu.clone();
        let thread = std::thread::spawn(move || {
            let textures = textures.detached();
            // One click at a time: the lock is never waited for.
            let mut gpu = gpu.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
            let (offscreen, inspector) = &mut *gpu;
            let started = match offscreen {
                Some(offscreen) => Ok(offscreen),
                None => OffscreenRenderer::new().map(|o| offscreen.insert(o)).map_err(|e| e.to_string()),
            };
            let result = started.and_then(|offscreen| {
                inspector
                    .inspect(offscreen, &scene, textures.layers(), size, pixel)
                    .map(|found| inspect::report(&found, &scene))
                    .map_err(|e| e.to_string())
            });
            let _ = tx.send(result);
            ctx.request_repaint();
        });
        self.job = Some((rx, thread));
        self.pixel = Some((pixel, size));
    }

    /// Looks up the reference at `pixel` under the pointer on a worker
    /// (the latest pixel, once the previous lookup is done).
    pub fn hover(
        &mut self,
        ctx: &egui::Context,
        scene: &Scene,
        textures: &SceneTextures,
        size: (u32, u32),
        pixel: (u32, u32),
    ) {
        self.poll_hover();
        if self.hover_job.is_some() || self.hovered.as_ref().is_some_and(|h| (h.pixel, h.size) == (pixel, size)) {
            return;
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let (ctx, scene, textures) = (ctx.clone(), scene.clone(), textures.clone());
        let thread = std::thread::spawn(move || {
            let found = inspect::inspect_reference(&scene, textures.layers(), size, pixel)
                .map(|(surface, terms)| inspect::reference_summary(surface.as_ref(), &terms, &scene))
                .map_err(|e| e.to_string());
            let _ = tx.send(found);
            ctx.request_repaint();
        });
        self.hover_job = Some((rx, thread));
        self.hovered = Some(Hovered { pixel, size, found: None });
    }

    /// What the reference shows under the pointer, once looked up.
    pub fn hover_text(&self) -> Option<&str> {
        self.hovered.as_ref().and_then(|h| h.found.as_ref()?.as_ref().ok()).map(String::as_str)
    }

    fn poll_hover(&mut self) {
        let Some(found) = finished(&mut self.hover_job) else { return };
        if let Some(hovered) = &mut self.hovered {
            hovered.found = Some(found);
        }
    }

    /// True while an inspection runs.
    pub fn busy(&self) -> bool {
        self.job.is_some()
    }

    /// The last inspection's text, once it is done.
    pub fn text(&self) -> Option<&str> {
        self.shown.as_ref().and_then(|r| r.as_ref().ok()).map(String::as_str)
    }

    fn poll(&mut self) {
        if let Some(result) = finished(&mut self.job) {
            self.shown = Some(result);
        }
    }

    /// The window, while open.
    pub fn window(&mut self, ctx: &egui::Context) {
        self.poll();
        self.poll_hover();
        let mut open = self.open;
        egui::Window::new("Pixel inspector").open(&mut open).default_width(640.0).show(ctx, |ui| {
            ui.label(
                "Under the pointer: the f64 reference. Click a pixel of the view (Orbit tool) to see what the \
                 f64 reference and the GPU compute there, term by term.",
            );
            if let Some(Hovered { pixel, found, .. }) = &self.hovered {
                let text = match found {
                    Some(Ok(summary)) => format!("pixel ({}, {}): {summary}", pixel.0, pixel.1),
                    Some(Err(why)) => why.clone(),
                    None => format!("pixel ({}, {}): …", pixel.0, pixel.1),
                };
                ui.add(egui::Label::new(egui::RichText::new(text).monospace()).wrap_mode(egui::TextWrapMode::Extend))
                    .accessible_name("Under the pointer");
                ui.separator();
            }
            if self.busy() {
                ui.horizontal(|ui| {
                    ui.spinner();
                    ui.label("Inspecting…");
                });
                ctx.request_repaint_after(std::time::Duration::from_millis(50));
            }
            match &self.shown {
                Some(Ok(text)) => {
                    ui.add(
                        egui::Label::new(egui::RichText::new(text).monospace()).wrap_mode(egui::TextWrapMode::Extend),
                    )
                    .accessible_name("Pixel inspection");
                }
                Some(Err(why)) => {
                    ui.colored_label(ui.visuals().error_fg_color, why);
                }
                None => {}
            }
        });
        self.open = open;
    }
}

impl PixelInspector {
    /// Marks the inspected pixel in the view (a small cross), while the
    /// window is open and the view has the size it was inspected at.
    pub fn mark(&self, ui: &egui::Ui, rect: egui::Rect) {
        let ppp = ui.ctx().pixels_per_point();
        let same_view = |size: &(u32, u32)| pixel_at(rect.min, rect, ppp).1 == *size;
        let Some(((x, y), _)) = self.pixel.filter(|(_, size)| self.open && same_view(size)) else { return };
        let at = rect.min + egui::vec2(x as f32 + 0.5, y as f32 + 0.5) / ppp;
        let stroke = egui::Stroke::new(1.5, egui::Color32::from_rgb(255, 214, 90));
        let painter = ui.painter().with_clip_rect(rect);
        for (from, to) in [(egui::vec2(-9.0, 0.0), egui::vec2(-3.0, 0.0)), (egui::vec2(3.0, 0.0), egui::vec2(9.0, 0.0))]
        {
            painter.line_segment([at + from, at + to], stroke);
            painter.line_segment([at + from.yx(), at + to.yx()], stroke);
        }
    }
}

/// What `job` sent, once it is done (its thread joined and the job gone).
fn finished(job: &mut Option<Job>) -> Option<Result<String, String>> {
    let (rx, _) = job.as_ref()?;
    let result = match rx.try_recv() {
        Ok(result) => result,
        Err(TryRecvError::Empty) => return None,
        Err(TryRecvError::Disconnected) => Err("the worker stopped unexpectedly".to_owned()),
    };
    if let Some((_, thread)) = job.take() {
        let _ = thread.join();
    }
    Some(result)
}

/// The pixel under `pos` of a view of `rect` at `pixels_per_point`, and the view's size in pixels.
pub fn pixel_at(pos: egui::Pos2, rect: egui::Rect, pixels_per_point: f32) -> ((u32, u32), (u32, u32)) {
    let size =
        ((rect.width() * pixels_per_point).round().max(1.0), (rect.height() * pixels_per_point).round().max(1.0));
    let at = (pos - rect.min) * pixels_per_point;
    let clamp = |v: f32, side: f32| v.floor().clamp(0.0, side - 1.0) as u32;
    ((clamp(at.x, size.0), clamp(at.y, size.1)), (size.0 as u32, size.1 as u32))
}
