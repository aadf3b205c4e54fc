//! The quality ladder: named quality settings of a scene, each rendered on
//! the GPU, compared with the f64 reference (FLIP and RMSE), timed, and for
//! tessellation levels given the mesh's analytic geometric error.

use serde::{Deserialize, Serialize};

use super::levels::resolutions;
pub use super::levels::{Dimension, Level, levels, shadow_levels, shadows_label};
pub(crate) use super::timing::time_level;
use super::{ReferenceMemo, geometric, image_error};
use crate::geometry;
use crate::gpu::{GpuError, OffscreenRenderer};
use crate::mask::BlendLayers;
use crate::scene::{Lighting, MaskFilter, Precision, Quality, Scene, Shadows, Shape};
use crate::shading::{ReferenceOptions, render_reference};

/// Frames timed per level, after warm-up.
pub const TIMED_FRAMES: usize = 20;
/// Frames drawn before timing.
pub const WARM_UP_FRAMES: usize = 3;
/// Samples per pixel side of the reference.
pub const REFERENCE_SUPERSAMPLE: u32 = 4;
/// Samples per pixel side of the finer reference its own error is measured against.
pub const FLOOR_SUPERSAMPLE: u32 = 8;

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
    /// Median CPU time of the whole process per frame, all its threads (a
    /// software adapter's rasterizer threads too), ms; None where the
    /// system does not say (no `/proc`) or the level was timed in one go.
    pub cpu_ms: Option<f64>,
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
    /// None where the measurement was not split (the quality search's, which `measure` takes).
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
        cpu_ms: None,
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
    let mut memo = ReferenceMemo::default();
    Ok(run_from_one_reference(offscreen, scene, mask.into(), size, levels, (false, &mut memo), progress)?.0)
}

/// [`run`], then the reference's own floor, from one reference image
/// (rendered once for both, and taken from `memo` when an earlier run kept
/// it for the same scene, images and size); `progress` counts every step,
/// the floor's too.
pub fn run_with_floor<'a>(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: impl Into<BlendLayers<'a>>,
    size: (u32, u32),
    levels: &[Level],
    memo: &mut ReferenceMemo,
    progress: &mut dyn FnMut(usize, usize, &str) -> bool,
) -> Result<(Vec<LevelResult>, super::ImageError), GpuError> {
    let (results, floor) = run_from_one_reference(offscreen, scene, mask.into(), size, levels, (true, memo), progress)?;
    Ok((results, floor.unwrap_or(super::ImageError { flip_mean: 0.0, rmse: 0.0 })))
}

/// The reference, every level against it and, `with_floor`, the
/// reference's own floor (None as well when cancelled before the reference).
fn run_from_one_reference(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: BlendLayers<'_>,
    size: (u32, u32),
    levels: &[Level],
    (with_floor, memo): (bool, &mut ReferenceMemo),
    progress: &mut dyn FnMut(usize, usize, &str) -> bool,
) -> Result<(Vec<LevelResult>, Option<super::ImageError>), GpuError> {
    let total = levels.len() + 1 + super::timing::ROUNDS + usize::from(with_floor);
    if !progress(0, total, "f64 reference") {
        return Ok((Vec::new(), None));
    }
    let reference = memo.reference(scene, mask, size, || reference_image(scene, mask, size))?;
    let results =
        run_against(offscreen, scene, mask, &reference, levels, &mut |done, _, name| progress(done, total, name))?;
    if !with_floor {
        return Ok((results, None));
    }
    progress(total - 1, total, "the reference's own error (8×8 samples per pixel)");
    Ok((results, Some(memo.floor(|| reference_floor(scene, mask, &reference))?)))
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
            None => measure_in_regions(offscreen, scene, mask, reference, level, Some(&regions), false)?,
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
