//! The grey blend mask: β per texel (the red channel of the seed's texture),
//! its PNG input/output and the built-in figure pattern.

mod brush;
mod brush_fields;
mod decode;
mod figure;
mod fill;
mod generate;
mod history;
mod io;
mod normal_map;
mod paint_brush;
mod paint_io;
mod paint_layer;
mod patterns;
mod region;
mod sample;
mod smear;
mod stroke;
mod stroke_layer;
mod surface_atlas;
mod symmetry;
mod textures;

pub use brush::{
    Brush, BrushMode, FalloffCurve, PressureUse, RADIUS_RANGE, SPACING_FRACTION, blend_toward, dab_bounds, falloff,
};
pub use brush_fields::BRUSH_FIELDS;
pub use figure::figure_mask;
pub use fill::{FillBy, beta_region, flood};
pub use generate::{Generator, Levels, mean_curvature, perlin, surface_field};
pub use history::{DEFAULT_BUDGET_BYTES, MaskHistory, StrokeRecorder, TILE};
pub use io::{ImportChannel, MAX_MASK_SIDE, MaskError};
pub use normal_map::{FLAT_TEXEL, NormalMap, normal_map_bytes};
pub use paint_layer::{
    BlendLayers, DEFAULT_DENSITY, DENSITY_RANGE, PaintLayer, layer_bytes, layer_density, layer_size, over_pattern,
};
pub use patterns::MaskPattern;
pub use region::TexelRect;
pub use sample::{Addressing, REPEAT, bilinear};
pub use stroke::{Dab, PointerSample, StrokeEngine};
pub use stroke_layer::StrokeLayer;
pub use surface_atlas::{SurfaceAtlas, texel_uv};
pub use symmetry::Symmetry;
pub use textures::{SceneTextures, TexturesRevision};

use std::collections::VecDeque;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

/// How many region edits a mask remembers for [`BlendMask::changed_since`].
const CHANGE_LOG_LEN: usize = 256;

static NEXT_REVISION: AtomicU64 = AtomicU64::new(1);

fn next_revision() -> u64 {
    NEXT_REVISION.fetch_add(1, Ordering::Relaxed)
}

/// A W × H grid of β values, row 0 at texcoord t = 0.
///
/// Every content change gets a new process-unique `revision`, so a renderer
/// can tell in O(1) whether it must upload again, and edits of a region are
/// logged so it can upload only the rectangle that changed. A clone keeps
/// the history it shares with the original.
#[derive(Clone, Debug)]
pub struct BlendMask {
    width: u32,
    height: u32,
    values: Vec<f32>,
    revision: u64,
    /// Region edits after `log_start`, oldest first: (revision after the edit, rect).
    log: VecDeque<(u64, TexelRect)>,
    log_start: u64,
    uniform: OnceLock<Option<f32>>,
}

impl PartialEq for BlendMask {
    fn eq(&self, other: &Self) -> bool {
        self.width == other.width && self.height == other.height && self.values == other.values
    }
}

impl BlendMask {
    /// A mask of one constant value.
    pub fn filled(width: u32, height: u32, beta: f32) -> Self {
        Self::from_values(width, height, vec![beta; width as usize * height as usize])
    }

    /// A mask from row-major values; `values.len()` must be `width · height`.
    ///
    /// # Panics
    /// If the length does not match (a programming error, not user input).
    pub fn from_values(width: u32, height: u32, values: Vec<f32>) -> Self {
        assert_eq!(values.len(), width as usize * height as usize, "mask size mismatch");
        assert!(width > 0 && height > 0, "mask must not be empty");
        let revision = next_revision();
        Self { width, height, values, revision, log: VecDeque::new(), log_start: revision, uniform: OnceLock::new() }
    }

    /// Width in texels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in texels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Row-major β values.
    pub fn values(&self) -> &[f32] {
        &self.values
    }

    /// Identifies the current content; changes on every edit.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// β at texel `(x, y)`.
    pub fn texel(&self, x: u32, y: u32) -> f32 {
        self.values[y as usize * self.width as usize + x as usize]
    }

    /// Mutable access to all values; bumps the revision (a whole-mask change).
    pub fn values_mut(&mut self) -> &mut [f32] {
        self.revision = next_revision();
        self.log.clear();
        self.log_start = self.revision;
        self.uniform = OnceLock::new();
        &mut self.values
    }

    /// Mutable access for an edit that changes only texels inside `rect`
    /// (the caller's promise); bumps the revision and logs the rectangle.
    pub fn values_mut_within(&mut self, rect: TexelRect) -> &mut [f32] {
        self.revision = next_revision();
        self.log.push_back((self.revision, rect.clamped(self.width, self.height)));
        if self.log.len() > CHANGE_LOG_LEN
            && let Some((dropped, _)) = self.log.pop_front()
        {
            self.log_start = dropped;
        }
        self.uniform = OnceLock::new();
        &mut self.values
    }

    /// The rectangle that covers every change since this mask was at
    /// `revision`: empty if nothing changed, None if `revision` is not a
    /// state of this mask's history (another mask, a copy that went its own
    /// way, or older than the log) — then everything must be treated as changed.
    pub fn changed_since(&self, revision: u64) -> Option<TexelRect> {
        let known = revision == self.log_start || self.log.iter().any(|(r, _)| *r == revision);
        if !known {
            return None;
        }
        let newer = self.log.iter().filter(|(r, _)| *r > revision);
        Some(newer.fold(TexelRect::default(), |acc, (_, rect)| acc.union(*rect)))
    }

    /// β if every texel has the same value (cached until the next edit).
    pub fn uniform_value(&self) -> Option<f32> {
        *self.uniform.get_or_init(|| {
            let first = self.values[0];
            self.values.iter().all(|v| v.to_bits() == first.to_bits()).then_some(first)
        })
    }
}

impl Default for BlendMask {
    /// The built-in figure pattern.
    fn default() -> Self {
        figure_mask(256)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn region_edits_are_reported_since_a_revision() {
        let mut mask = BlendMask::filled(16, 16, 0.0);
        let start = mask.revision();
        assert_eq!(mask.changed_since(start), Some(TexelRect::default()));
        mask.values_mut_within(TexelRect { x: 2, y: 2, width: 3, height: 3 })[2 * 16 + 2] = 1.0;
        let middle = mask.revision();
        mask.values_mut_within(TexelRect { x: 10, y: 1, width: 2, height: 2 })[16 + 10] = 1.0;
        assert_eq!(mask.changed_since(start), Some(TexelRect { x: 2, y: 1, width: 10, height: 4 }));
        assert_eq!(mask.changed_since(middle), Some(TexelRect { x: 10, y: 1, width: 2, height: 2 }));
        assert_eq!(mask.changed_since(BlendMask::filled(2, 2, 0.0).revision()), None, "another mask's revision");
        let mut copy = mask.clone();
        assert_eq!(copy.changed_since(start), mask.changed_since(start), "a clone shares the history so far");
        copy.values_mut_within(TexelRect { x: 0, y: 0, width: 1, height: 1 })[0] = 1.0;
        mask.values_mut_within(TexelRect { x: 5, y: 5, width: 1, height: 1 })[85] = 1.0;
        assert_eq!(mask.changed_since(copy.revision()), None, "the copy's own edit is not in the original's history");
        mask.values_mut()[0] = 0.5;
        assert_eq!(mask.changed_since(middle), None, "a whole-mask edit");
    }

    #[test]
    fn the_log_forgets_old_edits_safely() {
        let mut mask = BlendMask::filled(4, 4, 0.0);
        let start = mask.revision();
        for _ in 0..=CHANGE_LOG_LEN {
            mask.values_mut_within(TexelRect { x: 0, y: 0, width: 1, height: 1 });
        }
        assert_eq!(mask.changed_since(start), None);
    }

    #[test]
    fn uniform_value_follows_edits() {
        let mut mask = BlendMask::filled(4, 4, 0.25);
        assert_eq!(mask.uniform_value(), Some(0.25));
        mask.values_mut_within(TexelRect { x: 1, y: 1, width: 1, height: 1 })[5] = 0.5;
        assert_eq!(mask.uniform_value(), None);
        assert_eq!(BlendMask::default().uniform_value(), None);
    }
}
