//! Painting the blend mask from the editor: strokes from the canvas or from
//! the 3D view (picked through the drawn mesh and the texture matrix),
//! whole-mask operations, and their place in the one undo timeline.

use std::path::Path;

use eframe::egui;
use glam::DVec2;

use super::EditorApp;
use super::view_controls::ViewTool;
use crate::geometry::{Ray, ShapeMesh};
use crate::mask::{BlendMask, Brush, ImportChannel, Stroke, StrokeRecorder};
use crate::scene::{Scene, SceneMatrices};

/// A move longer than this many brush radii starts a new run of stamps
/// instead of joining the points (the pointer jumped to another strand).
const JUMP_RADII: f32 = 8.0;

/// The painting tool's state: brush, new-mask settings, the stroke in
/// progress (its tiles go to the document's history when it ends).
pub struct PaintTool {
    /// Brush settings.
    pub brush: Brush,
    /// What a left drag in the 3D view does: orbit or paint.
    pub tool: ViewTool,
    /// How imported images become β.
    pub import_channel: ImportChannel,
    /// Size of a new mask.
    pub new_size: u32,
    /// β of a new mask.
    pub new_fill: f32,
    stroke: Option<(Stroke, StrokeRecorder, (f32, f32))>,
}

impl Default for PaintTool {
    fn default() -> Self {
        Self {
            brush: Brush::default(),
            tool: ViewTool::Orbit,
            import_channel: ImportChannel::Red,
            new_size: 1024,
            new_fill: 0.0,
            stroke: None,
        }
    }
}

/// What a pointer does to the stroke.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StrokeEvent {
    /// Press at a mask point (texels, unwrapped).
    Begin((f32, f32)),
    /// Drag to a mask point.
    Move((f32, f32)),
    /// Release.
    End,
}

impl PaintTool {
    /// The mask point (texels, unwrapped) of `mesh` (the shape's shared
    /// mesh, the one the viewport draws) under normalized device coordinates
    /// `ndc` of a view with aspect `aspect`, or None off the surface.
    pub fn pick(mesh: &ShapeMesh, scene: &Scene, mask: &BlendMask, aspect: f64, ndc: DVec2) -> Option<(f32, f32)> {
        let matrices = SceneMatrices::new(scene, aspect);
        let ray = Ray::through(matrices.model_view_projection, ndc)?;
        let hit = mesh.pick_index().pick(&mesh.mesh, &ray)?;
        let st = matrices.texcoord(hit.uv);
        Some(((st.x * f64::from(mask.width())) as f32, (st.y * f64::from(mask.height())) as f32))
    }

    /// True while a stroke is in progress.
    pub fn is_stroking(&self) -> bool {
        self.stroke.is_some()
    }
}

impl EditorApp {
    /// Applies a stroke event to the mask; a stroke is one undo step.
    pub fn stroke(&mut self, event: StrokeEvent) {
        let brush = self.paint_tool.brush;
        match event {
            StrokeEvent::Begin(p) => {
                self.end_stroke();
                self.take_edits();
                let (stroke, centers) = Stroke::begin(p);
                let mut recorder = self.document.begin_stroke();
                self.document.mask_for_stroke().paint(&brush, &centers, &mut |v, f| recorder.before_stamp(v, f));
                self.paint_tool.stroke = Some((stroke, recorder, p));
            }
            StrokeEvent::Move(p) => {
                let Some((stroke, recorder, last)) = &mut self.paint_tool.stroke else { return };
                let jump = (p.0 - last.0).hypot(p.1 - last.1) > JUMP_RADII * brush.radius.max(1.0);
                let centers = if jump {
                    let (fresh, centers) = Stroke::begin(p);
                    *stroke = fresh;
                    centers
                } else {
                    stroke.to(p, brush.spacing())
                };
                *last = p;
                self.document.mask_for_stroke().paint(&brush, &centers, &mut |v, f| recorder.before_stamp(v, f));
            }
            StrokeEvent::End => self.end_stroke(),
        }
    }

    /// Commits the stroke in progress, if any, as one undo step.
    pub(super) fn end_stroke(&mut self) {
        if let Some((_, recorder, _)) = self.paint_tool.stroke.take() {
            self.document.commit_stroke(recorder);
        }
    }

    /// Replaces the whole mask as one undo step (new, clear, invert, fill, import).
    pub fn replace_mask(&mut self, mask: BlendMask) {
        self.end_stroke();
        self.take_edits();
        self.document.replace_mask(mask);
    }

    /// Every texel set to `beta`.
    pub fn fill_mask(&mut self, beta: f32) {
        let mask = self.document.mask();
        self.replace_mask(BlendMask::filled(mask.width(), mask.height(), beta));
    }

    /// β ↦ 1 − β everywhere.
    pub fn invert_mask(&mut self) {
        let mask = self.document.mask();
        let values = mask.values().iter().map(|v| 1.0 - v.clamp(0.0, 1.0)).collect();
        self.replace_mask(BlendMask::from_values(mask.width(), mask.height(), values));
    }

    /// Uses the image at `path` as the mask, β from `channel`; errors go to the banner.
    pub fn import_mask_channel(&mut self, path: &Path, channel: ImportChannel) -> bool {
        match BlendMask::load_channel(path, channel) {
            Ok(mask) => {
                self.replace_mask(mask);
                true
            }
            Err(e) => self.report_error(e),
        }
    }

    /// Writes the mask as a PNG (atomically); errors go to the banner.
    pub fn export_mask(&mut self, path: &Path) -> bool {
        match self.document.mask().save(path) {
            Ok(()) => true,
            Err(e) => self.report_error(e),
        }
    }

    /// `[` and `]` shrink and grow the brush (unless a text field has the keyboard).
    pub(super) fn brush_keys(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        if ctx.input(|i| i.key_pressed(egui::Key::P) && i.modifiers.is_none()) {
            let tool = &mut self.paint_tool.tool;
            *tool = if *tool == ViewTool::Paint { ViewTool::Orbit } else { ViewTool::Paint };
        }
        // Every press counts, also several within one frame.
        let (smaller, larger) =
            ctx.input(|i| (i.num_presses(egui::Key::OpenBracket), i.num_presses(egui::Key::CloseBracket)));
        let (lo, hi) = crate::mask::RADIUS_RANGE;
        let r = &mut self.paint_tool.brush.radius;
        let steps = larger as i32 - smaller as i32;
        *r = (*r * 1.25_f32.powi(steps)).clamp(lo, hi);
    }
}
