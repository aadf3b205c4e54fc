//! The user's own model in the editor (egui_kittest): a dropped OBJ or glTF
//! replaces the shape as one undo step, framed; a broken file leaves the
//! scene as it was with a message naming the file; a stroke on the model
//! paints the paint layer through the model's texture coordinates, once,
//! where it was painted.

use crate::support::editor::{drag, drop_file, editor, settle, viewport_pixels};
use eframe::egui;
use egui_kittest::kittest::Queryable;
use phongmix::geometry::model_samples as samples;
use phongmix::model::export;
use phongmix::scene::{Shape, ShapeKind};

fn changed_pixels(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| (0..3).any(|c| p.0[c].abs_diff(q.0[c]) > 8)).count()
}

#[test]
fn a_dropped_model_replaces_the_shape_as_one_undo_step() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("knot.glb");
    std::fs::write(&path, export::to_glb(&samples::torus_knot(240, 12))).unwrap();
    let mut harness = editor();
    let tube = viewport_pixels(&mut harness);
    drop_file(&mut harness, &path);
    let Shape::Model(model) = harness.state().scene().shape.clone() else { panic!("the shape is the model") };
    assert!(model.radius > 0.5, "its bounds are known: {}", model.radius);
    let knot = viewport_pixels(&mut harness);
    assert!(changed_pixels(&tube, &knot) > 5000, "the view shows the model");
    harness.get_by_label("File").click();
    settle(&mut harness);
    assert!(harness.query_by_label("Import model…").is_some(), "File → Import model… is offered");
    harness.key_press(egui::Key::Escape);
    settle(&mut harness);
    // The panel says what the file gave and what was derived.
    harness.get_by_label("Model").click();
    settle(&mut harness);
    harness.get_by_label("Model file").rect(); // the panel names the file beside it
    harness.state_mut().undo();
    settle(&mut harness);
    assert_eq!(harness.state().scene().shape.kind(), ShapeKind::Tube, "one undo brings the tube back");
    harness.state_mut().redo();
    settle(&mut harness);
    assert_eq!(harness.state().scene().shape.kind(), ShapeKind::Model, "redo brings the model back");
    let after = viewport_pixels(&mut harness);
    let changed = changed_pixels(&knot, &after);
    assert!(changed < 200, "and it draws as before ({changed} pixels changed)");
}

#[test]
fn a_broken_model_is_reported_and_the_scene_stays() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken.obj");
    std::fs::write(&path, "v 0 0 0\nv 1 0 0\nf 1 2 7\n").unwrap();
    let mut harness = editor();
    let before = harness.state().scene().clone();
    drop_file(&mut harness, &path);
    assert_eq!(harness.state().scene(), &before, "the scene is unchanged");
    let banner = harness.state().banner().expect("a message").clone();
    assert!(
        banner.is_error && banner.message.contains("broken.obj") && banner.message.contains("line 3"),
        "{banner:?}"
    );
}

#[test]
fn a_stroke_on_the_model_paints_through_its_texture_coordinates() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("box.obj");
    std::fs::write(&path, export::to_obj(&samples::rounded_box(1.6, 0.25, 8))).unwrap();
    let mut harness = editor();
    drop_file(&mut harness, &path);
    harness.get_by_label("Mask").click();
    settle(&mut harness);
    harness.get_by_label("Paint on the model").click();
    harness.get_by_label("Brush radius").set_value_accesskit(8.0);
    harness.get_by_label("Brush value").set_value_accesskit(1.0);
    settle(&mut harness);
    assert!(harness.state().paint_layer().is_empty());
    let before = viewport_pixels(&mut harness);
    let rect = harness.get_by_label("3D viewport").rect();
    let at = rect.center();
    drag(&mut harness, at, at + egui::vec2(6.0, 0.0));
    settle(&mut harness);
    let layer = harness.state().paint_layer().clone();
    assert!(!layer.is_empty(), "the stroke painted the paint layer");
    // Every painted texel is on the surface near the stroke (in 3D: it may
    // cross from one face's cell of the texture atlas into the next, but
    // lands nowhere else): the stroke shows once, where it was painted.
    let (w, h) = (layer.width(), layer.height());
    let Shape::Model(model) = harness.state().scene().shape.clone() else { panic!("a model") };
    let stored = model.model.get().expect("the scene holds its model");
    let mesh =
        phongmix::geometry::prepared_model_mesh(stored, model.crease_angle_deg).expect("within the memory budget");
    let (texels, _) = phongmix::geometry::rasterize_uvs(&mesh.positions, &mesh.uvs, &mesh.indices, (w, h));
    let painted: Vec<glam::Vec3> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| layer.coverage().texel(x, y) > 0.0)
        .filter_map(|(x, y)| texels[(y * w + x) as usize])
        .collect();
    let coverage_count =
        (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).filter(|&(x, y)| layer.coverage().texel(x, y) > 0.0).count();
    println!(
        "layer {w}×{h}: {coverage_count} texels painted, {} on the surface, {} covered in all",
        painted.len(),
        texels.iter().filter(|t| t.is_some()).count()
    );
    assert!(!painted.is_empty());
    let centre = painted.iter().copied().sum::<glam::Vec3>() / painted.len() as f32;
    let spread = painted.iter().map(|p| p.distance(centre)).fold(0.0, f32::max);
    println!("painted texels within {spread:.3} of their centre (the box is 1.6 wide)");
    assert!(spread < 0.3, "one blob, not several: {spread}");
    let after = viewport_pixels(&mut harness);
    let n = changed_pixels(&before, &after);
    println!("{} texels painted, {n} pixels changed", painted.len());
    assert!(n > 20, "the stroke shows in the view");
}
