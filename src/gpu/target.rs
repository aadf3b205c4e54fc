//! Offscreen color + depth targets (optionally multisampled) and their read-back.

use eframe::wgpu;
use image::{Rgba32FImage, RgbaImage};

use super::GpuError;

/// The default color format: 8-bit and not sRGB, so colors are stored as the
/// shader writes them (the seed's WebGL canvas does no conversion).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// A float color format for checks that must see NaN and values above 1.
pub const FLOAT_COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// Depth format; depth is reversed (near = 1, cleared to 0, test `Greater`).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// A color target the scene is drawn into, with its depth buffer.
pub struct RenderTarget {
    /// The single-sample color texture that holds the final image.
    pub color: wgpu::Texture,
    /// View of `color` (the resolve target when multisampled).
    pub color_view: wgpu::TextureView,
    /// The multisampled color view drawn into when `sample_count > 1`.
    pub msaa_view: Option<wgpu::TextureView>,
    /// The depth view (same sample count as the drawing).
    pub depth_view: wgpu::TextureView,
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// Color format.
    pub format: wgpu::TextureFormat,
    /// Samples per pixel: 1 or 4.
    pub sample_count: u32,
}

fn texture(
    device: &wgpu::Device,
    label: &str,
    size: (u32, u32),
    format: wgpu::TextureFormat,
    sample_count: u32,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d { width: size.0, height: size.1, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

impl RenderTarget {
    /// Bytes a target of `size` with `sample_count` samples needs: colour
    /// (and its multisampled copy), depth, and the read-back buffer.
    pub fn bytes(size: (u32, u32), format: wgpu::TextureFormat, sample_count: u32) -> u64 {
        let texel = u64::from(format.block_copy_size(None).unwrap_or(16));
        let pixels = u64::from(size.0.max(1)) * u64::from(size.1.max(1));
        let msaa = if sample_count > 1 { u64::from(sample_count) } else { 0 };
        pixels.saturating_mul(texel * (2 + msaa) + 4 * u64::from(sample_count.max(1)))
    }

    /// A target of `size` pixels; the color texture can be sampled (the editor
    /// composites it) and copied (read-back). Checked first against the
    /// device's texture limit and the memory budget; an allocation the device
    /// refuses anyway is an error (through a wgpu error scope), never a panic.
    pub fn new(
        device: &wgpu::Device,
        size: (u32, u32),
        format: wgpu::TextureFormat,
        sample_count: u32,
    ) -> Result<Self, GpuError> {
        let size = (size.0.max(1), size.1.max(1));
        let limit = device.limits().max_texture_dimension_2d;
        if size.0 > limit || size.1 > limit {
            return Err(GpuError::TargetTooLarge { width: size.0, height: size.1, limit });
        }
        let what = || format!("a {}×{} render target with {sample_count} samples per pixel", size.0, size.1);
        crate::budget::check(what, Self::bytes(size, format, sample_count))?;
        let scope = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let target = Self::allocate(device, size, format, sample_count);
        // Pop inner first; an out-of-memory error explains the validation errors that follow it.
        let invalid = validation.pop();
        let out_of_memory = pollster::block_on(scope.pop());
        match out_of_memory.or(pollster::block_on(invalid)) {
            Some(e) => Err(GpuError::OutOfDeviceMemory { what: what(), reason: e.to_string() }),
            None => Ok(target),
        }
    }

    fn allocate(device: &wgpu::Device, size: (u32, u32), format: wgpu::TextureFormat, sample_count: u32) -> Self {
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC;
        let color = texture(device, "phongmix color", size, format, 1, usage);
        let msaa_view = (sample_count > 1).then(|| {
            texture(device, "phongmix msaa color", size, format, sample_count, wgpu::TextureUsages::RENDER_ATTACHMENT)
                .create_view(&Default::default())
        });
        let depth =
            texture(device, "phongmix depth", size, DEPTH_FORMAT, sample_count, wgpu::TextureUsages::RENDER_ATTACHMENT);
        Self {
            color_view: color.create_view(&Default::default()),
            color,
            msaa_view,
            depth_view: depth.create_view(&Default::default()),
            size,
            format,
            sample_count,
        }
    }

    /// Whether this target already has the given size, format and sample count.
    pub fn matches(&self, size: (u32, u32), format: wgpu::TextureFormat, sample_count: u32) -> bool {
        self.size == size && self.format == format && self.sample_count == sample_count
    }

    /// Width / height.
    pub fn aspect(&self) -> f64 {
        f64::from(self.size.0) / f64::from(self.size.1)
    }

    /// Reads an `Rgba8Unorm` target back as an image.
    pub fn read_rgba8(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<RgbaImage, GpuError> {
        let bytes = self.read_bytes(device, queue, 4)?;
        RgbaImage::from_raw(self.size.0, self.size.1, bytes).ok_or_else(|| GpuError::ReadBack("size mismatch".into()))
    }

    /// Reads an `Rgba32Float` target back as a float image (NaN and inf survive).
    pub fn read_rgba32f(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Rgba32FImage, GpuError> {
        let bytes = self.read_bytes(device, queue, 16)?;
        let floats: Vec<f32> = bytemuck::pod_collect_to_vec(&bytes);
        Rgba32FImage::from_raw(self.size.0, self.size.1, floats)
            .ok_or_else(|| GpuError::ReadBack("size mismatch".into()))
    }

    fn read_bytes(&self, device: &wgpu::Device, queue: &wgpu::Queue, texel: u32) -> Result<Vec<u8>, GpuError> {
        let (w, h) = self.size;
        let row = w * texel;
        let padded = row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("phongmix read-back"),
            size: u64::from(padded) * u64::from(h),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_buffer(
            self.color.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(padded), rows_per_image: Some(h) },
            },
            wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        );
        queue.submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| GpuError::ReadBack(e.to_string()))?;
        rx.recv().map_err(|e| GpuError::ReadBack(e.to_string()))?.map_err(|e| GpuError::ReadBack(e.to_string()))?;
        let view = buffer.slice(..).get_mapped_range().map_err(|e| GpuError::ReadBack(e.to_string()))?;
        let mut out = Vec::with_capacity((row * h) as usize);
        for y in 0..h as usize {
            let start = y * padded as usize;
            out.extend_from_slice(&view[start..start + row as usize]);
        }
        Ok(out)
    }
}
