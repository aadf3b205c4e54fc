//! The paint layer on the GPU: value × coverage and coverage as two
//! `R16Float` mask textures (region updates, mip chains as the mask has),
//! and the sampler that follows the surface's closed axes. The
//! premultiplied plane is kept on the CPU too, updated in the rectangle a
//! stroke changed. While nothing is painted, a 1 × 1 zero texture stands
//! in: the specialized shader does not sample it, and the full shader reads
//! coverage 0 there.

use std::collections::HashMap;

use eframe::wgpu;

use super::GpuError;
use super::mask_texture::{self, MaskTexture, Synced, UploadedMask};
use crate::mask::{Addressing, BlendMask, PaintLayer, TexelRect};
use crate::scene::MaskFilter;

/// The paint planes on the GPU, or the stand-in while nothing is painted.
#[derive(Default)]
pub struct PaintTextures {
    planes: [Option<UploadedMask>; 2],
    /// Value × coverage, and the (value, coverage) revisions it was made from.
    premultiplied: Option<(BlendMask, (u64, u64))>,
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
                self.premultiplied = None;
                done.rebind = true;
            }
            return Ok(done);
        };
        let premultiplied = premultiply(&mut self.premultiplied, layer);
        for (slot, plane) in self.planes.iter_mut().zip([premultiplied, layer.coverage()]) {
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

/// The premultiplied plane of `layer`, brought up to date in the
/// rectangle its planes changed since the last frame.
fn premultiply<'a>(slot: &'a mut Option<(BlendMask, (u64, u64))>, layer: &PaintLayer) -> &'a BlendMask {
    let (w, h) = (layer.width(), layer.height());
    let revisions = (layer.values().revision(), layer.coverage().revision());
    let fits = slot.as_ref().is_some_and(|(p, _)| p.width() == w && p.height() == h);
    if !fits {
        *slot = None;
    }
    let (plane, seen) = slot.get_or_insert_with(|| (BlendMask::filled(w, h, 0.0), (0, 0)));
    if *seen != revisions {
        let changed = |mask: &BlendMask, since: u64| mask.changed_since(since);
        let rect = match (changed(layer.values(), seen.0), changed(layer.coverage(), seen.1)) {
            (Some(a), Some(b)) if fits => a.union(b),
            _ => TexelRect::full(w, h),
        };
        let values = plane.values_mut_within(rect);
        for y in rect.y..rect.y + rect.height {
            for x in rect.x..rect.x + rect.width {
                values[(y * w + x) as usize] = layer.premultiplied_at(x, y);
            }
        }
        *seen = revisions;
    }
    plane
}
