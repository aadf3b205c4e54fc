//! Clipping a mesh to the view volume in f64, for triangles so large next to
//! the eye's distance that the GPU's f32 clipper loses them.
//!
//! A plane of size 10⁵ in 3 segments seen from 0.001 above has triangles
//! whose clip-space x is ~10⁷ times their w: `w ± x` in f32 cannot resolve w,
//! so the rasterizer's clipper (and its guard band) drops or distorts them.
//! Clipped here in f64 against the near plane and a guard band slightly
//! wider than the view, every vertex the GPU sees has |x|, |y| ≤ 1.25 w, and
//! all attributes are interpolated exactly (clip coordinates are linear in
//! model space, so a clip-space edge parameter is the model-space one).

use glam::{DMat4, DVec2, DVec3, DVec4};

use super::Mesh;
use crate::scene::{Scene, Shape};

/// Half-width of the clip volume in units of w (1 = the view's edge).
const GUARD: f64 = 1.25;
/// Triangle edge over eye distance above which the GPU's clipper is not trusted.
const MAX_EDGE_OVER_DISTANCE: f64 = 1.0e3;

#[derive(Clone, Copy)]
struct Vertex {
    clip: DVec4,
    position: DVec3,
    normal: DVec3,
    tangent: DVec3,
    handedness: f64,
    uv: DVec2,
}

impl Vertex {
    fn lerp(&self, other: &Self, t: f64) -> Self {
        Self {
            clip: self.clip.lerp(other.clip, t),
            position: self.position.lerp(other.position, t),
            normal: self.normal.lerp(other.normal, t),
            tangent: self.tangent.lerp(other.tangent, t),
            handedness: self.handedness + (other.handedness - self.handedness) * t,
            uv: self.uv.lerp(other.uv, t),
        }
    }
}

/// Signed distances to the five clip planes (inside: ≥ 0).
fn distances(c: DVec4, near: f64) -> [f64; 5] {
    [c.w - near, GUARD * c.w - c.x, GUARD * c.w + c.x, GUARD * c.w - c.y, GUARD * c.w + c.y]
}

/// Whether `scene`'s surface has triangles too large for the GPU's clipper
/// at this camera: the plane's cell edge against the eye's height above it.
/// (The tube and sphere close around their own size, so their cells stay
/// comparable to any eye distance that sees them whole.)
pub fn needs_view_clip(scene: &Scene) -> bool {
    let Shape::Plane(plane) = scene.shape else { return false };
    let scale = scene.model_scale.as_dvec3();
    let cell = f64::from(plane.size) / f64::from(plane.segments.max(1)) * scale.x.abs().max(scale.y.abs());
    let height = scene.camera.eye().z.abs();
    cell > MAX_EDGE_OVER_DISTANCE * height
}

/// `mesh` clipped to the view of `clip_from_model` (near plane at w = `near`,
/// the sides at a guard band of 1.25× the view): a triangle list without
/// shared vertices, holding exactly the visible part of every triangle.
pub fn clip_to_view(mesh: &Mesh, clip_from_model: &DMat4, near: f64) -> Mesh {
    let vertex = |i: u32| {
        let i = i as usize;
        let position = mesh.positions[i].as_dvec3();
        Vertex {
            clip: *clip_from_model * position.extend(1.0),
            position,
            normal: mesh.normals[i].as_dvec3(),
            tangent: mesh.tangents[i].as_dvec3(),
            handedness: f64::from(mesh.handedness[i]),
            uv: mesh.uvs[i].as_dvec2(),
        }
    };
    let mut out = Mesh { resolution: mesh.resolution, ..Mesh::default() };
    for tri in mesh.indices.chunks_exact(3) {
        let corners = [vertex(tri[0]), vertex(tri[1]), vertex(tri[2])];
        let d = corners.map(|v| distances(v.clip, near));
        if (0..5).any(|p| d.iter().all(|d| d[p] < 0.0)) {
            continue; // wholly outside one plane
        }
        let polygon = clip_polygon(corners.to_vec(), near);
        for k in 1..polygon.len().saturating_sub(1) {
            for v in [polygon[0], polygon[k], polygon[k + 1]] {
                push(&mut out, &v);
            }
        }
    }
    out
}

/// Sutherland–Hodgman against each of the five planes in turn.
fn clip_polygon(mut polygon: Vec<Vertex>, near: f64) -> Vec<Vertex> {
    for plane in 0..5 {
        let mut next = Vec::with_capacity(polygon.len() + 1);
        for (k, a) in polygon.iter().enumerate() {
            let b = &polygon[(k + 1) % polygon.len()];
            let (da, db) = (distances(a.clip, near)[plane], distances(b.clip, near)[plane]);
            if da >= 0.0 {
                next.push(*a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                next.push(a.lerp(b, da / (da - db)));
            }
        }
        polygon = next;
        if polygon.is_empty() {
            break;
        }
    }
    polygon
}

fn push(mesh: &mut Mesh, v: &Vertex) {
    let unit = |d: DVec3| d.normalize_or_zero().as_vec3();
    mesh.indices.push(mesh.positions.len() as u32);
    mesh.positions.push(v.position.as_vec3());
    mesh.normals.push(unit(v.normal));
    mesh.tangents.push(unit(v.tangent));
    mesh.handedness.push(if v.handedness < 0.0 { -1.0 } else { 1.0 });
    mesh.uvs.push(v.uv.as_vec2());
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Plane, SceneMatrices};

    fn giant_plane(height: f64) -> Scene {
        let mut scene = Scene { shape: Shape::Plane(Plane { size: 1.0e5, segments: 3 }), ..Scene::default() };
        scene.camera.pitch_deg = 89.0;
        scene.camera.distance = (height / 89f64.to_radians().sin()) as f32;
        scene
    }

    #[test]
    fn every_clipped_vertex_is_inside_the_guard_band() {
        let scene = giant_plane(0.001);
        assert!(needs_view_clip(&scene));
        assert!(!needs_view_clip(&Scene { shape: Shape::Plane(Plane::default()), ..Scene::default() }));
        let matrices = SceneMatrices::new(&scene, 4.0 / 3.0);
        let mesh = super::super::build(&scene.shape);
        let clipped = clip_to_view(&mesh, &matrices.model_view_projection, scene.camera.near());
        assert!(!clipped.indices.is_empty(), "the plane under the eye is kept");
        for p in &clipped.positions {
            let c = matrices.clip(p.as_dvec3());
            assert!(c.w > 0.0 && c.x.abs() <= 1.26 * c.w && c.y.abs() <= 1.26 * c.w, "{c}");
        }
        let unit = glam::Vec3::Z;
        assert!(clipped.normals.iter().all(|n| (*n - unit).length() < 1e-6));
    }
}
