//! Which of a surface's samples the eye sees: a coarse depth buffer made
//! of the samples themselves. Each sample on screen is splatted over the
//! cells its screen footprint covers, at its depth; a sample is seen where
//! its depth is within its own size of the nearest depth at its cell. A
//! surface hidden behind another (the tube's far coils, a model's back)
//! then counts for nothing in a plan; a gap between splats lets a hidden
//! sample through (it counts, as every sample did before).

use super::ScreenView;
use super::samples::ViewSample;

/// Side of a depth cell in pixels.
const CELL_PX: f64 = 8.0;
/// Most cells along a side of the depth buffer.
const MAX_CELLS: f64 = 256.0;
/// Most cells a sample's splat reaches from its own (a silhouette's
/// sample, stretched without bound, does not cover the view).
const MAX_REACH: i64 = 8;

/// A sample placed on the depth buffer.
#[derive(Clone, Copy)]
struct Placed {
    /// Its cell.
    cell: (usize, usize),
    /// Its distance along the view.
    depth: f64,
    /// How far behind the nearest depth it may lie and still be seen (its own size).
    tolerance: f64,
    /// How many cells its footprint reaches from its own.
    reach: i64,
}

/// For each sample, whether the eye sees it in `view` (off screen: no).
pub fn seen(samples: &[ViewSample], view: &ScreenView) -> Vec<bool> {
    let (w, h) = ((view.size.0 / CELL_PX).ceil().min(MAX_CELLS), (view.size.1 / CELL_PX).ceil().min(MAX_CELLS));
    let (cells_x, cells_y) = (w.max(1.0) as usize, h.max(1.0) as usize);
    let cell_px = (view.size.0 / cells_x as f64, view.size.1 / cells_y as f64);
    let placed: Vec<Option<Placed>> = samples
        .iter()
        .map(|s| {
            let clip = view.clip(s.position);
            if !ScreenView::on_screen(clip, 1.0) || !clip.is_finite() {
                return None;
            }
            let px = ((clip.x / clip.w + 1.0) / 2.0 * view.size.0, (1.0 - clip.y / clip.w) / 2.0 * view.size.1);
            let cell = |v: f64, size: f64, n: usize| ((v / size).floor().max(0.0) as usize).min(n - 1);
            let cell = (cell(px.0, cell_px.0, cells_x), cell(px.1, cell_px.1, cells_y));
            let footprint = view.texture_jacobian(s, true).map_or(0.0, |j| (j.determinant().abs() * s.area).sqrt());
            let reach = ((footprint / 2.0 / cell_px.0.min(cell_px.1)).ceil() as i64).clamp(0, MAX_REACH);
            let extent = (s.d_ds.cross(s.d_dt).length() * s.area).sqrt();
            let tolerance = 2.0 * extent + 1e-3 * clip.w;
            tolerance.is_finite().then_some(Placed { cell, depth: clip.w, tolerance, reach })
        })
        .collect();
    let mut nearest = vec![f64::INFINITY; cells_x * cells_y];
    for p in placed.iter().flatten() {
        for dy in -p.reach..=p.reach {
            for dx in -p.reach..=p.reach {
                let (x, y) = (p.cell.0 as i64 + dx, p.cell.1 as i64 + dy);
                if (0..cells_x as i64).contains(&x) && (0..cells_y as i64).contains(&y) {
                    let slot = &mut nearest[y as usize * cells_x + x as usize];
                    *slot = slot.min(p.depth);
                }
            }
        }
    }
    placed.iter().map(|p| p.is_some_and(|p| p.depth <= nearest[p.cell.1 * cells_x + p.cell.0] + p.tolerance)).collect()
}
