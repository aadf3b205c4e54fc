//! The Lights section: the list of lights (select, solo, mute), Add,
//! Duplicate and Remove, the selected light's fields, then the ambient light.
//! Which light is selected is shared with the viewport's handles.

use eframe::egui;

use super::rows::{field_row, radio_row};
use crate::scene::field_table::{AMBIENT_LIGHT, LIGHT};
use crate::scene::{Light, LightKind, LightSpace, MAX_LIGHTS, Scene};
use crate::ui::widgets::grid;

fn selection_id() -> egui::Id {
    egui::Id::unique("phongmix selected light")
}

/// The selected light of a scene with `count` lights (the first if none or gone).
pub(in crate::ui) fn selected(ctx: &egui::Context, count: usize) -> usize {
    ctx.data(|d| d.get_temp::<usize>(selection_id())).unwrap_or(0).min(count.saturating_sub(1))
}

/// Selects light `index` (in the panel and in the viewport).
pub(in crate::ui) fn select(ctx: &egui::Context, index: usize) {
    ctx.data_mut(|d| d.insert_temp(selection_id(), index));
}

/// The light Add puts in: a fill light at half intensity, left of the eye,
/// casting shadows.
fn fill_light() -> Light {
    // Fixed in the world, as a studio rig's lights are while the camera
    // turns around the material (and then its shadows are cached).
    Light {
        position: glam::Vec3::new(-2.0, 1.0, 2.0),
        intensity: 0.5,
        shadow: true,
        space: LightSpace::World,
        ..Light::default()
    }
}

/// The section. True when a list action ran (add, duplicate, remove, solo,
/// mute, kind, space, shadows): the caller makes it an undo step of its own.
pub(super) fn show(ui: &mut egui::Ui, scene: &mut Scene) -> bool {
    let mut chosen = selected(ui.ctx(), scene.lights.len());
    let mut apart = false;
    egui::Grid::new("lights list").num_columns(3).spacing([4.0, 2.0]).show(ui, |ui| {
        for index in 0..scene.lights.len() {
            apart |= list_row(ui, &mut scene.lights[index], index, &mut chosen);
            ui.end_row();
        }
    });
    ui.horizontal(|ui| apart |= list_buttons(ui, &mut scene.lights, &mut chosen));
    if let Some(light) = scene.lights.get_mut(chosen) {
        apart |= light_fields(ui, light, chosen);
    }
    let defaults = Scene::with_shape(scene.shape.kind());
    grid(ui, "ambient light", |ui| {
        field_row(ui, &AMBIENT_LIGHT, None, scene, &defaults);
    });
    select(ui.ctx(), chosen);
    apart
}

/// "Light N · point · camera" and its solo and mute toggles (three grid cells).
fn list_row(ui: &mut egui::Ui, light: &mut Light, index: usize, chosen: &mut usize) -> bool {
    let n = index + 1;
    let kind = match light.kind {
        LightKind::Point => "point",
        LightKind::Directional => "directional",
    };
    let space = match light.space {
        LightSpace::View => "camera",
        LightSpace::World => "world",
    };
    let label = ui
        .selectable_label(*chosen == index, format!("Light {n} · {kind} · {space}"))
        .on_hover_text("Select this light: its fields below, its sun handle in the view")
        .accessible_name(format!("Select light {n}"));
    if label.clicked() {
        *chosen = index;
    }
    let solo = ui
        .toggle_value(&mut light.solo, "S")
        .on_hover_text("Solo: while any light is soloed, only the soloed lights shine")
        .accessible_name(format!("Solo light {n}"));
    let mute = ui
        .toggle_value(&mut light.muted, "M")
        .on_hover_text("Mute: this light is off (it stays in the scene)")
        .accessible_name(format!("Mute light {n}"));
    solo.changed() || mute.changed()
}

/// Add, Duplicate and Remove.
fn list_buttons(ui: &mut egui::Ui, lights: &mut Vec<Light>, chosen: &mut usize) -> bool {
    let room = lights.len() < MAX_LIGHTS;
    let full = format!("A scene holds at most {MAX_LIGHTS} lights");
    let add = ui
        .add_enabled(room, egui::Button::new("Add"))
        .on_hover_text("A new fill light at half intensity, fixed in the world")
        .accessible_name("Add light");
    let add = if room { add } else { add.on_disabled_hover_text(&full) };
    if add.clicked() {
        lights.push(fill_light());
        *chosen = lights.len() - 1;
        return true;
    }
    let duplicate = ui
        .add_enabled(room, egui::Button::new("Duplicate"))
        .on_hover_text("A copy of the selected light")
        .accessible_name("Duplicate light");
    let duplicate = if room { duplicate } else { duplicate.on_disabled_hover_text(&full) };
    if duplicate.clicked() {
        lights.insert(*chosen + 1, lights[*chosen]);
        *chosen += 1;
        return true;
    }
    let more = lights.len() > 1;
    let remove = ui
        .add_enabled(more, egui::Button::new("Remove"))
        .on_hover_text("Remove the selected light")
        .accessible_name("Remove light")
        .on_disabled_hover_text("A scene keeps at least one light (mute it to see without it)");
    if remove.clicked() {
        lights.remove(*chosen);
        *chosen = (*chosen).min(lights.len() - 1);
        return true;
    }
    false
}

/// The selected light's kind, position, space, colour and intensity.
fn light_fields(ui: &mut egui::Ui, light: &mut Light, index: usize) -> bool {
    let name = format!("Light {}", index + 1);
    let default = Light::default();
    let mut apart = false;
    grid(ui, &name, |ui| {
        apart |= radio_row(
            ui,
            ("Kind", "A point light, or a sun infinitely far away"),
            &mut light.kind,
            [
                (LightKind::Point, "Point", "Shines from its position: its direction changes over the surface"),
                (
                    LightKind::Directional,
                    "Directional",
                    "Shines from the direction of its position, the same everywhere (a sun)",
                ),
            ],
        );
        let [position, rest @ ..] = LIGHT else { return };
        field_row(ui, position, Some(&name), light, &default);
        let moves = ("Moves with", "Whether the light follows the camera or stays put in the world");
        apart |= radio_row(
            ui,
            moves,
            &mut light.space,
            [
                (LightSpace::View, "Camera", "Fixed relative to the eye, as in the assignment (view coordinates)"),
                (LightSpace::World, "Nothing (world)", "Fixed in the world: it stays put while the camera orbits"),
            ],
        );
        for spec in rest {
            field_row(ui, spec, Some(&name), light, &default);
        }
        ui.label("Shadows").on_hover_text("Whether the light casts shadows");
        let casts = ui
            .checkbox(&mut light.shadow, "casts shadows")
            .on_hover_text(
                "The surface shadows itself from this light where it can (the tube's coils, a model); a sphere \
                 or a plane never does, and no shadow map is drawn for it",
            )
            .accessible_name(format!("{name} casts shadows"));
        apart |= casts.changed();
        ui.end_row();
    });
    apart
}
