//! The editor tests' renderer: egui's wgpu renderer drawing each step into
//! one kept target and read back through one kept buffer, row by row.
//! kittest's own renderer draws every step into a new texture, reads it
//! back through a new buffer and copies the pixels a byte at a time (about
//! a tenth of a small editor test on lavapipe, and the page faults of two
//! fresh 3 MB allocations a frame). What is drawn is the same: the same
//! device set-up and renderer options, the same clear, the same target format.

use std::time::Duration;

use eframe::egui;
use eframe::egui_wgpu::{self, RenderState, ScreenDescriptor, wgpu};
use egui_kittest::wgpu::{create_render_state, default_wgpu_setup};

const WAIT: Duration = Duration::from_secs(10);

/// The kept target and read-back buffer, for one size.
struct Target {
    size: (u32, u32),
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    buffer: wgpu::Buffer,
    padded_row: u32,
}

/// A [`egui_kittest::TestRenderer`] that keeps its target between steps.
pub struct KeptTargetRenderer {
    render_state: RenderState,
    target: Option<Target>,
}

impl KeptTargetRenderer {
    /// A renderer on its own device, set up as kittest sets up its own.
    pub fn new() -> Self {
        let render_state = create_render_state(default_wgpu_setup(), egui_wgpu::RendererOptions::PREDICTABLE);
        Self { render_state, target: None }
    }

    fn target(&mut self, size: (u32, u32)) -> &Target {
        if self.target.as_ref().is_none_or(|t| t.size != size) {
            let device = &self.render_state.device;
            let texture = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("test frame"),
                size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: self.render_state.target_format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            let padded_row =
                (size.0 * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("test frame read-back"),
                size: u64::from(padded_row) * u64::from(size.1),
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            self.target = Some(Target { size, texture, view, buffer, padded_row });
        }
        self.target.as_ref().expect("made above")
    }
}

impl egui_kittest::TestRenderer for KeptTargetRenderer {
    fn setup_eframe(&self, cc: &mut eframe::CreationContext<'_>, frame: &mut eframe::Frame) {
        cc.wgpu_render_state = Some(self.render_state.clone());
        frame.wgpu_render_state = Some(self.render_state.clone());
    }

    fn handle_delta(&mut self, delta: &mut egui::TexturesDelta) {
        let mut renderer = self.render_state.renderer.write();
        let (device, queue) = (&self.render_state.device, &self.render_state.queue);
        for (id, images) in delta.set.drain() {
            for image in images {
                renderer.update_texture(device, queue, id, &image);
            }
        }
        for id in delta.free.drain() {
            renderer.free_texture(&id);
        }
    }

    fn render(&mut self, ctx: &egui::Context, output: &egui::FullOutput) -> Result<image::RgbaImage, String> {
        let ppp = ctx.pixels_per_point();
        let size = ctx.content_rect().size() * ppp;
        let size = (size.x.round() as u32, size.y.round() as u32);
        let screen = ScreenDescriptor { pixels_per_point: ppp, size_in_pixels: [size.0, size.1] };
        let tessellated = ctx.tessellate(output.shapes.clone(), ppp);
        let state = self.render_state.clone();
        let target = self.target(size);
        let mut renderer = state.renderer.write();
        let mut encoder = state.device.create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
        let user_buffers = renderer.update_buffers(&state.device, &state.queue, &mut encoder, &tessellated, &screen);
        {
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("test frame"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &target.view,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                            store: wgpu::StoreOp::Store,
                        },
                        depth_slice: None,
                    })],
                    ..Default::default()
                })
                .forget_lifetime();
            renderer.render(&mut pass, &tessellated, &screen);
        }
        drop(renderer);
        encoder.copy_texture_to_buffer(
            target.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &target.buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(target.padded_row),
                    rows_per_image: None,
                },
            },
            wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
        );
        let submitted = state.queue.submit(user_buffers.into_iter().chain(std::iter::once(encoder.finish())));
        let (sender, receiver) = std::sync::mpsc::channel();
        target.buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| drop(sender.send(r)));
        state
            .device
            .poll(wgpu::PollType::Wait { submission_index: Some(submitted), timeout: Some(WAIT) })
            .map_err(|e| format!("poll: {e}"))?;
        receiver.recv().map_err(|e| e.to_string())?.map_err(|e| e.to_string())?;
        let row = size.0 as usize * 4;
        let mut pixels = Vec::with_capacity(row * size.1 as usize);
        {
            let mapped = target.buffer.slice(..).get_mapped_range().map_err(|e| e.to_string())?;
            for line in mapped.chunks_exact(target.padded_row as usize) {
                pixels.extend_from_slice(&line[..row]);
            }
        }
        target.buffer.unmap();
        image::RgbaImage::from_raw(size.0, size.1, pixels).ok_or_else(|| "the read-back has the wrong size".to_owned())
    }
}
