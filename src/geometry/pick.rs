//! Picking: which surface point, and which texture coordinate, is under a
//! pixel. A CPU ray cast through the same mesh the GPU draws (Möller–Trumbore
//! per triangle, f64), so a stroke lands exactly where the user sees it.

use glam::{DMat4, DVec2, DVec3, DVec4};

use super::Mesh;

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
fn intersect(ray: &Ray, a: DVec3, b: DVec3, c: DVec3) -> Option<(f64, f64, f64)> {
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

/// The nearest triangle of `mesh` that `ray` hits, with its interpolated uv.
pub fn pick(mesh: &Mesh, ray: &Ray) -> Option<PickHit> {
    let mut best: Option<(f64, [u32; 3], f64, f64)> = None;
    for tri in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| mesh.positions[i as usize].as_dvec3());
        if let Some((t, u, v)) = intersect(ray, a, b, c)
            && best.is_none_or(|(bt, ..)| t < bt)
        {
            best = Some((t, [tri[0], tri[1], tri[2]], u, v));
        }
    }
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
    fn a_singular_matrix_gives_no_ray() {
        assert!(Ray::through(DMat4::ZERO, DVec2::ZERO).is_none());
    }
}
