//! Small labelled editors shared by the panels. Every field gets an
//! accessible name ("Material 1 diffuse red"), so screen readers and the GUI
//! tests find it, a tooltip saying what it does, its range and its default,
//! and a right-click menu that resets it to the default.
//!
//! Colours: the numbers are written to the framebuffer unconverted (the
//! renderer's output is display-referred, as in the seed), so a swatch shows
//! the number × 255 as its sRGB byte, and the picker edits in those terms.

use std::ops::RangeInclusive;

use eframe::egui;
use glam::Vec3;

/// What a row edits: its accessible name, its visible label and what it does.
#[derive(Clone, Copy, Debug)]
pub struct Field<'a> {
    /// The accessible name (unique in the window).
    pub name: &'a str,
    /// The visible label (plain language).
    pub label: &'a str,
    /// What it does, for the tooltip (range and default are added).
    pub help: &'a str,
}

impl<'a> Field<'a> {
    /// A field whose label is also its name.
    pub fn new(name: &'a str, label: &'a str, help: &'a str) -> Self {
        Self { name, label, help }
    }
}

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

fn tooltip(field: Field<'_>, range: &str, default: &str) -> String {
    format!("{}\nRange {range}; default {default}. Right-click to reset.", field.help)
}

/// Adds "Reset to default" to `response`'s right-click menu; true when chosen.
fn reset_menu(response: &egui::Response, default: &str) -> bool {
    let mut reset = false;
    response.context_menu(|ui| {
        if ui.button(format!("Reset to default ({default})")).clicked() {
            reset = true;
            ui.close();
        }
    });
    reset
}

/// A grid row: label, swatch (click: picker, hex entry and reset), then R,
/// G, B drag values (right-click: reset). Returns whether it changed.
pub fn color_row(ui: &mut egui::Ui, field: Field<'_>, color: &mut Vec3, default: Vec3) -> bool {
    let help = tooltip(field, "0 to 10 per channel (the swatch shows up to 1)", &hex_of(default));
    ui.label(field.label).on_hover_text(&help);
    let mut changed = false;
    ui.horizontal(|ui| {
        let swatch = swatch(ui, *color).on_hover_text(&help).accessible_name(format!("{} color", field.name));
        changed |= swatch_popup(&swatch, field.name, color, default);
        let size = third_of_the_row(ui);
        let mut reset = false;
        for (channel, value) in ["red", "green", "blue"].iter().zip(color.as_mut()) {
            let drag = egui::DragValue::new(value).range(0.0..=10.0).speed(0.005).max_decimals(3);
            let response =
                ui.add_sized(size, drag).on_hover_text(&help).accessible_name(format!("{} {channel}", field.name));
            changed |= response.changed();
            reset |= reset_menu(&response, &hex_of(default));
        }
        if reset {
            *color = default;
            changed = true;
        }
    });
    ui.end_row();
    changed
}

/// The size of each of three number fields sharing what is left of the
/// row up to the panel's visible edge (its clip rectangle: inside a scroll
/// area the available width is unbounded), so the third is never cut off —
/// down to a width that still shows "0.550" (the panel is at least that wide).
fn third_of_the_row(ui: &egui::Ui) -> egui::Vec2 {
    let spacing = ui.spacing().item_spacing.x;
    let room = ui.clip_rect().max.x - ui.cursor().min.x - spacing;
    let width = ((room - 2.0 * spacing) / 3.0).clamp(MIN_NUMBER_WIDTH, 72.0);
    egui::vec2(width, ui.spacing().interact_size.y)
}

/// The narrowest a number field gets: "0.550" and "x 2.00" still show whole.
pub const MIN_NUMBER_WIDTH: f32 = 46.0;

/// A button filled with the colour's swatch bytes.
fn swatch(ui: &mut egui::Ui, color: Vec3) -> egui::Response {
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
fn swatch_popup(swatch: &egui::Response, name: &str, color: &mut Vec3, default: Vec3) -> bool {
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

/// A grid row: label and one f32 drag value.
pub fn drag_row(
    ui: &mut egui::Ui,
    field: Field<'_>,
    value: &mut f32,
    default: f32,
    range: RangeInclusive<f32>,
    speed: f64,
) -> bool {
    number_row(ui, field, value, default, range, |drag| drag.speed(speed).max_decimals(4))
}

/// A grid row: label and one whole-number drag value. An `expensive` count
/// (a mesh resolution) applies a typed number on Enter or when the field
/// loses focus, not at every keystroke; dragging stays live.
pub fn count_row(
    ui: &mut egui::Ui,
    field: Field<'_>,
    value: &mut u32,
    default: u32,
    range: RangeInclusive<u32>,
    expensive: bool,
) -> bool {
    number_row(ui, field, value, default, range, |drag| drag.speed(1.0).update_while_editing(!expensive))
}

/// The row both number rows share: label, the drag value `configure` sets
/// up, tooltip with range and default, and the reset menu.
fn number_row<N: egui::emath::Numeric + std::fmt::Display>(
    ui: &mut egui::Ui,
    field: Field<'_>,
    value: &mut N,
    default: N,
    range: RangeInclusive<N>,
    configure: impl FnOnce(egui::DragValue<'_>) -> egui::DragValue<'_>,
) -> bool {
    let help = tooltip(field, &format!("{} to {}", range.start(), range.end()), &default.to_string());
    ui.label(field.label).on_hover_text(&help);
    let response = ui.add(configure(egui::DragValue::new(value).range(range))).on_hover_text(&help);
    let response = response.accessible_name(field.name);
    let mut changed = response.changed();
    if reset_menu(&response, &default.to_string()) {
        *value = default;
        changed = true;
    }
    ui.end_row();
    changed
}

/// A grid row: label and x, y, z drag values.
pub fn vec3_row(ui: &mut egui::Ui, field: Field<'_>, value: &mut Vec3, default: Vec3, speed: f64) -> bool {
    let shown = format!("({}, {}, {})", default.x, default.y, default.z);
    let help = tooltip(field, "−10000 to 10000", &shown);
    ui.label(field.label).on_hover_text(&help);
    let mut changed = false;
    ui.horizontal(|ui| {
        let size = third_of_the_row(ui);
        let mut reset = false;
        for (axis, v) in ["x", "y", "z"].iter().zip(value.as_mut()) {
            let drag = egui::DragValue::new(v).range(-1e4..=1e4).speed(speed).prefix(format!("{axis} "));
            let response =
                ui.add_sized(size, drag).on_hover_text(&help).accessible_name(format!("{} {axis}", field.name));
            changed |= response.changed();
            reset |= reset_menu(&response, &shown);
        }
        if reset {
            *value = default;
            changed = true;
        }
    });
    ui.end_row();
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
