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
pub const WARM_UP_FRAMES: usize = 2;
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
    /// The Pareto front ranks this level by `cpu_ms`, not `time_ms`: it
    /// was timed on a software adapter, where the rasterizer is the CPU
    /// ([`LevelResult::cost_ms`]).
    pub ranked_by_cpu: bool,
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
    measure_in_regions(offscreen, scene, mask.into(), reference, level, (None, &mut MeshFigures::default()), true)
}

/// A tessellation's analytic geometric error and mesh build time (ms) by
/// grid resolution, each computed once in a run of one scene (the combined
/// "best" level draws the finest level's mesh; a level measured as
/// another's may have the grid of a third).
#[derive(Default)]
struct MeshFigures {
    errors: Vec<((u32, u32), f64)>,
    build_times: Vec<((u32, u32), f64)>,
}

impl MeshFigures {
    /// `shape`'s analytic geometric error (its grid's, in this run's scene).
    fn error(&mut self, shape: &Shape) -> f64 {
        once_per_grid(&mut self.errors, shape, geometric::analytic_error)
    }

    /// `shape`'s mesh build time, ms: timed on a quiet machine, not while
    /// the reference's floor renders beside the levels.
    fn build_ms(&mut self, shape: &Shape) -> f64 {
        once_per_grid(&mut self.build_times, shape, mesh_build_ms)
    }
}

/// `figure(shape)`, kept in `kept` by `shape`'s grid.
fn once_per_grid(kept: &mut Vec<((u32, u32), f64)>, shape: &Shape, figure: impl FnOnce(&Shape) -> f64) -> f64 {
    let grid = shape.resolution();
    if let Some((_, value)) = kept.iter().find(|(g, _)| *g == grid) {
        return *value;
    }
    let value = figure(shape);
    kept.push((grid, value));
    value
}

/// [`measure`], with its FLIP split over `regions` where given; the frame
/// and mesh build times only where `timed` (the ladder times them later).
fn measure_in_regions(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: BlendLayers<'_>,
    reference: &image::RgbaImage,
    level: &Level,
    (regions, figures): (Option<&super::regions::RegionMap>, &mut MeshFigures),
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
    let geometric_error = level.resolution.map(|_| figures.error(&s.shape));
    Ok(LevelResult {
        level: level.clone(),
        flip_mean: error.flip_mean,
        rmse: error.rmse,
        geometric_error,
        time_ms,
        time_spread: 0.0,
        cpu_ms: None,
        clock,
        ranked_by_cpu: false,
        mesh_build_ms: level.resolution.filter(|_| timed).map(|_| figures.build_ms(&s.shape)),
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
    let kept_floor = memo.kept_floor();
    let mut floor = None;
    let results = std::thread::scope(|s| {
        // The reference's floor renders beside the levels (not timed), and
        // is done before the timing rounds start.
        let mut worker =
            (with_floor && kept_floor.is_none()).then(|| s.spawn(|| reference_floor(scene, mask, &reference)));
        let mut settle = || {
            if let Some(worker) = worker.take() {
                floor = Some(worker.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)));
            }
        };
        let progress = &mut |done, _, name: &str| progress(done, total, name);
        let results = run_against(offscreen, scene, mask, &reference, levels, (progress, &mut settle));
        settle();
        results
    })?;
    if !with_floor {
        return Ok((results, None));
    }
    progress(total - 1, total, "the reference's own error (8×8 samples per pixel)");
    let floor = memo.floor(|| floor.unwrap_or_else(|| reference_floor(scene, mask, &reference)))?;
    Ok((results, Some(floor)))
}

/// A run's `progress(done, total, name)`: false cancels.
type Progress<'a> = dyn FnMut(usize, usize, &str) -> bool + 'a;

/// Every level against `reference` (`progress` as in [`run`], from 1);
/// `settle` is called once the levels are drawn, before anything is timed
/// (it waits for work beside them).
fn run_against(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: BlendLayers<'_>,
    reference: &image::RgbaImage,
    levels: &[Level],
    (progress, settle): (&mut Progress<'_>, &mut dyn FnMut()),
) -> Result<Vec<LevelResult>, GpuError> {
    let (total, size) = (levels.len() + 1 + super::timing::ROUNDS, reference.dimensions());
    let regions = super::regions::RegionMap::of(scene, mask, size)?;
    let mut results: Vec<LevelResult> = Vec::with_capacity(levels.len());
    let mut figures = MeshFigures::default();
    for (k, level) in levels.iter().enumerate() {
        if !progress(k + 1, total, &level.name) {
            return Ok(results);
        }
        // The same frames under another name are measured once.
        let earlier = results.iter().find(|r| r.same_as.is_none() && r.level.draws_as(level, scene));
        let result = match earlier {
            Some(earlier) => measured_as(earlier, level, scene, &mut figures),
            None => {
                measure_in_regions(offscreen, scene, mask, reference, level, (Some(&regions), &mut figures), false)?
            }
        };
        results.push(result);
    }
    settle();
    time_mesh_builds(&mut results, scene, &mut figures);
    let first_round = levels.len() + 1;
    super::timing::time_in_rounds(offscreen, scene, mask, size, &mut results, &mut |round| {
        progress(first_round + round, total, &format!("timing, round {} of {}", round + 1, super::timing::ROUNDS))
    })?;
    Ok(results)
}

/// `earlier`'s measurement under `level`'s name (the same frames), with
/// what only `level` says: a tessellation level's geometric error and mesh time.
fn measured_as(earlier: &LevelResult, level: &Level, scene: &Scene, figures: &mut MeshFigures) -> LevelResult {
    let error = level.resolution.map(|_| figures.error(&level.apply(scene).shape));
    LevelResult {
        level: level.clone(),
        same_as: Some(earlier.level.name.clone()),
        geometric_error: error.or(earlier.geometric_error),
        ..earlier.clone()
    }
}

/// Each result's mesh build time, where its level draws a mesh of its own
/// grid or its earlier level's does.
fn time_mesh_builds(results: &mut [LevelResult], scene: &Scene, figures: &mut MeshFigures) {
    for result in results.iter_mut() {
        let drawn = result.level.apply(scene);
        let meshed = result.level.resolution.is_some() || result.geometric_error.is_some();
        result.mesh_build_ms = meshed.then(|| figures.build_ms(&drawn.shape));
    }
}

/// The least relative difference two frame times must show to count as
/// different on the Pareto front. One level's median moved by up to 20 %
/// between runs here (a software adapter beside other work), two levels'
/// ratio less; a tolerance fixed in advance keeps the front independent of
/// how one run's rounds happened to spread.
pub const TIME_TOLERANCE: f64 = 0.25;

/// For each result, whether it is on the Pareto front: no other level is
/// more accurate (FLIP) without being measurably costlier, or as accurate
/// and measurably cheaper ([`LevelResult::cost_ms`]). Costs within
/// [`TIME_TOLERANCE`] of each other count as equal, and FLIP means within
/// [`FLIP_TOLERANCE`], so the front ranks only differences the
/// measurements can tell apart, and a second run of the same ladder ranks
/// it the same.
pub fn pareto_front(results: &[LevelResult]) -> Vec<bool> {
    results.iter().map(|r| !results.iter().any(|o| dominates(o, r))).collect()
}

/// The least relative difference two FLIP means must show to count as
/// different on the Pareto front: the seed tube's one-sample levels lie
/// within 0.0004 of each other (0.0183 and 0.0184), a fifth of the
/// reference's own floor (0.0020), so which of them is "more accurate" is
/// not a measurement.
pub const FLIP_TOLERANCE: f32 = 0.02;

impl LevelResult {
    /// What the Pareto front counts this level's frame as costing, ms: on a
    /// software adapter the whole process's CPU time per frame (what the
    /// user's machine pays there, and steadier than the frame's clock
    /// against the machine's other work: six ladders ranked one front by
    /// it, five by the frame times), else the frame time.
    pub fn cost_ms(&self) -> f64 {
        match self.cpu_ms {
            Some(cpu) if self.ranked_by_cpu => cpu,
            _ => self.time_ms,
        }
    }
}

/// Whether `o` is better than `r` beyond the measurements' noise (see [`pareto_front`]).
fn dominates(o: &LevelResult, r: &LevelResult) -> bool {
    let tolerance = 1.0 + TIME_TOLERANCE;
    let not_slower = o.cost_ms() <= r.cost_ms() * tolerance;
    let faster = o.cost_ms() * tolerance < r.cost_ms();
    let more_accurate = o.flip_mean < r.flip_mean * (1.0 - FLIP_TOLERANCE);
    let as_accurate = o.flip_mean <= r.flip_mean * (1.0 + FLIP_TOLERANCE);
    (more_accurate && not_slower) || (as_accurate && faster)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(name: &str, flip_mean: f32, time_ms: f64) -> LevelResult {
        LevelResult {
            level: Level::combined(crate::scene::Quality::default(), None),
            flip_mean,
            rmse: 0.0,
            geometric_error: None,
            time_ms,
            time_spread: 0.0,
            cpu_ms: None,
            clock: Clock::WallClock,
            ranked_by_cpu: false,
            mesh_build_ms: None,
            flip_map: image::RgbImage::new(1, 1),
            same_as: Some(name.to_owned()),
            regions: None,
        }
    }

    #[test]
    fn flip_means_within_the_tolerance_are_as_accurate_and_a_software_adapter_ranks_by_cpu() {
        // 0.0183 against 0.0184 is no measurable difference: the cheaper one alone.
        let near = [result("mesh", 0.0184, 2.0), result("lighting", 0.0183, 8.0)];
        assert_eq!(front(&near), ["mesh"]);
        let apart = [result("mesh", 0.0184, 2.0), result("msaa", 0.0170, 8.0)];
        assert_eq!(front(&apart), ["mesh", "msaa"], "8 % more accurate is a choice");
        // Frame times 1.3× apart but CPU times 1.05× apart: on a software
        // adapter the CPU decides, and the more accurate costs the same.
        let on_cpu = |name: &str, flip, time, cpu| LevelResult {
            cpu_ms: Some(cpu),
            ranked_by_cpu: true,
            ..result(name, flip, time)
        };
        let software = [on_cpu("aniso", 0.0171, 11.0, 20.0), on_cpu("ss", 0.0059, 14.3, 21.0)];
        assert_eq!(front(&software), ["ss"]);
        let gpu = software.clone().map(|r| LevelResult { ranked_by_cpu: false, ..r });
        assert_eq!(front(&gpu), ["aniso", "ss"], "by the frame times, 1.3× apart");
    }

    fn front(results: &[LevelResult]) -> Vec<String> {
        let on = pareto_front(results);
        results.iter().zip(on).filter(|(_, on)| *on).filter_map(|(r, _)| r.same_as.clone()).collect()
    }

    /// Two runs whose times move by up to ±8 % each rank the same front
    /// (no two of these levels' times lie within that of the tolerance);
    /// times it cannot tell apart (f16 and f32, 4 % apart) count as equal,
    /// so the more accurate of the two is the one on the front, where the
    /// exact rule puts f16 on it or not by chance.
    #[test]
    fn jitter_within_the_timing_noise_leaves_the_front_as_it_was() {
        let levels = [
            ("coarse", 0.030, 2.0),
            ("f16", 0.020, 5.0),
            ("f32", 0.019, 5.2),
            ("msaa", 0.017, 9.0),
            ("ss", 0.004, 40.0),
        ];
        let run = |jitter: &dyn Fn(usize) -> f64| -> Vec<LevelResult> {
            levels.iter().enumerate().map(|(k, &(n, f, t))| result(n, f, t * jitter(k))).collect()
        };
        let first = front(&run(&|_| 1.0));
        assert_eq!(first, ["coarse", "f32", "msaa", "ss"], "f32 is 4 % slower than f16: not measurably");
        for seed in 0..64u32 {
            let jitter =
                |k: usize| 1.0 + 0.08 * (f64::from((seed.wrapping_mul(2_654_435_761) >> (k * 3)) % 9) / 4.0 - 1.0);
            assert_eq!(front(&run(&jitter)), first, "seed {seed}");
        }
        // The exact rule puts f16 on the front when it runs a little faster than f32, and not otherwise.
        let exact = |r: &[LevelResult]| {
            r.iter().filter(|x| !r.iter().any(|o| o.time_ms < x.time_ms && o.flip_mean < x.flip_mean)).count()
        };
        let counts: Vec<usize> =
            (0..2).map(|k| exact(&run(&|i| if i == 2 { 1.0 - 0.05 * k as f64 } else { 1.0 }))).collect();
        assert_ne!(counts[0], counts[1]);
        // 25 % apart is a tie (the more accurate wins); 30 % apart is a choice.
        let tied = [result("a", 0.02, 4.0), result("b", 0.01, 5.0)];
        assert_eq!(front(&tied), ["b"]);
        let told_apart = [result("a", 0.02, 4.0), result("b", 0.01, 5.2)];
        assert_eq!(front(&told_apart), ["a", "b"]);
        // The same frames under two names (`same_as`) are both on it or both off.
        let twins = [result("a", 0.02, 4.0), result("a'", 0.02, 4.0)];
        assert_eq!(front(&twins), ["a", "a'"]);
    }
}
