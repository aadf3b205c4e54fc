//! What one undo step changes, and how to apply and undo it.

use thiserror::Error;

use crate::mask::{BlendMask, MaskHistory, SceneTextures};
use crate::scene::Scene;

/// The content a document edits: the scene without its camera, the blend
/// mask, the surface's paint layer and the tile history its commands refer to.
#[derive(Clone, Debug)]
pub struct Content {
    /// The scene; its `camera` is not content (always the default here).
    pub scene: Scene,
    /// The pattern mask and the paint layer on the surface (empty: nothing
    /// painted), shared with the renderer, the mask view and workers.
    pub textures: SceneTextures,
    /// Tile diffs of every stroke and whole-layer edit on the mask (plane 0)
    /// and the paint layer (planes 1 and 2), within one memory budget.
    pub mask_history: MaskHistory,
}

/// The history's plane of the pattern mask.
pub const PATTERN_PLANE: usize = 0;
/// The history's planes of the paint layer: value, coverage.
pub const PAINT_PLANES: [usize; 2] = [1, 2];

impl Content {
    /// Every plane the history's steps refer to, in plane order.
    fn planes_mut(&mut self) -> [&mut BlendMask; 3] {
        self.textures.planes_mut()
    }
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
    /// A mask or paint layer edit: a stroke's tile diffs or a whole-layer
    /// replacement, kept in the mask history as the step from `from` to `to`.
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
                let mut history = std::mem::take(&mut content.mask_history);
                let reached = history.seek_planes(&mut content.planes_mut(), target);
                content.mask_history = history;
                if reached { Ok(()) } else { Err(HistoryLost) }
            }
        }
    }
}
