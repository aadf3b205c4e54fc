//! Curves, frames and the (N + 1) × (M + 1) grid meshes of the tube, sphere
//! and plane. Pure math: the same surface functions feed the GPU mesh and the
//! CPU reference.

mod curve;
mod frame;
mod mesh;
mod plane;
mod sphere;
mod tube;

pub use curve::ToroidalSpiral;
pub use frame::{Frame, any_perpendicular, frenet_frame};
pub use mesh::{Mesh, grid_indices};

use glam::{DVec2, DVec3};

use crate::scene::Shape;

/// The exact surface at one parameter point, in model space, f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// Position on the surface.
    pub position: DVec3,
    /// Unit outward normal.
    pub normal: DVec3,
    /// Unit tangent (the seed's `vertexTangent`), perpendicular to `normal`.
    pub tangent: DVec3,
}

/// Builds the mesh of `shape` at its own resolution.
pub fn build(shape: &Shape) -> Mesh {
    match shape {
        Shape::Tube(t) => tube::mesh(t),
        Shape::Sphere(s) => sphere::mesh(s),
        Shape::Plane(p) => plane::mesh(p),
    }
}

/// Evaluates the exact surface of `shape` at texcoord `uv` ∈ [0, 1]².
///
/// `uv` is the same `(i/N, j/M)` parameter the mesh vertices carry, so a point
/// interpolated on a mesh triangle maps back onto the true surface.
pub fn eval(shape: &Shape, uv: DVec2) -> SurfacePoint {
    match shape {
        Shape::Tube(t) => tube::eval(t, uv),
        Shape::Sphere(s) => sphere::eval(s, uv),
        Shape::Plane(p) => plane::eval(p, uv),
    }
}
