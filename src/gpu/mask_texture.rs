//! The blend mask on the GPU: an `R16Float` texture (filterable everywhere,
//! keeps 16-bit masks and values outside [0, 1]), with a mip chain when the
//! filter needs one, and one sampler per filter. Region updates rewrite only
//! the changed rectangle of every level.

use eframe::wgpu;

use super::GpuError;
use crate::mask::{Addressing, BlendMask, REPEAT, TexelRect};
use crate::scene::MaskFilter;

/// One mip level ≥ 1, kept on the CPU so a region can be rebuilt from the level below.
struct Level {
    width: u32,
    height: u32,
    values: Vec<f32>,
}

/// The mask texture and its view.
pub struct MaskTexture {
    texture: wgpu::Texture,
    /// View bound to the shader (all levels).
    pub view: wgpu::TextureView,
    levels: Vec<Level>,
}

pub(super) fn level_count(width: u32, height: u32) -> u32 {
    32 - width.max(height).leading_zeros()
}

/// Texel `(x, y)` of the level below `(w, h, values)`, averaged over its 2 × 2 block (clamped at odd edges).
pub(super) fn box_down(values: &[f32], w: u32, h: u32, x: u32, y: u32) -> f32 {
    let (x0, y0) = (2 * x, 2 * y);
    let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
    let at = |x: u32, y: u32| values[(y * w + x) as usize];
    (at(x0, y0) + at(x1, y0) + at(x0, y1) + at(x1, y1)) * 0.25
}

pub(super) fn half(size: u32) -> u32 {
    (size / 2).max(1)
}

impl MaskTexture {
    /// Creates a texture of the mask's size (with a mip chain if `mipmapped`)
    /// and uploads all of it; returns the bytes written.
    pub fn upload(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        mask: &BlendMask,
        mipmapped: bool,
    ) -> Result<(Self, u64), GpuError> {
        let limit = device.limits().max_texture_dimension_2d;
        if mask.width() > limit || mask.height() > limit {
            return Err(GpuError::MaskTooLarge {
                what: "blend mask",
                width: mask.width(),
                height: mask.height(),
                limit,
            });
        }
        let size = wgpu::Extent3d { width: mask.width(), height: mask.height(), depth_or_array_layers: 1 };
        let mip_level_count = if mipmapped { level_count(mask.width(), mask.height()) } else { 1 };
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("phongmix blend mask"),
            size,
            mip_level_count,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::R16Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let levels = (1..mip_level_count)
            .scan((mask.width(), mask.height()), |size, _| {
                *size = (half(size.0), half(size.1));
                Some(Level { width: size.0, height: size.1, values: vec![0.0; (size.0 * size.1) as usize] })
            })
            .collect();
        let mut this = Self { view: texture.create_view(&Default::default()), texture, levels };
        let bytes = this.write(queue, mask);
        Ok((this, bytes))
    }

    /// Whether this texture has the mask's size and the asked-for mip chain.
    pub fn fits(&self, mask: &BlendMask, mipmapped: bool) -> bool {
        self.texture.width() == mask.width()
            && self.texture.height() == mask.height()
            && self.is_mipmapped() == mipmapped
    }

    /// Whether it has more than one level.
    pub fn is_mipmapped(&self) -> bool {
        !self.levels.is_empty()
    }

    /// Rewrites the whole texture from `mask`; returns the bytes written.
    pub fn write(&mut self, queue: &wgpu::Queue, mask: &BlendMask) -> u64 {
        self.write_region(queue, mask, TexelRect::full(mask.width(), mask.height()))
    }

    /// Rewrites only the texels of `rect` from `mask`, and the texels above it
    /// in every mip level; returns the bytes written.
    pub fn write_region(&mut self, queue: &wgpu::Queue, mask: &BlendMask, rect: TexelRect) -> u64 {
        let rect = rect.clamped(mask.width(), mask.height());
        if rect.is_empty() {
            return 0;
        }
        let mut bytes = upload(&self.texture, queue, 0, mask.values(), mask.width(), rect);
        let (mut below, mut below_w, mut below_h, mut r) = (mask.values(), mask.width(), mask.height(), rect);
        for (k, level) in self.levels.iter_mut().enumerate() {
            let x0 = r.x / 2;
            let y0 = r.y / 2;
            let x1 = (r.x + r.width).div_ceil(2).min(level.width);
            let y1 = (r.y + r.height).div_ceil(2).min(level.height);
            r = TexelRect { x: x0, y: y0, width: x1 - x0, height: y1 - y0 };
            for y in y0..y1 {
                for x in x0..x1 {
                    level.values[(y * level.width + x) as usize] = box_down(below, below_w, below_h, x, y);
                }
            }
            bytes += upload(&self.texture, queue, k as u32 + 1, &level.values, level.width, r);
            (below, below_w, below_h) = (&level.values, level.width, level.height);
        }
        bytes
    }
}

/// Writes `rect` of a level (`values`, `width` wide) as f16; returns the bytes written.
fn upload(texture: &wgpu::Texture, queue: &wgpu::Queue, mip: u32, values: &[f32], width: u32, rect: TexelRect) -> u64 {
    let mut halves = Vec::with_capacity(rect.area() as usize);
    for row in rect.y..rect.y + rect.height {
        let start = (row * width + rect.x) as usize;
        halves.extend(values[start..start + rect.width as usize].iter().map(|v| half::f16::from_f32(*v)));
    }
    let data: &[u8] = bytemuck::cast_slice(&halves);
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: mip,
            origin: wgpu::Origin3d { x: rect.x, y: rect.y, z: 0 },
            aspect: wgpu::TextureAspect::All,
        },
        data,
        wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(2 * rect.width), rows_per_image: None },
        wgpu::Extent3d { width: rect.width, height: rect.height, depth_or_array_layers: 1 },
    );
    data.len() as u64
}

/// A mask texture and the revision of the mask it holds.
pub struct UploadedMask {
    /// The texture.
    pub texture: MaskTexture,
    revision: u64,
}

/// What [`sync`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Synced {
    /// The texture already held the mask.
    Unchanged,
    /// Texels were rewritten in place (this many bytes).
    Written(u64),
    /// A new texture was made (this many bytes): bind groups must be rebuilt.
    Created(u64),
}

/// Brings `slot` up to date with `mask`: nothing, its dirty rectangle,
/// all of it, or a new texture when the size or the mip chain changed.
pub fn sync(
    slot: &mut Option<UploadedMask>,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    mask: &BlendMask,
    mipmapped: bool,
) -> Result<Synced, GpuError> {
    match slot {
        Some(m) if m.revision == mask.revision() && m.texture.is_mipmapped() == mipmapped => Ok(Synced::Unchanged),
        Some(m) if m.texture.fits(mask, mipmapped) => {
            let dirty = mask.changed_since(m.revision);
            m.revision = mask.revision();
            Ok(Synced::Written(match dirty {
                Some(rect) => m.texture.write_region(queue, mask, rect),
                None => m.texture.write(queue, mask),
            }))
        }
        _ => {
            let (texture, bytes) = MaskTexture::upload(device, queue, mask, mipmapped)?;
            *slot = Some(UploadedMask { texture, revision: mask.revision() });
            Ok(Synced::Created(bytes))
        }
    }
}

/// A repeating sampler for a mask filter (the texture matrix tiles the mask).
pub fn mask_sampler(device: &wgpu::Device, filter: MaskFilter) -> wgpu::Sampler {
    sampler(device, filter, REPEAT)
}

/// A sampler for a mask filter that repeats along the axes `addressing`
/// marks and clamps to the edge along the others (the paint layer follows
/// the surface's closed axes).
pub fn sampler(device: &wgpu::Device, filter: MaskFilter, addressing: Addressing) -> wgpu::Sampler {
    // Auto is resolved before a frame is drawn; should one reach here it
    // gets the filter that is right where the mask is minified.
    let (mode, mipmap, anisotropy) = match filter {
        MaskFilter::Nearest => (wgpu::FilterMode::Nearest, wgpu::MipmapFilterMode::Nearest, 1),
        MaskFilter::Bilinear => (wgpu::FilterMode::Linear, wgpu::MipmapFilterMode::Nearest, 1),
        MaskFilter::Trilinear | MaskFilter::Auto => (wgpu::FilterMode::Linear, wgpu::MipmapFilterMode::Linear, 1),
        MaskFilter::Anisotropic16 => (wgpu::FilterMode::Linear, wgpu::MipmapFilterMode::Linear, 16),
    };
    // Nearest and bilinear read the full-size level even from a texture
    // that has a mip chain.
    let lod_max_clamp = if filter.uses_mipmaps() { 32.0 } else { 0.0 };
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("phongmix mask sampler"),
        address_mode_u: address_mode(addressing.0),
        address_mode_v: address_mode(addressing.1),
        mag_filter: mode,
        min_filter: mode,
        mipmap_filter: mipmap,
        anisotropy_clamp: anisotropy,
        lod_max_clamp,
        ..Default::default()
    })
}

fn address_mode(repeat: bool) -> wgpu::AddressMode {
    if repeat { wgpu::AddressMode::Repeat } else { wgpu::AddressMode::ClampToEdge }
}
