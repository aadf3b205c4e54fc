//! The quality search: whole configurations (lighting, tessellation, mask
//! filter, MSAA, precision, shadows together), measured against the f64 reference
//! like the ladder's levels, to meet a goal — the cheapest configuration
//! under an error target, or the most accurate one within a frame-time
//! budget.
//!
//! The search measures the ladder's single-setting levels, then walks by
//! coordinate descent from the cheapest configuration: each step measures
//! the next setting up along every axis and takes the one that buys the most
//! error per millisecond (for a budget: among those that fit it). Every
//! configuration measured is a candidate, so the choice is never worse than
//! the best single-setting level for the same goal; all of them make up the
//! Pareto front the report shows. Frame times on a busy or software
//! adapter vary: the few candidates closest to the choice are timed again
//! in interleaved rounds, and the medians decide.

use super::ladder::{self, Level, LevelResult};
use super::{ImageError, ReferenceMemo, image_error};
use crate::geometry;
use crate::gpu::{GpuError, OffscreenRenderer};
use crate::mask::BlendLayers;
use crate::scene::{Lighting, MaskFilter, Precision, Quality, Scene};

/// Most descent steps one search takes.
const MAX_STEPS: usize = 16;
/// How many of the best candidates are timed again before the choice.
const RETIMED: usize = 4;
/// Rounds of re-timing, the candidates interleaved in each.
const RETIME_ROUNDS: usize = 3;
/// Smallest time difference a step's cost is counted with, ms (timer noise).
const MIN_COST_MS: f64 = 0.05;

/// What the search is asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Goal {
    /// The cheapest configuration whose FLIP mean is at most this.
    TargetFlip(f32),
    /// The most accurate configuration whose frame time is at most this, ms.
    BudgetMs(f64),
}

impl std::fmt::Display for Goal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Goal::TargetFlip(e) => write!(f, "FLIP ≤ {e}"),
            Goal::BudgetMs(t) => write!(f, "frame time ≤ {t} ms"),
        }
    }
}

/// The search's outcome.
#[derive(Clone, Debug)]
pub struct SearchResult {
    /// Every configuration measured (the ladder's levels first).
    pub results: Vec<LevelResult>,
    /// How many of `results` are the ladder's single-setting levels.
    pub single_levels: usize,
    /// The configuration chosen, an index into `results`.
    pub chosen: Option<usize>,
    /// Whether the chosen one meets the goal (else it is the closest).
    pub met: bool,
    /// The reference's own error (4 × 4 against 8 × 8 samples per pixel).
    pub floor: ImageError,
    /// The goal searched for.
    pub goal: Goal,
}

/// How many axes a configuration has (lighting, resolution, filter, MSAA,
/// precision, shadows).
const AXES: usize = 6;

/// The settings each axis offers, cheapest first.
struct Axes {
    lighting: Vec<Lighting>,
    resolution: Vec<Option<(u32, u32)>>,
    filter: Vec<MaskFilter>,
    msaa: Vec<u32>,
    precision: Vec<Precision>,
    shadows: Vec<crate::scene::Shadows>,
}

impl Axes {
    fn of(scene: &Scene, supports_f16: bool) -> Self {
        let levels = geometry::surface_of(&scene.shape).tessellation_levels();
        let resolution = if levels.is_empty() { vec![None] } else { levels.into_iter().map(Some).collect() };
        let precision = if supports_f16 { vec![Precision::F16, Precision::F32] } else { vec![Precision::F32] };
        Self {
            lighting: vec![Lighting::PerVertex, Lighting::PerFragment, Lighting::PerFragmentFrame],
            resolution,
            filter: MaskFilter::ALL.to_vec(),
            msaa: vec![1, 4],
            precision,
            shadows: ladder::shadow_levels(scene),
        }
    }

    fn lengths(&self) -> [usize; AXES] {
        [
            self.lighting.len(),
            self.resolution.len(),
            self.filter.len(),
            self.msaa.len(),
            self.precision.len(),
            self.shadows.len(),
        ]
    }

    fn level(&self, at: [usize; AXES]) -> Level {
        let lighting = self.lighting[at[0]];
        // Precision applies to per-fragment lighting only: per vertex, both
        // precisions are one configuration.
        let precision = if lighting == Lighting::PerVertex { Precision::F32 } else { self.precision[at[4]] };
        let quality = Quality {
            lighting,
            mask_filter: self.filter[at[2]],
            msaa: self.msaa[at[3]],
            precision,
            tessellation: crate::scene::Tessellation::Fixed,
            shadows: self.shadows[at[5]],
        };
        Level::combined(quality, self.resolution[at[1]])
    }
}

/// Measures configurations once each (the same configuration reached twice
/// is not timed again).
struct Measurer<'s, 'a, 'p> {
    offscreen: &'s mut OffscreenRenderer,
    scene: &'s Scene,
    mask: BlendLayers<'a>,
    reference: &'s image::RgbaImage,
    results: Vec<LevelResult>,
    /// Renders done so far (measurements and re-timings), and at most how many the search makes.
    done: usize,
    most: usize,
    progress: &'p mut dyn FnMut(usize, usize, &str) -> bool,
}

impl Measurer<'_, '_, '_> {
    /// The index of `level`'s result, measuring it if no configuration
    /// that draws the same has been; None when cancelled.
    fn measure(&mut self, level: &Level) -> Result<Option<usize>, GpuError> {
        let drawn = level.apply(self.scene);
        if let Some(k) = self.results.iter().position(|r| r.level.apply(self.scene) == drawn) {
            return Ok(Some(k));
        }
        if !(self.progress)(self.done, self.most, &level.name) {
            return Ok(None);
        }
        self.done += 1;
        let result = ladder::measure(self.offscreen, self.scene, self.mask, self.reference, level)?;
        self.results.push(result);
        Ok(Some(self.results.len() - 1))
    }
}

/// The candidates a noisy frame time could swap: the cheapest few that meet
/// an error target, or the most accurate few near a budget.
fn contenders(results: &[LevelResult], goal: Goal) -> Vec<usize> {
    let mut ranked: Vec<usize> = (0..results.len()).collect();
    match goal {
        Goal::TargetFlip(e) => {
            ranked.retain(|&k| results[k].flip_mean <= e);
            ranked.sort_by(|&a, &b| results[a].time_ms.total_cmp(&results[b].time_ms));
        }
        Goal::BudgetMs(t) => {
            ranked.retain(|&k| results[k].time_ms <= 1.5 * t);
            ranked.sort_by(|&a, &b| results[a].flip_mean.total_cmp(&results[b].flip_mean));
        }
    }
    ranked.truncate(RETIMED);
    ranked
}

impl Measurer<'_, '_, '_> {
    /// Times the contenders again in interleaved rounds and keeps the median
    /// of all their timings, so one noisy measurement does not decide.
    fn retime(&mut self, goal: Goal) -> Result<(), GpuError> {
        let contenders = contenders(&self.results, goal);
        let mut times: Vec<Vec<f64>> = contenders.iter().map(|&k| vec![self.results[k].time_ms]).collect();
        for _ in 0..RETIME_ROUNDS {
            for (slot, &k) in contenders.iter().enumerate() {
                let name = format!("timing again: {}", self.results[k].level.name);
                if !(self.progress)(self.done, self.most, &name) {
                    return Ok(());
                }
                self.done += 1;
                let scene = self.results[k].level.apply(self.scene);
                times[slot].push(ladder::time_level(self.offscreen, &scene, self.mask, self.reference.dimensions())?.0);
            }
        }
        for (slot, &k) in contenders.iter().enumerate() {
            self.results[k].time_ms = ladder::median(std::mem::take(&mut times[slot]));
        }
        Ok(())
    }
}

/// The index of the configuration that best meets `goal` among `results`,
/// and whether it meets it.
pub fn choose(results: &[LevelResult], goal: Goal) -> Option<(usize, bool)> {
    let by = |key: fn(&LevelResult) -> f64, filter: &dyn Fn(&LevelResult) -> bool| {
        results.iter().enumerate().filter(|(_, r)| filter(r)).min_by(|a, b| key(a.1).total_cmp(&key(b.1))).map(|x| x.0)
    };
    let time = |r: &LevelResult| r.time_ms;
    let flip = |r: &LevelResult| f64::from(r.flip_mean);
    match goal {
        Goal::TargetFlip(e) => {
            by(time, &|r| r.flip_mean <= e).map(|k| (k, true)).or_else(|| by(flip, &|_| true).map(|k| (k, false)))
        }
        Goal::BudgetMs(t) => {
            by(flip, &|r| r.time_ms <= t).map(|k| (k, true)).or_else(|| by(time, &|_| true).map(|k| (k, false)))
        }
    }
}

/// The step from `current` that buys the most error per millisecond among
/// `candidates` (for a budget, only those within it); None when no step
/// lowers the error.
fn best_step(results: &[LevelResult], current: usize, candidates: &[usize], goal: Goal) -> Option<usize> {
    let now = &results[current];
    candidates
        .iter()
        .copied()
        .filter(|&k| results[k].flip_mean < now.flip_mean)
        .filter(|&k| !matches!(goal, Goal::BudgetMs(t) if results[k].time_ms > t))
        .map(|k| {
            let gain = f64::from(now.flip_mean - results[k].flip_mean);
            (k, gain / (results[k].time_ms - now.time_ms).max(MIN_COST_MS))
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|x| x.0)
}

/// Searches configurations of `scene` for `goal` at `size`; `progress(done,
/// most, name)` (renders done, at most how many there will be) is called
/// before each measurement and may return false to stop
/// (the choice is then made among what was measured). The reference and
/// its floor come from `memo` when an earlier run kept them for the same
/// scene, images and size (and are kept there for the next).
pub fn search<'a>(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: impl Into<BlendLayers<'a>>,
    (size, goal): ((u32, u32), Goal),
    memo: &mut ReferenceMemo,
    progress: &mut dyn FnMut(usize, usize, &str) -> bool,
) -> Result<SearchResult, GpuError> {
    let mask = mask.into();
    let supports_f16 = offscreen.renderer.supports_f16();
    let reference = memo.reference(scene, mask, size, || ladder::reference_image(scene, mask, size))?;
    let floor = memo.floor(|| ladder::reference_floor(scene, mask, &reference))?;
    let (levels, _) = ladder::levels(scene, supports_f16);
    let axes = Axes::of(scene, supports_f16);
    let most = most_renders(levels.len(), &axes);
    let mut m =
        Measurer { offscreen, scene, mask, reference: &reference, results: Vec::new(), done: 0, most, progress };
    let mut single_levels = 0;
    for level in &levels {
        if m.measure(level)?.is_none() {
            break;
        }
        single_levels = m.results.len();
    }
    let mut at = [0usize; AXES];
    let mut current = m.measure(&axes.level(at))?;
    for _ in 0..MAX_STEPS {
        let Some(now) = current else { break };
        if matches!(goal, Goal::TargetFlip(e) if m.results[now].flip_mean <= e) {
            break;
        }
        let mut steps = Vec::new();
        for (axis, len) in axes.lengths().into_iter().enumerate() {
            if at[axis] + 1 < len {
                let mut next = at;
                next[axis] += 1;
                match m.measure(&axes.level(next))? {
                    Some(k) => steps.push((k, next)),
                    None => break,
                }
            }
        }
        let indices: Vec<usize> = steps.iter().map(|s| s.0).collect();
        let Some(k) = best_step(&m.results, now, &indices, goal) else { break };
        at = steps.iter().find(|s| s.0 == k).map_or(at, |s| s.1);
        current = Some(k);
    }
    m.retime(goal)?;
    let results = m.results;
    let choice = choose(&results, goal);
    Ok(SearchResult {
        chosen: choice.map(|c| c.0),
        met: choice.is_some_and(|c| c.1),
        results,
        single_levels,
        floor,
        goal,
    })
}

/// At most how many renders a search makes: the single-setting levels, the
/// cheapest configuration, each coordinate step's neighbours (a step moves
/// one axis up one setting, so there are at most as many steps as settings
/// above the cheapest), and the contenders' re-timing rounds. Configurations
/// that draw the same are measured once, so a search usually makes fewer.
fn most_renders(single_levels: usize, axes: &Axes) -> usize {
    let lengths = axes.lengths();
    let steps = lengths.iter().map(|len| len.saturating_sub(1)).sum::<usize>().min(MAX_STEPS);
    single_levels + 1 + steps * lengths.len() + RETIMED * RETIME_ROUNDS
}

/// The FLIP error of the GPU image of `level` against `reference` (no timing).
pub fn error_of<'a>(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: impl Into<BlendLayers<'a>>,
    reference: &image::RgbaImage,
    level: &Level,
) -> Result<ImageError, GpuError> {
    let image = offscreen.render_rgba8(&level.apply(scene), mask, reference.dimensions())?;
    Ok(image_error(reference, &image))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_search_walks_the_shadow_axis_where_shadows_fall() {
        let mut tube = Scene::default();
        assert_eq!(Axes::of(&tube, false).shadows.len(), 1, "no light casts a shadow");
        tube.lights[0].shadow = true;
        let axes = Axes::of(&tube, false);
        assert_eq!(axes.shadows.len(), 5, "off, then four map settings");
        let cheapest = axes.level([0; AXES]);
        assert_eq!(cheapest.quality.shadows, crate::scene::Shadows::Off, "the cheapest has none");
        let mut top = axes.lengths();
        top.iter_mut().for_each(|len| *len -= 1);
        assert!(axes.level(top).name.contains("shadows 4096² PCF"), "{}", axes.level(top).name);
    }
}
