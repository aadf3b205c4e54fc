//! The Accuracy window: the ladder runs in the background while the editor
//! keeps drawing frames, can be cancelled, and a level applies with a click.

use std::time::{Duration, Instant};

use crate::support::editor::{editor, settle};
use egui_kittest::kittest::Queryable;
use phongmix::accuracy::ladder;
use phongmix::scene::Scene;

type Editor = egui_kittest::Harness<'static, phongmix::ui::EditorApp>;

/// Steps the editor every 100 ms while its measurement runs in the
/// background (the window's progress repaints about that often; more
/// frames would only take the cores from the measurement), calling
/// `each` with the step's time after every step; fails after `limit`.
fn while_running(harness: &mut Editor, limit: Duration, mut each: impl FnMut(&mut Editor, Duration)) {
    let start = Instant::now();
    while harness.state().accuracy().is_running() {
        assert!(start.elapsed() < limit, "the measurement finishes within {limit:?}");
        let step = Instant::now();
        harness.step();
        each(harness, step.elapsed());
        std::thread::sleep(Duration::from_millis(100));
    }
}

fn open_window(harness: &mut Editor) {
    harness.get_by_label("View").click();
    harness.run();
    harness.get_by_label("Accuracy ladder").click();
    settle(harness);
}

#[test]
fn the_ladder_runs_in_the_background_and_a_level_applies() {
    let mut harness = editor();
    open_window(&mut harness);
    harness.get_by_label("Measure the quality ladder").click();
    harness.step();
    assert!(harness.state().accuracy().is_running());
    let mut frames = 0;
    while_running(&mut harness, Duration::from_secs(300), |_, step| {
        assert!(step < Duration::from_secs(2), "the UI keeps drawing while it measures");
        frames += 1;
    });
    settle(&mut harness);
    assert!(frames > 5, "frames were drawn during the run ({frames})");
    let supports_f16 = crate::support::offscreen().renderer.supports_f16();
    let (levels, skipped) = ladder::levels(&Scene::default(), supports_f16);
    for reason in &skipped {
        println!("level skipped: {reason}");
    }
    let results = harness.state().accuracy().results().to_vec();
    assert_eq!(results.len(), levels.len(), "every level of this adapter was measured");
    let shot = harness.render().expect("render");
    shot.save(crate::support::artifact_dir().join("accuracy-window.png")).expect("save");
    // Every level measured has its row on screen without scrolling (the
    // ones that draw the same frames as another are that row's), and a
    // point names its level on hover.
    let screen = harness.ctx.content_rect();
    for r in results.iter().filter(|r| r.same_as.is_none()) {
        let row = harness.get_by_label(&format!("Apply {}", r.level.name)).rect();
        assert!(screen.contains_rect(row), "{} is visible: {row:?} in {screen:?}", r.level.name);
    }
    harness.get_by_label("Apply tessellation 256×16").click_accesskit();
    settle(&mut harness);
    assert_eq!(harness.state().scene().shape.resolution(), (256, 16));
    harness.get_by_label("Apply mask anisotropic 16×").click_accesskit();
    settle(&mut harness);
    assert_eq!(harness.state().scene().quality.mask_filter, phongmix::scene::MaskFilter::Anisotropic16);
    let before = crate::support::editor::viewport_pixels(&mut harness);
    harness.get_by_label("Show the error map over the viewport").click();
    settle(&mut harness);
    assert_eq!(harness.state().accuracy().overlay_level(), Some(0), "the first level's map is shown");
    harness.get_by_label("FLIP 0"); // with its colour scale
    let after = crate::support::editor::viewport_pixels(&mut harness);
    let changed = before.pixels().zip(after.pixels()).filter(|(a, b)| a != b).count();
    // (The window, 20 rows tall, lies over the upper two thirds of the view.)
    assert!(changed > (after.width() * after.height() / 5) as usize, "the map covers the viewport ({changed} px)");
    // Applying levels changes only the quality: the results still describe the scene.
    assert!(harness.query_by_label("The scene or the view changed since this run.").is_none());
    // Turning the view makes them an earlier view's: the map goes with it.
    harness.state_mut().scene_mut().camera.yaw_deg += 10.0;
    settle(&mut harness);
    harness.get_by_label("The scene or the view changed since this run.");
    harness.get_by_label("Measure again");
    assert_eq!(harness.state().accuracy().overlay_level(), None, "a map of an earlier view is not left on the view");
    // Back to the measured view, the map can be shown again; closing the window takes it away.
    harness.state_mut().scene_mut().camera.yaw_deg -= 10.0;
    settle(&mut harness);
    harness.get_by_label("Show the error map over the viewport").click();
    settle(&mut harness);
    assert_eq!(harness.state().accuracy().overlay_level(), Some(0));
    harness.state_mut().session_mut().show_accuracy = false;
    settle(&mut harness);
    assert_eq!(harness.state().accuracy().overlay_level(), None, "the map goes with the window");
}

#[test]
fn a_run_can_be_cancelled() {
    let mut harness = editor();
    open_window(&mut harness);
    harness.get_by_label("Measure the quality ladder").click();
    harness.step();
    harness.step();
    harness.get_by_label("Cancel").click();
    while_running(&mut harness, Duration::from_secs(60), |_, _| {});
    let (levels, _) = ladder::levels(&Scene::default(), true);
    assert!(harness.state().accuracy().results().len() < levels.len(), "stopped early");
}

#[test]
fn auto_quality_applies_its_choice_as_one_undo_step_and_says_when_it_is_stale() {
    let mut harness = editor();
    open_window(&mut harness);
    let before = harness.state().scene().clone();
    harness.get_by_label("Find and apply").click();
    harness.step();
    assert!(harness.state().accuracy().is_running(), "the search runs in the background");
    while_running(&mut harness, Duration::from_secs(300), |_, _| {});
    settle(&mut harness);
    let choice = harness.state().auto_choice().expect("a choice").clone();
    println!("chose {} (FLIP {:.4}, {:.2} ms)", choice.name, choice.flip_mean, choice.time_ms);
    assert!(choice.met && choice.flip_mean <= 0.02, "{choice:?}");
    let applied = harness.state().scene().clone();
    let chosen = harness.state().accuracy().results().iter().find(|r| r.level.name == choice.name).unwrap();
    assert_eq!(applied, chosen.level.apply(&before), "the scene has the chosen configuration");
    assert_ne!(applied, before, "the default settings are not the cheapest that meet 0.02");
    harness.get_by_label_contains("Applied, meets");
    assert!(!harness.state().auto_choice_is_stale(), "nothing changed since the search");
    harness.state_mut().undo();
    settle(&mut harness);
    assert_eq!(harness.state().scene().quality, before.quality, "one undo step takes the choice back");
    assert_eq!(harness.state().scene().shape, before.shape);
    harness.state_mut().redo();
    settle(&mut harness);
    assert_eq!(harness.state().scene().quality, applied.quality);
    // Moving the view a little keeps the choice; a new material makes it stale.
    harness.state_mut().scene_mut().camera.yaw_deg += 3.0;
    settle(&mut harness);
    assert!(!harness.state().auto_choice_is_stale());
    harness.state_mut().scene_mut().materials[0].shininess = 5.0;
    settle(&mut harness);
    assert!(harness.state().auto_choice_is_stale());
    harness.get_by_label_contains("changed enough since");
}

#[test]
fn an_unreachable_target_offers_the_closest_and_leaves_the_scene_as_it_was() {
    let mut harness = editor();
    // A goal no configuration meets makes the search measure every one it
    // can reach. What this test holds is how the window handles such a
    // goal, not the search itself (tests/render/quality_search.rs): the
    // glossy plane, with no tessellation axis, reaches 32 configurations
    // where the default tube reaches 45 (7 s for this test instead of 19).
    assert!(harness.state_mut().open_built_in_preset("glossy-plane"));
    settle(&mut harness);
    open_window(&mut harness);
    let before = harness.state().scene().clone();
    let ctx = harness.ctx.clone();
    harness.state_mut().find_quality_for_flip(&ctx, 1e-6);
    let mut counted = false;
    while_running(&mut harness, Duration::from_secs(300), |harness, _| {
        counted |= harness.query_by_label_contains("of at most").is_some();
    });
    settle(&mut harness);
    assert!(counted, "progress counts the renders against at most how many there will be");
    let choice = harness.state().auto_choice().expect("the closest is named").clone();
    assert!(!choice.met);
    assert_eq!(harness.state().scene(), &before, "a configuration that misses the goal is never applied unasked");
    harness.get_by_label_contains("not applied");
    harness.get_by_label("Apply it anyway").click();
    settle(&mut harness);
    assert_ne!(harness.state().scene(), &before, "applied when asked");
    harness.get_by_label_contains("applied as you asked");
}
