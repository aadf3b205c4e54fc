//! A square in z = 0 facing +Z: s along +X, t along −Y, so the mask's first
//! row lies at the far (+Y) edge and reads upright from the default camera.

use glam::{DVec2, DVec3};

use super::SurfacePoint;
use super::mesh::{Mesh, grid_uv};
use crate::scene::Plane;

/// The exact plane at `uv`.
pub(super) fn eval(plane: &Plane, uv: DVec2) -> SurfacePoint {
    let size = f64::from(plane.size);
    SurfacePoint {
        position: DVec3::new(size * (uv.x - 0.5), size * (0.5 - uv.y), 0.0),
        normal: DVec3::Z,
        tangent: DVec3::X,
    }
}

/// The (N + 1) × (N + 1) plane mesh.
pub(super) fn mesh(plane: &Plane, spare: Option<Mesh>) -> Mesh {
    let n = plane.segments;
    Mesh::grid(n, n, spare, |mesh| {
        for i in 0..=n {
            for j in 0..=n {
                let uv = DVec2::new(f64::from(i) / f64::from(n), f64::from(j) / f64::from(n));
                let p = eval(plane, uv);
                mesh.push(p.position.as_vec3(), p.normal.as_vec3(), p.tangent.as_vec3(), grid_uv(i, j, n, n));
            }
        }
    })
}
