//! Ambient occlusion of a surface by itself, per paint-layer texel, for
//! the occlusion generator: the share of a cosine-weighted hemisphere of
//! rays from the surface point that leave without meeting the surface
//! within a reach (the tube's coils occlude each other). Rays are cast on
//! a grid of at most [`MAX_POINTS`] texels on every core, against a BVH of
//! the drawn mesh, and the result is bilinearly spread to every texel
//! (occlusion varies slowly).

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use super::{Ray, TriangleBvh};
use crate::mask::{Generator, SurfaceAtlas, surface_field};
use crate::scene::Shape;

/// Most surface points rays are cast from.
pub const MAX_POINTS: usize = 90_000;
/// Rays per point.
const RAYS: usize = 16;

/// The occlusion field (1 = open, 0 = enclosed) of `shape` at the texels of `atlas`.
pub fn occlusion_field(shape: &Shape, atlas: &SurfaceAtlas, reach: f32) -> Vec<f32> {
    let surface = super::surface_of(shape);
    mesh_occlusion(&surface.shared_mesh(None), surface.exact().as_ref(), atlas, reach)
}

/// [`occlusion_field`] of `mesh` (normals from `exact` where the surface
/// has one, else from the atlas turned to the side the mesh's normals face).
fn mesh_occlusion(mesh: &super::Mesh, exact: Option<&super::Surface>, atlas: &SurfaceAtlas, reach: f32) -> Vec<f32> {
    let (w, h) = atlas.size();
    let (w, h) = (w as usize, h as usize);
    let stride = ((w * h) as f64 / MAX_POINTS as f64).sqrt().ceil().max(1.0) as usize;
    let (cw, ch) = (w.div_ceil(stride), h.div_ceil(stride));
    let bvh = TriangleBvh::new(mesh);
    let near = f64::from(atlas.texel_size()) * 2.0;
    let point = |cx: usize, cy: usize| -> f32 {
        let (x, y) = ((cx * stride).min(w - 1), (cy * stride).min(h - 1));
        let k = y * w + x;
        if !atlas.covers(k) {
            return 1.0;
        }
        let p = atlas.position(k).as_dvec3();
        let uv = crate::mask::texel_uv((x, y), (w, h));
        let open = |n: DVec3| open_share(&bvh, mesh, p, n, f64::from(reach), (x * 7919 + y * 104_729) as u32);
        match exact {
            Some(surface) => open(surface.eval(uv).normal),
            // A mesh's texel normal from its neighbours, turned the way the
            // mesh's own normals face there (the more open side where no
            // triangle answers: a texel grown past an island's edge).
            None => texel_normal(atlas, (x, y)).map_or(1.0, |n| match facing(&bvh, mesh, p, n, near) {
                Some(n) => open(n),
                None => open(n).max(open(-n)),
            }),
        }
    };
    let mut coarse = vec![1.0f32; cw * ch];
    coarse.par_chunks_mut(cw.max(1)).enumerate().for_each(|(cy, row)| {
        for (cx, v) in row.iter_mut().enumerate() {
            *v = point(cx, cy);
        }
    });
    spread(&coarse, (cw, ch), stride, (w, h))
}

/// The raw field of `generator` on `shape` at the texels of `atlas`: the
/// surface's own fields (`mask::surface_field`), occlusion from rays here.
pub fn generator_field(shape: &Shape, atlas: &SurfaceAtlas, generator: &Generator) -> Vec<f32> {
    match *generator {
        Generator::Occlusion { reach } => occlusion_field(shape, atlas, reach),
        _ => surface_field(atlas, generator).unwrap_or_default(),
    }
}

/// The share of `RAYS` cosine-weighted rays about `normal` from `p` that
/// meet nothing within `reach` (a fixed stratified set, turned per point by `spin`).
fn open_share(bvh: &TriangleBvh, mesh: &super::Mesh, p: DVec3, normal: DVec3, reach: f64, spin: u32) -> f32 {
    let Some(n) = normal.try_normalize() else { return 1.0 };
    let t = super::any_perpendicular(n);
    let b = n.cross(t);
    let turn = f64::from(spin % 1024) / 1024.0 * std::f64::consts::TAU;
    let lift = reach * 1e-3;
    let open = (0..RAYS)
        .filter(|&k| {
            // Stratified: 4 rings × 4 sectors, cosine-weighted (r = √ξ).
            let (ring, sector) = (k / 4, k % 4);
            let r = ((ring as f64 + 0.5) / 4.0).sqrt();
            let phi = turn + (sector as f64 + 0.5 * (ring % 2) as f64) / 4.0 * std::f64::consts::TAU;
            let d = t * (r * phi.cos()) + b * (r * phi.sin()) + n * (1.0 - r * r).max(0.0).sqrt();
            let ray = Ray { origin: p + n * lift, direction: d };
            !bvh.occluded(mesh, &ray, lift, reach)
        })
        .count();
    open as f32 / RAYS as f32
}

/// `n` turned to the side the mesh's normals face at `p`: the triangle a
/// short ray back along `n` meets within `near` of `p` says which; None
/// where none does or its normals lie in the surface.
fn facing(bvh: &TriangleBvh, mesh: &super::Mesh, p: DVec3, n: DVec3, near: f64) -> Option<DVec3> {
    let ray = Ray { origin: p + n * near, direction: -n };
    let (t, corners, u, v) = bvh.nearest(mesh, &ray)?;
    if t > 2.0 * near {
        return None;
    }
    let normal = |i: u32| mesh.normals.get(i as usize).map_or(DVec3::ZERO, |n| n.as_dvec3());
    let [a, b, c] = corners.map(normal);
    let side = (a * (1.0 - u - v) + b * u + c * v).dot(n);
    (side.abs() > 1e-9).then(|| if side < 0.0 { -n } else { n })
}

/// The surface normal at texel `(x, y)` from its neighbours' positions.
fn texel_normal(atlas: &SurfaceAtlas, (x, y): (usize, usize)) -> Option<DVec3> {
    let (w, h) = atlas.size();
    let at = |x: i64, y: i64| -> Option<Vec3> {
        let (x, y) = (x.clamp(0, i64::from(w) - 1) as usize, y.clamp(0, i64::from(h) - 1) as usize);
        let k = y * w as usize + x;
        atlas.covers(k).then(|| atlas.position(k))
    };
    let (x, y) = (x as i64, y as i64);
    let du = at(x + 1, y).or(at(x, y))? - at(x - 1, y).or(at(x, y))?;
    let dv = at(x, y + 1).or(at(x, y))? - at(x, y - 1).or(at(x, y))?;
    du.cross(dv).try_normalize().map(|n| n.as_dvec3())
}

/// The coarse grid (every `stride`-th texel) spread bilinearly to `(w, h)` texels.
fn spread(coarse: &[f32], (cw, ch): (usize, usize), stride: usize, (w, h): (usize, usize)) -> Vec<f32> {
    let at = |x: usize, y: usize| coarse[y.min(ch - 1) * cw + x.min(cw - 1)];
    (0..w * h)
        .map(|k| {
            let (x, y) = ((k % w) as f32 / stride as f32, (k / w) as f32 / stride as f32);
            let (x0, y0) = (x.floor() as usize, y.floor() as usize);
            let (fx, fy) = (x - x0 as f32, y - y0 as f32);
            let top = at(x0, y0) * (1.0 - fx) + at(x0 + 1, y0) * fx;
            let bottom = at(x0, y0 + 1) * (1.0 - fx) + at(x0 + 1, y0 + 1) * fx;
            top * (1.0 - fy) + bottom * fy
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{ShapeKind, Sphere};

    #[test]
    fn the_tubes_coils_occlude_each_other_and_a_sphere_is_open() {
        let tube = Shape::default_of(ShapeKind::Tube);
        let atlas = crate::geometry::surface_atlas_sized(&tube, (1024, 48)).expect("within the memory budget");
        let field = occlusion_field(&tube, &atlas, 1.0);
        assert!(field.iter().all(|v| (0.0..=1.0).contains(v)), "a share of rays");
        let enclosed = field.iter().filter(|v| **v < 0.6).count();
        assert!(enclosed > field.len() / 200, "coils hide each other: {enclosed} of {} texels", field.len());
        assert!(field.iter().any(|v| *v > 0.95), "and the outside sees the sky");
        let sphere = Shape::Sphere(Sphere::default());
        let atlas = crate::geometry::surface_atlas_sized(&sphere, (128, 64)).expect("within the memory budget");
        let field = occlusion_field(&sphere, &atlas, 1.0);
        let least = field.iter().copied().fold(1.0, f32::min);
        assert!(least > 0.9, "a convex surface occludes nothing (least {least})");
    }

    /// A unit box without its lid (z = 1), its normals facing in, each of
    /// its five faces in its own cell of the texture square; the bottom's
    /// texels are the first cell's.
    fn open_box() -> crate::geometry::Mesh {
        let mut mesh = crate::geometry::Mesh::default();
        let faces: [(Vec3, Vec3, Vec3); 5] = [
            (Vec3::ZERO, Vec3::X, Vec3::Y),
            (Vec3::ZERO, Vec3::X, Vec3::Z),
            (Vec3::Y, Vec3::X, Vec3::Z),
            (Vec3::ZERO, Vec3::Y, Vec3::Z),
            (Vec3::X, Vec3::Y, Vec3::Z),
        ];
        for (cell, (origin, u, v)) in faces.into_iter().enumerate() {
            let inward = (Vec3::splat(0.5) - (origin + (u + v) * 0.5)).normalize();
            let cell = glam::Vec2::new((cell % 3) as f32, (cell / 3) as f32) / 3.0;
            let base = mesh.positions.len() as u32;
            for (a, b) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
                let uv = cell + glam::Vec2::new(0.02 + a * 0.29, 0.02 + b * 0.29);
                mesh.push(origin + u * a + v * b, inward, u, uv);
            }
            mesh.indices.extend([0, 1, 2, 2, 1, 3].map(|i| base + i));
        }
        mesh
    }

    #[test]
    fn a_models_occlusion_faces_the_way_its_normals_do() {
        let mesh = open_box();
        let (atlas, _) = crate::geometry::model_atlas(&mesh, 96, 96).expect("within the memory budget");
        let field = mesh_occlusion(&mesh, None, &atlas, 4.0);
        let bottom: Vec<f32> =
            (0..96 * 96).filter(|k| atlas.covers(*k) && (k % 96) < 32 && k / 96 < 32).map(|k| field[k]).collect();
        assert!(bottom.len() > 400, "the bottom has texels ({})", bottom.len());
        let mean = bottom.iter().sum::<f32>() / bottom.len() as f32;
        // Facing in (up, toward the open lid) the walls hide much of the sky;
        // facing out (down) it would be wholly open.
        assert!(mean < 0.8, "the inside of the box is occluded (mean {mean})");
        assert!(mean > 0.2, "and sees the sky through the lid (mean {mean})");
    }
}
