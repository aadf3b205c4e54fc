//! The paint layer on the GPU: its premultiplied value and coverage planes
//! as two `R16Float` mask textures (region updates, mip chains as the mask
//! has), and the sampler that follows the surface's closed axes. While
//! nothing is painted, a 1 × 1 zero texture stands in: the specialized
//! shader does not sample it, and the full shader reads coverage 0 there.

use std::collections::HashMap;

use eframe::wgpu;

use super::GpuError;
use super::mask_texture::{self, MaskTexture, Synced, UploadedMask};
use crate::mask::{Addressing, BlendMask, PaintLayer};
use crate::scene::MaskFilter;

/// The paint planes on the GPU, or the stand-in while nothing is painted.
#[derive(Default)]
pub struct PaintTextures {
    planes: [Option<UploadedMask>; 2],
    blank: Option<MaskTexture>,
    samplers: HashMap<(MaskFilter, Addressing), wgpu::Sampler>,
}

/// Bytes uploaded and whether the bound textures changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PaintSync {
    /// Bytes of the layer sent to the GPU (0: nothing changed; the stand-in is not counted).
    pub bytes: u64,
    /// A texture was created or swapped for the stand-in: rebuild the bind group.
    pub rebind: bool,
}

impl PaintTextures {
    /// Uploads what changed in `layer` (None or empty: drops the planes and
    /// binds the stand-in).
    pub fn sync(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layer: Option<&PaintLayer>,
        mipmapped: bool,
    ) -> Result<PaintSync, GpuError> {
        let mut done = PaintSync::default();
        if self.blank.is_none() {
            let (blank, _) = MaskTexture::upload(device, queue, &BlendMask::filled(1, 1, 0.0), false)?;
            self.blank = Some(blank);
            done.rebind = true;
        }
        let Some(layer) = layer.filter(|l| !l.is_empty()) else {
            if self.planes.iter().any(Option::is_some) {
                self.planes = [None, None];
                done.rebind = true;
            }
            return Ok(done);
        };
        for (slot, plane) in self.planes.iter_mut().zip([layer.paint(), layer.coverage()]) {
            match mask_texture::sync(slot, device, queue, plane, mipmapped)? {
                Synced::Unchanged => {}
                Synced::Written(bytes) => done.bytes += bytes,
                Synced::Created(bytes) => done = PaintSync { bytes: done.bytes + bytes, rebind: true },
            }
        }
        Ok(done)
    }

    /// The views to bind: (premultiplied value, coverage), the stand-in
    /// twice while nothing is painted; None before the first [`PaintTextures::sync`].
    pub fn views(&self) -> Option<(&wgpu::TextureView, &wgpu::TextureView)> {
        match &self.planes {
            [Some(paint), Some(coverage)] => Some((&paint.texture.view, &coverage.texture.view)),
            _ => self.blank.as_ref().map(|b| (&b.view, &b.view)),
        }
    }

    /// The sampler for `filter` on a surface with `addressing` (made once).
    pub fn sampler(&mut self, device: &wgpu::Device, filter: MaskFilter, addressing: Addressing) -> &wgpu::Sampler {
        self.samplers.entry((filter, addressing)).or_insert_with(|| mask_texture::sampler(device, filter, addressing))
    }
}
