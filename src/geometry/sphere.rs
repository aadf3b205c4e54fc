//! A latitude/longitude sphere: s = longitude φ / 2π, t = polar angle θ / π from the north
//! pole, so the mask's first row is at the top and reads upright.

use std::f64::consts::{PI, TAU};

use glam::{DVec2, DVec3};

use super::SurfacePoint;
use super::mesh::{Mesh, grid_uv};
use crate::scene::Sphere;

/// The exact sphere at `uv`.
///
/// The tangent is ∂P/∂φ normalized, `(−sin φ, cos φ, 0)`. ∂P/∂φ itself
/// vanishes at the poles; its direction has this limit along each meridian,
/// so pole vertices keep a finite unit tangent.
pub(super) fn eval(sphere: &Sphere, uv: DVec2) -> SurfacePoint {
    let (sin_phi, cos_phi) = (TAU * uv.x).sin_cos();
    let (sin_theta, cos_theta) = (PI * uv.y).sin_cos();
    let normal = DVec3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta);
    SurfacePoint { position: f64::from(sphere.radius) * normal, normal, tangent: DVec3::new(-sin_phi, cos_phi, 0.0) }
}

/// The (N + 1) × (M + 1) sphere mesh; the seam column repeats the first exactly.
pub(super) fn mesh(sphere: &Sphere, spare: Option<Mesh>) -> Mesh {
    let (n, m) = (sphere.segments_around, sphere.segments_pole_to_pole);
    Mesh::grid(n, m, spare, |mesh| {
        for i in 0..=n {
            for j in 0..=m {
                let p = eval(sphere, DVec2::new(f64::from(i % n) / f64::from(n), f64::from(j) / f64::from(m)));
                mesh.push(p.position.as_vec3(), p.normal.as_vec3(), p.tangent.as_vec3(), grid_uv(i, j, n, m));
            }
        }
    })
}
