//! Every command the editor's keys and menus run, declared once: its label,
//! its shortcuts and where it is listed. The menus take their labels and
//! shortcut texts from here, Help → Keyboard shortcuts lists the table, and
//! [`pressed`] turns the frame's key presses into actions — never while a
//! text field has the keyboard, so typing `0.1` into a field never moves
//! the camera and Ctrl+Z there is the field's own undo.

use eframe::egui::{self, Key, KeyboardShortcut, Modifiers};

/// A command the user can give by key or menu.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// File → New.
    New,
    /// File → Open….
    Open,
    /// File → Save.
    Save,
    /// File → Save As….
    SaveAs,
    /// Edit → Undo.
    Undo,
    /// Edit → Redo.
    Redo,
    /// Frame the whole shape from the current direction.
    FrameShape,
    /// The standard front view.
    FrontView,
    /// The standard side view.
    SideView,
    /// The standard top view.
    TopView,
    /// Switch between the Orbit and Paint tools.
    ToggleTool,
    /// Brush radius ÷ 1.25.
    BrushSmaller,
    /// Brush radius × 1.25.
    BrushLarger,
}

/// One row of the table: what an action is called and the keys that run it.
pub struct ActionSpec {
    /// The action.
    pub action: Action,
    /// Its name in menus and in Help → Keyboard shortcuts.
    pub label: &'static str,
    /// The keys that run it; the first is the one menus show.
    pub keys: &'static [KeyboardShortcut],
}

const CTRL: Modifiers = Modifiers::COMMAND;
const CTRL_SHIFT: Modifiers = Modifiers { shift: true, ..Modifiers::COMMAND };
const PLAIN: Modifiers = Modifiers::NONE;

const fn key(modifiers: Modifiers, key: Key) -> KeyboardShortcut {
    KeyboardShortcut::new(modifiers, key)
}

/// Every action, the ones with more modifiers before the ones they extend
/// (Ctrl+Shift+S before Ctrl+S), so a press runs exactly one.
pub const ACTIONS: &[ActionSpec] = &[
    ActionSpec { action: Action::New, label: "New", keys: &[key(CTRL, Key::N)] },
    ActionSpec { action: Action::Open, label: "Open…", keys: &[key(CTRL, Key::O)] },
    ActionSpec { action: Action::SaveAs, label: "Save As…", keys: &[key(CTRL_SHIFT, Key::S)] },
    ActionSpec { action: Action::Save, label: "Save", keys: &[key(CTRL, Key::S)] },
    ActionSpec { action: Action::Redo, label: "Redo", keys: &[key(CTRL_SHIFT, Key::Z), key(CTRL, Key::Y)] },
    ActionSpec { action: Action::Undo, label: "Undo", keys: &[key(CTRL, Key::Z)] },
    ActionSpec { action: Action::FrameShape, label: "Frame the shape", keys: &[key(PLAIN, Key::F)] },
    ActionSpec { action: Action::FrontView, label: "Front view", keys: &[key(PLAIN, Key::Num1)] },
    ActionSpec { action: Action::SideView, label: "Side view", keys: &[key(PLAIN, Key::Num3)] },
    ActionSpec { action: Action::TopView, label: "Top view", keys: &[key(PLAIN, Key::Num7)] },
    ActionSpec { action: Action::ToggleTool, label: "Orbit / Paint tool", keys: &[key(PLAIN, Key::P)] },
    ActionSpec { action: Action::BrushSmaller, label: "Brush radius ÷ 1.25", keys: &[key(PLAIN, Key::OpenBracket)] },
    ActionSpec { action: Action::BrushLarger, label: "Brush radius × 1.25", keys: &[key(PLAIN, Key::CloseBracket)] },
];

/// The mouse gestures Help → Keyboard shortcuts lists after the keys (they
/// are the viewport's and the widgets' own, not actions).
pub const GESTURES: &[(&str, &str)] = &[
    ("Left drag", "Orbit (Orbit tool) or paint (Paint tool)"),
    ("Right drag", "Orbit while the Paint tool is on"),
    ("Middle drag, Shift+drag", "Pan"),
    ("Scroll", "Zoom"),
    ("Double-click", "Reset the view (default direction, framed)"),
    ("Shift+drag a slider", "Shininess: ten times finer"),
    ("Right-click a field", "Reset it to its default"),
    ("Click a colour swatch", "Picker, hex entry and reset"),
    ("Enter / Esc", "Confirm / cancel a dialog"),
];

impl Action {
    /// This action's row of [`ACTIONS`].
    pub fn spec(self) -> &'static ActionSpec {
        ACTIONS.iter().find(|spec| spec.action == self).unwrap_or(&ACTIONS[0])
    }

    /// Its label.
    pub fn label(self) -> &'static str {
        self.spec().label
    }

    /// Its keys as the platform writes them ("Ctrl+Shift+Z or Ctrl+Y").
    pub fn keys_text(self, ctx: &egui::Context) -> String {
        let keys: Vec<String> = self.spec().keys.iter().map(|k| ctx.format_shortcut(k)).collect();
        keys.join(" or ")
    }

    /// Its menu entry: the label with its first key right-aligned; true when clicked.
    pub fn menu_button(self, ui: &mut egui::Ui, enabled: bool) -> bool {
        let keys = self.spec().keys.first().map(|k| ui.ctx().format_shortcut(k)).unwrap_or_default();
        ui.add_enabled(enabled, egui::Button::new(self.label()).shortcut_text(keys)).clicked()
    }
}

/// The actions the frame's key presses ask for, in the order pressed, each
/// press once (key repeats too); the presses are taken out of the input.
/// None while a widget has the keyboard (a text field being typed into).
/// Call it at the start of the frame, before any panel, so a field that
/// loses the keyboard during the frame still had it for that frame's keys.
pub fn pressed(ctx: &egui::Context) -> Vec<Action> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    ctx.input_mut(|input| {
        let mut actions = Vec::new();
        input.events.retain(|event| {
            let egui::Event::Key { key, pressed: true, modifiers, .. } = event else { return true };
            match action_for(*key, *modifiers) {
                Some(action) => {
                    actions.push(action);
                    false
                }
                None => true,
            }
        });
        actions
    })
}

/// The action `key` with `modifiers` runs: a plain key only without any
/// modifier (Shift+F is not F), a Ctrl combination with exactly its own.
fn action_for(key: Key, modifiers: Modifiers) -> Option<Action> {
    ACTIONS.iter().find_map(|spec| {
        let hit = spec.keys.iter().any(|k| {
            k.logical_key == key
                && if k.modifiers.is_none() { modifiers.is_none() } else { modifiers.matches_exact(k.modifiers) }
        });
        hit.then_some(spec.action)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every action has its own row (the match fails to compile when a new
    /// action is added here but not listed, so `spec` never falls back).
    #[test]
    fn every_action_has_a_row_of_its_own() {
        use Action::*;
        let all = [
            New,
            Open,
            Save,
            SaveAs,
            Undo,
            Redo,
            FrameShape,
            FrontView,
            SideView,
            TopView,
            ToggleTool,
            BrushSmaller,
            BrushLarger,
        ];
        for action in all {
            match action {
                New | Open | Save | SaveAs | Undo | Redo | FrameShape | FrontView | SideView | TopView | ToggleTool
                | BrushSmaller | BrushLarger => assert_eq!(action.spec().action, action),
            }
        }
        assert_eq!(ACTIONS.len(), all.len(), "one row per action");
    }

    #[test]
    fn each_key_runs_one_action_and_redo_has_both_desktop_keys() {
        let ctrl_shift = Modifiers { shift: true, ..Modifiers::COMMAND };
        assert_eq!(action_for(Key::Z, Modifiers::COMMAND), Some(Action::Undo));
        assert_eq!(action_for(Key::Z, ctrl_shift), Some(Action::Redo));
        assert_eq!(action_for(Key::Y, Modifiers::COMMAND), Some(Action::Redo));
        assert_eq!(action_for(Key::S, ctrl_shift), Some(Action::SaveAs));
        assert_eq!(action_for(Key::S, Modifiers::COMMAND), Some(Action::Save));
        assert_eq!(action_for(Key::F, Modifiers::NONE), Some(Action::FrameShape));
        assert_eq!(action_for(Key::F, Modifiers::SHIFT), None, "Shift+F is not F");
        assert_eq!(action_for(Key::Num1, Modifiers::COMMAND), None);
        let mut seen = Vec::new();
        for spec in ACTIONS {
            for k in spec.keys {
                assert!(!seen.contains(k), "{k:?} is listed twice");
                seen.push(*k);
            }
        }
    }
}
