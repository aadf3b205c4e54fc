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

use super::damage::DamageTracker;
use super::frame::{CachedFrame, FrameItem, FramePlan};
use super::plan::{FrameTextures, Plan, PlannedRun, current_texture};
use super::resources::InterfacePaintResources;
use crate::gpu::UiFrame;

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
