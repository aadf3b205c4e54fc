//! The frame cache (the window kept between frames, redrawn only where a
//! frame changed): a run of edits, hovers, menus and orbits drawn in part
//! gives the same pixels as the same run drawn whole, and a hover redraws
//! a sliver of the window, not all of it.

use crate::support::editor::editor;
use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use image::RgbaImage;
use phongmix::ui::EditorApp;

/// The same editor twice: redrawn in part (the default) and whole. The
/// first never falls back to a whole redraw when a frame's areas cover most
/// of the window, so a missing area (a texture re-uploaded in place beside
/// a changed viewport) shows as stale pixels instead of being painted over.
fn pair() -> [Harness<'static, EditorApp>; 2] {
    let mut partial = editor();
    partial.state_mut().set_whole_window_share(2.0);
    let mut whole = editor();
    whole.state_mut().set_partial_redraws(false);
    [partial, whole]
}

/// Pixels of `a` and `b` that differ at all, outside the status bar's
/// frame-time label (the time each harness measured).
fn differing_pixels(harness: &Harness<'static, EditorApp>, a: &RgbaImage, b: &RgbaImage) -> usize {
    let ppp = harness.ctx.pixels_per_point();
    let timing = harness.query_by_label_contains("ms (CPU)").map(|node| node.rect().expand(2.0) * ppp);
    let skip = |x: u32, y: u32| timing.is_some_and(|r| r.contains(egui::pos2(x as f32, y as f32)));
    a.enumerate_pixels().filter(|&(x, y, p)| !skip(x, y) && *p != *b.get_pixel(x, y)).count()
}

/// Runs `step` on both editors, renders them and compares.
fn same_pixels(
    pair: &mut [Harness<'static, EditorApp>; 2],
    what: &str,
    step: impl Fn(&mut Harness<'static, EditorApp>),
) {
    for harness in pair.iter_mut() {
        step(harness);
    }
    let images = pair.each_mut().map(|h| h.render().unwrap_or_else(|e| panic!("render: {e}")));
    let off = differing_pixels(&pair[0], &images[0], &images[1]);
    assert_eq!(off, 0, "{what}: {off} pixels differ between the frame redrawn in part and whole");
}

#[test]
fn frames_redrawn_in_part_equal_frames_drawn_whole() {
    let mut pair = pair();
    let stats = |h: &Harness<'static, EditorApp>| {
        h.state().frame_cache_stats().unwrap_or_else(|| panic!("the frame cache is on by default"))
    };
    let before = pair.each_ref().map(stats);
    same_pixels(&mut pair, "settled", |h| {
        h.run();
    });
    same_pixels(&mut pair, "hover on a button", |h| {
        h.get_by_label("Copy 0 to 1").hover();
        h.run();
    });
    same_pixels(&mut pair, "material edit", |h| {
        h.get_by_label("Material 1 diffuse red").set_value_accesskit(1.0);
        h.run();
    });
    same_pixels(&mut pair, "menu open", |h| {
        h.get_by_label("View").click();
        h.run();
    });
    same_pixels(&mut pair, "menu closed", |h| {
        h.get_by_label("View").click();
        h.run();
    });
    same_pixels(&mut pair, "mask tab", |h| {
        h.get_by_label("Mask").click();
        h.run();
    });
    // Inverting replaces the mask: its images are made anew (new ids).
    same_pixels(&mut pair, "mask inverted", |h| {
        h.get_by_label("Paint the pattern (repeats)").click();
        h.run();
        h.get_by_label("Invert").click();
        h.run();
    });
    // A stroke re-uploads the stroke's rectangle of the mask's images in
    // place (their ids stay): on the canvas the brush outline's own damage
    // covers it, but the left panel's thumbnail changes only by the upload.
    same_pixels(&mut pair, "stroke on the canvas", |h| {
        let canvas = h.get_by_label("Mask canvas").rect();
        let (from, to) = (canvas.center() - egui::vec2(40.0, 10.0), canvas.center() + egui::vec2(40.0, 10.0));
        crate::support::editor::drag(h, from, to);
        h.hover_at(canvas.right_bottom() + egui::vec2(30.0, 30.0));
        h.run();
    });
    same_pixels(&mut pair, "orbit", |h| {
        let centre = h.get_by_label("3D viewport").rect().center();
        h.hover_at(centre);
        h.drag_at(centre);
        for k in 1..=4 {
            h.hover_at(centre + egui::vec2(12.0 * k as f32, 4.0));
            h.step();
        }
        h.drop_at(centre + egui::vec2(48.0, 16.0));
        h.run();
    });
    let [partial, whole] = [0, 1].map(|i| {
        let now = stats(&pair[i]);
        (now.frames - before[i].frames, now.whole - before[i].whole)
    });
    assert_eq!(whole.0, whole.1, "switched to whole redraws, every frame is whole");
    assert!(partial.1 * 2 < partial.0, "most frames are redrawn in part: {partial:?} (frames, whole)");
}

#[test]
fn a_hover_redraws_a_sliver_of_the_window() {
    let mut harness = editor();
    harness.get_by_label("Copy 0 to 1").hover();
    harness.step();
    let Some(stats) = harness.state().frame_cache_stats() else { panic!("the frame cache is on by default") };
    assert!(stats.last_share > 0.0, "the hovered button is redrawn");
    assert!(stats.last_share < 0.05, "a hover redraws {:.1} % of the window", 100.0 * stats.last_share);
    // egui's second frame after the event changes nothing (but the status
    // bar's frame time): next to nothing is redrawn.
    harness.step();
    let Some(stats) = harness.state().frame_cache_stats() else { panic!("the frame cache is on by default") };
    assert!(stats.last_share < 0.01, "an unchanged frame redraws {:.1} %", 100.0 * stats.last_share);
}
