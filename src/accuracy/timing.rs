//! Frame times a user can trust: a level is timed over many frames after
//! warm-up, and the ladder times its levels in interleaved rounds (every
//! level a few frames per round, round after round), so a slow spell of
//! the machine lands on all levels alike instead of on whichever ran then;
//! the spread of the rounds' medians says how far one figure can be trusted.
//! Beside each frame's GPU (or wall) time, the whole process's CPU time
//! for it (all threads: what a software adapter really costs).

use super::ladder::{Clock, LevelResult, TIMED_FRAMES, WARM_UP_FRAMES, median};
use crate::gpu::{GpuError, OffscreenRenderer};
use crate::mask::BlendLayers;
use crate::scene::Scene;

/// Timing rounds of the ladder.
pub const ROUNDS: usize = 3;
/// Most timed frames per level per round ([`ROUNDS`] × this: about [`TIMED_FRAMES`]).
pub const FRAMES_PER_ROUND: usize = TIMED_FRAMES / ROUNDS;
/// About how much of its frames' time each level is given per round (ms):
/// a level slower than this is timed one frame a round, a fast one up to
/// [`FRAMES_PER_ROUND`] (so a 200 ms configuration does not hold the
/// ladder up for seconds).
pub const ROUND_BUDGET_MS: f64 = 40.0;

/// About how much of its frames' time one level timed in one go is given
/// (ms): up to [`TIMED_FRAMES`] frames, at least [`MIN_TIMED_FRAMES`] (the
/// quality search times dozens of configurations this way, and times its
/// closest candidates again in rounds before it chooses).
pub const LEVEL_BUDGET_MS: f64 = 150.0;
/// Fewest frames a level timed in one go is timed over.
pub const MIN_TIMED_FRAMES: usize = 3;

/// The median frame time of `scene` at `size` (ms) and the clock that
/// measured it: as many frames as fit [`LEVEL_BUDGET_MS`] after warm-up.
pub(crate) fn time_level(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: BlendLayers<'_>,
    size: (u32, u32),
) -> Result<(f64, Clock), GpuError> {
    let (timed, clock) = without_shadow_cache(offscreen, |o| {
        let warm = warm_up(o, scene, mask, size)?;
        let fit = (LEVEL_BUDGET_MS / median(warm).max(1e-3)).floor() as usize;
        let timed = frames(o, scene, mask, size, 0, fit.clamp(MIN_TIMED_FRAMES, TIMED_FRAMES))?;
        let clock = timed.clock;
        Ok((timed, clock))
    })?;
    Ok((median(timed.times), clock))
}

/// Times every result not measured as another's (`same_as`) in
/// [`ROUNDS`] interleaved rounds and sets its `time_ms` (the median of all
/// its frames), `time_spread` and `clock`; the others take their earlier
/// level's. `round(k)` is called before each round and may return false to
/// stop (the times so far stand).
pub(crate) fn time_in_rounds(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: BlendLayers<'_>,
    size: (u32, u32),
    results: &mut [LevelResult],
    round: &mut dyn FnMut(usize) -> bool,
) -> Result<(), GpuError> {
    let timed: Vec<usize> = (0..results.len()).filter(|&i| results[i].same_as.is_none()).collect();
    let mut all = vec![Vec::new(); results.len()];
    let mut cpu = vec![Vec::new(); results.len()];
    let mut medians = vec![Vec::new(); results.len()];
    let mut counts = vec![FRAMES_PER_ROUND; results.len()];
    let mut slow = vec![false; results.len()];
    let software = offscreen.context.is_software();
    without_shadow_cache(offscreen, |o| {
        for k in 0..ROUNDS {
            if !round(k) {
                break;
            }
            for &i in &timed {
                let level = &results[i].level;
                let (drawn, at) = (level.apply(scene), level.timed_size(size));
                if k == 0 {
                    // The warm-up's frames say how many fit the round's budget.
                    let warm = warm_up(o, &drawn, mask, at)?;
                    slow[i] = warm.iter().sum::<f64>() / warm.len().max(1) as f64 >= ROUND_BUDGET_MS;
                    counts[i] = frames_within_budget(median(warm));
                }
                // The first frame after another level's re-uploads its mesh: warm up each
                // later round, but for a frame slower than the round's budget (the upload
                // is outside the GPU timestamps around the render pass, and a few
                // per cent of such a frame's CPU time).
                let warm = usize::from(k > 0 && !slow[i]);
                let timed = frames(o, &drawn, mask, at, warm, counts[i])?;
                medians[i].push(median(timed.times.clone()));
                all[i].extend(timed.times);
                cpu[i].extend(timed.cpu);
                results[i].clock = timed.clock;
            }
        }
        Ok(((), Clock::WallClock))
    })?;
    for &i in &timed {
        if all[i].is_empty() {
            continue;
        }
        let time = median(std::mem::take(&mut all[i]));
        let (lo, hi) = medians[i].iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), m| (lo.min(*m), hi.max(*m)));
        results[i].time_ms = time;
        results[i].time_spread = if time > 0.0 { (hi - lo) / time } else { 0.0 };
        results[i].cpu_ms = (!cpu[i].is_empty()).then(|| median(std::mem::take(&mut cpu[i])));
        results[i].ranked_by_cpu = software && results[i].cpu_ms.is_some();
    }
    for i in 0..results.len() {
        let Some(earlier) = results[i].same_as.clone() else { continue };
        if let Some(e) = results.iter().find(|r| r.level.name == earlier) {
            let e = (e.time_ms, e.time_spread, e.clock, e.cpu_ms, e.ranked_by_cpu);
            let r = &mut results[i];
            (r.time_ms, r.time_spread, r.clock, r.cpu_ms, r.ranked_by_cpu) = e;
        }
    }
    Ok(())
}

/// Warm-up frames' times (ms): up to [`WARM_UP_FRAMES`], fewer once they
/// have taken [`ROUND_BUDGET_MS`] (a frame that slow is warm after one).
fn warm_up(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: BlendLayers<'_>,
    size: (u32, u32),
) -> Result<Vec<f64>, GpuError> {
    let mut times = Vec::with_capacity(WARM_UP_FRAMES);
    while times.len() < WARM_UP_FRAMES && times.iter().sum::<f64>() < ROUND_BUDGET_MS {
        times.extend(frames(offscreen, scene, mask, size, 0, 1)?.times);
    }
    Ok(times)
}

/// How many frames of `estimate_ms` each fit [`ROUND_BUDGET_MS`] (1 to [`FRAMES_PER_ROUND`]).
fn frames_within_budget(estimate_ms: f64) -> usize {
    let fit = ROUND_BUDGET_MS / estimate_ms.max(1e-3);
    (fit.floor() as usize).clamp(1, FRAMES_PER_ROUND)
}

/// Runs `timing` with shadow maps redrawn every frame (as when a light moves).
fn without_shadow_cache<T>(
    offscreen: &mut OffscreenRenderer,
    timing: impl FnOnce(&mut OffscreenRenderer) -> Result<(T, Clock), GpuError>,
) -> Result<(T, Clock), GpuError> {
    offscreen.renderer.set_shadow_cache(false);
    let timed = timing(offscreen);
    offscreen.renderer.set_shadow_cache(true);
    timed
}

/// Frames timed: each one's time (ms), the whole process's CPU time for
/// each (ms; empty where the system does not say), and the clock.
struct Timed {
    times: Vec<f64>,
    cpu: Vec<f64>,
    clock: Clock,
}

/// `count` frames of `scene` at `size` timed after `warm` untimed ones.
fn frames(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: BlendLayers<'_>,
    size: (u32, u32),
    warm: usize,
    count: usize,
) -> Result<Timed, GpuError> {
    let mut timed = Timed { times: Vec::with_capacity(count), cpu: Vec::with_capacity(count), clock: Clock::WallClock };
    for frame in 0..warm + count {
        // A new camera angle each frame, so every frame really draws.
        let mut s = scene.clone();
        s.camera.yaw_deg += (frame % 2) as f32 * 1e-3;
        // The process's CPU clock is read around timed frames only.
        let before = (frame >= warm).then(process_cpu).flatten();
        let t = offscreen.time_frame(&s, mask, size)?;
        let spent = before.and_then(|a| Some(process_cpu()?.saturating_sub(a)));
        if frame >= warm {
            timed.clock = if t.gpu.is_some() { Clock::GpuTimestamps } else { Clock::WallClock };
            timed.times.push(t.gpu.unwrap_or(t.wall).as_secs_f64() * 1e3);
            timed.cpu.extend(spent.map(|d| d.as_secs_f64() * 1e3));
        }
    }
    Ok(timed)
}

/// The CPU time every thread of this process has run, those that have
/// ended included (the process's CPU clock, in nanoseconds); None where the
/// system does not keep one. Summing the live threads' own clocks instead
/// would lose a thread that ends between two reads: another test's renderer
/// dropped mid-frame made a frame cost nothing.
pub fn process_cpu() -> Option<std::time::Duration> {
    #[cfg(unix)]
    {
        let t = rustix::time::clock_gettime(rustix::time::ClockId::ProcessCPUTime);
        let (secs, nanos) = (u64::try_from(t.tv_sec).ok()?, u32::try_from(t.tv_nsec).ok()?);
        Some(std::time::Duration::new(secs, nanos))
    }
    #[cfg(not(unix))]
    None
}
