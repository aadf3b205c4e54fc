//! The editor driven through AccessKit with egui_kittest, rendered with wgpu
//! on lavapipe: what the user sees, and that idle frames do no work.

use crate::support::editor::{editor, viewport_pixels};
use eframe::egui;
use egui_kittest::kittest::Queryable;
use image::RgbaImage;
use phongmix::scene::ShapeKind;

/// Mean of each RGB channel over an image.
fn channel_means(image: &RgbaImage) -> [f64; 3] {
    let mut sum = [0.0; 3];
    for p in image.pixels() {
        for (total, value) in sum.iter_mut().zip(p.0) {
            *total += f64::from(value);
        }
    }
    sum.map(|s| s / f64::from(image.width() * image.height()))
}

fn count(image: &RgbaImage, pred: impl Fn([u8; 3]) -> bool) -> usize {
    image.pixels().filter(|p| pred([p.0[0], p.0[1], p.0[2]])).count()
}

#[test]
fn default_editor_shows_the_shaded_two_material_tube() {
    let mut harness = editor();
    let viewport = viewport_pixels(&mut harness);
    let blue = count(&viewport, |[r, g, b]| b > 150 && r < 80 && g < 90);
    let red = count(&viewport, |[r, g, b]| r > 150 && g < 80 && b < 80);
    let total = (viewport.width() * viewport.height()) as usize;
    assert!(blue > total / 20, "glossy blue material 0 visible ({blue} px)");
    assert!(red > total / 100, "dull red material 1 visible ({red} px)");
    assert!(blue > red, "the figure covers less than the background");
    harness.snapshot("editor_default");
}

#[test]
fn material_edit_through_accesskit_changes_the_viewport_towards_red() {
    let mut harness = editor();
    let before = channel_means(&viewport_pixels(&mut harness));
    harness.get_by_label("Material 1 diffuse red").set_value_accesskit(1.0);
    harness.get_by_label("Material 1 ambient red").set_value_accesskit(1.0);
    harness.run();
    let material = harness.state().scene().materials[1].clone();
    assert_eq!((material.diffuse.x, material.ambient.x), (1.0, 1.0));
    let after = channel_means(&viewport_pixels(&mut harness));
    assert!(after[0] > before[0] + 1.0, "more red: {before:?} → {after:?}");
    for c in [1, 2] {
        assert!((after[c] - before[c]).abs() < 0.5, "green and blue unchanged: {before:?} → {after:?}");
    }
}

#[test]
fn switching_shape_renders_sphere_and_plane() {
    let mut harness = editor();
    let tube = viewport_pixels(&mut harness);
    for (label, kind) in [("Sphere", ShapeKind::Sphere), ("Plane", ShapeKind::Plane)] {
        harness.get_by_label(label).click_accesskit();
        harness.run();
        assert_eq!(harness.state().scene().shape.kind(), kind);
        let image = viewport_pixels(&mut harness);
        let center = image.get_pixel(image.width() / 2, image.height() / 2).0;
        assert!(center[2] > 100 || center[0] > 100, "{label}: the surface covers the viewport center ({center:?})");
        assert_ne!(image, tube, "{label} looks different from the tube");
    }
}

#[test]
fn undo_restores_the_previous_image_and_redo_reapplies() {
    let mut harness = editor();
    let original = viewport_pixels(&mut harness);
    harness.get_by_label("Material 0 diffuse green").set_value_accesskit(1.0);
    harness.run();
    let edited = viewport_pixels(&mut harness);
    assert_ne!(edited, original);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().materials[0].diffuse.y, 0.2);
    assert_eq!(viewport_pixels(&mut harness), original, "undo restores the image");
    harness.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().materials[0].diffuse.y, 1.0, "redo");
}

#[test]
fn idle_frames_do_no_renderer_work() {
    let mut harness = editor();
    let settled = harness.state().render_stats().expect("wgpu viewport");
    assert!(settled.frames >= 1);
    assert!(!harness.ctx.has_requested_repaint(), "no continuous repaint when idle");
    for _ in 0..10 {
        harness.step();
    }
    let idle = harness.state().render_stats().expect("wgpu viewport");
    assert_eq!(idle, settled, "egui frames without a change draw nothing and upload nothing");
}

#[test]
fn material_edit_keeps_the_mesh_and_resolution_edit_rebuilds_it() {
    let mut harness = editor();
    let start = harness.state().render_stats().expect("wgpu viewport");
    harness.get_by_label("Material 1 specular red").set_value_accesskit(0.7);
    harness.run();
    let after_material = harness.state().render_stats().expect("wgpu viewport");
    assert_eq!(after_material.mesh_builds, start.mesh_builds, "material edit: no mesh build");
    assert_eq!(after_material.pipeline_compiles, start.pipeline_compiles, "material edit: no pipeline compile");
    assert!(after_material.uniform_writes > start.uniform_writes, "material edit: uniforms written");
    harness.get_by_label("Segments along").set_value_accesskit(300.0);
    harness.run();
    let after_resolution = harness.state().render_stats().expect("wgpu viewport");
    assert_eq!(after_resolution.mesh_builds, start.mesh_builds + 1, "resolution edit: one mesh build");
}

#[test]
fn dragging_the_viewport_orbits_and_does_not_enter_undo() {
    let mut harness = editor();
    let before = viewport_pixels(&mut harness);
    let yaw = harness.state().scene().camera.yaw_deg;
    let center = harness.get_by_label("3D viewport").rect().center();
    crate::support::editor::drag(&mut harness, center, center + egui::vec2(80.0, 0.0));
    harness.run();
    let camera = harness.state().scene().camera;
    assert!(camera.yaw_deg < yaw - 10.0, "dragging right orbits: yaw {yaw} → {}", camera.yaw_deg);
    assert_ne!(viewport_pixels(&mut harness), before, "the view changed");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().camera, camera, "undo does not move the camera back");
}

#[test]
fn the_status_bar_and_renderer_window_show_what_is_simulated() {
    let mut harness = editor();
    harness.get_by_label("mask·mix·specular·ambient");
    harness.get_by_label("View").click();
    harness.run();
    harness.get_by_label("Renderer statistics").click();
    harness.run();
    harness.get_by_label("phong: mask·mix·specular·ambient · bilinear · 1× MSAA");
    let compiles = harness.state().render_stats().expect("wgpu viewport").pipeline_compiles;
    for material in ["Material 0", "Material 1"] {
        for channel in ["red", "green", "blue"] {
            harness.get_by_label(&format!("{material} specular {channel}")).set_value_accesskit(0.0);
        }
    }
    harness.run();
    harness.get_by_label("mask·mix·ambient");
    let stats = harness.state().render_stats().expect("wgpu viewport");
    assert_eq!(stats.pipeline_compiles, compiles + 1, "no specular: one specialized pipeline");
}

#[test]
fn a_large_mesh_builds_in_the_background_while_the_old_one_stays_on_screen() {
    use phongmix::scene::{Shape, Tube};
    let mut harness = editor();
    let builds = harness.state().mesh_builds();
    let before = crate::support::editor::viewport_pixels(&mut harness);
    let large = Shape::Tube(Tube { segments_along: 8192, segments_around: 128, ..Tube::default() });
    harness.state_mut().scene_mut().shape = large;
    harness.step();
    assert!(harness.state().mesh_building(), "a 8192×128 tube builds on a worker");
    assert_eq!(harness.state().mesh_builds(), builds, "not built on the UI thread");
    let start = std::time::Instant::now();
    while harness.state().mesh_building() {
        assert!(start.elapsed() < std::time::Duration::from_secs(60), "the build finishes");
        std::thread::sleep(std::time::Duration::from_millis(10));
        harness.step();
    }
    harness.step();
    assert_eq!(harness.state().mesh_builds(), builds + 1, "built once");
    let after = crate::support::editor::viewport_pixels(&mut harness);
    assert_eq!(before.dimensions(), after.dimensions());
    let counts = harness.state().render_stats().unwrap();
    assert!(counts.mesh_builds >= 2, "the new mesh was uploaded");
}

/// Pixels of `a` and `b` (same size) whose channels differ by more than `tolerance`.
fn differing_pixels(a: &RgbaImage, b: &RgbaImage, tolerance: u8) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| p.0.iter().zip(q.0).any(|(x, y)| x.abs_diff(y) > tolerance)).count()
}

#[test]
fn the_interface_painter_paints_what_egui_would() {
    let mut ours = editor();
    let painted = ours.state().frames_through_painter();
    assert!(painted > 0, "the panels go through phongmix's painter");
    // The first frame too (egui's font atlas is not uploaded then): egui-wgpu's
    // pipeline, a third of the cold start on llvmpipe, is never drawn with.
    assert_eq!(ours.state().frames_left_to_egui(), 0);
    let ours_image = ours.render().unwrap_or_else(|e| panic!("render: {e}"));
    let mut theirs = editor();
    theirs.state_mut().set_interface_painter(false);
    theirs.step();
    let before = theirs.state().frames_through_painter();
    let theirs_image = theirs.render().unwrap_or_else(|e| panic!("render: {e}"));
    theirs.step();
    assert_eq!(theirs.state().frames_through_painter(), before, "switched off, egui paints");
    assert_eq!(ours_image.dimensions(), theirs_image.dimensions());
    // The same geometry, colours and blending; only texture filtering may
    // round differently (egui's test renderer filters in the shader).
    let total = (ours_image.width() * ours_image.height()) as usize;
    let off = differing_pixels(&ours_image, &theirs_image, 2);
    let far_off = differing_pixels(&ours_image, &theirs_image, 24);
    eprintln!("pixels off by more than 2: {off} of {total}; by more than 24: {far_off}");
    assert!(off * 200 < total, "{off} of {total} pixels differ by more than 2/255");
    assert!(far_off * 2000 < total, "{far_off} of {total} pixels differ by more than 24/255");
}
