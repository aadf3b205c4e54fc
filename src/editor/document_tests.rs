//! The document's tests: commands, undo and redo, the save point, merging.

use super::*;

fn painted(doc: &mut Document, texel: usize) {
    let mut stroke = doc.begin_stroke();
    let mask = doc.mask_for_stroke();
    stroke.before_stamp(mask.values(), (0, 0, 2, 2));
    mask.values_mut()[texel] = 1.0;
    doc.commit_stroke(stroke);
}

#[test]
fn commands_then_undo_all_give_back_the_original_bit_for_bit() {
    let original = Scene::default();
    let mut doc = Document::new(&original, BlendMask::filled(4, 4, 0.0), None);
    let mask_before = (**doc.mask()).clone();
    let mut scene = original.clone();
    for (k, t) in [(1.0, 0.0), (2.0, 1.0), (3.0, 2.0)] {
        scene.materials[0].shininess = k * 10.0;
        doc.edit(&scene, t);
    }
    painted(&mut doc, 5);
    doc.replace_mask(BlendMask::filled(4, 4, 0.5));
    scene.texture_transform.scale.x = 3.0;
    doc.edit(&scene, 10.0);
    assert!(doc.is_dirty());
    while doc.undo().unwrap() {}
    assert_eq!(doc.scene(), &content_of(&original));
    assert_eq!(doc.mask().values(), mask_before.values());
    assert!(!doc.is_dirty(), "back at the saved state");
    while doc.redo().unwrap() {}
    assert_eq!(doc.scene().texture_transform.scale.x, 3.0);
    assert_eq!(doc.mask().values(), BlendMask::filled(4, 4, 0.5).values());
}

#[test]
fn dirty_state_follows_save_undo_and_redo() {
    let mut doc = Document::new(&Scene::default(), BlendMask::filled(2, 2, 0.0), None);
    let mut scene = Scene::default();
    scene.camera.yaw_deg += 30.0;
    assert!(!doc.edit(&scene, 0.0), "orbiting is not an edit");
    assert!(!doc.is_dirty());
    scene.materials[1].shininess = 1.0;
    doc.edit(&scene, 1.0);
    assert!(doc.is_dirty());
    doc.mark_saved(Path::new("a.ron"));
    assert!(!doc.is_dirty());
    assert_eq!(doc.title(doc.is_dirty()), "a.ron — phongmix");
    doc.undo().unwrap();
    assert!(doc.is_dirty(), "undone past the save point");
    assert_eq!(doc.title(doc.is_dirty()), "a.ron* — phongmix");
    doc.redo().unwrap();
    assert!(!doc.is_dirty(), "redone back to it");
    let built_in = Document::from_built_in(&Scene::default(), BlendMask::filled(2, 2, 0.0), None, "seed-tube");
    assert_eq!(built_in.title(false), "seed-tube (built-in, read-only) — phongmix");
    assert_eq!(built_in.path(), None, "a built-in preset has no file to save over");
    // An edit right after a save is a new step, not merged into the saved one.
    scene.materials[1].shininess = 2.0;
    doc.edit(&scene, 1.1);
    assert!(doc.is_dirty());
    doc.undo().unwrap();
    assert!(!doc.is_dirty());
    // A new edit after undoing past the save point makes it unreachable.
    doc.undo().unwrap();
    scene.materials[1].shininess = 5.0;
    doc.edit(&scene, 9.0);
    doc.undo().unwrap();
    doc.redo().unwrap();
    assert!(doc.is_dirty());
}

#[test]
fn a_drag_is_one_step_and_a_stroke_is_another() {
    let mut doc = Document::new(&Scene::default(), BlendMask::filled(4, 4, 0.0), None);
    let mut scene = Scene::default();
    for k in 0..20 {
        scene.materials[0].shininess = k as f32;
        doc.edit(&scene, f64::from(k) * 0.05);
    }
    painted(&mut doc, 0);
    scene.materials[0].shininess = 50.0;
    doc.edit(&scene, 1.0);
    assert!(doc.undo().unwrap());
    assert!(doc.undo().unwrap(), "the stroke");
    assert_eq!(doc.mask().values()[0], 0.0);
    assert!(doc.undo().unwrap(), "the whole drag");
    assert_eq!(doc.scene().materials[0].shininess, Scene::default().materials[0].shininess);
    assert!(!doc.undo().unwrap());
}

/// How many steps undo takes back to the start.
fn steps(mut doc: Document) -> usize {
    let mut n = 0;
    while doc.undo().unwrap() {
        n += 1;
    }
    n
}

#[test]
fn edits_of_one_field_a_pause_apart_are_separate_undo_steps() {
    use crate::editor::MERGE_SECONDS;
    let mut doc = Document::new(&Scene::default(), BlendMask::filled(2, 2, 0.0), None);
    let mut scene = Scene::default();
    // A minute apart, and just over the merge window apart.
    for (k, t) in [(1.0, 0.0), (2.0, 60.0), (3.0, 60.0 + MERGE_SECONDS + 0.01)] {
        scene.materials[0].shininess = k;
        doc.edit(&scene, t);
    }
    assert_eq!(steps(doc), 3, "edits a pause apart are one step each");
}

#[test]
fn edits_of_different_fields_close_together_are_separate_undo_steps() {
    let mut doc = Document::new(&Scene::default(), BlendMask::filled(2, 2, 0.0), None);
    let mut scene = Scene::default();
    scene.materials[0].shininess = 7.0;
    doc.edit(&scene, 1.0);
    scene.lights[0].position.x = -4.0;
    doc.edit(&scene, 1.05);
    scene.texture_transform.scale.y = 5.0;
    doc.edit(&scene, 1.1);
    assert!(doc.undo().unwrap());
    assert_eq!(doc.scene().texture_transform.scale.y, Scene::default().texture_transform.scale.y);
    assert_eq!(doc.scene().lights[0].position.x, -4.0, "the light edit is a step of its own");
    assert!(doc.undo().unwrap());
    assert_eq!(
        (doc.scene().lights[0].position.x, doc.scene().materials[0].shininess),
        (Scene::default().lights[0].position.x, 7.0)
    );
    assert_eq!(steps(doc), 1);
}

#[test]
fn a_merged_step_ends_at_the_first_pause_however_long_the_drag() {
    use crate::editor::MERGE_SECONDS;
    let mut doc = Document::new(&Scene::default(), BlendMask::filled(2, 2, 0.0), None);
    let mut scene = Scene::default();
    // A colour drag moving r, g and b in turns for 30 s, one frame every 50 ms: one step.
    for k in 0..600u32 {
        let channel = (k % 3) as usize;
        scene.materials[1].diffuse[channel] = (k as f32 * 0.001).fract();
        doc.edit(&scene, f64::from(k) * 0.05);
    }
    // Then a pause, and the same field again: a second step.
    scene.materials[1].diffuse.x = 0.123;
    doc.edit(&scene, 30.0 + 2.0 * MERGE_SECONDS);
    assert!(doc.undo().unwrap());
    assert_ne!(doc.scene().materials[1].diffuse.x, 0.123);
    assert!(doc.undo().unwrap());
    assert_eq!(doc.scene().materials[1].diffuse, Scene::default().materials[1].diffuse, "the drag was one step");
    assert!(!doc.undo().unwrap());
}

#[test]
fn paint_strokes_and_layer_edits_are_steps_of_the_one_history() {
    let mut doc = Document::new(&Scene::default(), BlendMask::filled(4, 4, 0.0), None);
    let (w, h) = (doc.paint().width(), doc.paint().height());
    assert!(doc.paint().is_empty() && w > h, "an empty layer sized for the tube: {w} × {h}");
    painted(&mut doc, 3);
    let (w, h) = (doc.paint().width(), doc.paint().height());
    let mut stroke = doc.begin_paint_stroke((w, h));
    let layer = doc.paint_for_stroke();
    let [paint, coverage] = layer.planes_mut();
    stroke.before_stamp_planes(&[paint.values(), coverage.values()], (0, 0, 2, 2));
    paint.values_mut()[1] = 0.5;
    coverage.values_mut()[1] = 1.0;
    doc.commit_stroke(stroke);
    doc.replace_paint(PaintLayer::empty(16, 8));
    assert_eq!(doc.paint().width(), 16);
    assert!(doc.undo().unwrap(), "the new layer");
    assert_eq!((doc.paint().width(), doc.paint().value_at(1, 0)), (w, 0.5), "the painted layer is back");
    assert!(doc.undo().unwrap(), "the paint stroke");
    assert!(doc.paint().is_empty());
    assert_eq!(doc.mask().values()[3], 1.0, "the mask stroke is still there");
    assert!(doc.undo().unwrap(), "the mask stroke");
    assert_eq!(doc.mask().values()[3], 0.0);
    while doc.redo().unwrap() {}
    assert_eq!((doc.paint().width(), doc.mask().values()[3]), (16, 1.0));
    assert!(doc.layers().painted().is_none());
}

#[test]
fn an_empty_paint_layer_is_refitted_in_the_same_step_as_the_first_stroke() {
    let mut doc = Document::new(&Scene::default(), BlendMask::filled(4, 4, 0.0), None);
    let tube_size = (doc.paint().width(), doc.paint().height());
    let mut stroke = doc.begin_paint_stroke((64, 32));
    let [value, coverage] = doc.paint_for_stroke().planes_mut();
    stroke.before_stamp_planes(&[value.values(), coverage.values()], (0, 0, 2, 2));
    value.values_mut()[0] = 1.0;
    coverage.values_mut()[0] = 1.0;
    doc.commit_stroke(stroke);
    assert_eq!((doc.paint().width(), doc.paint().height()), (64, 32), "fitted to the new shape");
    assert!(doc.undo().unwrap(), "one step");
    assert_eq!((doc.paint().width(), doc.paint().height()), tube_size, "the stroke and the refit undone together");
    assert!(!doc.undo().unwrap());
    assert!(doc.redo().unwrap());
    assert_eq!(doc.paint().value_at(0, 0), 1.0);
}
