//! Tessellation from screen-space error: the coarsest grid N × M whose
//! geometric error, projected to pixels at the current view, stays under a
//! target.
//!
//! Linear interpolation over a cell of parameter size (h, k) = (1/N, 1/M)
//! deviates from the surface along its normal by |a|h²/8 along s, |c|k²/8
//! around t and |a h² − 2b hk + c k²|/8 across the cell's diagonal, where
//! (a, b, c) = (P_ss·n, P_st·n, P_tt·n) (second-order Taylor; the same
//! formula as `accuracy::geometric::analytic_error`). Each sample's
//! coefficients are scaled by the pixels one model unit covers at its depth,
//! so the largest over the visible samples is the error in pixels.

use super::ScreenView;
use super::samples::ViewSample;
use crate::scene::{MAX_SEGMENTS, Shape};

/// Most cells (N × M) Auto builds: 2 M triangles, about 46 MB of mesh.
pub const MAX_AUTO_CELLS: u64 = 1 << 20;

/// Most grid sizes along M one plan tries.
const MAX_CANDIDATES: usize = 96;

/// The grid a plan chose and what it predicts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TessellationPlan {
    /// Grid resolution (N, M).
    pub resolution: (u32, u32),
    /// The largest deviation of that mesh from the surface on screen, pixels.
    pub predicted_px: f64,
    /// The target the plan was made for, pixels.
    pub target_px: f64,
    /// False when no grid within the limits meets the target (the finest
    /// allowed is used).
    pub reachable: bool,
}

/// The grids a shape allows: at least 3 segments each way, at most
/// [`MAX_AUTO_CELLS`] cells; a plane has one count for both axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GridLimits {
    /// Smallest (N, M).
    pub min: (u32, u32),
    /// Largest (N, M).
    pub max: (u32, u32),
    /// Most cells N × M.
    pub max_cells: u64,
    /// N = M (the plane).
    pub square: bool,
}

impl GridLimits {
    /// The limits of `shape`'s grid: also no more cells than the memory
    /// budget holds twice over (the CPU's copy and the GPU's, as
    /// `geometry::check_mesh_budget` asks), with a fifth to spare.
    pub fn of(shape: &Shape) -> Self {
        let max = MAX_SEGMENTS;
        // A cell costs a vertex and two triangles' indices; the grid's extra
        // row and column of vertices and the headroom take a fifth more.
        let cell_bytes = crate::model::VERTEX_BYTES + 6 * 4;
        let budget_cells = crate::budget::limit() / (2 * cell_bytes) * 4 / 5;
        let max_cells = MAX_AUTO_CELLS.min(budget_cells).max(9);
        Self { min: (3, 3), max: (max, max), max_cells, square: matches!(shape, Shape::Plane(_)) }
    }
}

/// The visible samples' error coefficients in pixels: (a, b, c) times the
/// pixels a model unit covers there.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ErrorField {
    coefficients: Vec<[f64; 3]>,
}

impl ErrorField {
    /// The field of `samples` seen in `view` (samples off screen, behind the
    /// eye or without curvature are left out).
    pub fn new(samples: &[ViewSample], view: &ScreenView) -> Self {
        let coefficients = samples
            .iter()
            .filter_map(|s| {
                let [a, b, c] = s.curvature?;
                let scale = view.pixels_per_unit(s.position)?;
                Some([a * scale, b * scale, c * scale])
            })
            .collect();
        Self { coefficients }
    }

    /// The predicted screen error of an N × M grid, pixels.
    pub fn error_px(&self, n: u32, m: u32) -> f64 {
        let (h, k) = (1.0 / f64::from(n.max(1)), 1.0 / f64::from(m.max(1)));
        let (hh, hk, kk) = (h * h, h * k, k * k);
        self.coefficients
            .iter()
            .map(|&[a, b, c]| (a * hh).abs().max((c * kk).abs()).max((a * hh - 2.0 * b * hk + c * kk).abs()))
            .fold(0.0, f64::max)
            / 8.0
    }

    /// The largest |a| and |c|: what N and M alone must resolve.
    fn extremes(&self) -> (f64, f64) {
        self.coefficients.iter().fold((0.0f64, 0.0f64), |(a, c), k| (a.max(k[0].abs()), c.max(k[2].abs())))
    }
}

/// The smallest count in `[low, high]` for which `ok` holds, assuming it
/// holds from some count on; None if not even at `high`.
fn smallest(low: u32, high: u32, ok: impl Fn(u32) -> bool) -> Option<u32> {
    if low > high || !ok(high) {
        return None;
    }
    let (mut lo, mut hi) = (low, high);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if ok(mid) { hi = mid } else { lo = mid + 1 }
    }
    Some(lo)
}

/// A count no coarser than what the coefficient `extreme` alone needs
/// under `target`: |x|/(8 n²) ≤ target.
fn lower_bound(extreme: f64, target: f64, min: u32) -> u32 {
    let n = (extreme / (8.0 * target)).sqrt().ceil();
    if n.is_finite() { (n as u32).max(min) } else { min }
}

/// The M values a plan tries: every one from `low` while few, then ~3 % apart.
fn candidates(low: u32, high: u32) -> Vec<u32> {
    let mut out = Vec::new();
    let mut m = low;
    while m <= high && out.len() < MAX_CANDIDATES {
        out.push(m);
        m = (m + 1).max((f64::from(m) * 1.03).ceil() as u32);
    }
    out
}

/// The grid with the fewest cells whose predicted error is at most
/// `target_px`, within `limits`; the finest allowed grid when none is.
pub fn plan(field: &ErrorField, target_px: f64, limits: GridLimits) -> TessellationPlan {
    let target = target_px.max(1e-6);
    let (a, c) = field.extremes();
    let meets = |n: u32, m: u32| field.error_px(n, m) <= target;
    let n_low = lower_bound(a, target, limits.min.0);
    let mut best: Option<(u32, u32)> = None;
    if limits.square {
        let side_max = limits.max.0.min((limits.max_cells as f64).sqrt() as u32);
        best = smallest(n_low.max(lower_bound(c, target, limits.min.1)), side_max, |n| meets(n, n)).map(|n| (n, n));
    } else {
        let m_low = lower_bound(c, target, limits.min.1);
        for m in candidates(m_low, limits.max.1) {
            let cells = |n: u32| u64::from(n) * u64::from(m);
            if best.is_some_and(|(bn, bm)| cells(n_low) >= u64::from(bn) * u64::from(bm)) {
                break;
            }
            let n_max = limits.max.0.min((limits.max_cells / u64::from(m)) as u32);
            if let Some(n) = smallest(n_low, n_max, |n| meets(n, m))
                && best.is_none_or(|(bn, bm)| cells(n) < u64::from(bn) * u64::from(bm))
            {
                best = Some((n, m));
            }
        }
    }
    match best {
        Some((n, m)) => {
            TessellationPlan { resolution: (n, m), predicted_px: field.error_px(n, m), target_px, reachable: true }
        }
        None => finest(field, target_px, limits),
    }
}

/// The allowed grid with the least predicted error (the target is out of reach).
fn finest(field: &ErrorField, target_px: f64, limits: GridLimits) -> TessellationPlan {
    let grids: Vec<(u32, u32)> = if limits.square {
        let side = limits.max.0.min((limits.max_cells as f64).sqrt() as u32).max(limits.min.0);
        vec![(side, side)]
    } else {
        candidates(limits.min.1, limits.max.1)
            .into_iter()
            .map(|m| (limits.max.0.min((limits.max_cells / u64::from(m)) as u32).max(limits.min.0), m))
            .collect()
    };
    let (resolution, predicted_px) = grids
        .into_iter()
        .map(|(n, m)| ((n, m), field.error_px(n, m)))
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap_or(((limits.min.0, limits.min.1), 0.0));
    TessellationPlan { resolution, predicted_px, target_px, reachable: false }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(coefficients: Vec<[f64; 3]>) -> ErrorField {
        ErrorField { coefficients }
    }

    #[test]
    fn the_plan_is_the_cheapest_grid_that_meets_the_target() {
        let f = field(vec![[800.0, 0.0, 8.0], [100.0, 30.0, 40.0]]);
        let limits = GridLimits { min: (3, 3), max: (4096, 4096), max_cells: 1 << 22, square: false };
        let p = plan(&f, 0.5, limits);
        assert!(p.reachable && p.predicted_px <= 0.5, "{p:?}");
        let (n, m) = p.resolution;
        for mm in 3..=64 {
            for nn in 3..=200 {
                if f.error_px(nn, mm) <= 0.5 {
                    assert!(u64::from(nn) * u64::from(mm) >= u64::from(n) * u64::from(m), "{nn}×{mm} beats {n}×{m}");
                }
            }
        }
    }

    #[test]
    fn a_flat_field_takes_the_smallest_grid_and_an_unreachable_one_the_finest() {
        let limits = GridLimits { min: (3, 3), max: (64, 64), max_cells: 1024, square: false };
        assert_eq!(plan(&field(vec![[0.0; 3]]), 0.5, limits).resolution, (3, 3));
        let p = plan(&field(vec![[1e9, 0.0, 1e9]]), 0.5, limits);
        assert!(!p.reachable && p.predicted_px > 0.5, "{p:?}");
        let (n, m) = p.resolution;
        assert!(u64::from(n) * u64::from(m) <= 1024 && n <= 64 && m <= 64, "{p:?}");
        let square = GridLimits { square: true, ..limits };
        let s = plan(&field(vec![[50.0, 0.0, 50.0]]), 0.5, square);
        assert_eq!(s.resolution.0, s.resolution.1);
    }
}
