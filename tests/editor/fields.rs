//! The panels' fields through egui_kittest: colours shown as rendered, typed
//! resolutions applied on Enter, each shape's parameters kept, reset to the
//! default, hex entry and quick key presses.

use crate::support::editor::{editor, viewport_pixels};
use eframe::egui;
use egui_kittest::kittest::Queryable;
use glam::Vec3;
use phongmix::scene::{Shape, ShapeKind};

#[test]
fn a_swatch_shows_the_colour_the_viewport_renders() {
    let mut harness = editor();
    let ambient = Vec3::new(0.55, 0.08, 0.06);
    {
        let scene = harness.state_mut().scene_mut();
        scene.switch_shape(ShapeKind::Sphere);
        scene.camera = phongmix::scene::Camera::framing(ShapeKind::Sphere);
        scene.lights[0].color = Vec3::ZERO;
        scene.ambient_light = Vec3::ONE;
        for m in &mut scene.materials {
            m.ambient = ambient;
        }
    }
    harness.run();
    let viewport = viewport_pixels(&mut harness);
    let rendered = viewport.get_pixel(viewport.width() / 2, viewport.height() / 2).0;
    let swatch_rect = harness.get_by_label("Material 1 ambient color").rect();
    let window = harness.render().expect("render");
    let ppp = harness.ctx.pixels_per_point();
    let c = swatch_rect.center();
    let swatch = window.get_pixel((c.x * ppp) as u32, (c.y * ppp) as u32).0;
    for i in 0..3 {
        let number = (ambient[i] * 255.0).round() as i32;
        assert!((i32::from(rendered[i]) - number).abs() <= 1, "render {rendered:?} is the number × 255");
        assert!((i32::from(swatch[i]) - i32::from(rendered[i])).abs() <= 1, "swatch {swatch:?} = render {rendered:?}");
    }
}

#[test]
fn the_colour_picker_opens_with_every_glyph_drawn() {
    let mut harness = editor();
    let closed = harness.render().expect("render");
    harness.get_by_label("Material 0 ambient color").click();
    harness.run();
    // kittest refuses to render a missing glyph: the picker's copy button needs the emoji font.
    let open = harness.render().expect("the picker renders");
    let changed = closed.pixels().zip(open.pixels()).filter(|(a, b)| a != b).count();
    assert!(changed > 20_000, "the picker popup is on screen ({changed} pixels changed)");
}

#[test]
fn a_typed_resolution_builds_one_mesh_on_enter() {
    let mut harness = editor();
    let builds = harness.state().mesh_builds();
    harness.get_by_label("Segments along").focus();
    harness.run();
    // One keystroke per frame, as a user types; the field starts all selected.
    for digit in ["4", "0", "9", "6"] {
        harness.input_mut().events.push(egui::Event::Text(digit.to_owned()));
        harness.run();
    }
    assert_eq!(harness.get_by_label("Segments along").value().as_deref(), Some("4096"), "typed");
    assert_eq!(harness.state().mesh_builds(), builds, "nothing is built while typing");
    harness.key_press(egui::Key::Enter);
    harness.run();
    let Shape::Tube(tube) = harness.state().scene().shape else { panic!("a tube") };
    assert_eq!(tube.segments_along, 4096);
    let start = std::time::Instant::now();
    while harness.state().mesh_building() {
        assert!(start.elapsed() < std::time::Duration::from_secs(60));
        std::thread::sleep(std::time::Duration::from_millis(10));
        harness.step();
    }
    assert_eq!(harness.state().mesh_builds(), builds + 1, "one mesh, for 4096");
}

#[test]
fn each_shape_keeps_its_parameters_for_the_session() {
    let mut harness = editor();
    harness.get_by_label("Tube p").set_value_accesskit(3.0);
    harness.get_by_label("Segments around").set_value_accesskit(48.0);
    harness.run();
    harness.get_by_label("Sphere").click_accesskit();
    harness.run();
    harness.get_by_label("Sphere radius").set_value_accesskit(1.5);
    harness.run();
    harness.get_by_label("Tube").click_accesskit();
    harness.run();
    let Shape::Tube(tube) = harness.state().scene().shape else { panic!("a tube") };
    assert_eq!((tube.p, tube.segments_around), (3, 48), "the tube comes back as it was");
    harness.get_by_label("Sphere").click_accesskit();
    harness.run();
    let Shape::Sphere(sphere) = harness.state().scene().shape else { panic!("a sphere") };
    assert_eq!(sphere.radius, 1.5);
}

#[test]
fn right_click_resets_a_field_and_the_swatch_popup_takes_hex() {
    let mut harness = editor();
    harness.get_by_label("Tube radius").set_value_accesskit(0.5);
    harness.run();
    harness.get_by_label("Tube radius").scroll_to_me();
    harness.run();
    harness.get_by_label("Tube radius").click_secondary();
    harness.run();
    harness.get_by_label("Reset to default (0.12)").click();
    harness.run();
    let Shape::Tube(tube) = harness.state().scene().shape else { panic!("a tube") };
    assert_eq!(tube.radius, 0.12);

    harness.get_by_label("Material 0 diffuse color").scroll_to_me();
    harness.run();
    harness.get_by_label("Material 0 diffuse color").click();
    harness.run();
    harness.get_by_label("Material 0 diffuse hex").set_text_value_accesskit("#ff8000");
    harness.run();
    harness.get_by_label("Material 0 diffuse hex").click();
    harness.run();
    harness.key_press(egui::Key::Enter);
    harness.run();
    let diffuse = harness.state().scene().materials[0].diffuse;
    assert_eq!(diffuse, Vec3::new(1.0, 128.0 / 255.0, 0.0), "hex #ff8000");
    assert!(harness.state().is_dirty(), "an undoable edit");
}

#[test]
fn three_quick_bracket_presses_are_three_steps() {
    let mut harness = editor();
    let before = harness.state().paint_tool().brush.radius;
    for _ in 0..3 {
        harness.input_mut().events.push(egui::Event::Key {
            key: egui::Key::CloseBracket,
            physical_key: None,
            pressed: true,
            repeat: false,
            modifiers: egui::Modifiers::NONE,
        });
    }
    harness.step();
    let after = harness.state().paint_tool().brush.radius;
    assert!((after / before - 1.25_f32.powi(3)).abs() < 1e-4, "{before} → {after}");
}

/// The panel's rows of three numbers (colours, positions) fit the left
/// panel at every window size: the third column is never cut off.
#[test]
fn rows_of_three_numbers_fit_the_left_panel_at_every_window_size() {
    for (w, h) in [(800.0, 600.0), (1100.0, 720.0), (1280.0, 800.0), (1920.0, 1080.0)] {
        let harness = crate::support::editor::editor_sized(w, h);
        let edge = harness.get_by_label("3D viewport").rect().min.x;
        for label in
            ["Material 0 ambient blue", "Material 1 specular blue", "Light 1 colour blue", "Light 1 position z"]
        {
            let right = harness.get_by_label(label).rect().max.x;
            assert!(right <= edge, "{w}×{h}: {label} ends at {right}, past the panel's edge at {edge}");
        }
    }
}

#[test]
fn a_typed_value_beyond_the_panel_range_is_clamped_and_the_row_says_so() {
    let mut harness = editor();
    harness.get_by_label("Segments along").focus();
    harness.run();
    for key in ["1", "0", "0", "0", "0", "0"] {
        harness.input_mut().events.push(egui::Event::Text(key.to_owned()));
        harness.run();
    }
    harness.key_press(egui::Key::Enter);
    harness.run();
    harness.run();
    let Shape::Tube(tube) = harness.state().scene().shape else { panic!("a tube") };
    assert_eq!(tube.segments_along, 8192, "100000 stops at the most the panel offers");
    // The note under the row says what happened and what a file may hold.
    harness.get_by_label_contains("100000 is outside 3 to 8192; set to 8192 (a preset file may hold 3 to 65536)");
    // A colour channel typed past the panel's 10 stops there, with its own note.
    harness.get_by_label("Material 1 diffuse red").set_value_accesskit(50.0);
    harness.run();
    harness.run();
    assert_eq!(harness.state().scene().materials[1].diffuse.x, 10.0);
    harness.get_by_label_contains("50 is outside 0 to 10; set to 10");
}
