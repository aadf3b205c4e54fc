//! The open document: its content, its history and its file.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::command::{Command, Content, HistoryLost, PAINT_PLANES, PATTERN_PLANE};
use super::history::History;
use crate::mask::{BlendLayers, BlendMask, PaintLayer, SceneTextures, StrokeRecorder};
use crate::scene::{Camera, Scene};

/// The content being edited, the one history of its changes and the file
/// it belongs to. "Unsaved" is the history's position against the save point.
#[derive(Clone, Debug)]
pub struct Document {
    content: Content,
    history: History,
    path: Option<PathBuf>,
    /// The built-in preset this untitled document was opened from, if any
    /// (read-only: saving it asks where, in the user's own folder).
    built_in: Option<&'static str>,
    /// Where the mask history stood before an empty paint layer was refitted
    /// for the stroke in progress (the refit and the stroke are one step).
    stroke_from: Option<u64>,
}

/// The scene as content: everything but the camera.
fn content_of(scene: &Scene) -> Scene {
    Scene { camera: Camera::default(), ..scene.clone() }
}

impl Document {
    /// A document whose content counts as saved (at `path`, if any). The
    /// scene's camera is not content: the caller keeps it as view state.
    /// Nothing is painted on its surface: the paint layer is empty, sized
    /// for the shape at the default texel density (less on a huge surface).
    pub fn new(scene: &Scene, mask: BlendMask, path: Option<PathBuf>) -> Self {
        Self::with_paint(scene, mask, None, path)
    }

    /// [`Document::new`] with a paint layer (None: an empty one).
    pub fn with_paint(scene: &Scene, mask: BlendMask, paint: Option<PaintLayer>, path: Option<PathBuf>) -> Self {
        let paint = paint.unwrap_or_else(|| {
            let (w, h) = crate::geometry::default_paint_layer_size(&scene.shape);
            PaintLayer::empty(w, h)
        });
        let content = Content {
            scene: content_of(scene),
            textures: SceneTextures::new(mask, paint),
            mask_history: Default::default(),
        };
        Self { content, history: History::new(), path, built_in: None, stroke_from: None }
    }

    /// An untitled document holding the built-in preset `name`: Save asks
    /// for a new file, so the shipped library is never written.
    pub fn from_built_in(scene: &Scene, mask: BlendMask, paint: Option<PaintLayer>, name: &'static str) -> Self {
        Self { built_in: Some(name), ..Self::with_paint(scene, mask, paint, None) }
    }

    /// The built-in preset this document came from, until it is saved as a file.
    pub fn built_in(&self) -> Option<&'static str> {
        self.built_in
    }

    /// The scene's content (its camera is the default, not the view's).
    pub fn scene(&self) -> &Scene {
        &self.content.scene
    }

    /// The scene as drawn and saved: the content seen through `camera`.
    pub fn compose(&self, camera: Camera) -> Scene {
        Scene { camera, ..self.content.scene.clone() }
    }

    /// The blend mask.
    pub fn mask(&self) -> &Arc<BlendMask> {
        self.content.textures.pattern()
    }

    /// The surface's paint layer (empty: nothing painted).
    pub fn paint(&self) -> &Arc<PaintLayer> {
        self.content.textures.paint()
    }

    /// The scene's images (pattern and paint layer), shared: a worker or
    /// the viewport clones the bundle, not the pixels.
    pub fn textures(&self) -> &SceneTextures {
        &self.content.textures
    }

    /// The pattern and the paint layer, as the renderers and the save take them.
    pub fn layers(&self) -> BlendLayers<'_> {
        self.content.textures.layers()
    }

    /// Bytes the mask's undo tiles take.
    pub fn mask_history_bytes(&self) -> usize {
        self.content.mask_history.bytes()
    }

    /// The file, None for an untitled document.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// True when the content differs from what was last saved or loaded.
    pub fn is_dirty(&self) -> bool {
        self.history.is_dirty()
    }

    /// True when `scene` (a working copy) has content changes not yet taken
    /// in by [`Document::edit`].
    pub fn differs(&self, scene: &Scene) -> bool {
        content_of(scene) != self.content.scene
    }

    /// What the document is called wherever the editor names it (the title,
    /// the "save changes?" question): its file's name, a built-in preset's
    /// name marked read-only, or None while it is untitled.
    pub fn name(&self) -> Option<String> {
        let file = self.path.as_ref().and_then(|p| p.file_name()).map(|n| n.to_string_lossy().into_owned());
        file.or_else(|| self.built_in.map(|name| format!("{name} (built-in, read-only)")))
    }

    /// The window title: [`Document::name`] (or "untitled"), `*` when `dirty`.
    pub fn title(&self, dirty: bool) -> String {
        let star = if dirty { "*" } else { "" };
        format!("{}{star} — phongmix", self.name().as_deref().unwrap_or("untitled"))
    }

    /// Takes `scene` (a working copy the panels edited at time `now`, in
    /// seconds) as the new content if anything but its camera changed: one
    /// command, merged with the previous edit while edits keep coming.
    pub fn edit(&mut self, scene: &Scene, now: f64) -> bool {
        let after = content_of(scene);
        if after == self.content.scene {
            return false;
        }
        let before = std::mem::replace(&mut self.content.scene, after.clone());
        self.history.push_edit(before, after, now);
        true
    }

    /// Takes `scene` as the new content in a step of its own (never merged
    /// with the edits before or after it): importing a model (the scenes
    /// of the history hold their models themselves).
    pub fn edit_apart(&mut self, scene: &Scene, now: f64) -> bool {
        self.history.break_merge();
        let changed = self.edit(scene, now);
        self.history.break_merge();
        changed
    }

    /// Replaces the whole mask as one command (new, clear, invert, fill, import).
    pub fn replace_mask(&mut self, mask: BlendMask) {
        let from = self.content.mask_history.current();
        let previous = std::mem::replace(self.content.textures.pattern_mut(), mask);
        let to = self.content.mask_history.record_replace_planes(vec![(PATTERN_PLANE, previous)]);
        self.history.push(Command::Mask { from, to });
    }

    /// Starts recording a stroke: the recorder keeps each tile before the
    /// stamps change it; paint through [`Document::mask_for_stroke`].
    pub fn begin_stroke(&mut self) -> StrokeRecorder {
        self.history.break_merge();
        let mask = self.content.textures.pattern();
        self.content.mask_history.begin_stroke_on(&[PATTERN_PLANE], mask.width(), mask.height())
    }

    /// The mask, for the stamps of a stroke in progress.
    pub fn mask_for_stroke(&mut self) -> &mut BlendMask {
        self.content.textures.pattern_mut()
    }

    /// Ends a stroke on the mask or the paint layer: its tile diffs become one command.
    pub fn commit_stroke(&mut self, stroke: StrokeRecorder) {
        let from = self.stroke_from.take().unwrap_or(self.content.mask_history.current());
        let planes = self.content.textures.planes();
        let to = self.content.mask_history.commit_planes(stroke, &planes);
        if to != from {
            self.history.push(Command::Mask { from, to });
        }
    }

    /// Starts recording a stroke on the paint layer; paint through
    /// [`Document::paint_for_stroke`], end with [`Document::commit_stroke`].
    /// An empty layer of another size than `fit` (the size that suits the
    /// current shape: a shape change since it was made) is first replaced by
    /// an empty one of that size, in the same undo step as the stroke.
    pub fn begin_paint_stroke(&mut self, fit: (u32, u32)) -> StrokeRecorder {
        self.history.break_merge();
        let paint = self.content.textures.paint();
        if paint.is_empty() && (paint.width(), paint.height()) != fit {
            self.stroke_from = Some(self.content.mask_history.current());
            self.swap_in_paint(PaintLayer::empty(fit.0, fit.1));
        }
        let paint = self.content.textures.paint();
        self.content.mask_history.begin_stroke_on(&PAINT_PLANES, paint.width(), paint.height())
    }

    /// The paint layer, for the stamps of a stroke in progress.
    pub fn paint_for_stroke(&mut self) -> &mut PaintLayer {
        self.content.textures.paint_mut()
    }

    /// Replaces the whole paint layer as one command (clear, fill, invert,
    /// import, a new density).
    pub fn replace_paint(&mut self, paint: PaintLayer) {
        let from = self.content.mask_history.current();
        let to = self.swap_in_paint(paint);
        self.history.push(Command::Mask { from, to });
    }

    /// Puts `paint` in place of the paint layer and records the old planes
    /// as one step of the mask history (not yet a command); its new state id.
    fn swap_in_paint(&mut self, paint: PaintLayer) -> u64 {
        let previous = std::mem::replace(self.content.textures.paint_mut(), paint);
        let [value, coverage] = previous.into_planes();
        self.content.mask_history.record_replace_planes(vec![(PAINT_PLANES[0], value), (PAINT_PLANES[1], coverage)])
    }

    /// True when there is a step to undo.
    pub fn has_undo(&self) -> bool {
        self.history.has_undo()
    }

    /// True when there is an undone step to redo.
    pub fn has_redo(&self) -> bool {
        self.history.has_redo()
    }

    /// Undoes the last step (false: none). An error says the mask part could
    /// not be restored (its tiles were dropped by the memory budget).
    pub fn undo(&mut self) -> Result<bool, HistoryLost> {
        self.history.undo(&mut self.content)
    }

    /// Redoes the last undone step (false: none).
    pub fn redo(&mut self) -> Result<bool, HistoryLost> {
        self.history.redo(&mut self.content)
    }

    /// The document's file was renamed to `path` (its saved state unchanged).
    pub fn moved_to(&mut self, path: &Path) {
        self.path = Some(path.to_owned());
    }

    /// The document's file is gone (deleted, or moved where it cannot be
    /// followed): the document becomes untitled and unsaved, so Save asks
    /// where instead of writing the old name again.
    pub fn lose_file(&mut self) {
        self.path = None;
        self.history.forget_saved();
    }

    /// Marks the content unsaved whatever the history says (a recovered copy:
    /// it differs from its file until saved).
    pub fn mark_unsaved(&mut self) {
        self.history.forget_saved();
    }

    /// The content was written to `path`: that file, and the current state saved.
    pub fn mark_saved(&mut self, path: &Path) {
        self.path = Some(path.to_owned());
        self.built_in = None;
        self.history.mark_saved();
    }
}

#[cfg(test)]
#[path = "document_tests.rs"]
mod tests;
