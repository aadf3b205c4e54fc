//! The surface as the paint brush sees it: its model-space position at every
//! texel centre of a paint layer, and how far apart neighbouring texel
//! centres are — what makes stamps round on the surface (see `paint_brush`).

use glam::{DVec2, DVec3, Vec3};
use rayon::prelude::*;

use super::paint_layer::PaintLayer;
use super::sample::Addressing;

/// Where a texel no surface covers is placed: squared distances from it
/// overflow to infinity (never NaN), so no stamp reaches it.
const UNREACHABLE: f32 = 1e30;

/// Positions of a surface at the texel centres of a paint layer's size.
#[derive(Clone, Debug)]
pub struct SurfaceAtlas {
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) addressing: Addressing,
    /// Positions, one plane per coordinate (the stamp loop vectorizes over them).
    pub(super) xs: Vec<f32>,
    pub(super) ys: Vec<f32>,
    pub(super) zs: Vec<f32>,
    /// Per row, the smallest distance between texel centres next to each other along u.
    pub(super) row_step: Vec<f32>,
    /// The smallest distance between texel centres next to each other along v.
    pub(super) column_step: f32,
    /// Model units per texel: the longest row's length over the width.
    pub(super) texel_size: f32,
    /// Texels by position, for symmetric painting (built on first use).
    pub(super) nearest: super::symmetry::NearestCell,
}

impl SurfaceAtlas {
    /// Evaluates `position(uv)` (model space) at the texel centres of a
    /// `width × height` layer on a surface with `addressing` (its closed axes).
    pub fn new(width: u32, height: u32, addressing: Addressing, position: impl Fn(DVec2) -> DVec3 + Sync) -> Self {
        let (w, h) = (width as usize, height as usize);
        let mut positions = vec![Vec3::ZERO; w * h];
        positions.par_chunks_mut(w.max(1)).enumerate().for_each(|(y, row)| {
            for (x, p) in row.iter_mut().enumerate() {
                let q = position(texel_uv((x, y), (w, h)));
                *p = if q.is_finite() { q.as_vec3() } else { Vec3::ZERO };
            }
        });
        let at = |x: usize, y: usize| positions[y * w + x];
        let row_step: Vec<f32> =
            (0..h).map(|y| (1..w).map(|x| at(x, y).distance(at(x - 1, y))).fold(f32::INFINITY, f32::min)).collect();
        let column_step = (1..h)
            .flat_map(|y| (0..w).step_by(w.div_ceil(64)).map(move |x| (x, y)))
            .map(|(x, y)| at(x, y).distance(at(x, y - 1)))
            .fold(f32::INFINITY, f32::min);
        let longest_row =
            (0..h).map(|y| (1..w).map(|x| at(x, y).distance(at(x - 1, y))).sum::<f32>()).fold(0.0, f32::max);
        let texel_size = if w > 1 { longest_row / (w - 1) as f32 } else { 0.0 };
        Self::from_parts(width, height, addressing, &positions, (row_step, column_step, texel_size))
    }

    /// The atlas of a surface known only at some texels (an imported model,
    /// rasterized in texture space): `None` where no triangle covers a texel,
    /// which no stamp ever reaches. Steps and the texel size come from
    /// neighbours that are both covered; texture space is open on both axes.
    pub fn from_texels(width: u32, height: u32, texels: &[Option<Vec3>]) -> Self {
        let (w, h) = (width as usize, height as usize);
        let pair = |a: usize, b: usize| match (texels[a], texels[b]) {
            (Some(p), Some(q)) => Some(p.distance(q)),
            _ => None,
        };
        let row_step: Vec<f32> = (0..h)
            .map(|y| (1..w).filter_map(|x| pair(y * w + x, y * w + x - 1)).fold(f32::INFINITY, f32::min))
            .collect();
        let column_step =
            (1..h).flat_map(|y| (0..w).map(move |x| (x, y))).filter_map(|(x, y)| pair(y * w + x, (y - 1) * w + x));
        let (mut sum, mut count, mut smallest) = (0.0f64, 0u64, f32::INFINITY);
        for step in column_step {
            smallest = smallest.min(step);
            sum += f64::from(step);
            count += 1;
        }
        let row_pairs =
            (0..h).flat_map(|y| (1..w).map(move |x| (x, y))).filter_map(|(x, y)| pair(y * w + x, y * w + x - 1));
        for step in row_pairs {
            sum += f64::from(step);
            count += 1;
        }
        let texel_size = if count > 0 { (sum / count as f64) as f32 } else { 0.0 };
        // Far from everything: a stamp's distance test never passes there.
        let positions: Vec<Vec3> = texels.iter().map(|t| t.unwrap_or(Vec3::splat(UNREACHABLE))).collect();
        Self::from_parts(width, height, (false, false), &positions, (row_step, smallest, texel_size))
    }

    fn from_parts(
        width: u32,
        height: u32,
        addressing: Addressing,
        positions: &[Vec3],
        (row_step, column_step, texel_size): (Vec<f32>, f32, f32),
    ) -> Self {
        let xs = positions.iter().map(|p| p.x).collect();
        let ys = positions.iter().map(|p| p.y).collect();
        let zs = positions.iter().map(|p| p.z).collect();
        Self { width, height, addressing, xs, ys, zs, row_step, column_step, texel_size, nearest: Default::default() }
    }

    /// The layer size this atlas was made for.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Which of its axes close on themselves.
    pub fn addressing(&self) -> Addressing {
        self.addressing
    }

    /// Whether the surface covers texel index `k` (a model's island may not).
    pub fn covers(&self, k: usize) -> bool {
        self.xs.get(k).is_some_and(|x| *x < UNREACHABLE * 0.5)
    }

    /// The surface point at texel index `k` (row-major).
    pub fn position(&self, k: usize) -> Vec3 {
        Vec3::new(self.xs[k], self.ys[k], self.zs[k])
    }

    /// Whether this atlas was made for a `width × height` layer.
    pub fn fits(&self, layer: &PaintLayer) -> bool {
        self.width == layer.width() && self.height == layer.height()
    }

    /// Model units per texel along the longest row (a brush radius in
    /// texels times this is its radius on the surface).
    pub fn texel_size(&self) -> f32 {
        self.texel_size
    }

    /// The surface point at texel coordinates `p` (unwrapped; bilinear between texel centres).
    pub fn position_at(&self, p: (f32, f32)) -> Vec3 {
        let (w, h) = (self.width as i64, self.height as i64);
        let (fx, fy) = (p.0 - 0.5, p.1 - 0.5);
        let (x0, y0) = (fx.floor(), fy.floor());
        let (tx, ty) = (fx - x0, fy - y0);
        let index = |k: i64, size: i64, wrap: bool| if wrap { k.rem_euclid(size) } else { k.clamp(0, size - 1) };
        let at = |x: i64, y: i64| {
            let (x, y) = (index(x, w, self.addressing.0), index(y, h, self.addressing.1));
            self.position((y * w + x) as usize)
        };
        let (x0, y0) = (x0 as i64, y0 as i64);
        // Bilinear over the corners a surface covers (all four but at the
        // edge of a model's texture-space island), weights renormalized.
        let corners = [
            (x0, y0, (1.0 - tx) * (1.0 - ty)),
            (x0 + 1, y0, tx * (1.0 - ty)),
            (x0, y0 + 1, (1.0 - tx) * ty),
            (x0 + 1, y0 + 1, tx * ty),
        ];
        let (mut sum, mut weight) = (Vec3::ZERO, 0.0);
        for (x, y, w) in corners {
            let p = at(x, y);
            if p.x < UNREACHABLE * 0.5 {
                sum += p * w;
                weight += w;
            }
        }
        if weight > 0.0 { sum / weight } else { Vec3::splat(UNREACHABLE) }
    }

    /// The point nearest `last` that is the same texel position as `p` on
    /// the closed axes (a stroke crossing a seam continues across it).
    pub fn unwrap_near(&self, p: (f32, f32), last: (f32, f32)) -> (f32, f32) {
        let near = |v: f32, last: f32, size: u32, wrap: bool| {
            let size = size as f32;
            if wrap { v + ((last - v) / size).round() * size } else { v }
        };
        (near(p.0, last.0, self.width, self.addressing.0), near(p.1, last.1, self.height, self.addressing.1))
    }

    /// `p` moved by whole periods along the closed axes into `0..size`.
    pub(super) fn within_one_period(&self, p: (f32, f32)) -> (f32, f32) {
        let wrap = |v: f32, size: u32, closed: bool| if closed { v.rem_euclid(size as f32) } else { v };
        (wrap(p.0, self.width, self.addressing.0), wrap(p.1, self.height, self.addressing.1))
    }

    /// The rows (unwrapped) that can hold texels within `radius` (model
    /// units) of a stamp at row `center` (π/2: an arc over its chord).
    pub(super) fn row_window(&self, center: f32, radius: f32) -> (i64, i64) {
        let reach = std::f32::consts::FRAC_PI_2 * radius / self.column_step.max(1e-12);
        span(center, reach, self.height, self.addressing.1)
    }

    /// The columns (unwrapped) of row `y` that can be within `radius` of a
    /// stamp at column `center`. The stamp's centre need not be on the row:
    /// a texel within the radius is at most 2·radius from the row's point
    /// nearest the centre, and a chord of a row's arc is at least 2/π of
    /// the arc — hence π·radius over the row's texel spacing.
    pub(super) fn row_span(&self, center: f32, y: i64, radius: f32) -> (i64, i64) {
        let step = self.row_step[y.rem_euclid(i64::from(self.height)) as usize];
        span(center, std::f32::consts::PI * radius / step.max(1e-12), self.width, self.addressing.0)
    }
}

/// The texture coordinate of texel `(x, y)`'s centre on a `(w, h)` layer.
pub fn texel_uv((x, y): (usize, usize), (w, h): (usize, usize)) -> DVec2 {
    DVec2::new((x as f64 + 0.5) / w as f64, (y as f64 + 0.5) / h as f64)
}

/// Texels `lo..hi` (unwrapped) within `reach` texels of `center` on an axis
/// of `size`: at most one period centred on `center` on a closed axis,
/// inside `0..size` on an open one.
fn span(center: f32, reach: f32, size: u32, wrap: bool) -> (i64, i64) {
    let reach = if wrap { (reach + 1.0).min(size as f32 * 0.5) } else { reach.min(size as f32) + 1.0 };
    let (lo, hi) = ((center - reach).floor() as i64, (center + reach).ceil() as i64);
    if wrap {
        let hi = hi.min(lo + i64::from(size));
        (lo, hi)
    } else {
        (lo.clamp(0, i64::from(size)), hi.clamp(0, i64::from(size)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_of_a_model_atlas_come_from_covered_neighbours_of_each_row() {
        // Row y's texels are y + 1 apart along u and 1 apart along v; (3, 1) is uncovered.
        let (w, h) = (4u32, 3u32);
        let texels: Vec<Option<Vec3>> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| ((x, y) != (3, 1)).then(|| Vec3::new((x * (y + 1)) as f32, y as f32, 0.0)))
            .collect();
        let atlas = SurfaceAtlas::from_texels(w, h, &texels);
        assert_eq!(atlas.row_step, [1.0, 2.0, 3.0]);
        assert_eq!(atlas.column_step, 1.0);
        // Mean step: 8 covered row pairs (3·1 + 2·2 + 3·3) and 6 column
        // pairs, √(x² + 1) apart for x = 0, 1, 2 between rows 0–1 and 1–2.
        let columns = 2.0 * (1.0 + 2f64.sqrt() + 5f64.sqrt());
        assert!((f64::from(atlas.texel_size) - (16.0 + columns) / 14.0).abs() < 1e-6, "{}", atlas.texel_size);
        assert_eq!(atlas.position((w + 3) as usize).x, UNREACHABLE, "an uncovered texel is out of every stamp's reach");
    }

    #[test]
    fn a_position_between_texel_centres_is_their_bilinear_mix() {
        let plane = |uv: DVec2| DVec3::new(uv.x * 8.0, uv.y * uv.y * 4.0, 1.0);
        let (w, h) = (8u32, 4u32);
        let atlas = SurfaceAtlas::new(w, h, (false, false), plane);
        let texel = |x: u32, y: u32| atlas.position((y * w + x) as usize);
        assert_eq!(atlas.position_at((2.5, 1.5)), texel(2, 1), "a texel centre is that texel");
        let corner = (texel(2, 1) + texel(3, 1) + texel(2, 2) + texel(3, 2)) / 4.0;
        assert!((atlas.position_at((3.0, 2.0)) - corner).length() < 1e-6, "midway between four centres");
        let along = texel(2, 1) * 0.75 + texel(3, 1) * 0.25;
        assert!((atlas.position_at((2.75, 1.5)) - along).length() < 1e-6, "a quarter along a row");
    }
}
