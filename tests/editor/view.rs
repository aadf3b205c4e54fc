//! The viewport's controls through egui_kittest: the default view and F
//! frame the whole shape, double-click resets, pan, the standard views, and
//! the active tool is shown where it acts.

use crate::support::editor::{editor, editor_sized, settle, viewport_pixels};
use eframe::egui;
use egui_kittest::kittest::Queryable;
use image::RgbaImage;
use phongmix::scene::ShapeKind;
use phongmix::ui::ViewTool;

/// True where a pixel is not the background (the surface is drawn there).
fn surface(p: &image::Rgba<u8>) -> bool {
    let bg = phongmix::scene::BACKGROUND * 255.0;
    (f32::from(p.0[0]) - bg.x).abs() + (f32::from(p.0[1]) - bg.y).abs() + (f32::from(p.0[2]) - bg.z).abs() > 12.0
}

/// Pixels at the crop's edge that belong to the panels' separators.
const EDGE: u32 = 2;

/// The surface's bounding box in the image (None: nothing drawn), leaving
/// out the toolbar band across the top and the crop's outermost pixels.
fn surface_box(image: &RgbaImage, skip_top: u32) -> Option<(u32, u32, u32, u32)> {
    let (w, h) = image.dimensions();
    let mut found: Option<(u32, u32, u32, u32)> = None;
    for (x, y, p) in image.enumerate_pixels() {
        let inside = x >= EDGE && y >= skip_top && x < w - EDGE && y < h - EDGE;
        if inside && surface(p) {
            let b = found.get_or_insert((x, y, x, y));
            *b = (b.0.min(x), b.1.min(y), b.2.max(x), b.3.max(y));
        }
    }
    found
}

/// The shape is wholly inside the view (nothing on its border) and fills a
/// good part of its smaller side.
fn assert_framed(image: &RgbaImage, what: &str) {
    image.save(crate::support::artifact_dir().join(format!("framed-{what}.png"))).unwrap();
    let toolbar = 48;
    let (w, h) = image.dimensions();
    let (x0, y0, x1, y1) = surface_box(image, toolbar).unwrap_or_else(|| panic!("{what}: nothing drawn"));
    assert!(
        x0 > EDGE && x1 < w - EDGE - 1 && y0 > toolbar && y1 < h - EDGE - 1,
        "{what}: cut off at the border: {:?} in {w}×{h}",
        (x0, y0, x1, y1)
    );
    let fill = ((x1 - x0) as f32 / w as f32).max((y1 - y0) as f32 / h as f32);
    assert!(fill > 0.5, "{what}: framed, not tiny ({fill})");
}

#[test]
fn the_default_view_at_1280_by_800_shows_the_whole_tube() {
    let mut harness = editor_sized(1280.0, 800.0);
    assert_framed(&viewport_pixels(&mut harness), "default tube");
}

#[test]
fn f_frames_each_shape_and_double_click_resets_the_view() {
    let mut harness = editor();
    for (label, kind) in [("Sphere", ShapeKind::Sphere), ("Plane", ShapeKind::Plane), ("Tube", ShapeKind::Tube)] {
        harness.get_by_label(label).click_accesskit();
        harness.state_mut().scene_mut().camera.distance = 30.0; // far away
        settle(&mut harness);
        harness.key_press(egui::Key::F);
        settle(&mut harness);
        assert_eq!(harness.state().scene().shape.kind(), kind);
        assert_framed(&viewport_pixels(&mut harness), label);
    }
    harness.state_mut().scene_mut().camera.distance = 0.5; // inside the shape
    harness.state_mut().scene_mut().camera.yaw_deg = 10.0;
    settle(&mut harness);
    for _ in 0..2 {
        harness.get_by_label("3D viewport").click();
        harness.step();
    }
    settle(&mut harness);
    assert_eq!(harness.state().scene().camera.yaw_deg, -60.0, "the default direction again");
    assert_framed(&viewport_pixels(&mut harness), "after double-click");
}

#[test]
fn standard_views_and_pan_move_the_camera() {
    let mut harness = editor();
    harness.key_press(egui::Key::Num7);
    settle(&mut harness);
    assert_eq!(harness.state().scene().camera.pitch_deg, 89.0, "7: top view");
    harness.get_by_label("Front").click();
    settle(&mut harness);
    assert_eq!(harness.state().scene().camera.pitch_deg, 0.0, "the toolbar's Front button");
    let target = harness.state().scene().camera.target;
    let center = harness.get_by_label("3D viewport").rect().center();
    harness.event(egui::Event::ModifiersChanged(egui::Modifiers::SHIFT));
    crate::support::editor::drag(&mut harness, center, center + egui::vec2(50.0, 0.0));
    harness.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    settle(&mut harness);
    let camera = harness.state().scene().camera;
    assert_ne!(camera.target, target, "Shift+drag pans");
    assert_eq!(camera.pitch_deg, 0.0, "and does not orbit");
}

#[test]
fn the_active_tool_is_shown_in_the_viewport_and_a_hidden_panel_cannot_change_it() {
    let mut harness = editor();
    assert_eq!(harness.state().paint_tool().tool, ViewTool::Orbit);
    harness.get_by_label("Paint").click();
    settle(&mut harness);
    assert_eq!(harness.state().paint_tool().tool, ViewTool::Paint, "the viewport's toolbar picks the tool");
    // The Presets tab hides the Mask tab's checkbox; the toolbar still shows Paint.
    harness.get_by_label("Presets").click();
    settle(&mut harness);
    assert!(harness.query_by_label("Paint on the model").is_none(), "the checkbox is hidden");
    harness.get_by_label("Paint").rect();
    harness.key_press(egui::Key::P);
    settle(&mut harness);
    assert_eq!(harness.state().paint_tool().tool, ViewTool::Orbit, "P toggles back to orbit");
}

#[test]
fn small_windows_keep_a_usable_viewport_and_panels_collapse() {
    for (w, h, least) in [(800.0, 600.0, 0.5), (640.0, 400.0, 0.4), (1280.0, 800.0, 0.5)] {
        let mut harness = editor_sized(w, h);
        let shot = harness.render().unwrap();
        shot.save(crate::support::artifact_dir().join(format!("window-{w}x{h}.png"))).unwrap();
        let viewport = harness.get_by_label("3D viewport").rect();
        assert!(viewport.width() >= least * w, "{w}×{h}: the viewport is {} wide", viewport.width());
        assert!(viewport.height() >= 0.75 * h, "{w}×{h}: and {} tall", viewport.height());
        harness.get_by_label("Material 0 ambient red"); // the panels are still there
    }
    let mut harness = editor_sized(640.0, 400.0);
    let before = harness.get_by_label("3D viewport").rect().width();
    harness.get_by_label("View").click();
    harness.run();
    harness.get_by_label("Controls panel (left)").click();
    settle(&mut harness);
    assert!(!harness.state().session().show_controls);
    let after = harness.get_by_label("3D viewport").rect().width();
    assert!(after > before + 100.0, "collapsing the controls widens the view: {before} → {after}");
}

#[test]
fn a_window_shrunk_and_widened_again_gets_its_panels_back() {
    let mut harness = editor_sized(1280.0, 800.0);
    let (view, browser) = (harness.get_by_label("3D viewport").rect(), harness.state().session().show_browser);
    assert!(browser, "the right panel is open at 1280 points");
    harness.set_size(egui::vec2(640.0, 400.0));
    settle(&mut harness);
    assert!(!harness.state().session().show_browser, "folded in the narrow window");
    harness.set_size(egui::vec2(1280.0, 800.0));
    settle(&mut harness);
    assert!(harness.state().session().show_browser, "unfolded again when the window is wide again");
    assert_eq!(harness.get_by_label("3D viewport").rect(), view, "the panels have their widths back");
}

#[test]
fn the_background_choice_changes_only_where_nothing_is_drawn() {
    let mut harness = editor();
    let dark = viewport_pixels(&mut harness);
    harness.get_by_label("View").click();
    harness.run();
    harness.get_by_label("Light background").click();
    settle(&mut harness);
    assert_eq!(harness.state().session().background, phongmix::gpu::ViewBackground::Light);
    let light = viewport_pixels(&mut harness);
    let (w, h) = light.dimensions();
    let corner = light.get_pixel(w - 10, h - 10).0;
    assert!(corner[0] > 190 && corner[2] > 190, "a light background: {corner:?}");
    let drawn_same = dark
        .enumerate_pixels()
        .filter(|(_, _, p)| surface(p))
        .filter(|(x, y, p)| *y > 48 && light.get_pixel(*x, *y) == *p)
        .count();
    let drawn = dark.enumerate_pixels().filter(|(_, y, p)| *y > 48 && surface(p)).count();
    assert!(drawn_same * 100 > drawn * 95, "the surface itself is unchanged: {drawn_same} of {drawn}");
    harness.get_by_label("View").click();
    harness.run();
    harness.get_by_label("Checker background").click();
    settle(&mut harness);
    let checker = viewport_pixels(&mut harness);
    let corners: std::collections::HashSet<[u8; 4]> =
        (0..4).map(|k| checker.get_pixel(w - 5 - 16 * k, h - 5).0).collect();
    assert_eq!(corners.len(), 2, "two alternating greys: {corners:?}");
}

#[test]
fn dragging_the_light_handle_moves_the_light_not_the_camera() {
    let mut harness = editor();
    let (light, camera) = (harness.state().scene().lights[0].position, harness.state().scene().camera);
    let at = harness.get_by_label("Light 1 handle").rect().center();
    crate::support::editor::drag(&mut harness, at, at + egui::vec2(48.0, 0.0));
    settle(&mut harness);
    let scene = harness.state().scene();
    assert_ne!(scene.lights[0].position, light, "the light moved");
    assert_eq!(scene.camera, camera, "the camera did not orbit");
    assert!(harness.state().is_dirty(), "moving the light is an edit");
    let moved = harness.get_by_label("Light 1 handle").rect().center();
    assert!(moved.x > at.x + 10.0, "the handle followed the pointer: {at:?} → {moved:?}");
}

/// The viewport's scene target size while the left button drags across the
/// viewport (sampled mid-drag), and after the button is released.
fn target_sizes_while_orbiting(
    harness: &mut egui_kittest::Harness<'static, phongmix::ui::EditorApp>,
) -> ((u32, u32), (u32, u32)) {
    let rect = harness.get_by_label("3D viewport").rect();
    let from = rect.center();
    harness.hover_at(from);
    harness.drag_at(from);
    harness.step();
    for k in 1..=4 {
        harness.hover_at(from + egui::vec2(10.0 * k as f32, 3.0));
        harness.step();
    }
    let moving = harness.state().viewport_target_size().expect("drawn while moving");
    harness.drop_at(from + egui::vec2(40.0, 3.0));
    harness.step();
    harness.run();
    let still = harness.state().viewport_target_size().expect("drawn when still");
    (moving, still)
}

#[test]
fn a_moving_camera_renders_at_half_size_on_a_software_gpu_and_full_size_when_still() {
    use phongmix::ui::NavigationResolution;
    let mut harness = editor();
    let rect = harness.get_by_label("3D viewport").rect();
    let ppp = harness.ctx.pixels_per_point();
    let full = ((rect.width() * ppp).round() as u32, (rect.height() * ppp).round() as u32);
    let halved = |size: (u32, u32)| size.0.abs_diff(full.0 / 2) <= 1 && size.1.abs_diff(full.1 / 2) <= 1;
    harness.state_mut().session_mut().navigation = NavigationResolution::Half;
    let (moving, still) = target_sizes_while_orbiting(&mut harness);
    assert!(halved(moving), "half of {full:?} while moving, got {moving:?}");
    assert_eq!(still, full, "full size again once the camera stops");
    harness.state_mut().session_mut().navigation = NavigationResolution::Full;
    let (moving, still) = target_sizes_while_orbiting(&mut harness);
    assert_eq!((moving, still), (full, full), "Full never reduces");
    // Auto: half exactly when the adapter is a CPU rasterizer (lavapipe).
    assert_eq!(NavigationResolution::Auto.divisor(true), 2);
    assert_eq!(NavigationResolution::Auto.divisor(false), 1);
}

/// View → Pixel inspector, then a click on the tube: the window shows the
/// reference's and the GPU's terms at that pixel.
#[test]
fn the_pixel_inspector_explains_the_clicked_pixel() {
    let mut harness = editor();
    harness.get_by_label("View").click();
    harness.run();
    harness.get_by_label("Pixel inspector").click();
    settle(&mut harness);
    let view = harness.get_by_label("3D viewport").rect();
    assert!(harness.query_by_label_contains("Click a pixel of the view").is_some(), "the window is open");
    // A pixel the tube covers, from the lower right (away from the window).
    let image = crate::support::editor::viewport_pixels(&mut harness);
    let ppp = harness.ctx.pixels_per_point();
    let covered = (0..image.height())
        .rev()
        .step_by(7)
        .flat_map(|y| (0..image.width()).rev().step_by(7).map(move |x| (x, y)))
        .find(|&(x, y)| image.get_pixel(x, y).0[2] > 120)
        .expect("the tube is drawn");
    let at = view.min + egui::vec2(covered.0 as f32, covered.1 as f32) / ppp;
    harness.hover_at(at);
    harness.step();
    // Under the pointer, before any click: the reference's colour, β and material mix.
    for _ in 0..400 {
        harness.step();
        if harness.state().pixel_hover().is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let hover = harness.state().pixel_hover().expect("the pixel under the pointer is looked up").to_owned();
    for expected in ["s = ", "colour (", "β ", "mix: ambient", "shininess"] {
        assert!(hover.contains(expected), "`{expected}` in:\n{hover}");
    }
    harness.drag_at(at);
    harness.step();
    harness.drop_at(at);
    for _ in 0..400 {
        harness.step();
        if !harness.state().pixel_inspection().1 && harness.state().pixel_inspection().0.is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    let text = harness.state().pixel_inspection().0.expect("an inspection").to_owned();
    for expected in
        ["surface s =", "f64 reference", "GPU", "light 1 diffuse", "ambient", "mix diffuse", "mix shininess"]
    {
        assert!(text.contains(expected), "`{expected}` in:\n{text}");
    }
    settle(&mut harness);
    assert!(harness.query_by_label_contains("light 1 diffuse").is_some(), "the window shows the table");
}
