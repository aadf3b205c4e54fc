//! Headless rendering to images: the CLI, the tests and the benchmarks draw
//! through this, with the same `Renderer` the editor uses.

use eframe::wgpu;
use image::{Rgba32FImage, RgbaImage};

use super::target::{COLOR_FORMAT, FLOAT_COLOR_FORMAT, RenderTarget};
use super::{GpuContext, GpuError, Renderer};
use crate::mask::BlendMask;
use crate::scene::Scene;

/// A headless context with a renderer and a reusable target.
pub struct OffscreenRenderer {
    /// The device.
    pub context: GpuContext,
    /// The renderer (its counters are public through [`Renderer::stats`]).
    pub renderer: Renderer,
    target: Option<RenderTarget>,
}

impl OffscreenRenderer {
    /// Opens the default adapter headless.
    pub fn new() -> Result<Self, GpuError> {
        let context = GpuContext::headless()?;
        let renderer = Renderer::new(&context.device, &context.queue);
        Ok(Self { context, renderer, target: None })
    }

    /// Draws `scene` into a target of `size` and `format`, waiting for the GPU.
    pub fn draw(
        &mut self,
        scene: &Scene,
        mask: &BlendMask,
        size: (u32, u32),
        format: wgpu::TextureFormat,
    ) -> Result<&RenderTarget, GpuError> {
        draw(&self.context, &mut self.renderer, &mut self.target, scene, mask, size, format)
    }

    /// Renders to an 8-bit non-sRGB image.
    pub fn render_rgba8(&mut self, scene: &Scene, mask: &BlendMask, size: (u32, u32)) -> Result<RgbaImage, GpuError> {
        let target = draw(&self.context, &mut self.renderer, &mut self.target, scene, mask, size, COLOR_FORMAT)?;
        target.read_rgba8(&self.context.device, &self.context.queue)
    }

    /// Renders to a float image, in which NaN, inf and values above 1 survive.
    pub fn render_rgba32f(
        &mut self,
        scene: &Scene,
        mask: &BlendMask,
        size: (u32, u32),
    ) -> Result<Rgba32FImage, GpuError> {
        let target = draw(&self.context, &mut self.renderer, &mut self.target, scene, mask, size, FLOAT_COLOR_FORMAT)?;
        target.read_rgba32f(&self.context.device, &self.context.queue)
    }
}

fn draw<'t>(
    context: &GpuContext,
    renderer: &mut Renderer,
    slot: &'t mut Option<RenderTarget>,
    scene: &Scene,
    mask: &BlendMask,
    size: (u32, u32),
    format: wgpu::TextureFormat,
) -> Result<&'t RenderTarget, GpuError> {
    let samples = scene.quality.msaa;
    if !slot.as_ref().is_some_and(|t| t.matches(size, format, samples)) {
        *slot = None;
    }
    let target = slot.get_or_insert_with(|| RenderTarget::new(&context.device, size, format, samples));
    renderer.prepare(scene, mask, target.aspect())?;
    let mut encoder = context.device.create_command_encoder(&Default::default());
    renderer.encode(&mut encoder, target, scene);
    context.queue.submit([encoder.finish()]);
    context.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| GpuError::ReadBack(e.to_string()))?;
    Ok(target)
}
