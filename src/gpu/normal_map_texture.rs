//! The materials' normal maps on the GPU: one `Rgba16Float` texture each
//! (the channels as stored, alpha 1), with the mask's mip chain when the
//! filter needs one (each level the 2 × 2 box average of the one below, as
//! for the mask), and a flat 1 × 1 stand-in for a material without a map.
//! A map is uploaded once per revision: its pixels never change in place.

use eframe::wgpu;

use super::GpuError;
use super::mask_texture::{box_down, half, level_count};
use crate::mask::{FLAT_TEXEL, NormalMap};

/// One uploaded map and what it holds.
struct Uploaded {
    view: wgpu::TextureView,
    /// The map's revision (0: the flat stand-in) and whether it has mips.
    holds: (u64, bool),
}

/// Both materials' normal-map textures.
#[derive(Default)]
pub struct NormalMapTextures {
    slots: [Option<Uploaded>; 2],
}

/// What a sync did: whether a texture was replaced (the bind group must be
/// made again) and how many bytes it wrote.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NormalMapSync {
    /// A slot's texture is new.
    pub rebind: bool,
    /// Bytes uploaded.
    pub bytes: u64,
}

impl NormalMapTextures {
    /// Uploads each material's map (`maps`) unless its slot already holds
    /// it; a material without one gets the flat stand-in.
    pub fn sync(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        maps: [Option<&NormalMap>; 2],
        mipmapped: bool,
    ) -> Result<NormalMapSync, GpuError> {
        let mut done = NormalMapSync::default();
        for (slot, map) in self.slots.iter_mut().zip(maps) {
            let holds = (map.map_or(0, NormalMap::revision), mipmapped && map.is_some());
            if slot.as_ref().is_some_and(|s| s.holds == holds) {
                continue;
            }
            let (uploaded, bytes) = match map {
                Some(map) => upload(device, queue, map, mipmapped)?,
                None => upload(device, queue, &flat(), false)?,
            };
            *slot = Some(Uploaded { holds, ..uploaded });
            done.rebind = true;
            done.bytes += bytes;
        }
        Ok(done)
    }

    /// The two textures' views, once synced.
    pub fn views(&self) -> Option<[&wgpu::TextureView; 2]> {
        match &self.slots {
            [Some(a), Some(b)] => Some([&a.view, &b.view]),
            _ => None,
        }
    }
}

fn flat() -> NormalMap {
    NormalMap::from_planes(1, 1, FLAT_TEXEL.map(|c| vec![c]), "flat")
}

/// A texture of `map` (and its mip chain if `mipmapped`); the bytes written.
fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    map: &NormalMap,
    mipmapped: bool,
) -> Result<(Uploaded, u64), GpuError> {
    let (width, height) = (map.width(), map.height());
    let limit = device.limits().max_texture_dimension_2d;
    if width > limit || height > limit {
        return Err(GpuError::MaskTooLarge { what: "normal map", width, height, limit });
    }
    let mip_level_count = if mipmapped { level_count(width, height) } else { 1 };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("phongmix normal map"),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba16Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let mut planes: [Vec<f32>; 3] = map.planes().clone();
    let (mut w, mut h) = (width, height);
    let mut bytes = write_level(queue, &texture, 0, &planes, w, h);
    for level in 1..mip_level_count {
        let (lw, lh) = (half(w), half(h));
        planes = planes.map(|plane| {
            (0..lh).flat_map(|y| (0..lw).map(move |x| (x, y))).map(|(x, y)| box_down(&plane, w, h, x, y)).collect()
        });
        (w, h) = (lw, lh);
        bytes += write_level(queue, &texture, level, &planes, w, h);
    }
    let view = texture.create_view(&Default::default());
    Ok((Uploaded { view, holds: (0, false) }, bytes))
}

/// Writes one level from its planes as RGBA f16; returns the bytes written.
fn write_level(
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    mip: u32,
    planes: &[Vec<f32>; 3],
    width: u32,
    height: u32,
) -> u64 {
    let one = half::f16::from_f32(1.0);
    let texels: Vec<half::f16> = (0..planes[0].len())
        .flat_map(|i| [planes[0][i], planes[1][i], planes[2][i]].map(half::f16::from_f32).into_iter().chain([one]))
        .collect();
    let data: &[u8] = bytemuck::cast_slice(&texels);
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: mip,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        data,
        wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(8 * width), rows_per_image: None },
        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
    );
    data.len() as u64
}
