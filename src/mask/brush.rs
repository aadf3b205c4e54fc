//! Brushes that paint β: a round stamp with a hardness falloff, blended
//! toward a value by a strength, and strokes that place stamps evenly
//! between pointer events so fast strokes leave no gaps. The mask tiles, so
//! stamps wrap around its edges.

use serde::{Deserialize, Serialize};

use super::history::wrapped_runs;
use super::{BlendMask, TexelRect};

/// Stamp spacing as a fraction of the radius.
pub const SPACING_FRACTION: f32 = 0.25;
/// Smallest and largest brush radius in texels.
pub const RADIUS_RANGE: (f32, f32) = (0.5, 1024.0);

/// Brush settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Brush {
    /// Radius in mask texels.
    pub radius: f32,
    /// Fraction of the radius painted at full strength (1 = hard edge, 0 = soft all the way).
    pub hardness: f32,
    /// How far one stamp moves β toward the value, at the brush center (flow).
    pub strength: f32,
    /// The β painted: 0 = material 0 … 1 = material 1.
    pub value: f32,
    /// Paints toward 0 (material 0) whatever `value` is.
    pub eraser: bool,
}

impl Default for Brush {
    fn default() -> Self {
        Self { radius: 16.0, hardness: 0.6, strength: 1.0, value: 1.0, eraser: false }
    }
}

/// Weight of a stamp at distance `d` (in radii) from its center: 1 inside
/// the hard core (`d ≤ hardness`), a smoothstep down to 0 at `d = 1`.
pub fn falloff(d: f32, hardness: f32) -> f32 {
    Falloff::new(hardness).at(d)
}

/// [`falloff`] with its per-brush constants computed once.
#[derive(Clone, Copy)]
pub(super) struct Falloff {
    hardness: f32,
    inv_ramp: f32,
}

impl Falloff {
    pub(super) fn new(hardness: f32) -> Self {
        let hardness = hardness.clamp(0.0, 1.0);
        Self { hardness, inv_ramp: if hardness < 1.0 { 1.0 / (1.0 - hardness) } else { 0.0 } }
    }

    /// Branch-free (the stamp loop vectorizes): the ramp parameter is clamped to [0, 1].
    #[inline]
    fn at(self, d: f32) -> f32 {
        if d >= 1.0 {
            return 0.0;
        }
        let t = ((d - self.hardness) * self.inv_ramp).clamp(0.0, 1.0);
        1.0 - t * t * (3.0 - 2.0 * t)
    }

    /// [`Falloff::at`] for a texel known to be inside the disc (d < 1).
    #[inline]
    pub(super) fn inside(self, d: f32) -> f32 {
        let t = ((d - self.hardness) * self.inv_ramp).clamp(0.0, 1.0);
        1.0 - t * t * (3.0 - 2.0 * t)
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
    /// The value a stamp moves β toward.
    pub fn target(&self) -> f32 {
        if self.eraser { 0.0 } else { self.value.clamp(0.0, 1.0) }
    }

    /// Distance between stamp centers along a stroke, in texels.
    pub fn spacing(&self) -> f32 {
        (self.radius * SPACING_FRACTION).max(0.5)
    }

    /// The texels a stamp at `center` covers, before wrapping (may extend past the mask).
    pub fn footprint(&self, center: (f32, f32)) -> (i64, i64, i64, i64) {
        let r = self.radius;
        let lo = |c: f32| (c - r).floor() as i64;
        let hi = |c: f32| (c + r).ceil() as i64;
        (lo(center.0), lo(center.1), hi(center.0), hi(center.1))
    }

    /// Applies one stamp to row-major `values` of a `width × height` mask,
    /// wrapping around the edges.
    pub fn stamp(&self, values: &mut [f32], width: u32, height: u32, center: (f32, f32)) {
        let (_, y0, _, y1) = self.footprint(center);
        let h = i64::from(height);
        let (target, r) = (self.target(), self.radius.max(1e-6));
        let (inv_r, falloff, strength) = (1.0 / r, Falloff::new(self.hardness), self.strength.clamp(0.0, 1.0));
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
            let row = &mut values[y.rem_euclid(h) as usize * width as usize..][..width as usize];
            let (mut x, dy2) = (x_lo, dy * dy);
            for (start, run) in wrapped_runs(x_lo, x_hi, width) {
                let dx0 = x as f32 + 0.5 - center.0;
                // Every texel of the run is inside the disc: no per-texel branch.
                for (k, v) in row[start as usize..(start + run) as usize].iter_mut().enumerate() {
                    let dx = dx0 + k as f32;
                    let d = ((dx * dx + dy2).sqrt() * inv_r).min(1.0);
                    *v = blend_toward(*v, target, falloff.inside(d) * strength);
                }
                x += i64::from(run);
            }
        }
    }

    /// The rectangle of `mask` that stamps at `centers` can change (wrapped:
    /// the whole width or height where a stamp crosses an edge).
    pub fn dirty_rect(&self, centers: &[(f32, f32)], width: u32, height: u32) -> TexelRect {
        let mut rect = TexelRect::default();
        for &c in centers {
            let (x0, y0, x1, y1) = self.footprint(c);
            let span = |lo: i64, hi: i64, size: u32| -> (u32, u32) {
                let size_i = i64::from(size);
                if hi - lo >= size_i || lo.div_euclid(size_i) != (hi - 1).div_euclid(size_i) {
                    (0, size)
                } else {
                    let start = lo.rem_euclid(size_i) as u32;
                    (start, (hi - lo) as u32)
                }
            };
            let ((x, wd), (y, ht)) = (span(x0, x1, width), span(y0, y1, height));
            rect = rect.union(TexelRect { x, y, width: wd, height: ht });
        }
        rect
    }
}

/// Stamp placement along one stroke: evenly spaced centers on the polyline
/// through the pointer positions.
#[derive(Clone, Debug)]
pub struct Stroke {
    last: (f32, f32),
    /// Distance travelled since the last stamp.
    carried: f32,
}

impl Stroke {
    /// A stroke starting at `start`; the first stamp goes there.
    pub fn begin(start: (f32, f32)) -> (Self, Vec<(f32, f32)>) {
        (Self { last: start, carried: 0.0 }, vec![start])
    }

    /// Moves the stroke to `to`, returning the stamp centers on the way, `spacing` apart.
    pub fn to(&mut self, to: (f32, f32), spacing: f32) -> Vec<(f32, f32)> {
        let (dx, dy) = (to.0 - self.last.0, to.1 - self.last.1);
        let length = (dx * dx + dy * dy).sqrt();
        let mut centers = Vec::new();
        let mut along = spacing - self.carried;
        while along <= length {
            let f = along / length;
            centers.push((self.last.0 + dx * f, self.last.1 + dy * f));
            along += spacing;
        }
        self.carried = length - (along - spacing);
        self.last = to;
        centers
    }
}

impl BlendMask {
    /// Paints stamps at `centers` with `brush`, logging one dirty rectangle for
    /// the renderer. `before_stamp` sees the values and each stamp's footprint
    /// (unwrapped: x0, y0, x1, y1) before it is applied (the undo history saves
    /// the tiles under it).
    pub fn paint(
        &mut self,
        brush: &Brush,
        centers: &[(f32, f32)],
        before_stamp: &mut impl FnMut(&[f32], (i64, i64, i64, i64)),
    ) {
        if centers.is_empty() {
            return;
        }
        let (w, h) = (self.width(), self.height());
        let rect = brush.dirty_rect(centers, w, h);
        let values = self.values_mut_within(rect);
        for &c in centers {
            before_stamp(values, brush.footprint(c));
            brush.stamp(values, w, h, c);
        }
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

    #[test]
    fn eraser_paints_toward_zero() {
        let brush = Brush { eraser: true, value: 1.0, hardness: 1.0, ..Brush::default() };
        let mut mask = BlendMask::filled(64, 64, 1.0);
        mask.paint(&brush, &[(32.0, 32.0)], &mut |_, _| {});
        assert_eq!(mask.texel(32, 32), 0.0);
        assert_eq!(mask.texel(0, 0), 1.0);
    }

    #[test]
    fn a_stamp_weights_every_texel_by_the_falloff_of_its_own_distance() {
        // Soft, partial strength, off-centre, and across the right edge.
        let brush = Brush { radius: 6.3, hardness: 0.3, strength: 0.8, value: 0.9, eraser: false };
        let (w, h) = (24u32, 20u32);
        for center in [(10.3, 12.7), (22.6, 4.2)] {
            let mut values = vec![0.2; (w * h) as usize];
            brush.stamp(&mut values, w, h, center);
            for y in 0..h {
                for x in 0..w {
                    // The nearest copy of the centre in the tiled mask.
                    let dx = (x as f32 + 0.5 - center.0 + w as f32 / 2.0).rem_euclid(w as f32) - w as f32 / 2.0;
                    let dy = (y as f32 + 0.5 - center.1 + h as f32 / 2.0).rem_euclid(h as f32) - h as f32 / 2.0;
                    let weight = falloff((dx * dx + dy * dy).sqrt() / brush.radius, brush.hardness);
                    let expected = blend_toward(0.2, 0.9, weight * brush.strength);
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
        mask.paint(&brush, &[(0.0, 0.0)], &mut |_, _| {});
        for (x, y) in [(0, 0), (31, 0), (0, 31), (31, 31)] {
            assert_eq!(mask.texel(x, y), 1.0, "({x}, {y})");
        }
        assert_eq!(brush.dirty_rect(&[(0.0, 0.0)], 32, 32), TexelRect::full(32, 32));
        assert_eq!(brush.dirty_rect(&[(16.0, 10.0)], 32, 32), TexelRect { x: 12, y: 6, width: 8, height: 8 });
    }

    #[test]
    fn strokes_leave_no_gap_wider_than_the_spacing() {
        let spacing = 2.5;
        let (mut stroke, mut centers) = Stroke::begin((3.0, 4.0));
        for p in [(3.2, 4.1), (40.0, 9.0), (40.5, 9.0), (-20.0, 60.0), (-19.0, 61.0)] {
            centers.extend(stroke.to(p, spacing));
        }
        for w in centers.windows(2) {
            let d = ((w[1].0 - w[0].0).powi(2) + (w[1].1 - w[0].1).powi(2)).sqrt();
            assert!(d <= spacing + 1e-3, "gap {d} between {:?} and {:?}", w[0], w[1]);
        }
        let points = [(3.0f32, 4.0f32), (3.2, 4.1), (40.0, 9.0), (40.5, 9.0), (-20.0, 60.0), (-19.0, 61.0)];
        let path: f32 = points.windows(2).map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1)).sum();
        assert!((centers.len() as f32 - 1.0 - path / spacing).abs() < 1.0, "{} stamps over {path}", centers.len());
    }
}
