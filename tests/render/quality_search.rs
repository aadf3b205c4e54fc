//! The quality search: the configuration it chooses meets its error target
//! against the f64 reference, is at least as cheap as the best single-setting
//! ladder level that meets the same target, stays within a time budget; the
//! reference's own error is reported; `bench --target-flip` writes a
//! configuration that `render --quality` applies, and a bad one is refused
//! naming the file and the field.

use crate::support::phongmix;

use phongmix::accuracy::search::{self, Goal, SearchResult};
use phongmix::accuracy::{ReferenceMemo, ladder};
use phongmix::mask::BlendMask;
use phongmix::scene::Scene;

const SIZE: (u32, u32) = (160, 120);

/// A search of the default scene, with the memo it kept its reference in.
fn run_kept(goal: Goal) -> (SearchResult, Scene, BlendMask, ReferenceMemo) {
    let mut offscreen = crate::support::offscreen();
    let (scene, mask) = (Scene::default(), BlendMask::default());
    let mut memo = ReferenceMemo::default();
    let found = search::search(&mut offscreen, &scene, &mask, (SIZE, goal), &mut memo, &mut |_, _, _| true).unwrap();
    (found, scene, mask, memo)
}

#[test]
fn the_chosen_configuration_meets_its_target_and_beats_every_single_setting_level() {
    let target = 0.03;
    let (found, scene, mask, mut memo) = run_kept(Goal::TargetFlip(target));
    // A ladder run after it on the same scene takes the search's reference and floor.
    let mut offscreen = crate::support::offscreen();
    let (levels, _) = ladder::levels(&scene, offscreen.renderer.supports_f16());
    let (_, floor) =
        ladder::run_with_floor(&mut offscreen, &scene, &mask, SIZE, &levels[..1], &mut memo, &mut |_, _, _| true)
            .unwrap();
    assert_eq!((memo.computed(), floor), (1, found.floor), "one reference for the search and the ladder");
    let chosen = &found.results[found.chosen.expect("a choice")];
    println!(
        "chosen {} FLIP {:.4} {:.2} ms of {} measured",
        chosen.level.name,
        chosen.flip_mean,
        chosen.time_ms,
        found.results.len()
    );
    assert!(found.met && chosen.flip_mean <= target, "{}: {}", chosen.level.name, chosen.flip_mean);
    // Measured again from scratch, the configuration applied to the scene
    // still meets the target against the reference.
    let mut offscreen = crate::support::offscreen();
    let reference = ladder::reference_image(&scene, &mask, SIZE).unwrap();
    let again = search::error_of(&mut offscreen, &scene, &mask, &reference, &chosen.level).unwrap();
    assert!(again.flip_mean <= target, "re-rendered: {}", again.flip_mean);
    // The combined search explored beyond the single-setting levels …
    assert!(found.results.len() > found.single_levels, "no combined configuration was measured");
    let combined = &found.results[found.single_levels..];
    assert!(combined.iter().any(|r| r.level.dimension == ladder::Dimension::Combined));
    // … and is at least as cheap as the best single-setting level that meets the target.
    let single_best = found.results[..found.single_levels]
        .iter()
        .filter(|r| r.flip_mean <= target)
        .map(|r| r.time_ms)
        .fold(f64::INFINITY, f64::min);
    assert!(chosen.time_ms <= single_best, "{} ms against the best single level's {single_best} ms", chosen.time_ms);
    // The reference's own error is reported, and it is below what the search reached.
    assert!(found.floor.flip_mean.is_finite() && found.floor.flip_mean > 0.0);
    assert!(found.floor.flip_mean < chosen.flip_mean, "floor {} ≥ chosen {}", found.floor.flip_mean, chosen.flip_mean);
    // Every measured configuration's error is bounded below by nothing better than 0.
    assert!(found.results.iter().all(|r| (0.0..=1.0).contains(&r.flip_mean) && r.time_ms > 0.0));
}

#[test]
fn a_time_budget_gets_the_most_accurate_configuration_that_fits() {
    // Three searches of one scene on one renderer, sharing its reference (as the editor's do).
    let mut offscreen = crate::support::offscreen();
    let (scene, mask) = (Scene::default(), BlendMask::default());
    let mut memo = ReferenceMemo::default();
    let mut run =
        |goal| search::search(&mut offscreen, &scene, &mask, (SIZE, goal), &mut memo, &mut |_, _, _| true).unwrap();
    let probe = run(Goal::TargetFlip(1.0));
    let cheapest = probe.results.iter().map(|r| r.time_ms).fold(f64::INFINITY, f64::min);
    let budget = cheapest * 3.0;
    let found = run(Goal::BudgetMs(budget));
    let chosen = &found.results[found.chosen.unwrap()];
    assert!(found.met && chosen.time_ms <= budget, "{} ms over {budget}", chosen.time_ms);
    for r in found.results.iter().filter(|r| r.time_ms <= budget) {
        assert!(chosen.flip_mean <= r.flip_mean, "{} is more accurate within the budget", r.level.name);
    }
    // An impossible target is reported as not met, with the closest configuration.
    let unreachable = run(Goal::TargetFlip(1e-6));
    assert!(!unreachable.met && unreachable.chosen.is_some());
    assert_eq!(memo.computed(), 1, "one reference for the three searches");
}

#[test]
fn bench_writes_a_configuration_that_render_applies_and_a_bad_one_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bench");
    let result = phongmix()
        .args(["bench", "--preset", "glossy-sphere", "--size", "96x72", "--target-flip", "0.05", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&result.stdout);
    assert!(result.status.success(), "{}", String::from_utf8_lossy(&result.stderr));
    assert!(stdout.contains("Goal: FLIP ≤ 0.05") && stdout.contains("Reference floor: FLIP"), "{stdout}");
    assert!(stdout.contains("Chosen (meets the goal)"), "{stdout}");
    let quality = out.join("quality.ron");
    let file = phongmix::preset::load_quality(&quality).unwrap();
    assert!(file.chosen_for.contains("FLIP ≤ 0.05"), "{}", file.chosen_for);
    let png = dir.path().join("q.png");
    let render = phongmix()
        .args(["render", "--preset", "glossy-sphere", "--size", "64x48", "--quality"])
        .arg(&quality)
        .arg("--out")
        .arg(&png)
        .output()
        .unwrap();
    assert!(render.status.success(), "{}", String::from_utf8_lossy(&render.stderr));
    assert!(String::from_utf8_lossy(&render.stdout).contains("quality from"));
    assert_eq!(image::open(&png).unwrap().width(), 64);

    let text = std::fs::read_to_string(&quality).unwrap();
    let broken = dir.path().join("broken.ron");
    let msaa = regex_free_replace(&text, "msaa: ", "msaa: 3, // was ");
    std::fs::write(&broken, msaa).unwrap();
    let refused = phongmix()
        .args(["render", "--size", "32x24", "--quality"])
        .arg(&broken)
        .arg("--out")
        .arg(dir.path().join("x.png"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(!refused.status.success() && stderr.contains("broken.ron") && stderr.contains("quality.msaa"), "{stderr}");
    // A file written by a newer phongmix is refused as such, at its version.
    let newer = dir.path().join("newer.ron");
    std::fs::write(&newer, regex_free_replace(&text, "version: 1", "version: 999")).unwrap();
    let message = phongmix::preset::load_quality(&newer).unwrap_err().to_string();
    assert!(
        message.contains("newer.ron") && message.contains("format version 999 is newer than this phongmix supports"),
        "{message}"
    );
    assert!(
        phongmix::preset::load_quality(&dir.path().join("missing.ron"))
            .unwrap_err()
            .to_string()
            .contains("missing.ron")
    );
}

/// `text` with the first `from` replaced by `to`.
fn regex_free_replace(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{text}");
    text.replacen(from, to, 1)
}
