//! Draws the editor's own user interface (egui's tessellated meshes) with
//! `shaders/ui.wgsl`: egui's arithmetic without the unused branches that
//! make egui-wgpu's shader about 6× slower per pixel on a software
//! rasterizer. The meshes keep egui's vertex layout and egui's texture bind
//! groups; only the pipeline is ours.

use std::ops::Range;

use eframe::wgpu;

use super::frame_cache::{PixelRect, intersect, outward_pixels};
use super::layout;

/// Bytes per vertex in egui's layout: position (2 × f32), texture
/// coordinate (2 × f32), premultiplied sRGBA colour (4 × u8).
pub const UI_VERTEX_SIZE: usize = 20;

/// One draw of a frame's user interface: a clip rectangle, a texture and a
/// range of the frame's indices.
pub struct UiDraw {
    /// The clip rectangle in egui points: min x, min y, max x, max y.
    pub clip: [f32; 4],
    /// The bounding box of its triangles in egui points (as `clip`): a
    /// redraw of part of the window skips the draws outside it.
    pub bounds: [f32; 4],
    /// egui-wgpu's bind group of the texture (texture, sampler, flags).
    pub texture: wgpu::BindGroup,
    /// The indices drawn, in the frame's index list.
    pub indices: Range<u32>,
    /// Added to every index (the mesh's first vertex in the frame's list).
    pub base_vertex: i32,
    /// Which of the painter's pipelines draws it.
    pub shading: UiShading,
}

/// How a draw's fragments are shaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UiShading {
    /// Colour × texture, blended (egui's own arithmetic).
    Textured,
    /// Every vertex samples egui's white texel: the colour alone, blended.
    Fill,
    /// A [`UiShading::Fill`] whose vertices are all opaque: blending would
    /// give the source colour exactly, so it is written without reading
    /// the target.
    OpaqueFill,
}

/// All the user interface geometry of one frame, uploaded once.
#[derive(Default)]
pub struct UiFrame {
    /// Vertices in egui's layout ([`UI_VERTEX_SIZE`] bytes each).
    pub vertices: Vec<u8>,
    /// Triangle indices, relative to each draw's `base_vertex`.
    pub indices: Vec<u32>,
    /// The draws, in painting order.
    pub draws: Vec<UiDraw>,
}

/// The user interface pipeline and its growing vertex, index and screen
/// buffers (reused from frame to frame, so nothing large is re-made).
pub struct UiPainter {
    textured: wgpu::RenderPipeline,
    fill: wgpu::RenderPipeline,
    opaque_fill: wgpu::RenderPipeline,
    screen: wgpu::Buffer,
    screen_group: wgpu::BindGroup,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    texture_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    texture_flags: wgpu::Buffer,
}

impl UiPainter {
    /// The pipeline for a target of `format` (gamma-space blending as egui
    /// does; an sRGB format decodes the result).
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("ui.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/ui.wgsl").into()),
        });
        let texture_layout = egui_texture_layout(device);
        let screen_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("phongmix ui screen"),
            entries: &[layout::uniform(0, wgpu::ShaderStages::VERTEX, Some(16))],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("phongmix ui"),
            bind_group_layouts: &[Some(&screen_layout), Some(&texture_layout)],
            immediate_size: 0,
        });
        let fragment = if format.is_srgb() { "fs_linear_target" } else { "fs_gamma_target" };
        let untextured = format!("{fragment}_untextured");
        let textured = create_pipeline(device, &pipeline_layout, &shader, format, fragment, Some(BLEND));
        let fill = create_pipeline(device, &pipeline_layout, &shader, format, &untextured, Some(BLEND));
        let opaque_fill = create_pipeline(device, &pipeline_layout, &shader, format, &untextured, None);
        let screen = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("phongmix ui screen"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let screen_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("phongmix ui screen"),
            layout: &screen_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: screen.as_entire_binding() }],
        });
        let vertices = geometry_buffer(device, wgpu::BufferUsages::VERTEX, 1 << 16);
        let indices = geometry_buffer(device, wgpu::BufferUsages::INDEX, 1 << 16);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("phongmix ui texture"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let texture_flags = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("phongmix ui texture flags (unused)"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM,
            mapped_at_creation: false,
        });
        Self {
            textured,
            fill,
            opaque_fill,
            screen,
            screen_group,
            vertices,
            indices,
            texture_layout,
            sampler,
            texture_flags,
        }
    }

    /// Uploads `frame`'s geometry and the screen size (in points), growing
    /// the buffers (to the next power of two) only when the frame needs more.
    pub fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, frame: &UiFrame, screen_points: [f32; 2]) {
        let size = [screen_points[0], screen_points[1], 0.0, 0.0];
        queue.write_buffer(&self.screen, 0, bytemuck::cast_slice(&size));
        let index_bytes: &[u8] = bytemuck::cast_slice(&frame.indices);
        grow(device, &mut self.vertices, wgpu::BufferUsages::VERTEX, frame.vertices.len());
        grow(device, &mut self.indices, wgpu::BufferUsages::INDEX, index_bytes.len());
        // Whole vertices (20 bytes) and u32 indices: always wgpu's 4-byte multiple.
        super::mesh_buffers::write(queue, &self.vertices, &frame.vertices);
        super::mesh_buffers::write(queue, &self.indices, index_bytes);
    }

    /// A bind group (egui's layout) of a new `size` texture holding `rgba`
    /// (premultiplied sRGBA bytes, as egui's images): for egui's font atlas
    /// on the frames before egui-wgpu has uploaded it, so egui-wgpu's own
    /// pipeline never has to be compiled (a third of a second on llvmpipe).
    pub fn texture_bind_group(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        size: [u32; 2],
        rgba: &[u8],
    ) -> wgpu::BindGroup {
        let extent = wgpu::Extent3d { width: size[0].max(1), height: size[1].max(1), depth_or_array_layers: 1 };
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("phongmix ui texture"),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        if rgba.len() == 4 * size[0] as usize * size[1] as usize && !rgba.is_empty() {
            let layout =
                wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(4 * size[0]), rows_per_image: None };
            queue.write_texture(texture.as_image_copy(), rgba, layout, extent);
        }
        let view = texture.create_view(&Default::default());
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("phongmix ui texture"),
            layout: &self.texture_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&view) },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&self.sampler) },
                wgpu::BindGroupEntry { binding: 2, resource: self.texture_flags.as_entire_binding() },
            ],
        })
    }

    /// Records `frame.draws[draws]` into `pass` (a target of `target_px`
    /// pixels at `pixels_per_point`), each clipped to its rectangle and,
    /// given `within`, to that area of the target (draws outside it are
    /// skipped).
    pub fn draw(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &UiFrame,
        draws: Range<usize>,
        (target_px, pixels_per_point): ([u32; 2], f32),
        within: Option<PixelRect>,
    ) {
        pass.set_viewport(0.0, 0.0, target_px[0] as f32, target_px[1] as f32, 0.0, 1.0);
        pass.set_bind_group(0, &self.screen_group, &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        let mut shading = None;
        for draw in frame.draws.get(draws).unwrap_or_default() {
            let Some(clip) = scissor(draw.clip, pixels_per_point, target_px) else { continue };
            let clip = match within {
                None => clip,
                Some(area) => {
                    let touches = outward_pixels(draw.bounds, pixels_per_point, target_px)
                        .and_then(|bounds| intersect(bounds, area))
                        .is_some();
                    match intersect(clip, area) {
                        Some(clip) if touches => clip,
                        _ => continue,
                    }
                }
            };
            let [x, y, width, height] = clip;
            if shading != Some(draw.shading) {
                pass.set_pipeline(match draw.shading {
                    UiShading::Textured => &self.textured,
                    UiShading::Fill => &self.fill,
                    UiShading::OpaqueFill => &self.opaque_fill,
                });
                shading = Some(draw.shading);
            }
            pass.set_scissor_rect(x, y, width, height);
            pass.set_bind_group(1, &draw.texture, &[]);
            pass.draw_indexed(draw.indices.clone(), draw.base_vertex, 0..1);
        }
    }
}

/// The clip rectangle in whole pixels inside the target (as egui-wgpu
/// rounds it); None when nothing of it is inside.
pub fn scissor(clip: [f32; 4], pixels_per_point: f32, target_px: [u32; 2]) -> Option<[u32; 4]> {
    let pixel = |points: f32, limit: u32| ((points * pixels_per_point).round().max(0.0) as u32).min(limit);
    let (x0, y0) = (pixel(clip[0], target_px[0]), pixel(clip[1], target_px[1]));
    let (x1, y1) = (pixel(clip[2], target_px[0]).max(x0), pixel(clip[3], target_px[1]).max(y0));
    (x1 > x0 && y1 > y0).then_some([x0, y0, x1 - x0, y1 - y0])
}

/// The layout of egui-wgpu's texture bind groups, entry for entry, so its
/// bind groups fit this pipeline (wgpu treats equal layouts as one).
fn egui_texture_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let flags = layout::uniform(2, wgpu::ShaderStages::FRAGMENT, Some(16));
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("phongmix ui texture (egui's layout)"),
        entries: &[layout::fragment_texture(0), layout::fragment_sampler(1), flags],
    })
}

/// egui's premultiplied-alpha blending.
const BLEND: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::OneMinusDstAlpha,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
};

fn create_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    format: wgpu::TextureFormat,
    fragment: &str,
    blend: Option<wgpu::BlendState>,
) -> wgpu::RenderPipeline {
    let buffers = [Some(wgpu::VertexBufferLayout {
        array_stride: UI_VERTEX_SIZE as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Uint32],
    })];
    let target = wgpu::ColorTargetState { format, blend, write_mask: wgpu::ColorWrites::ALL };
    let entry_points = ("vs_main", fragment);
    layout::ScreenPipeline {
        label: "phongmix ui",
        layout,
        shader,
        entry_points,
        buffers: &buffers,
        target,
        constants: &[],
    }
    .create(device)
}

fn geometry_buffer(device: &wgpu::Device, usage: wgpu::BufferUsages, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("phongmix ui geometry"),
        size,
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

fn grow(device: &wgpu::Device, buffer: &mut wgpu::Buffer, usage: wgpu::BufferUsages, needed: usize) {
    let needed = needed as u64;
    if buffer.size() < needed {
        *buffer = geometry_buffer(device, usage, needed.next_power_of_two());
    }
}

#[cfg(test)]
mod tests {
    use super::scissor;

    #[test]
    fn scissor_rounds_clamps_and_drops_empty_rectangles() {
        assert_eq!(scissor([0.0, 0.0, 10.0, 5.0], 2.0, [100, 100]), Some([0, 0, 20, 10]));
        assert_eq!(scissor([-5.0, 90.0, 200.0, 120.0], 1.0, [100, 100]), Some([0, 90, 100, 10]));
        assert_eq!(scissor([50.0, 50.0, 50.2, 60.0], 1.0, [100, 100]), None);
        assert_eq!(scissor([150.0, 0.0, 160.0, 10.0], 1.0, [100, 100]), None);
    }
}
