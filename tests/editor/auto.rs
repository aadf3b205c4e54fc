//! Auto tessellation and Auto filtering in the editor: the Geometry panel
//! shows the grid Auto chose and its predicted error, that grid is the one
//! on screen, a zoom refines it, a small orbit keeps it, and the status bar
//! names the filter Auto chose.

use crate::support::editor::{editor, settle};
use egui_kittest::kittest::Queryable;
use phongmix::scene::{MaskFilter, Tessellation};

#[test]
fn the_auto_grid_is_shown_drawn_refined_on_zoom_and_kept_over_an_orbit() {
    let mut harness = editor();
    settle(&mut harness);
    harness.state_mut().scene_mut().quality.tessellation = Tessellation::auto();
    settle(&mut harness);
    let plan = harness.state().view_plan().tessellation.expect("Auto plans the tube's grid");
    let (n, m) = plan.resolution;
    harness.get_by_label(&format!("Auto: {n} × {m}"));
    harness.get_by_label_contains("predicted error");
    assert!(plan.predicted_px <= 0.5, "{plan:?}");
    let (vertices, triangles) = harness.state().mesh_on_screen().expect("a mesh");
    assert_eq!((vertices, triangles), (((n + 1) * (m + 1)) as usize, (2 * n * m) as usize), "the Auto grid is drawn");
    assert_eq!(harness.state().scene().shape.resolution(), (600, 32), "the document keeps its own counts");

    harness.state_mut().scene_mut().camera.yaw_deg += 2.0;
    settle(&mut harness);
    assert_eq!(harness.state().view_plan().tessellation.unwrap().resolution, (n, m), "a small orbit keeps the grid");

    harness.state_mut().scene_mut().camera.distance *= 0.4;
    settle(&mut harness);
    let near = harness.state().view_plan().tessellation.unwrap();
    assert!(near.resolution.0 > n && near.predicted_px <= 0.5, "a zoom refines it: {near:?}");
    let (vertices, _) = harness.state().mesh_on_screen().unwrap();
    assert_eq!(vertices, ((near.resolution.0 + 1) * (near.resolution.1 + 1)) as usize);

    harness.state_mut().scene_mut().quality.tessellation = Tessellation::Fixed;
    settle(&mut harness);
    assert_eq!(harness.state().mesh_on_screen().unwrap().0, 601 * 33, "Fixed draws the shape's own grid again");
}

#[test]
fn the_status_bar_names_the_filter_auto_chose() {
    let mut harness = editor();
    harness.state_mut().scene_mut().quality.mask_filter = MaskFilter::Auto;
    settle(&mut harness);
    let plan = harness.state().view_plan().filter.expect("Auto plans the filter");
    harness.get_by_label(&format!("filter: auto, {}", plan.filter.label()));
    assert!(plan.filter.uses_mipmaps(), "the seed's 38 × 2 tiling is minified on screen: {plan:?}");
}
