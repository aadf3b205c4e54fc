//! The grey blend mask: β per texel (the red channel of the seed's texture),
//! its PNG input/output and the built-in figure pattern.

mod figure;
mod io;
mod patterns;
mod sample;

pub use figure::figure_mask;
pub use io::{MAX_MASK_SIDE, MaskError};
pub use patterns::MaskPattern;

use std::sync::atomic::{AtomicU64, Ordering};

static NEXT_REVISION: AtomicU64 = AtomicU64::new(1);

fn next_revision() -> u64 {
    NEXT_REVISION.fetch_add(1, Ordering::Relaxed)
}

/// A W × H grid of β values, row 0 at texcoord t = 0.
///
/// Every content change gets a new process-unique `revision`, so a renderer
/// can tell in O(1) whether it must upload again.
#[derive(Clone, Debug)]
pub struct BlendMask {
    width: u32,
    height: u32,
    values: Vec<f32>,
    revision: u64,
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
        Self { width, height, values, revision: next_revision() }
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

    /// Mutable access to the values; bumps the revision.
    pub fn values_mut(&mut self) -> &mut [f32] {
        self.revision = next_revision();
        &mut self.values
    }
}

impl Default for BlendMask {
    /// The built-in figure pattern.
    fn default() -> Self {
        figure_mask(256)
    }
}
