//! Paints the editor's panels, text and widgets through
//! [`crate::gpu::UiPainter`] instead of egui-wgpu's own pipeline, whose
//! shader costs a software rasterizer (Mesa's llvmpipe, the only "GPU" of
//! many VMs and remote desktops) about 6× per pixel for a branch it never
//! takes: 70 ms a frame for a window-sized panel at 1280 × 800 against 13.
//!
//! At the end of each frame the shapes egui collected are tessellated here
//! (egui would do the same work a moment later) and each run of them
//! between paint callbacks becomes one callback drawing the run's meshes
//! with egui's textures and clip rectangles, in egui's order. A mesh whose
//! texture egui-wgpu has not uploaded yet (or is about to re-make at
//! another size) waits for the next frame — except egui's font atlas,
//! which is uploaded here for those frames — so egui-wgpu's own pipeline is
//! never drawn with and llvmpipe never compiles it (a third of the cold
//! start). A layer with a transform, or a frame with a callback nested in
//! a shape, stays with egui.
//!
//! With the frame cache (`ui::frame_cache`, on unless
//! `PHONGMIX_FRAME_CACHE=off`) the whole frame, the viewport's composite
//! included, becomes one callback that redraws only the areas the frame
//! changed into the kept window and copies that to the screen.

use std::ops::Range;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use eframe::egui::{self, epaint};
use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor};
use eframe::wgpu;

use super::damage::{DamageTracker, FrameTraces};
use super::frame::{CachedFrame, FrameCacheState, FrameCacheStats, FrameItem, FramePlan};
use crate::gpu::{UiFrame, UiPainter};

/// Environment variable: `off` paints every frame whole (no frame cache;
/// for comparisons), `on` keeps the window between frames on any adapter.
pub const FRAME_CACHE_VAR: &str = "PHONGMIX_FRAME_CACHE";

/// Whether the frame cache runs: by default only on a software adapter
/// (lavapipe, llvmpipe), where redrawing the window costs most of a frame's
/// CPU (measured: orbit 25 → 14 ms, panel hover 16.5 → 5.9 ms); on a
/// hardware GPU a whole redraw is cheap and the cache's bookkeeping has not
/// been measured to pay, so it stays off there unless asked for.
pub fn frame_cache_wanted(setting: Option<&std::ffi::OsStr>, software_adapter: bool) -> bool {
    match setting.and_then(|v| v.to_str()) {
        Some("off") => false,
        Some("on") => true,
        _ => software_adapter,
    }
}

/// The painter, kept in egui-wgpu's callback resources, and which frame's
/// geometry it holds.
pub struct InterfacePaintResources {
    pub(super) painter: UiPainter,
    /// The serial of the frame plan whose geometry was last uploaded (the
    /// last frame painted).
    pub(super) uploaded: u64,
    /// The kept window (None: switched off).
    pub(super) cache: Option<FrameCacheState>,
    /// Where the composited region's state is.
    pub(super) region: super::RegionSource,
}

impl InterfacePaintResources {
    /// Creates the painter for egui's target format and registers it (and
    /// the frame cache's watch on texture uploads with `ctx`).
    pub fn install(render_state: &egui_wgpu::RenderState, ctx: &egui::Context, region: super::RegionSource) {
        let painter = UiPainter::new(&render_state.device, render_state.target_format);
        let software = render_state.adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        let cache = frame_cache_wanted(std::env::var_os(FRAME_CACHE_VAR).as_deref(), software)
            .then(|| FrameCacheState::install(render_state, ctx));
        render_state.renderer.write().callback_resources.insert(Self { painter, uploaded: 0, cache, region });
    }

    /// Sets the share of the window above which the cache redraws all of it.
    pub fn set_whole_window_share(&mut self, share: f32) {
        if let Some(cache) = &mut self.cache {
            cache.whole_window_share = share;
        }
    }

    /// What the frame cache has redrawn (None: it is off).
    pub fn frame_cache_stats(&self) -> Option<FrameCacheStats> {
        self.cache.as_ref().map(|cache| cache.stats)
    }

    /// Whether the frame cache draws the composited region in frame
    /// `frame_nr` (the region's own callback then paints nothing).
    pub fn composites_region(&self, frame_nr: u64) -> bool {
        self.cache.as_ref().is_some_and(|cache| cache.drawing_frame == Some(frame_nr))
    }
}

/// One run of a frame's meshes, drawn where egui would have drawn them.
struct InterfaceRun {
    frame: Arc<UiFrame>,
    serial: u64,
    draws: Range<usize>,
}

impl CallbackTrait for InterfaceRun {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen: &ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        // The frame's first run uploads the geometry of all its runs.
        if let Some(paint) = resources.get_mut::<InterfacePaintResources>()
            && paint.uploaded != self.serial
        {
            let ppp = screen.pixels_per_point;
            let points = [screen.size_in_pixels[0] as f32 / ppp, screen.size_in_pixels[1] as f32 / ppp];
            paint.painter.upload(device, queue, &self.frame, points);
            paint.uploaded = self.serial;
        }
        Vec::new()
    }

    fn paint(
        &self,
        info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        if let Some(paint) = resources.get::<InterfacePaintResources>() {
            let screen = (info.screen_size_px, info.pixels_per_point);
            paint.painter.draw(pass, &self.frame, self.draws.clone(), screen, None);
        }
    }
}

/// A run of one layer's shapes (by index) and the draws it became.
struct PlannedRun {
    layer: egui::LayerId,
    shapes: Range<usize>,
    draws: Range<usize>,
}

/// Moves this frame's painting onto [`UiPainter`]; call last in the frame.
/// Returns false (and changes nothing) when egui must paint the frame itself.
/// `damage` remembers the frames the cache drew, to redraw only changes.
pub fn route(ctx: &egui::Context, render_state: &egui_wgpu::RenderState, damage: &mut DamageTracker) -> bool {
    let renderer = render_state.renderer.read();
    let Some(paint) = renderer.callback_resources.get::<InterfacePaintResources>() else { return false };
    let font = egui::TextureId::default();
    let mut textures = FrameTextures {
        own_font: current_texture(ctx, &renderer, font).is_none().then(|| {
            let image = ctx.fonts(|f| f.image());
            let size = [image.size[0] as u32, image.size[1] as u32];
            paint.painter.texture_bind_group(&render_state.device, &render_state.queue, size, image.as_raw())
        }),
        missing: false,
    };
    let region = super::region_rect(ctx);
    // The window's first frame goes without the cache: its two pipelines
    // are compiled (on a software GPU) while the next frames are made.
    let first_frame = ctx.cumulative_frame_nr() == 0;
    let mut plan = Plan { cacheable: paint.cache.is_some() && !first_frame, ..Plan::default() };
    let layers: Vec<egui::LayerId> = ctx.memory(|m| m.layer_ids().collect());
    for layer in layers {
        if ctx.layer_transform_to_global(layer).is_some_and(|t| t != egui::emath::TSTransform::IDENTITY) {
            plan.cacheable = false;
            continue;
        }
        let mut shapes: Vec<epaint::ClippedShape> =
            ctx.graphics(|g| g.get(layer).map(|list| list.all_entries().cloned().collect()).unwrap_or_default());
        if plan.cacheable {
            plan.traces.add(&shapes);
        }
        for segment in segments(&shapes) {
            let range = match segment {
                Segment::Callback(i) => {
                    plan.add_callback(&shapes[i], region);
                    continue;
                }
                Segment::Run(range) => range,
            };
            // Moved out of the copy (each shape is tessellated once).
            let run = shapes[range.clone()].iter_mut().map(|s| std::mem::replace(s, noop_shape())).collect();
            let primitives = ctx.tessellate(run, ctx.pixels_per_point());
            let first = plan.frame.draws.len();
            if !super::meshes::add_meshes(&mut plan, primitives, ctx, &renderer, &mut textures) {
                damage.reset();
                return false;
            }
            plan.items.push(FrameItem::Draws(first..plan.frame.draws.len()));
            plan.runs.push(PlannedRun { layer, shapes: range, draws: first..plan.frame.draws.len() });
        }
    }
    let painted = paint.uploaded;
    drop(renderer);
    if textures.missing {
        ctx.request_repaint();
    }
    if plan.cacheable {
        cache_frame(ctx, plan, damage, painted);
        if textures.missing {
            // What was held back is not in the kept window: all again next time.
            damage.reset();
        }
    } else {
        damage.reset();
        replace_runs(ctx, plan.runs, plan.frame);
    }
    true
}

/// What a frame becomes: its geometry, its runs (for one callback each)
/// and, for the frame cache, its items in painting order.
#[derive(Default)]
pub(super) struct Plan {
    pub(super) frame: UiFrame,
    /// The egui texture of each of `frame.draws`.
    pub(super) draw_textures: Vec<egui::TextureId>,
    runs: Vec<PlannedRun>,
    items: Vec<FrameItem>,
    traces: FrameTraces,
    cacheable: bool,
}

impl Plan {
    /// A paint callback in the frame: the viewport's is composited by the
    /// cache; any other leaves the frame to one callback per run.
    fn add_callback(&mut self, shape: &epaint::ClippedShape, region: Option<egui::Rect>) {
        let epaint::Shape::Callback(callback) = &shape.shape else { return };
        if region == Some(callback.rect) {
            self.items.push(FrameItem::Region { rect: callback.rect, clip: shape.clip_rect });
        } else {
            self.cacheable = false;
        }
    }
}

/// Hands the whole frame to one [`CachedFrame`] callback in place of the
/// first run's first shape (the viewport's callback stays for its prepare,
/// which renders the scene; its paint then draws nothing).
fn cache_frame(ctx: &egui::Context, plan: Plan, damage: &mut DamageTracker, painted: u64) {
    let serial = next_serial();
    let Some(first) = plan.runs.first().map(|run| (run.layer, run.shapes.start)) else {
        damage.reset();
        return;
    };
    let changes = damage.next(plan.traces, serial, painted);
    let frame_plan = FramePlan {
        frame: Arc::new(plan.frame),
        draw_textures: plan.draw_textures,
        items: plan.items,
        damage: changes,
        serial,
        frame_nr: ctx.cumulative_frame_nr(),
    };
    let screen = ctx.viewport_rect();
    ctx.graphics_mut(|graphics| {
        for run in &plan.runs {
            let Some(list) = graphics.get_mut(run.layer) else { continue };
            for i in run.shapes.clone() {
                list.reset_shape(egui::layers::ShapeIdx(i));
            }
        }
        if let Some(list) = graphics.get_mut(first.0) {
            let callback = CachedFrame { plan: Arc::new(frame_plan) };
            let shape = egui::Shape::Callback(egui_wgpu::Callback::new_paint_callback(screen, callback));
            list.set(egui::layers::ShapeIdx(first.1), screen, shape);
        }
    });
}

/// A number for each frame plan (the painter records the last it drew).
fn next_serial() -> u64 {
    static SERIAL: AtomicU64 = AtomicU64::new(1);
    SERIAL.fetch_add(1, Ordering::Relaxed)
}

/// This frame's texture situation: phongmix's own copy of egui's font
/// atlas when egui-wgpu's is not current, and whether a mesh was held back.
pub(super) struct FrameTextures {
    pub(super) own_font: Option<wgpu::BindGroup>,
    pub(super) missing: bool,
}

fn noop_shape() -> epaint::ClippedShape {
    epaint::ClippedShape::new(egui::Rect::NOTHING, epaint::Shape::Noop)
}

/// A layer's shapes as runs between paint callbacks, and the callbacks.
#[derive(Debug, PartialEq)]
enum Segment {
    Run(Range<usize>),
    Callback(usize),
}

/// The runs of shapes between paint callbacks (which egui, or the frame
/// cache, runs in order) and the callbacks, in order.
fn segments(shapes: &[epaint::ClippedShape]) -> Vec<Segment> {
    let mut segments = Vec::new();
    let mut start = 0;
    for (i, clipped) in shapes.iter().enumerate() {
        if matches!(clipped.shape, epaint::Shape::Callback(_)) {
            if i > start {
                segments.push(Segment::Run(start..i));
            }
            segments.push(Segment::Callback(i));
            start = i + 1;
        }
    }
    if shapes.len() > start {
        segments.push(Segment::Run(start..shapes.len()));
    }
    segments
}

/// egui-wgpu's bind group for `id`, if it is uploaded and will not be
/// re-made at another size before this frame is drawn.
pub(super) fn current_texture(
    ctx: &egui::Context,
    renderer: &egui_wgpu::Renderer,
    id: egui::TextureId,
) -> Option<wgpu::BindGroup> {
    let uploaded = renderer.texture(&id)?;
    if let egui::TextureId::Managed(_) = id {
        let size = ctx.tex_manager().read().meta(id).map(|meta| meta.size)?;
        let texture = uploaded.texture.as_ref()?;
        if [texture.width() as usize, texture.height() as usize] != size {
            return None;
        }
    }
    Some(uploaded.bind_group.clone())
}

/// Puts one callback in place of each planned run's first shape and
/// empties the rest of the run.
fn replace_runs(ctx: &egui::Context, runs: Vec<PlannedRun>, frame: UiFrame) {
    let serial = next_serial();
    let frame = Arc::new(frame);
    let screen = ctx.viewport_rect();
    ctx.graphics_mut(|graphics| {
        for run in runs {
            let Some(list) = graphics.get_mut(run.layer) else { continue };
            let callback = InterfaceRun { frame: Arc::clone(&frame), serial, draws: run.draws };
            let shape = egui::Shape::Callback(egui_wgpu::Callback::new_paint_callback(screen, callback));
            list.set(egui::layers::ShapeIdx(run.shapes.start), screen, shape);
            for i in run.shapes.start + 1..run.shapes.end {
                list.reset_shape(egui::layers::ShapeIdx(i));
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use eframe::egui::{self, epaint};

    #[test]
    fn the_frame_cache_runs_on_software_adapters_unless_told_otherwise() {
        use super::frame_cache_wanted as wanted;
        use std::ffi::OsStr;
        assert!(wanted(None, true) && !wanted(None, false), "by default: software adapters only");
        assert!(!wanted(Some(OsStr::new("off")), true));
        assert!(wanted(Some(OsStr::new("on")), false));
        assert!(wanted(Some(OsStr::new("maybe")), true) && !wanted(Some(OsStr::new("maybe")), false));
    }

    #[test]
    fn runs_stop_at_callbacks() {
        use super::Segment::{Callback, Run};
        let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(10.0, 10.0));
        let plain = || epaint::ClippedShape::new(rect, epaint::Shape::rect_filled(rect, 0.0, egui::Color32::RED));
        let callback = || {
            let callback = epaint::PaintCallback { rect, callback: std::sync::Arc::new(()) };
            epaint::ClippedShape::new(rect, epaint::Shape::Callback(callback))
        };
        let shapes = [plain(), plain(), callback(), plain(), callback(), callback()];
        assert_eq!(super::segments(&shapes), vec![Run(0..2), Callback(2), Run(3..4), Callback(4), Callback(5)]);
        assert_eq!(super::segments(&[callback()]), vec![Callback(0)]);
        assert_eq!(super::segments(&[plain()]), vec![Run(0..1)]);
    }
}
