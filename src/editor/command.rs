//! What one undo step changes, and how to apply and undo it.

use std::sync::Arc;

use thiserror::Error;

use crate::mask::{BlendMask, MaskHistory};
use crate::scene::Scene;

/// The content a document edits: the scene without its camera, the blend
/// mask and the tile history its commands refer to.
#[derive(Clone, Debug)]
pub struct Content {
    /// The scene; its `camera` is not content (always the default here).
    pub scene: Scene,
    /// The blend mask (shared with the renderer and the mask view).
    pub mask: Arc<BlendMask>,
    /// Tile diffs of every stroke and whole-mask edit, within a memory budget.
    pub mask_history: MaskHistory,
}

/// One step of the history.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// A change of the scene's content (any field but the camera).
    Edit {
        /// The content before.
        before: Box<Scene>,
        /// The content after.
        after: Box<Scene>,
    },
    /// A mask edit: a stroke's tile diffs or a whole-mask replacement, kept
    /// in the mask history as the step from `from` to `to`.
    Mask {
        /// The mask history's step before the edit.
        from: u64,
        /// Its step after.
        to: u64,
    },
}

/// Undoing or redoing a mask edit whose tiles the history's memory budget
/// has dropped: the scene part still moved, the mask stayed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
#[error("older mask edits were dropped from the undo history (its 64 MB budget)")]
pub struct HistoryLost;

impl Command {
    /// Makes the change.
    pub fn apply(&self, content: &mut Content) -> Result<(), HistoryLost> {
        self.go(content, true)
    }

    /// Takes the change back.
    pub fn undo(&self, content: &mut Content) -> Result<(), HistoryLost> {
        self.go(content, false)
    }

    fn go(&self, content: &mut Content, forward: bool) -> Result<(), HistoryLost> {
        match self {
            Command::Edit { before, after } => {
                content.scene = if forward { (**after).clone() } else { (**before).clone() };
                Ok(())
            }
            Command::Mask { from, to } => {
                let target = if forward { *to } else { *from };
                let mask = Arc::make_mut(&mut content.mask);
                if content.mask_history.seek(mask, target) { Ok(()) } else { Err(HistoryLost) }
            }
        }
    }
}
