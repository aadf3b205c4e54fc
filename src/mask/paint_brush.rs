//! Brush stamps on the paint layer, round on the surface rather than in
//! texture space, and continuous across the surface's closing seams.
//!
//! A [`SurfaceAtlas`] holds the surface's model-space position at every
//! texel centre of the layer. A stamp covers the texels whose position lies
//! within the brush radius of the stamp's centre on the surface, looked for
//! in a window of rows and columns sized by how far apart neighbouring texel
//! centres are (a whole row near a sphere's pole, where a row's texels all
//! meet). On a closed axis the window wraps and covers at most one period,
//! so a stamp across the seam paints both sides once; on an open axis it
//! stops at the edge.

use glam::{DVec2, DVec3, Vec3};

use super::TexelRect;
use super::brush::{Brush, Falloff, blend_toward};
use super::paint_layer::PaintLayer;
use super::sample::Addressing;

/// Positions of a surface at the texel centres of a paint layer's size.
#[derive(Clone, Debug)]
pub struct SurfaceAtlas {
    width: u32,
    height: u32,
    addressing: Addressing,
    /// Positions, one plane per coordinate (the stamp loop vectorizes over them).
    xs: Vec<f32>,
    ys: Vec<f32>,
    zs: Vec<f32>,
    /// Per row, the smallest distance between texel centres next to each other along u.
    row_step: Vec<f32>,
    /// The smallest distance between texel centres next to each other along v.
    column_step: f32,
    /// Model units per texel: the longest row's length over the width.
    texel_size: f32,
}

impl SurfaceAtlas {
    /// Evaluates `position(uv)` (model space) at the texel centres of a
    /// `width × height` layer on a surface with `addressing` (its closed axes).
    pub fn new(width: u32, height: u32, addressing: Addressing, position: impl Fn(DVec2) -> DVec3 + Sync) -> Self {
        let (w, h) = (width as usize, height as usize);
        let mut positions = vec![Vec3::ZERO; w * h];
        let rows_per_part = h.div_ceil(2).max(1);
        std::thread::scope(|scope| {
            for (part, chunk) in positions.chunks_mut(rows_per_part * w).enumerate() {
                let position = &position;
                scope.spawn(move || {
                    for (k, p) in chunk.iter_mut().enumerate() {
                        let (x, y) = (k % w, part * rows_per_part + k / w);
                        let uv = DVec2::new((x as f64 + 0.5) / w as f64, (y as f64 + 0.5) / h as f64);
                        let q = position(uv);
                        *p = if q.is_finite() { q.as_vec3() } else { Vec3::ZERO };
                    }
                });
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
        let xs = positions.iter().map(|p| p.x).collect();
        let ys = positions.iter().map(|p| p.y).collect();
        let zs = positions.iter().map(|p| p.z).collect();
        Self { width, height, addressing, xs, ys, zs, row_step, column_step, texel_size }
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
        let top = at(x0, y0).lerp(at(x0 + 1, y0), tx);
        let bottom = at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), tx);
        top.lerp(bottom, ty)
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
    fn within_one_period(&self, p: (f32, f32)) -> (f32, f32) {
        let wrap = |v: f32, size: u32, closed: bool| if closed { v.rem_euclid(size as f32) } else { v };
        (wrap(p.0, self.width, self.addressing.0), wrap(p.1, self.height, self.addressing.1))
    }

    /// The rows (unwrapped) that can hold texels within `radius` (model
    /// units) of a stamp at row `center` (π/2: an arc over its chord).
    fn row_window(&self, center: f32, radius: f32) -> (i64, i64) {
        let reach = std::f32::consts::FRAC_PI_2 * radius / self.column_step.max(1e-12);
        span(center, reach, self.height, self.addressing.1)
    }

    /// The columns (unwrapped) of row `y` that can be within `radius` of a
    /// stamp at column `center`. The stamp's centre need not be on the row:
    /// a texel within the radius is at most 2·radius from the row's point
    /// nearest the centre, and a chord of a row's arc is at least 2/π of
    /// the arc — hence π·radius over the row's texel spacing.
    fn row_span(&self, center: f32, y: i64, radius: f32) -> (i64, i64) {
        let step = self.row_step[y.rem_euclid(i64::from(self.height)) as usize];
        span(center, std::f32::consts::PI * radius / step.max(1e-12), self.width, self.addressing.0)
    }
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

/// The texels one stamp covers: per row (unwrapped), the run of columns
/// `a..b` (unwrapped) within its radius.
struct Footprint {
    runs: Vec<(i64, i64, i64)>,
}

impl Footprint {
    /// The bounding box `(x0, y0, x1, y1)` (unwrapped) for the undo recorder.
    fn bounds(&self) -> (i64, i64, i64, i64) {
        self.runs.iter().fold((i64::MAX, i64::MAX, i64::MIN, i64::MIN), |(x0, y0, x1, y1), (y, a, b)| {
            (x0.min(*a), y0.min(*y), x1.max(*b), y1.max(y + 1))
        })
    }

    /// The rectangle of a `width × height` layer it changes (the whole
    /// width or height where it crosses a seam).
    fn dirty_rect(&self, width: u32, height: u32) -> TexelRect {
        if self.runs.is_empty() {
            return TexelRect::default();
        }
        let (x0, y0, x1, y1) = self.bounds();
        let axis = |lo: i64, hi: i64, size: u32| {
            let size_i = i64::from(size);
            if hi - lo >= size_i || lo.div_euclid(size_i) != (hi - 1).div_euclid(size_i) {
                (0, size)
            } else {
                (lo.rem_euclid(size_i) as u32, (hi - lo) as u32)
            }
        };
        let ((x, w), (y, h)) = (axis(x0, x1, width), axis(y0, y1, height));
        TexelRect { x, y, width: w, height: h }
    }
}

impl PaintLayer {
    /// Paints stamps of `brush` at `centers` (texel coordinates, unwrapped)
    /// on the surface of `atlas`. The brush's radius is in texels of the
    /// longest row; the eraser removes coverage. `before_stamp` sees both
    /// planes (value, coverage) and each stamp's footprint before it is
    /// applied (the undo history saves the tiles under it).
    pub fn paint_on_surface(
        &mut self,
        atlas: &SurfaceAtlas,
        brush: &Brush,
        centers: &[(f32, f32)],
        before_stamp: &mut impl FnMut([&[f32]; 2], (i64, i64, i64, i64)),
    ) {
        if centers.is_empty() || !atlas.fits(self) {
            return;
        }
        let radius = brush.radius.max(1e-3) * atlas.texel_size();
        if !(radius > 0.0 && radius.is_finite()) {
            return;
        }
        let stamps: Vec<(Stamp, Footprint)> = centers
            .iter()
            .map(|c| atlas.within_one_period(*c))
            .map(|c| {
                let stamp = Stamp::new(brush, atlas.position_at(c), radius);
                let footprint = stamp.footprint(atlas, c, radius);
                (stamp, footprint)
            })
            .filter(|(_, f)| !f.runs.is_empty())
            .collect();
        let (w, h) = (self.width(), self.height());
        let rect = stamps.iter().fold(TexelRect::default(), |r, (_, f)| r.union(f.dirty_rect(w, h)));
        if rect.is_empty() {
            return;
        }
        let [paint, coverage] = self.planes_mut();
        let (paint, coverage) = (paint.values_mut_within(rect), coverage.values_mut_within(rect));
        for (stamp, footprint) in &stamps {
            before_stamp([paint, coverage], footprint.bounds());
            for &(y, a, b) in &footprint.runs {
                stamp.apply(atlas, &Row::new(atlas, y), (a, b), paint, coverage);
            }
        }
    }
}

/// One stamp's constants.
struct Stamp {
    center: Vec3,
    inv_radius_sq: f32,
    falloff: Falloff,
    strength: f32,
    /// The value painted (None: the eraser, which keeps values and lowers coverage).
    value: Option<f32>,
}

impl Stamp {
    fn new(brush: &Brush, center: Vec3, radius: f32) -> Self {
        Self {
            center,
            inv_radius_sq: 1.0 / (radius * radius),
            falloff: Falloff::new(brush.hardness),
            strength: brush.strength.clamp(0.0, 1.0),
            value: (!brush.eraser).then(|| brush.target()),
        }
    }

    /// The runs of texels within the stamp, row by row.
    /// Rows are visited outward from the centre's row, each starting its
    /// search at the previous row's nearest texel (rows twist on the tube),
    /// until a row has no texel inside: across the surface's rows the
    /// distance to the centre only grows away from it (a disc, a sphere's
    /// latitude, a tube's cross-section).
    fn footprint(&self, atlas: &SurfaceAtlas, center: (f32, f32), radius: f32) -> Footprint {
        let (lo, hi) = atlas.row_window(center.1, radius);
        let middle = (center.1.floor() as i64).clamp(lo, (hi - 1).max(lo));
        let mut runs = Vec::with_capacity((hi - lo).max(0) as usize);
        for rows in [Box::new(middle..hi) as Box<dyn Iterator<Item = i64>>, Box::new((lo..middle).rev())] {
            let mut guess = Guess { nearest: center.0.floor() as i64, ends: None };
            for y in rows {
                let span = atlas.row_span(guess.nearest as f32 + 0.5, y, radius);
                let (run, nearest) = self.inside(atlas, &Row::new(atlas, y), guess, span);
                guess = Guess { nearest, ends: run };
                // Rows further away are further from the centre still.
                let Some((a, b)) = run else { break };
                runs.push((y, a, b));
            }
        }
        Footprint { runs }
    }

    /// Squared distance to the centre, in radii², of column `x` (unwrapped) of `row`.
    fn distance_sq(&self, atlas: &SurfaceAtlas, row: &Row, x: i64) -> f32 {
        atlas.position(row.index(x)).distance_squared(self.center) * self.inv_radius_sq
    }

    /// The columns `a..b` (unwrapped, within `columns`) of `row` inside the
    /// stamp: the run around the row's nearest texel to the centre (a row
    /// meets a ball in one arc), found by walking from the centre's column
    /// to the nearest texel and bisecting for each end of the run.
    /// Also returns the row's nearest texel (the next row's starting point).
    fn inside(&self, atlas: &SurfaceAtlas, row: &Row, guess: Guess, (lo, hi): (i64, i64)) -> (Option<(i64, i64)>, i64) {
        if lo >= hi {
            return (None, guess.nearest);
        }
        let d = |x: i64| self.distance_sq(atlas, row, x);
        let mut x = guess.nearest.clamp(lo, hi - 1);
        let mut here = d(x);
        while x + 1 < hi && d(x + 1) < here {
            x += 1;
            here = d(x);
        }
        while x > lo && d(x - 1) < here {
            x -= 1;
            here = d(x);
        }
        if here >= 1.0 {
            return (None, x);
        }
        let (a, b) = guess.ends.map_or((x, x + 1), |(a, b)| (a, b));
        let first = last_inside(&d, x, lo, a);
        let last = last_inside(&d, x, hi - 1, b - 1);
        (Some((first, last + 1)), x)
    }

    /// Applies the stamp to the columns `a..b` (unwrapped) of `row`, all inside it.
    /// Paint goes over what is there ("over" compositing on straight
    /// values): coverage c' = c + (1 − c)·a, value v' = (v·c·(1 − a) + w·a) / c'.
    /// The eraser only lowers coverage, c' = c·(1 − a), keeping the value.
    /// Both are rounded to the 16-bit grid the file stores.
    fn apply(&self, atlas: &SurfaceAtlas, row: &Row, (a, b): (i64, i64), value: &mut [f32], coverage: &mut [f32]) {
        // a..b lies within one period: at most two runs, split at the seam.
        let (a, b) = (row.index(a) - row.start, row.index(b - 1) - row.start + 1);
        let runs = if a < b { [(a, b), (0, 0)] } else { [(a, row.width as usize), (0, b)] };
        let c = self.center;
        for (start, end) in runs {
            let range = row.start + start..row.start + end;
            let (xs, ys, zs) = (&atlas.xs[range.clone()], &atlas.ys[range.clone()], &atlas.zs[range.clone()]);
            let (value, coverage) = (&mut value[range.clone()], &mut coverage[range]);
            let n = xs.len().min(ys.len()).min(zs.len()).min(value.len()).min(coverage.len());
            let amount = |k: usize| {
                let (dx, dy, dz) = (xs[k] - c.x, ys[k] - c.y, zs[k] - c.z);
                let d = ((dx * dx + dy * dy + dz * dz) * self.inv_radius_sq).min(1.0).sqrt();
                self.falloff.inside(d) * self.strength
            };
            match self.value {
                Some(w) => {
                    for k in 0..n {
                        // v' = (v·c·(1 − a) + w·a) / c' = v + (w − v)·a / c'.
                        let (a, c) = (amount(k), coverage[k]);
                        let toward = a / (c + (1.0 - c) * a).max(1e-30);
                        value[k] = blend_toward(value[k], w, toward);
                        coverage[k] = blend_toward(c, 1.0, a);
                    }
                }
                None => {
                    for (k, c) in coverage[..n].iter_mut().enumerate() {
                        *c = blend_toward(*c, 0.0, amount(k));
                    }
                }
            }
        }
    }
}

/// Where the previous row's search ended: its nearest texel and its run.
#[derive(Clone, Copy)]
struct Guess {
    nearest: i64,
    ends: Option<(i64, i64)>,
}

/// The last column from `inside` toward `limit` (both included) with
/// `d < 1`, where `d(inside) < 1` and `d` grows toward `limit`: a gallop
/// from `guess` (the previous row's end, usually a texel or two off) and a
/// bisection, a handful of lookups instead of one per texel.
fn last_inside(d: &impl Fn(i64) -> f32, inside: i64, limit: i64, guess: i64) -> i64 {
    let dir = if limit >= inside { 1 } else { -1 };
    let between = |x: i64| if dir > 0 { x.clamp(inside, limit) } else { x.clamp(limit, inside) };
    let beyond = |x: i64| (x - limit) * dir > 0;
    let g = between(guess);
    // Bracket the end: `known_in` has d < 1, `known_out` has d ≥ 1 or is past the limit.
    let (mut known_in, mut known_out) = (inside, limit + dir);
    let mut step = 1;
    if d(g) < 1.0 {
        known_in = g;
        loop {
            let next = g + dir * step;
            if beyond(next) {
                break;
            }
            if d(next) < 1.0 {
                known_in = next;
                step *= 2;
            } else {
                known_out = next;
                break;
            }
        }
    } else {
        known_out = g;
        loop {
            let next = g - dir * step;
            if (next - inside) * dir <= 0 {
                break;
            }
            if d(next) < 1.0 {
                known_in = next;
                break;
            }
            known_out = next;
            step *= 2;
        }
    }
    while (known_out - known_in).abs() > 1 {
        let mid = known_in + (known_out - known_in) / 2;
        if d(mid) < 1.0 { known_in = mid } else { known_out = mid }
    }
    known_in
}

/// One row of the layer: where it starts in the planes, and how a column wraps.
struct Row {
    start: usize,
    width: i64,
}

impl Row {
    fn new(atlas: &SurfaceAtlas, y: i64) -> Self {
        Self {
            start: y.rem_euclid(i64::from(atlas.height)) as usize * atlas.width as usize,
            width: i64::from(atlas.width),
        }
    }

    /// The plane index of column `x` (unwrapped, within one period of the
    /// row: a window never spans more; an open axis's never leaves the row).
    /// No division: this is the inner loop of finding a stamp's runs.
    #[inline]
    fn index(&self, x: i64) -> usize {
        let x = if x < 0 {
            x + self.width
        } else if x >= self.width {
            x - self.width
        } else {
            x
        };
        self.start + x.clamp(0, self.width - 1) as usize
    }
}

#[cfg(test)]
mod tests;
