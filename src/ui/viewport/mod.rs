//! The 3D viewport: an egui_wgpu paint callback that draws the scene with
//! the shared `Renderer` into its own color + depth target in `prepare`, then
//! copies it into egui's pass in `paint`. Also the orbit-camera input.

pub(in crate::ui) mod auto_view;
pub(in crate::ui) mod light_gizmo;
pub(in crate::ui) mod view_controls;
use std::sync::Arc;

use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor};
use eframe::{egui, wgpu};

use crate::ui::frame_cache::{self, CompositedRegion};
use crate::ui::viewport::view_controls::ViewTool;

use crate::geometry::ShapeMesh;
use crate::gpu::{COLOR_FORMAT, RenderStats, RenderTarget, Renderer, Specialization};
use crate::gpu::{Composite, PixelRect, ViewBackground};
use crate::mask::{SceneTextures, TexturesRevision};
use crate::scene::{Scene, Shape};
use crate::shading::Features;

/// What was last drawn into the target, to skip frames nothing changed.
#[derive(Clone, PartialEq)]
struct Drawn {
    scene: Scene,
    /// The revision of the images drawn.
    textures: TexturesRevision,
    size: (u32, u32),
    /// The shape of the mesh drawn (the previous one while a new one builds).
    mesh_shape: Option<Shape>,
}

/// A snapshot of the viewport renderer for the status bar.
pub struct ViewportStatus {
    /// Work counters.
    pub stats: RenderStats,
    /// The last GPU error (e.g. a mesh beyond the device's limits), if any.
    pub error: Option<String>,
    /// The effects the current pipeline simulates.
    pub features: Option<Features>,
    /// Vertices and triangles of the mesh drawn.
    pub drawn_mesh: Option<(usize, usize)>,
}

/// GPU state of the viewport, kept in egui_wgpu's callback resources.
pub struct ViewportResources {
    renderer: Renderer,
    target: Option<RenderTarget>,
    composite: Composite,
    drawn: Option<Drawn>,
    error: Option<String>,
    /// Changes whenever what the composite shows may have changed (a new
    /// image, target or background): the frame cache redraws the viewport then.
    image_revision: u64,
    background: ViewBackground,
}

impl ViewportResources {
    /// Creates the resources and registers them with egui's renderer.
    pub fn install(render_state: &egui_wgpu::RenderState) {
        let mut renderer = Renderer::new(&render_state.device, &render_state.queue);
        // Alpha 0 where nothing is drawn: the composite puts the chosen background there.
        renderer.set_transparent_background(true);
        let resources = Self {
            renderer,
            target: None,
            composite: Composite::new(&render_state.device, render_state.target_format),
            drawn: None,
            error: None,
            image_revision: 0,
            background: ViewBackground::Dark,
        };
        render_state.renderer.write().callback_resources.insert(resources);
    }

    /// The size in pixels of the target the scene was last drawn into
    /// (smaller than the viewport while the camera moves on a software GPU).
    pub fn target_size(&self) -> Option<(u32, u32)> {
        self.drawn.as_ref().map(|d| d.size)
    }

    /// The renderer's work counters.
    pub fn stats(&self) -> RenderStats {
        self.renderer.stats()
    }

    /// What the status bar shows about the viewport's renderer.
    pub fn status(&self) -> ViewportStatus {
        ViewportStatus {
            stats: self.renderer.stats(),
            error: self.error.clone(),
            features: self.renderer.features(),
            drawn_mesh: self.renderer.drawn_mesh(),
        }
    }

    /// Switches between scene-specialized pipelines and the full shader; redraws.
    pub fn set_specialization(&mut self, specialization: Specialization) {
        self.renderer.set_specialization(specialization);
        self.drawn = None;
    }

    fn draw(&mut self, device: &wgpu::Device, encoder: &mut wgpu::CommandEncoder, frame: &ViewportCallback) {
        self.composite.set_background(device, frame.background);
        if self.background != frame.background {
            self.background = frame.background;
            self.image_revision += 1;
        }
        let drawn = Drawn {
            scene: frame.scene.clone(),
            textures: frame.textures.revision(),
            size: frame.size,
            mesh_shape: frame.mesh.as_ref().map(|m| m.shape.clone()),
        };
        if self.drawn.as_ref() == Some(&drawn) {
            return;
        }
        let samples = frame.scene.quality.msaa;
        if !self.target.as_ref().is_some_and(|t| t.matches(frame.size, COLOR_FORMAT, samples)) {
            self.target = None;
            match RenderTarget::new(device, frame.size, COLOR_FORMAT, samples) {
                Ok(target) => {
                    self.composite.set_source(device, &target.color_view);
                    self.image_revision += 1;
                    self.target = Some(target);
                }
                Err(e) => {
                    self.error = Some(e.to_string());
                    return;
                }
            }
        }
        let Some(target) = &self.target else { return };
        match self.renderer.prepare_with(&frame.scene, frame.textures.layers(), target, frame.mesh.clone()) {
            Ok(prepared) => {
                self.renderer.encode(encoder, target, &prepared);
                self.image_revision += 1;
                self.error = prepared.stale_mesh.map(|e| format!("{e}; the last mesh that fits stays on screen"));
                self.drawn = Some(drawn);
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }
}

impl CompositedRegion for ViewportResources {
    /// Changes whenever what the composite shows may have changed.
    fn revision(&self) -> u64 {
        self.image_revision
    }

    /// Draws the scene's image into `pass` (not egui's: the frame cache's)
    /// at `viewport_px` (x, y, width, height), within `scissor`.
    fn composite_into(&self, pass: &mut wgpu::RenderPass<'_>, viewport_px: [f32; 4], scissor: PixelRect) {
        let [x, y, width, height] = viewport_px;
        pass.set_viewport(x, y, width, height, 0.0, 1.0);
        pass.set_scissor_rect(scissor[0], scissor[1], scissor[2], scissor[3]);
        self.composite.draw(pass);
    }
}

/// Where the frame cache finds the viewport's state (its composited region).
pub fn composited_region(resources: &egui_wgpu::CallbackResources) -> Option<&dyn CompositedRegion> {
    resources.get::<ViewportResources>().map(|v| v as &dyn CompositedRegion)
}

/// One frame's request: the scene to show, its images, the shape's shared
/// mesh (None: the renderer builds its own) and the size in pixels.
pub struct ViewportCallback {
    scene: Scene,
    textures: SceneTextures,
    mesh: Option<Arc<ShapeMesh>>,
    size: (u32, u32),
    background: ViewBackground,
    /// egui's frame number: the frame cache composites this frame itself.
    frame_nr: u64,
}

impl CallbackTrait for ViewportCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        _queue: &wgpu::Queue,
        _screen: &ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(viewport) = resources.get_mut::<ViewportResources>() {
            viewport.draw(device, encoder, self);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        let cached = frame_cache::composites_region(resources, self.frame_nr);
        if let Some(viewport) = resources.get::<ViewportResources>()
            && !cached
        {
            viewport.composite.draw(pass);
        }
    }
}

/// How the viewport is drawn: the tool, the background and how many times
/// smaller it renders while the camera moves.
pub struct ViewSettings {
    /// What a left drag does.
    pub tool: ViewTool,
    /// What shows behind the surface.
    pub background: ViewBackground,
    /// 1: full resolution while moving; 2: half (upscaled by the composite).
    pub moving_divisor: u32,
    /// What Auto chose for the view (applied to the scene drawn).
    pub plan: crate::geometry::auto::ViewPlan,
}

/// Shows the scene in the remaining space with the camera controls of
/// [`crate::ui::viewport::view_controls`]. Returns the viewport's response.
pub fn show(
    ui: &mut egui::Ui,
    scene: &mut Scene,
    textures: &SceneTextures,
    mesh: Option<Arc<ShapeMesh>>,
    view: &ViewSettings,
) -> egui::Response {
    let (rect, response) = ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
    let response = response.accessible_name("3D viewport");
    let aspect = rect.width() / rect.height().max(1.0);
    // The scene is painted first (the slot is filled below, once the camera
    // has moved), the lights' handles on top; their drag is not an orbit.
    let slot = ui.painter().add(egui::Shape::Noop);
    let mut selected = crate::ui::panels::lights::selected(ui.ctx(), scene.lights.len());
    light_gizmo::show(ui, rect, scene, &mut selected);
    crate::ui::panels::lights::select(ui.ctx(), selected);
    let moving = view_controls::camera_input(ui, &response, scene, view.tool, aspect);
    // While the camera moves the target may be smaller; the composite
    // scales it up, and the first still frame is full size again.
    let pixels = ui.ctx().pixels_per_point() / if moving { view.moving_divisor.max(1) as f32 } else { 1.0 };
    let size = ((rect.width() * pixels).round().max(1.0) as u32, (rect.height() * pixels).round().max(1.0) as u32);
    let background = view.background;
    let textures = textures.clone();
    let drawn = if crate::geometry::auto::has_auto(scene) {
        crate::geometry::auto::resolve(scene, &view.plan)
    } else {
        scene.clone()
    };
    let frame_nr = ui.ctx().cumulative_frame_nr();
    if frame_nr < SCENE_FIRST_FRAME {
        // The window's first frame shows the panels at once; the scene's
        // shaders (a software GPU compiles them on first use, 0.1 s and
        // more) are first used by the next frame.
        ui.painter().set(slot, egui::Shape::rect_filled(rect, 0.0, first_frame_fill(background)));
        ui.ctx().request_repaint();
        return response;
    }
    let callback = ViewportCallback { scene: drawn, textures, mesh, size, background, frame_nr };
    frame_cache::register_region(ui.ctx(), rect);
    ui.painter().set(slot, egui_wgpu::Callback::new_paint_callback(rect, callback));
    response
}

/// egui's number of the first frame that draws the scene (the one before
/// shows the panels only, so the window is up sooner).
pub(in crate::ui) const SCENE_FIRST_FRAME: u64 = 1;

/// What the viewport shows before its first image: the background's tone.
fn first_frame_fill(background: ViewBackground) -> egui::Color32 {
    let grey = |v: f32| (v * 255.0).round() as u8;
    match background {
        ViewBackground::Dark => {
            let [r, g, b] = [crate::scene::BACKGROUND.x, crate::scene::BACKGROUND.y, crate::scene::BACKGROUND.z];
            egui::Color32::from_rgb(grey(r), grey(g), grey(b))
        }
        ViewBackground::Light => egui::Color32::from_rgb(209, 212, 217),
        ViewBackground::Checker => egui::Color32::from_gray(133),
    }
}
