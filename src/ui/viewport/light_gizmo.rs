//! The light's handle in the viewport: a small sun on the line from the
//! camera's target toward the point light, just outside the shape, so it is
//! in view wherever the light is (the assignment's light sits behind the
//! eye). Dragging it turns the light around the target, its distance kept:
//! right moves it right, up moves it up, in either light space.

use eframe::egui;
use glam::DVec3;

use crate::scene::{LightSpace, Scene};

/// The handle's radius in points.
const HANDLE_RADIUS: f32 = 8.0;
/// The handle's distance from the target, in bounding radii.
const HANDLE_DISTANCE: f64 = 1.25;

/// The light's position in world coordinates.
fn light_world(scene: &Scene) -> DVec3 {
    let position = scene.light.position.as_dvec3();
    match scene.light.space {
        LightSpace::World => position,
        LightSpace::View => scene.camera.view_matrix().inverse().transform_point3(position),
    }
}

fn set_light_world(scene: &mut Scene, world: DVec3) {
    let position = match scene.light.space {
        LightSpace::World => world,
        LightSpace::View => scene.camera.view_matrix().transform_point3(world),
    };
    scene.light.position = position.as_vec3();
}

/// The direction from the target to the light (any unit vector if they meet).
fn light_direction(scene: &Scene) -> DVec3 {
    (light_world(scene) - scene.camera.target.as_dvec3()).try_normalize().unwrap_or(DVec3::Z)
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

/// The handle's position on screen, if it is in front of the eye.
pub fn handle_position(scene: &Scene, rect: egui::Rect) -> Option<egui::Pos2> {
    let reach = HANDLE_DISTANCE * f64::from(scene.bounding_radius());
    on_screen(scene, rect, scene.camera.target.as_dvec3() + light_direction(scene) * reach)
}

/// Turns the light around the target by a drag of `delta` points in a view
/// `height` points tall: the handle moves with the pointer in the view
/// plane, and the light follows its direction from the target.
pub fn drag_light(scene: &mut Scene, delta: egui::Vec2, height: f32) {
    let view = scene.camera.view_matrix();
    let right = DVec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x);
    let up = DVec3::new(view.x_axis.y, view.y_axis.y, view.z_axis.y);
    let target = scene.camera.target.as_dvec3();
    let offset = light_world(scene) - target;
    let handle = target + light_direction(scene) * HANDLE_DISTANCE * f64::from(scene.bounding_radius());
    let depth = (handle - scene.camera.eye()).length();
    let half_fov = f64::from(scene.camera.fov_y_deg).to_radians() / 2.0;
    let per_point = 2.0 * depth * half_fov.tan() / f64::from(height.max(1.0));
    let moved = handle + (right * f64::from(delta.x) - up * f64::from(delta.y)) * per_point;
    let direction = (moved - target).try_normalize().unwrap_or(DVec3::Z);
    set_light_world(scene, target + direction * offset.length());
}

/// Draws the handle and lets it be dragged; true while it is (the camera then stays put).
pub fn show(ui: &mut egui::Ui, rect: egui::Rect, scene: &mut Scene) -> bool {
    let Some(at) = handle_position(scene, rect).filter(|p| rect.shrink(HANDLE_RADIUS).contains(*p)) else {
        return false;
    };
    let hit = egui::Rect::from_center_size(at, egui::Vec2::splat(3.0 * HANDLE_RADIUS));
    let response = ui
        .interact(hit, ui.scope_id().with("light handle"), egui::Sense::drag())
        .on_hover_text("The light: drag to move it around the model")
        .accessible_name("Light handle");
    if response.dragged() {
        drag_light(scene, response.drag_delta(), rect.height());
    }
    if response.hovered() || response.dragged() {
        ui.ctx().set_cursor_icon(egui::CursorIcon::Move);
    }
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
    let width = if response.hovered() || response.dragged() { 2.5 } else { 1.5 };
    for k in 0..8 {
        let angle = k as f32 * std::f32::consts::FRAC_PI_4;
        let dir = egui::vec2(angle.cos(), angle.sin());
        painter.line_segment(
            [at + dir * (HANDLE_RADIUS + 2.0), at + dir * (HANDLE_RADIUS + 6.0)],
            egui::Stroke::new(width, sun),
        );
    }
    painter.circle(at, HANDLE_RADIUS, sun, egui::Stroke::new(width, egui::Color32::BLACK));
    response.dragged()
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
        for space in [LightSpace::View, LightSpace::World] {
            let mut scene = Scene::default();
            scene.light.space = space;
            let distance = (light_world(&scene) - scene.camera.target.as_dvec3()).length();
            let before = handle_position(&scene, rect()).expect("in view");
            drag_light(&mut scene, egui::vec2(30.0, 0.0), 600.0);
            let after = handle_position(&scene, rect()).expect("in view");
            assert!(after.x > before.x + 5.0, "{space:?}: right drag moves it right: {before:?} → {after:?}");
            drag_light(&mut scene, egui::vec2(0.0, -30.0), 600.0);
            let up = handle_position(&scene, rect()).expect("in view");
            assert!(up.y < after.y - 5.0, "{space:?}: up drag moves it up: {after:?} → {up:?}");
            let now = (light_world(&scene) - scene.camera.target.as_dvec3()).length();
            assert!((now - distance).abs() < 1e-4 * distance, "{space:?}: distance kept");
        }
    }
}
