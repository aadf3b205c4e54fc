//! A click with the Fill brush: the region of similar β, the texture island
//! or the face under it set to the brush's value at its opacity, as one
//! undo step on the target layer.

use crate::mask::{FillBy, PaintLayer, REPEAT, beta_region, texel_uv};
use crate::scene::{MaskFilter, SceneMatrices};
use crate::ui::painting::{PaintTarget, Painting};

impl Painting<'_> {
    /// Fills at texel `p` (unwrapped) of the target layer.
    pub(in crate::ui) fn fill_at(&mut self, p: (f32, f32)) {
        self.work.end_stroke();
        self.work.take_edits();
        let (value, opacity) = (self.tool.brush.value.clamp(0.0, 1.0), self.tool.brush.opacity);
        match self.tool.target {
            PaintTarget::Pattern => {
                let mask = self.work.document.mask();
                let size = (mask.width(), mask.height());
                let seed = wrapped(p, size);
                let region = beta_region(mask.values(), size, REPEAT, seed, self.tool.fill_tolerance);
                if !region.is_empty() {
                    let mut mask = (**mask).clone();
                    mask.fill_texels(&region, value, opacity);
                    self.replace_mask(mask);
                }
            }
            PaintTarget::Surface => self.fill_surface(p, value, opacity),
        }
    }

    fn fill_surface(&mut self, p: (f32, f32), value: f32, opacity: f32) {
        let size = self.paint_size_for_stroke();
        let atlas = match self.tool.atlas(&self.work.scene.shape, size) {
            Ok(atlas) => atlas,
            Err(e) => {
                self.say.error(e);
                return;
            }
        };
        let paint = self.work.document.paint();
        let mut layer =
            if (paint.width(), paint.height()) == size { (**paint).clone() } else { PaintLayer::empty(size.0, size.1) };
        let seed = wrapped(p, size);
        let w = size.0 as usize;
        let uv_of = |k: usize| texel_uv((k % w, k / w), (w, size.1 as usize));
        let region = match self.tool.fill_by {
            FillBy::Region => {
                let matrices = SceneMatrices::new(&self.work.scene, 1.0);
                let pattern = self.work.document.mask();
                let shown = layer.visible_beta(|k| {
                    pattern.sample_addressed(matrices.texcoord(uv_of(k)), MaskFilter::Nearest, REPEAT) as f32
                });
                atlas.beta_region(&shown, seed, self.tool.fill_tolerance)
            }
            FillBy::Island => atlas.island(seed),
            FillBy::Face => match self.work.meshes.request(&self.work.scene.shape) {
                Ok(mesh) => {
                    let k = (seed.1 * size.0 + seed.0) as usize;
                    crate::geometry::face_texels(&self.work.scene.shape, &mesh.mesh, uv_of(k), size)
                }
                Err(_) => Vec::new(),
            },
        };
        if region.is_empty() {
            self.say.notify(self.work.now, "Nothing to fill there".to_owned());
            return;
        }
        layer.fill_texels(&region, value, opacity);
        self.replace_paint(layer);
    }
}

/// Texel `p` (unwrapped) within a `size` layer.
fn wrapped(p: (f32, f32), size: (u32, u32)) -> (u32, u32) {
    let axis = |v: f32, n: u32| (v.floor() as i64).rem_euclid(i64::from(n.max(1))) as u32;
    (axis(p.0, size.0), axis(p.1, size.1))
}
