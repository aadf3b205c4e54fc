//! `phongmix bench`: the quality ladder, or with a goal the quality search,
//! with a progress bar; writes the reports (and the chosen configuration).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use phongmix::accuracy::ladder::{self, LevelResult};
use phongmix::accuracy::report;
use phongmix::accuracy::search::{self, Goal};
use phongmix::accuracy::{ImageError, ReferenceMemo};
use phongmix::fsio::{self, shown};
use phongmix::gpu::OffscreenRenderer;
use phongmix::mask::BlendLayers;
use phongmix::preset::{QUALITY_FILE_VERSION, QualityFile};
use phongmix::scene::Scene;

fn progress_bar(length: usize) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(length as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// A run's `progress(done, total, name)` shown on `bar` (never cancels).
fn shown_on(bar: &indicatif::ProgressBar) -> impl FnMut(usize, usize, &str) -> bool + '_ {
    |done, total, name| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
        bar.set_message(name.to_owned());
        true
    }
}

/// The ladder (no goal) or the search for `goal` on a preset (default: the seed's tube).
pub fn bench(preset_path: Option<&Path>, size: (u32, u32), out: &Path, goal: Option<Goal>) -> Result<()> {
    let (scene, mask, paint) = crate::cli_scene::load(preset_path)?;
    let layers = BlendLayers { pattern: &mask, paint: paint.as_ref() };
    std::fs::create_dir_all(out.join("flip")).with_context(|| format!("cannot create `{}`", shown(out)))?;
    for name in ["results.csv", "report.md", "accuracy.png", "quality.ron"] {
        fsio::resolve_destination(&out.join(name))?;
    }
    let mut offscreen = OffscreenRenderer::new()?;
    let scene_name = preset_path.map_or("the default scene (seed tube)".to_owned(), shown);
    let context =
        format!("Quality {{}} of {scene_name} at {}×{} on {}.", size.0, size.1, offscreen.context.adapter_summary());
    let Measured { results, md, floor, quality } = match goal {
        None => ladder_report(&mut offscreen, &scene, layers, size, &context.replace("{}", "ladder"))?,
        Some(goal) => search_report(&mut offscreen, &scene, layers, size, goal, &context.replace("{}", "search"))?,
    };
    let mut files = reports(&results, &floor, &md)?;
    if let Some(q) = &quality {
        files.push(("quality.ron".to_owned(), q.to_text()?.into_bytes()));
    }
    let files: Vec<(PathBuf, Vec<u8>)> = files.into_iter().map(|(name, bytes)| (out.join(name), bytes)).collect();
    crate::write_set(&files)?;
    let also = if quality.is_some() { ", quality.ron" } else { "" };
    println!("{md}\nwrote {}/results.csv, report.md, accuracy.png{also} and flip/", shown(out));
    Ok(())
}

/// What a bench run measured and reports.
struct Measured {
    results: Vec<LevelResult>,
    md: String,
    floor: ImageError,
    /// The chosen configuration (a search only).
    quality: Option<QualityFile>,
}

fn ladder_report(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    layers: BlendLayers<'_>,
    size: (u32, u32),
    context: &str,
) -> Result<Measured> {
    let (levels, skipped) = ladder::levels(scene, offscreen.renderer.supports_f16());
    for reason in &skipped {
        eprintln!("skipped: {reason}");
    }
    let bar = progress_bar(0);
    let (results, floor) = ladder::run_with_floor(
        offscreen,
        scene,
        layers,
        size,
        &levels,
        &mut ReferenceMemo::default(),
        &mut shown_on(&bar),
    )?;
    bar.finish_with_message("done");
    let mut md = report::markdown(&results, &floor, &format!("{context}\n\n{}", report::floor_line(&floor)));
    for reason in &skipped {
        md.push_str(&format!("\nSkipped: {reason}.\n"));
    }
    Ok(Measured { results, md, floor, quality: None })
}

fn search_report(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    layers: BlendLayers<'_>,
    size: (u32, u32),
    goal: Goal,
    context: &str,
) -> Result<Measured> {
    let bar = progress_bar(0);
    bar.set_message("f64 reference (4×4 and 8×8 samples per pixel)");
    let found =
        search::search(offscreen, scene, layers, (size, goal), &mut ReferenceMemo::default(), &mut shown_on(&bar))?;
    bar.finish_with_message("done");
    let md = report::search_markdown(&found, scene, context);
    let quality = found.chosen.map(|k| {
        let c = &found.results[k];
        let verdict = if found.met { "meets" } else { "closest to" };
        QualityFile {
            version: QUALITY_FILE_VERSION,
            chosen_for: format!(
                "{verdict} {goal} at {}×{}: FLIP {:.4}, {:.2} ms ({}); reference floor FLIP {:.4}",
                size.0, size.1, c.flip_mean, c.time_ms, c.level.name, found.floor.flip_mean
            ),
            quality: c.level.quality,
            resolution: c.level.resolution,
        }
    });
    Ok(Measured { results: found.results, md, floor: found.floor, quality })
}

/// results.csv, report.md, accuracy.png and one FLIP map per result, by file name.
fn reports(results: &[LevelResult], floor: &ImageError, md: &str) -> Result<Vec<(String, Vec<u8>)>> {
    let plot = report::plot_png(results, "phongmix quality").map_err(|e| anyhow::anyhow!(e))?;
    let mut files = vec![
        ("results.csv".to_owned(), report::csv(results, floor).into_bytes()),
        ("report.md".to_owned(), md.as_bytes().to_vec()),
        ("accuracy.png".to_owned(), plot),
    ];
    for (k, r) in results.iter().enumerate() {
        let name = format!("flip/{:02}-{}.png", k + 1, r.level.name.replace([' ', '×', '/', '·'], "_"));
        let mut png = Vec::new();
        r.flip_map.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)?;
        files.push((name, png));
    }
    Ok(files)
}
