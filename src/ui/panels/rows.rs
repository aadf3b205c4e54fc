//! Panel rows driven by the field table (`scene::field_table`): each row
//! takes its label, tooltip, offered range, step, unit and default from the
//! field's one declaration. A value the editor clamps (typed beyond what
//! the widget offers, or not a number) is kept in range *and* a note under
//! the row says what happened.

use std::fmt::Display;

use eframe::egui;
use egui::emath::Numeric;
use glam::Vec3;

use crate::scene::fields::{FieldInfo, FieldSpec, Slot, Widget};
use crate::ui::widgets::{hex_of, reset_menu, swatch, swatch_popup, third_of_the_row};

/// How long the note about a clamped value stays, seconds.
const NOTE_SECONDS: f64 = 6.0;

/// A field's default, read once per row (the owner is cloned once).
#[derive(Clone, Copy)]
enum DefaultValue {
    Number(f32),
    Count(u32),
    Vec3(Vec3),
}

impl DefaultValue {
    fn of<T: Clone>(spec: &FieldSpec<T>, default: &T) -> Self {
        match (spec.slot)(&mut default.clone()) {
            Slot::Number(d) => Self::Number(*d),
            Slot::Count(d) => Self::Count(*d),
            Slot::Vec3(d) => Self::Vec3(*d),
        }
    }
}

/// A grid row (label, then the widget the field's table entry asks for)
/// editing `spec`'s value in `owner`; `group` prefixes the accessible name
/// ("Material 1" + "diffuse"). A clamp note takes a row of its own under
/// it. Returns whether the value changed.
pub fn field_row<T: Clone>(
    ui: &mut egui::Ui,
    spec: &FieldSpec<T>,
    group: Option<&str>,
    owner: &mut T,
    default: &T,
) -> bool {
    let name = group.map_or_else(|| spec.info.name.to_owned(), |g| format!("{g} {}", spec.info.name));
    let default = DefaultValue::of(spec, default);
    let help = row_tooltip(&spec.info, default);
    ui.label(spec.info.label).on_hover_text(&help);
    let changed = edit(ui, spec, &name, owner, default, &help);
    ui.end_row();
    if let Some(note) = note(ui, &name) {
        ui.label("");
        ui.add(note);
        ui.end_row();
    }
    changed
}

/// Only the widget of `spec` (no label), with its clamp note under it, for
/// a vertical layout.
pub fn field_widget<T: Clone>(ui: &mut egui::Ui, spec: &FieldSpec<T>, name: &str, owner: &mut T, default: &T) -> bool {
    let default = DefaultValue::of(spec, default);
    let help = row_tooltip(&spec.info, default);
    let changed = edit(ui, spec, name, owner, default, &help);
    if let Some(note) = note(ui, name) {
        ui.add(note);
    }
    changed
}

/// The widget of `spec`; a clamp it makes is kept as the field's note.
fn edit<T>(
    ui: &mut egui::Ui,
    spec: &FieldSpec<T>,
    name: &str,
    owner: &mut T,
    default: DefaultValue,
    help: &str,
) -> bool {
    let info = &spec.info;
    let mut clamped = None;
    let changed = match ((spec.slot)(owner), default) {
        (Slot::Number(v), DefaultValue::Number(d)) => real(ui, name, info, help, v, d, &mut clamped),
        (Slot::Count(v), DefaultValue::Count(d)) => count(ui, name, info, help, v, d, &mut clamped),
        (Slot::Vec3(v), DefaultValue::Vec3(d)) => vector(ui, name, info, help, v, d, &mut clamped),
        _ => false, // one slot function gives one kind
    };
    if let Some(text) = clamped {
        let until = ui.input(|i| i.time) + NOTE_SECONDS;
        ui.data_mut(|d| d.insert_temp(note_id(name), (text, until)));
    }
    changed
}

fn row_tooltip(info: &FieldInfo, default: DefaultValue) -> String {
    let (lo, hi) = info.offered_range();
    let u = info.unit;
    let range = match info.widget {
        Widget::Color => format!("{lo} to {hi} per channel (the swatch shows up to 1)"),
        _ => format!("{lo}{u} to {hi}{u}"),
    };
    let shown = match default {
        DefaultValue::Number(d) => format!("{d}{u}"),
        DefaultValue::Count(d) => d.to_string(),
        DefaultValue::Vec3(d) if info.widget == Widget::Color => hex_of(d),
        DefaultValue::Vec3(d) => format!("({}, {}, {})", d.x, d.y, d.z),
    };
    let fine = if info.widget == Widget::LogSlider { " Shift+drag: fine." } else { "" };
    format!("{}\nRange {range}; default {shown}.{fine} Right-click to reset.", info.help)
}

fn real(
    ui: &mut egui::Ui,
    name: &str,
    info: &FieldInfo,
    help: &str,
    value: &mut f32,
    default: f32,
    note: &mut Option<String>,
) -> bool {
    let (lo, hi) = info.offered_range();
    let before = *value;
    let response = match info.widget {
        Widget::Slider | Widget::LogSlider => {
            // The number box is as wide as the offered range's widest value,
            // so a value growing from 16 to 1024 moves nothing beside it.
            // egui shows more decimals the narrower the range: 0.250 on 0–1.
            let decimals = if hi - lo <= 1.5 {
                3
            } else if hi - lo <= 15.0 {
                2
            } else {
                1
            };
            let widest = [lo, hi].map(|v| format!("{v:.decimals$}{}", info.unit));
            let font = egui::TextStyle::Button.resolve(ui.style());
            let text = |t: &String| ui.painter().layout_no_wrap(t.clone(), font.clone(), egui::Color32::WHITE).size().x;
            let number = widest.iter().map(text).fold(0.0, f32::max) + 2.0 * ui.spacing().button_padding.x + 4.0;
            ui.scope(|ui| {
                // The slider takes what the row has left, so the row never grows past it.
                let gap = ui.spacing().item_spacing.x + 2.0;
                let slider_width = (ui.available_width() - number - gap).clamp(60.0, 260.0);
                let spacing = ui.spacing_mut();
                spacing.interact_size.x = spacing.interact_size.x.max(number);
                spacing.slider_width = slider_width;
                let slider = egui::Slider::new(value, lo..=hi)
                    .logarithmic(info.widget == Widget::LogSlider)
                    .smallest_positive(0.1_f64.min(f64::from(hi)))
                    .suffix(info.unit)
                    .clamping(egui::SliderClamping::Never);
                ui.add(slider)
            })
            .inner
        }
        _ => ui.add(egui::DragValue::new(value).speed(info.step).max_decimals(4).suffix(info.unit)),
    };
    let response = response.on_hover_text(help).accessible_name(name);
    let mut changed = response.changed();
    if changed && info.widget == Widget::LogSlider && response.dragged() && ui.input(|i| i.modifiers.shift) {
        *value = fine(before, *value, lo, hi);
    }
    if changed {
        *note = keep_offered(info, before, value);
    }
    if reset_menu(&response, &format!("{default}{}", info.unit)) {
        *value = default;
        changed = true;
    }
    changed
}

fn count(
    ui: &mut egui::Ui,
    name: &str,
    info: &FieldInfo,
    help: &str,
    value: &mut u32,
    default: u32,
    note: &mut Option<String>,
) -> bool {
    let before = *value;
    // A mesh resolution applies a typed number on Enter or focus loss, not
    // at every keystroke; dragging stays live.
    let live = info.widget != Widget::Resolution;
    let drag = egui::DragValue::new(value).speed(1.0).update_while_editing(live);
    let response = ui.add(drag).on_hover_text(help).accessible_name(name);
    let mut changed = response.changed();
    if changed {
        *note = keep_offered(info, before, value);
    }
    if reset_menu(&response, &default.to_string()) {
        *value = default;
        changed = true;
    }
    changed
}

/// Three numbers (x, y, z, or a colour's swatch then red, green, blue).
fn vector(
    ui: &mut egui::Ui,
    name: &str,
    info: &FieldInfo,
    help: &str,
    value: &mut Vec3,
    default: Vec3,
    note: &mut Option<String>,
) -> bool {
    let is_color = info.widget == Widget::Color;
    let default_text =
        if is_color { hex_of(default) } else { format!("({}, {}, {})", default.x, default.y, default.z) };
    let mut changed = false;
    ui.horizontal(|ui| {
        if is_color {
            let swatch = swatch(ui, *value).on_hover_text(help).accessible_name(format!("{} color", name));
            changed |= swatch_popup(&swatch, name, value, default);
        }
        let size = third_of_the_row(ui);
        let mut reset = false;
        let axes = if is_color { ["red", "green", "blue"] } else { ["x", "y", "z"] };
        for (axis, v) in axes.iter().zip(value.as_mut()) {
            let before = *v;
            let mut drag = egui::DragValue::new(v).speed(info.step).max_decimals(if is_color { 3 } else { 4 });
            if !is_color {
                drag = drag.prefix(format!("{axis} "));
            }
            let response = ui.add_sized(size, drag).on_hover_text(help).accessible_name(format!("{} {axis}", name));
            if response.changed() {
                changed = true;
                *note = keep_offered(info, before, v).or(note.take());
            }
            reset |= reset_menu(&response, &default_text);
        }
        if reset {
            *value = default;
            changed = true;
        }
    });
    changed
}

/// Keeps an edited number inside what the editor offers for `info`: a
/// non-number goes back to `before`, a number beyond the range stops at its
/// end. Returns what it did, for the note, when it did anything.
fn keep_offered<N: Numeric + Display>(info: &FieldInfo, before: N, value: &mut N) -> Option<String> {
    let (lo, hi) = info.offered_range();
    let (lo, hi) = (N::from_f64(f64::from(lo)), N::from_f64(f64::from(hi)));
    let typed = *value;
    let u = info.unit;
    if !typed.to_f64().is_finite() {
        *value = before;
        return Some(format!("{}: {typed} is not a number; kept {before}{u}", info.label));
    }
    if typed.to_f64() >= lo.to_f64() && typed.to_f64() <= hi.to_f64() {
        return None;
    }
    *value = if typed.to_f64() < lo.to_f64() { lo } else { hi };
    let file = if (info.min, info.max) != info.offered_range() {
        format!(" (a preset file may hold {} to {})", info.min, info.max)
    } else {
        String::new()
    };
    Some(format!("{}: {typed}{u} is outside {lo}{u} to {hi}{u}; set to {}{u}{file}", info.label, *value))
}

/// The note of the field `name`, while it is fresh (a new one replaces
/// the old; a note stays for [`NOTE_SECONDS`]).
fn note(ui: &egui::Ui, name: &str) -> Option<egui::Label> {
    let id = note_id(name);
    let now = ui.input(|i| i.time);
    let (text, until) = ui.data(|d| d.get_temp::<(String, f64)>(id))?;
    if now >= until {
        ui.data_mut(|d| d.remove::<(String, f64)>(id));
        return None;
    }
    ui.ctx().request_repaint_after(std::time::Duration::from_secs_f64(until - now));
    Some(egui::Label::new(egui::RichText::new(text).color(ui.visuals().warn_fg_color).small()).wrap())
}

fn note_id(name: &str) -> egui::Id {
    egui::Id::unique(("clamped value", name))
}

/// A tenth of the step from `before` to `after`, in log(1 + n) terms, for
/// fine adjustment of a logarithmic slider.
fn fine(before: f32, after: f32, lo: f32, hi: f32) -> f32 {
    let (a, b) = ((before + 1.0).ln(), (after + 1.0).ln());
    ((a + 0.1 * (b - a)).exp() - 1.0).clamp(lo, hi)
}

/// A grid row: `label` (with its tooltip), then one radio button per
/// choice (value, text, tooltip). True when the choice changed.
pub fn radio_row<T: PartialEq + Copy>(
    ui: &mut egui::Ui,
    (label, help): (&str, &str),
    value: &mut T,
    choices: [(T, &str, &str); 2],
) -> bool {
    ui.label(label).on_hover_text(help);
    let changed = ui
        .horizontal(|ui| {
            choices.iter().fold(false, |changed, (choice, text, tip)| {
                ui.radio_value(value, *choice, *text).on_hover_text(*tip).changed() || changed
            })
        })
        .inner;
    ui.end_row();
    changed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::field_table::{MATERIAL, TUBE};

    #[test]
    fn a_fine_drag_moves_a_tenth_in_log_terms() {
        assert!((fine(6.0, 6.0, 0.0, 1e4) - 6.0).abs() < 1e-4);
        let step = fine(6.0, 8000.0, 0.0, 1e4);
        assert!(step > 6.0 && step < 15.0, "6 → 8000 becomes a small step: {step}");
        assert!(fine(100.0, 0.0, 0.0, 1e4) < 100.0);
    }

    #[test]
    fn a_count_beyond_the_offered_range_stops_at_its_end_and_says_so() {
        let along = &TUBE.iter().find(|s| s.info.path == "segments_along").expect("in the table").info;
        let mut n = 100_000_u32;
        let note = keep_offered(along, 64, &mut n).expect("clamped");
        assert_eq!(n, 8192);
        assert!(note.contains("100000") && note.contains("8192") && note.contains("65536"), "{note}");
        let mut n = 500_u32;
        assert_eq!(keep_offered(along, 64, &mut n), None);
        assert_eq!(n, 500);
    }

    #[test]
    fn a_typed_non_number_keeps_the_value_before() {
        let shininess = &MATERIAL.iter().find(|s| s.info.path == "shininess").expect("in the table").info;
        let mut v = f32::NAN;
        let note = keep_offered(shininess, 32.0, &mut v).expect("refused");
        assert_eq!(v, 32.0);
        assert!(note.contains("not a number"), "{note}");
    }
}
