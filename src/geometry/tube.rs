//! The seed's tube: a disc swept along the toroidal spiral with a moving
//! frame (the seed's Frenet frame, or a rotation-minimizing one).

use std::f64::consts::TAU;

use glam::{DVec2, Vec2};

use super::SurfacePoint;
use super::curve::ToroidalSpiral;
use super::mesh::{Mesh, grid_uv};
use super::rmf::CurveFrames;
use crate::scene::Tube;

/// The exact tube surface at `uv`: s along the curve, t around the disc.
pub(super) fn eval(tube: &Tube, frames: &CurveFrames, uv: DVec2) -> SurfacePoint {
    let t = ToroidalSpiral::parameter(uv.x);
    let (frame, center) = frames.ring(t);
    let (sin_u, cos_u) = (TAU * uv.y).sin_cos();
    let normal = cos_u * frame.normal + sin_u * frame.binormal;
    SurfacePoint { position: center + f64::from(tube.radius) * normal, normal, tangent: frame.tangent }
}

/// The (N + 1) × (M + 1) tube mesh; the last row and column repeat the first
/// exactly (seam vertices are bit-identical), as the seed requires.
pub(super) fn mesh(tube: &Tube, spare: Option<Mesh>) -> Mesh {
    let (n, m) = (tube.segments_along, tube.segments_around);
    let frames = CurveFrames::shared(tube);
    let radius = tube.radius;
    let around: Vec<(f32, f32)> = (0..=m)
        .map(|j| {
            let u = TAU * f64::from(j % m) / f64::from(m);
            let (s, c) = u.sin_cos();
            (c as f32, s as f32)
        })
        .collect();
    let v_of_column: Vec<f32> = (0..=m).map(|j| grid_uv(0, j, n, m).y).collect();
    Mesh::grid(n, m, spare, |mesh| {
        // Ring n is ring 0 again (t = 2π ≡ 0): the seam is bit-identical.
        let rings = frames.rings(n);
        let first = frames.rings(1).next();
        for (i, (frame, center)) in (0..=n).zip(rings.chain(first)) {
            let center = center.as_vec3();
            let (frame_n, frame_b, tangent) =
                (frame.normal.as_vec3(), frame.binormal.as_vec3(), frame.tangent.as_vec3());
            // One stream at a time over the ring (each `extend` sizes once
            // and the loop vectorizes; per-vertex pushes check capacity four
            // times a vertex).
            let first = mesh.normals.len();
            mesh.normals.extend(around.iter().map(|&(cos_u, sin_u)| cos_u * frame_n + sin_u * frame_b));
            mesh.positions.extend(mesh.normals[first..].iter().map(|&normal| center + radius * normal));
            mesh.tangents.extend(std::iter::repeat_n(tangent, around.len()));
            let u = grid_uv(i, 0, n, m).x;
            mesh.uvs.extend(v_of_column.iter().map(|&v| Vec2::new(u, v)));
        }
    })
}
