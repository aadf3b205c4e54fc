//! The f64 reference of an imported model. A triangle mesh has no exact
//! surface behind it, so the reference shades the mesh itself: every sample
//! takes the triangle it sees and interpolates that triangle's vertex
//! positions, normals, tangents and texture coordinates in f64,
//! perspective-correct, as the GPU interpolates its varyings; the fragment
//! stage then runs in f64. Per-vertex (Gouraud) lighting lights both
//! materials at the vertices and interpolates the colours.

use glam::{DVec2, DVec3};
use rayon::prelude::*;

use super::normal_map::shade_with_maps;
use super::phong::{BlendedMaterial, Lights, fragment_color, phong};
use super::raster::{ClipVertex, SampleHit, rasterize};
use super::reference::{PixelSample, ReferenceImage, resolve};
use super::shadows::{ShadowRays, lit_stage};
use crate::budget::{self, BudgetError};
use crate::geometry::{self, Mesh, SurfacePoint};
use crate::mask::BlendLayers;
use crate::scene::{BACKGROUND, Lighting, Scene, SceneMatrices, ShadingMode};

/// The barycentric coordinates each corner of a triangle carries through the rasterizer.
const CORNERS: [DVec2; 3] = [DVec2::new(1.0, 0.0), DVec2::new(0.0, 1.0), DVec2::new(0.0, 0.0)];

/// Bytes [`render`] needs for `triangles` at `width × height` with `ss²` samples per pixel.
fn bytes(width: u32, height: u32, ss: u32, triangles: usize) -> u64 {
    let samples = budget::product(&[u64::from(width), u64::from(height), u64::from(ss), u64::from(ss)]);
    let per_sample = (std::mem::size_of::<Option<SampleHit>>() + std::mem::size_of::<DVec3>()) as u64;
    let corners = (triangles as u64 * 3).saturating_mul(std::mem::size_of::<ClipVertex>() as u64 + 4);
    samples.saturating_mul(per_sample).saturating_add(corners)
}

/// The reference image of `scene`, whose shape is an imported model.
pub(super) fn render(
    scene: &Scene,
    layers: &BlendLayers<'_>,
    width: u32,
    height: u32,
    ss: u32,
) -> Result<ReferenceImage, BudgetError> {
    let mesh = geometry::build(&scene.shape);
    let what = || format!("the f64 reference of a {}-triangle model at {width}×{height}", mesh.triangle_count());
    budget::check(what, bytes(width, height, ss, mesh.triangle_count()))?;
    let (sw, sh) = (width * ss, height * ss);
    let matrices = SceneMatrices::new(scene, f64::from(width) / f64::from(height));
    let hits = rasterize_triangles(&mesh, &matrices, (sw, sh), scene.camera.near());
    let lights = Lights::of(scene);
    let rays = ShadowRays::new(scene)?;
    let per_vertex = (scene.shading == ShadingMode::TwoMaterialPhong && scene.quality.lighting == Lighting::PerVertex)
        .then(|| vertex_colors(scene, &matrices, &lights, rays.as_ref(), &mesh));
    let background = BACKGROUND.as_dvec3();
    let shade = |hit: &SampleHit| {
        if let Some(colors) = &per_vertex {
            let (corners, weights) = (triangle(&mesh, hit.triangle), weights(hit));
            let (_, beta) = uv_and_beta(scene, layers, &mesh, &matrices, hit);
            let [c0, c1] = [0, 1].map(|k| interpolate(corners.map(|v| colors[v][k]), weights));
            return c0.lerp(c1, beta.clamp(0.0, 1.0));
        }
        let sample = sample_at(scene, layers, &mesh, &matrices, rays.as_ref(), hit);
        fragment_color(scene, &lights, &sample.dirs, sample.beta)
    };
    let samples: Vec<DVec3> = hits.par_iter().map(|h| h.as_ref().map_or(background, shade)).collect();
    Ok(resolve(&samples, width, height, ss))
}

/// What the model's reference sees at each pixel centre of a `width ×
/// height` view (only where `wanted` takes the pixel's index): the
/// interpolated attributes and texture coordinate, the shaded directions
/// and β, as [`render`] computes them per fragment.
pub(super) fn pixel_samples(
    scene: &Scene,
    layers: &BlendLayers<'_>,
    (width, height): (u32, u32),
    wanted: impl Fn(usize) -> bool + Sync,
) -> Result<Vec<Option<PixelSample>>, BudgetError> {
    let mesh = geometry::build(&scene.shape);
    let what = || format!("the f64 reference of a {}-triangle model at {width}×{height}", mesh.triangle_count());
    budget::check(what, bytes(width, height, 1, mesh.triangle_count()))?;
    let matrices = SceneMatrices::new(scene, f64::from(width) / f64::from(height));
    let hits = rasterize_triangles(&mesh, &matrices, (width, height), scene.camera.near());
    let rays = ShadowRays::new(scene)?;
    let sample = |hit: &SampleHit| sample_at(scene, layers, &mesh, &matrices, rays.as_ref(), hit);
    Ok(hits.par_iter().enumerate().map(|(i, hit)| hit.as_ref().filter(|_| wanted(i)).map(sample)).collect())
}

/// The barycentric weights of a hit's three corners.
fn weights(hit: &SampleHit) -> [f64; 3] {
    [hit.uv.x, hit.uv.y, 1.0 - hit.uv.x - hit.uv.y]
}

/// A hit's surface coordinate and β there.
fn uv_and_beta(
    scene: &Scene,
    layers: &BlendLayers<'_>,
    mesh: &Mesh,
    matrices: &SceneMatrices,
    hit: &SampleHit,
) -> (DVec2, f64) {
    let uv = interpolate(triangle(mesh, hit.triangle).map(|v| mesh.uvs[v].as_dvec2()), weights(hit));
    (uv, layers.beta(matrices.texcoord(uv), uv, scene.quality.mask_filter, scene.shape.periodic()))
}

/// What the reference shades at one hit: the triangle's attributes
/// interpolated (perspective-correct, as the rasterizer's weights are), β,
/// the handedness and the fragment stage's directions (normal map applied).
fn sample_at(
    scene: &Scene,
    layers: &BlendLayers<'_>,
    mesh: &Mesh,
    matrices: &SceneMatrices,
    rays: Option<&ShadowRays>,
    hit: &SampleHit,
) -> PixelSample {
    let (corners, weights) = (triangle(mesh, hit.triangle), weights(hit));
    let (uv, beta) = uv_and_beta(scene, layers, mesh, matrices, hit);
    let texcoord = matrices.texcoord(uv);
    let point = point_at(mesh, corners, weights);
    let handedness = interpolate(corners.map(|v| f64::from(mesh.handedness[v])), weights);
    let dirs = shade_with_maps(scene, lit_stage(matrices, rays, &point), texcoord, beta, handedness);
    PixelSample { uv, point, dirs, beta, handedness: if handedness < 0.0 { -1.0 } else { 1.0 } }
}

/// Every sample of a `size` grid rasterized against `mesh`'s triangles
/// (each hit's `uv` holds its barycentric weights on the first two corners).
fn rasterize_triangles(mesh: &Mesh, matrices: &SceneMatrices, size: (u32, u32), near: f64) -> Vec<Option<SampleHit>> {
    let corners: Vec<ClipVertex> = mesh
        .indices
        .iter()
        .enumerate()
        .map(|(c, &i)| ClipVertex { clip: matrices.clip(mesh.positions[i as usize].as_dvec3()), uv: CORNERS[c % 3] })
        .collect();
    let order: Vec<u32> = (0..corners.len() as u32).collect();
    rasterize(&corners, &order, size.0, size.1, near)
}

/// The vertex indices of triangle `t`.
fn triangle(mesh: &Mesh, t: u32) -> [usize; 3] {
    let base = t as usize * 3;
    [0, 1, 2].map(|k| mesh.indices[base + k] as usize)
}

/// `Σ weights[k] · values[k]`, for points, directions and texture coordinates alike.
fn interpolate<T>(values: [T; 3], weights: [f64; 3]) -> T
where
    T: std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T> + Copy,
{
    values[0] * weights[0] + values[1] * weights[1] + values[2] * weights[2]
}

/// The interpolated vertex attributes of a point in a triangle (the
/// vertex stage normalizes the normal and tangent, as the GPU's does).
fn point_at(mesh: &Mesh, corners: [usize; 3], weights: [f64; 3]) -> SurfacePoint {
    SurfacePoint {
        position: interpolate(corners.map(|v| mesh.positions[v].as_dvec3()), weights),
        normal: interpolate(corners.map(|v| mesh.normals[v].as_dvec3()), weights),
        tangent: interpolate(corners.map(|v| mesh.tangents[v].as_dvec3()), weights),
    }
}

/// Both materials lit at every vertex of `mesh` (the Gouraud path).
fn vertex_colors(
    scene: &Scene,
    matrices: &SceneMatrices,
    lights: &Lights,
    rays: Option<&ShadowRays>,
    mesh: &Mesh,
) -> Vec<[DVec3; 2]> {
    let materials: [BlendedMaterial; 2] = [(&scene.materials[0]).into(), (&scene.materials[1]).into()];
    (0..mesh.vertex_count())
        .map(|v| {
            let point = point_at(mesh, [v; 3], [1.0, 0.0, 0.0]);
            let dirs = lit_stage(matrices, rays, &point);
            materials.each_ref().map(|material| phong(material, lights, &dirs))
        })
        .collect()
}
