//! The reference renderer: rasterizes the scene's parameter grid, then shades
//! every sample from the exact surface at its interpolated parameter, in f64.

use glam::{DVec2, DVec3};
use image::{Rgba, RgbaImage};
use rayon::prelude::*;

use super::gouraud::VertexColors;
use super::normal_map::shade_with_maps;
use super::phong::{Lights, fragment_color};
use super::raster::{ClipVertex, SampleHit, rasterize};
use super::shadows::{ShadowRays, lit_stage};
use crate::budget::{self, BudgetError};
use crate::geometry::{self, grid_indices};
use crate::mask::BlendLayers;
use crate::scene::{BACKGROUND, Lighting, Scene, SceneMatrices, ShadingMode};

/// How the reference samples the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReferenceOptions {
    /// Samples per pixel along each axis (1 = one sample at the pixel center).
    pub supersample: u32,
    /// Grid used to find which surface point a sample sees; `None` = the scene's own.
    /// Shading always uses the exact surface at the interpolated parameter.
    pub raster_grid: Option<(u32, u32)>,
}

impl Default for ReferenceOptions {
    fn default() -> Self {
        Self { supersample: 1, raster_grid: None }
    }
}

/// A linear, unclamped f64 image.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major colors, row 0 at the top.
    pub pixels: Vec<DVec3>,
}

impl ReferenceImage {
    /// Quantizes to 8 bits per channel the way a unorm render target does.
    pub fn to_rgba8(&self) -> RgbaImage {
        RgbaImage::from_fn(self.width, self.height, |x, y| {
            let c = self.pixels[(y * self.width + x) as usize];
            let q = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
            Rgba([q(c.x), q(c.y), q(c.z), 255])
        })
    }
}

/// Bytes [`render_reference`] allocates for an image of `width × height`
/// with `supersample²` samples per pixel on an `n × m` grid.
pub fn reference_bytes(width: u32, height: u32, supersample: u32, (n, m): (u32, u32)) -> u64 {
    let ss = u64::from(supersample.max(1));
    let samples = budget::product(&[u64::from(width), u64::from(height), ss, ss]);
    let per_sample = (std::mem::size_of::<Option<SampleHit>>() + std::mem::size_of::<DVec3>()) as u64;
    let grid = budget::product(&[u64::from(n) + 1, u64::from(m) + 1, std::mem::size_of::<ClipVertex>() as u64]);
    let indices = budget::product(&[u64::from(n), u64::from(m), 6 * 4]);
    samples.saturating_mul(per_sample) + budget::product(&[u64::from(width), u64::from(height), 24]) + grid + indices
}

/// Renders `scene` with `layers` (its pattern mask, and its paint layer if
/// any) to a `width × height` f64 image, after asking
/// the memory budget for its sample buffers. Two-material Phong with
/// per-vertex lighting (`quality.lighting`) is rendered as the GPU's Gouraud
/// path computes it, in f64 (see `gouraud`); everything else per sample on
/// the exact surface. An imported model has no exact surface: its triangles
/// are shaded with their attributes interpolated in f64 (`model_reference`).
pub fn render_reference<'a>(
    scene: &Scene,
    layers: impl Into<BlendLayers<'a>>,
    width: u32,
    height: u32,
    options: ReferenceOptions,
) -> Result<ReferenceImage, BudgetError> {
    let layers = layers.into();
    // A triangle mesh is its own surface: its triangles are shaded.
    if geometry::surface_of(&scene.shape).exact().is_none() {
        return super::model_reference::render(scene, &layers, width, height, options.supersample.max(1));
    }
    let ss = options.supersample.max(1);
    let (n, m) = options.raster_grid.unwrap_or_else(|| scene.shape.resolution());
    let what = || format!("the f64 reference at {width}×{height} with {} samples per pixel on a {n}×{m} grid", ss * ss);
    budget::check(what, reference_bytes(width, height, ss, (n, m)))?;
    let (sw, sh) = (width * ss, height * ss);
    let matrices = SceneMatrices::new(scene, f64::from(width) / f64::from(height));
    let vertices = grid_vertices(scene, &matrices, n, m);
    let hits = rasterize(&vertices, &grid_indices(n, m), sw, sh, scene.camera.near());
    let lights = Lights::of(scene);
    let background = BACKGROUND.as_dvec3();
    let surface = geometry::Surface::new(&scene.shape);
    let rays = ShadowRays::new(scene)?;
    let per_vertex = (scene.shading == ShadingMode::TwoMaterialPhong && scene.quality.lighting == Lighting::PerVertex)
        .then(|| VertexColors::new(scene, &matrices, &lights, rays.as_ref(), scene.shape.resolution()));
    let shade = |uv: DVec2| {
        let beta = layers.beta(matrices.texcoord(uv), uv, scene.quality.mask_filter, scene.shape.periodic());
        if let Some(colors) = &per_vertex {
            let [c0, c1] = colors.at(uv);
            return c0.lerp(c1, beta.clamp(0.0, 1.0));
        }
        let point = surface.eval(uv);
        let dirs = lit_stage(&matrices, rays.as_ref(), &point);
        let dirs = shade_with_maps(scene, dirs, matrices.texcoord(uv), beta, geometry::PARAMETRIC_HANDEDNESS);
        fragment_color(scene, &lights, &dirs, beta)
    };
    let samples: Vec<DVec3> = hits.par_iter().map(|h| h.map_or(background, |h| shade(h.uv))).collect();
    Ok(resolve(&samples, width, height, ss))
}

/// What the reference sees at one pixel's centre of a `width × height`
/// view: the surface parameter, the surface point (the exact surface's, or
/// an imported model's triangle interpolated as its reference shades it),
/// its shaded directions (shadows filled in), β and the tangent frame's
/// handedness. None where the pixel shows the background.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelSample {
    /// The surface parameter (s, t) the pixel sees.
    pub uv: DVec2,
    /// The surface there, model space.
    pub point: geometry::SurfacePoint,
    /// The tangent-space directions and each light's visibility.
    pub dirs: super::TangentSpaceDirs,
    /// β at the point.
    pub beta: f64,
    /// The sign that turns `normal × tangent` into the normal map's +Y
    /// (`geometry::PARAMETRIC_HANDEDNESS` on the tube, sphere and plane; a
    /// model's interpolated per vertex).
    pub handedness: f64,
}

/// The [`PixelSample`] at pixel `(x, y)` (row 0 at the top).
pub fn reference_pixel<'a>(
    scene: &Scene,
    layers: impl Into<BlendLayers<'a>>,
    (width, height): (u32, u32),
    (x, y): (u32, u32),
) -> Result<Option<PixelSample>, BudgetError> {
    if x >= width || y >= height {
        return Ok(None);
    }
    let at = (y * width + x) as usize;
    Ok(pixel_samples_where(scene, layers.into(), (width, height), |i| i == at)?.swap_remove(at))
}

/// The [`PixelSample`] of every pixel of a `width × height` view (row 0 at
/// the top), None where a pixel shows the background.
pub fn pixel_samples<'a>(
    scene: &Scene,
    layers: impl Into<BlendLayers<'a>>,
    size: (u32, u32),
) -> Result<Vec<Option<PixelSample>>, BudgetError> {
    pixel_samples_where(scene, layers.into(), size, |_| true)
}

/// [`pixel_samples`], evaluated only at the pixels `wanted` takes (by index).
fn pixel_samples_where(
    scene: &Scene,
    layers: BlendLayers<'_>,
    (width, height): (u32, u32),
    wanted: impl Fn(usize) -> bool + Sync,
) -> Result<Vec<Option<PixelSample>>, BudgetError> {
    if geometry::surface_of(&scene.shape).exact().is_none() {
        return super::model_reference::pixel_samples(scene, &layers, (width, height), wanted);
    }
    let (n, m) = scene.shape.resolution();
    budget::check(|| format!("the f64 reference at {width}×{height}"), reference_bytes(width, height, 1, (n, m)))?;
    let matrices = SceneMatrices::new(scene, f64::from(width) / f64::from(height));
    let vertices = grid_vertices(scene, &matrices, n, m);
    let hits = rasterize(&vertices, &grid_indices(n, m), width, height, scene.camera.near());
    let rays = ShadowRays::new(scene)?;
    let surface = geometry::Surface::new(&scene.shape);
    let sample = |hit: &SampleHit| {
        let point = surface.eval(hit.uv);
        let texcoord = matrices.texcoord(hit.uv);
        let beta = layers.beta(texcoord, hit.uv, scene.quality.mask_filter, scene.shape.periodic());
        let dirs = lit_stage(&matrices, rays.as_ref(), &point);
        let dirs = shade_with_maps(scene, dirs, texcoord, beta, geometry::PARAMETRIC_HANDEDNESS);
        PixelSample { uv: hit.uv, point, dirs, beta, handedness: geometry::PARAMETRIC_HANDEDNESS }
    };
    Ok(hits.par_iter().enumerate().map(|(i, hit)| hit.as_ref().filter(|_| wanted(i)).map(sample)).collect())
}

/// The `width × height` image whose pixels average their `ss × ss` samples.
pub(super) fn resolve(samples: &[DVec3], width: u32, height: u32, ss: u32) -> ReferenceImage {
    let sw = width * ss;
    let pixels = (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .map(|(x, y)| {
            let mut sum = DVec3::ZERO;
            for sy in 0..ss {
                let row = (y * ss + sy) as usize * sw as usize;
                for sx in 0..ss {
                    sum += samples[row + (x * ss + sx) as usize];
                }
            }
            sum / f64::from(ss * ss)
        })
        .collect();
    ReferenceImage { width, height, pixels }
}

/// Clip-space corners of the (N + 1) × (M + 1) parameter grid on the exact surface.
fn grid_vertices(scene: &Scene, matrices: &SceneMatrices, n: u32, m: u32) -> Vec<ClipVertex> {
    let surface = geometry::Surface::new(&scene.shape.clone().with_resolution(n, m));
    (0..=n)
        .flat_map(|i| (0..=m).map(move |j| DVec2::new(f64::from(i) / f64::from(n), f64::from(j) / f64::from(m))))
        .map(|uv| ClipVertex { clip: matrices.clip(surface.eval(uv).position), uv })
        .collect()
}
