//! The f64 reference and its floor kept from one ladder run to the next
//! while the scene is unchanged: the Accuracy window's next run on the same
//! view, images and size starts at its first level instead of spending
//! seconds of f64 shading (4 × 4 and 8 × 8 samples a pixel) on the same image.

use std::sync::Arc;

use super::ImageError;
use crate::gpu::GpuError;
use crate::mask::{BlendLayers, TexturesRevision};
use crate::scene::Scene;

/// What a run's reference depends on: the whole scene (a model or normal
/// map compares by content), the images' revisions (process-unique: equal
/// revisions, the same pixels) and the size.
#[derive(Clone, PartialEq)]
struct Key {
    scene: Scene,
    textures: TexturesRevision,
    size: (u32, u32),
}

/// One run's reference and floor, for the next run of the same scene.
#[derive(Default)]
pub struct ReferenceMemo {
    kept: Option<(Key, Arc<image::RgbaImage>, Option<ImageError>)>,
    computed: usize,
}

impl ReferenceMemo {
    /// How many reference images this memo has had rendered (a run that
    /// reused the kept one rendered none).
    pub fn computed(&self) -> usize {
        self.computed
    }

    /// The reference of `scene` with `mask` at `size`: the kept one when
    /// they are what it was made of, else `render`'s (then kept).
    pub(super) fn reference(
        &mut self,
        scene: &Scene,
        mask: BlendLayers<'_>,
        size: (u32, u32),
        render: impl FnOnce() -> Result<image::RgbaImage, GpuError>,
    ) -> Result<Arc<image::RgbaImage>, GpuError> {
        let key = Key { scene: scene.clone(), textures: mask.revision(), size };
        if let Some((kept, image, _)) = &self.kept
            && *kept == key
        {
            return Ok(Arc::clone(image));
        }
        self.kept = None;
        let image = Arc::new(render()?);
        self.computed += 1;
        self.kept = Some((key, Arc::clone(&image), None));
        Ok(image)
    }

    /// The floor kept for the reference last asked for, if it was measured.
    pub(super) fn kept_floor(&self) -> Option<ImageError> {
        self.kept.as_ref().and_then(|(_, _, floor)| *floor)
    }

    /// The floor of the reference last asked for: kept, or `measure`'s (then kept).
    pub(super) fn floor(
        &mut self,
        measure: impl FnOnce() -> Result<ImageError, GpuError>,
    ) -> Result<ImageError, GpuError> {
        match &mut self.kept {
            Some((_, _, Some(floor))) => Ok(*floor),
            Some((_, _, slot)) => Ok(*slot.insert(measure()?)),
            None => measure(),
        }
    }
}
