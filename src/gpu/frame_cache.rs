//! The editor's whole window kept in a texture between frames, so a frame
//! redraws only what changed (see `ui::frame_damage`) and then copies the
//! window to the screen in one pass (`shaders/frame_cache.wgsl`: on
//! llvmpipe that copy takes its linear rasterizer, a memcpy per row).

use eframe::wgpu;

use super::layout;

/// A rectangle in whole pixels: x, y, width, height (a scissor rectangle).
pub type PixelRect = [u32; 4];

/// The overlap of two pixel rectangles (None when they do not overlap).
pub fn intersect(a: PixelRect, b: PixelRect) -> Option<PixelRect> {
    let (x0, y0) = (a[0].max(b[0]), a[1].max(b[1]));
    let (x1, y1) = ((a[0] + a[2]).min(b[0] + b[2]), (a[1] + a[3]).min(b[1] + b[3]));
    (x1 > x0 && y1 > y0).then_some([x0, y0, x1 - x0, y1 - y0])
}

/// The whole pixels of a `target_px` target that an area of points (min x,
/// min y, max x, max y) touches, one more on each side: anti-aliasing
/// feathers reach half a pixel past a shape's bounds. None: none of them.
pub fn outward_pixels(area: [f32; 4], pixels_per_point: f32, target_px: [u32; 2]) -> Option<PixelRect> {
    let [x0, y0, x1, y1] = area.map(|p| p * pixels_per_point);
    let pixel = |p: f32, limit: u32| (p.max(0.0) as u32).min(limit);
    let (left, top) = (pixel(x0.floor() - 1.0, target_px[0]), pixel(y0.floor() - 1.0, target_px[1]));
    let (right, bottom) = (pixel(x1.ceil() + 1.0, target_px[0]), pixel(y1.ceil() + 1.0, target_px[1]));
    (right > left && bottom > top).then_some([left, top, right - left, bottom - top])
}

/// The kept window and the two pipelines that use it.
pub struct FrameCache {
    format: wgpu::TextureFormat,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    copy: wgpu::RenderPipeline,
    clear: wgpu::RenderPipeline,
    kept: Option<Kept>,
}

/// The texture of one window size.
struct Kept {
    size: [u32; 2],
    view: wgpu::TextureView,
    bind_group: wgpu::BindGroup,
}

impl FrameCache {
    /// Pipelines for a window of `format`; `clear_color` is what an area
    /// holds before anything is drawn over it (egui's clear colour, as the
    /// target stores it).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, clear_color: [f32; 4]) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("frame_cache.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/frame_cache.wgsl").into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("phongmix frame cache"),
            entries: &[layout::fragment_texture(0), layout::fragment_sampler(1)],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("phongmix frame cache"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        // The clear binds nothing: the kept texture is its target.
        let clear_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("phongmix frame cache clear"),
            bind_group_layouts: &[],
            immediate_size: 0,
        });
        let [r, g, b, a] = clear_color.map(f64::from);
        let constants = [("clear_r", r), ("clear_g", g), ("clear_b", b), ("clear_a", a)];
        let copy = create_pipeline(device, &pipeline_layout, &shader, format, "fs_copy", &[]);
        let clear = create_pipeline(device, &clear_layout, &shader, format, "fs_clear", &constants);
        // Nearest, one level: every pixel takes its own texel (and llvmpipe's
        // linear path needs a single mip level).
        let sampler = device
            .create_sampler(&wgpu::SamplerDescriptor { label: Some("phongmix frame cache"), ..Default::default() });
        Self { format, layout, sampler, copy, clear, kept: None }
    }

    /// Makes the kept window `size` pixels; true when it was (re)made, and
    /// so holds nothing yet: the whole window must be drawn.
    pub fn ensure_size(&mut self, device: &wgpu::Device, size: [u32; 2]) -> bool {
        if self.kept.as_ref().is_some_and(|kept| kept.size == size) {
            return false;
        }
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("phongmix frame cache"),
            size: wgpu::Extent3d { width: size[0].max(1), height: size[1].max(1), depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("phongmix frame cache"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&view) },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&self.sampler) },
            ],
        });
        self.kept = Some(Kept { size, view, bind_group });
        true
    }

    /// A render pass onto the kept window that keeps what it holds (None
    /// before [`Self::ensure_size`]).
    pub fn begin_pass<'e>(&self, encoder: &'e mut wgpu::CommandEncoder) -> Option<wgpu::RenderPass<'e>> {
        let kept = self.kept.as_ref()?;
        Some(encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("phongmix frame cache"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &kept.view,
                resolve_target: None,
                depth_slice: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        }))
    }

    /// Empties `area` of a pass from [`Self::begin_pass`] (to the clear
    /// colour), leaving the scissor on it.
    pub fn clear_area(&self, pass: &mut wgpu::RenderPass<'_>, area: PixelRect) {
        let Some(kept) = &self.kept else { return };
        let [width, height] = kept.size.map(|s| s as f32);
        pass.set_viewport(0.0, 0.0, width, height, 0.0, 1.0);
        pass.set_scissor_rect(area[0], area[1], area[2], area[3]);
        pass.set_pipeline(&self.clear);
        pass.draw(0..6, 0..1);
    }

    /// Copies the kept window into `pass`, whose viewport is the window.
    pub fn copy_to(&self, pass: &mut wgpu::RenderPass<'static>) {
        if let Some(kept) = &self.kept {
            pass.set_pipeline(&self.copy);
            pass.set_bind_group(0, &kept.bind_group, &[]);
            pass.draw(0..6, 0..1);
        }
    }
}

fn create_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    format: wgpu::TextureFormat,
    fragment: &str,
    constants: &[(&str, f64)],
) -> wgpu::RenderPipeline {
    let entry_points = ("vs_quad", fragment);
    let target = format.into();
    layout::ScreenPipeline {
        label: "phongmix frame cache",
        layout,
        shader,
        entry_points,
        buffers: &[],
        target,
        constants,
    }
    .create(device)
}
