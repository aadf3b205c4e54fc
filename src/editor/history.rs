//! One timeline of commands with a save point.

use super::changes::{changed_fields, same_control};
use super::command::{Command, Content, HistoryLost};
use crate::scene::Scene;

/// Scene edits of the same field closer together than this merge into one
/// step (a drag on a slider is one undo step, not one per frame); a pause
/// this long, or an edit of another field, starts a new step.
pub const MERGE_SECONDS: f64 = 0.3;

/// The commands done (oldest first) and undone (next to redo last), and
/// where the content was last saved.
#[derive(Clone, Debug, Default)]
pub struct History {
    done: Vec<Command>,
    undone: Vec<Command>,
    /// `done.len()` when the content was saved or loaded; None when that
    /// state can no longer be reached.
    saved_at: Option<usize>,
    /// Until when an edit merges into the last one.
    merge_until: Option<f64>,
}

impl History {
    /// An empty history whose current state is the saved one.
    pub fn new() -> Self {
        Self { saved_at: Some(0), ..Self::default() }
    }

    /// True when the content differs from the saved state (by position in
    /// the history: undoing back to the save point is clean again).
    pub fn is_dirty(&self) -> bool {
        self.saved_at != Some(self.done.len())
    }

    /// Makes no state the saved one: whatever the content is, it is unsaved.
    pub fn forget_saved(&mut self) {
        self.saved_at = None;
    }

    /// Makes the current state the saved one.
    pub fn mark_saved(&mut self) {
        self.saved_at = Some(self.done.len());
        self.merge_until = None;
    }

    /// Records a command that was already applied to the content.
    pub fn push(&mut self, command: Command) {
        if self.saved_at.is_some_and(|s| s > self.done.len()) {
            self.saved_at = None;
        }
        self.undone.clear();
        self.done.push(command);
        self.merge_until = None;
    }

    /// Records a scene edit made at time `now` (seconds): merged into the
    /// previous edit while edits of the same fields keep coming, each within
    /// [`MERGE_SECONDS`] of the last.
    pub fn push_edit(&mut self, before: Scene, after: Scene, now: f64) {
        let in_time = self.merge_until.is_some_and(|until| now <= until) && self.undone.is_empty();
        let merging = in_time
            && match self.done.last() {
                Some(Command::Edit { before: first, after: last }) => {
                    same_control(&changed_fields(first, last), &changed_fields(last, &after))
                }
                _ => false,
            };
        match self.done.last_mut() {
            Some(Command::Edit { before: first, after: last }) if merging => {
                if **first == after {
                    self.done.pop(); // the drag came back to where it started
                } else {
                    **last = after;
                }
            }
            _ => self.push(Command::Edit { before: Box::new(before), after: Box::new(after) }),
        }
        self.merge_until = Some(now + MERGE_SECONDS);
    }

    /// Ends merging: the next edit is a step of its own.
    pub fn break_merge(&mut self) {
        self.merge_until = None;
    }

    /// True when there is a step to undo.
    pub fn has_undo(&self) -> bool {
        !self.done.is_empty()
    }

    /// True when there is an undone step to redo.
    pub fn has_redo(&self) -> bool {
        !self.undone.is_empty()
    }

    /// Undoes the last step; false when there is none.
    pub fn undo(&mut self, content: &mut Content) -> Result<bool, HistoryLost> {
        self.step(content, false)
    }

    /// Redoes the last undone step; false when there is none.
    pub fn redo(&mut self, content: &mut Content) -> Result<bool, HistoryLost> {
        self.step(content, true)
    }

    /// Moves one command between the done and undone lists, applying or undoing it.
    fn step(&mut self, content: &mut Content, forward: bool) -> Result<bool, HistoryLost> {
        self.merge_until = None;
        let (from, to) = if forward { (&mut self.undone, &mut self.done) } else { (&mut self.done, &mut self.undone) };
        let Some(command) = from.pop() else { return Ok(false) };
        let result = if forward { command.apply(content) } else { command.undo(content) };
        to.push(command);
        result.map(|()| true)
    }
}
