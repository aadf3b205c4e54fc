//! Strokes from the pointer: the stroke engine turns pointer samples into
//! dabs (spacing, stabilizer, jitter, pressure, Shift-click lines), the
//! symmetry copies them on the surface, and they are laid into the
//! stroke's own layer on the target layer — one undo step per stroke.

use std::borrow::Cow;
use std::sync::Arc;

use crate::mask::{Dab, PointerSample, StrokeEngine, StrokeLayer, SurfaceAtlas};
use crate::ui::painting::{PaintTarget, Painting, StrokeEvent};
use crate::ui::work::StrokeInProgress;

/// A move longer than this many brush radii starts a new run of dabs
/// instead of joining the points (the pointer jumped to another strand).
const JUMP_RADII: f32 = 8.0;

impl Painting<'_> {
    /// Chooses the layer the brush, the canvas and the layer operations act on.
    pub fn set_paint_target(&mut self, target: PaintTarget) {
        self.work.end_stroke();
        self.tool.target = target;
    }

    /// Applies a stroke event to the target layer; a stroke is one undo step.
    pub fn stroke(&mut self, event: StrokeEvent) {
        match event {
            StrokeEvent::Begin(p) => self.begin(p, false),
            StrokeEvent::Line(p) => self.begin(p, true),
            StrokeEvent::Move(p) => self.move_to(p),
            StrokeEvent::End => self.finish(),
        }
    }

    /// The paint layer's size once a stroke begins, the size a stroke's
    /// points are measured in: an empty layer made for another shape is
    /// refitted to this one first, at the document's density (as opened or
    /// last applied); a painted one keeps its size.
    pub(in crate::ui) fn paint_size_for_stroke(&mut self) -> (u32, u32) {
        let paint = self.work.document.paint();
        let size = (paint.width(), paint.height());
        if !paint.is_empty() {
            return size;
        }
        let lengths = self.tool.lengths(&self.work.scene.shape);
        crate::geometry::capped_layer_size(lengths, self.tool.density)
    }

    fn sample(&self, at: (f32, f32)) -> PointerSample {
        PointerSample { at, pressure: self.tool.pressure }
    }

    /// Starts a stroke at `p` (a line from the last stroke's end when `line`).
    fn begin(&mut self, p: (f32, f32), line: bool) {
        if self.tool.brush.mode == crate::mask::BrushMode::Fill {
            self.fill_at(p);
            return;
        }
        let target = self.tool.target;
        self.work.end_stroke();
        self.work.take_edits();
        let (recorder, atlas) = match target {
            PaintTarget::Pattern => (self.work.document.begin_stroke(), None),
            PaintTarget::Surface => {
                let fit = self.paint_size_for_stroke();
                let recorder = self.work.document.begin_paint_stroke(fit);
                let paint = self.work.document.paint();
                match self.tool.atlas(&self.work.scene.shape, (paint.width(), paint.height())) {
                    Ok(atlas) => (recorder, Some(atlas)),
                    Err(e) => {
                        self.work.document.commit_stroke(recorder);
                        self.say.error(e);
                        return;
                    }
                }
            }
        };
        let (w, h) = self.target_size();
        let start = match self.tool.last_end {
            Some((t, end)) if line && t == target => end,
            _ => p,
        };
        let p = atlas.as_ref().map_or(p, |a| a.unwrap_near(p, start));
        let brush = self.tool.brush;
        self.tool.strokes += 1;
        let (mut engine, mut dabs) = StrokeEngine::begin(&brush, self.sample(start), self.tool.strokes);
        if start != p {
            dabs.extend(engine.line_to(&brush, self.sample(p)));
        }
        let stroke = StrokeInProgress { engine, layer: StrokeLayer::new(w, h), recorder, last: p, target, atlas };
        self.work.stroke = Some(stroke);
        self.lay(&dabs);
    }

    fn move_to(&mut self, p: (f32, f32)) {
        let (brush, sample) = (self.tool.brush, self.sample(p));
        let Some(stroke) = &mut self.work.stroke else { return };
        let p = stroke.atlas.as_ref().map_or(p, |a| a.unwrap_near(p, stroke.last));
        let sample = PointerSample { at: p, ..sample };
        let jump = (p.0 - stroke.last.0).hypot(p.1 - stroke.last.1) > JUMP_RADII * brush.radius.max(1.0);
        stroke.last = p;
        let dabs = if jump { stroke.engine.jump(&brush, sample) } else { stroke.engine.to(&brush, sample) };
        self.lay(&dabs);
    }

    /// Ends the stroke: the stabilized brush catches up with the pointer.
    fn finish(&mut self) {
        let brush = self.tool.brush;
        let Some(stroke) = &mut self.work.stroke else { return };
        let last = stroke.last;
        let dabs = stroke.engine.finish(&brush, PointerSample { at: last, pressure: self.tool.pressure });
        let end = (stroke.target, stroke.engine.brush_point());
        self.lay(&dabs);
        self.tool.last_end = Some(end);
        self.work.end_stroke();
    }

    /// Lays `dabs` (and their symmetric copies, on the surface) on the stroke's layer.
    fn lay(&mut self, dabs: &[Dab]) {
        let brush = self.tool.brush;
        let Some(stroke) = &mut self.work.stroke else { return };
        let StrokeInProgress { layer, recorder, atlas, .. } = stroke;
        match atlas {
            None => {
                let mask = self.work.document.mask_for_stroke();
                mask.paint(&brush, dabs, layer, &mut |v, f| recorder.before_stamp(v, f));
            }
            Some(atlas) => {
                let dabs = symmetric(&self.tool.symmetry, atlas, dabs);
                let paint = self.work.document.paint_for_stroke();
                paint.paint_on_surface(atlas, &brush, &dabs, layer, &mut |v, f| recorder.before_stamp_planes(&v, f));
            }
        }
    }
}

/// `dabs` with their symmetric copies on `atlas`'s surface.
fn symmetric<'a>(symmetry: &crate::mask::Symmetry, atlas: &Arc<SurfaceAtlas>, dabs: &'a [Dab]) -> Cow<'a, [Dab]> {
    if symmetry.is_on() {
        Cow::Owned(dabs.iter().flat_map(|d| symmetry.copies(atlas, d)).collect())
    } else {
        Cow::Borrowed(dabs)
    }
}
