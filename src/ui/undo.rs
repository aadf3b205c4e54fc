//! One undo timeline for scene edits and mask edits: egui's `Undoer` over
//! the scene (camera excluded) and the mask history's current step.

use std::sync::Arc;

use eframe::egui;
use eframe::egui::util::undoer::{Settings as UndoSettings, Undoer};

use super::EditorApp;
use super::document::edit_state;
use super::files::Banner;
use crate::scene::Scene;

/// What one undo step restores.
#[derive(Clone, Debug, PartialEq)]
pub struct EditState {
    scene: Scene,
    mask: u64,
}

/// Undo history settings: a scene edit is one step once values rest for
/// 0.3 s; a stroke or a whole-mask edit is always its own step.
pub fn new_undoer() -> Undoer<EditState> {
    Undoer::with_settings(UndoSettings { stable_time: 0.3, max_undos: 200, ..Default::default() })
}

impl EditorApp {
    /// The current state as the undo timeline sees it.
    pub(super) fn edit_state(&self) -> EditState {
        EditState { scene: edit_state(&self.scene), mask: self.painter.history.current() }
    }

    fn apply(&mut self, state: EditState) {
        self.scene = Scene { camera: self.scene.camera, ..state.scene };
        if state.mask != self.painter.history.current() {
            let mask = Arc::make_mut(&mut self.mask);
            if !self.painter.history.seek(mask, state.mask) {
                let message = "older mask edits were dropped from the undo history (its 64 MB budget)".to_owned();
                self.banner = Some(Banner { message, is_error: false });
            }
        }
    }

    /// Steps back one edit (scene or mask); the camera stays where it is.
    pub fn undo(&mut self) {
        self.end_stroke();
        let current = self.edit_state();
        if let Some(previous) = self.undoer.undo(&current).cloned() {
            self.apply(previous);
        }
    }

    /// Steps forward one undone edit.
    pub fn redo(&mut self) {
        self.end_stroke();
        let current = self.edit_state();
        if let Some(next) = self.undoer.redo(&current).cloned() {
            self.apply(next);
        }
    }

    /// Ctrl+Z and Ctrl+Shift+Z.
    pub(super) fn undo_shortcuts(&mut self, ctx: &egui::Context) {
        use egui::{Key, KeyboardShortcut, Modifiers};
        let redo = KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
        let undo = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
        if ctx.input_mut(|i| i.consume_shortcut(&redo)) {
            self.redo();
        } else if ctx.input_mut(|i| i.consume_shortcut(&undo)) {
            self.undo();
        }
    }

    /// The Edit menu.
    pub(super) fn edit_menu(&mut self, ui: &mut egui::Ui) {
        ui.menu_button("Edit", |ui| {
            let state = self.edit_state();
            if ui.add_enabled(self.undoer.has_undo(&state), egui::Button::new("Undo  (Ctrl+Z)")).clicked() {
                self.undo();
            }
            if ui.add_enabled(self.undoer.has_redo(&state), egui::Button::new("Redo  (Ctrl+Shift+Z)")).clicked() {
                self.redo();
            }
        });
    }

    /// Records the current state in the timeline (once values rest).
    pub(super) fn feed_undo(&mut self, ctx: &egui::Context) {
        let state = self.edit_state();
        self.undoer.feed_state(ctx.input(|i| i.time), &state);
    }
}
