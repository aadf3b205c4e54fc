//! The Mask tab's brush: what a dab does, its edge, the stroke engine's
//! numbers (from the brush's field table), pen pressure and symmetry.

use eframe::egui;

use crate::mask::{BrushMode, FalloffCurve};
use crate::ui::painting::{PaintTarget, Painting};
use crate::ui::panels::rows::field_row;
use crate::ui::viewport::view_controls::ViewTool;

impl Painting<'_> {
    pub(in crate::ui) fn brush_settings(&mut self, ui: &mut egui::Ui) {
        let b = &mut self.tool.brush;
        ui.horizontal(|ui| {
            for mode in BrushMode::ALL {
                let help = match mode {
                    BrushMode::Paint => "Paints the brush's value β",
                    BrushMode::Erase => "The pattern: β toward 0; the paint layer: removes paint",
                    BrushMode::Blur => "Softens β under the brush",
                    BrushMode::Smudge => "Drags β along the stroke",
                    BrushMode::Fill => "A click fills the region, texture island or face under it with the value",
                };
                ui.selectable_value(&mut b.mode, mode, mode.label()).on_hover_text(help);
            }
        });
        let defaults = crate::mask::Brush::default();
        egui::Grid::new("brush").num_columns(2).show(ui, |ui| {
            ui.label("Falloff").on_hover_text("The edge's shape beyond the hard core");
            let combo = egui::ComboBox::from_id_salt("falloff").selected_text(b.falloff.label()).show_ui(ui, |ui| {
                for curve in FalloffCurve::ALL {
                    ui.selectable_value(&mut b.falloff, curve, curve.label());
                }
            });
            combo.response.accessible_name("Brush falloff");
            ui.end_row();
            for spec in &crate::mask::BRUSH_FIELDS[..5] {
                field_row(ui, spec, None, b, &defaults);
            }
        });
        egui::CollapsingHeader::new("Stroke, pressure and symmetry")
            .id_salt("stroke settings")
            .show(ui, |ui| self.stroke_settings(ui));
        if self.tool.brush.mode == BrushMode::Fill {
            self.fill_settings(ui);
        }
        let mut on_model = self.tool.tool == ViewTool::Paint;
        let response = ui
            .checkbox(&mut on_model, "Paint on the model")
            .on_hover_text("Left drag in the 3D view paints; right drag orbits (also the viewport's Paint button, P)");
        if response.changed() {
            self.tool.tool = if on_model { ViewTool::Paint } else { ViewTool::Orbit };
        }
        ui.weak("Shift-click: a straight line from the last stroke's end");
    }

    /// Spacing, stabilizer, jitter, pressure and symmetry (folded by default).
    fn stroke_settings(&mut self, ui: &mut egui::Ui) {
        let defaults = crate::mask::Brush::default();
        let b = &mut self.tool.brush;
        egui::Grid::new("stroke").num_columns(2).show(ui, |ui| {
            for spec in &crate::mask::BRUSH_FIELDS[5..] {
                field_row(ui, spec, None, b, &defaults);
            }
        });
        ui.horizontal(|ui| {
            let help = "Pen pressure (a tablet's, where the system reports it as touch force; a mouse presses \
                        fully). egui does not report pen tilt.";
            ui.label("Pressure scales").on_hover_text(help);
            ui.checkbox(&mut b.pressure.size, "size").on_hover_text(help);
            ui.checkbox(&mut b.pressure.opacity, "opacity").on_hover_text(help);
        });
        self.symmetry_settings(ui);
    }

    fn fill_settings(&mut self, ui: &mut egui::Ui) {
        let surface = self.tool.target == PaintTarget::Surface;
        ui.horizontal(|ui| {
            for by in crate::mask::FillBy::ALL {
                let enabled = surface || by == crate::mask::FillBy::Region;
                ui.add_enabled_ui(enabled, |ui| {
                    ui.selectable_value(&mut self.tool.fill_by, by, by.label())
                        .on_disabled_hover_text("On the surface's paint layer: the pattern has no faces or islands");
                });
            }
        });
        ui.add(egui::Slider::new(&mut self.tool.fill_tolerance, 0.0..=1.0).text("tolerance"))
            .on_hover_text("A region of β takes the connected texels within this much of the clicked β")
            .accessible_name("Fill tolerance");
    }

    /// Mirror planes and repeats along the length; the surface's paint layer only.
    fn symmetry_settings(&mut self, ui: &mut egui::Ui) {
        let surface = self.tool.target == PaintTarget::Surface;
        let closed = self.work.scene.shape.periodic().0;
        let help = "Each dab is repeated at its mirror images across the model's planes, found on the surface \
                    (the paint layer; the tiled pattern repeats on its own)";
        ui.add_enabled_ui(surface, |ui| {
            ui.horizontal(|ui| {
                ui.label("Mirror").on_hover_text(help).on_disabled_hover_text(help);
                for (axis, name) in ["X", "Y", "Z"].iter().enumerate() {
                    ui.checkbox(&mut self.tool.symmetry.mirror[axis], *name).on_hover_text(help);
                }
                let repeats_help = "Copies at equal steps along the surface's closed length (the tube's spiral, \
                                    around the sphere); 1 = none";
                ui.add_enabled_ui(closed, |ui| {
                    ui.label("Repeats").on_hover_text(repeats_help).on_disabled_hover_text(repeats_help);
                    ui.add(egui::DragValue::new(&mut self.tool.symmetry.repeats).range(1..=64))
                        .on_hover_text(repeats_help)
                        .accessible_name("Symmetry repeats");
                });
            });
        });
    }
}
