//! Small labelled editors shared by the panels. Every field gets an
//! accessible name ("Material 1 diffuse red"), so screen readers and the GUI
//! tests find it, a tooltip saying what it does, its range and its default,
//! and a right-click menu that resets it to the default.
//!
//! Colours: the numbers are written to the framebuffer unconverted (the
//! renderer's output is display-referred, as in the seed), so a swatch shows
//! the number × 255 as its sRGB byte, and the picker edits in those terms.

use eframe::egui;
use glam::Vec3;

/// The swatch colour of a scene colour: each number × 255 as an sRGB byte,
/// exactly what the renderer writes for it.
pub fn swatch_color(color: Vec3) -> egui::Color32 {
    let byte = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
    egui::Color32::from_rgb(byte(color.x), byte(color.y), byte(color.z))
}

/// `#rrggbb` of a scene colour (the swatch's bytes).
pub fn hex_of(color: Vec3) -> String {
    swatch_color(color).to_hex()[..7].to_owned()
}

/// A colour from `#rgb`, `#rrggbb` (the `#` optional), as numbers in [0, 1].
pub fn parse_hex(text: &str) -> Option<Vec3> {
    let digits = text.trim().trim_start_matches('#');
    let wide = match digits.len() {
        3 => digits.chars().flat_map(|c| [c, c]).collect::<String>(),
        6 => digits.to_owned(),
        _ => return None,
    };
    let color = egui::Color32::from_hex(&format!("#{wide}")).ok()?;
    Some(Vec3::new(color.r() as f32, color.g() as f32, color.b() as f32) / 255.0)
}

/// Adds "Reset to default" to `response`'s right-click menu; true when chosen.
pub(crate) fn reset_menu(response: &egui::Response, default: &str) -> bool {
    let mut reset = false;
    response.context_menu(|ui| {
        if ui.button(format!("Reset to default ({default})")).clicked() {
            reset = true;
            ui.close();
        }
    });
    reset
}

/// The size of each of three number fields sharing what is left of the
/// row up to the panel's visible edge (its clip rectangle: inside a scroll
/// area the available width is unbounded), so the third is never cut off —
/// down to a width that still shows "0.550" (the panel is at least that wide).
pub(crate) fn third_of_the_row(ui: &egui::Ui) -> egui::Vec2 {
    let spacing = ui.spacing().item_spacing.x;
    let room = ui.clip_rect().max.x - ui.cursor().min.x - spacing;
    let width = ((room - 2.0 * spacing) / 3.0).clamp(MIN_NUMBER_WIDTH, 72.0);
    egui::vec2(width, ui.spacing().interact_size.y)
}

/// The narrowest a number field gets: "0.550" and "x 2.00" still show whole.
pub const MIN_NUMBER_WIDTH: f32 = 46.0;

/// A button filled with the colour's swatch bytes.
pub(crate) fn swatch(ui: &mut egui::Ui, color: Vec3) -> egui::Response {
    let (rect, response) = ui.allocate_exact_size(ui.spacing().interact_size, egui::Sense::click());
    let visuals = ui.style().interact(&response);
    ui.painter().rect_filled(rect, visuals.corner_radius, swatch_color(color));
    ui.painter().rect_stroke(rect, visuals.corner_radius, visuals.bg_stroke, egui::StrokeKind::Inside);
    response
}

/// The swatch's popup (click): the colour picker, a hex field (`#rrggbb`
/// applies as soon as it is complete, `#rgb` on Enter) and reset. The picker
/// edits linear values and shows them as sRGB: it is handed the numbers
/// decoded from sRGB, so it shows (and returns) the numbers themselves.
pub(crate) fn swatch_popup(swatch: &egui::Response, name: &str, color: &mut Vec3, default: Vec3) -> bool {
    let mut changed = false;
    egui::Popup::menu(swatch).close_behavior(egui::PopupCloseBehavior::CloseOnClickOutside).show(|ui| {
        let linear = color.to_array().map(|c| egui::ecolor::linear_from_gamma(c.clamp(0.0, 1.0)));
        let mut hsva = egui::ecolor::Hsva::from_rgb(linear);
        ui.spacing_mut().slider_width = 240.0;
        if egui::widgets::color_picker::color_picker_hsva_2d(ui, &mut hsva, egui::widgets::color_picker::Alpha::Opaque)
        {
            *color = Vec3::from_array(hsva.to_rgb().map(egui::ecolor::gamma_from_linear));
            changed = true;
        }
        changed |= hex_field(ui, name, color);
        if ui.button(format!("Reset to default ({})", hex_of(default))).clicked() {
            *color = default;
            changed = true;
            ui.close();
        }
    });
    changed
}

/// The hex entry of a colour; true when it set the colour.
fn hex_field(ui: &mut egui::Ui, name: &str, color: &mut Vec3) -> bool {
    let id = egui::Id::unique((name, "hex entry"));
    let mut text = ui.data_mut(|d| d.get_temp::<String>(id)).unwrap_or_else(|| hex_of(*color));
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label("Hex");
        let edit = egui::TextEdit::singleline(&mut text).desired_width(72.0).char_limit(7);
        let response = ui.add(edit).accessible_name(format!("{name} hex"));
        // Six digits apply as they are typed; a short code on Enter or focus loss.
        let six_digits = text.trim().trim_start_matches('#').len() == 6;
        let complete = (response.changed() && six_digits) || response.lost_focus();
        match parse_hex(&text).filter(|_| complete) {
            Some(parsed) => {
                *color = parsed;
                changed = true;
                ui.data_mut(|d| d.remove::<String>(id));
            }
            None if response.has_focus() || complete => {
                ui.data_mut(|d| d.insert_temp(id, text.clone()));
            }
            None => {
                ui.data_mut(|d| d.remove::<String>(id));
            }
        }
        if parse_hex(&text).is_none() {
            ui.colored_label(ui.visuals().error_fg_color, "#rrggbb or #rgb");
        }
    });
    changed
}

/// A two-column grid with the given id.
pub fn grid(ui: &mut egui::Ui, id: &str, add: impl FnOnce(&mut egui::Ui)) {
    egui::Grid::new(id).num_columns(2).spacing([8.0, 4.0]).show(ui, add);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_swatch_byte_is_the_number_times_255() {
        assert_eq!(swatch_color(Vec3::new(0.55, 0.08, 0.06)), egui::Color32::from_rgb(140, 20, 15));
        assert_eq!(swatch_color(Vec3::new(0.1, 2.0, -1.0)), egui::Color32::from_rgb(26, 255, 0));
        assert_eq!(hex_of(Vec3::new(1.0, 0.0, 0.5)), "#ff0080");
    }

    #[test]
    fn the_picker_shows_and_returns_the_numbers() {
        for v in [0.0_f32, 0.1, 0.55, 0.999, 1.0] {
            let linear = egui::ecolor::linear_from_gamma(v);
            let shown = egui::Rgba::from_rgb(linear, linear, linear);
            assert_eq!(egui::Color32::from(shown).r(), (v * 255.0).round() as u8, "{v}");
            assert!((egui::ecolor::gamma_from_linear(linear) - v).abs() < 1e-5, "{v} round-trips");
        }
    }

    #[test]
    fn hex_entry_reads_short_and_long_forms() {
        assert_eq!(parse_hex("#ff0000"), Some(Vec3::new(1.0, 0.0, 0.0)));
        assert_eq!(parse_hex("0f0"), Some(Vec3::new(0.0, 1.0, 0.0)));
        assert_eq!(parse_hex(" #8C140F "), Some(Vec3::new(140.0, 20.0, 15.0) / 255.0));
        for bad in ["", "#12", "#1234567", "#gg0000", "red"] {
            assert_eq!(parse_hex(bad), None, "{bad}");
        }
    }
}
