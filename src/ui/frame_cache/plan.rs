//! A frame being planned: its geometry and runs, its items for the frame
//! cache, and the textures its meshes may use.

use std::ops::Range;

use eframe::egui::{self, epaint};
use eframe::egui_wgpu;
use eframe::wgpu;

use super::damage::FrameTraces;
use super::frame::FrameItem;
use crate::gpu::UiFrame;

/// A run of one layer's shapes (by index) and the draws it became.
pub(super) struct PlannedRun {
    pub(super) layer: egui::LayerId,
    pub(super) shapes: Range<usize>,
    pub(super) draws: Range<usize>,
}

/// What a frame becomes: its geometry, its runs (for one callback each)
/// and, for the frame cache, its items in painting order.
#[derive(Default)]
pub(super) struct Plan {
    pub(super) frame: UiFrame,
    /// The egui texture of each of `frame.draws`.
    pub(super) draw_textures: Vec<egui::TextureId>,
    pub(super) runs: Vec<PlannedRun>,
    pub(super) items: Vec<FrameItem>,
    pub(super) traces: FrameTraces,
    pub(super) cacheable: bool,
}

impl Plan {
    /// A paint callback in the frame: the viewport's is composited by the
    /// cache; any other leaves the frame to one callback per run.
    pub(super) fn add_callback(&mut self, shape: &epaint::ClippedShape, region: Option<egui::Rect>) {
        let epaint::Shape::Callback(callback) = &shape.shape else { return };
        if region == Some(callback.rect) {
            self.items.push(FrameItem::Region { rect: callback.rect, clip: shape.clip_rect });
        } else {
            self.cacheable = false;
        }
    }
}

/// This frame's texture situation: phongmix's own copy of egui's font
/// atlas when egui-wgpu's is not current, and whether a mesh was held back.
pub(super) struct FrameTextures {
    pub(super) own_font: Option<wgpu::BindGroup>,
    pub(super) missing: bool,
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
