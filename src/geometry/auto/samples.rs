//! Points on a surface that the view planner projects to the screen: where
//! they are, how fast the texture coordinates move there (∂P/∂s, ∂P/∂t) and,
//! on a parametric surface, the surface's second derivatives along its
//! normal — the coefficients of a mesh's geometric error.
//!
//! None of this depends on the camera or the grid resolution, so a planner
//! computes it once per surface and projects it for every view.

use glam::{DVec2, DVec3};

use crate::geometry::{Mesh, Surface};

/// Parameter step of the finite-difference derivatives.
pub const DIFF_STEP: f64 = 1e-4;

/// Most triangles of an imported model one set of samples looks at.
const MAX_TRIANGLE_SAMPLES: usize = 20_000;

/// One point of the surface, model space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewSample {
    /// Position on the surface.
    pub position: DVec3,
    /// Unit normal.
    pub normal: DVec3,
    /// ∂P/∂s: how far the surface moves per unit of texture coordinate s.
    pub d_ds: DVec3,
    /// ∂P/∂t.
    pub d_dt: DVec3,
    /// The area of texture space (s, t) the sample stands for.
    pub area: f64,
    /// (P_ss · n, P_st · n, P_tt · n): the second derivatives along the
    /// normal, which a grid's geometric error is made of; None on a
    /// triangle mesh (it is its own surface).
    pub curvature: Option<[f64; 3]>,
}

/// First and second derivatives of the exact surface at `uv` (central
/// differences of step [`DIFF_STEP`], from the 3 × 3 stencil around it).
struct Derivatives {
    center: crate::geometry::SurfacePoint,
    s: DVec3,
    t: DVec3,
    ss: DVec3,
    st: DVec3,
    tt: DVec3,
}

fn derivatives(surface: &Surface, uv: DVec2) -> Derivatives {
    let p = |du: f64, dv: f64| surface.eval(uv + DVec2::new(du, dv)).position;
    let d = DIFF_STEP;
    let center = surface.eval(uv);
    let c = center.position;
    let (east, west, north, south) = (p(d, 0.0), p(-d, 0.0), p(0.0, d), p(0.0, -d));
    Derivatives {
        center,
        s: (east - west) / (2.0 * d),
        t: (north - south) / (2.0 * d),
        ss: (east - 2.0 * c + west) / (d * d),
        tt: (north - 2.0 * c + south) / (d * d),
        st: (p(d, d) - p(d, -d) - p(-d, d) + p(-d, -d)) / (4.0 * d * d),
    }
}

/// Second derivatives (P_ss, P_st, P_tt) of the exact surface at `uv`
/// (central differences of step [`DIFF_STEP`]).
pub fn second_derivatives(surface: &Surface, uv: DVec2) -> (DVec3, DVec3, DVec3) {
    let d = derivatives(surface, uv);
    (d.ss, d.st, d.tt)
}

/// Samples of an exact surface at the centres of a `columns × rows` grid
/// over texture space (cell centres: never exactly on a sphere's pole).
pub fn surface_samples(surface: &Surface, columns: u32, rows: u32) -> Vec<ViewSample> {
    let area = 1.0 / (f64::from(columns) * f64::from(rows));
    let mut out = Vec::with_capacity(columns as usize * rows as usize);
    for i in 0..columns {
        for j in 0..rows {
            let uv = DVec2::new((f64::from(i) + 0.5) / f64::from(columns), (f64::from(j) + 0.5) / f64::from(rows));
            let k = derivatives(surface, uv);
            let n = k.center.normal;
            out.push(ViewSample {
                position: k.center.position,
                normal: n,
                d_ds: k.s,
                d_dt: k.t,
                area,
                curvature: Some([k.ss.dot(n), k.st.dot(n), k.tt.dot(n)]),
            });
        }
    }
    out
}

/// Samples of a triangle mesh: one per triangle (every k-th of a large
/// mesh), at its centroid, with the derivatives its texture coordinates
/// define. Triangles whose texture coordinates are degenerate are left out.
pub fn triangle_samples(mesh: &Mesh) -> Vec<ViewSample> {
    let triangles = mesh.indices.len() / 3;
    let stride = triangles.div_ceil(MAX_TRIANGLE_SAMPLES).max(1);
    let mut out = Vec::with_capacity(triangles / stride + 1);
    for corners in mesh.indices.chunks_exact(3).step_by(stride) {
        let [a, b, c] = [0, 1, 2].map(|k| corners[k] as usize);
        if [a, b, c].iter().any(|&v| v >= mesh.positions.len() || v >= mesh.uvs.len()) {
            continue;
        }
        let p = [a, b, c].map(|v| mesh.positions[v].as_dvec3());
        let uv = [a, b, c].map(|v| mesh.uvs[v].as_dvec2());
        let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
        let (f1, f2) = (uv[1] - uv[0], uv[2] - uv[0]);
        let det = f1.x * f2.y - f2.x * f1.y;
        let face = e1.cross(e2);
        if !det.is_finite() || det.abs() < 1e-14 || face.length_squared() == 0.0 {
            continue;
        }
        // [e1 e2] = [P_s P_t] · [f1 f2]  ⇒  [P_s P_t] = [e1 e2] · [f1 f2]⁻¹.
        let d_ds = (e1 * f2.y - e2 * f1.y) / det;
        let d_dt = (e2 * f1.x - e1 * f2.x) / det;
        out.push(ViewSample {
            position: (p[0] + p[1] + p[2]) / 3.0,
            normal: face.normalize(),
            d_ds,
            d_dt,
            area: det.abs() / 2.0 * stride as f64,
            curvature: None,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Plane, Shape};

    #[test]
    fn a_plane_has_constant_speed_and_no_curvature() {
        let surface = Surface::new(&Shape::Plane(Plane { size: 2.0, segments: 4 }));
        let samples = surface_samples(&surface, 4, 4);
        assert_eq!(samples.len(), 16);
        let total: f64 = samples.iter().map(|s| s.area).sum();
        assert!((total - 1.0).abs() < 1e-12);
        for s in samples {
            assert!((s.d_ds.length() - 2.0).abs() < 1e-6 && (s.d_dt.length() - 2.0).abs() < 1e-6);
            assert!(s.curvature.unwrap().iter().all(|c| c.abs() < 1e-6), "{s:?}");
        }
    }

    #[test]
    fn triangle_samples_recover_the_plane_derivatives() {
        let shape = Shape::Plane(Plane { size: 2.0, segments: 3 });
        let mesh = crate::geometry::build(&shape);
        let samples = triangle_samples(&mesh);
        assert_eq!(samples.len(), 18);
        let grid = surface_samples(&Surface::new(&shape), 1, 1)[0];
        for s in &samples {
            assert!((s.d_ds - grid.d_ds).length() < 1e-5 && (s.d_dt - grid.d_dt).length() < 1e-5, "{s:?}");
        }
        let total: f64 = samples.iter().map(|s| s.area).sum();
        assert!((total - 1.0).abs() < 1e-6, "the triangles cover texture space once: {total}");
    }
}
