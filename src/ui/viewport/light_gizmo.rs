//! The lights' handles in the viewport: for each light, a disc on the line
//! from the camera's target toward it (toward where a directional light
//! comes from), just outside the shape, so it is in view wherever the light
//! is (the assignment's light sits behind the eye). The selected light is
//! the sun with rays and a stub toward the target; the others are discs of
//! their colour (hollow while they do not shine). Dragging a handle selects
//! it and turns its light around the target, its distance kept: right moves
//! it right, up moves it up, in either light space.

use eframe::egui;
use glam::DVec3;

use crate::scene::{Camera, Light, LightKind, LightSpace, Scene};

/// The handle's radius in points (the selected light's; the others' are smaller).
const HANDLE_RADIUS: f32 = 8.0;
/// The handle's distance from the target, in bounding radii.
const HANDLE_DISTANCE: f64 = 1.25;

/// The light's position (point) or direction toward it (directional) in world coordinates.
fn light_world(light: &Light, camera: &Camera) -> DVec3 {
    light.in_world(&camera.view_matrix().inverse()).truncate()
}

fn set_light_world(light: &mut Light, camera: &Camera, world: DVec3) {
    let view = camera.view_matrix();
    let position = match (light.space, light.kind) {
        (LightSpace::World, _) => world,
        (LightSpace::View, LightKind::Point) => view.transform_point3(world),
        (LightSpace::View, LightKind::Directional) => view.transform_vector3(world),
    };
    light.position = position.as_vec3();
}

/// The direction from the target toward the light (any unit vector if they meet).
fn light_direction(light: &Light, camera: &Camera) -> DVec3 {
    let toward = match light.kind {
        LightKind::Point => light_world(light, camera) - camera.target.as_dvec3(),
        LightKind::Directional => light_world(light, camera),
    };
    toward.try_normalize().unwrap_or(DVec3::Z)
}

/// Where a world point is in `rect`, if it is in front of the eye.
fn on_screen(scene: &Scene, rect: egui::Rect, world: DVec3) -> Option<egui::Pos2> {
    let aspect = f64::from(rect.width() / rect.height().max(1.0));
    let clip = scene.camera.projection(aspect) * scene.camera.view_matrix() * world.extend(1.0);
    if clip.w <= 1e-9 {
        return None;
    }
    let (x, y) = (clip.x / clip.w, clip.y / clip.w);
    Some(egui::pos2(
        rect.min.x + ((x + 1.0) / 2.0) as f32 * rect.width(),
        rect.min.y + ((1.0 - y) / 2.0) as f32 * rect.height(),
    ))
}

/// The handle of light `index` on screen, if it is in front of the eye.
pub fn handle_position(scene: &Scene, index: usize, rect: egui::Rect) -> Option<egui::Pos2> {
    let light = scene.lights.get(index)?;
    let reach = HANDLE_DISTANCE * f64::from(scene.bounding_radius());
    on_screen(scene, rect, scene.camera.target.as_dvec3() + light_direction(light, &scene.camera) * reach)
}

/// Turns light `index` around the target by a drag of `delta` points in a
/// view `height` points tall: the handle moves with the pointer in the view
/// plane, and the light follows its direction from the target (a point
/// light keeps its distance, a directional light its vector's length).
pub fn drag_light(scene: &mut Scene, index: usize, delta: egui::Vec2, height: f32) {
    let reach = HANDLE_DISTANCE * f64::from(scene.bounding_radius());
    let camera = scene.camera;
    let Some(light) = scene.lights.get_mut(index) else { return };
    let view = camera.view_matrix();
    let right = DVec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x);
    let up = DVec3::new(view.x_axis.y, view.y_axis.y, view.z_axis.y);
    let target = camera.target.as_dvec3();
    let handle = target + light_direction(light, &camera) * reach;
    let depth = (handle - camera.eye()).length();
    let half_fov = f64::from(camera.fov_y_deg).to_radians() / 2.0;
    let per_point = 2.0 * depth * half_fov.tan() / f64::from(height.max(1.0));
    let moved = handle + (right * f64::from(delta.x) - up * f64::from(delta.y)) * per_point;
    let direction = (moved - target).try_normalize().unwrap_or(DVec3::Z);
    let world = light_world(light, &camera);
    let moved_to = match light.kind {
        LightKind::Point => target + direction * (world - target).length(),
        LightKind::Directional => direction * world.length(),
    };
    set_light_world(light, &camera, moved_to);
}

/// Draws every light's handle and lets each be dragged (which selects it);
/// true while one is dragged (the camera then stays put).
pub fn show(ui: &mut egui::Ui, rect: egui::Rect, scene: &mut Scene, selected: &mut usize) -> bool {
    let shining: Vec<bool> = scene.lights.iter().map(|l| scene.shining_lights().any(|s| std::ptr::eq(s, l))).collect();
    let mut dragging = false;
    // The selected light last, so its handle is on top.
    let first = *selected;
    let order: Vec<usize> = (0..scene.lights.len()).filter(|&i| i != first).chain([first]).collect();
    for index in order.into_iter().filter(|&i| i < shining.len()) {
        let Some(at) = handle_position(scene, index, rect).filter(|p| rect.shrink(HANDLE_RADIUS).contains(*p)) else {
            continue;
        };
        let is_selected = index == first;
        let radius = if is_selected { HANDLE_RADIUS } else { HANDLE_RADIUS * 0.7 };
        let hit = egui::Rect::from_center_size(at, egui::Vec2::splat(3.0 * radius));
        let response = ui
            .interact(hit, ui.scope_id().with(("light handle", index)), egui::Sense::click_and_drag())
            .on_hover_text(format!("Light {}: drag to move it around the model", index + 1))
            .accessible_name(format!("Light {} handle", index + 1));
        if response.clicked() || response.drag_started() {
            *selected = index;
        }
        if response.dragged() {
            drag_light(scene, index, response.drag_delta(), rect.height());
            dragging = true;
        }
        if response.hovered() || response.dragged() {
            ui.ctx().set_cursor_icon(egui::CursorIcon::Move);
        }
        let active = response.hovered() || response.dragged();
        if is_selected {
            draw_sun(ui, rect, scene, at, active);
        } else {
            draw_disc(ui, rect, &scene.lights[index], at, radius, shining[index], active);
        }
    }
    dragging
}

fn draw_sun(ui: &egui::Ui, rect: egui::Rect, scene: &Scene, at: egui::Pos2, active: bool) {
    let painter = ui.painter().with_clip_rect(rect);
    // A short stub pointing at the target: which way the light shines.
    if let Some(center) = on_screen(scene, rect, scene.camera.target.as_dvec3())
        && (center - at).length() > 1.0
    {
        let toward = (center - at).normalized();
        let stub = [at + toward * (HANDLE_RADIUS + 4.0), at + toward * (HANDLE_RADIUS + 24.0)];
        painter.line_segment(stub, egui::Stroke::new(1.5, egui::Color32::from_rgb(255, 214, 90)));
    }
    let sun = egui::Color32::from_rgb(255, 214, 90);
    let width = if active { 2.5 } else { 1.5 };
    for k in 0..8 {
        let angle = k as f32 * std::f32::consts::FRAC_PI_4;
        let dir = egui::vec2(angle.cos(), angle.sin());
        painter.line_segment(
            [at + dir * (HANDLE_RADIUS + 2.0), at + dir * (HANDLE_RADIUS + 6.0)],
            egui::Stroke::new(width, sun),
        );
    }
    painter.circle(at, HANDLE_RADIUS, sun, egui::Stroke::new(width, egui::Color32::BLACK));
}

/// A light that is not selected: a disc of its colour, hollow while it does not shine.
fn draw_disc(ui: &egui::Ui, rect: egui::Rect, light: &Light, at: egui::Pos2, radius: f32, shines: bool, active: bool) {
    let painter = ui.painter().with_clip_rect(rect);
    let c = (light.color / light.color.max_element().max(1e-6)).clamp(glam::Vec3::ZERO, glam::Vec3::ONE) * 255.0;
    let color = egui::Color32::from_rgb(c.x as u8, c.y as u8, c.z as u8);
    let width = if active { 2.5 } else { 1.5 };
    if shines {
        painter.circle(at, radius, color, egui::Stroke::new(width, egui::Color32::BLACK));
    } else {
        painter.circle_stroke(at, radius, egui::Stroke::new(width, color));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    fn rect() -> egui::Rect {
        egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(800.0, 600.0))
    }

    #[test]
    fn the_handle_follows_the_drag_and_the_light_keeps_its_distance() {
        for (space, kind) in [LightSpace::View, LightSpace::World]
            .into_iter()
            .flat_map(|s| [(s, LightKind::Point), (s, LightKind::Directional)])
        {
            let mut scene = Scene::default();
            scene.lights.push(Light { space, kind, ..Light::default() });
            let reach = |scene: &Scene| match kind {
                LightKind::Point => {
                    (light_world(&scene.lights[1], &scene.camera) - scene.camera.target.as_dvec3()).length()
                }
                LightKind::Directional => light_world(&scene.lights[1], &scene.camera).length(),
            };
            let distance = reach(&scene);
            let before = handle_position(&scene, 1, rect()).expect("in view");
            drag_light(&mut scene, 1, egui::vec2(30.0, 0.0), 600.0);
            let after = handle_position(&scene, 1, rect()).expect("in view");
            assert!(after.x > before.x + 5.0, "{space:?} {kind:?}: right drag moves it right: {before:?} → {after:?}");
            drag_light(&mut scene, 1, egui::vec2(0.0, -30.0), 600.0);
            let up = handle_position(&scene, 1, rect()).expect("in view");
            assert!(up.y < after.y - 5.0, "{space:?} {kind:?}: up drag moves it up: {after:?} → {up:?}");
            assert!((reach(&scene) - distance).abs() < 1e-4 * distance, "{space:?} {kind:?}: distance kept");
            assert_eq!(scene.lights[0], Light::default(), "only the dragged light moves");
        }
    }
}
