//! The brush in the editor: the outline drawn in the 3D view is the
//! footprint a dab there actually paints, on the tube, the sphere, the
//! plane and an imported cube (each shipped preset dropped on the window).

use std::path::Path;

use crate::support::editor::{drop_file, editor, settle, viewport_pixels};
use eframe::egui;
use egui_kittest::kittest::Queryable;
use image::RgbaImage;

type Editor = egui_kittest::Harness<'static, phongmix::ui::EditorApp>;

/// The bounding box (pixels) of what differs between two renders (lavapipe
/// renders the same frame bit-identically: any difference is the dab).
fn changed_box(before: &RgbaImage, after: &RgbaImage) -> Option<egui::Rect> {
    let differs = |p: &image::Rgba<u8>, q: &image::Rgba<u8>| (0..3).any(|c| p.0[c] != q.0[c]);
    after
        .enumerate_pixels()
        .filter(|(x, y, p)| differs(p, before.get_pixel(*x, *y)))
        .map(|(x, y, _)| egui::Rect::from_min_size(egui::pos2(x as f32, y as f32), egui::vec2(1.0, 1.0)))
        .reduce(|a, b| a.union(b))
}

/// Hovers `at` until the outline is drawn there; returns it in viewport pixels.
fn outline_at(harness: &mut Editor, at: egui::Pos2) -> egui::Rect {
    harness.hover_at(at);
    harness.step();
    harness.step();
    let viewport = harness.get_by_label("3D viewport").rect();
    let ppp = harness.ctx.pixels_per_point();
    let outline = harness.state().paint_tool().brush_outline().to_vec();
    assert!(outline.len() > 8, "an outline under the pointer ({} points)", outline.len());
    let bounds = outline.iter().fold(egui::Rect::NOTHING, |r, p| r.union(egui::Rect::from_min_max(*p, *p)));
    egui::Rect::from_min_max(
        ((bounds.min - viewport.min) * ppp).to_pos2(),
        ((bounds.max - viewport.min) * ppp).to_pos2(),
    )
}

#[test]
fn the_outline_on_the_model_is_the_footprint_a_dab_paints() {
    for preset in ["seed-tube.ron", "glossy-sphere.ron", "glossy-plane.ron", "painted-box.ron"] {
        let mut harness = editor();
        drop_file(&mut harness, &Path::new(env!("CARGO_MANIFEST_DIR")).join("presets").join(preset));
        harness.get_by_label("Mask").click();
        settle(&mut harness);
        harness.get_by_label("Clear").click();
        harness.get_by_label("Paint on the model").click();
        harness.get_by_label("Brush radius").set_value_accesskit(30.0);
        harness.get_by_label("Brush value").set_value_accesskit(0.5);
        harness.get_by_label("Brush hardness").set_value_accesskit(1.0);
        settle(&mut harness);
        let viewport = harness.get_by_label("3D viewport").rect();
        // The point nearest the middle with the surface under it and around it.
        let candidates = (0..40).flat_map(|r| (0..8).map(move |k| (r, k)));
        let at = candidates
            .map(|(r, k)| {
                let angle = k as f32 * std::f32::consts::FRAC_PI_4;
                viewport.center() + egui::vec2(angle.cos(), angle.sin()) * (r as f32 * 6.0)
            })
            .find(|&p| {
                harness.hover_at(p);
                harness.step();
                harness.state().paint_tool().brush_outline().len() > 8
            })
            .unwrap_or_else(|| panic!("{preset}: no surface near the middle of the view"));
        let outline = outline_at(&mut harness, at);
        // Renders with the pointer (its arrow, the outline) away from the dab.
        let away = viewport.left_top() + egui::vec2(2.0, 2.0);
        harness.hover_at(away);
        settle(&mut harness);
        let before = viewport_pixels(&mut harness);
        harness.drag_at(at);
        harness.step();
        harness.drop_at(at);
        settle(&mut harness);
        assert!(!harness.state().paint_layer().is_empty(), "{preset}: the click painted");
        harness.hover_at(away);
        settle(&mut harness);
        let after = viewport_pixels(&mut harness);
        let painted = changed_box(&before, &after).unwrap_or_else(|| panic!("{preset}: the dab shows"));
        let tolerance = 3.0;
        for (edge, a, b) in [
            ("left", painted.min.x, outline.min.x),
            ("top", painted.min.y, outline.min.y),
            ("right", painted.max.x, outline.max.x),
            ("bottom", painted.max.y, outline.max.y),
        ] {
            assert!(
                (a - b).abs() <= tolerance + 0.02 * outline.width().max(outline.height()),
                "{preset}: the painted {edge} edge at {a} px, the outline's at {b} px \
                 (painted {painted:?}, outline {outline:?})"
            );
        }
    }
}

/// After a shape change, a painted layer made for the old surface is
/// offered a refit (its stamps would come out stretched); the refit is one
/// undo step, and a layer that fits offers none.
#[test]
fn a_painted_layer_made_for_another_surface_is_offered_a_refit() {
    let mut harness = editor();
    drop_file(&mut harness, &Path::new(env!("CARGO_MANIFEST_DIR")).join("presets").join("painted-box.ron"));
    harness.get_by_label("Mask").click();
    settle(&mut harness);
    assert!(harness.query_by_label("Refit to this surface").is_none(), "the box's own layer fits the box");
    let before = harness.state().paint_layer().clone();
    harness.state_mut().scene_mut().shape = phongmix::scene::Shape::default_of(phongmix::scene::ShapeKind::Tube);
    settle(&mut harness);
    harness.get_by_label("Refit to this surface").click();
    settle(&mut harness);
    let after = harness.state().paint_layer().clone();
    let tube = phongmix::scene::Shape::default_of(phongmix::scene::ShapeKind::Tube);
    let (w, h) = (after.width(), after.height());
    let (lw, lh) = phongmix::geometry::surface_lengths(&tube);
    let texel_aspect = (lw / f64::from(w)) / (lh / f64::from(h));
    assert!((texel_aspect - 1.0).abs() < 0.05, "square texels on the tube: {w} × {h} ({texel_aspect})");
    assert!(!after.is_empty(), "the paint is resampled, not dropped");
    assert!(harness.query_by_label("Refit to this surface").is_none(), "and fits now");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(&mut harness);
    assert_eq!(*harness.state().paint_layer(), before, "one undo step brings the box's layer back");
}

/// Opening one of the brush's folded sections (stroke engine, generators)
/// or picking another mode never widens the panel: the view keeps its place.
#[test]
fn the_brush_sections_open_without_moving_the_view() {
    for steps in [&["Stroke, pressure and symmetry"][..], &["Generate β", "Occlusion"], &["Smudge"]] {
        let mut harness = editor();
        harness.get_by_label("Mask").click();
        settle(&mut harness);
        let viewport = harness.get_by_label("3D viewport").rect();
        for step in steps {
            harness.get_by_label(step).scroll_to_me();
            harness.get_by_label(step).click();
            settle(&mut harness);
            assert_eq!(harness.get_by_label("3D viewport").rect(), viewport, "after {step}");
        }
    }
}

/// Texels of the paint layer a stroke across the canvas covers, the pen
/// pressing at `force` (a touch event beside each pointer move, as a
/// tablet's driver sends them), pressure scaling the dab's size.
fn texels_painted_at(force: f32) -> usize {
    let mut harness = editor();
    harness.get_by_label("Mask").click();
    settle(&mut harness);
    harness.get_by_label("Stroke, pressure and symmetry").scroll_to_me();
    harness.get_by_label("Stroke, pressure and symmetry").click();
    settle(&mut harness);
    harness.get_by_label("size").scroll_to_me();
    harness.get_by_label("size").click();
    harness.get_by_label("Brush radius").set_value_accesskit(20.0);
    settle(&mut harness);
    assert!(harness.state().paint_tool().brush.pressure.size, "pressure scales the size");
    harness.get_by_label("Mask canvas").scroll_to_me();
    settle(&mut harness);
    let canvas = harness.get_by_label("Mask canvas").rect();
    let (from, to) = (canvas.center() - egui::vec2(30.0, 0.0), canvas.center() + egui::vec2(30.0, 0.0));
    let touch = |harness: &mut Editor, pos: egui::Pos2, phase: egui::TouchPhase| {
        harness.input_mut().events.push(egui::Event::Touch {
            device_id: egui::TouchDeviceId(1),
            id: egui::TouchId(1),
            phase,
            pos,
            force: Some(force),
        });
    };
    harness.hover_at(from);
    touch(&mut harness, from, egui::TouchPhase::Start);
    harness.drag_at(from);
    harness.step();
    for k in 1..=8 {
        let at = from + (to - from) * (k as f32 / 8.0);
        touch(&mut harness, at, egui::TouchPhase::Move);
        harness.hover_at(at);
        harness.step();
    }
    touch(&mut harness, to, egui::TouchPhase::End);
    harness.drop_at(to);
    settle(&mut harness);
    harness.state().paint_layer().coverage().values().iter().filter(|c| **c > 0.0).count()
}

/// Pen pressure, read from the touch force egui reports, scales the dab:
/// a light stroke covers a fraction of a full-pressure one.
#[test]
fn a_lighter_pen_paints_a_narrower_stroke() {
    let (light, full) = (texels_painted_at(0.25), texels_painted_at(1.0));
    assert!(light > 0, "a light stroke paints");
    assert!(light * 2 < full, "a quarter pressure paints a narrower stroke: {light} vs {full} texels");
}

/// The generator's preview shows in the 3D view before anything is written:
/// the levels change it live, Apply writes exactly what was shown (one undo
/// step), Discard and closing the section show the document again.
#[test]
fn the_generated_mask_is_previewed_in_the_view_and_applied_as_shown() {
    let mut harness = editor();
    harness.get_by_label("Mask").click();
    settle(&mut harness);
    let document = viewport_pixels(&mut harness);
    harness.get_by_label("Generate β").scroll_to_me();
    harness.get_by_label("Generate β").click();
    settle(&mut harness);
    harness.get_by_label("Preview").scroll_to_me();
    harness.get_by_label("Preview").click();
    settle(&mut harness);
    assert!(harness.state().paint_tool().previews_generated(), "the view previews");
    let previewed = viewport_pixels(&mut harness);
    assert!(changed_box(&document, &previewed).is_some(), "the view shows the generated β");
    assert!(harness.state().paint_layer().is_empty(), "and nothing is written yet");
    harness.get_by_label("invert").click();
    settle(&mut harness);
    let inverted = viewport_pixels(&mut harness);
    assert!(changed_box(&previewed, &inverted).is_some(), "the levels change the view live");
    harness.get_by_label("Apply").click();
    settle(&mut harness);
    assert!(!harness.state().paint_tool().previews_generated(), "Apply ends the preview");
    assert!(!harness.state().paint_layer().is_empty(), "Apply writes the layer");
    assert_eq!(viewport_pixels(&mut harness), inverted, "exactly as it was shown");
    harness.get_by_label("invert").click();
    harness.get_by_label("Preview").click();
    settle(&mut harness);
    assert_eq!(viewport_pixels(&mut harness), previewed, "previewed again, not inverted");
    harness.get_by_label("Discard").click();
    settle(&mut harness);
    assert_eq!(viewport_pixels(&mut harness), inverted, "Discard shows the layer as applied");
    harness.get_by_label("Preview").click();
    settle(&mut harness);
    harness.get_by_label("Generate β").click();
    settle(&mut harness);
    assert_eq!(viewport_pixels(&mut harness), inverted, "a closed section previews nothing");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    settle(&mut harness);
    assert!(harness.state().paint_layer().is_empty(), "one undo step takes the generated layer back");
    assert_eq!(viewport_pixels(&mut harness), document);
}
