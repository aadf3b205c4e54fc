//! The images a scene is shaded with, as one owned bundle: the tiled
//! pattern mask and the surface's paint layer (room for material maps).
//! Each image is shared copy-on-write (`Arc`), so a worker (export, the
//! accuracy ladder) or the renderer takes the bundle without copying
//! pixels, and an edit copies an image only while someone else holds it.

use std::sync::Arc;

use super::{BlendLayers, BlendMask, PaintLayer};

/// The scene's images: what the renderers sample and the document owns.
#[derive(Clone, Debug)]
pub struct SceneTextures {
    pattern: Arc<BlendMask>,
    paint: Arc<PaintLayer>,
}

/// What a drawing or a measurement of the images is stale against: the
/// revision of each image plane. Equal revisions: the same pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct TexturesRevision([u64; 3]);

impl BlendLayers<'_> {
    /// The revision of every plane the view shows (0 for a paint layer it
    /// has none of): equal revisions, the same pixels, so a renderer that
    /// uploaded these revisions has nothing to upload.
    pub fn revision(&self) -> TexturesRevision {
        let paint = |plane: fn(&PaintLayer) -> &BlendMask| self.paint.map_or(0, |p| plane(p).revision());
        TexturesRevision([self.pattern.revision(), paint(PaintLayer::values), paint(PaintLayer::coverage)])
    }
}

impl SceneTextures {
    /// A bundle of a pattern and a paint layer (empty: nothing painted).
    pub fn new(pattern: BlendMask, paint: PaintLayer) -> Self {
        Self { pattern: Arc::new(pattern), paint: Arc::new(paint) }
    }

    /// The bundle with `pattern` in place of its pattern (the paint layer shared).
    pub fn with_pattern(&self, pattern: BlendMask) -> Self {
        Self { pattern: Arc::new(pattern), paint: self.paint.clone() }
    }

    /// The bundle with `paint` in place of its paint layer (the pattern shared).
    pub fn with_paint(&self, paint: PaintLayer) -> Self {
        Self { pattern: self.pattern.clone(), paint: Arc::new(paint) }
    }

    /// The tiled pattern mask.
    pub fn pattern(&self) -> &Arc<BlendMask> {
        &self.pattern
    }

    /// The paint layer on the surface.
    pub fn paint(&self) -> &Arc<PaintLayer> {
        &self.paint
    }

    /// The pattern, to edit (copied first while someone else holds it).
    pub fn pattern_mut(&mut self) -> &mut BlendMask {
        Arc::make_mut(&mut self.pattern)
    }

    /// The paint layer, to edit (copied first while someone else holds it).
    pub fn paint_mut(&mut self) -> &mut PaintLayer {
        Arc::make_mut(&mut self.paint)
    }

    /// A bundle of its own with the same pixels: the document's planes are
    /// let go, so an edit of them no longer copies a whole plane first.
    /// (A worker calls it at once on a bundle it was handed: the copy is
    /// made there, not on the thread that edits.)
    pub fn detached(&self) -> Self {
        Self { pattern: Arc::new(BlendMask::clone(&self.pattern)), paint: Arc::new(PaintLayer::clone(&self.paint)) }
    }

    /// The borrowed view the renderers and the f64 reference sample.
    pub fn layers(&self) -> BlendLayers<'_> {
        BlendLayers::new(&self.pattern, &self.paint)
    }

    /// The revision of every image plane.
    pub fn revision(&self) -> TexturesRevision {
        self.layers().revision()
    }

    /// Every plane, to edit, in the undo history's plane order (each image
    /// copied first while someone else holds it).
    pub fn planes_mut(&mut self) -> [&mut BlendMask; 3] {
        let pattern = Arc::make_mut(&mut self.pattern);
        let [value, coverage] = Arc::make_mut(&mut self.paint).planes_mut();
        [pattern, value, coverage]
    }

    /// Every plane, in the undo history's plane order (pattern, paint value, paint coverage).
    pub fn planes(&self) -> [&BlendMask; 3] {
        [&self.pattern, self.paint.values(), self.paint.coverage()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_bundle_is_copied_on_write_and_the_revision_follows_the_edit() {
        let mut textures = SceneTextures::new(BlendMask::filled(4, 4, 0.0), PaintLayer::empty(8, 4));
        let held = textures.clone();
        assert!(Arc::ptr_eq(held.pattern(), textures.pattern()), "a clone shares the pixels");
        let before = textures.revision();
        textures.pattern_mut().values_mut()[5] = 1.0;
        assert!(!Arc::ptr_eq(held.pattern(), textures.pattern()), "an edit copies what another holds");
        assert_eq!(held.pattern().values()[5], 0.0, "the held bundle keeps its pixels");
        assert_ne!(textures.revision(), before);
        assert_eq!(held.revision(), before);
    }
}
