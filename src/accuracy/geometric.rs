//! How far a tessellated mesh is from the exact surface.
//!
//! Analytic: linear interpolation over an edge of parameter length (h, k)
//! deviates from the surface by (h²·P_ss + 2hk·P_st + k²·P_tt)/8 at its
//! midpoint (second-order Taylor); the mesh's cells have edges along s,
//! along t and one anti-diagonal, and the error that counts is the part
//! along the surface normal. The largest over all cells is the geometric
//! error (the chord errors around and along, and the diagonal's).
//! Brute force: sample the exact surface inside every cell and take the
//! distance to the cell's two triangles.

use glam::{DVec2, DVec3};
use rayon::prelude::*;

use crate::geometry::auto::ScreenView;
use crate::geometry::auto::samples::{DIFF_STEP, second_derivatives};
use crate::geometry::{Mesh, Surface};
use crate::scene::Shape;

/// The analytic geometric error of `shape`'s mesh at its own resolution, in model units.
pub fn analytic_error(shape: &Shape) -> f64 {
    let surface = Surface::new(shape);
    let (n, m) = shape.resolution();
    let (h, k) = (1.0 / f64::from(n), 1.0 / f64::from(m));
    let d = DIFF_STEP;
    let at = |uv: DVec2, du: f64, dv: f64| surface.eval(uv + DVec2::new(du, dv)).position;
    // Each edge's error is evaluated at its own midpoint: the edge along s
    // at (i + ½, j) needs only P_ss, the edge around at (i, j + ½) only
    // P_tt (three points each), the anti-diagonal at the cell centre all
    // three (the nine-point stencil of `second_derivatives`, whose central
    // differences these are, term for term); the normal is the centre's.
    let along = |uv: DVec2| {
        let centre = surface.eval(uv);
        let ss = (at(uv, d, 0.0) - 2.0 * centre.position + at(uv, -d, 0.0)) / (d * d);
        (ss * h * h / 8.0).dot(centre.normal).abs()
    };
    let around = |uv: DVec2| {
        let centre = surface.eval(uv);
        let tt = (at(uv, 0.0, d) - 2.0 * centre.position + at(uv, 0.0, -d)) / (d * d);
        (tt * k * k / 8.0).dot(centre.normal).abs()
    };
    let diagonal = |uv: DVec2| {
        let (ss, st, tt) = second_derivatives(&surface, uv);
        ((ss * h * h - 2.0 * st * h * k + tt * k * k) / 8.0).dot(surface.eval(uv).normal).abs()
    };
    // Rows on all cores (the finest ladder mesh has 4096 × 64 cells).
    (0..n)
        .into_par_iter()
        .map(|i| {
            (0..m).fold(0.0f64, |worst, j| {
                let (s, t) = (f64::from(i) * h, f64::from(j) * k);
                let edges = [
                    along(DVec2::new(s + h / 2.0, t)),
                    around(DVec2::new(s, t + k / 2.0)),
                    diagonal(DVec2::new(s + h / 2.0, t + k / 2.0)),
                ];
                edges.into_iter().fold(worst, f64::max)
            })
        })
        .reduce(|| 0.0, f64::max)
}

/// Distance from `p` to triangle (a, b, c) (Ericson, "Real-Time Collision Detection" 5.1.5).
fn point_triangle_distance(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return p.distance(a);
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return p.distance(b);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return p.distance(a + ab * (d1 / (d1 - d3)));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return p.distance(c);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return p.distance(a + ac * (d2 / (d2 - d6)));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return p.distance(b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))));
    }
    let denom = 1.0 / (va + vb + vc);
    p.distance(a + ab * (vb * denom) + ac * (vc * denom))
}

/// The measured geometric error: the largest distance from `samples`² exact
/// surface points per cell to that cell's two mesh triangles.
pub fn measured_error(shape: &Shape, mesh: &Mesh, samples: u32) -> f64 {
    measured_weighted(shape, mesh, samples, |_| Some(1.0))
}

/// The measured geometric error on screen, pixels: [`measured_error`] with
/// each surface point's distance times the pixels a model unit covers there
/// in `view` (points off screen or behind the eye left out) — the brute
/// force the Auto tessellation's prediction is checked against.
pub fn measured_screen_error(shape: &Shape, mesh: &Mesh, view: &ScreenView, samples: u32) -> f64 {
    measured_weighted(shape, mesh, samples, |p| view.pixels_per_unit(p))
}

fn measured_weighted(shape: &Shape, mesh: &Mesh, samples: u32, weight: impl Fn(DVec3) -> Option<f64>) -> f64 {
    let surface = Surface::new(shape);
    let (n, m) = mesh.resolution;
    let row = m + 1;
    let vertex = |i: u32, j: u32| mesh.positions[(i * row + j) as usize].as_dvec3();
    let mut worst = 0.0f64;
    for i in 0..n {
        for j in 0..m {
            let (v00, v10, v01, v11) = (vertex(i, j), vertex(i + 1, j), vertex(i, j + 1), vertex(i + 1, j + 1));
            for a in 0..=samples {
                for b in 0..=samples {
                    let f = |x: u32, c: u32| f64::from(c) + f64::from(x) / f64::from(samples);
                    let uv = DVec2::new(f(a, i) / f64::from(n), f(b, j) / f64::from(m));
                    let p = surface.eval(uv).position;
                    let Some(w) = weight(p) else { continue };
                    let d = point_triangle_distance(p, v00, v10, v01).min(point_triangle_distance(p, v01, v10, v11));
                    worst = worst.max(d * w);
                }
            }
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_triangle_distance_in_each_region() {
        let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        assert!((point_triangle_distance(DVec3::new(0.25, 0.25, 2.0), a, b, c) - 2.0).abs() < 1e-12);
        assert!((point_triangle_distance(DVec3::new(-1.0, -1.0, 0.0), a, b, c) - 2f64.sqrt()).abs() < 1e-12);
        assert!((point_triangle_distance(DVec3::new(1.0, 1.0, 0.0), a, b, c) - 0.5f64.sqrt()).abs() < 1e-12);
    }
}
