//! Whole-layer operations of the Mask tab — clear, fill, invert, import,
//! export, a new paint-layer density — on the layer the tool targets (the
//! surface's paint layer or the tiled pattern), each one undo step.

use std::path::Path;

use crate::mask::{BlendMask, ImportChannel, MaskError, PaintLayer};
use crate::ui::painting::{PaintTarget, Painting};

impl Painting<'_> {
    /// Replaces the whole mask as one undo step (new, clear, invert, fill, import).
    pub fn replace_mask(&mut self, mask: BlendMask) {
        self.work.settle();
        self.work.document.replace_mask(mask);
    }

    /// Every texel set to `beta`.
    pub fn fill_mask(&mut self, beta: f32) {
        let mask = self.work.document.mask();
        self.replace_mask(BlendMask::filled(mask.width(), mask.height(), beta));
    }

    /// β ↦ 1 − β everywhere.
    pub fn invert_mask(&mut self) {
        let mask = self.work.document.mask();
        let values = mask.values().iter().map(|v| 1.0 - v.clamp(0.0, 1.0)).collect();
        self.replace_mask(BlendMask::from_values(mask.width(), mask.height(), values));
    }

    /// Uses the image at `path` as the mask, β from `channel`; errors go to the banner.
    pub fn import_mask_channel(&mut self, path: &Path, channel: ImportChannel) -> bool {
        match BlendMask::load_channel(path, channel) {
            Ok(mask) => {
                self.replace_mask(mask);
                true
            }
            Err(e) => self.say.error(e),
        }
    }

    /// Replaces the whole paint layer as one undo step.
    pub fn replace_paint(&mut self, paint: PaintLayer) {
        self.work.settle();
        self.work.document.replace_paint(paint);
    }

    /// The target layer cleared: the pattern to β = 0, the paint layer to nothing painted.
    pub fn clear_layer(&mut self) {
        match self.tool.target {
            PaintTarget::Pattern => self.fill_mask(0.0),
            PaintTarget::Surface => {
                let paint = self.work.document.paint();
                self.replace_paint(PaintLayer::empty(paint.width(), paint.height()));
            }
        }
    }

    /// The target layer filled with `beta`: on the paint layer, painted everywhere.
    pub fn fill_layer(&mut self, beta: f32) {
        match self.tool.target {
            PaintTarget::Pattern => self.fill_mask(beta),
            PaintTarget::Surface => {
                let paint = self.work.document.paint();
                let texels = paint.width() as usize * paint.height() as usize;
                let layer =
                    PaintLayer::from_straight(paint.width(), paint.height(), &vec![beta; texels], &vec![1.0; texels]);
                self.replace_paint(layer);
            }
        }
    }

    /// β ↦ 1 − β on the target layer (on the paint layer: where it is painted).
    pub fn invert_layer(&mut self) {
        match self.tool.target {
            PaintTarget::Pattern => self.invert_mask(),
            PaintTarget::Surface => {
                let paint = self.work.document.paint();
                let values: Vec<f32> = paint.values().values().iter().map(|v| 1.0 - v).collect();
                let layer =
                    PaintLayer::from_straight(paint.width(), paint.height(), &values, paint.coverage().values());
                self.replace_paint(layer);
            }
        }
    }

    /// The image at `path` into the target layer, read now (tests; the
    /// editor reads in the background): the pattern's β from `channel`, or
    /// the paint layer's value from grey and coverage from alpha.
    pub fn import_into_layer(&mut self, path: &Path, channel: ImportChannel) -> bool {
        match self.tool.target {
            PaintTarget::Pattern => self.import_mask_channel(path, channel),
            PaintTarget::Surface => match PaintLayer::load(path) {
                Ok(layer) => {
                    self.replace_paint(layer);
                    true
                }
                Err(e) => self.say.error(e),
            },
        }
    }

    /// Writes the target layer as a PNG (atomically); errors go to the banner.
    pub fn export_layer(&mut self, path: &Path) -> bool {
        let written: Result<(), MaskError> = match self.tool.target {
            PaintTarget::Pattern => self.work.document.mask().save(path),
            PaintTarget::Surface => self.work.document.paint().save(path),
        };
        match written {
            Ok(()) => true,
            Err(e) => self.say.error(e),
        }
    }

    /// The paint layer resampled to `density` texels per model unit on the
    /// current shape (one undo step); refused beyond the memory budget.
    pub fn set_paint_density(&mut self, density: f64) -> bool {
        let (w, h) = self.tool.layer_size(&self.work.scene.shape, density);
        let bytes = crate::mask::layer_bytes(w, h).saturating_mul(2);
        if let Err(e) = crate::budget::check(|| format!("a {w}×{h} paint layer"), bytes) {
            return self.say.error(e);
        }
        let paint = self.work.document.paint();
        if (paint.width(), paint.height()) == (w, h) {
            return true;
        }
        let resampled = paint.resampled(w, h, self.work.scene.shape.periodic());
        self.replace_paint(resampled);
        true
    }
}
