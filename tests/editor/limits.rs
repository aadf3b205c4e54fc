//! A mesh over the memory budget in the editor: the whole message in the
//! banner, the last good mesh stays on screen with its counts, and the
//! banner goes once the shape fits again. (In a process of its own: the
//! memory budget is process-wide.)

use crate::support::editor::{editor, settle, viewport_pixels};
use egui_kittest::kittest::Queryable;
use phongmix::scene::{Shape, Tube};

#[test]
fn a_mesh_over_the_budget_keeps_the_last_one_on_screen_and_says_why_in_full() {
    let name = "a_mesh_over_the_budget_keeps_the_last_one_on_screen_and_says_why_in_full";
    crate::support::in_own_process(&crate::support::test_path(module_path!(), name), over_the_budget);
}

fn over_the_budget() {
    phongmix::budget::set_limit(256 << 20);
    let mut harness = editor();
    let blue = |image: &image::RgbaImage| image.pixels().filter(|p| p.0[2] > 150 && p.0[0] < 80).count();
    let before = blue(&viewport_pixels(&mut harness));
    harness.get_by_label_contains("On screen: 19833 vertices");
    let huge = Shape::Tube(Tube { segments_along: 8192, segments_around: 8192, ..Tube::default() });
    harness.state_mut().scene_mut().shape = huge;
    settle(&mut harness);
    let banner = harness.state().banner().expect("a message").clone();
    assert!(banner.is_error, "{banner:?}");
    assert!(banner.message.contains("9.0 GiB") && banner.message.contains("stays on screen"), "{}", banner.message);
    harness.get_by_label(&banner.message); // shown whole, not cut into the status bar
    // (The banner lies over the bottom of the view; the view keeps its size.)
    let after = blue(&viewport_pixels(&mut harness));
    assert!(after * 10 > before * 8, "the last good mesh is still drawn: {before} → {after} blue pixels");
    harness.get_by_label_contains("On screen: 19833 vertices"); // the counts of what is drawn

    // A window resize redraws the same mesh, not a black view.
    harness.set_size(eframe::egui::vec2(1000.0, 700.0));
    settle(&mut harness);
    let resized = blue(&viewport_pixels(&mut harness));
    assert!(resized * 10 > before * 6, "the tube is still drawn after a resize: {resized} blue pixels");

    harness.state_mut().scene_mut().shape = Shape::Tube(Tube { segments_along: 300, ..Tube::default() });
    settle(&mut harness);
    assert_eq!(harness.state().banner(), None, "the message goes when the shape fits");
}
