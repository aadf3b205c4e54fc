//! The editor's model, with no egui and no wgpu in it, so it is testable
//! without a window: a [`Document`] owns the edited content (the scene
//! without its camera, the blend mask and the mask's tile history), one
//! [`History`] of [`Command`]s and the save point. The camera is view state
//! and never an undo step. Panels edit a working copy of the scene and the
//! app hands it to [`Document::edit`], which turns any change into a command;
//! undo, redo and "unsaved" all go through the history.
//!
//! `docs/ARCHITECTURE.md` §2 follows one edit through this model.

mod changes;
mod command;
mod document;
mod history;

pub use command::{Command, Content, HistoryLost};
pub use document::Document;
pub use history::{History, MERGE_SECONDS};
