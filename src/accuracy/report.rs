//! The ladder's results as `results.csv`, `report.md` and `accuracy.png`
//! (error against time, with the Pareto front).

use std::fmt::Write as _;

use plotters::prelude::*;

use super::ladder::{Clock, LevelResult, pareto_front};

/// Plot size in pixels.
const PLOT_SIZE: (u32, u32) = (960, 640);

fn clock_name(clock: Clock) -> &'static str {
    match clock {
        Clock::GpuTimestamps => "gpu-timestamps",
        Clock::WallClock => "wall-clock",
    }
}

fn cheapest(results: &[LevelResult]) -> f64 {
    results.iter().map(|r| r.time_ms).fold(f64::INFINITY, f64::min).max(1e-9)
}

/// One CSV row per level (header first), each with the reference's own
/// error (`reference_floor_flip`) beside its own.
pub fn csv(results: &[LevelResult], floor: &super::ImageError) -> String {
    let mut out = String::from(
        "level,dimension,flip_mean,reference_floor_flip,rmse,geometric_error,time_ms,clock,mesh_build_ms,relative_cost,pareto,same_as,flip_edges,flip_highlights,flip_beta,flip_rest,time_spread,cpu_ms\n",
    );
    let (base, front) = (cheapest(results), pareto_front(results));
    for (r, on_front) in results.iter().zip(front) {
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6e}"));
        let _ = writeln!(
            out,
            "{},{:?},{:.6},{:.6},{:.6},{},{:.4},{},{},{:.3},{},{},{},{:.4},{}",
            r.level.name,
            r.level.dimension,
            r.flip_mean,
            floor.flip_mean,
            r.rmse,
            opt(r.geometric_error),
            r.time_ms,
            clock_name(r.clock),
            opt(r.mesh_build_ms),
            r.time_ms / base,
            on_front,
            r.same_as.as_deref().unwrap_or(""),
            r.regions.map_or(",,,".to_owned(), |p| p.map(|v| format!("{v:.6}")).join(",")),
            r.time_spread,
            r.cpu_ms.map_or(String::new(), |c| format!("{c:.4}"))
        );
    }
    out
}

/// The markdown table: level, FLIP (with the reference floor beside it),
/// RMSE, geometric error, time, cost relative to the cheapest.
pub fn markdown(results: &[LevelResult], floor: &super::ImageError, context: &str) -> String {
    let clock = results.first().map_or("no levels", |r| match r.clock {
        Clock::GpuTimestamps => "GPU timestamp queries around the render pass",
        Clock::WallClock => "CPU wall time of submit-and-wait",
    });
    let context = if context.is_empty() { String::new() } else { format!("{context}\n\n") };
    let mut out = format!(
        "{context}Time: median of up to {frames} frames in {rounds} interleaved rounds (each level up to {per_round} frames \
         a round after warm-up, fewer where its frames are slow: about {budget} ms of frames a round), {clock}; ± the spread of the rounds' medians; CPU: the whole process's \
         CPU time per frame, all threads (a software adapter's rasterizer too). \
         Error: against the f64 reference (exact surface, 4×4 samples per pixel). \
         ★ = on the Pareto front (no level is more accurate and not measurably costlier — the cost is the CPU column on a \
         software adapter, else the time; costs within {tolerance} % and FLIP means within {flip_tolerance} % count as equal, \
         so a second run ranks the front the same); \
         a level that draws the same frames as an earlier one is measured once (= that level).\n\n\
         | level | FLIP mean | reference floor | RMSE | geometric error | time (ms) | CPU (ms) | cost × cheapest | mesh build (ms) |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
        rounds = super::timing::ROUNDS,
        per_round = super::timing::FRAMES_PER_ROUND,
        frames = super::timing::ROUNDS * super::timing::FRAMES_PER_ROUND,
        budget = super::timing::ROUND_BUDGET_MS,
        tolerance = super::ladder::TIME_TOLERANCE * 100.0,
        flip_tolerance = super::ladder::FLIP_TOLERANCE * 100.0,
    );
    let (base, front) = (cheapest(results), pareto_front(results));
    for (r, on_front) in results.iter().zip(front) {
        let star = if on_front { " ★" } else { "" };
        let star = match &r.same_as {
            Some(earlier) => format!("{star} (= {earlier})"),
            None => star.to_owned(),
        };
        let geo = r.geometric_error.map_or("–".to_owned(), |g| format!("{g:.2e}"));
        let build = r.mesh_build_ms.map_or("–".to_owned(), |b| format!("{b:.2}"));
        let cpu = r.cpu_ms.map_or("–".to_owned(), |c| format!("{c:.2}"));
        let _ = writeln!(
            out,
            "| {}{star} | {:.4} | {:.4} | {:.4} | {geo} | {:.2} ±{:.0}% | {cpu} | {:.2} | {build} |",
            r.level.name,
            r.flip_mean,
            floor.flip_mean,
            r.rmse,
            r.time_ms,
            r.time_spread * 100.0,
            r.time_ms / base
        );
    }
    out.push_str(&regions_table(results));
    out
}

/// The second table: what each region contributes to each level's FLIP
/// (they sum to it), where the view has a region map.
fn regions_table(results: &[LevelResult]) -> String {
    use super::regions::Region;
    if results.iter().all(|r| r.regions.is_none()) {
        return String::new();
    }
    let names: Vec<&str> = Region::ALL.iter().map(|r| r.label()).collect();
    let mut out = format!(
        "\nWhere the error is: the FLIP mean each region contributes (they sum to the level's): \
         edges are silhouettes and occlusion edges, highlights where the specular terms bring \
         over 0.1 of luminance, β transitions where β changes by over 0.05 to a neighbour.\n\n\
         | level | {} |\n| --- |{}\n",
        names.join(" | "),
        " --- |".repeat(names.len())
    );
    for r in results.iter().filter(|r| r.same_as.is_none()) {
        let Some(parts) = r.regions else { continue };
        let cells: Vec<String> = parts.iter().map(|v| format!("{v:.4}")).collect();
        let _ = writeln!(out, "| {} | {} |", r.level.name, cells.join(" | "));
    }
    out
}

/// Registers the bundled font with plotters (once).
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT);
    });
}

/// Error (FLIP) against time (log scale), one point per level, the Pareto
/// front as a red line with its levels named; PNG bytes.
pub fn plot_png(results: &[LevelResult], title: &str) -> Result<Vec<u8>, String> {
    register_font();
    let (w, h) = PLOT_SIZE;
    let mut pixels = vec![255u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        let max_t = results.iter().map(|r| r.time_ms).fold(1e-3, f64::max) * 1.5;
        let min_t = results.iter().map(|r| r.time_ms).fold(f64::INFINITY, f64::min).max(1e-3) / 1.5;
        let max_e = results.iter().map(|r| f64::from(r.flip_mean)).fold(0.0, f64::max) * 1.15 + 1e-6;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d((min_t..max_t).log_scale(), 0.0..max_e)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("frame time (ms, log scale)")
            .y_desc("FLIP mean vs f64 reference")
            .draw()
            .map_err(|e| e.to_string())?;
        let front = pareto_front(results);
        let mut line: Vec<(f64, f64)> = results
            .iter()
            .zip(&front)
            .filter(|(_, on)| **on)
            .map(|(r, _)| (r.time_ms, f64::from(r.flip_mean)))
            .collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart.draw_series(LineSeries::new(line, RED.stroke_width(2))).map_err(|e| e.to_string())?;
        for (r, on_front) in results.iter().zip(&front) {
            let color = if *on_front { RED } else { BLUE };
            let point = (r.time_ms, f64::from(r.flip_mean));
            chart.draw_series(std::iter::once(Circle::new(point, 5, color.filled()))).map_err(|e| e.to_string())?;
            // Labels only on the front: the dominated levels crowd together (see report.md).
            if *on_front {
                let label = Text::new(format!("  {}", r.level.name), point, ("sans-serif", 14).into_font());
                chart.draw_series(std::iter::once(label)).map_err(|e| e.to_string())?;
            }
        }
        root.present().map_err(|e| e.to_string())?;
    }
    let image = image::RgbImage::from_raw(w, h, pixels).ok_or("plot buffer size")?;
    let mut png = Vec::new();
    image.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).map_err(|e| e.to_string())?;
    Ok(png)
}

/// The line that says how far the reference itself is from converged.
pub fn floor_line(floor: &super::ImageError) -> String {
    format!(
        "Reference floor: FLIP {:.4}, RMSE {:.4} (the 4×4 reference against 8×8 samples per pixel): no setting \
         can be measured as better than this, and errors near it are within the reference's own noise.",
        floor.flip_mean, floor.rmse
    )
}

/// The search's report: the goal, the choice against the scene's own
/// settings, then every configuration measured (as [`markdown`]).
pub fn search_markdown(search: &super::search::SearchResult, scene: &crate::scene::Scene, context: &str) -> String {
    let mut out = format!("{context}\n\nGoal: {}. {}\n\n", search.goal, floor_line(&search.floor));
    let own = search.results.iter().find(|r| r.level.apply(scene) == *scene);
    match search.chosen.map(|k| &search.results[k]) {
        Some(c) => {
            let verdict = if search.met { "meets the goal" } else { "does not meet the goal: the closest measured" };
            let _ = writeln!(
                out,
                "Chosen ({verdict}): **{}** — FLIP {:.4}, {:.2} ms.",
                c.level.name, c.flip_mean, c.time_ms
            );
            if let Some(o) = own {
                let _ = writeln!(
                    out,
                    "The scene's own settings: FLIP {:.4}, {:.2} ms; time saved {:.0} %.",
                    o.flip_mean,
                    o.time_ms,
                    100.0 * (1.0 - c.time_ms / o.time_ms.max(1e-9))
                );
            }
        }
        None => out.push_str("Nothing was measured.\n"),
    }
    let _ = writeln!(
        out,
        "\n{} configurations measured: the ladder's {} single-setting levels, then coordinate descent from the \
         cheapest configuration.\n",
        search.results.len(),
        search.single_levels
    );
    out.push_str(&markdown(&search.results, &search.floor, ""));
    out
}
