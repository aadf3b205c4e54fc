//! The frame cache's side of painting: one paint callback per frame that
//! redraws the areas the frame changed into the kept window
//! ([`crate::gpu::FrameCache`]) — egui's meshes and the viewport's
//! composite, in egui's order — and copies the window to the screen.
//!
//! What changed comes from three places: the shapes egui painted
//! (`ui::frame_cache::damage`, diffed when the frame is planned), the textures
//! egui uploaded for the frame (watched by a plugin; the draws that use
//! them), and the viewport's image (its revision). The first frame, a new
//! window size, and a frame after one that was planned but not painted
//! are drawn whole.

use std::collections::HashSet;
use std::ops::Range;
use std::sync::Arc;

use eframe::egui;
use eframe::egui_wgpu::{CallbackResources, CallbackTrait, ScreenDescriptor};
use eframe::wgpu;

use super::CompositedRegion;
use super::damage;
use super::resources::InterfacePaintResources;
use crate::gpu::{PixelRect, UiFrame, intersect, outward_pixels};

/// One frame as the cache paints it.
pub struct FramePlan {
    /// egui's meshes, as draws.
    pub frame: Arc<UiFrame>,
    /// The egui texture of each draw.
    pub draw_textures: Vec<egui::TextureId>,
    /// What is painted, in order.
    pub items: Vec<FrameItem>,
    /// Where the shapes changed since the previous plan (points); None: everywhere.
    pub damage: Option<Vec<egui::Rect>>,
    /// The plan's number (the painter records the last it drew).
    pub serial: u64,
    /// egui's frame number.
    pub frame_nr: u64,
}

/// A step of painting a frame.
pub enum FrameItem {
    /// Some of the frame's draws.
    Draws(Range<usize>),
    /// The composited region at `rect` (points), clipped to `clip`.
    Region { rect: egui::Rect, clip: egui::Rect },
}

/// The frame's one paint callback.
pub struct CachedFrame {
    /// What to paint.
    pub plan: Arc<FramePlan>,
}

impl CallbackTrait for CachedFrame {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen: &ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(paint) = resources.get_mut::<InterfacePaintResources>() else { return Vec::new() };
        let ppp = screen.pixels_per_point;
        if paint.uploaded != self.plan.serial {
            let size = screen.size_in_pixels;
            paint.painter.upload(device, queue, &self.plan.frame, [size[0] as f32 / ppp, size[1] as f32 / ppp]);
            paint.uploaded = self.plan.serial;
        }
        if let Some(cache) = &mut paint.cache {
            cache.screen = (screen.size_in_pixels, ppp);
            cache.drawing_frame = Some(self.plan.frame_nr);
        }
        Vec::new()
    }

    fn finish_prepare(
        &self,
        device: &wgpu::Device,
        _queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        // Taken out for the moment: the region's resources are read beside it.
        let Some(mut paint) = resources.remove::<InterfacePaintResources>() else { return Vec::new() };
        let region = (paint.region)(resources);
        redraw(&self.plan, &mut paint, region, device, encoder);
        resources.insert(paint);
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        if let Some(cache) = resources.get::<InterfacePaintResources>().and_then(|p| p.cache.as_ref()) {
            cache.cache.copy_to(pass);
        }
    }
}

/// Draws the plan's changed areas into the kept window.
fn redraw(
    plan: &FramePlan,
    paint: &mut InterfacePaintResources,
    region: Option<&dyn CompositedRegion>,
    device: &wgpu::Device,
    encoder: &mut wgpu::CommandEncoder,
) {
    let Some(state) = &mut paint.cache else { return };
    let (size, ppp) = state.screen;
    let remade = state.cache.ensure_size(device, size);
    let uploads = state.uploads.lock().map(|mut u| std::mem::take(&mut *u)).unwrap_or_default();
    let revision = region.map(CompositedRegion::revision);
    let region_changed = revision != state.region_revision;
    state.region_revision = revision;
    let areas = if remade || plan.damage.is_none() {
        vec![[0, 0, size[0], size[1]]]
    } else {
        changed_pixels(plan, &uploads, region_changed, (size, ppp), state.whole_window_share)
    };
    state.stats.record(&areas, size);
    let Some(mut pass) = state.cache.begin_pass(encoder) else { return };
    for area in areas {
        state.cache.clear_area(&mut pass, area);
        for item in &plan.items {
            match item {
                FrameItem::Draws(draws) => {
                    paint.painter.draw(&mut pass, &plan.frame, draws.clone(), (size, ppp), Some(area));
                }
                FrameItem::Region { rect, clip } => {
                    let info = egui::PaintCallbackInfo {
                        viewport: *rect,
                        clip_rect: *clip,
                        pixels_per_point: ppp,
                        screen_size_px: size,
                    };
                    let (view, clip) = (info.viewport_in_pixels(), info.clip_rect_in_pixels());
                    let clip = [clip.left_px, clip.top_px, clip.width_px, clip.height_px].map(|v| v.max(0) as u32);
                    if let (Some(region), Some(scissor)) = (region, intersect(clip, area)) {
                        let view = [view.left_px, view.top_px, view.width_px, view.height_px].map(|v| v as f32);
                        region.composite_into(&mut pass, view, scissor);
                    }
                }
            }
        }
    }
}

/// The pixel areas to redraw: the plan's changed shapes, the draws of
/// textures uploaded since the last frame and, when its image changed,
/// the viewport — merged, or the whole window when they cover most of it.
fn changed_pixels(
    plan: &FramePlan,
    uploads: &HashSet<egui::TextureId>,
    region_changed: bool,
    (size, ppp): ([u32; 2], f32),
    whole_window_share: f32,
) -> Vec<PixelRect> {
    let mut areas: Vec<egui::Rect> = plan.damage.clone().unwrap_or_default();
    let draws = plan.frame.draws.iter().map(|draw| (draw.bounds, draw.clip));
    areas.extend(uploaded_areas(draws.zip(&plan.draw_textures), uploads));
    if region_changed {
        for item in &plan.items {
            if let FrameItem::Region { rect, clip } = item {
                areas.push(rect.intersect(*clip));
            }
        }
    }
    let window = [0, 0, size[0], size[1]];
    let pixels: Vec<egui::Rect> = areas
        .into_iter()
        .filter(|a| a.is_positive())
        .filter_map(|a| intersect(to_pixels(a, ppp), window))
        .map(|[x, y, w, h]| egui::Rect::from_min_size(egui::pos2(x as f32, y as f32), egui::vec2(w as f32, h as f32)))
        .collect();
    let merged = damage::merged(pixels);
    let covered: f32 = merged.iter().map(|a| a.area()).sum();
    if covered > whole_window_share * (size[0] * size[1]) as f32 {
        return vec![window];
    }
    merged.iter().map(|a| [a.min.x, a.min.y, a.width(), a.height()].map(|v| v as u32)).collect()
}

/// Where the draws whose texture egui uploaded since the last frame drawn
/// paint: each draw's (bounds, clip) in points, with its texture.
fn uploaded_areas<'t>(
    draws: impl Iterator<Item = (([f32; 4], [f32; 4]), &'t egui::TextureId)>,
    uploads: &HashSet<egui::TextureId>,
) -> Vec<egui::Rect> {
    let rect = |[x0, y0, x1, y1]: [f32; 4]| egui::Rect::from_min_max(egui::pos2(x0, y0), egui::pos2(x1, y1));
    draws
        .filter(|(_, texture)| uploads.contains(texture))
        .map(|((bounds, clip), _)| rect(bounds).intersect(rect(clip)))
        .collect()
}

/// The whole pixels an area of points touches, one more on each side.
fn to_pixels(area: egui::Rect, ppp: f32) -> PixelRect {
    outward_pixels([area.min.x, area.min.y, area.max.x, area.max.y], ppp, [u32::MAX; 2]).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use std::collections::HashSet;

    use eframe::egui;

    #[test]
    fn the_draws_of_uploaded_textures_are_redrawn_within_their_clip() {
        let (font, image) = (egui::TextureId::Managed(0), egui::TextureId::Managed(7));
        let draws = [
            (([0.0, 0.0, 50.0, 10.0], [0.0, 0.0, 100.0, 100.0]), &font),
            (([10.0, 20.0, 90.0, 120.0], [0.0, 0.0, 100.0, 100.0]), &image),
        ];
        let uploads = HashSet::from([image]);
        let areas = super::uploaded_areas(draws.into_iter(), &uploads);
        let expected = egui::Rect::from_min_max(egui::pos2(10.0, 20.0), egui::pos2(90.0, 100.0));
        assert_eq!(areas, vec![expected]);
        assert!(super::uploaded_areas(draws.into_iter(), &HashSet::new()).is_empty());
    }

    #[test]
    fn areas_become_whole_pixels_with_a_margin() {
        let area = egui::Rect::from_min_max(egui::pos2(10.2, 5.0), egui::pos2(20.5, 6.0));
        assert_eq!(super::to_pixels(area, 2.0), [19, 9, 23, 4]);
        let corner = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        assert_eq!(super::to_pixels(corner, 1.0), [0, 0, 2, 2]);
    }
}
