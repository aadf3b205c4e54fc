//! Painting from the editor: strokes from the canvas or from the 3D view
//! (picked through the drawn mesh) on the surface's paint layer (the
//! default: a stroke shows once, where it was painted) or on the tiled
//! pattern (through the texture matrix: it repeats), whole-layer
//! operations, and their place in the one undo timeline.

pub(in crate::ui) mod layer_ops;
pub(in crate::ui) mod mask_canvas;
pub(in crate::ui) mod mask_panel;
pub(in crate::ui) mod mask_view;
use std::sync::Arc;

use glam::DVec2;

use crate::geometry::{Ray, ShapeMesh};
use crate::mask::{Brush, ImportChannel, Stroke, SurfaceAtlas};
use crate::scene::{Scene, SceneMatrices, Shape};
use crate::ui::messages::Messages;
use crate::ui::viewport::view_controls::ViewTool;
use crate::ui::work::{StrokeInProgress, Work};

/// A move longer than this many brush radii starts a new run of stamps
/// instead of joining the points (the pointer jumped to another strand).
const JUMP_RADII: f32 = 8.0;

/// Which layer the brush, the canvas and the layer operations act on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PaintTarget {
    /// The surface's paint layer, in its own untiled coordinates: a stroke shows once.
    #[default]
    Surface,
    /// The tiled pattern mask, through the texture matrix: a stroke repeats in every tile.
    Pattern,
}

/// The painting room: the tool's settings (brush, target layer, new-mask
/// settings), the canvas's views and what it measured on the surface. The
/// stroke in progress belongs to the document room (`ui::work::Work`).
pub struct PaintTool {
    /// Brush settings.
    pub brush: Brush,
    /// The layer painted on.
    pub target: PaintTarget,
    /// The paint layer's texel density (texels per model unit) the Mask tab offers.
    pub density: f64,
    /// What a left drag in the 3D view does: orbit or paint.
    pub tool: ViewTool,
    /// How imported images become β.
    pub import_channel: ImportChannel,
    /// Size of a new mask.
    pub new_size: u32,
    /// β of a new mask.
    pub new_fill: f32,
    /// The canvas's zoom and pan, per layer (paint layer, pattern).
    pub(in crate::ui) canvas: [crate::ui::painting::mask_canvas::CanvasView; 2],
    /// The paint layer as the canvas shows it.
    pub(in crate::ui) paint_image: crate::ui::painting::mask_view::PaintImage,
    /// The pattern as the canvas and the left panel's thumbnail show it.
    pub(in crate::ui) mask_image: crate::ui::painting::mask_view::MaskImage,
    /// The surface's positions at the paint layer's texels, for the shape and size it was made for.
    atlas: Option<(Shape, (u32, u32), Arc<SurfaceAtlas>)>,
    /// The surface's longest row and column (model units), for the shape they were measured on.
    lengths: Option<(Shape, (f64, f64))>,
}

impl Default for PaintTool {
    fn default() -> Self {
        Self {
            brush: Brush::default(),
            target: PaintTarget::Surface,
            density: crate::mask::DEFAULT_DENSITY,
            tool: ViewTool::Orbit,
            import_channel: ImportChannel::Red,
            new_size: 1024,
            new_fill: 0.0,
            canvas: Default::default(),
            paint_image: Default::default(),
            mask_image: Default::default(),
            atlas: None,
            lengths: None,
        }
    }
}

/// What a pointer does to the stroke.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StrokeEvent {
    /// Press at a point of the target layer (texels, unwrapped).
    Begin((f32, f32)),
    /// Drag to a point of the target layer.
    Move((f32, f32)),
    /// Release.
    End,
}

impl PaintTool {
    /// The point of the `target` layer, `size` texels (texels, unwrapped),
    /// of `mesh` (the shape's shared mesh, the one the viewport draws) under
    /// normalized device coordinates `ndc` of a view with aspect `aspect`,
    /// or None off the surface: the pattern through the texture matrix, the
    /// paint layer at the surface's own coordinate.
    pub fn pick(
        mesh: &ShapeMesh,
        scene: &Scene,
        (target, size): (PaintTarget, (u32, u32)),
        aspect: f64,
        ndc: DVec2,
    ) -> Option<(f32, f32)> {
        let matrices = SceneMatrices::new(scene, aspect);
        let ray = Ray::through(matrices.model_view_projection, ndc)?;
        let hit = mesh.pick_index().pick(&mesh.mesh, &ray)?;
        let st = match target {
            PaintTarget::Pattern => matrices.texcoord(hit.uv),
            PaintTarget::Surface => hit.uv,
        };
        Some(((st.x * f64::from(size.0)) as f32, (st.y * f64::from(size.1)) as f32))
    }

    /// The texel density (texels per model unit) of a paint layer `width`
    /// texels wide on `shape` (its lengths measured once per shape).
    pub(in crate::ui) fn density(&mut self, shape: &Shape, width: u32) -> f64 {
        crate::mask::layer_density(self.lengths(shape), width)
    }

    /// The paint layer's size on `shape` at `density` texels per model unit.
    pub(in crate::ui) fn layer_size(&mut self, shape: &Shape, density: f64) -> (u32, u32) {
        crate::mask::layer_size(self.lengths(shape), density)
    }

    pub(in crate::ui) fn lengths(&mut self, shape: &Shape) -> (f64, f64) {
        match &self.lengths {
            Some((s, lengths)) if s == shape => *lengths,
            _ => {
                let lengths = crate::geometry::surface_lengths(shape);
                self.lengths = Some((shape.clone(), lengths));
                lengths
            }
        }
    }

    /// The surface atlas of `shape` at the paint layer's `size`, built once per shape and size.
    pub(in crate::ui) fn atlas(
        &mut self,
        shape: &Shape,
        layer: &crate::mask::PaintLayer,
    ) -> Result<Arc<SurfaceAtlas>, crate::budget::BudgetError> {
        let size = (layer.width(), layer.height());
        match &self.atlas {
            Some((s, z, atlas)) if s == shape && *z == size => Ok(Arc::clone(atlas)),
            _ => {
                self.atlas = None;
                let atlas = Arc::new(crate::geometry::surface_atlas(shape, layer)?);
                self.atlas = Some((shape.clone(), size, Arc::clone(&atlas)));
                Ok(atlas)
            }
        }
    }
}

/// The stamp centres of a stroke moving from `last` to `p` (a jump longer
/// than [`JUMP_RADII`] radii starts a new run there); `last` becomes `p`.
fn stroke_to(stroke: &mut Stroke, last: &mut (f32, f32), p: (f32, f32), brush: &Brush) -> Vec<(f32, f32)> {
    let jump = (p.0 - last.0).hypot(p.1 - last.1) > JUMP_RADII * brush.radius.max(1.0);
    *last = p;
    if jump {
        let (fresh, centers) = Stroke::begin(p);
        *stroke = fresh;
        centers
    } else {
        stroke.to(p, brush.spacing())
    }
}

/// What painting works on: the tool, the document room its strokes and
/// layer operations edit, and where it reports.
pub(in crate::ui) struct Painting<'a> {
    pub(in crate::ui) tool: &'a mut PaintTool,
    pub(in crate::ui) work: &'a mut Work,
    pub(in crate::ui) say: &'a mut Messages,
}

impl PaintTool {
    /// Takes the new document's paint density (texels per unit along its
    /// surface's longest row) as the one Density… shows and refits use.
    pub(in crate::ui) fn adopt_density(&mut self, work: &Work) {
        self.density = self.density(&work.scene.shape, work.document.paint().width());
    }

    /// Switches between the Orbit and Paint tools (P).
    pub(in crate::ui) fn toggle_tool(&mut self) {
        self.tool = if self.tool == ViewTool::Paint { ViewTool::Orbit } else { ViewTool::Paint };
    }

    /// Grows the brush by 1.25× per step (`]`), shrinks it for negative steps (`[`).
    pub(in crate::ui) fn step_brush(&mut self, steps: i32) {
        let (lo, hi) = crate::mask::RADIUS_RANGE;
        let r = &mut self.brush.radius;
        *r = (*r * 1.25_f32.powi(steps)).clamp(lo, hi);
    }
}

impl Painting<'_> {
    /// Chooses the layer the brush, the canvas and the layer operations act on.
    pub fn set_paint_target(&mut self, target: PaintTarget) {
        self.work.end_stroke();
        self.tool.target = target;
    }

    /// Applies a stroke event to the target layer; a stroke is one undo step.
    pub fn stroke(&mut self, event: StrokeEvent) {
        // A stroke stays on the layer it began on.
        let target = match event {
            StrokeEvent::Begin(_) => self.tool.target,
            _ => self.work.stroke.as_ref().map_or(self.tool.target, |s| s.target),
        };
        match target {
            PaintTarget::Surface => self.surface_stroke(event),
            PaintTarget::Pattern => self.pattern_stroke(event),
        }
    }

    fn pattern_stroke(&mut self, event: StrokeEvent) {
        let brush = self.tool.brush;
        match event {
            StrokeEvent::Begin(p) => {
                self.work.end_stroke();
                self.work.take_edits();
                let (stroke, centers) = Stroke::begin(p);
                let mut recorder = self.work.document.begin_stroke();
                self.work.document.mask_for_stroke().paint(&brush, &centers, &mut |v, f| recorder.before_stamp(v, f));
                self.work.stroke = Some(StrokeInProgress { stroke, recorder, last: p, target: PaintTarget::Pattern });
            }
            StrokeEvent::Move(p) => {
                let Some(StrokeInProgress { stroke, recorder, last, .. }) = &mut self.work.stroke else { return };
                let centers = stroke_to(stroke, last, p, &brush);
                self.work.document.mask_for_stroke().paint(&brush, &centers, &mut |v, f| recorder.before_stamp(v, f));
            }
            StrokeEvent::End => self.work.end_stroke(),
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

    /// A stroke on the surface's paint layer: points unwrapped across the
    /// closed seams, stamps round on the surface.
    fn surface_stroke(&mut self, event: StrokeEvent) {
        let brush = self.tool.brush;
        let recorder = match event {
            StrokeEvent::Begin(_) => {
                self.work.end_stroke();
                self.work.take_edits();
                let fit = self.paint_size_for_stroke();
                Some(self.work.document.begin_paint_stroke(fit))
            }
            _ => None,
        };
        let atlas = match self.tool.atlas(&self.work.scene.shape, self.work.document.paint()) {
            Ok(atlas) => atlas,
            Err(e) => {
                self.work.end_stroke();
                if let Some(recorder) = recorder {
                    self.work.document.commit_stroke(recorder);
                }
                self.say.error(e);
                return;
            }
        };
        match event {
            StrokeEvent::Begin(p) => {
                let Some(mut recorder) = recorder else { return };
                let (stroke, centers) = Stroke::begin(p);
                let layer = self.work.document.paint_for_stroke();
                layer.paint_on_surface(&atlas, &brush, &centers, &mut |v, f| recorder.before_stamp_planes(&v, f));
                self.work.stroke = Some(StrokeInProgress { stroke, recorder, last: p, target: PaintTarget::Surface });
            }
            StrokeEvent::Move(p) => {
                let Some(StrokeInProgress { stroke, recorder, last, .. }) = &mut self.work.stroke else { return };
                let centers = stroke_to(stroke, last, atlas.unwrap_near(p, *last), &brush);
                let layer = self.work.document.paint_for_stroke();
                layer.paint_on_surface(&atlas, &brush, &centers, &mut |v, f| recorder.before_stamp_planes(&v, f));
            }
            StrokeEvent::End => self.work.end_stroke(),
        }
    }
}
