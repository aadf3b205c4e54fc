//! An imported model as the paint brush sees it: its position at every
//! texel centre its texture coordinates cover, found by rasterizing each
//! triangle in texture space, and what the brush would get wrong there —
//! texels that two triangles share (overlapping texture coordinates: a
//! stroke shows in both places) and coordinates outside 0–1 (clamped).

use glam::{DVec2, Vec3};

use super::Mesh;
use crate::budget::{self, BudgetError};
use crate::mask::SurfaceAtlas;

/// Texels a stamp may paint beyond a texture-space island's edge (so
/// filtering at the edge on the GPU sees paint, not the unpainted gutter).
const GUTTER_TEXELS: u32 = 2;

/// What rasterizing a model's texture coordinates found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UvCoverage {
    /// Texel centres inside some triangle.
    pub covered: u64,
    /// Texel centres strictly inside more than one triangle.
    pub overlapping: u64,
    /// Triangles with a texture coordinate outside 0–1.
    pub outside: u64,
    /// True when the rasterization stopped at `MAX_VISITS_PER_TEXEL`
    /// visits a texel (triangles piled on the same texels): the counts
    /// are of the triangles before that point.
    pub stopped: bool,
}

/// The most texel visits rasterizing costs, as a multiple of the layer's
/// texels: texture coordinates that do not overlap visit each texel about
/// once; a file piling thousands of triangles onto the same texels would
/// otherwise cost their count times the layer (a 30 KB file, seconds).
pub const MAX_VISITS_PER_TEXEL: u64 = 8;

impl UvCoverage {
    /// A sentence for the user when painting would go wrong, else None.
    pub fn warning(&self) -> Option<String> {
        let mut parts = Vec::new();
        if self.overlapping > 0 {
            let share = 100.0 * self.overlapping as f64 / self.covered.max(1) as f64;
            parts.push(format!(
                "texture coordinates overlap on {} texels ({share:.1} %): a stroke there also shows elsewhere",
                self.overlapping
            ));
        }
        if self.stopped {
            parts.push(format!(
                "so many triangles share texels that the check stopped after {MAX_VISITS_PER_TEXEL} visits a texel \
                 (painting reaches only the first triangles there)"
            ));
        }
        if self.outside > 0 {
            parts.push(format!(
                "{} triangles reach outside texture space 0–1 (the paint layer is clamped there)",
                self.outside
            ));
        }
        (!parts.is_empty()).then(|| parts.join("; "))
    }
}

/// Bytes per texel [`model_atlas`] holds at its peak (see there).
const ATLAS_BYTES_PER_TEXEL: u64 = 40;

/// The paint atlas of `mesh` at a `width × height` layer, after asking the
/// memory budget, with what its texture coordinates cover.
pub fn model_atlas(mesh: &Mesh, width: u32, height: u32) -> Result<(SurfaceAtlas, UvCoverage), BudgetError> {
    let texels = u64::from(width) * u64::from(height);
    // Per texel at the peak: the rasterized position (16 bytes) with the
    // atlas built from it (12 for the positions, 12 for their x, y, z
    // planes); the gutter pass's copy (16) and strict flags (1) come before.
    budget::check(
        || format!("the model's positions at a {width}×{height} paint layer"),
        texels * ATLAS_BYTES_PER_TEXEL,
    )?;
    let (texels, coverage) = rasterize_uvs(&mesh.positions, &mesh.uvs, &mesh.indices, (width, height));
    Ok((SurfaceAtlas::from_texels(width, height, &texels), coverage))
}

/// Each texel centre's position on the triangle covering it (the first
/// one), the gutter filled from its neighbours, and the coverage counts.
pub fn rasterize_uvs(
    positions: &[Vec3],
    uvs: &[glam::Vec2],
    indices: &[u32],
    (width, height): (u32, u32),
) -> (Vec<Option<Vec3>>, UvCoverage) {
    let (w, h) = (width as usize, height as usize);
    let mut texels: Vec<Option<Vec3>> = vec![None; w * h];
    let mut strict = vec![false; w * h];
    let mut coverage = UvCoverage::default();
    let size = DVec2::new(f64::from(width), f64::from(height));
    let mut visits_left = (w * h) as u64 * MAX_VISITS_PER_TEXEL;
    for (k, t) in indices.chunks_exact(3).enumerate() {
        // An import cancelled meanwhile stops here (its model is dropped).
        if k % 4096 == 0 && crate::cancel::requested() {
            break;
        }
        if visits_left == 0 {
            coverage.stopped = true;
            break;
        }
        let uv = [t[0], t[1], t[2]].map(|i| uvs[i as usize].as_dvec2());
        if uv.iter().any(|c| c.x < 0.0 || c.y < 0.0 || c.x > 1.0 || c.y > 1.0) {
            coverage.outside += 1;
        }
        let p = uv.map(|c| c.clamp(DVec2::ZERO, DVec2::ONE) * size);
        let area = (p[1] - p[0]).perp_dot(p[2] - p[0]);
        if area.abs() < 1e-12 {
            continue;
        }
        let lo = p[0].min(p[1]).min(p[2]).floor().max(DVec2::ZERO);
        let hi = p[0].max(p[1]).max(p[2]).ceil().min(size);
        for y in lo.y as usize..hi.y as usize {
            // Only the row's span inside the triangle (a long thin triangle
            // costs its rows and texels, not its bounding box).
            let Some((x0, x1)) = row_span(&p, y as f64 + 0.5, lo.x, hi.x) else { continue };
            visits_left = visits_left.saturating_sub((x1 - x0) as u64);
            for x in x0..x1 {
                let c = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                let b1 = (c - p[0]).perp_dot(p[2] - p[0]) / area;
                let b2 = (p[1] - p[0]).perp_dot(c - p[0]) / area;
                let b0 = 1.0 - b1 - b2;
                if b0 < -1e-9 || b1 < -1e-9 || b2 < -1e-9 {
                    continue;
                }
                let k = y * w + x;
                let inside = b0 > 1e-6 && b1 > 1e-6 && b2 > 1e-6;
                if texels[k].is_none() {
                    let [a, b, cc] = [t[0], t[1], t[2]].map(|i| positions[i as usize].as_dvec3());
                    texels[k] = Some((a * b0 + b * b1 + cc * b2).as_vec3());
                    coverage.covered += 1;
                } else if inside && strict[k] {
                    coverage.overlapping += 1;
                }
                strict[k] |= inside;
            }
        }
    }
    for _ in 0..GUTTER_TEXELS {
        grow(&mut texels, w, h);
    }
    (texels, coverage)
}

/// Fewest and most texels along a side of the raster [`uv_one_to_one`]
/// decides on (at most 17 MiB of raster).
const CHART_CHECK_SIDES: (f64, f64) = (256.0, 1024.0);
/// Most triangles a mesh [`uv_one_to_one`] checks may have.
pub const CHART_CHECK_TRIANGLES: usize = 1 << 18;

/// Whether `mesh`'s texture coordinates give each surface point a place of
/// its own in the unit square: no texel centre strictly inside two
/// triangles, none outside 0–1, some covered. The raster is about two
/// texels a side per √triangle (256 to 1024 a side), so a dense mesh's
/// triangles do not pile onto the same texels; overlaps smaller than a
/// texel go unseen. A mesh whose rasterization stops at
/// `MAX_VISITS_PER_TEXEL` visits a texel on average (triangles piled on
/// one another) counts as not one-to-one, as does one checked while an
/// import is cancelled. A mesh of more than [`CHART_CHECK_TRIANGLES`] is
/// not checked (the check costs about 140 ms at that size, once per
/// shape) and counts as not one-to-one.
pub fn uv_one_to_one(mesh: &Mesh) -> bool {
    if mesh.indices.len() / 3 > CHART_CHECK_TRIANGLES {
        return false;
    }
    let triangles = (mesh.indices.len() / 3) as f64;
    let side = (2.0 * triangles.sqrt()).clamp(CHART_CHECK_SIDES.0, CHART_CHECK_SIDES.1) as u32;
    let (_, coverage) = rasterize_uvs(&mesh.positions, &mesh.uvs, &mesh.indices, (side, side));
    let whole = !coverage.stopped && !crate::cancel::requested();
    whole && coverage.covered > 0 && coverage.overlapping == 0 && coverage.outside == 0
}

/// The texels (row-major) of a `(width, height)` layer whose centres lie
/// in the texture-space triangle `uv` (0–1).
pub fn triangle_texels(uv: [DVec2; 3], (width, height): (u32, u32)) -> Vec<u32> {
    let size = DVec2::new(f64::from(width), f64::from(height));
    let p = uv.map(|c| c.clamp(DVec2::ZERO, DVec2::ONE) * size);
    let area = (p[1] - p[0]).perp_dot(p[2] - p[0]);
    if area.abs() < 1e-12 {
        return Vec::new();
    }
    let lo = p[0].min(p[1]).min(p[2]).floor().max(DVec2::ZERO);
    let hi = p[0].max(p[1]).max(p[2]).ceil().min(size);
    let mut texels = Vec::new();
    for y in lo.y as usize..hi.y as usize {
        let Some((x0, x1)) = row_span(&p, y as f64 + 0.5, lo.x, hi.x) else { continue };
        for x in x0..x1 {
            let c = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
            let b1 = (c - p[0]).perp_dot(p[2] - p[0]) / area;
            let b2 = (p[1] - p[0]).perp_dot(c - p[0]) / area;
            if b1 >= -1e-9 && b2 >= -1e-9 && 1.0 - b1 - b2 >= -1e-9 {
                texels.push((y * width as usize + x) as u32);
            }
        }
    }
    texels
}

/// The texel columns `x0..x1` of the row at height `yc` that the triangle
/// `p` may cover (one texel of margin each side; the barycentric test
/// decides), within `lo..hi`.
fn row_span(p: &[DVec2; 3], yc: f64, lo: f64, hi: f64) -> Option<(usize, usize)> {
    let mut range = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..3 {
        let (a, b) = (p[k], p[(k + 1) % 3]);
        if (a.y - yc) * (b.y - yc) > 0.0 {
            continue; // the edge is wholly above or below the row's centre
        }
        let x = if (b.y - a.y).abs() < 1e-12 { [a.x, b.x] } else { [a.x + (yc - a.y) / (b.y - a.y) * (b.x - a.x); 2] };
        range = (range.0.min(x[0].min(x[1])), range.1.max(x[0].max(x[1])));
    }
    if range.0 > range.1 {
        return None;
    }
    let x0 = (range.0 - 1.0).floor().max(lo);
    let x1 = (range.1 + 1.0).ceil().min(hi);
    (x0 < x1).then_some((x0 as usize, x1 as usize))
}

/// Uncovered texels next to covered ones take a neighbour's position.
fn grow(texels: &mut [Option<Vec3>], w: usize, h: usize) {
    let before = texels.to_vec();
    for y in 0..h {
        for x in 0..w {
            if before[y * w + x].is_some() {
                continue;
            }
            let neighbours = [(x.wrapping_sub(1), y), (x + 1, y), (x, y.wrapping_sub(1)), (x, y + 1)];
            texels[y * w + x] =
                neighbours.into_iter().filter(|&(nx, ny)| nx < w && ny < h).find_map(|(nx, ny)| before[ny * w + nx]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    /// Two triangles side by side in space; `second` gives the texture coordinates of the second.
    fn two_triangles(second: [Vec2; 3]) -> (Vec<Vec3>, Vec<Vec2>, Vec<u32>) {
        let positions = vec![
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(3.0, 0.0, 0.0),
            Vec3::new(2.0, 1.0, 0.0),
        ];
        let first = [Vec2::new(0.0, 0.0), Vec2::new(0.5, 0.0), Vec2::new(0.0, 0.5)];
        (positions, first.into_iter().chain(second).collect(), vec![0, 1, 2, 3, 4, 5])
    }

    #[test]
    fn a_triangle_covers_exactly_the_texel_centres_inside_it() {
        // Every edge slanted; no texel centre within 4e-4 texels of an edge.
        let corners = [Vec2::new(6.31, 5.13), Vec2::new(57.77, 12.91), Vec2::new(19.23, 58.47)];
        let uv: Vec<Vec2> = corners.iter().map(|c| *c / 64.0).collect();
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        let (texels, coverage) = rasterize_uvs(&positions, &uv, &[0, 1, 2], (64, 64));
        let side = |a: Vec2, b: Vec2, c: Vec2| (b - a).perp_dot(c - a);
        let mut inside = 0u64;
        for (k, texel) in texels.iter().enumerate() {
            let c = Vec2::new((k % 64) as f32 + 0.5, (k / 64) as f32 + 0.5);
            let edges = [(0, 1), (1, 2), (2, 0)].map(|(i, j)| side(corners[i], corners[j], c));
            if edges.iter().all(|e| *e > 0.0) {
                inside += 1;
                // Its position is the triangle's point there (barycentric interpolation).
                let expected = (c - corners[0]).to_array();
                let q = texel.expect("covered");
                let local = glam::Mat2::from_cols(corners[1] - corners[0], corners[2] - corners[0]).inverse()
                    * Vec2::from_array(expected);
                assert!((q.truncate() - local).length() < 1e-4, "texel {k}: {q} vs {local}");
            }
        }
        assert!(inside > 1000, "{inside}");
        assert_eq!(coverage.covered, inside, "{coverage:?}");
    }

    #[test]
    fn the_sample_models_texture_coordinates_stay_in_their_own_cells() {
        let model = crate::geometry::model_samples::rounded_box(1.0, 0.25, 6);
        let uvs = model.uvs.as_ref().expect("the sample has texture coordinates");
        let (_, coverage) = rasterize_uvs(&model.positions, uvs, &model.indices, (256, 256));
        assert_eq!((coverage.overlapping, coverage.outside), (0, 0), "{coverage:?}");
        assert!(coverage.covered > 256 * 256 / 2, "the six cells fill most of the atlas: {coverage:?}");
    }

    #[test]
    fn triangles_piled_on_the_same_texels_stop_the_raster_at_its_work_bound() {
        // 3000 copies of one triangle covering half the layer: without the
        // bound, 3000 × the triangle's texels; with it, at most 8 visits a
        // texel (the first ~16 copies), then the check stops and says so.
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        let uvs = vec![Vec2::ZERO, Vec2::X, Vec2::Y];
        let indices: Vec<u32> = (0..3000).flat_map(|_| [0, 1, 2]).collect();
        let (texels, coverage) = rasterize_uvs(&positions, &uvs, &indices, (64, 64));
        assert!(coverage.stopped, "{coverage:?}");
        assert!(coverage.covered > 1900 && coverage.overlapping > 0, "{coverage:?}");
        assert!(texels.iter().any(Option::is_some));
        assert!(coverage.warning().is_some_and(|w| w.contains("stopped after 8 visits")), "{:?}", coverage.warning());
        let (_, single) = rasterize_uvs(&positions, &uvs, &indices[..3], (64, 64));
        assert!(!single.stopped && single.covered == coverage.covered, "{single:?}");
    }

    #[test]
    fn overlapping_texture_coordinates_are_counted_and_reported() {
        let (p, uv, i) = two_triangles([Vec2::new(0.0, 0.0), Vec2::new(0.5, 0.0), Vec2::new(0.0, 0.5)]);
        let (texels, coverage) = rasterize_uvs(&p, &uv, &i, (64, 64));
        assert!(coverage.overlapping > 400, "{coverage:?}");
        assert!(coverage.warning().is_some_and(|w| w.contains("overlap")));
        // The first triangle owns the shared texels.
        assert!(texels[5 * 64 + 5].is_some_and(|q| q.x < 1.0));
        let (p, uv, i) = two_triangles([Vec2::new(0.5, 0.5), Vec2::new(1.0, 0.5), Vec2::new(0.5, 1.0)]);
        let (texels, coverage) = rasterize_uvs(&p, &uv, &i, (64, 64));
        assert_eq!(coverage.overlapping, 0, "apart in texture space");
        assert!(coverage.warning().is_none());
        assert!(texels[40 * 64 + 40].is_some_and(|q| q.x > 1.9), "the second triangle's texels hold its positions");
        let (p, uv, i) = two_triangles([Vec2::new(0.5, 0.5), Vec2::new(1.5, 0.5), Vec2::new(0.5, 1.0)]);
        assert_eq!(rasterize_uvs(&p, &uv, &i, (64, 64)).1.outside, 1);
    }
}
