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

use glam::Vec3;

use super::TexelRect;
use super::brush::{Brush, Falloff};
use super::paint_layer::PaintLayer;
use super::smear::{DabTexels, Grid, Smear};
use super::stroke::Dab;
use super::stroke_layer::StrokeLayer;
use super::surface_atlas::SurfaceAtlas;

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
        super::brush::wrapped_rect(self.bounds(), width, height)
    }
}

impl PaintLayer {
    /// Lays `dabs` of `brush` (texel coordinates, unwrapped) into `stroke`
    /// on the surface of `atlas`. A dab's radius is in texels of the
    /// longest row; the eraser removes coverage; blur and smudge smear what
    /// is there. `before_stamp` sees both planes (value, coverage) and each
    /// dab's footprint before it is applied (the undo history saves the
    /// tiles under it).
    pub fn paint_on_surface(
        &mut self,
        atlas: &SurfaceAtlas,
        brush: &Brush,
        dabs: &[Dab],
        stroke: &mut StrokeLayer,
        before_stamp: &mut impl FnMut([&[f32]; 2], (i64, i64, i64, i64)),
    ) {
        let (w, h) = (self.width(), self.height());
        if dabs.is_empty() || !atlas.fits(self) || !stroke.fits(w, h) {
            return;
        }
        let stamps: Vec<(Dab, Stamp, Footprint)> = dabs
            .iter()
            .filter_map(|dab| {
                let radius = dab.radius.max(1e-3) * atlas.texel_size();
                let center = atlas.within_one_period(dab.center);
                if !(radius > 0.0 && radius.is_finite() && center.0.is_finite() && center.1.is_finite()) {
                    return None;
                }
                let stamp = Stamp::new(brush, atlas.position_at(center), radius);
                let footprint = stamp.footprint(atlas, center, radius);
                (!footprint.runs.is_empty()).then_some((*dab, stamp, footprint))
            })
            .collect();
        let rect = stamps.iter().fold(TexelRect::default(), |r, (_, _, f)| r.union(f.dirty_rect(w, h)));
        if rect.is_empty() {
            return;
        }
        let grid = Grid { width: w, height: h, addressing: atlas.addressing };
        let [paint, coverage] = self.planes_mut();
        let (paint, coverage) = (paint.values_mut_within(rect), coverage.values_mut_within(rect));
        let mut texels = DabTexels::default();
        for (dab, stamp, footprint) in &stamps {
            before_stamp([paint, coverage], footprint.bounds());
            texels.clear();
            for &(y, a, b) in &footprint.runs {
                stamp.weigh(atlas, &Row::new(atlas, y), (a, b), dab.flow, &mut texels);
            }
            match Smear::of(brush, dab) {
                Some(smear) => texels.smear(smear, grid, [paint, coverage]),
                None => texels.add_to(stroke, dab.opacity, brush.composite(true), [paint, coverage]),
            }
        }
    }
}

impl PaintLayer {
    /// One whole stroke of `brush` with dabs at `centers` on the surface of `atlas`, unrecorded.
    pub fn paint_stroke_on_surface(&mut self, atlas: &SurfaceAtlas, brush: &Brush, centers: &[(f32, f32)]) {
        let mut stroke = StrokeLayer::new(self.width(), self.height());
        self.paint_on_surface(atlas, brush, &brush.dabs_at(centers), &mut stroke, &mut |_, _| {});
    }
}

impl SurfaceAtlas {
    /// The outline of the texels a dab of `radius` texels at `center`
    /// (texels, unwrapped) paints: the outer edges of its rows' runs, in
    /// order around it (texel coordinates within one period), so the brush
    /// outline shows the footprint actually painted. Empty off the surface.
    pub fn footprint_outline(&self, radius: f32, center: (f32, f32)) -> Vec<(f32, f32)> {
        let r = radius.max(1e-3) * self.texel_size();
        let c = self.within_one_period(center);
        if !(r > 0.0 && r.is_finite() && c.0.is_finite() && c.1.is_finite()) {
            return Vec::new();
        }
        let stamp = Stamp::new(&Brush::default(), self.position_at(c), r);
        let mut runs = stamp.footprint(self, c, r).runs;
        runs.sort_by_key(|run| run.0);
        let left = runs.iter().map(|&(y, a, _)| (a as f32, y as f32 + 0.5));
        let right = runs.iter().rev().map(|&(y, _, b)| (b as f32, y as f32 + 0.5));
        left.chain(right).collect()
    }
}

/// One stamp's constants.
struct Stamp {
    center: Vec3,
    inv_radius_sq: f32,
    falloff: Falloff,
}

impl Stamp {
    fn new(brush: &Brush, center: Vec3, radius: f32) -> Self {
        Self { center, inv_radius_sq: 1.0 / (radius * radius), falloff: brush.weight() }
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

    /// The weights (falloff of the surface distance × `flow`) of the
    /// columns `a..b` (unwrapped, all inside) of `row`, appended to
    /// `texels` as at most two runs split at the seam.
    fn weigh(&self, atlas: &SurfaceAtlas, row: &Row, (a, b): (i64, i64), flow: f32, texels: &mut DabTexels) {
        let (a, b) = (row.index(a) - row.start, row.index(b - 1) - row.start + 1);
        let runs = if a < b { [(a, b), (0, 0)] } else { [(a, row.width as usize), (0, b)] };
        let c = self.center;
        for (start, end) in runs {
            let range = row.start + start..row.start + end;
            let (xs, ys, zs) = (&atlas.xs[range.clone()], &atlas.ys[range.clone()], &atlas.zs[range]);
            let out = texels.push_run_to_fill(row.y, start as u32, end - start);
            // Distances first (one tight loop over the planes), then the falloff.
            for (((w, x), y), z) in out.iter_mut().zip(xs).zip(ys).zip(zs) {
                let (dx, dy, dz) = (x - c.x, y - c.y, z - c.z);
                *w = ((dx * dx + dy * dy + dz * dz) * self.inv_radius_sq).min(1.0).sqrt();
            }
            self.falloff.weigh_in_place(out, flow);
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

/// One row of the layer: its index, where it starts in the planes, and how a column wraps.
struct Row {
    y: u32,
    start: usize,
    width: i64,
}

impl Row {
    fn new(atlas: &SurfaceAtlas, y: i64) -> Self {
        let y = y.rem_euclid(i64::from(atlas.height)) as u32;
        Self { y, start: y as usize * atlas.width as usize, width: i64::from(atlas.width) }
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
