//! The view room: the adapter and what the GPU side of the editor keeps
//! (the viewport's resources, the interface painter and its frame cache),
//! what Auto chose for the view, the window title and the panels' layout
//! for the window's width. Its switches and counters for tests and
//! comparisons are in [`crate::ui::windows::debug`].

use eframe::{egui, egui_wgpu};

use crate::geometry::MeshCache;
use crate::ui::frame_cache;
use crate::ui::session::Session;
use crate::ui::viewport::ViewportResources;
use crate::ui::viewport::auto_view::AutoView;
use crate::ui::{FRAME_LOG_VAR, UI_PAINTER_VAR};

/// Below this window width (points) the right panel starts folded away.
const NARROW_WINDOW: f32 = 1000.0;

/// The view room's state.
pub(in crate::ui) struct Screen {
    pub(in crate::ui) render_state: Option<egui_wgpu::RenderState>,
    /// The adapter is a CPU rasterizer (e.g. Mesa's lavapipe).
    pub(in crate::ui) software_adapter: bool,
    /// Whether the panels are painted by [`crate::gpu::UiPainter`].
    pub(in crate::ui) interface_painter: bool,
    /// Frames whose panels [`crate::gpu::UiPainter`] painted.
    pub(in crate::ui) frames_through_painter: u64,
    /// Frames it was on for but had to leave to egui-wgpu's pipeline.
    pub(in crate::ui) frames_left_to_egui: u64,
    /// What the frame cache last painted (to redraw only what changed).
    frame_damage: frame_cache::DamageTracker,
    /// False: the frame cache redraws every frame whole (for comparisons).
    pub(in crate::ui) partial_redraws: bool,
    /// The viewport draws with the unspecialized shader.
    pub(in crate::ui) full_shader: bool,
    /// What Auto tessellation and filtering chose for the view.
    pub(in crate::ui) auto_view: AutoView,
    /// The window title as last sent.
    pub(in crate::ui) title: String,
    /// Whether the window was narrower than [`NARROW_WINDOW`] last frame.
    was_narrow: bool,
    /// The right panel was folded because the window became narrow.
    browser_folded_for_width: bool,
    frame_log: Option<std::fs::File>,
}

impl Screen {
    /// The view room for the window eframe created, installing the
    /// viewport's and the frame cache's GPU resources.
    pub(in crate::ui) fn new(cc: &eframe::CreationContext<'_>) -> Self {
        if let Some(render_state) = &cc.wgpu_render_state {
            ViewportResources::install(render_state);
            frame_cache::InterfacePaintResources::install(
                render_state,
                &cc.egui_ctx,
                crate::ui::viewport::composited_region,
            );
        }
        let software_adapter = cc
            .wgpu_render_state
            .as_ref()
            .is_some_and(|s| s.adapter.get_info().device_type == eframe::wgpu::DeviceType::Cpu);
        Self {
            render_state: cc.wgpu_render_state.clone(),
            software_adapter,
            interface_painter: std::env::var_os(UI_PAINTER_VAR).is_none_or(|v| v != "egui"),
            frames_through_painter: 0,
            frames_left_to_egui: 0,
            frame_damage: frame_cache::DamageTracker::default(),
            partial_redraws: true,
            full_shader: false,
            auto_view: AutoView::default(),
            title: String::new(),
            was_narrow: false,
            browser_folded_for_width: false,
            frame_log: std::env::var_os(FRAME_LOG_VAR).and_then(|p| std::fs::File::create(p).ok()),
        }
    }

    /// `f` of the viewport's GPU resources, once installed.
    pub(in crate::ui) fn with_viewport<T>(&self, f: impl FnOnce(&ViewportResources) -> T) -> Option<T> {
        let state = self.render_state.as_ref()?;
        let renderer = state.renderer.read();
        renderer.callback_resources.get::<ViewportResources>().map(f)
    }

    /// Vertices and triangles of the mesh on screen (the renderer's, else the cache's).
    pub(in crate::ui) fn drawn_mesh(&self, meshes: &MeshCache) -> Option<(usize, usize)> {
        self.with_viewport(|v| v.status().drawn_mesh)
            .flatten()
            .or_else(|| meshes.current().map(|m| (m.mesh.vertex_count(), m.mesh.triangle_count())))
    }

    /// The viewport's last drawing problem (a mesh beyond the device's limits), if any.
    pub(in crate::ui) fn render_problem(&self) -> Option<String> {
        self.with_viewport(|v| v.status().error).flatten()
    }

    /// Writes this frame's CPU time to the frame log, when one is kept,
    /// with how many scene images the viewport has drawn so far (a frame
    /// that changes nothing in the scene draws none).
    pub(in crate::ui) fn log_frame(&mut self, frame: &eframe::Frame) {
        let Some(cpu) = frame.info().cpu_usage.filter(|_| self.frame_log.is_some()) else { return };
        let images = self.with_viewport(|v| v.status().stats.frames).unwrap_or(0);
        if let Some(log) = &mut self.frame_log {
            use std::io::Write;
            let _ = writeln!(log, "{:.3} {images}", cpu * 1000.0);
        }
    }

    /// Entering a narrow window folds the right panel away (the user can
    /// open it again); the viewport keeps about half the width. Leaving it
    /// unfolds what it folded, and each panel keeps a width of its own in
    /// narrow and in wide windows (returned: whether this one is narrow), so
    /// a window shrunk and widened again gets back the panels it had.
    pub(in crate::ui) fn fold_for_width(&mut self, width: f32, session: &mut Session) -> bool {
        let narrow = width < NARROW_WINDOW;
        if narrow && !self.was_narrow && session.show_browser {
            session.show_browser = false;
            self.browser_folded_for_width = true;
        } else if !narrow && self.was_narrow && std::mem::take(&mut self.browser_folded_for_width) {
            session.show_browser = true;
        }
        self.was_narrow = narrow;
        narrow
    }

    /// Sends the window title when it changed.
    pub(in crate::ui) fn set_title(&mut self, ctx: &egui::Context, title: String) {
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }

    /// Hands the frame's panels to the interface painter and its frame
    /// cache (which redraws only what changed), counting where they went.
    pub(in crate::ui) fn route_interface(&mut self, ctx: &egui::Context) {
        let Some(render_state) = &self.render_state else { return };
        if !self.interface_painter {
            return;
        }
        if !self.partial_redraws {
            self.frame_damage.reset();
        }
        match frame_cache::route(ctx, render_state, &mut self.frame_damage) {
            true => self.frames_through_painter += 1,
            false => self.frames_left_to_egui += 1,
        }
    }
}
