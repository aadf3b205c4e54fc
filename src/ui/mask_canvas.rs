//! The 2D mask canvas: the mask (repeating, as the surface sees it) with
//! zoom (scroll) and pan (right or middle drag); the left button paints.

use eframe::egui;

use super::painting::StrokeEvent;

/// Zoom and pan of the canvas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CanvasView {
    /// Canvas widths per mask width (1 = the whole mask fits).
    pub zoom: f32,
    /// The mask point (in mask widths, 0..1 = one tile) at the canvas center.
    pub center: egui::Vec2,
}

impl Default for CanvasView {
    fn default() -> Self {
        Self { zoom: 1.0, center: egui::vec2(0.5, 0.5) }
    }
}

impl CanvasView {
    /// The mask point (in tiles) at canvas position `pos` in `rect`.
    fn to_mask(self, rect: egui::Rect, pos: egui::Pos2) -> egui::Vec2 {
        self.center + (pos - rect.center()) / (rect.width() * self.zoom)
    }
}

/// Shows the canvas and returns the stroke events of this frame, in mask
/// texels (unwrapped: a stroke past the edge continues in the next tile).
pub fn show(
    ui: &mut egui::Ui,
    view: &mut CanvasView,
    texture: &egui::TextureHandle,
    mask_size: (u32, u32),
    brush_radius: f32,
) -> Vec<StrokeEvent> {
    // Square, as wide as the panel but never taller than most of the window.
    let side = ui.available_width().min(ui.ctx().content_rect().height() * 0.6).max(64.0);
    let (rect, response) = ui.allocate_exact_size(egui::vec2(side, side), egui::Sense::click_and_drag());
    let response = response.accessible_name("Mask canvas");
    let half = egui::Vec2::splat(0.5 / view.zoom);
    let uv = egui::Rect::from_min_max((view.center - half).to_pos2(), (view.center + half).to_pos2());
    ui.painter().with_clip_rect(rect).image(texture.id(), rect, uv, egui::Color32::WHITE);
    let tile = egui::Rect::from_min_max(
        rect.center() - view.center * rect.width() * view.zoom,
        rect.center() + (egui::Vec2::splat(1.0) - view.center) * rect.width() * view.zoom,
    );
    let outline = egui::Stroke::new(1.0, ui.visuals().selection.bg_fill);
    ui.painter().with_clip_rect(rect).rect_stroke(tile, 0.0, outline, egui::StrokeKind::Outside);

    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0
            && let Some(pos) = response.hover_pos()
        {
            let anchor = view.to_mask(rect, pos);
            view.zoom = (view.zoom * (scroll * 0.003).exp()).clamp(0.25, 64.0);
            view.center = anchor - (pos - rect.center()) / (rect.width() * view.zoom);
        }
    }
    if response.dragged_by(egui::PointerButton::Secondary) || response.dragged_by(egui::PointerButton::Middle) {
        view.center -= response.drag_delta() / (rect.width() * view.zoom);
    }
    let texel = |pos: egui::Pos2| {
        let p = view.to_mask(rect, pos);
        (p.x * mask_size.0 as f32, p.y * mask_size.1 as f32)
    };
    let mut events = Vec::new();
    let primary = |r: &egui::Response| r.interact_pointer_pos().filter(|_| r.dragged_by(egui::PointerButton::Primary));
    if response.drag_started_by(egui::PointerButton::Primary)
        && let Some(pos) = response.interact_pointer_pos()
    {
        events.push(StrokeEvent::Begin(texel(pos)));
    } else if let Some(pos) = primary(&response) {
        events.push(StrokeEvent::Move(texel(pos)));
    }
    if response.clicked_by(egui::PointerButton::Primary)
        && let Some(pos) = response.interact_pointer_pos()
    {
        events.push(StrokeEvent::Begin(texel(pos)));
        events.push(StrokeEvent::End);
    }
    if response.drag_stopped_by(egui::PointerButton::Primary) {
        events.push(StrokeEvent::End);
    }
    if let Some(pos) = response.hover_pos() {
        let radius = brush_radius / mask_size.0 as f32 * rect.width() * view.zoom;
        ui.painter().with_clip_rect(rect).circle_stroke(
            pos,
            radius.max(1.0),
            egui::Stroke::new(1.0, egui::Color32::YELLOW),
        );
    }
    events
}
