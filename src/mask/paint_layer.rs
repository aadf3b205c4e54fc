//! The paint layer: β painted on the surface itself, addressed by the
//! surface's own untiled texture coordinates (u, v) ∈ [0, 1]², over the
//! tiled pattern mask.
//!
//! Each texel holds a coverage c and the value painted there. The layer keeps
//! them premultiplied — one plane of value·c, one of c — so that filtering
//! between a painted and an unpainted texel fades the paint out instead of
//! fading its value toward 0, and a brush stamp is the same move toward a
//! target on both planes (`blend_toward`). The combination with the pattern
//! is [`over_pattern`]: β = mix(pattern β, value, c) = pattern·(1 − c) + value·c,
//! the same formula as `sample_beta` in `shaders/common.wgsl`.

use glam::DVec2;

use super::sample::Addressing;
use super::{BlendMask, MAX_MASK_SIDE};
use crate::scene::MaskFilter;

/// Default texel density of a new paint layer, in texels per model unit.
pub const DEFAULT_DENSITY: f64 = 256.0;
/// Smallest and largest texel density a user can pick.
pub const DENSITY_RANGE: (f64, f64) = (8.0, 4096.0);

/// β painted on the surface: premultiplied value and coverage planes of one size.
#[derive(Clone, Debug, PartialEq)]
pub struct PaintLayer {
    paint: BlendMask,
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
        Self { paint: BlendMask::filled(width, height, 0.0), coverage: BlendMask::filled(width, height, 0.0) }
    }

    /// A layer from straight (not premultiplied) row-major values and
    /// coverages in [0, 1] (a file's grey and alpha); out-of-range numbers
    /// are clamped, NaN becomes 0.
    ///
    /// # Panics
    /// If the lengths do not match `width · height` (a programming error).
    pub fn from_straight(width: u32, height: u32, values: &[f32], coverages: &[f32]) -> Self {
        assert_eq!(values.len(), coverages.len(), "paint layer planes differ in size");
        let unit = |v: f32| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
        let coverage: Vec<f32> = coverages.iter().map(|c| on_grid(unit(*c))).collect();
        let paint = values.iter().zip(&coverage).map(|(v, c)| on_grid(unit(*v) * c).min(*c)).collect();
        Self {
            paint: BlendMask::from_values(width, height, paint),
            coverage: BlendMask::from_values(width, height, coverage),
        }
    }

    /// Width in texels (along u).
    pub fn width(&self) -> u32 {
        self.coverage.width()
    }

    /// Height in texels (along v).
    pub fn height(&self) -> u32 {
        self.coverage.height()
    }

    /// The premultiplied value plane (value · coverage), as the GPU samples it.
    pub fn paint(&self) -> &BlendMask {
        &self.paint
    }

    /// The coverage plane.
    pub fn coverage(&self) -> &BlendMask {
        &self.coverage
    }

    /// Both planes, for a stroke or the undo history (paint, then coverage).
    pub fn planes_mut(&mut self) -> [&mut BlendMask; 2] {
        [&mut self.paint, &mut self.coverage]
    }

    /// True when nothing is painted: the pattern shows everywhere and the
    /// renderer samples no paint texture.
    pub fn is_empty(&self) -> bool {
        self.coverage.uniform_value().is_some_and(|c| c <= 0.0)
    }

    /// The straight value painted at texel `(x, y)` (0 where nothing is).
    pub fn value(&self, x: u32, y: u32) -> f32 {
        let c = self.coverage.texel(x, y);
        if c > 0.0 { (self.paint.texel(x, y) / c).min(1.0) } else { 0.0 }
    }

    /// Straight values and coverages, row-major (what a file stores).
    pub fn straight(&self) -> (Vec<f32>, Vec<f32>) {
        let (w, h) = (self.width(), self.height());
        let values = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| self.value(x, y)).collect();
        (values, self.coverage.values().to_vec())
    }

    /// β at a fragment whose pattern β is `pattern_beta` and whose untiled
    /// surface coordinate is `uv`, sampled as the GPU samples the layer.
    pub fn over(&self, pattern_beta: f64, uv: DVec2, filter: MaskFilter, addressing: Addressing) -> f64 {
        let paint = self.paint.sample_addressed(uv, filter, addressing);
        let coverage = self.coverage.sample_addressed(uv, filter, addressing);
        over_pattern(pattern_beta, paint, coverage)
    }

    /// The same painting at another size (bilinear on the premultiplied
    /// planes, with the surface's addressing at the edges).
    pub fn resampled(&self, width: u32, height: u32, addressing: Addressing) -> Self {
        let plane = |source: &BlendMask| {
            let values = (0..height)
                .flat_map(|y| (0..width).map(move |x| (x, y)))
                .map(|(x, y)| {
                    let uv =
                        DVec2::new((f64::from(x) + 0.5) / f64::from(width), (f64::from(y) + 0.5) / f64::from(height));
                    on_grid(source.sample_addressed(uv, MaskFilter::Bilinear, addressing) as f32)
                })
                .collect();
            BlendMask::from_values(width, height, values)
        };
        Self { paint: plane(&self.paint), coverage: plane(&self.coverage) }
    }

    /// Bytes the two planes take on the CPU.
    pub fn bytes(&self) -> u64 {
        layer_bytes(self.width(), self.height())
    }
}

/// CPU bytes of a `width × height` layer (two f32 planes); the GPU holds
/// two f16 planes with mip chains, about 2/3 of that again.
pub fn layer_bytes(width: u32, height: u32) -> u64 {
    u64::from(width) * u64::from(height) * 8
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

fn on_grid(v: f32) -> f32 {
    f32::from((v.clamp(0.0, 1.0) * 65535.0 + 0.5) as u16) / 65535.0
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
    fn straight_values_round_trip_through_the_premultiplied_planes() {
        let values = [0.0, 0.25, 1.0, 0.6];
        let coverages = [0.0, 1.0, 0.5, f32::NAN];
        let layer = PaintLayer::from_straight(2, 2, &values, &coverages);
        assert!((layer.value(1, 0) - 0.25).abs() < 1e-4, "16-bit grid");
        assert!((layer.value(0, 1) - 1.0).abs() < 1e-4);
        assert_eq!(layer.coverage().texel(1, 1), 0.0, "NaN coverage is none");
        assert_eq!(layer.value(0, 0), 0.0);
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
        let layer = PaintLayer::from_straight(2, 1, &[1.0, 1.0], &[1.0, 0.0]);
        let wide = layer.resampled(8, 1, (false, false));
        assert_eq!(wide.coverage().texel(0, 0), 1.0);
        assert_eq!(wide.coverage().texel(7, 0), 0.0);
        assert_eq!(layer_bytes(100, 10), 8000);
    }
}
