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

use std::ops::Range;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use eframe::egui::{self, epaint};
use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor};
use eframe::wgpu;

use crate::gpu::{UiDraw, UiFrame, UiPainter, UiShading};

/// The painter, kept in egui-wgpu's callback resources, and which frame's
/// geometry it holds.
pub struct InterfacePaintResources {
    painter: UiPainter,
    uploaded: u64,
}

impl InterfacePaintResources {
    /// Creates the painter for egui's target format and registers it.
    pub fn install(render_state: &egui_wgpu::RenderState) {
        let painter = UiPainter::new(&render_state.device, render_state.target_format);
        render_state.renderer.write().callback_resources.insert(Self { painter, uploaded: 0 });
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
            paint.painter.draw(pass, &self.frame, self.draws.clone(), info.screen_size_px, info.pixels_per_point);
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
pub fn route(ctx: &egui::Context, render_state: &egui_wgpu::RenderState) -> bool {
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
    let mut frame = UiFrame::default();
    let mut runs = Vec::new();
    let layers: Vec<egui::LayerId> = ctx.memory(|m| m.layer_ids().collect());
    for layer in layers {
        if ctx.layer_transform_to_global(layer).is_some_and(|t| t != egui::emath::TSTransform::IDENTITY) {
            continue;
        }
        let mut shapes: Vec<epaint::ClippedShape> =
            ctx.graphics(|g| g.get(layer).map(|list| list.all_entries().cloned().collect()).unwrap_or_default());
        for range in runs_between_callbacks(&shapes) {
            // Moved out of the copy (each shape is tessellated once).
            let run = shapes[range.clone()].iter_mut().map(|s| std::mem::replace(s, noop_shape())).collect();
            let primitives = ctx.tessellate(run, ctx.pixels_per_point());
            let first = frame.draws.len();
            if !add_meshes(&mut frame, primitives, ctx, &renderer, &mut textures) {
                return false;
            }
            runs.push(PlannedRun { layer, shapes: range, draws: first..frame.draws.len() });
        }
    }
    drop(renderer);
    if textures.missing {
        ctx.request_repaint();
    }
    replace_runs(ctx, runs, frame);
    true
}

/// This frame's texture situation: phongmix's own copy of egui's font
/// atlas when egui-wgpu's is not current, and whether a mesh was held back.
struct FrameTextures {
    own_font: Option<wgpu::BindGroup>,
    missing: bool,
}

fn noop_shape() -> epaint::ClippedShape {
    epaint::ClippedShape::new(egui::Rect::NOTHING, epaint::Shape::Noop)
}

/// The index ranges of the shapes between paint callbacks (callbacks stay
/// with egui, which runs them in order).
fn runs_between_callbacks(shapes: &[epaint::ClippedShape]) -> Vec<Range<usize>> {
    let mut runs = Vec::new();
    let mut start = 0;
    for (i, clipped) in shapes.iter().enumerate() {
        if matches!(clipped.shape, epaint::Shape::Callback(_)) {
            if i > start {
                runs.push(start..i);
            }
            start = i + 1;
        }
    }
    if shapes.len() > start {
        runs.push(start..shapes.len());
    }
    runs
}

/// Appends the meshes of `primitives` to `frame`, holding back those whose
/// texture is not on the GPU yet; false for a primitive egui must draw (a
/// callback inside a shape).
fn add_meshes(
    frame: &mut UiFrame,
    primitives: Vec<epaint::ClippedPrimitive>,
    ctx: &egui::Context,
    renderer: &egui_wgpu::Renderer,
    textures: &mut FrameTextures,
) -> bool {
    for epaint::ClippedPrimitive { clip_rect, primitive } in primitives {
        let epaint::Primitive::Mesh(mesh) = primitive else { return false };
        if mesh.indices.is_empty() {
            continue;
        }
        let own = (mesh.texture_id == egui::TextureId::default()).then(|| textures.own_font.clone()).flatten();
        let Some(texture) = own.or_else(|| current_texture(ctx, renderer, mesh.texture_id)) else {
            textures.missing = true;
            continue;
        };
        let base_vertex = (frame.vertices.len() / crate::gpu::UI_VERTEX_SIZE) as i32;
        let first = frame.indices.len() as u32;
        frame.vertices.extend_from_slice(bytemuck::cast_slice(&mesh.vertices));
        frame.indices.extend_from_slice(&mesh.indices);
        for (indices, shading) in shading_runs(&mesh) {
            frame.draws.push(UiDraw {
                clip: [clip_rect.min.x, clip_rect.min.y, clip_rect.max.x, clip_rect.max.y],
                texture: texture.clone(),
                indices: first + indices.start as u32..first + indices.end as u32,
                base_vertex,
                shading,
            });
        }
    }
    true
}

/// Fills smaller than this (square points) stay in the textured draw
/// around them: a draw call costs more than it saves below about a tile.
const MIN_FILL_AREA: f32 = 64.0 * 64.0;

/// How one triangle can be shaded: with the texture, or (only egui's
/// white texel sampled) as a fill, opaque when every corner is.
fn triangle_shading(corners: &[&epaint::Vertex; 3]) -> UiShading {
    if corners.iter().any(|v| v.uv != epaint::WHITE_UV) {
        UiShading::Textured
    } else if corners.iter().all(|v| v.color.a() == 255) {
        UiShading::OpaqueFill
    } else {
        UiShading::Fill
    }
}

/// The mesh's indices as consecutive runs (in painting order) with the
/// pipeline each is drawn with: large runs of fill triangles skip the
/// texture fetch (and, when opaque, the blend); small ones stay textured.
fn shading_runs(mesh: &epaint::Mesh) -> Vec<(Range<usize>, UiShading)> {
    let mut raw: Vec<(Range<usize>, UiShading, f32)> = Vec::new();
    for (t, triangle) in mesh.indices.chunks_exact(3).enumerate() {
        let corner = |k: usize| mesh.vertices.get(triangle[k] as usize);
        let (shading, corners) = match (corner(0), corner(1), corner(2)) {
            (Some(a), Some(b), Some(c)) => (triangle_shading(&[a, b, c]), Some([a, b, c])),
            _ => (UiShading::Textured, None),
        };
        let area = match (shading, corners) {
            (UiShading::Fill | UiShading::OpaqueFill, Some([a, b, c])) => triangle_area(a.pos, b.pos, c.pos),
            _ => 0.0,
        };
        match raw.last_mut() {
            Some((range, run, run_area)) if *run == shading => {
                range.end = 3 * t + 3;
                *run_area += area;
            }
            _ => raw.push((3 * t..3 * t + 3, shading, area)),
        }
    }
    let mut runs: Vec<(Range<usize>, UiShading)> = Vec::new();
    for (range, shading, area) in raw {
        let shading = if area >= MIN_FILL_AREA { shading } else { UiShading::Textured };
        match runs.last_mut() {
            Some((last, run)) if *run == shading => last.end = range.end,
            _ => runs.push((range, shading)),
        }
    }
    runs
}

fn triangle_area(a: egui::Pos2, b: egui::Pos2, c: egui::Pos2) -> f32 {
    0.5 * ((b - a).x * (c - a).y - (b - a).y * (c - a).x).abs()
}

/// egui-wgpu's bind group for `id`, if it is uploaded and will not be
/// re-made at another size before this frame is drawn.
fn current_texture(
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
    static SERIAL: AtomicU64 = AtomicU64::new(1);
    let serial = SERIAL.fetch_add(1, Ordering::Relaxed);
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
        let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(10.0, 10.0));
        let plain = || epaint::ClippedShape::new(rect, epaint::Shape::rect_filled(rect, 0.0, egui::Color32::RED));
        let callback = || {
            let callback = epaint::PaintCallback { rect, callback: std::sync::Arc::new(()) };
            epaint::ClippedShape::new(rect, epaint::Shape::Callback(callback))
        };
        let shapes = [plain(), plain(), callback(), plain(), callback(), callback()];
        assert_eq!(super::runs_between_callbacks(&shapes), vec![0..2, 3..4]);
        assert_eq!(super::runs_between_callbacks(&[callback()]), Vec::<std::ops::Range<usize>>::new());
        assert_eq!(super::runs_between_callbacks(&[plain()]), vec![0..1]);
    }

    #[test]
    fn large_fills_skip_the_texture_and_opaque_ones_the_blend() {
        use crate::gpu::UiShading;
        let rect = |size: f32| egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(size, size));
        let runs = |build: &dyn Fn(&mut epaint::Mesh)| {
            let mut mesh = epaint::Mesh::default();
            build(&mut mesh);
            super::shading_runs(&mesh).into_iter().map(|(_, s)| s).collect::<Vec<_>>()
        };
        assert_eq!(runs(&|m| m.add_colored_rect(rect(200.0), egui::Color32::RED)), vec![UiShading::OpaqueFill]);
        let translucent = egui::Color32::from_rgba_premultiplied(100, 0, 0, 100);
        assert_eq!(runs(&|m| m.add_colored_rect(rect(200.0), translucent)), vec![UiShading::Fill]);
        assert_eq!(runs(&|m| m.add_colored_rect(rect(10.0), egui::Color32::RED)), vec![UiShading::Textured]);
        // A glyph-like textured quad between two panels keeps the order.
        let order = runs(&|m| {
            m.add_colored_rect(rect(200.0), egui::Color32::RED);
            let uv = egui::Rect::from_min_max(egui::pos2(0.1, 0.1), egui::pos2(0.2, 0.2));
            m.add_rect_with_uv(rect(8.0), uv, egui::Color32::WHITE);
            m.add_colored_rect(rect(300.0), egui::Color32::BLUE);
        });
        assert_eq!(order, vec![UiShading::OpaqueFill, UiShading::Textured, UiShading::OpaqueFill]);
    }
}
