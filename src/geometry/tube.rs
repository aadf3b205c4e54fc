//! The seed's tube: a disc swept along the toroidal spiral with a moving
//! frame (the seed's Frenet frame, or a rotation-minimizing one).

use std::f64::consts::TAU;

use glam::DVec2;

use super::SurfacePoint;
use super::curve::ToroidalSpiral;
use super::mesh::{Mesh, grid_uv};
use super::rmf::CurveFrames;
use crate::scene::Tube;

/// The exact tube surface at `uv`: s along the curve, t around the disc.
pub(super) fn eval(tube: &Tube, frames: &CurveFrames, uv: DVec2) -> SurfacePoint {
    let curve = frames.curve();
    let t = ToroidalSpiral::parameter(uv.x);
    let frame = frames.at(t);
    let (sin_u, cos_u) = (TAU * uv.y).sin_cos();
    let normal = cos_u * frame.normal + sin_u * frame.binormal;
    SurfacePoint { position: curve.position(t) + f64::from(tube.radius) * normal, normal, tangent: frame.tangent }
}

/// The (N + 1) × (M + 1) tube mesh; the last row and column repeat the first
/// exactly (seam vertices are bit-identical), as the seed requires.
pub(super) fn mesh(tube: &Tube, spare: Option<Mesh>) -> Mesh {
    let (n, m) = (tube.segments_along, tube.segments_around);
    let frames = CurveFrames::new(tube);
    let curve = frames.curve();
    let radius = tube.radius;
    let around: Vec<(f32, f32)> = (0..=m)
        .map(|j| {
            let u = TAU * f64::from(j % m) / f64::from(m);
            let (s, c) = u.sin_cos();
            (c as f32, s as f32)
        })
        .collect();
    Mesh::grid(n, m, spare, |mesh| {
        for i in 0..=n {
            let t = TAU * f64::from(i % n) / f64::from(n);
            let frame = frames.at(t);
            let center = curve.position(t).as_vec3();
            let (frame_n, frame_b, tangent) =
                (frame.normal.as_vec3(), frame.binormal.as_vec3(), frame.tangent.as_vec3());
            for (j, &(cos_u, sin_u)) in around.iter().enumerate() {
                let normal = cos_u * frame_n + sin_u * frame_b;
                mesh.push(center + radius * normal, normal, tangent, grid_uv(i, j as u32, n, m));
            }
        }
    })
}
