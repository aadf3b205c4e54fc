//! Painting in the editor through egui_kittest: the pattern on the 2D
//! canvas, and the surface's paint layer directly on the model; both show in
//! the viewport in the same frame. A stroke on the paint layer shows once,
//! where it was painted; the same stroke on the tiled pattern everywhere.

use crate::support::editor::{drag, editor, settle, viewport_pixels};
use eframe::egui;
use egui_kittest::kittest::Queryable;
use image::RgbaImage;

fn red_pixels(image: &RgbaImage) -> usize {
    image.pixels().filter(|p| p.0[0] > 150 && p.0[1] < 90 && p.0[2] < 90).count()
}

type Editor = egui_kittest::Harness<'static, phongmix::ui::EditorApp>;

/// With the button held, moves from `from` to `to` in eight steps and releases.
fn move_to(harness: &mut Editor, from: egui::Pos2, to: egui::Pos2) {
    for k in 1..=8 {
        harness.hover_at(from + (to - from) * (k as f32 / 8.0));
        harness.step();
    }
    harness.drop_at(to);
    harness.step();
}

#[test]
fn dragging_on_the_canvas_paints_the_mask_and_the_viewport_in_that_frame() {
    let mut harness = editor();
    harness.get_by_label("Mask").click();
    settle(&mut harness);
    harness.get_by_label("Paint the pattern (repeats)").click();
    settle(&mut harness);
    harness.get_by_label("Brush value").set_value_accesskit(0.0);
    harness.get_by_label("Brush radius").set_value_accesskit(24.0);
    settle(&mut harness);
    let before_mask = harness.state().mask().clone();
    let before = viewport_pixels(&mut harness);
    assert_eq!(before_mask.texel(128, 140), 1.0, "the star's middle is material 1");
    harness.get_by_label("Mask canvas").scroll_to_me();
    settle(&mut harness);
    let canvas = harness.get_by_label("Mask canvas").rect();
    let (from, to) = (
        canvas.center() - egui::vec2(canvas.width() * 0.2, 0.0),
        canvas.center() + egui::vec2(canvas.width() * 0.2, 0.0),
    );
    // Mouse to updated frame: the frame in which the first stamp lands in the
    // mask (once egui recognizes the drag) already shows it in the viewport.
    harness.hover_at(from);
    harness.drag_at(from);
    harness.step();
    let mut at = from;
    while harness.state().mask() == &before_mask {
        assert!(at.x < to.x, "the drag never painted");
        at += egui::vec2(3.0, 0.0);
        harness.hover_at(at);
        harness.step();
    }
    assert!(viewport_pixels(&mut harness) != before, "the first stamp shows in the frame that painted it");
    let uploads_before = harness.state().render_stats().expect("wgpu viewport");
    move_to(&mut harness, at, to);
    let uploads = harness.state().render_stats().expect("wgpu viewport");
    let (count, bytes) = (
        uploads.mask_uploads - uploads_before.mask_uploads,
        uploads.mask_bytes_uploaded - uploads_before.mask_bytes_uploaded,
    );
    assert!(
        count > 0 && bytes < count * 256 * 256 * 2 / 4,
        "each frame uploads only the stroke's rectangle ({bytes} bytes in {count} uploads)"
    );
    let after = viewport_pixels(&mut harness);
    let mask = harness.state().mask().clone();
    assert_eq!(mask.texel(128, 128), 0.0, "painted to material 0 under the stroke");
    assert_eq!(mask.texel(250, 250), before_mask.texel(250, 250), "untouched far away");
    assert!(red_pixels(&after) < red_pixels(&before), "the viewport lost red where the stars were painted over");

    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(&mut harness);
    assert_eq!(harness.state().mask(), &before_mask, "Ctrl+Z undoes the stroke exactly");
    assert!(!harness.state().is_dirty(), "undone back to the saved state: nothing to save");
    assert_eq!(viewport_pixels(&mut harness), before, "and the image with it");
    harness.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
    settle(&mut harness);
    assert_eq!(harness.state().mask(), &mask, "Ctrl+Shift+Z redoes it");
}

#[test]
fn dragging_on_the_model_paints_the_surface_there() {
    let mut harness = editor();
    harness.get_by_label("Mask").click();
    settle(&mut harness);
    harness.get_by_label("Paint on the model").click();
    harness.get_by_label("Brush radius").set_value_accesskit(40.0);
    settle(&mut harness);
    let yaw = harness.state().scene().camera.yaw_deg;
    let (_, after, (px, py), at) = stroke_on_blue(&mut harness, 2.0);
    let p = after.get_pixel(px, py).0;
    assert!(p[0] > 120 && p[2] < 120, "the surface under the stroke is now material 1 (red): {p:?}");
    assert_eq!(harness.state().scene().camera.yaw_deg, yaw, "painting does not orbit");
    assert!(harness.state().is_dirty(), "painting is an unsaved change");
    assert!(!harness.state().paint_layer().is_empty(), "by default the brush paints the surface's paint layer");
    assert_eq!(harness.state().mask(), &phongmix::mask::BlendMask::default(), "and leaves the tiled pattern alone");
    // The viewport and picking share one mesh: built once for this shape.
    assert_eq!(harness.state().mesh_builds(), 1, "one mesh build for the viewport and the picks");
    let uploads = harness.state().render_stats().unwrap().mesh_builds;
    harness.state_mut().scene_mut().shape =
        phongmix::scene::Shape::Tube(phongmix::scene::Tube { radius: 0.15, ..phongmix::scene::Tube::default() });
    drag(&mut harness, at, at + egui::vec2(2.0, 0.0));
    settle(&mut harness);
    assert_eq!(harness.state().mesh_builds(), 2, "a shape change builds once more, painting included");
    assert_eq!(harness.state().render_stats().unwrap().mesh_builds, uploads + 1, "and uploads it once");
}

/// A blue (material 0) pixel near the middle of the view with blue around it.
fn blue_spot(image: &RgbaImage) -> (u32, u32) {
    let (w, h) = image.dimensions();
    let blue = |x: u32, y: u32| {
        let p = image.get_pixel(x, y).0;
        p[2] > 150 && p[0] < 80
    };
    (0..h / 2)
        .flat_map(|r| [(w / 2 + r, h / 2), (w / 2 - r, h / 2), (w / 2, h / 2 + r), (w / 2, h / 2 - r)])
        .find(|&(x, y)| (3..8).all(|d| blue(x - d, y) && blue(x + d, y) && blue(x, y - d) && blue(x, y + d)))
        .expect("some blue surface near the middle")
}

/// Drags `dx` points on the model from a blue spot near the middle of the
/// view (the viewport paints): the view before and after, the spot in
/// pixels and where the drag began in points.
fn stroke_on_blue(harness: &mut Editor, dx: f32) -> (RgbaImage, RgbaImage, (u32, u32), egui::Pos2) {
    let before = viewport_pixels(harness);
    let (px, py) = blue_spot(&before);
    let rect = harness.get_by_label("3D viewport").rect();
    let at = rect.min + egui::vec2(px as f32, py as f32) / harness.ctx.pixels_per_point();
    drag(harness, at, at + egui::vec2(dx, 0.0));
    settle(harness);
    (before, viewport_pixels(harness), (px, py), at)
}

/// Changed pixels between two renders: all of them, and those farther than
/// `near` pixels from `at`.
fn changed(before: &RgbaImage, after: &RgbaImage, at: (u32, u32), near: f32) -> (usize, usize) {
    let differs = |p: &image::Rgba<u8>, q: &image::Rgba<u8>| (0..3).any(|c| p.0[c].abs_diff(q.0[c]) > 8);
    let mut all = 0;
    let mut far = 0;
    for (x, y, p) in after.enumerate_pixels() {
        if differs(p, before.get_pixel(x, y)) {
            all += 1;
            if (x as f32 - at.0 as f32).hypot(y as f32 - at.1 as f32) > near {
                far += 1;
            }
        }
    }
    (all, far)
}

/// The assignment's 38 × 2 tiling: a short stroke on the model changes the
/// viewport only around the stroke (one blob on the paint layer), while the
/// same stroke on the pattern changes it all along the tube (every tile).
#[test]
fn a_stroke_on_the_model_shows_once_on_the_paint_layer_and_in_every_tile_on_the_pattern() {
    let mut far_changes = Vec::new();
    for pattern in [false, true] {
        let mut harness = editor();
        harness.get_by_label("Mask").click();
        settle(&mut harness);
        if pattern {
            harness.get_by_label("Paint the pattern (repeats)").click();
            settle(&mut harness);
        }
        harness.get_by_label("Paint on the model").click();
        harness.get_by_label("Brush radius").set_value_accesskit(if pattern { 60.0 } else { 6.0 });
        harness.get_by_label("Brush value").set_value_accesskit(1.0);
        settle(&mut harness);
        assert_eq!(harness.state().scene().texture_transform.scale, glam::Vec2::new(38.0, 2.0));
        let (before, after, (px, py), _) = stroke_on_blue(&mut harness, 3.0);
        let (all, far) = changed(&before, &after, (px, py), 60.0);
        println!("pattern = {pattern}: {all} pixels changed, {far} of them far from the stroke");
        assert!(all > 20, "the stroke shows ({all} pixels)");
        far_changes.push(far);
    }
    assert_eq!(far_changes[0], 0, "on the paint layer: one blob where the stroke was");
    assert!(far_changes[1] > 100, "on the pattern: the stroke repeats in other tiles ({})", far_changes[1]);
}

/// Density… resamples the paint layer to the chosen texel density as one
/// undo step, with its size and memory shown before it is applied.
#[test]
fn a_new_paint_density_resamples_the_layer_as_one_undo_step() {
    let mut harness = editor();
    harness.get_by_label("Mask").click();
    settle(&mut harness);
    let before = harness.state().paint_layer().clone();
    harness.get_by_label("Density…").click();
    settle(&mut harness);
    harness.get_by_label("Paint density").set_value_accesskit(128.0);
    settle(&mut harness);
    let shown = harness.query_all_by_label_contains("MB (CPU and GPU)").count();
    assert_eq!(shown, 1, "the size and memory estimate are shown");
    harness.get_by_label("Apply").click();
    settle(&mut harness);
    let after = harness.state().paint_layer().clone();
    assert!(
        (after.width() as f32 - before.width() as f32 / 2.0).abs() <= 1.0,
        "half the density, half the texels: {} → {}",
        before.width(),
        after.width()
    );
    assert!(harness.state().is_dirty());
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(&mut harness);
    assert_eq!(harness.state().paint_layer(), &before, "one undo step back to the layer as it was");
    let density = harness.state().paint_tool().density;
    assert!((density - 256.0).abs() < 2.0, "Density… shows the layer's density again after undo, not 128: {density}");
}

#[test]
fn brush_rows_reset_on_right_click_and_the_panel_stays_put_while_the_brush_changes() {
    let mut harness = editor();
    harness.get_by_label("Mask").click();
    settle(&mut harness);
    let rows = |h: &Editor| {
        ["Brush radius", "Brush hardness", "Brush value", "Paint on the model"].map(|l| h.get_by_label(l).rect())
    };
    let before = rows(&harness);
    for _ in 0..30 {
        harness.key_press(egui::Key::CloseBracket);
    }
    settle(&mut harness);
    assert_eq!(harness.state().paint_tool().brush.radius, phongmix::mask::RADIUS_RANGE.1, "] grows the brush");
    assert_eq!(rows(&harness), before, "a long radius moves nothing in the panel");
    harness.get_by_label("Paint the pattern (repeats)").click();
    settle(&mut harness);
    assert_eq!(rows(&harness), before, "ticking the pattern moves no row under the pointer");
    harness.get_by_label("Brush radius").click_secondary();
    settle(&mut harness);
    harness.get_by_label("Reset to default (16 texels)").click();
    settle(&mut harness);
    assert_eq!(harness.state().paint_tool().brush.radius, 16.0, "right-click resets the radius to its default");
}

/// An empty paint layer made for the tube is refitted to the sphere by the
/// first stroke after a shape change (2 : 1 texels for its equator and
/// meridian), in the same undo step as the stroke.
#[test]
fn the_first_stroke_after_a_shape_change_refits_an_empty_paint_layer() {
    let mut harness = editor();
    harness.get_by_label("Mask").click();
    settle(&mut harness);
    harness.get_by_label("Paint on the model").click();
    settle(&mut harness);
    let tube_layer = harness.state().paint_layer().clone();
    assert!(tube_layer.width() > 20 * tube_layer.height(), "made for the tube");
    harness.state_mut().scene_mut().shape = phongmix::scene::Shape::default_of(phongmix::scene::ShapeKind::Sphere);
    settle(&mut harness);
    stroke_on_blue(&mut harness, 3.0);
    let layer = harness.state().paint_layer().clone();
    assert_eq!(layer.width(), 2 * layer.height(), "refitted to the sphere: {} × {}", layer.width(), layer.height());
    assert!(!layer.is_empty(), "and painted");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(&mut harness);
    assert_eq!(harness.state().paint_layer(), &tube_layer, "one undo step takes back the stroke and the refit");
}

/// By default the canvas shows and paints the paint layer: a drag on it
/// paints there (unwrapped over the whole surface), not on the pattern.
#[test]
fn dragging_on_the_canvas_paints_the_paint_layer_by_default() {
    let mut harness = editor();
    harness.get_by_label("Mask").click();
    settle(&mut harness);
    let pattern = harness.state().mask().clone();
    harness.get_by_label("Mask canvas").scroll_to_me();
    settle(&mut harness);
    let canvas = harness.get_by_label("Mask canvas").rect();
    let (from, to) = (canvas.center() - egui::vec2(20.0, 0.0), canvas.center() + egui::vec2(20.0, 0.0));
    harness.hover_at(from);
    harness.drag_at(from);
    harness.step();
    move_to(&mut harness, from, to);
    settle(&mut harness);
    let layer = harness.state().paint_layer();
    assert!(!layer.is_empty(), "the stroke is on the paint layer");
    assert_eq!(harness.state().mask(), &pattern, "the pattern is untouched");
    let w = layer.width() as usize;
    let columns: Vec<usize> =
        layer.coverage().values().iter().enumerate().filter(|(_, c)| **c > 0.0).map(|(k, _)| k % w).collect();
    assert!(columns.len() * 100 < layer.coverage().values().len(), "one short stroke: {} texels", columns.len());
    let mean = columns.iter().sum::<usize>() as f32 / columns.len() as f32;
    assert!((mean / w as f32 - 0.5).abs() < 0.05, "where the canvas shows (its middle): column {mean} of {w}");
}
