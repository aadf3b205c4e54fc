//! Painting from the editor: strokes from the canvas or from the 3D view
//! (picked through the drawn mesh) on the surface's paint layer (the
//! default: a stroke shows once, where it was painted) or on the tiled
//! pattern (through the texture matrix: it repeats), whole-layer
//! operations, and their place in the one undo timeline.

mod brush_panel;
mod fills;
pub(in crate::ui) mod generate_panel;
pub(in crate::ui) mod layer_ops;
pub(in crate::ui) mod mask_canvas;
pub(in crate::ui) mod mask_panel;
pub(in crate::ui) mod mask_view;
mod on_model;
mod strokes;
use std::sync::Arc;

use crate::mask::{Brush, ImportChannel, SurfaceAtlas, Symmetry};
use crate::scene::Shape;
use crate::ui::messages::Messages;
use crate::ui::viewport::view_controls::ViewTool;
use crate::ui::work::Work;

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
    /// Symmetric copies of each dab on the surface (the paint layer only).
    pub symmetry: Symmetry,
    /// The pen's pressure now (1 for a mouse), from the pointer's touch events.
    pub pressure: f32,
    /// Where the last stroke ended, on which layer (a Shift-click draws a line from there).
    pub(in crate::ui) last_end: Option<(PaintTarget, (f32, f32))>,
    /// What a fill covers.
    pub fill_by: crate::mask::FillBy,
    /// How far from the clicked β a region of β reaches.
    pub fill_tolerance: f32,
    /// The generator section's settings and its last raw field.
    pub(in crate::ui) generator: crate::ui::painting::generate_panel::GeneratorState,
    /// Strokes painted so far (each seeds its jitter).
    strokes: u64,
    /// The brush outline the 3D view drew this frame (screen points).
    pub(in crate::ui) outline: Vec<eframe::egui::Pos2>,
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
    lengths: crate::geometry::SurfaceLengths,
}

impl Default for PaintTool {
    fn default() -> Self {
        Self {
            brush: Brush::default(),
            symmetry: Symmetry { mirror: [false; 3], repeats: 1 },
            pressure: 1.0,
            last_end: None,
            strokes: 0,
            fill_by: crate::mask::FillBy::Region,
            fill_tolerance: 0.1,
            generator: Default::default(),
            outline: Vec::new(),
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
            lengths: Default::default(),
        }
    }
}

/// What a pointer does to the stroke.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StrokeEvent {
    /// Press at a point of the target layer (texels, unwrapped).
    Begin((f32, f32)),
    /// Shift-press: a straight line from where the last stroke ended to this point.
    Line((f32, f32)),
    /// Drag to a point of the target layer.
    Move((f32, f32)),
    /// Release.
    End,
}

/// Points on the rim of a pattern dab's outline.
const RIM_POINTS: usize = 48;

/// Offsets (texels) of points around a disc of `radius`: a pattern dab's outline.
pub(in crate::ui) fn rim(radius: f32) -> impl Iterator<Item = (f32, f32)> {
    (0..RIM_POINTS).map(move |k| {
        let angle = std::f32::consts::TAU * k as f32 / RIM_POINTS as f32;
        (radius * angle.cos(), radius * angle.sin())
    })
}

impl PaintTool {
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
        self.lengths.of(shape)
    }

    /// The surface atlas of `shape` for a paint layer of `size`, built once per shape and size.
    pub(in crate::ui) fn atlas(
        &mut self,
        shape: &Shape,
        size: (u32, u32),
    ) -> Result<Arc<SurfaceAtlas>, crate::budget::BudgetError> {
        match &self.atlas {
            Some((s, z, atlas)) if s == shape && *z == size => Ok(Arc::clone(atlas)),
            _ => {
                self.atlas = None;
                let atlas = Arc::new(crate::geometry::surface_atlas_sized(shape, size)?);
                self.atlas = Some((shape.clone(), size, Arc::clone(&atlas)));
                Ok(atlas)
            }
        }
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

    /// The brush outline the 3D view drew in its last frame (screen points;
    /// empty when the pointer was off the surface or not painting).
    pub fn brush_outline(&self) -> &[eframe::egui::Pos2] {
        &self.outline
    }

    /// Whether the 3D view shows a generated β that is not yet applied.
    pub fn previews_generated(&self) -> bool {
        self.generator.previewing()
    }

    /// The radius a dab would have now, in texels (pen pressure scaling it where asked).
    pub(in crate::ui) fn dab_radius(&self) -> f32 {
        let b = &self.brush;
        b.radius * if b.pressure.size { self.pressure.max(0.05) } else { 1.0 }
    }

    /// Takes the pen's pressure from this frame's touch events (a mouse presses fully).
    pub(in crate::ui) fn read_pressure(&mut self, ui: &eframe::egui::Ui) {
        use eframe::egui::Event;
        let force = ui.input(|i| {
            let touch = i.events.iter().rev().find_map(|e| match e {
                Event::Touch { force, .. } => Some(force.unwrap_or(1.0)),
                _ => None,
            });
            let pointer = i.events.iter().any(|e| matches!(e, Event::PointerMoved(_) | Event::PointerButton { .. }));
            touch.or(pointer.then_some(1.0))
        });
        if let Some(force) = force {
            self.pressure = force.clamp(0.0, 1.0);
        }
    }

    /// Grows the brush by 1.25× per step (`]`), shrinks it for negative steps (`[`).
    pub(in crate::ui) fn step_brush(&mut self, steps: i32) {
        let (lo, hi) = crate::mask::RADIUS_RANGE;
        let r = &mut self.brush.radius;
        *r = (*r * 1.25_f32.powi(steps)).clamp(lo, hi);
    }
}
