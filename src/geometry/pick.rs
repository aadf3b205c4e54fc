//! Picking: which surface point, and which texture coordinate, is under a
//! pixel. A CPU ray cast through the same mesh the GPU draws (Möller–Trumbore
//! per triangle, f64), so a stroke lands exactly where the user sees it.

use glam::{DMat4, DVec2, DVec3, DVec4};

use super::Mesh;
use super::pick_bvh::TriangleBvh;

/// A ray in model space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where it starts (on the near plane).
    pub origin: DVec3,
    /// Its direction (not normalized).
    pub direction: DVec3,
}

/// The nearest surface point a ray hits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickHit {
    /// Ray parameter of the hit (origin + distance · direction).
    pub distance: f64,
    /// The surface texcoord there, interpolated like the GPU interpolates it.
    pub uv: DVec2,
    /// The hit point, model space.
    pub position: DVec3,
}

impl Ray {
    /// The ray through normalized device coordinates `ndc` (x right, y up, in
    /// [−1, 1]) for a reversed-Z `model_view_projection`; None if the matrix is
    /// singular (a zero model scale).
    pub fn through(model_view_projection: DMat4, ndc: DVec2) -> Option<Self> {
        if model_view_projection.determinant().abs() < 1e-300 {
            return None;
        }
        let inverse = model_view_projection.inverse();
        let unproject = |z: f64| {
            let p: DVec4 = inverse * DVec4::new(ndc.x, ndc.y, z, 1.0);
            (p.w.abs() > 1e-300).then(|| p.truncate() / p.w)
        };
        let (near, far) = (unproject(1.0)?, unproject(0.5)?);
        let direction = far - near;
        (direction.is_finite() && direction.length_squared() > 0.0).then_some(Self { origin: near, direction })
    }
}

/// Möller–Trumbore: (t, u, v) of the hit of `ray` with triangle (a, b, c).
pub(super) fn intersect(ray: &Ray, a: DVec3, b: DVec3, c: DVec3) -> Option<(f64, f64, f64)> {
    let (e1, e2) = (b - a, c - a);
    let p = ray.direction.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let s = ray.origin - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = ray.direction.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t >= 0.0).then_some((t, u, v))
}

/// The nearest hit so far: (t, the triangle's corners, u, v).
pub(super) type Best = Option<(f64, [u32; 3], f64, f64)>;

fn test_triangles(mesh: &Mesh, ray: &Ray, indices: &[u32], best: &mut Best) {
    for tri in indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| mesh.positions[i as usize].as_dvec3());
        if let Some((t, u, v)) = intersect(ray, a, b, c)
            && best.is_none_or(|(bt, ..)| t < bt)
        {
            *best = Some((t, [tri[0], tri[1], tri[2]], u, v));
        }
    }
}

/// The nearest triangle of `mesh` that `ray` hits, with its interpolated uv
/// (every triangle tested; [`PickIndex`] skips most of them).
pub fn pick(mesh: &Mesh, ray: &Ray) -> Option<PickHit> {
    let mut best = None;
    test_triangles(mesh, ray, &mesh.indices, &mut best);
    hit(mesh, ray, best)
}

/// What makes a pick fast: a bounding sphere per row of a grid mesh's cells
/// (a ray passes near a few of a dense tube's thousands of rows), or a BVH
/// over an imported model's triangles.
#[derive(Debug)]
pub enum PickIndex {
    /// The grid's rows of `M` cells along the first grid direction.
    Rows(Vec<(DVec3, f64)>),
    /// A BVH, for a mesh without a grid.
    Triangles(Box<TriangleBvh>),
}

impl PickIndex {
    /// The index of `mesh`: rows for a grid mesh, a BVH for a model's.
    pub fn new(mesh: &Mesh) -> Self {
        if mesh.resolution == (0, 0) { Self::Triangles(Box::new(TriangleBvh::new(mesh))) } else { Self::rows(mesh) }
    }

    /// The row index of a grid mesh (also for comparing the two in benchmarks).
    pub fn rows(mesh: &Mesh) -> Self {
        let (n, m) = mesh.resolution;
        let ring = m as usize + 1;
        let rows = (0..n as usize)
            .map(|i| {
                let points = &mesh.positions[i * ring..(i + 2) * ring];
                let (lo, hi) = points
                    .iter()
                    .fold((DVec3::MAX, DVec3::MIN), |(lo, hi), p| (lo.min(p.as_dvec3()), hi.max(p.as_dvec3())));
                let center = (lo + hi) / 2.0;
                let radius = points.iter().map(|p| p.as_dvec3().distance(center)).fold(0.0, f64::max);
                (center, radius * (1.0 + 1e-9) + 1e-12)
            })
            .collect();
        Self::Rows(rows)
    }

    /// [`pick`], testing only the triangles the index says the ray may meet.
    pub fn pick(&self, mesh: &Mesh, ray: &Ray) -> Option<PickHit> {
        let best = match self {
            Self::Rows(rows) => pick_rows(rows, mesh, ray),
            Self::Triangles(bvh) => bvh.nearest(mesh, ray),
        };
        hit(mesh, ray, best)
    }
}

/// The rows whose sphere the ray meets nearer than the best hit so far.
fn pick_rows(rows: &[(DVec3, f64)], mesh: &Mesh, ray: &Ray) -> Best {
    let per_row = mesh.resolution.1 as usize * 6;
    let d = ray.direction.normalize();
    let scale = ray.direction.length();
    let mut best = None;
    for (i, &(center, radius)) in rows.iter().enumerate() {
        let to_center = center - ray.origin;
        let along = to_center.dot(d);
        if to_center.length_squared() - along * along > radius * radius || along + radius < 0.0 {
            continue;
        }
        if best.is_some_and(|(t, ..): (f64, [u32; 3], f64, f64)| (along - radius) / scale > t) {
            continue;
        }
        test_triangles(mesh, ray, &mesh.indices[i * per_row..(i + 1) * per_row], &mut best);
    }
    best
}

fn hit(mesh: &Mesh, ray: &Ray, best: Best) -> Option<PickHit> {
    let (distance, [i0, i1, i2], u, v) = best?;
    let uv = |i: u32| mesh.uvs[i as usize].as_dvec2();
    let w = 1.0 - u - v;
    Some(PickHit {
        distance,
        uv: uv(i0) * w + uv(i1) * u + uv(i2) * v,
        position: ray.origin + ray.direction * distance,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_hits_a_triangle_at_its_barycentric_point() {
        let ray = Ray { origin: DVec3::new(0.25, 0.25, 5.0), direction: DVec3::new(0.0, 0.0, -1.0) };
        let (t, u, v) = intersect(&ray, DVec3::ZERO, DVec3::X, DVec3::Y).expect("hit");
        assert_eq!((t, u, v), (5.0, 0.25, 0.25));
        assert!(
            intersect(&ray, DVec3::new(1.0, 1.0, 0.0), DVec3::new(2.0, 1.0, 0.0), DVec3::new(1.0, 2.0, 0.0)).is_none()
        );
    }

    #[test]
    fn the_index_finds_what_testing_every_triangle_finds() {
        use crate::scene::{Shape, Tube};
        let mesh =
            crate::geometry::build(&Shape::Tube(Tube { segments_along: 200, segments_around: 12, ..Tube::default() }));
        let index = PickIndex::new(&mesh);
        let mut hits = 0;
        for k in 0..400 {
            let (x, y) = ((k % 20) as f64 / 10.0 - 1.0, (k / 20) as f64 / 10.0 - 1.0);
            let ray = Ray { origin: DVec3::new(x * 1.5, y * 1.5, 3.0), direction: DVec3::new(0.01 * x, -0.02, -1.0) };
            let (a, b) = (pick(&mesh, &ray), index.pick(&mesh, &ray));
            assert_eq!(a, b, "ray {k}");
            hits += usize::from(a.is_some());
        }
        assert!(hits > 40, "{hits} rays hit the tube");
    }

    #[test]
    fn the_bvh_finds_what_the_row_index_finds() {
        use crate::scene::{Shape, Tube};
        let mesh =
            crate::geometry::build(&Shape::Tube(Tube { segments_along: 300, segments_around: 16, ..Tube::default() }));
        let (rows, bvh) = (PickIndex::rows(&mesh), PickIndex::Triangles(Box::new(TriangleBvh::new(&mesh))));
        let mut hits = 0;
        for k in 0..900 {
            let (x, y) = ((k % 30) as f64 / 15.0 - 1.0, (k / 30) as f64 / 15.0 - 1.0);
            let ray =
                Ray { origin: DVec3::new(x * 1.5, y * 1.5, 3.0), direction: DVec3::new(0.02 * y, -0.01 * x, -1.0) };
            let (a, b) = (rows.pick(&mesh, &ray), bvh.pick(&mesh, &ray));
            assert_eq!(a, b, "ray {k}");
            hits += usize::from(a.is_some());
        }
        assert!(hits > 100, "{hits} rays hit the tube");
    }

    #[test]
    fn a_singular_matrix_gives_no_ray() {
        assert!(Ray::through(DMat4::ZERO, DVec2::ZERO).is_none());
    }
}
