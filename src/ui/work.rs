//! The document room: the working copy the panels edit (the document's
//! content plus the view's camera), the document behind it, the stroke in
//! progress and the current shape's mesh. Whatever edits the document —
//! panels, strokes, layer operations, undo, loading — goes through here.

use std::sync::Arc;

use crate::editor::{Document, HistoryLost};
use crate::geometry::{MeshCache, ShapeMesh};
use crate::mask::{BlendMask, StrokeEngine, StrokeLayer, StrokeRecorder, SurfaceAtlas, TexturesRevision};
use crate::scene::{Scene, Shape};
use crate::ui::painting::PaintTarget;

/// A stroke being painted: its engine, its own layer (what it laid so
/// far), what it covered (for its undo step), the last pointer point, the
/// layer it began on and, on the paint layer, the surface it paints.
pub(in crate::ui) struct StrokeInProgress {
    pub(in crate::ui) engine: StrokeEngine,
    pub(in crate::ui) layer: StrokeLayer,
    pub(in crate::ui) recorder: StrokeRecorder,
    pub(in crate::ui) last: (f32, f32),
    pub(in crate::ui) target: PaintTarget,
    pub(in crate::ui) atlas: Option<Arc<SurfaceAtlas>>,
}

/// The working copy and the document it becomes.
pub(in crate::ui) struct Work {
    /// The working copy the panels edit; changes become commands at the end of each frame.
    pub(in crate::ui) scene: Scene,
    pub(in crate::ui) document: Document,
    /// The stroke in progress, committed as one undo step when it ends.
    pub(in crate::ui) stroke: Option<StrokeInProgress>,
    /// The current shape's mesh, shared by the viewport's upload and picking.
    pub(in crate::ui) meshes: MeshCache,
    /// Why the current shape's mesh could not be built, if it could not.
    pub(in crate::ui) mesh_problem: Option<String>,
    /// The time of the current frame (seconds), for merging edits into steps.
    pub(in crate::ui) now: f64,
    /// The viewport's width / height, for framing the shape.
    pub(in crate::ui) viewport_aspect: f32,
    /// Frame the shape once the viewport's size is known (a new document).
    pub(in crate::ui) frame_pending: bool,
}

impl Work {
    /// An untitled document of `scene` and `mask`.
    pub(in crate::ui) fn new(scene: Scene, mask: BlendMask) -> Self {
        Self {
            document: Document::new(&scene, mask, None),
            scene,
            stroke: None,
            meshes: MeshCache::default(),
            mesh_problem: None,
            now: 0.0,
            viewport_aspect: 1.5,
            frame_pending: true,
        }
    }

    /// Hands the panels' edits of this frame to the document, where a change
    /// becomes a command (merged with the previous one while edits keep coming).
    pub(in crate::ui) fn take_edits(&mut self) {
        self.document.edit(&self.scene, self.now);
    }

    /// Commits the stroke in progress, if any, as one undo step.
    pub(in crate::ui) fn end_stroke(&mut self) {
        if let Some(stroke) = self.stroke.take() {
            self.document.commit_stroke(stroke.recorder);
        }
    }

    /// Ends the stroke and takes the panels' edits: what comes next is a step of its own.
    pub(in crate::ui) fn settle(&mut self) {
        self.end_stroke();
        self.take_edits();
    }

    /// Brings the working copy back to the document's content (after undo,
    /// redo or loading), keeping the view's camera.
    pub(in crate::ui) fn show_document(&mut self) {
        self.scene = self.document.compose(self.scene.camera);
    }

    /// Steps back one edit (scene or mask), or forward one undone edit
    /// (`forward`); the camera stays where it is. Err: older steps were lost.
    pub(in crate::ui) fn step_history(&mut self, forward: bool) -> Result<bool, HistoryLost> {
        self.settle();
        let result = if forward { self.document.redo() } else { self.document.undo() };
        self.show_document();
        result
    }

    /// True when there are unsaved changes.
    pub(in crate::ui) fn is_dirty(&self) -> bool {
        self.document.is_dirty() || self.document.differs(&self.scene)
    }

    /// The revision of the scene's images: what a measurement of them is stale against.
    pub(in crate::ui) fn textures_revision(&self) -> TexturesRevision {
        self.document.textures().revision()
    }

    /// Points the camera at the whole shape for the viewport's aspect.
    pub(in crate::ui) fn frame_shape(&mut self) {
        self.scene.camera = self.scene.framed_camera(self.viewport_aspect);
    }

    /// The mesh to draw: the current shape's, or while it cannot be built
    /// (over the memory budget) the last one that could, with the reason
    /// kept for the banner.
    pub(in crate::ui) fn scene_mesh(&mut self, shape: &Shape) -> Option<Arc<ShapeMesh>> {
        match self.meshes.request(shape) {
            Ok(mesh) => {
                self.mesh_problem = None;
                Some(mesh)
            }
            Err(e) => {
                self.mesh_problem = Some(format!("{e}; the last mesh that fits stays on screen"));
                self.meshes.current().cloned()
            }
        }
    }
}
