//! The Mask tab: the layer painted (the surface's paint layer or the tiled
//! pattern), its operations, the brush, the canvas, and painting on the
//! model in the 3D view.

use eframe::egui;

use crate::mask::{BlendMask, DENSITY_RANGE, ImportChannel, layer_bytes};
use crate::ui::files::DialogKind;
use crate::ui::painting::mask_canvas::{self, CanvasImage};
use crate::ui::painting::{PaintTarget, Painting, StrokeEvent, rim};

/// Sizes offered for a new mask.
const NEW_SIZES: [u32; 5] = [256, 512, 1024, 2048, 4096];

impl Painting<'_> {
    fn layer_choice(&mut self, ui: &mut egui::Ui) {
        let mut pattern = self.tool.target == PaintTarget::Pattern;
        let help = "Off (default): strokes go on the surface's own paint layer and show once, where painted. \
                    On: strokes go on the tiled pattern mask and repeat in every tile. \
                    The canvas and Clear / Fill / Invert / Import / Export act on the chosen layer.";
        if ui.checkbox(&mut pattern, "Paint the pattern (repeats)").on_hover_text(help).changed() {
            self.work.end_stroke();
            self.tool.target = if pattern { PaintTarget::Pattern } else { PaintTarget::Surface };
        }
    }

    fn density_menu(&mut self, ui: &mut egui::Ui) {
        let (pw, ph) = (self.work.document.paint().width(), self.work.document.paint().height());
        let current = self.tool.density(&self.work.scene.shape, pw);
        ui.menu_button("Density…", |ui| {
            let (lo, hi) = DENSITY_RANGE;
            ui.add(egui::Slider::new(&mut self.tool.density, lo..=hi).logarithmic(true).suffix(" texels/unit"))
                .on_hover_text(
                    "Texels per model unit along the surface's longest row; texels are square on the surface",
                )
                .accessible_name("Paint density");
            let (w, h) = self.tool.layer_size(&self.work.scene.shape, self.tool.density);
            let mib = (layer_bytes(w, h) as f64 * 5.0 / 3.0) / 1_048_576.0;
            ui.label(format!("{w} × {h} texels · about {mib:.1} MB (CPU and GPU)"));
            ui.weak(format!("now {pw} × {ph} at {current:.0} texels/unit"));
            if ui.button("Apply").on_hover_text("Resample the paint layer to this density (one undo step)").clicked() {
                let density = self.tool.density;
                self.set_paint_density(density);
                ui.close();
            }
        });
    }

    /// A painted layer made for another surface (after a shape change) has
    /// texels that are not square on this one: stamps come out stretched.
    /// Offers to resample it to this surface at the document's density (one
    /// undo step), on the Density… row so nothing below moves.
    fn refit_offer(&mut self, ui: &mut egui::Ui) {
        let paint = self.work.document.paint();
        let (w, h) = (paint.width(), paint.height());
        if paint.is_empty() {
            return;
        }
        let (fw, fh) = self.tool.layer_size(&self.work.scene.shape, self.tool.density);
        let stretch = ((f64::from(w) / f64::from(h.max(1))) / (f64::from(fw) / f64::from(fh.max(1)))).ln().abs();
        if stretch <= 1.1f64.ln() {
            return;
        }
        let help = format!(
            "This paint layer ({w} × {h}) was made for another surface: its texels are {:.1}× longer one way \
             than the other here, so stamps come out stretched. Refit resamples it to {fw} × {fh} (one undo step).",
            stretch.exp()
        );
        let button = egui::Button::new(egui::RichText::new("Refit to this surface").color(ui.visuals().warn_fg_color));
        if ui.add(button).on_hover_text(help).clicked() {
            let density = self.tool.density;
            self.set_paint_density(density);
        }
    }

    /// Clear, Invert, Fill and the layer's menus; returns the file dialog asked for.
    fn mask_operations(&mut self, ui: &mut egui::Ui) -> Option<DialogKind> {
        let mut dialog = None;
        let surface = self.tool.target == PaintTarget::Surface;
        let layer = if surface { "paint layer" } else { "pattern" };
        // The layer's own menu on a row of its own: the buttons below wrap
        // the same way for both layers, so switching moves no row.
        ui.horizontal(|ui| {
            if surface {
                self.density_menu(ui);
                self.refit_offer(ui);
            } else {
                self.new_mask_menu(ui);
            }
        });
        ui.horizontal_wrapped(|ui| {
            let clear = if surface {
                "Nothing painted: the pattern shows everywhere"
            } else {
                "β = 0 everywhere (material 0)"
            };
            if ui.button("Clear").on_hover_text(clear).clicked() {
                self.clear_layer();
            }
            if ui.button("Invert").on_hover_text(format!("β ↦ 1 − β on the {layer}")).clicked() {
                self.invert_layer();
            }
            if ui.button("Fill").on_hover_text(format!("The whole {layer} to the brush value")).clicked() {
                self.fill_layer(self.tool.brush.target());
            }
            let import = if surface {
                "An image becomes the paint layer (grey = β, alpha = coverage)"
            } else {
                "An image (PNG, JPEG) becomes the mask"
            };
            if ui.button("Import…").on_hover_text(import).clicked() {
                dialog = Some(DialogKind::ImportMask);
            }
            if ui.button("Export…").on_hover_text(format!("Write the {layer} as a PNG")).clicked() {
                dialog = Some(DialogKind::ExportMask);
            }
        });
        // Always there (disabled for the paint layer), so ticking "Paint the
        // pattern" never moves the rows below under the pointer.
        ui.add_enabled_ui(!surface, |ui| {
            ui.horizontal(|ui| {
                let help = if surface {
                    "For the pattern: an image imported into the paint layer gives grey and alpha"
                } else {
                    "Which channel of an imported image becomes β"
                };
                ui.label("Import β from").on_hover_text(help).on_disabled_hover_text(help);
                ui.radio_value(&mut self.tool.import_channel, ImportChannel::Red, "red");
                ui.radio_value(&mut self.tool.import_channel, ImportChannel::Luminance, "luminance");
            });
        });
        dialog
    }

    fn new_mask_menu(&mut self, ui: &mut egui::Ui) {
        {
            ui.menu_button("New…", |ui| {
                egui::ComboBox::from_label("size").selected_text(format!("{0} × {0}", self.tool.new_size)).show_ui(
                    ui,
                    |ui| {
                        for size in NEW_SIZES {
                            ui.selectable_value(&mut self.tool.new_size, size, format!("{size} × {size}"));
                        }
                    },
                );
                ui.add(egui::Slider::new(&mut self.tool.new_fill, 0.0..=1.0).text("fill β"))
                    .on_hover_text("β of every texel of the new mask (0 = material 0)");
                if ui.button("Create").clicked() {
                    let size = self.tool.new_size;
                    self.replace_mask(BlendMask::filled(size, size, self.tool.new_fill));
                    ui.close();
                }
            });
        }
    }

    /// The Mask tab's content; returns the file dialog it asks for (Import…, Export…).
    pub(in crate::ui) fn mask_panel(&mut self, ui: &mut egui::Ui) -> Option<DialogKind> {
        egui::ScrollArea::vertical()
            .show(ui, |ui| {
                self.layer_choice(ui);
                let dialog = self.mask_operations(ui);
                ui.separator();
                self.brush_settings(ui);
                self.generator_section(ui);
                ui.separator();
                let events = self.canvas(ui);
                for event in events {
                    self.stroke(event);
                }
                let bytes = self.work.document.mask_history_bytes() as f64;
                let history = if bytes < 1_048_576.0 {
                    format!("{:.0} KB", bytes / 1024.0)
                } else {
                    format!("{:.1} MB", bytes / 1_048_576.0)
                };
                let size = self.target_size();
                let density = match self.tool.target {
                    PaintTarget::Surface => {
                        let per_unit = self.tool.density(&self.work.scene.shape, size.0);
                        format!(" · {per_unit:.0} texels/unit")
                    }
                    PaintTarget::Pattern => String::new(),
                };
                ui.weak(format!("{} × {} texels{density} · undo history {history}", size.0, size.1));
                ui.weak("Scroll: zoom · right drag: pan");
                dialog
            })
            .inner
    }

    /// The size in texels of the layer the tool paints.
    pub(super) fn target_size(&mut self) -> (u32, u32) {
        match self.tool.target {
            PaintTarget::Pattern => (self.work.document.mask().width(), self.work.document.mask().height()),
            PaintTarget::Surface => self.paint_size_for_stroke(),
        }
    }

    /// The canvas of the target layer: the pattern as a tile, or the paint
    /// layer over the whole surface with the pattern faint beneath it.
    fn canvas(&mut self, ui: &mut egui::Ui) -> Vec<StrokeEvent> {
        self.tool.read_pressure(ui);
        let pattern = self.tool.mask_image.sync(ui.ctx(), self.work.document.mask());
        let radius = self.tool.dab_radius();
        let size = self.target_size();
        match self.tool.target {
            PaintTarget::Pattern => {
                let images =
                    [CanvasImage { texture: &pattern, repeats: egui::Vec2::splat(1.0), tint: egui::Color32::WHITE }];
                // A pattern dab is a disc in the pattern's texels.
                let disc = |c: (f32, f32)| rim(radius).map(|(dx, dy)| (c.0 + dx, c.1 + dy)).collect();
                mask_canvas::show(ui, &mut self.tool.canvas[1], &images, size, &disc)
            }
            PaintTarget::Surface => {
                let paint = self.tool.paint_image.sync(ui.ctx(), self.work.document.paint());
                let scale = self.work.scene.texture_transform.scale;
                let images = [
                    CanvasImage {
                        texture: &pattern,
                        repeats: egui::vec2(scale.x, scale.y),
                        tint: egui::Color32::from_gray(70),
                    },
                    CanvasImage { texture: &paint, repeats: egui::Vec2::splat(1.0), tint: egui::Color32::WHITE },
                ];
                // A paint-layer dab is round on the surface: its footprint's rows.
                let atlas = self.tool.atlas(&self.work.scene.shape, size).ok();
                let footprint =
                    |c: (f32, f32)| atlas.as_ref().map_or_else(Vec::new, |a| a.footprint_outline(radius, c));
                mask_canvas::show(ui, &mut self.tool.canvas[0], &images, size, &footprint)
            }
        }
    }
}
