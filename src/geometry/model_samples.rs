//! The sample models phongmix ships (written by `examples/make_models.rs`)
//! and the tests import: a rounded box with texture coordinates per face,
//! and a (2, 3) torus knot, the seed's tube with coprime windings; and two
//! hostile ones for the import's work bounds (a one-vertex fan, a face bomb).

use glam::{Vec2, Vec3};

use crate::geometry;
use crate::model::{ImportReport, ModelData};
use crate::scene::{Shape, Tube};

/// A box of edge `size` with edges rounded at `radius`, `segments` quads
/// along each face edge; each face maps its own cell of a 3 × 2 atlas.
pub fn rounded_box(size: f32, radius: f32, segments: u32) -> ModelData {
    let half = size / 2.0;
    let inner = (half - radius).max(0.0);
    let mut data = empty("rounded-box");
    let (positions, normals, uvs) = (&mut Vec::new(), &mut Vec::new(), &mut Vec::new());
    let axes = [(Vec3::X, Vec3::Y, Vec3::Z), (Vec3::NEG_X, Vec3::NEG_Y, Vec3::Z), (Vec3::Y, Vec3::NEG_X, Vec3::Z)];
    let faces = axes.into_iter().chain([
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::X, Vec3::NEG_Y),
    ]);
    for (face, (normal, u_axis, v_axis)) in faces.enumerate() {
        let base = positions.len() as u32;
        for i in 0..=segments {
            for j in 0..=segments {
                let (s, t) = (i as f32 / segments as f32, j as f32 / segments as f32);
                let on_cube = (normal + u_axis * (2.0 * s - 1.0) + v_axis * (2.0 * t - 1.0)) * half;
                let core = on_cube.clamp(Vec3::splat(-inner), Vec3::splat(inner));
                let out = (on_cube - core).normalize_or(normal);
                positions.push(core + out * radius);
                normals.push(out);
                let cell = Vec2::new((face % 3) as f32, (face / 3) as f32);
                uvs.push((cell + Vec2::new(s, t) * 0.96 + 0.02) / Vec2::new(3.0, 2.0));
            }
        }
        for i in 0..segments {
            for j in 0..segments {
                let v = base + i * (segments + 1) + j;
                let right = v + segments + 1;
                data.indices.extend_from_slice(&[v, right, v + 1, v + 1, right, right + 1]);
            }
        }
    }
    data.positions = std::mem::take(positions);
    data.normals = Some(std::mem::take(normals));
    data.uvs = Some(std::mem::take(uvs));
    data
}

/// A (2, 3) torus knot: the seed's tube with p = 2, q = 3, built by the
/// same code as the parametric tube, with its normals, tangents and uvs.
pub fn torus_knot(segments_along: u32, segments_around: u32) -> ModelData {
    let tube = Tube { p: 2, q: 3, a: 0.8, b: 0.35, radius: 0.16, segments_along, segments_around, ..Tube::default() };
    let mesh = geometry::build(&Shape::Tube(tube));
    ModelData {
        name: "torus-knot".to_owned(),
        positions: mesh.positions,
        normals: Some(mesh.normals),
        tangents: Some(mesh.tangents.iter().zip(&mesh.handedness).map(|(t, h)| t.extend(*h)).collect()),
        uvs: Some(mesh.uvs),
        indices: mesh.indices,
        report: ImportReport::default(),
    }
}

/// A hostile model: one hub vertex shared by `triangles` thin triangles
/// (a fan around a disc, with texture coordinates from the disc): the
/// topology that makes MikkTSpace's per-vertex sub-grouping quadratic.
pub fn one_vertex_fan(triangles: u32) -> ModelData {
    let mut data = empty("one-vertex-fan");
    let rim = |k: u32| {
        let angle = std::f32::consts::TAU * k as f32 / triangles as f32;
        Vec2::new(angle.cos(), angle.sin())
    };
    let mut uvs = vec![Vec2::splat(0.5)];
    data.positions.push(Vec3::ZERO);
    for k in 0..=triangles {
        let p = rim(k);
        data.positions.push(Vec3::new(p.x, p.y, 0.0));
        uvs.push(p * 0.5 + 0.5);
    }
    data.indices = (0..triangles).flat_map(|k| [0, k + 1, k + 2]).collect();
    data.uvs = Some(uvs);
    data
}

/// A hostile OBJ text: three vertices and the same face `faces` times.
pub fn face_bomb_obj(faces: u32) -> String {
    let mut text = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    for _ in 0..faces {
        text.push_str("f 1 2 3\n");
    }
    text
}

fn empty(name: &str) -> ModelData {
    ModelData {
        name: name.to_owned(),
        positions: Vec::new(),
        normals: None,
        tangents: None,
        uvs: None,
        indices: Vec::new(),
        report: ImportReport::default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rounded_box_spans_its_size_on_every_axis_around_the_origin() {
        let model = rounded_box(1.6, 0.25, 8);
        let (lo, hi) = model.bounds();
        assert!((lo + Vec3::splat(0.8)).abs().max_element() < 1e-6, "{lo}");
        assert!((hi - Vec3::splat(0.8)).abs().max_element() < 1e-6, "{hi}");
        // Every vertex is on the surface: the radius from the inner box, along its normal.
        let normals = model.normals.as_ref().expect("the sample has normals");
        for (p, n) in model.positions.iter().zip(normals) {
            let core = p.clamp(Vec3::splat(-0.55), Vec3::splat(0.55));
            assert!(((*p - core).length() - 0.25).abs() < 1e-5 && (*p - core).normalize().dot(*n) > 0.9999, "{p}");
        }
    }
}
