//! The frame cache: keeps the window between frames and redraws only what
//! changed (egui's shapes, the textures egui uploaded, and one composited
//! region drawn by someone else: the 3D viewport). Also the panel painter
//! that routes egui's meshes through [`crate::gpu::UiPainter`].
//!
//! Its interface is narrow: the region's owner registers the region's
//! rectangle each frame ([`register_region`]), gives at install a way to
//! find the region's state among egui-wgpu's callback resources
//! ([`RegionSource`]), and that state says its revision and how to copy
//! its image in ([`CompositedRegion`]). The cache knows nothing else of
//! the viewport; the viewport asks only [`composites_region`].

mod damage;
mod frame;
mod meshes;
mod paint;
mod plan;
mod resources;
mod state;

pub use damage::DamageTracker;
pub use paint::route;
pub use resources::InterfacePaintResources;
pub use state::FrameCacheStats;

use eframe::egui;
use eframe::egui_wgpu::CallbackResources;
use eframe::wgpu;

use crate::gpu::PixelRect;

/// A region of the window another paint callback renders (the 3D
/// viewport), which the cache composites when it redraws that area.
pub trait CompositedRegion: Send + Sync + 'static {
    /// Changes whenever what the region shows may have changed.
    fn revision(&self) -> u64;
    /// Copies the region's image into `pass` at `viewport_px` (x, y, width,
    /// height in pixels), within `scissor`.
    fn composite_into(&self, pass: &mut wgpu::RenderPass<'_>, viewport_px: [f32; 4], scissor: PixelRect);
}

/// Finds the region's state among egui-wgpu's callback resources.
pub type RegionSource = fn(&CallbackResources) -> Option<&dyn CompositedRegion>;

fn region_id() -> egui::Id {
    egui::Id::unique("phongmix composited region")
}

/// Registers this frame's composited region: the paint callback at exactly
/// `rect` is the region's, and the cache composites it itself.
pub fn register_region(ctx: &egui::Context, rect: egui::Rect) {
    let frame_nr = ctx.cumulative_frame_nr();
    ctx.data_mut(|data| data.insert_temp(region_id(), (frame_nr, rect)));
}

/// The rectangle registered this frame, if the region was shown.
fn region_rect(ctx: &egui::Context) -> Option<egui::Rect> {
    let frame_nr = ctx.cumulative_frame_nr();
    ctx.data(|data| data.get_temp::<(u64, egui::Rect)>(region_id()))
        .and_then(|(nr, rect)| (nr == frame_nr).then_some(rect))
}

/// Whether the cache composites the region in frame `frame_nr` (the
/// region's own callback then paints nothing).
pub fn composites_region(resources: &CallbackResources, frame_nr: u64) -> bool {
    resources.get::<InterfacePaintResources>().is_some_and(|p| p.composites_region(frame_nr))
}
