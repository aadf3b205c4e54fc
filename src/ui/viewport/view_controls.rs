//! How the user moves the view and picks the viewport's tool: orbit (left
//! drag, or right drag while painting), pan (middle drag or Shift+drag),
//! zoom (scroll), frame (double-click or F), the standard views (1, 3, 7 as
//! on Blender's numpad) and a toolbar across the viewport's top that shows
//! the active tool where it acts.

use crate::ui::actions::Action;
use eframe::egui;

use crate::scene::Scene;
use crate::scene::camera::{MAX_PITCH_DEG, StandardView};

/// Degrees of orbit per point dragged.
const ORBIT_DEG_PER_POINT: f32 = 0.4;

/// What a left drag in the viewport does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ViewTool {
    /// Left drag orbits the camera.
    #[default]
    Orbit,
    /// Left drag paints the blend mask on the model (right drag orbits).
    Paint,
}

/// How finely the viewport renders while the camera moves (a view setting).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum NavigationResolution {
    /// Half resolution on a software rasterizer (Mesa's llvmpipe: a quarter
    /// of the fragments, 60 → 36 ms a frame at 1280 × 800), full elsewhere.
    #[default]
    Auto,
    /// Always full resolution.
    Full,
    /// Always half resolution while the camera moves.
    Half,
}

impl NavigationResolution {
    /// All choices, in menu order.
    pub const ALL: [Self; 3] = [Self::Auto, Self::Full, Self::Half];

    /// The menu label.
    pub fn label(self) -> &'static str {
        match self {
            Self::Auto => "Half resolution while moving on a software GPU",
            Self::Full => "Full resolution while moving",
            Self::Half => "Half resolution while moving",
        }
    }

    /// How many times smaller the viewport renders while the camera moves
    /// (`software`: the adapter is a CPU rasterizer). The frame after the
    /// movement stops is full size again.
    pub fn divisor(self, software: bool) -> u32 {
        match (self, software) {
            (Self::Half, _) | (Self::Auto, true) => 2,
            (Self::Full, _) | (Self::Auto, false) => 1,
        }
    }
}

/// Orbit, pan, zoom and framing from the pointer over the viewport's
/// `response`; `aspect` is the viewport's width / height. Returns whether
/// the camera moved this frame.
pub fn camera_input(ui: &egui::Ui, response: &egui::Response, scene: &mut Scene, tool: ViewTool, aspect: f32) -> bool {
    let shift = ui.input(|i| i.modifiers.shift);
    let panning = response.dragged_by(egui::PointerButton::Middle)
        || (shift && tool == ViewTool::Orbit && response.dragged_by(egui::PointerButton::Primary));
    let orbiting = !panning
        && match tool {
            ViewTool::Paint => response.dragged_by(egui::PointerButton::Secondary),
            ViewTool::Orbit => response.dragged_by(egui::PointerButton::Primary),
        };
    let camera = &mut scene.camera;
    let delta = response.drag_delta();
    if panning {
        camera.pan(delta.x, delta.y, response.rect.height());
    } else if orbiting {
        camera.yaw_deg -= delta.x * ORBIT_DEG_PER_POINT;
        camera.pitch_deg = (camera.pitch_deg + delta.y * ORBIT_DEG_PER_POINT).clamp(-MAX_PITCH_DEG, MAX_PITCH_DEG);
    }
    let mut zooming = false;
    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            zooming = true;
            camera.distance = (camera.distance * (-scroll * 0.002).exp()).clamp(1e-3, 1e5);
        }
        let icon = match (tool, panning || orbiting) {
            (_, true) => egui::CursorIcon::Grabbing,
            (ViewTool::Paint, false) => egui::CursorIcon::Crosshair,
            (ViewTool::Orbit, false) => egui::CursorIcon::Grab,
        };
        ui.ctx().set_cursor_icon(icon);
    }
    // Double-click resets the view: the shape's default direction, framed.
    if response.double_clicked_by(egui::PointerButton::Primary) && tool == ViewTool::Orbit {
        scene.camera = scene.framed_camera(aspect);
    }
    panning || orbiting || zooming
}

/// Frames the whole shape from the current direction.
pub fn frame(scene: &mut Scene, aspect: f32) {
    let radius = scene.bounding_radius();
    scene.camera.frame(radius, aspect);
}

/// The toolbar across the viewport's top: the tool (Orbit / Paint), Frame
/// and the standard views.
pub fn toolbar(ui: &mut egui::Ui, rect: egui::Rect, tool: &mut ViewTool, scene: &mut Scene, aspect: f32) {
    let area = egui::Area::new(egui::Id::unique("viewport toolbar"))
        .fixed_pos(rect.min + egui::vec2(8.0, 8.0))
        // Over the viewport, under windows (the Accuracy window may cover it).
        .order(egui::Order::Background);
    area.show(ui.ctx(), |ui| {
        egui::Frame::popup(ui.style()).inner_margin(4.0).show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.selectable_value(tool, ViewTool::Orbit, "Orbit")
                    .on_hover_text("Left drag turns the view (Shift+drag or middle drag pans; scroll zooms)");
                ui.selectable_value(tool, ViewTool::Paint, "Paint")
                    .on_hover_text("Left drag paints the mask on the model; right drag turns the view (P)");
                ui.separator();
                let ctx = ui.ctx().clone();
                let keys = |action: Action| action.keys_text(&ctx);
                let hover =
                    format!("Show the whole shape ({}; double-click resets the view)", keys(Action::FrameShape));
                if ui.button("Frame").on_hover_text(hover).clicked() {
                    frame(scene, aspect);
                }
                for (label, view, action) in [
                    ("Front", StandardView::Front, Action::FrontView),
                    ("Side", StandardView::Side, Action::SideView),
                    ("Top", StandardView::Top, Action::TopView),
                ] {
                    if ui.small_button(label).on_hover_text(format!("{label} view ({})", keys(action))).clicked() {
                        scene.camera.look_from(view);
                    }
                }
            });
        });
    });
}
