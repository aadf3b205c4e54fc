//! The quality ladder: named quality settings of a scene, each rendered on
//! the GPU, compared with the f64 reference (FLIP and RMSE), timed, and for
//! tessellation levels given the mesh's analytic geometric error.

use serde::{Deserialize, Serialize};

pub(crate) use super::timing::time_level;
use super::{geometric, image_error};
use crate::geometry;
use crate::gpu::{GpuError, OffscreenRenderer};
use crate::mask::BlendLayers;
use crate::scene::{Lighting, MaskFilter, Precision, Quality, Scene, ShadowFilter, Shadows, Shape};
use crate::shading::{ReferenceOptions, render_reference};

/// Frames timed per level, after warm-up.
pub const TIMED_FRAMES: usize = 20;
/// Frames drawn before timing.
pub const WARM_UP_FRAMES: usize = 3;
/// Samples per pixel side of the reference.
pub const REFERENCE_SUPERSAMPLE: u32 = 4;
/// Samples per pixel side of the finer reference its own error is measured against.
pub const FLOOR_SUPERSAMPLE: u32 = 8;

/// Which quality dimension a level varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Dimension {
    /// Per-vertex or per-fragment lighting.
    Shading,
    /// Mesh resolution N × M.
    Tessellation,
    /// Mask filter.
    Filtering,
    /// Multisampling.
    Msaa,
    /// f32 or f16 fragment lighting.
    Precision,
    /// Shadow maps off, or their size and filter.
    Shadows,
    /// Shading samples per pixel: the frame drawn at k× the size each way
    /// and averaged down (every sample shaded, as the reference samples).
    Supersampling,
    /// Several settings at once (the quality search's configurations).
    Combined,
}

/// One rung: the scene's quality and (optionally) resolution to use.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Level {
    /// Name, e.g. `tessellation 600×32`.
    pub name: String,
    /// The dimension it varies from the base scene.
    pub dimension: Dimension,
    /// The quality setting.
    pub quality: Quality,
    /// Grid resolution `(N, M)`, None: the scene's own.
    pub resolution: Option<(u32, u32)>,
    /// Shading samples per pixel along each axis (1: one, the editor's frame).
    #[serde(default = "one_sample", skip_serializing_if = "is_one_sample")]
    pub supersample: u32,
}

fn one_sample() -> u32 {
    1
}

fn is_one_sample(k: &u32) -> bool {
    *k == 1
}

impl Level {
    /// A whole configuration (several settings at once), named by its settings.
    pub fn combined(quality: Quality, resolution: Option<(u32, u32)>) -> Self {
        let mut parts = vec![match quality.lighting {
            Lighting::PerFragment => "per fragment".to_owned(),
            Lighting::PerVertex => "per vertex".to_owned(),
            Lighting::PerFragmentFrame => "frame per fragment".to_owned(),
        }];
        if let Some((n, m)) = resolution {
            parts.push(format!("{n}×{m}"));
        }
        parts.push(quality.mask_filter.label().to_owned());
        parts.push(format!("MSAA {}×", quality.msaa));
        if quality.lighting.per_fragment() {
            parts.push(if quality.precision == Precision::F16 { "f16" } else { "f32" }.to_owned());
        }
        if quality.shadows != Shadows::default() {
            parts.push(shadows_label(quality.shadows));
        }
        Self { name: parts.join(" · "), dimension: Dimension::Combined, quality, resolution, supersample: 1 }
    }

    /// The most accurate configuration the GPU draws: every pixel shaded
    /// at [`REFERENCE_SUPERSAMPLE`]² samples (the reference's own), the
    /// finest mesh, the tangent frame per fragment, f32 lighting, the mask's bilinear reconstruction at
    /// each sample (what the reference samples), the largest PCF shadow map
    /// where shadows fall.
    pub fn best(scene: &Scene) -> Self {
        let shadows = *shadow_levels(scene).last().unwrap_or(&scene.quality.shadows);
        let quality = Quality {
            lighting: Lighting::PerFragmentFrame,
            mask_filter: MaskFilter::Bilinear,
            msaa: 1,
            precision: Precision::F32,
            shadows,
            ..scene.quality
        };
        let resolution = resolutions(&scene.shape).last().copied();
        let k = REFERENCE_SUPERSAMPLE;
        let name = format!("best: {k}×{k} samples · finest mesh · frame per fragment · f32");
        Self { name, dimension: Dimension::Combined, quality, resolution, supersample: k }
    }

    /// The size a frame of this level is drawn (and timed) at for an image of `size`.
    pub fn timed_size(&self, size: (u32, u32)) -> (u32, u32) {
        let k = self.supersample.max(1);
        (size.0 * k, size.1 * k)
    }

    /// Whether `other` draws the very same frames (the same scene quality,
    /// mesh and samples), whatever its name: measured once.
    pub fn draws_as(&self, other: &Level, scene: &Scene) -> bool {
        let a = self.apply(scene);
        let b = other.apply(scene);
        self.supersample == other.supersample && a.quality == b.quality && a.shape == b.shape
    }
}

impl Level {
    /// `scene` at this level.
    pub fn apply(&self, scene: &Scene) -> Scene {
        scene.with_quality(self.quality, self.resolution)
    }
}

/// A shadow setting's name: `shadows off`, `shadows 1024² PCF`.
pub fn shadows_label(shadows: Shadows) -> String {
    match shadows {
        Shadows::Off => "shadows off".to_owned(),
        Shadows::Map { resolution, filter } => {
            let filter = match filter {
                ShadowFilter::Bilinear => "bilinear",
                ShadowFilter::Pcf => "PCF",
            };
            format!("shadows {resolution}² {filter}")
        }
    }
}

/// The shadow settings the ladder and the search try for a scene that casts
/// shadows, cheapest first (only the scene's own where it casts none).
pub fn shadow_levels(scene: &Scene) -> Vec<Shadows> {
    let on = Scene { quality: Quality { shadows: Shadows::default(), ..scene.quality }, ..scene.clone() };
    if !crate::shading::shadows::casts_shadows(&on) {
        return vec![scene.quality.shadows];
    }
    let map = |resolution, filter| Shadows::Map { resolution, filter };
    vec![
        Shadows::Off,
        map(512, ShadowFilter::Bilinear),
        map(1024, ShadowFilter::Pcf),
        map(2048, ShadowFilter::Pcf),
        map(4096, ShadowFilter::Pcf),
    ]
}

/// Resolutions the tessellation rungs use for `shape`, coarse to fine
/// (none for an imported model: see `SurfaceKind::tessellation_levels`).
fn resolutions(shape: &Shape) -> Vec<(u32, u32)> {
    geometry::surface_of(shape).tessellation_levels()
}

/// The ladder for `scene`: each level changes one dimension of the scene's
/// own quality. Returns the levels and the ones skipped, with the reason.
pub fn levels(scene: &Scene, supports_f16: bool) -> (Vec<Level>, Vec<String>) {
    let base = scene.quality;
    let level =
        |name: String, dimension, quality, resolution| Level { name, dimension, quality, resolution, supersample: 1 };
    let mut out = vec![
        level(
            "per-vertex lighting".into(),
            Dimension::Shading,
            Quality { lighting: Lighting::PerVertex, ..base },
            None,
        ),
        level(
            "per-fragment lighting".into(),
            Dimension::Shading,
            Quality { lighting: Lighting::PerFragment, ..base },
            None,
        ),
        level(
            "frame per fragment".into(),
            Dimension::Shading,
            Quality { lighting: Lighting::PerFragmentFrame, ..base },
            None,
        ),
    ];
    for (n, m) in resolutions(&scene.shape) {
        out.push(level(format!("tessellation {n}×{m}"), Dimension::Tessellation, base, Some((n, m))));
    }
    for filter in MaskFilter::ALL {
        let q = Quality { mask_filter: filter, ..base };
        out.push(level(format!("mask {}", filter.label()), Dimension::Filtering, q, None));
    }
    for msaa in [1, 4] {
        out.push(level(format!("MSAA {msaa}×"), Dimension::Msaa, Quality { msaa, ..base }, None));
    }
    let shadow_levels = shadow_levels(scene);
    if shadow_levels.len() > 1 {
        for shadows in shadow_levels {
            out.push(level(shadows_label(shadows), Dimension::Shadows, Quality { shadows, ..base }, None));
        }
    }
    for k in [2, 4] {
        let name = format!("supersample {k}×{k}");
        out.push(Level { supersample: k, ..level(name, Dimension::Supersampling, base, None) });
    }
    let mut skipped = Vec::new();
    if !scene.shape.is_parametric() {
        skipped.push(
            "tessellation: an imported model is drawn as its file gives it (no exact surface to tessellate)".to_owned(),
        );
    }
    let f32_level =
        level("f32 lighting".into(), Dimension::Precision, Quality { precision: Precision::F32, ..base }, None);
    if supports_f16 {
        out.push(f32_level);
        out.push(level(
            "f16 lighting".into(),
            Dimension::Precision,
            Quality { precision: Precision::F16, ..base },
            None,
        ));
    } else {
        skipped.push("f16 lighting: the adapter has no shader-f16".to_owned());
    }
    out.push(Level::best(scene));
    (out, skipped)
}

/// Which clock timed a level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Clock {
    /// GPU timestamp queries around the render pass.
    GpuTimestamps,
    /// CPU wall time of submit-and-wait.
    WallClock,
}

/// What one level measured.
#[derive(Clone, Debug)]
pub struct LevelResult {
    /// The level.
    pub level: Level,
    /// Mean FLIP against the reference.
    pub flip_mean: f32,
    /// RMSE against the reference (channels in [0, 1]).
    pub rmse: f64,
    /// Analytic geometric error of the mesh (tessellation levels), model units.
    pub geometric_error: Option<f64>,
    /// Median frame time, ms.
    pub time_ms: f64,
    /// How far the timing rounds' medians spread: (largest − smallest) /
    /// `time_ms` (0 where the level was timed in one go).
    pub time_spread: f64,
    /// The clock that measured `time_ms`.
    pub clock: Clock,
    /// Median CPU time of building the mesh, ms (tessellation levels).
    pub mesh_build_ms: Option<f64>,
    /// The FLIP error map, colored (magma).
    pub flip_map: image::RgbImage,
    /// The earlier level that draws the very same frames, whose
    /// measurement this is (identical configurations are measured once).
    pub same_as: Option<String>,
    /// What each region (`regions::Region::ALL`: edges, highlights, β
    /// transitions, the rest) contributes to `flip_mean` (they sum to it);
    /// None where the view has no region map (an imported model).
    pub regions: Option<[f32; 4]>,
}

pub(crate) fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// The reference image of `scene` the ladder measures against: exact surface
/// (an imported model's own triangles), f64, 4 × 4 samples per pixel, the
/// mask's bilinear reconstruction.
pub fn reference_image<'a>(
    scene: &Scene,
    mask: impl Into<BlendLayers<'a>>,
    size: (u32, u32),
) -> Result<image::RgbaImage, GpuError> {
    reference_at(scene, mask.into(), size, REFERENCE_SUPERSAMPLE)
}

/// The reference's own error: the [`reference_image`] (4 × 4 samples per
/// pixel) against the same reference with [`FLOOR_SUPERSAMPLE`]² samples —
/// how far it is from converged, the floor below which no measured error
/// means anything.
pub fn reference_floor<'a>(
    scene: &Scene,
    mask: impl Into<BlendLayers<'a>>,
    reference: &image::RgbaImage,
) -> Result<super::ImageError, GpuError> {
    let finer = reference_at(scene, mask.into(), reference.dimensions(), FLOOR_SUPERSAMPLE)?;
    Ok(image_error(&finer, reference))
}

fn reference_at(
    scene: &Scene,
    mask: BlendLayers<'_>,
    size: (u32, u32),
    supersample: u32,
) -> Result<image::RgbaImage, GpuError> {
    let mut exact = scene.clone();
    // Exact: per fragment in f64, and shadows cast by ray wherever they fall.
    exact.quality = Quality {
        mask_filter: MaskFilter::Bilinear,
        lighting: Lighting::PerFragment,
        precision: Precision::F32,
        shadows: Shadows::default(),
        ..exact.quality
    };
    let (n, m) = resolutions(&scene.shape).last().copied().unwrap_or(scene.shape.resolution());
    let options = ReferenceOptions { supersample, raster_grid: Some((n, m)) };
    Ok(render_reference(&exact, mask, size.0, size.1, options)?.to_rgba8())
}

fn mesh_build_ms(shape: &Shape) -> f64 {
    let times = (0..5)
        .map(|_| {
            let start = std::time::Instant::now();
            std::hint::black_box(geometry::build(shape));
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    median(times)
}

/// Measures one level of `scene` (with its mask and paint layer) against `reference`.
pub fn measure<'a>(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: impl Into<BlendLayers<'a>>,
    reference: &image::RgbaImage,
    level: &Level,
) -> Result<LevelResult, GpuError> {
    measure_in_regions(offscreen, scene, mask.into(), reference, level, None, true)
}

/// [`measure`], with its FLIP split over `regions` where given.
fn measure_in_regions(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: BlendLayers<'_>,
    reference: &image::RgbaImage,
    level: &Level,
    regions: Option<&super::regions::RegionMap>,
    timed: bool,
) -> Result<LevelResult, GpuError> {
    let size = reference.dimensions();
    let s = level.apply(scene);
    let image = crate::gpu::render_image(offscreen, &s, mask, size, level.supersample)?;
    let error = image_error(reference, &image);
    let map = super::flip_map(reference, &image);
    let flip_map = image::RgbImage::from_raw(size.0, size.1, map.apply_color_lut(&nv_flip::magma_lut()).to_vec())
        .unwrap_or_else(|| image::RgbImage::new(size.0, size.1));
    // A supersampled frame is drawn at its full size (the average down is
    // the export's CPU box filter, not timed). The ladder times in rounds.
    let (time_ms, clock) =
        if timed { time_level(offscreen, &s, mask, level.timed_size(size))? } else { (0.0, Clock::WallClock) };
    let tessellation = level.resolution.is_some();
    Ok(LevelResult {
        level: level.clone(),
        flip_mean: error.flip_mean,
        rmse: error.rmse,
        geometric_error: tessellation.then(|| geometric::analytic_error(&s.shape)),
        time_ms,
        time_spread: 0.0,
        clock,
        mesh_build_ms: tessellation.then(|| mesh_build_ms(&s.shape)),
        regions: regions.map(|r| r.split(&map.to_vec())),
        flip_map,
        same_as: None,
    })
}

/// Runs every level; `progress(done, total, name)` is called before each
/// and may return false to cancel (the results so far are returned).
pub fn run<'a>(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: impl Into<BlendLayers<'a>>,
    size: (u32, u32),
    levels: &[Level],
    progress: &mut dyn FnMut(usize, usize, &str) -> bool,
) -> Result<Vec<LevelResult>, GpuError> {
    let mask = mask.into();
    let total = levels.len() + 1 + super::timing::ROUNDS;
    if !progress(0, total, "f64 reference") {
        return Ok(Vec::new());
    }
    let reference = reference_image(scene, mask, size)?;
    run_against(offscreen, scene, mask, &reference, levels, &mut |done, _, name| progress(done, total, name))
}

/// [`run`], then the reference's own floor, from one reference image
/// (rendered once for both); `progress` counts every step, the floor's too.
pub fn run_with_floor<'a>(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: impl Into<BlendLayers<'a>>,
    size: (u32, u32),
    levels: &[Level],
    progress: &mut dyn FnMut(usize, usize, &str) -> bool,
) -> Result<(Vec<LevelResult>, super::ImageError), GpuError> {
    let mask = mask.into();
    let total = levels.len() + 2 + super::timing::ROUNDS;
    if !progress(0, total, "f64 reference") {
        return Ok((Vec::new(), super::ImageError { flip_mean: 0.0, rmse: 0.0 }));
    }
    let reference = reference_image(scene, mask, size)?;
    let results =
        run_against(offscreen, scene, mask, &reference, levels, &mut |done, _, name| progress(done, total, name))?;
    progress(total - 1, total, "the reference's own error (8×8 samples per pixel)");
    let floor = reference_floor(scene, mask, &reference)?;
    Ok((results, floor))
}

/// Every level against `reference` (`progress` as in [`run`], from 1).
fn run_against(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: BlendLayers<'_>,
    reference: &image::RgbaImage,
    levels: &[Level],
    progress: &mut dyn FnMut(usize, usize, &str) -> bool,
) -> Result<Vec<LevelResult>, GpuError> {
    let (total, size) = (levels.len() + 1 + super::timing::ROUNDS, reference.dimensions());
    let regions = super::regions::RegionMap::of(scene, mask, size)?;
    let mut results: Vec<LevelResult> = Vec::with_capacity(levels.len());
    for (k, level) in levels.iter().enumerate() {
        if !progress(k + 1, total, &level.name) {
            return Ok(results);
        }
        // The same frames under another name are measured once.
        let earlier = results.iter().find(|r| r.same_as.is_none() && r.level.draws_as(level, scene));
        let result = match earlier {
            Some(earlier) => measured_as(earlier, level, scene),
            None => measure_in_regions(offscreen, scene, mask, reference, level, regions.as_ref(), false)?,
        };
        results.push(result);
    }
    let first_round = levels.len() + 1;
    super::timing::time_in_rounds(offscreen, scene, mask, size, &mut results, &mut |round| {
        progress(first_round + round, total, &format!("timing, round {} of {}", round + 1, super::timing::ROUNDS))
    })?;
    Ok(results)
}

/// `earlier`'s measurement under `level`'s name (the same frames), with
/// what only `level` says: a tessellation level's geometric error and mesh time.
fn measured_as(earlier: &LevelResult, level: &Level, scene: &Scene) -> LevelResult {
    let shape = level.apply(scene).shape;
    let tessellation = level.resolution.is_some();
    LevelResult {
        level: level.clone(),
        same_as: Some(earlier.level.name.clone()),
        geometric_error: tessellation.then(|| geometric::analytic_error(&shape)).or(earlier.geometric_error),
        mesh_build_ms: tessellation.then(|| mesh_build_ms(&shape)).or(earlier.mesh_build_ms),
        ..earlier.clone()
    }
}

/// For each result, whether it is on the Pareto front: no other level is
/// both faster and more accurate (FLIP).
pub fn pareto_front(results: &[LevelResult]) -> Vec<bool> {
    results
        .iter()
        .map(|r| {
            !results.iter().any(|o| {
                o.time_ms <= r.time_ms
                    && o.flip_mean <= r.flip_mean
                    && (o.time_ms < r.time_ms || o.flip_mean < r.flip_mean)
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ShapeKind;

    #[test]
    fn shadow_rungs_only_where_a_light_casts_a_shadow_that_can_fall() {
        let names = |scene: &Scene| -> Vec<String> {
            levels(scene, false).0.into_iter().filter(|l| l.dimension == Dimension::Shadows).map(|l| l.name).collect()
        };
        assert!(names(&Scene::default()).is_empty(), "the seed's light casts none");
        let mut tube = Scene::default();
        tube.lights[0].shadow = true;
        assert_eq!(
            names(&tube),
            ["shadows off", "shadows 512² bilinear", "shadows 1024² PCF", "shadows 2048² PCF", "shadows 4096² PCF"]
        );
        tube.quality.shadows = Shadows::Off;
        assert_eq!(names(&tube).len(), 5, "offered while the scene has them off");
        let mut sphere = Scene::with_shape(ShapeKind::Sphere);
        sphere.lights[0].shadow = true;
        assert!(names(&sphere).is_empty(), "a sphere casts none on itself");
    }
}
