//! The geometry section: shape, its parameters and resolution, and the counts.

use eframe::egui;

use crate::geometry::CurveFrames;
use crate::scene::{Shape, ShapeKind, Tube, TubeFrame};
use crate::ui::widgets::{count_row, drag_row, grid};

/// Largest segment count the panel offers along a direction.
const MAX_PANEL_SEGMENTS: u32 = 8192;

/// Shape choice, parameters, and vertex/triangle counts.
pub fn show(ui: &mut egui::Ui, shape: &mut Shape) {
    ui.horizontal(|ui| {
        for kind in ShapeKind::ALL {
            if ui.radio(shape.kind() == kind, kind.label()).clicked() && shape.kind() != kind {
                *shape = Shape::default_of(kind);
            }
        }
    });
    grid(ui, "geometry", |ui| match shape {
        Shape::Tube(t) => {
            count_row(ui, "Tube p", "p (turns)", &mut t.p, 0..=64);
            count_row(ui, "Tube q", "q (windings)", &mut t.q, 0..=64);
            drag_row(ui, "Tube a", "a (core radius)", &mut t.a, 0.0..=100.0, 0.01);
            drag_row(ui, "Tube b", "b (spiral radius)", &mut t.b, 0.0..=100.0, 0.01);
            drag_row(ui, "Tube radius", "Tube radius", &mut t.radius, 0.001..=100.0, 0.005);
            count_row(ui, "Segments along", "N (along)", &mut t.segments_along, 3..=MAX_PANEL_SEGMENTS);
            count_row(ui, "Segments around", "M (around)", &mut t.segments_around, 3..=MAX_PANEL_SEGMENTS);
            frame_row(ui, t);
        }
        Shape::Sphere(s) => {
            drag_row(ui, "Sphere radius", "Radius", &mut s.radius, 0.001..=100.0, 0.01);
            count_row(ui, "Segments around", "N (around)", &mut s.segments_around, 3..=MAX_PANEL_SEGMENTS);
            count_row(
                ui,
                "Segments pole to pole",
                "M (pole to pole)",
                &mut s.segments_pole_to_pole,
                3..=MAX_PANEL_SEGMENTS,
            );
        }
        Shape::Plane(p) => {
            drag_row(ui, "Plane size", "Size", &mut p.size, 0.001..=100.0, 0.01);
            count_row(ui, "Plane segments", "Segments", &mut p.segments, 3..=MAX_PANEL_SEGMENTS);
        }
    });
    let (n, m) = shape.resolution();
    let vertices = (u64::from(n) + 1) * (u64::from(m) + 1);
    let triangles = 2 * u64::from(n) * u64::from(m);
    ui.label(format!("{vertices} vertices, {triangles} triangles"));
}

/// The tube's frame choice; Auto says which frame it picked.
fn frame_row(ui: &mut egui::Ui, tube: &mut Tube) {
    ui.label("Frame");
    ui.vertical(|ui| {
        ui.horizontal(|ui| frame_choice(ui, tube));
        if tube.frame == TubeFrame::Auto {
            // Cached per curve: deciding samples the whole curve.
            let id = egui::Id::unique(("auto frame", tube.p, tube.q, tube.a.to_bits(), tube.b.to_bits()));
            let rmf = ui.memory_mut(|m| {
                *m.data.get_temp_mut_or_insert_with(id, || CurveFrames::new(tube).is_rotation_minimizing())
            });
            ui.weak(if rmf { "Auto is using RMF" } else { "Auto is using Frenet" });
        }
    });
    ui.end_row();
}

fn frame_choice(ui: &mut egui::Ui, tube: &mut Tube) {
    ui.radio_value(&mut tube.frame, TubeFrame::Frenet, "Frenet")
        .on_hover_text("The seed's frame: flips where the curvature vanishes");
    ui.radio_value(&mut tube.frame, TubeFrame::RotationMinimizing, "RMF")
        .on_hover_text("Rotation-minimizing (double reflection), closed without twist");
    ui.radio_value(&mut tube.frame, TubeFrame::Auto, "Auto")
        .on_hover_text("Frenet unless it degenerates somewhere on the curve, then RMF");
}
