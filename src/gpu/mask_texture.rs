//! The blend mask on the GPU: an `R16Float` texture (filterable everywhere,
//! keeps 16-bit masks and values outside [0, 1]) and one sampler per filter.

use eframe::wgpu;

use super::GpuError;
use crate::mask::{BlendMask, TexelRect};
use crate::scene::MaskFilter;

/// The mask texture and its view.
pub struct MaskTexture {
    texture: wgpu::Texture,
    /// View bound to the shader.
    pub view: wgpu::TextureView,
}

impl MaskTexture {
    /// Creates a texture of the mask's size and uploads all of it; returns the bytes written.
    pub fn upload(device: &wgpu::Device, queue: &wgpu::Queue, mask: &BlendMask) -> Result<(Self, u64), GpuError> {
        let limit = device.limits().max_texture_dimension_2d;
        if mask.width() > limit || mask.height() > limit {
            return Err(GpuError::MaskTooLarge { width: mask.width(), height: mask.height(), limit });
        }
        let size = wgpu::Extent3d { width: mask.width(), height: mask.height(), depth_or_array_layers: 1 };
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("phongmix blend mask"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::R16Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let this = Self { view: texture.create_view(&Default::default()), texture };
        let bytes = this.write(queue, mask);
        Ok((this, bytes))
    }

    /// Whether this texture has the mask's size (so it can be rewritten in place).
    pub fn fits(&self, mask: &BlendMask) -> bool {
        self.texture.width() == mask.width() && self.texture.height() == mask.height()
    }

    /// Rewrites the whole texture from `mask`; returns the bytes written.
    pub fn write(&self, queue: &wgpu::Queue, mask: &BlendMask) -> u64 {
        self.write_region(queue, mask, TexelRect::full(mask.width(), mask.height()))
    }

    /// Rewrites only the texels of `rect` from `mask`; returns the bytes written.
    pub fn write_region(&self, queue: &wgpu::Queue, mask: &BlendMask, rect: TexelRect) -> u64 {
        let rect = rect.clamped(mask.width(), mask.height());
        if rect.is_empty() {
            return 0;
        }
        let mut halves = Vec::with_capacity(rect.area() as usize);
        for row in rect.y..rect.y + rect.height {
            let start = row as usize * mask.width() as usize + rect.x as usize;
            halves.extend(mask.values()[start..start + rect.width as usize].iter().map(|v| half::f16::from_f32(*v)));
        }
        let data: &[u8] = bytemuck::cast_slice(&halves);
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d { x: rect.x, y: rect.y, z: 0 },
                aspect: wgpu::TextureAspect::All,
            },
            data,
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(2 * rect.width), rows_per_image: None },
            wgpu::Extent3d { width: rect.width, height: rect.height, depth_or_array_layers: 1 },
        );
        data.len() as u64
    }
}

/// A repeating sampler for a mask filter (the texture matrix tiles the mask).
pub fn mask_sampler(device: &wgpu::Device, filter: MaskFilter) -> wgpu::Sampler {
    let mode = match filter {
        MaskFilter::Nearest => wgpu::FilterMode::Nearest,
        MaskFilter::Bilinear => wgpu::FilterMode::Linear,
    };
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("phongmix mask sampler"),
        address_mode_u: wgpu::AddressMode::Repeat,
        address_mode_v: wgpu::AddressMode::Repeat,
        mag_filter: mode,
        min_filter: mode,
        ..Default::default()
    })
}
