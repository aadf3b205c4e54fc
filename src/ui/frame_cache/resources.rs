//! The painter's resources in egui-wgpu's callback resources: the panel
//! painter, which frame's geometry it holds, the frame cache (where it
//! runs) and where the composited region's state is.

use eframe::egui;
use eframe::egui_wgpu;
use eframe::wgpu;

use super::state::{FrameCacheState, FrameCacheStats};
use crate::gpu::UiPainter;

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

#[cfg(test)]
mod tests {
    #[test]
    fn the_frame_cache_runs_on_software_adapters_unless_told_otherwise() {
        use super::frame_cache_wanted as wanted;
        use std::ffi::OsStr;
        assert!(wanted(None, true) && !wanted(None, false), "by default: software adapters only");
        assert!(!wanted(Some(OsStr::new("off")), true));
        assert!(wanted(Some(OsStr::new("on")), false));
        assert!(wanted(Some(OsStr::new("maybe")), true) && !wanted(Some(OsStr::new("maybe")), false));
    }
}
