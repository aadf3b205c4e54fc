//! Undo and redo in the editor: the document's one history of commands
//! (scene edits, strokes, whole-mask edits); the camera is view state.

use eframe::egui;

use super::EditorApp;
use super::actions::Action;
use crate::ui::files::Banner;

impl EditorApp {
    /// Hands the panels' edits of this frame to the document, where a change
    /// becomes a command (merged with the previous one while edits keep coming).
    pub(super) fn take_edits(&mut self) {
        self.document.edit(&self.scene, self.now);
    }

    /// Brings the working copy back to the document's content (after undo,
    /// redo or loading), keeping the view's camera.
    fn show_document(&mut self) {
        self.scene = self.document.compose(self.scene.camera);
    }

    /// Steps back one edit (scene or mask); the camera stays where it is.
    pub fn undo(&mut self) {
        self.end_stroke();
        self.take_edits();
        let result = self.document.undo();
        self.after_history_step(result);
    }

    /// Steps forward one undone edit.
    pub fn redo(&mut self) {
        self.end_stroke();
        self.take_edits();
        let result = self.document.redo();
        self.after_history_step(result);
    }

    fn after_history_step(&mut self, result: Result<bool, crate::editor::HistoryLost>) {
        if let Err(lost) = result {
            self.banner = Some(Banner { message: lost.to_string(), is_error: false });
        }
        self.show_document();
    }

    /// The Edit menu.
    pub(super) fn edit_menu(&mut self, ui: &mut egui::Ui) {
        ui.menu_button("Edit", |ui| {
            let pending = self.document.differs(&self.scene);
            if Action::Undo.menu_button(ui, self.document.has_undo() || pending) {
                self.undo();
            }
            if Action::Redo.menu_button(ui, self.document.has_redo()) {
                self.redo();
            }
        });
    }
}
