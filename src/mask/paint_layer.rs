//! The paint layer: β painted on the surface itself, addressed by the
//! surface's own untiled texture coordinates (u, v) ∈ [0, 1]², over the
//! tiled pattern mask.
//!
//! Each texel holds the value painted there and its coverage c, straight
//! (as the file stores them, both on the 16-bit grid, so a save and a load
//! give back the same layer bit for bit). Everything that samples the layer
//! filters it premultiplied — value·c and c — so that between a painted and
//! an unpainted texel the paint fades out instead of its value fading
//! toward 0. The combination with the pattern is [`over_pattern`]:
//! β = mix(pattern β, value, c) = pattern·(1 − c) + value·c, the same
//! formula as `sample_beta` in `shaders/common.wgsl`.

use glam::DVec2;

use super::sample::{Addressing, bilinear};
use super::{BlendMask, MAX_MASK_SIDE};
use crate::scene::MaskFilter;

/// Default texel density of a new paint layer, in texels per model unit.
pub const DEFAULT_DENSITY: f64 = 256.0;
/// Smallest and largest texel density a user can pick.
pub const DENSITY_RANGE: (f64, f64) = (8.0, 4096.0);

/// β painted on the surface: value and coverage planes of one size.
#[derive(Clone, Debug, PartialEq)]
pub struct PaintLayer {
    value: BlendMask,
    coverage: BlendMask,
}

/// The one combination of the pattern's β with the paint layer's filtered
/// premultiplied value `paint` (= value·c) and coverage `coverage`.
pub fn over_pattern(pattern_beta: f64, paint: f64, coverage: f64) -> f64 {
    (pattern_beta.clamp(0.0, 1.0) * (1.0 - coverage) + paint).clamp(0.0, 1.0)
}

impl PaintLayer {
    /// A layer with nothing painted (coverage 0 everywhere).
    pub fn empty(width: u32, height: u32) -> Self {
        Self { value: BlendMask::filled(width, height, 0.0), coverage: BlendMask::filled(width, height, 0.0) }
    }

    /// A layer from row-major values and coverages in [0, 1] (a file's grey
    /// and alpha), rounded to the 16-bit grid; out-of-range numbers are
    /// clamped, NaN becomes 0.
    ///
    /// # Panics
    /// If the lengths do not match `width · height` (a programming error).
    pub fn from_straight(width: u32, height: u32, values: &[f32], coverages: &[f32]) -> Self {
        Self::from_straight_planes(width, height, values.to_vec(), coverages.to_vec())
    }

    /// [`PaintLayer::from_straight`], rounding the planes in place (an
    /// import's planes become the layer's without another copy).
    pub fn from_straight_planes(width: u32, height: u32, mut values: Vec<f32>, mut coverages: Vec<f32>) -> Self {
        assert_eq!(values.len(), coverages.len(), "paint layer planes differ in size");
        let plane = |v: &mut Vec<f32>| {
            v.iter_mut().for_each(|v| *v = on_grid(*v));
            BlendMask::from_values(width, height, std::mem::take(v))
        };
        Self { value: plane(&mut values), coverage: plane(&mut coverages) }
    }

    /// Width in texels (along u).
    pub fn width(&self) -> u32 {
        self.coverage.width()
    }

    /// Height in texels (along v).
    pub fn height(&self) -> u32 {
        self.coverage.height()
    }

    /// The value plane (straight: what is painted where anything is).
    pub fn values(&self) -> &BlendMask {
        &self.value
    }

    /// The coverage plane.
    pub fn coverage(&self) -> &BlendMask {
        &self.coverage
    }

    /// Both planes, for a stroke or the undo history (value, then coverage).
    pub fn planes_mut(&mut self) -> [&mut BlendMask; 2] {
        [&mut self.value, &mut self.coverage]
    }

    /// True when nothing is painted: the pattern shows everywhere and the
    /// renderer samples no paint texture.
    pub fn is_empty(&self) -> bool {
        self.coverage.uniform_value().is_some_and(|c| c <= 0.0)
    }

    /// The value painted at texel `(x, y)`.
    pub fn value_at(&self, x: u32, y: u32) -> f32 {
        self.value.texel(x, y)
    }

    /// Value × coverage at texel `(x, y)`: what the renderers filter.
    pub fn premultiplied_at(&self, x: u32, y: u32) -> f32 {
        self.value.texel(x, y) * self.coverage.texel(x, y)
    }

    /// The filtered premultiplied value and coverage at surface coordinate
    /// `uv`, as the GPU samples its two premultiplied planes.
    pub fn sample(&self, uv: DVec2, filter: MaskFilter, addressing: Addressing) -> (f64, f64) {
        let size = (self.width(), self.height());
        let paint = bilinear_or_nearest(size, uv, filter, addressing, |x, y| f64::from(self.premultiplied_at(x, y)));
        let coverage = self.coverage.sample_addressed(uv, filter, addressing);
        (paint, coverage)
    }

    /// β at a fragment whose pattern β is `pattern_beta` and whose untiled
    /// surface coordinate is `uv`, sampled as the GPU samples the layer.
    pub fn over(&self, pattern_beta: f64, uv: DVec2, filter: MaskFilter, addressing: Addressing) -> f64 {
        let (paint, coverage) = self.sample(uv, filter, addressing);
        over_pattern(pattern_beta, paint, coverage)
    }

    /// The same painting at another size: premultiplied value and coverage
    /// resampled bilinearly (with the surface's addressing at the edges),
    /// the value divided back out.
    pub fn resampled(&self, width: u32, height: u32, addressing: Addressing) -> Self {
        let texels = (width as usize) * (height as usize);
        let (mut values, mut coverages) = (Vec::with_capacity(texels), Vec::with_capacity(texels));
        for y in 0..height {
            for x in 0..width {
                let uv = DVec2::new((f64::from(x) + 0.5) / f64::from(width), (f64::from(y) + 0.5) / f64::from(height));
                let (paint, coverage) = self.sample(uv, MaskFilter::Bilinear, addressing);
                coverages.push(coverage as f32);
                values.push(if coverage > 0.0 { (paint / coverage) as f32 } else { 0.0 });
            }
        }
        Self::from_straight(width, height, &values, &coverages)
    }

    /// The two planes, taken out (value, then coverage): what an undo step keeps.
    pub fn into_planes(self) -> [BlendMask; 2] {
        [self.value, self.coverage]
    }
}

fn bilinear_or_nearest(
    size: (u32, u32),
    uv: DVec2,
    filter: MaskFilter,
    addressing: Addressing,
    texel: impl Fn(u32, u32) -> f64,
) -> f64 {
    bilinear(size, uv, filter == MaskFilter::Nearest, addressing, texel)
}

/// CPU bytes of a `width × height` layer (two f32 planes); the GPU holds
/// two f16 planes with mip chains, about 2/3 of that again.
pub fn layer_bytes(width: u32, height: u32) -> u64 {
    u64::from(width) * u64::from(height) * 8
}

/// The texel density (texels per model unit along the longest row) of a
/// layer `width` texels wide on a surface whose longest row and column
/// measure `lengths`.
pub fn layer_density(lengths: (f64, f64), width: u32) -> f64 {
    if lengths.0 > 0.0 { f64::from(width) / lengths.0 } else { 0.0 }
}

/// The layer size for a surface whose longest row along u and longest
/// column along v measure `lengths` (model units) at `density` texels per
/// unit: round stamps stay round, within the mask side limit.
pub fn layer_size(lengths: (f64, f64), density: f64) -> (u32, u32) {
    let side = |length: f64| {
        let texels = (length * density).round();
        if texels.is_finite() { texels.clamp(1.0, f64::from(MAX_MASK_SIDE)) as u32 } else { 1 }
    };
    (side(lengths.0), side(lengths.1))
}

/// `v` in [0, 1] on the 16-bit grid (NaN: 0), as the brush rounds.
fn on_grid(v: f32) -> f32 {
    super::blend_toward(if v.is_nan() { 0.0 } else { v }, 0.0, 0.0)
}

/// What one fragment's β is made of: the tiled pattern and, where anything
/// is painted, the surface's paint layer. Everything that shades (the GPU
/// renderer, the f64 reference, the feature decision) takes this; a bare
/// [`BlendMask`] converts into it without a paint layer.
#[derive(Clone, Copy, Debug)]
pub struct BlendLayers<'a> {
    /// The tiled pattern mask, seen through the texture matrix.
    pub pattern: &'a BlendMask,
    /// The paint layer, if the scene has one.
    pub paint: Option<&'a PaintLayer>,
}

impl<'a> From<&'a BlendMask> for BlendLayers<'a> {
    fn from(pattern: &'a BlendMask) -> Self {
        Self { pattern, paint: None }
    }
}

impl<'a> BlendLayers<'a> {
    /// The pattern with a paint layer.
    pub fn new(pattern: &'a BlendMask, paint: &'a PaintLayer) -> Self {
        Self { pattern, paint: Some(paint) }
    }

    /// The paint layer if anything is painted on it (else it is not sampled).
    pub fn painted(&self) -> Option<&'a PaintLayer> {
        self.paint.filter(|p| !p.is_empty())
    }

    /// β at a fragment with tiled texcoord `texcoord` and surface coordinate
    /// `uv`, in f64, sampled as the GPU samples (the f64 reference's β).
    pub fn beta(&self, texcoord: DVec2, uv: DVec2, filter: MaskFilter, addressing: Addressing) -> f64 {
        let pattern = self.pattern.sample(texcoord, filter);
        match self.painted() {
            Some(paint) => paint.over(pattern, uv, filter, addressing),
            None => pattern,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coverage_mixes_the_pattern_toward_the_painted_value() {
        assert_eq!(over_pattern(0.2, 0.0, 0.0), 0.2, "nothing painted: the pattern");
        assert_eq!(over_pattern(0.2, 0.9, 1.0), 0.9, "full coverage: the paint");
        assert!((over_pattern(0.2, 0.5 * 0.9, 0.5) - (0.2 * 0.5 + 0.9 * 0.5)).abs() < 1e-12, "mix by coverage");
        assert_eq!(over_pattern(7.0, 0.0, 0.0), 1.0, "β stays in [0, 1]");
    }

    #[test]
    fn straight_values_are_kept_and_filtered_premultiplied() {
        let values = [0.0, 0.25, 1.0, 0.6];
        let coverages = [0.0, 1.0, 0.5, f32::NAN];
        let layer = PaintLayer::from_straight(2, 2, &values, &coverages);
        assert!((layer.value_at(1, 0) - 0.25).abs() < 1e-4, "16-bit grid");
        assert_eq!(layer.value_at(0, 1), 1.0);
        assert_eq!(layer.coverage().texel(1, 1), 0.0, "NaN coverage is none");
        assert!((layer.premultiplied_at(0, 1) - 0.5).abs() < 1e-4);
        // Half way between a painted texel (1 at coverage 1) and an unpainted one: half the paint, not a darker value.
        let edge = PaintLayer::from_straight(2, 1, &[1.0, 0.0], &[1.0, 0.0]);
        let (paint, coverage) = edge.sample(DVec2::new(0.5, 0.5), MaskFilter::Bilinear, (false, false));
        assert_eq!((paint, coverage), (0.5, 0.5));
        assert_eq!(over_pattern(1.0, paint, coverage), 1.0, "white paint over a white pattern stays white");
        assert!(!layer.is_empty());
        assert!(PaintLayer::empty(3, 2).is_empty());
    }

    #[test]
    fn an_empty_layer_leaves_the_pattern_bit_for_bit() {
        let pattern = BlendMask::from_values(2, 1, vec![0.3, 0.7]);
        let empty = PaintLayer::empty(4, 4);
        let layers = BlendLayers::new(&pattern, &empty);
        let uv = DVec2::new(0.1, 0.4);
        let alone = BlendLayers::from(&pattern).beta(uv, uv, MaskFilter::Bilinear, (true, true));
        assert_eq!(layers.beta(uv, uv, MaskFilter::Bilinear, (true, true)), alone);
        assert!(layers.painted().is_none());
    }

    #[test]
    fn sizes_follow_the_surface_and_stay_within_limits() {
        assert_eq!(layer_size((17.0, 0.75), 256.0), (4352, 192));
        assert_eq!(layer_size((1e9, 0.0), 256.0), (MAX_MASK_SIDE, 1));
        assert_eq!(layer_size((f64::NAN, 1.0), 16.0), (1, 16));
        let layer = PaintLayer::from_straight(2, 1, &[0.8, 0.0], &[1.0, 0.0]);
        let wide = layer.resampled(8, 1, (false, false));
        assert_eq!(wide.coverage().texel(0, 0), 1.0);
        assert_eq!(wide.coverage().texel(7, 0), 0.0);
        assert!((wide.value_at(4, 0) - 0.8).abs() < 1e-4, "the value, not darkened by the unpainted side");
        assert_eq!(layer_bytes(100, 10), 8000);
    }
}
