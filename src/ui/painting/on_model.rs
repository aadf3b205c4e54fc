//! Painting in the 3D view: left drag paints where the surface is under
//! the pointer (Shift-press: a line from the last stroke's end), pen
//! pressure from the pointer's touch force, the brush outline drawn as the
//! footprint a dab there actually paints, and the stabilizer's string.

use eframe::egui;
use glam::{DMat3, DVec2, DVec3};

use crate::geometry::Ray;
use crate::scene::SceneMatrices;
use crate::ui::painting::{PaintTarget, Painting, StrokeEvent, rim};

/// How the viewport maps model space to the screen.
struct ViewMapping {
    rect: egui::Rect,
    matrices: SceneMatrices,
}

impl ViewMapping {
    fn ndc(&self, pos: egui::Pos2) -> DVec2 {
        let r = self.rect;
        DVec2::new(
            f64::from((pos.x - r.min.x) / r.width()) * 2.0 - 1.0,
            1.0 - f64::from((pos.y - r.min.y) / r.height()) * 2.0,
        )
    }

    /// The screen point of model-space `p`, or None behind the camera.
    fn screen(&self, p: DVec3) -> Option<egui::Pos2> {
        let clip = self.matrices.clip(p);
        (clip.w > 1e-9 && p.is_finite()).then(|| {
            let (x, y) = (clip.x / clip.w, clip.y / clip.w);
            let r = self.rect;
            egui::pos2(r.min.x + ((x + 1.0) * 0.5) as f32 * r.width(), r.min.y + ((1.0 - y) * 0.5) as f32 * r.height())
        })
    }
}

impl Painting<'_> {
    /// The 3D view's painting (see the module docs).
    pub(in crate::ui) fn paint_on_model(&mut self, ui: &egui::Ui, response: &egui::Response) {
        self.tool.read_pressure(ui);
        let rect = response.rect;
        let aspect = f64::from(rect.width() / rect.height().max(1.0));
        let view = ViewMapping { rect, matrices: SceneMatrices::new(&self.work.scene, aspect) };
        let primary = egui::PointerButton::Primary;
        if let Some(pos) = response.interact_pointer_pos() {
            let pressed = response.drag_started_by(primary) || response.clicked_by(primary);
            if (pressed || response.dragged_by(primary))
                && let Some(point) = self.pick_texel(&view, pos)
            {
                let line = ui.input(|i| i.modifiers.shift);
                let event = match (self.work.stroke.is_some(), line) {
                    (true, _) => StrokeEvent::Move(point),
                    (false, true) => StrokeEvent::Line(point),
                    (false, false) => StrokeEvent::Begin(point),
                };
                self.stroke(event);
            }
        }
        if response.drag_stopped_by(primary) || response.clicked_by(primary) {
            self.stroke(StrokeEvent::End);
        }
        let painter = ui.painter().with_clip_rect(rect);
        self.tool.outline.clear();
        if let Some(pos) = response.hover_pos()
            && let Some(uv) = self.pick_uv(&view, pos)
        {
            let outline = self.outline_on_model(&view, uv);
            let line = egui::Stroke::new(1.0, egui::Color32::YELLOW);
            // Only the visible parts: the footprint may reach around a thin tube.
            let mut run: Vec<egui::Pos2> = Vec::new();
            let all_visible = outline.iter().all(|(_, v)| *v);
            for &(p, visible) in &outline {
                if visible {
                    run.push(p);
                } else if !run.is_empty() {
                    painter.add(egui::Shape::line(std::mem::take(&mut run), line));
                }
            }
            if all_visible {
                painter.add(egui::Shape::closed_line(run, line));
            } else if !run.is_empty() {
                painter.add(egui::Shape::line(run, line));
            }
            self.tool.outline = outline.iter().filter(|(_, v)| *v).map(|(p, _)| *p).collect();
            self.draw_string(&view, &painter, pos);
        }
    }

    /// The surface's texture coordinate under `pos`, or None off the surface.
    fn pick_uv(&mut self, view: &ViewMapping, pos: egui::Pos2) -> Option<DVec2> {
        let mesh = self.work.meshes.request(&self.work.scene.shape).ok()?;
        let ray = Ray::through(view.matrices.model_view_projection, view.ndc(pos))?;
        Some(mesh.pick_index().pick(&mesh.mesh, &ray)?.uv)
    }

    /// The target layer's texel under `pos` (unwrapped), or None off the surface.
    fn pick_texel(&mut self, view: &ViewMapping, pos: egui::Pos2) -> Option<(f32, f32)> {
        let uv = self.pick_uv(view, pos)?;
        let size = self.target_size();
        let st = match self.tool.target {
            PaintTarget::Pattern => view.matrices.texcoord(uv),
            PaintTarget::Surface => uv,
        };
        Some(((st.x * f64::from(size.0)) as f32, (st.y * f64::from(size.1)) as f32))
    }

    /// The outline, on screen, of what a dab at surface coordinate `uv`
    /// paints: the paint layer's footprint rows, or the pattern's disc (in
    /// its texels) carried back through the texture matrix onto the surface.
    /// Each point comes with whether the surface in front of it leaves it visible.
    fn outline_on_model(&mut self, view: &ViewMapping, uv: DVec2) -> Vec<(egui::Pos2, bool)> {
        let paint_size = self.paint_size_for_stroke();
        let Ok(atlas) = self.tool.atlas(&self.work.scene.shape, paint_size) else { return Vec::new() };
        let radius = self.tool.dab_radius();
        let size = DVec2::new(f64::from(paint_size.0), f64::from(paint_size.1));
        let texels: Vec<(f32, f32)> = match self.tool.target {
            PaintTarget::Surface => {
                let at = uv * size;
                atlas.footprint_outline(radius, (at.x as f32, at.y as f32))
            }
            PaintTarget::Pattern => {
                let mask = self.work.document.mask();
                let pattern = DVec2::new(f64::from(mask.width()), f64::from(mask.height()));
                let linear = DMat3::from_mat2(glam::DMat2::from_cols(
                    view.matrices.texture.x_axis.truncate(),
                    view.matrices.texture.y_axis.truncate(),
                ));
                let Some(back) = (linear.determinant().abs() > 1e-30).then(|| linear.inverse()) else {
                    return Vec::new();
                };
                rim(radius)
                    .map(|(dx, dy)| {
                        let d_st = DVec2::new(f64::from(dx), f64::from(dy)) / pattern;
                        let at = (uv + back.transform_vector2(d_st)) * size;
                        (at.x as f32, at.y as f32)
                    })
                    .collect()
            }
        };
        let Ok(mesh) = self.work.meshes.request(&self.work.scene.shape) else { return Vec::new() };
        let near = 3.0 * f64::from(atlas.texel_size());
        texels
            .iter()
            .map(|t| atlas.position_at(*t).as_dvec3())
            .filter(|p| p.x.abs() < 1e29)
            .filter_map(|p| {
                let at = view.screen(p)?;
                let ray = Ray::through(view.matrices.model_view_projection, view.ndc(at));
                let front = ray.and_then(|ray| mesh.pick_index().pick(&mesh.mesh, &ray));
                Some((at, front.is_none_or(|hit| hit.position.distance(p) <= near.max(1e-6))))
            })
            .collect()
    }

    /// The stabilizer's string from the brush point to the pointer, while a stroke is painted.
    fn draw_string(&self, view: &ViewMapping, painter: &egui::Painter, pointer: egui::Pos2) {
        let Some(stroke) = &self.work.stroke else { return };
        if self.tool.brush.stabilizer <= 0.0 {
            return;
        }
        let Some(atlas) = &stroke.atlas else { return };
        let point = atlas.position_at(stroke.engine.brush_point());
        if let Some(at) = view.screen(point.as_dvec3()) {
            let line = egui::Stroke::new(1.0, egui::Color32::from_rgb(255, 200, 80));
            painter.line_segment([at, pointer], line);
            painter.circle_filled(at, 2.5, line.color);
        }
    }
}
