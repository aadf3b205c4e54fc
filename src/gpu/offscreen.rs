//! Headless rendering to images: the CLI, the tests and the benchmarks draw
//! through this, with the same `Renderer` the editor uses.

use eframe::wgpu;
use image::{Rgba32FImage, RgbaImage};

use super::target::{COLOR_FORMAT, FLOAT_COLOR_FORMAT, RenderTarget};
use super::{GpuContext, GpuError, Renderer};
use crate::mask::BlendLayers;
use crate::scene::Scene;

/// A headless context with a renderer and a reusable target.
pub struct OffscreenRenderer {
    /// The device.
    pub context: GpuContext,
    /// The renderer (its counters are public through [`Renderer::stats`]).
    pub renderer: Renderer,
    target: Option<RenderTarget>,
    timer: Option<PassTimer>,
}

impl OffscreenRenderer {
    /// Opens the default adapter headless.
    pub fn new() -> Result<Self, GpuError> {
        let context = GpuContext::headless()?;
        let renderer = Renderer::new(&context.device, &context.queue);
        Ok(Self { context, renderer, target: None, timer: None })
    }

    /// Draws `scene` into a target of `size` and `format`, waiting for the GPU.
    pub fn draw<'a>(
        &mut self,
        scene: &Scene,
        mask: impl Into<BlendLayers<'a>>,
        size: (u32, u32),
        format: wgpu::TextureFormat,
    ) -> Result<&RenderTarget, GpuError> {
        draw(&self.context, &mut self.renderer, &mut self.target, scene, mask.into(), size, format)
    }

    /// Renders to an 8-bit non-sRGB image.
    pub fn render_rgba8<'a>(
        &mut self,
        scene: &Scene,
        mask: impl Into<BlendLayers<'a>>,
        size: (u32, u32),
    ) -> Result<RgbaImage, GpuError> {
        let target = draw(&self.context, &mut self.renderer, &mut self.target, scene, mask.into(), size, COLOR_FORMAT)?;
        target.read_rgba8(&self.context.device, &self.context.queue)
    }

    /// Renders to a float image, in which NaN, inf and values above 1 survive.
    pub fn render_rgba32f<'a>(
        &mut self,
        scene: &Scene,
        mask: impl Into<BlendLayers<'a>>,
        size: (u32, u32),
    ) -> Result<Rgba32FImage, GpuError> {
        let target =
            draw(&self.context, &mut self.renderer, &mut self.target, scene, mask.into(), size, FLOAT_COLOR_FORMAT)?;
        target.read_rgba32f(&self.context.device, &self.context.queue)
    }
}

/// How long one frame took.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameTime {
    /// Submit until the GPU finished, on the CPU clock.
    pub wall: std::time::Duration,
    /// The render pass on the GPU's timestamp clock, where the device has timestamp queries.
    pub gpu: Option<std::time::Duration>,
}

/// Timestamp queries of one render pass, and the buffers to read them back.
struct PassTimer {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
}

impl PassTimer {
    fn new(device: &wgpu::Device) -> Option<Self> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let queries = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("phongmix pass timer"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let buffer = |usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("phongmix timestamps"),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        let resolve = buffer(wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC);
        let readback = buffer(wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST);
        Some(Self { queries, resolve, readback })
    }

    fn elapsed(&self, context: &GpuContext) -> Result<std::time::Duration, GpuError> {
        let slice = self.readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        context.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| GpuError::ReadBack(e.to_string()))?;
        let ticks: [u64; 2] = {
            let data = slice.get_mapped_range().map_err(|e| GpuError::ReadBack(e.to_string()))?;
            bytemuck::pod_read_unaligned(&data[..16])
        };
        self.readback.unmap();
        let nanos = ticks[1].saturating_sub(ticks[0]) as f64 * f64::from(context.queue.get_timestamp_period());
        Ok(std::time::Duration::from_nanos(nanos as u64))
    }
}

impl OffscreenRenderer {
    /// Draws `scene` once into an 8-bit target of `size` and times it: the
    /// wall time of submit-and-wait, and the render pass on the GPU clock
    /// where the device has timestamp queries.
    pub fn time_frame<'a>(
        &mut self,
        scene: &Scene,
        mask: impl Into<BlendLayers<'a>>,
        size: (u32, u32),
    ) -> Result<FrameTime, GpuError> {
        let samples = scene.quality.msaa;
        if !self.target.as_ref().is_some_and(|t| t.matches(size, COLOR_FORMAT, samples)) {
            self.target = None;
            self.target = Some(RenderTarget::new(&self.context.device, size, COLOR_FORMAT, samples)?);
        }
        let Some(target) = &self.target else { return Err(GpuError::ReadBack("no target".into())) };
        let frame = self.renderer.prepare(scene, mask, target)?;
        if self.timer.is_none() {
            self.timer = PassTimer::new(&self.context.device);
        }
        let mut encoder = self.context.device.create_command_encoder(&Default::default());
        let writes = self.timer.as_ref().map(|t| wgpu::RenderPassTimestampWrites {
            query_set: &t.queries,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        });
        self.renderer.encode_timed(&mut encoder, target, &frame, writes);
        if let Some(t) = &self.timer {
            encoder.resolve_query_set(&t.queries, 0..2, &t.resolve, 0);
            encoder.copy_buffer_to_buffer(&t.resolve, 0, &t.readback, 0, 16);
        }
        let start = std::time::Instant::now();
        self.context.queue.submit([encoder.finish()]);
        self.context.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| GpuError::ReadBack(e.to_string()))?;
        let wall = start.elapsed();
        let gpu = match &self.timer {
            Some(t) => Some(t.elapsed(&self.context)?),
            None => None,
        };
        Ok(FrameTime { wall, gpu })
    }
}

fn draw<'t>(
    context: &GpuContext,
    renderer: &mut Renderer,
    slot: &'t mut Option<RenderTarget>,
    scene: &Scene,
    mask: BlendLayers<'_>,
    size: (u32, u32),
    format: wgpu::TextureFormat,
) -> Result<&'t RenderTarget, GpuError> {
    let samples = scene.quality.msaa;
    if !slot.as_ref().is_some_and(|t| t.matches(size, format, samples)) {
        *slot = None;
    }
    let target = match slot {
        Some(target) => target,
        None => slot.insert(RenderTarget::new(&context.device, size, format, samples)?),
    };
    let frame = renderer.prepare(scene, mask, target)?;
    let mut encoder = context.device.create_command_encoder(&Default::default());
    renderer.encode(&mut encoder, target, &frame);
    context.queue.submit([encoder.finish()]);
    context.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| GpuError::ReadBack(e.to_string()))?;
    Ok(target)
}
