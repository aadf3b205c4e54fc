//! The Mask tab: mask operations, the brush, the canvas, and painting on
//! the model in the 3D view.

use eframe::egui;
use glam::DVec2;

use super::EditorApp;
use super::files::DialogKind;
use super::mask_canvas;
use super::painting::{PaintTool, StrokeEvent};
use super::view_controls::ViewTool;
use crate::mask::{BlendMask, ImportChannel, RADIUS_RANGE};

/// Sizes offered for a new mask.
const NEW_SIZES: [u32; 5] = [256, 512, 1024, 2048, 4096];

impl EditorApp {
    fn mask_operations(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        ui.horizontal_wrapped(|ui| {
            ui.menu_button("New…", |ui| {
                egui::ComboBox::from_label("size")
                    .selected_text(format!("{0} × {0}", self.paint_tool.new_size))
                    .show_ui(ui, |ui| {
                        for size in NEW_SIZES {
                            ui.selectable_value(&mut self.paint_tool.new_size, size, format!("{size} × {size}"));
                        }
                    });
                ui.add(egui::Slider::new(&mut self.paint_tool.new_fill, 0.0..=1.0).text("fill β"))
                    .on_hover_text("β of every texel of the new mask (0 = material 0)");
                if ui.button("Create").clicked() {
                    let size = self.paint_tool.new_size;
                    self.replace_mask(BlendMask::filled(size, size, self.paint_tool.new_fill));
                    ui.close();
                }
            });
            if ui.button("Clear").on_hover_text("β = 0 everywhere (material 0)").clicked() {
                self.fill_mask(0.0);
            }
            if ui.button("Invert").on_hover_text("β ↦ 1 − β").clicked() {
                self.invert_mask();
            }
            if ui.button("Fill").on_hover_text("Everything to the brush value").clicked() {
                self.fill_mask(self.paint_tool.brush.target());
            }
            if ui.button("Import…").on_hover_text("An image (PNG, JPEG) becomes the mask").clicked() {
                self.spawn_dialog(&ctx, DialogKind::ImportMask);
            }
            if ui.button("Export…").on_hover_text("Write the mask as a PNG").clicked() {
                self.spawn_dialog(&ctx, DialogKind::ExportMask);
            }
        });
        ui.horizontal(|ui| {
            ui.label("Import β from").on_hover_text("Which channel of an imported image becomes β");
            ui.radio_value(&mut self.paint_tool.import_channel, ImportChannel::Red, "red");
            ui.radio_value(&mut self.paint_tool.import_channel, ImportChannel::Luminance, "luminance");
        });
    }

    fn brush_settings(&mut self, ui: &mut egui::Ui) {
        let b = &mut self.paint_tool.brush;
        egui::Grid::new("brush").num_columns(2).show(ui, |ui| {
            let (lo, hi) = RADIUS_RANGE;
            let help = format!("The brush's radius in mask texels ({lo} to {hi}; default 16). [ and ] change it");
            ui.label("Radius").on_hover_text(&help);
            ui.add(egui::Slider::new(&mut b.radius, lo..=hi).logarithmic(true).suffix(" texels"))
                .on_hover_text(&help)
                .accessible_name("Brush radius");
            ui.end_row();
            let help = "Fraction of the radius painted at full strength; the edge fades to 0 (0 to 1; default 0.6)";
            ui.label("Hardness").on_hover_text(help);
            ui.add(egui::Slider::new(&mut b.hardness, 0.0..=1.0)).on_hover_text(help).accessible_name("Brush hardness");
            ui.end_row();
            let help = "How far one stamp moves β toward the value (0 to 1; default 1)";
            ui.label("Strength").on_hover_text(help);
            ui.add(egui::Slider::new(&mut b.strength, 0.0..=1.0)).on_hover_text(help).accessible_name("Brush strength");
            ui.end_row();
            let help = "The β the brush paints: 0 = material 0, 1 = material 1 (default 1)";
            ui.label("Value β").on_hover_text(help);
            ui.add(egui::Slider::new(&mut b.value, 0.0..=1.0)).on_hover_text(help).accessible_name("Brush value");
            ui.end_row();
        });
        ui.checkbox(&mut b.eraser, "Eraser (paints β toward 0)");
        let mut on_model = self.paint_tool.tool == ViewTool::Paint;
        let response = ui
            .checkbox(&mut on_model, "Paint on the model")
            .on_hover_text("Left drag in the 3D view paints; right drag orbits (also the viewport's Paint button, P)");
        if response.changed() {
            self.paint_tool.tool = if on_model { ViewTool::Paint } else { ViewTool::Orbit };
        }
    }

    /// The Mask tab's content.
    pub(super) fn mask_panel(&mut self, ui: &mut egui::Ui) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            self.mask_operations(ui);
            ui.separator();
            self.brush_settings(ui);
            ui.separator();
            let texture = self.mask_image.sync(ui.ctx(), self.document.mask());
            let size = (self.document.mask().width(), self.document.mask().height());
            let events = mask_canvas::show(ui, &mut self.canvas_view, &texture, size, self.paint_tool.brush.radius);
            for event in events {
                self.stroke(event);
            }
            let bytes = self.document.mask_history_bytes() as f64;
            let history = if bytes < 1_048_576.0 {
                format!("{:.0} KB", bytes / 1024.0)
            } else {
                format!("{:.1} MB", bytes / 1_048_576.0)
            };
            ui.weak(format!("{} × {} texels · undo history {history}", size.0, size.1));
            ui.weak("Scroll: zoom · right drag: pan");
        });
    }

    /// Painting in the 3D view: left drag paints where the surface is under
    /// the pointer; the brush outline follows the pointer.
    pub(super) fn paint_on_model(&mut self, ui: &egui::Ui, response: &egui::Response) {
        let rect = response.rect;
        let aspect = f64::from(rect.width() / rect.height().max(1.0));
        let ndc = |pos: egui::Pos2| {
            DVec2::new(
                f64::from((pos.x - rect.min.x) / rect.width()) * 2.0 - 1.0,
                1.0 - f64::from((pos.y - rect.min.y) / rect.height()) * 2.0,
            )
        };
        let pick = |app: &mut Self, pos: egui::Pos2| {
            let mesh = app.meshes.request(&app.scene.shape).ok()?;
            PaintTool::pick(&mesh, &app.scene, app.document.mask(), aspect, ndc(pos))
        };
        let primary = egui::PointerButton::Primary;
        if let Some(pos) = response.interact_pointer_pos() {
            let pressed = response.drag_started_by(primary) || response.clicked_by(primary);
            if (pressed || response.dragged_by(primary))
                && let Some(point) = pick(self, pos)
            {
                let event =
                    if self.paint_tool.is_stroking() { StrokeEvent::Move(point) } else { StrokeEvent::Begin(point) };
                self.stroke(event);
            }
        }
        if response.drag_stopped_by(primary) || response.clicked_by(primary) {
            self.stroke(StrokeEvent::End);
        }
        if let Some(pos) = response.hover_pos()
            && let (Some(a), Some(b)) = (pick(self, pos), pick(self, pos + egui::vec2(1.0, 0.0)))
        {
            // Texels per point on screen, from the neighbouring point's texel.
            let per_point = (a.0 - b.0).hypot(a.1 - b.1).max(1e-6);
            let radius = (self.paint_tool.brush.radius / per_point).clamp(1.0, rect.width());
            ui.painter().with_clip_rect(rect).circle_stroke(pos, radius, egui::Stroke::new(1.0, egui::Color32::YELLOW));
        }
    }
}
