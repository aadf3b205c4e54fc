//! The renderer's textures: the pattern mask, the paint layer's planes and
//! the bind group that holds them with their samplers and the shadow maps, each redone only
//! when what it holds changed.

use eframe::wgpu;

use super::Renderer;
use crate::gpu::GpuError;
use crate::gpu::mask_texture::{self, Synced, UploadedMask};
use crate::mask::{Addressing, BlendLayers, BlendMask};
use crate::scene::{MaskFilter, Scene};

impl Renderer {
    /// Uploads what changed in the mask: nothing, the dirty rectangle, or all of it.
    pub(super) fn sync_mask(&mut self, mask: &BlendMask, mipmapped: bool) -> Result<(), GpuError> {
        let bytes = match mask_texture::sync(&mut self.mask, &self.device, &self.queue, mask, mipmapped)? {
            Synced::Unchanged => return Ok(()),
            Synced::Written(bytes) => bytes,
            Synced::Created(bytes) => {
                self.bind_group = None;
                bytes
            }
        };
        self.stats.mask_uploads += 1;
        self.stats.mask_bytes_uploaded += bytes;
        Ok(())
    }

    /// Uploads what changed in the paint layer (the stand-in while it is empty).
    pub(super) fn sync_paint(&mut self, layers: BlendLayers<'_>, mipmapped: bool) -> Result<(), GpuError> {
        let done = self.paint.sync(&self.device, &self.queue, layers.painted(), mipmapped)?;
        if done.rebind {
            self.bind_group = None;
        }
        if done.bytes > 0 {
            self.stats.paint_uploads += 1;
            self.stats.paint_bytes_uploaded += done.bytes;
        }
        Ok(())
    }

    /// Uploads a material's normal map the first time a frame shows it.
    pub(super) fn sync_normal_maps(&mut self, scene: &Scene, mipmapped: bool) -> Result<(), GpuError> {
        let maps = [0, 1].map(|k| scene.materials[k].normal_map.map().map(|m| m.as_ref()));
        let done = self.normal_maps.sync(&self.device, &self.queue, maps, mipmapped)?;
        if done.rebind {
            self.bind_group = None;
        }
        if done.bytes > 0 {
            self.stats.normal_map_uploads += 1;
        }
        Ok(())
    }

    pub(super) fn sync_bind_group(&mut self, filter: MaskFilter, addressing: Addressing) {
        if self.bind_group.as_ref().is_some_and(|(_, f, a)| *f == filter && *a == addressing) {
            return;
        }
        let paint_sampler = self.paint.sampler(&self.device, filter, addressing).clone();
        let (Some(UploadedMask { texture: mask, .. }), Some((paint, coverage)), Some([normal0, normal1])) =
            (&self.mask, self.paint.views(), self.normal_maps.views())
        else {
            return;
        };
        let cache_sampler = self.shadow_cache.sampler(&self.device, addressing);
        let group = |cache: &wgpu::TextureView| {
            self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("phongmix frame"),
                layout: &self.bind_group_layout,
                entries: &[
                    wgpu::BindGroupEntry { binding: 0, resource: self.uniform_buffer.as_entire_binding() },
                    wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&mask.view) },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::Sampler(&self.samplers[super::filter_index(filter)]),
                    },
                    wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::TextureView(paint) },
                    wgpu::BindGroupEntry { binding: 4, resource: wgpu::BindingResource::TextureView(coverage) },
                    wgpu::BindGroupEntry { binding: 5, resource: wgpu::BindingResource::Sampler(&paint_sampler) },
                    wgpu::BindGroupEntry {
                        binding: 6,
                        resource: wgpu::BindingResource::TextureView(self.shadow_maps.array_view()),
                    },
                    wgpu::BindGroupEntry {
                        binding: 7,
                        resource: wgpu::BindingResource::Sampler(self.shadow_maps.sampler()),
                    },
                    wgpu::BindGroupEntry { binding: 8, resource: self.shadow_maps.lookup_buffer().as_entire_binding() },
                    wgpu::BindGroupEntry { binding: 9, resource: wgpu::BindingResource::TextureView(normal0) },
                    wgpu::BindGroupEntry { binding: 10, resource: wgpu::BindingResource::TextureView(normal1) },
                    wgpu::BindGroupEntry { binding: 11, resource: wgpu::BindingResource::TextureView(cache) },
                    wgpu::BindGroupEntry { binding: 12, resource: wgpu::BindingResource::Sampler(&cache_sampler) },
                ],
            })
        };
        let (frame, bake) = (group(self.shadow_cache.array_view()), group(self.shadow_cache.stand_in()));
        self.bind_group = Some((frame, filter, addressing));
        self.bake_group = Some(bake);
    }
}
