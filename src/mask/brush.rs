//! Brushes that paint β: a round dab with a falloff curve, laid down by a
//! stroke (see `stroke`) into the stroke's own layer (see `stroke_layer`),
//! which caps it at the brush's opacity; or blurring and smudging what is
//! there (see `smear`). The pattern mask tiles, so its dabs wrap around its
//! edges; the paint layer's are round on the surface (see `paint_brush`).

use serde::{Deserialize, Serialize};

use super::history::wrapped_runs;
use super::smear::{DabTexels, Grid, Smear};
use super::stroke::Dab;
use super::stroke_layer::{Composite, StrokeLayer};
use super::{BlendMask, TexelRect};

/// Stamp spacing as a fraction of the radius, by default.
pub const SPACING_FRACTION: f32 = 0.25;
/// Smallest and largest brush radius in texels.
pub const RADIUS_RANGE: (f32, f32) = (0.5, 1024.0);

/// What a dab does to β.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum BrushMode {
    /// Paints the brush's value.
    #[default]
    Paint,
    /// The pattern: β toward 0; the paint layer: removes paint.
    Erase,
    /// Averages β with its neighbours under the dab.
    Blur,
    /// Drags β along the stroke.
    Smudge,
    /// A click fills a region, an island or a face (see `fill`).
    Fill,
}

impl BrushMode {
    /// Every mode, in the Mask tab's order.
    pub const ALL: [Self; 5] = [Self::Paint, Self::Erase, Self::Blur, Self::Smudge, Self::Fill];

    /// The mode's name in the editor.
    pub fn label(self) -> &'static str {
        match self {
            Self::Paint => "Paint",
            Self::Erase => "Erase",
            Self::Blur => "Blur",
            Self::Smudge => "Smudge",
            Self::Fill => "Fill",
        }
    }
}

/// The shape of a dab's edge, from the hard core (`hardness`) out to its rim.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum FalloffCurve {
    /// A smoothstep: soft at both ends of the ramp.
    #[default]
    Smooth,
    /// A straight ramp.
    Linear,
    /// Falls quickly from the core, (1 − t)².
    Sharp,
    /// A dome, √(1 − t²): full almost to the rim.
    Dome,
}

impl FalloffCurve {
    /// Every curve, in the Mask tab's order.
    pub const ALL: [Self; 4] = [Self::Smooth, Self::Linear, Self::Sharp, Self::Dome];

    /// The curve's name in the editor.
    pub fn label(self) -> &'static str {
        match self {
            Self::Smooth => "Smooth",
            Self::Linear => "Linear",
            Self::Sharp => "Sharp",
            Self::Dome => "Dome",
        }
    }

    /// The weight at ramp parameter `t` ∈ [0, 1] (0 at the core, 1 at the rim).
    #[inline]
    fn at(self, t: f32) -> f32 {
        match self {
            Self::Smooth => 1.0 - t * t * (3.0 - 2.0 * t),
            Self::Linear => 1.0 - t,
            Self::Sharp => (1.0 - t) * (1.0 - t),
            Self::Dome => (1.0 - t * t).max(0.0).sqrt(),
        }
    }
}

/// What pen pressure changes (a mouse presses fully).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PressureUse {
    /// Pressure scales the radius.
    pub size: bool,
    /// Pressure scales the opacity.
    pub opacity: bool,
}

/// Brush settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Brush {
    /// Radius in texels of the layer painted.
    pub radius: f32,
    /// Fraction of the radius painted at full weight (1 = hard edge, 0 = soft all the way).
    pub hardness: f32,
    /// The edge's shape beyond the hard core.
    pub falloff: FalloffCurve,
    /// How much one dab adds to the stroke, at its centre.
    pub flow: f32,
    /// The most a stroke reaches, however often it overlaps itself.
    pub opacity: f32,
    /// The β painted: 0 = material 0 … 1 = material 1.
    pub value: f32,
    /// What a dab does.
    pub mode: BrushMode,
    /// Distance between dabs along a stroke, as a fraction of the radius.
    pub spacing: f32,
    /// The lazy mouse's string, in radii: the brush follows the pointer
    /// only once the string is taut (0 = off).
    pub stabilizer: f32,
    /// Each dab's radius shrinks by up to this fraction at random.
    pub jitter_size: f32,
    /// Each dab moves up to this many radii from the stroke at random.
    pub jitter_position: f32,
    /// What pen pressure changes.
    pub pressure: PressureUse,
}

impl Default for Brush {
    fn default() -> Self {
        Self {
            radius: 16.0,
            hardness: 0.6,
            falloff: FalloffCurve::Smooth,
            flow: 1.0,
            opacity: 1.0,
            value: 1.0,
            mode: BrushMode::Paint,
            spacing: SPACING_FRACTION,
            stabilizer: 0.0,
            jitter_size: 0.0,
            jitter_position: 0.0,
            pressure: PressureUse::default(),
        }
    }
}

/// Weight of a smooth dab at distance `d` (in radii) from its center: 1
/// inside the hard core (`d ≤ hardness`), a smoothstep down to 0 at `d = 1`.
pub fn falloff(d: f32, hardness: f32) -> f32 {
    Falloff::new(hardness, FalloffCurve::Smooth).at(d)
}

/// A dab's weight by distance, with its per-brush constants computed once.
#[derive(Clone, Copy)]
pub(super) struct Falloff {
    hardness: f32,
    inv_ramp: f32,
    curve: FalloffCurve,
}

impl Falloff {
    pub(super) fn new(hardness: f32, curve: FalloffCurve) -> Self {
        let hardness = hardness.clamp(0.0, 1.0);
        Self { hardness, inv_ramp: if hardness < 1.0 { 1.0 / (1.0 - hardness) } else { 0.0 }, curve }
    }

    /// The ramp parameter at `d` radii: 0 in the hard core, 1 at the rim.
    #[inline]
    fn ramp(self, d: f32) -> f32 {
        ((d - self.hardness) * self.inv_ramp).clamp(0.0, 1.0)
    }

    /// The weight at `d` radii from the centre (0 from the rim on).
    #[inline]
    pub(super) fn at(self, d: f32) -> f32 {
        if d >= 1.0 { 0.0 } else { self.curve.at(self.ramp(d)) }
    }

    /// Turns distances `d` (in radii, all < 1) into weights × `flow`, in place;
    /// one loop per curve (the curve is not chosen per texel, so each vectorizes).
    pub(super) fn weigh_in_place(self, d: &mut [f32], flow: f32) {
        let ramp = |d: f32| self.ramp(d);
        match self.curve {
            FalloffCurve::Smooth => d.iter_mut().for_each(|v| *v = FalloffCurve::Smooth.at(ramp(*v)) * flow),
            FalloffCurve::Linear => d.iter_mut().for_each(|v| *v = FalloffCurve::Linear.at(ramp(*v)) * flow),
            FalloffCurve::Sharp => d.iter_mut().for_each(|v| *v = FalloffCurve::Sharp.at(ramp(*v)) * flow),
            FalloffCurve::Dome => d.iter_mut().for_each(|v| *v = FalloffCurve::Dome.at(ramp(*v)) * flow),
        }
    }
}

/// β moved toward `target` by `amount`, clamped to [0, 1] and rounded to a
/// multiple of 1/65535 (so a 16-bit PNG and the undo history keep it exactly).
#[inline]
pub fn blend_toward(beta: f32, target: f32, amount: f32) -> f32 {
    let v = (beta + (target - beta) * amount.clamp(0.0, 1.0)).clamp(0.0, 1.0);
    // 0 ≤ v·65535 < 2²³: adding 2²³ leaves no fraction bits, so the sum is
    // rounded to an integer (to nearest); subtracting it back is exact.
    // Unlike `f32::round` without SSE4.1 or an integer cast, this vectorizes.
    const SHIFT: f32 = 8_388_608.0;
    ((v * 65535.0 + SHIFT) - SHIFT) / 65535.0
}

impl Brush {
    /// The value a paint dab moves β toward.
    pub fn target(&self) -> f32 {
        if self.mode == BrushMode::Erase { 0.0 } else { self.value.clamp(0.0, 1.0) }
    }

    /// Distance between dab centers along a stroke, in texels, at `radius`.
    pub fn spacing_at(&self, radius: f32) -> f32 {
        (radius * self.spacing.clamp(0.01, 10.0)).max(0.5)
    }

    /// Distance between dab centers along a stroke at the brush's radius.
    pub fn spacing(&self) -> f32 {
        self.spacing_at(self.radius)
    }

    /// Dabs of this brush at `centers`, at full pressure and without jitter.
    pub fn dabs_at(&self, centers: &[(f32, f32)]) -> Vec<Dab> {
        centers.iter().map(|c| Dab::at(self, *c)).collect()
    }

    /// The rectangle of a tiled `width × height` mask that `dabs` can change
    /// (the whole width or height where a dab crosses an edge).
    pub fn dirty_rect(&self, dabs: &[Dab], width: u32, height: u32) -> TexelRect {
        dabs.iter().fold(TexelRect::default(), |r, d| r.union(wrapped_rect(dab_bounds(d), width, height)))
    }

    /// The dab's weight by distance.
    pub(super) fn weight(&self) -> Falloff {
        Falloff::new(self.hardness, self.falloff)
    }

    /// How the stroke layer composites a paint or erase dab on `layer`.
    pub(super) fn composite(&self, paint_layer: bool) -> Composite {
        match (self.mode, paint_layer) {
            (BrushMode::Erase, true) => Composite::Erase,
            (_, true) => Composite::Over { target: self.target() },
            (_, false) => Composite::Pattern { target: self.target() },
        }
    }
}

/// The texels `(x0, y0, x1, y1)` a dab covers, before wrapping (may extend past the mask).
pub fn dab_bounds(dab: &Dab) -> (i64, i64, i64, i64) {
    let r = dab.radius;
    let lo = |c: f32| (c - r).floor() as i64;
    let hi = |c: f32| (c + r).ceil() as i64;
    (lo(dab.center.0), lo(dab.center.1), hi(dab.center.0), hi(dab.center.1))
}

/// The rectangle of a `width × height` layer that `bounds` (unwrapped)
/// changes: the whole width or height where it crosses an edge.
pub(super) fn wrapped_rect((x0, y0, x1, y1): (i64, i64, i64, i64), width: u32, height: u32) -> TexelRect {
    let span = |lo: i64, hi: i64, size: u32| -> (u32, u32) {
        let size_i = i64::from(size);
        if hi - lo >= size_i || lo.div_euclid(size_i) != (hi - 1).div_euclid(size_i) {
            (0, size)
        } else {
            (lo.rem_euclid(size_i) as u32, (hi - lo) as u32)
        }
    };
    let ((x, w), (y, h)) = (span(x0, x1, width), span(y0, y1, height));
    TexelRect { x, y, width: w, height: h }
}

/// The texels of a tiled `width × height` mask within a dab (wrapping
/// around the edges), each weighted by the brush's falloff × the dab's flow.
fn pattern_texels(brush: &Brush, dab: &Dab, (width, height): (u32, u32), texels: &mut DabTexels) {
    texels.clear();
    let (_, y0, _, y1) = dab_bounds(dab);
    let (center, r) = (dab.center, dab.radius.max(1e-6));
    let (inv_r, weight) = (1.0 / r, brush.weight());
    for y in y0..y1 {
        let dy = y as f32 + 0.5 - center.1;
        let half_sq = r * r - dy * dy;
        if half_sq <= 0.0 {
            continue;
        }
        // Texel centers x + 0.5 with |x + 0.5 − cx| < half lie in [x_lo, x_hi).
        let half = half_sq.sqrt();
        let x_lo = (center.0 - half - 0.5).ceil() as i64;
        let x_hi = (center.0 + half - 0.5).floor() as i64 + 1;
        let (mut x, dy2) = (x_lo, dy * dy);
        for (start, run) in wrapped_runs(x_lo, x_hi, width) {
            let dx0 = x as f32 + 0.5 - center.0;
            let out = texels.push_run_to_fill(y.rem_euclid(i64::from(height)) as u32, start, run as usize);
            for (k, d) in out.iter_mut().enumerate() {
                let dx = dx0 + k as f32;
                *d = ((dx * dx + dy2).sqrt() * inv_r).min(1.0);
            }
            weight.weigh_in_place(out, dab.flow);
            x += i64::from(run);
        }
    }
}

impl BlendMask {
    /// Lays `dabs` of `brush` into `stroke` on this (tiled) mask, logging one
    /// dirty rectangle for the renderer. `before_stamp` sees the values and
    /// each dab's footprint (unwrapped: x0, y0, x1, y1) before it is applied
    /// (the undo history saves the tiles under it).
    pub fn paint(
        &mut self,
        brush: &Brush,
        dabs: &[Dab],
        stroke: &mut StrokeLayer,
        before_stamp: &mut impl FnMut(&[f32], (i64, i64, i64, i64)),
    ) {
        let (w, h) = (self.width(), self.height());
        if dabs.is_empty() || !stroke.fits(w, h) {
            return;
        }
        let rect = brush.dirty_rect(dabs, w, h);
        let values = self.values_mut_within(rect);
        let mut texels = DabTexels::default();
        let grid = Grid { width: w, height: h, addressing: super::REPEAT };
        for dab in dabs {
            before_stamp(values, dab_bounds(dab));
            pattern_texels(brush, dab, (w, h), &mut texels);
            match Smear::of(brush, dab) {
                Some(smear) => texels.smear(smear, grid, [values, &mut []]),
                None => texels.add_to(stroke, dab.opacity, brush.composite(false), [values, &mut []]),
            }
        }
    }

    /// One whole stroke of `brush` with dabs at `centers`, unrecorded.
    pub fn paint_stroke(&mut self, brush: &Brush, centers: &[(f32, f32)]) {
        let mut stroke = StrokeLayer::new(self.width(), self.height());
        self.paint(brush, &brush.dabs_at(centers), &mut stroke, &mut |_, _| {});
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falloff_is_one_in_the_core_and_smooth_to_zero() {
        assert_eq!(falloff(0.0, 0.5), 1.0);
        assert_eq!(falloff(0.5, 0.5), 1.0);
        assert!((falloff(0.75, 0.5) - 0.5).abs() < 1e-6, "half way down at the middle of the ramp");
        assert_eq!(falloff(1.0, 0.5), 0.0);
        assert_eq!(falloff(0.99, 1.0), 1.0, "hardness 1 is a hard disc");
        let soft: Vec<f32> = (0..=10).map(|k| falloff(k as f32 / 10.0, 0.0)).collect();
        assert!(soft.windows(2).all(|w| w[1] <= w[0]), "monotone: {soft:?}");
    }

    #[test]
    fn blending_moves_toward_the_value_and_clamps() {
        assert_eq!(blend_toward(0.0, 1.0, 1.0), 1.0);
        assert!((blend_toward(0.0, 1.0, 0.25) - 0.25).abs() < 1.0 / 65535.0);
        assert_eq!(blend_toward(1.5, 1.0, 0.0), 1.0, "clamped even with no change");
        assert_eq!(blend_toward(0.5, 0.5, 1.0), blend_toward(0.5, 0.5, 0.3));
        let v = blend_toward(0.1234, 0.9, 0.37);
        assert_eq!((v * 65535.0).round() / 65535.0, v, "on the 16-bit grid");
    }

    /// Paints one stroke of `brush` with dabs at `centers` on `mask`.
    fn paint(mask: &mut BlendMask, brush: &Brush, centers: &[(f32, f32)]) {
        let dabs: Vec<Dab> = centers.iter().map(|c| Dab::at(brush, *c)).collect();
        let mut stroke = StrokeLayer::new(mask.width(), mask.height());
        mask.paint(brush, &dabs, &mut stroke, &mut |_, _| {});
    }

    #[test]
    fn eraser_paints_toward_zero() {
        let brush = Brush { mode: BrushMode::Erase, value: 1.0, hardness: 1.0, ..Brush::default() };
        let mut mask = BlendMask::filled(64, 64, 1.0);
        paint(&mut mask, &brush, &[(32.0, 32.0)]);
        assert_eq!(mask.texel(32, 32), 0.0);
        assert_eq!(mask.texel(0, 0), 1.0);
    }

    #[test]
    fn a_stamp_weights_every_texel_by_the_falloff_of_its_own_distance() {
        // Soft, partial strength, off-centre, and across the right edge.
        let brush = Brush { radius: 6.3, hardness: 0.3, flow: 0.8, value: 0.9, ..Brush::default() };
        let (w, h) = (24u32, 20u32);
        for center in [(10.3, 12.7), (22.6, 4.2)] {
            let mut mask = BlendMask::filled(w, h, 0.2);
            paint(&mut mask, &brush, &[center]);
            let values = mask.values();
            for y in 0..h {
                for x in 0..w {
                    // The nearest copy of the centre in the tiled mask.
                    let dx = (x as f32 + 0.5 - center.0 + w as f32 / 2.0).rem_euclid(w as f32) - w as f32 / 2.0;
                    let dy = (y as f32 + 0.5 - center.1 + h as f32 / 2.0).rem_euclid(h as f32) - h as f32 / 2.0;
                    let weight = falloff((dx * dx + dy * dy).sqrt() / brush.radius, brush.hardness);
                    let expected = blend_toward(0.2, 0.9, weight * brush.flow);
                    let got = values[(y * w + x) as usize];
                    assert!((got - expected).abs() <= 1.0 / 65535.0, "{center:?} ({x}, {y}): {got} vs {expected}");
                }
            }
        }
    }

    #[test]
    fn stamps_wrap_around_the_edges() {
        let brush = Brush { radius: 4.0, hardness: 1.0, ..Brush::default() };
        let mut mask = BlendMask::filled(32, 32, 0.0);
        paint(&mut mask, &brush, &[(0.0, 0.0)]);
        for (x, y) in [(0, 0), (31, 0), (0, 31), (31, 31)] {
            assert_eq!(mask.texel(x, y), 1.0, "({x}, {y})");
        }
        let rect = |c| wrapped_rect(dab_bounds(&Dab::at(&brush, c)), 32, 32);
        assert_eq!(rect((0.0, 0.0)), TexelRect::full(32, 32));
        assert_eq!(rect((16.0, 10.0)), TexelRect { x: 12, y: 6, width: 8, height: 8 });
    }

    #[test]
    fn falloff_curves_run_from_one_at_the_core_to_zero_at_the_rim() {
        for curve in FalloffCurve::ALL {
            let f = Falloff::new(0.2, curve);
            assert_eq!(f.at(0.1), 1.0, "{curve:?}");
            assert!(f.at(0.999) < 0.08, "{curve:?}: {}", f.at(0.999));
            assert_eq!(f.at(1.0), 0.0);
            let weights: Vec<f32> = (0..=20).map(|k| f.at(k as f32 / 20.0)).collect();
            assert!(weights.windows(2).all(|w| w[1] <= w[0]), "{curve:?} monotone: {weights:?}");
        }
        let mid = |curve| Falloff::new(0.0, curve).at(0.5);
        assert!(
            mid(FalloffCurve::Sharp) < mid(FalloffCurve::Linear) && mid(FalloffCurve::Linear) < mid(FalloffCurve::Dome)
        );
    }

    #[test]
    fn an_overlapping_stroke_stays_at_its_opacity_on_the_pattern() {
        let brush = Brush { radius: 6.0, hardness: 1.0, opacity: 0.4, flow: 0.5, ..Brush::default() };
        let mut mask = BlendMask::filled(64, 64, 0.0);
        let centers: Vec<(f32, f32)> = (0..40).map(|k| (20.0 + (k % 5) as f32, 30.0)).collect();
        paint(&mut mask, &brush, &centers);
        let peak = mask.values().iter().copied().fold(0.0, f32::max);
        assert!((peak - 0.4).abs() <= 1.0 / 65535.0, "40 overlapping dabs reach the opacity and no more: {peak}");
    }
}
