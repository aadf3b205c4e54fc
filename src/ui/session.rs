//! What the editor remembers between sessions: the open file, the
//! recent-files list and the panels shown.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// How many recent files the File menu keeps.
pub const MAX_RECENT: usize = 8;

/// What the editor restores on the next start (eframe persistence).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Session {
    /// The file that was open.
    pub document: Option<PathBuf>,
    /// Most recent first.
    pub recent: Vec<PathBuf>,
    /// Whether the right panel (Mask and Presets tabs) was shown.
    pub show_browser: bool,
    /// Whether the left panel (materials, texture, light, geometry) was shown.
    pub show_controls: bool,
    /// Whether the renderer statistics window was shown.
    pub show_debug: bool,
    /// Which tab the right panel showed.
    pub right_tab: RightTab,
    /// Whether the accuracy window was shown.
    pub show_accuracy: bool,
    /// Folders files were recently opened from or saved to, most recent first.
    pub recent_folders: Vec<PathBuf>,
    /// What the viewport shows behind the surface.
    pub background: crate::gpu::ViewBackground,
    /// How finely the viewport renders while the camera moves.
    pub navigation: super::NavigationResolution,
    /// Whether unsaved work is copied for recovery after a crash.
    pub autosave: bool,
}

/// The tabs of the right panel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum RightTab {
    /// Mask painting.
    Mask,
    /// The preset browser.
    #[default]
    Presets,
}

impl Default for Session {
    fn default() -> Self {
        Self {
            document: None,
            recent: Vec::new(),
            show_browser: true,
            show_controls: true,
            show_debug: false,
            right_tab: RightTab::Presets,
            show_accuracy: false,
            recent_folders: Vec::new(),
            background: crate::gpu::ViewBackground::Dark,
            navigation: super::NavigationResolution::Auto,
            autosave: true,
        }
    }
}

impl Session {
    /// Moves `path` to the front of the recent list.
    pub fn remember(&mut self, path: &Path) {
        self.recent.retain(|p| p != path);
        self.recent.insert(0, path.to_owned());
        self.recent.truncate(MAX_RECENT);
    }

    /// Moves `dir` to the front of the recent folders.
    pub fn remember_folder(&mut self, dir: &Path) {
        self.recent_folders.retain(|d| d != dir);
        self.recent_folders.insert(0, dir.to_owned());
        self.recent_folders.truncate(MAX_RECENT);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recent_list_is_most_recent_first_without_duplicates() {
        let mut session = Session::default();
        for name in ["a", "b", "a", "c"] {
            session.remember(Path::new(name));
        }
        assert_eq!(session.recent, [PathBuf::from("c"), "a".into(), "b".into()]);
        for i in 0..20 {
            session.remember(Path::new(&format!("f{i}")));
        }
        assert_eq!(session.recent.len(), MAX_RECENT);
    }
}
