//! The 2D canvas of the layer being painted, as the surface sees it: the
//! tiled pattern (repeating), or the paint layer unwrapped over the whole
//! surface with the pattern faint beneath it. Texels are square on screen;
//! zoom (scroll) and pan (right or middle drag); the left button paints.

use eframe::egui;

use crate::ui::painting::StrokeEvent;

/// Zoom and pan of the canvas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CanvasView {
    /// Canvas widths per layer width (1 = the whole width fits).
    pub zoom: f32,
    /// The layer point (0..1 on each axis = the whole layer) at the canvas center.
    pub center: egui::Vec2,
    /// False until the first frame fits the zoom to the layer (a long,
    /// thin layer fills the canvas's height, not its width).
    pub fitted: bool,
}

impl Default for CanvasView {
    fn default() -> Self {
        Self { zoom: 1.0, center: egui::vec2(0.5, 0.5), fitted: false }
    }
}

/// One image the canvas shows, drawn in order: a texture repeated
/// `repeats` times across the layer, tinted.
pub struct CanvasImage<'a> {
    /// The texture.
    pub texture: &'a egui::TextureHandle,
    /// How many copies of it span the layer along u and v.
    pub repeats: egui::Vec2,
    /// Multiplies its colours (a faint grey for the pattern beneath the paint layer).
    pub tint: egui::Color32,
}

/// Canvas pixels per layer unit along each axis: the layer's width fills
/// `rect` at zoom 1, and texels stay square (`aspect` = height / width in texels).
fn scale(rect: egui::Rect, view: &CanvasView, aspect: f32) -> egui::Vec2 {
    egui::vec2(rect.width() * view.zoom, rect.width() * view.zoom * aspect)
}

impl CanvasView {
    /// The layer point (0..1 = the whole layer, unwrapped) at canvas position `pos` in `rect`.
    fn to_layer(self, rect: egui::Rect, pos: egui::Pos2, aspect: f32) -> egui::Vec2 {
        self.center + (pos - rect.center()) / scale(rect, &self, aspect)
    }
}

/// Shows the canvas of a `layer_size` layer drawn as `images` and returns
/// the stroke events of this frame, in layer texels (unwrapped: a stroke
/// past the edge continues on the other side).
pub fn show(
    ui: &mut egui::Ui,
    view: &mut CanvasView,
    images: &[CanvasImage<'_>],
    layer_size: (u32, u32),
    outline: &dyn Fn((f32, f32)) -> Vec<(f32, f32)>,
) -> Vec<StrokeEvent> {
    let aspect = layer_size.1 as f32 / layer_size.0.max(1) as f32;
    // As wide as the panel; as tall as the layer's shape asks, within limits.
    let width = ui.available_width().max(64.0);
    let height = (width * aspect).clamp(96.0, width.min(ui.ctx().content_rect().height() * 0.6).max(96.0));
    let (rect, response) = ui.allocate_exact_size(egui::vec2(width, height), egui::Sense::click_and_drag());
    let response = response.accessible_name("Mask canvas");
    if !view.fitted {
        view.zoom = (rect.height() / (rect.width() * aspect)).clamp(1.0, 256.0);
        view.fitted = true;
    }
    let s = scale(rect, view, aspect);
    let half = rect.size() / s * 0.5;
    let shown = egui::Rect::from_min_max((view.center - half).to_pos2(), (view.center + half).to_pos2());
    let painter = ui.painter().with_clip_rect(rect);
    for image in images {
        let uv = egui::Rect::from_min_max(
            (shown.min.to_vec2() * image.repeats).to_pos2(),
            (shown.max.to_vec2() * image.repeats).to_pos2(),
        );
        painter.image(image.texture.id(), rect, uv, image.tint);
    }
    let layer = egui::Rect::from_min_max(
        rect.center() - view.center * s,
        rect.center() + (egui::Vec2::splat(1.0) - view.center) * s,
    );
    painter.rect_stroke(layer, 0.0, egui::Stroke::new(1.0, ui.visuals().selection.bg_fill), egui::StrokeKind::Outside);

    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0
            && let Some(pos) = response.hover_pos()
        {
            let anchor = view.to_layer(rect, pos, aspect);
            view.zoom = (view.zoom * (scroll * 0.003).exp()).clamp(0.25, 256.0);
            view.center = anchor - (pos - rect.center()) / scale(rect, view, aspect);
        }
    }
    if response.dragged_by(egui::PointerButton::Secondary) || response.dragged_by(egui::PointerButton::Middle) {
        view.center -= response.drag_delta() / s;
    }
    let texel = |pos: egui::Pos2| {
        let p = view.to_layer(rect, pos, aspect);
        (p.x * layer_size.0 as f32, p.y * layer_size.1 as f32)
    };
    let line = ui.input(|i| i.modifiers.shift);
    let events = stroke_events(&response, texel, line);
    if let Some(pos) = response.hover_pos() {
        // The footprint a dab here paints, drawn where its texels are (the
        // outline comes back within one period: shifted to the pointer's copy).
        let at = texel(pos);
        let size = egui::vec2(layer_size.0.max(1) as f32, layer_size.1.max(1) as f32);
        let points: Vec<egui::Pos2> = outline(at)
            .into_iter()
            .map(|(x, y)| {
                let shift = ((at.0 - x) / size.x).round() * size.x;
                let p = egui::vec2(x + shift, y) / size;
                rect.center() + (p - view.center) * s
            })
            .collect();
        painter.add(egui::Shape::closed_line(points, egui::Stroke::new(1.0, egui::Color32::YELLOW)));
    }
    events
}

/// What the left button did this frame, at layer texels `texel(pos)`.
/// A press with Shift held begins with a line from the last stroke's end.
fn stroke_events(response: &egui::Response, texel: impl Fn(egui::Pos2) -> (f32, f32), line: bool) -> Vec<StrokeEvent> {
    let mut events = Vec::new();
    let begin = |p| if line { StrokeEvent::Line(p) } else { StrokeEvent::Begin(p) };
    let primary = |r: &egui::Response| r.interact_pointer_pos().filter(|_| r.dragged_by(egui::PointerButton::Primary));
    if response.drag_started_by(egui::PointerButton::Primary)
        && let Some(pos) = response.interact_pointer_pos()
    {
        events.push(begin(texel(pos)));
    } else if let Some(pos) = primary(response) {
        events.push(StrokeEvent::Move(texel(pos)));
    }
    if response.clicked_by(egui::PointerButton::Primary)
        && let Some(pos) = response.interact_pointer_pos()
    {
        events.push(begin(texel(pos)));
        events.push(StrokeEvent::End);
    }
    if response.drag_stopped_by(egui::PointerButton::Primary) {
        events.push(StrokeEvent::End);
    }
    events
}
