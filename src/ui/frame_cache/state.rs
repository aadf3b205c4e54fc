//! The frame cache's kept state: the window it keeps, the textures egui
//! uploaded since the last frame drawn, and what its redraws cost.

use std::collections::HashSet;
use std::sync::{Arc, Mutex};

use eframe::egui::{self, FullOutput};
use eframe::egui_wgpu;

use crate::gpu::{FrameCache, PixelRect};

/// Above this share of the window a redraw covers the whole window (one
/// area costs less than many overlapping ones).
const WHOLE_WINDOW_SHARE: f32 = 0.6;

/// The kept window and what the painter knows about what it holds.
pub struct FrameCacheState {
    pub(super) cache: FrameCache,
    /// The textures egui uploaded since the last frame drawn.
    pub(super) uploads: Arc<Mutex<HashSet<egui::TextureId>>>,
    /// The composited region's revision the kept window shows.
    pub(super) region_revision: Option<u64>,
    /// The screen of the frame being painted (from `prepare`).
    pub(super) screen: ([u32; 2], f32),
    /// egui's frame number of the frame being painted through the cache.
    pub(super) drawing_frame: Option<u64>,
    /// Above this share of the window a redraw covers all of it.
    pub(super) whole_window_share: f32,
    /// What the redraws cost so far.
    pub(super) stats: FrameCacheStats,
}

/// How much of the window the frame cache has redrawn.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameCacheStats {
    /// Frames drawn into the kept window.
    pub frames: u64,
    /// Of those, the frames redrawn whole.
    pub whole: u64,
    /// The share of the window the last frame redrew (0 to 1).
    pub last_share: f32,
}

impl FrameCacheStats {
    pub(super) fn record(&mut self, areas: &[PixelRect], size: [u32; 2]) {
        let window = (size[0] as f32 * size[1] as f32).max(1.0);
        let redrawn: f32 = areas.iter().map(|a| a[2] as f32 * a[3] as f32).sum();
        self.frames += 1;
        self.whole += u64::from(areas == [[0, 0, size[0], size[1]]]);
        self.last_share = redrawn / window;
    }
}

impl FrameCacheState {
    /// The cache for egui's target format; watches `ctx`'s texture uploads.
    pub fn install(render_state: &egui_wgpu::RenderState, ctx: &egui::Context) -> Self {
        let uploads = Arc::new(Mutex::new(HashSet::new()));
        ctx.add_plugin(TextureWatch { uploads: Arc::clone(&uploads) });
        Self {
            cache: FrameCache::new(&render_state.device, render_state.target_format, window_clear_color()),
            uploads,
            region_revision: None,
            screen: ([0, 0], 1.0),
            drawing_frame: None,
            whole_window_share: WHOLE_WINDOW_SHARE,
            stats: FrameCacheStats::default(),
        }
    }
}

/// eframe's default clear colour (the editor keeps it): what the kept
/// window holds where egui paints nothing.
pub fn window_clear_color() -> [f32; 4] {
    egui::Color32::from_rgba_unmultiplied(12, 12, 12, 180).to_normalized_gamma_f32()
}

/// Records which textures each frame uploads (a texture changed in place
/// keeps its id, so the shapes that show it look unchanged).
struct TextureWatch {
    uploads: Arc<Mutex<HashSet<egui::TextureId>>>,
}

impl egui::Plugin for TextureWatch {
    fn debug_name(&self) -> &'static str {
        "phongmix frame cache: texture uploads"
    }

    fn output_hook(&mut self, _ctx: &egui::Context, output: &mut FullOutput) {
        if let Ok(mut uploads) = self.uploads.lock() {
            uploads.extend(output.textures_delta.set.keys().copied());
        }
    }
}
