//! The open document: which file it is, whether it has unsaved changes, the
//! recent-files list, and what the editor remembers between sessions.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::mask::BlendMask;
use crate::scene::{Camera, Scene};

/// How many recent files the File menu keeps.
pub const MAX_RECENT: usize = 8;

/// The part of a scene that counts as an edit: everything but the camera
/// (orbiting is viewing, not editing; the camera is still saved).
pub fn edit_state(scene: &Scene) -> Scene {
    Scene { camera: Camera::default(), ..scene.clone() }
}

/// The file behind the editor's scene and what was last written to (or read from) it.
#[derive(Default)]
pub struct Document {
    path: Option<PathBuf>,
    saved_scene: Option<Scene>,
    saved_mask_revision: u64,
    saved_mask_step: u64,
}

impl Document {
    /// A document whose current content counts as saved (at `path`, if any);
    /// `mask_step` is the mask history's current step.
    pub fn clean(path: Option<PathBuf>, scene: &Scene, mask: &BlendMask, mask_step: u64) -> Self {
        Self {
            path,
            saved_scene: Some(edit_state(scene)),
            saved_mask_revision: mask.revision(),
            saved_mask_step: mask_step,
        }
    }

    /// The file, None for an untitled document.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// True when the scene or the mask differ from what was last saved or
    /// loaded. The mask counts as unchanged at the saved revision, or when
    /// undo brought its history back to the saved step.
    pub fn is_dirty(&self, scene: &Scene, mask: &BlendMask, mask_step: u64) -> bool {
        let mask_changed = self.saved_mask_revision != mask.revision() && self.saved_mask_step != mask_step;
        mask_changed || self.saved_scene.as_ref() != Some(&edit_state(scene))
    }

    /// The window title: file name (or "untitled"), `*` when dirty.
    pub fn title(&self, dirty: bool) -> String {
        let name = self.path.as_ref().and_then(|p| p.file_name()).map(|n| n.to_string_lossy().into_owned());
        let star = if dirty { "*" } else { "" };
        format!("{}{star} — phongmix", name.as_deref().unwrap_or("untitled"))
    }
}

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
    /// Whether the renderer statistics window was shown.
    pub show_debug: bool,
    /// Which tab the right panel showed.
    pub right_tab: RightTab,
    /// Whether the accuracy window was shown.
    pub show_accuracy: bool,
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
            show_debug: false,
            right_tab: RightTab::Presets,
            show_accuracy: false,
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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dirty_tracks_edits_but_not_the_camera() {
        let mut scene = Scene::default();
        let mask = BlendMask::filled(2, 2, 0.0);
        let doc = Document::clean(Some("a/b.ron".into()), &scene, &mask, 0);
        assert!(!doc.is_dirty(&scene, &mask, 0));
        assert_eq!(doc.title(false), "b.ron — phongmix");
        scene.camera.yaw_deg += 10.0;
        assert!(!doc.is_dirty(&scene, &mask, 0), "orbiting is not an edit");
        scene.materials[0].shininess = 3.0;
        assert!(doc.is_dirty(&scene, &mask, 0));
        assert_eq!(doc.title(true), "b.ron* — phongmix");
        let mut painted = mask.clone();
        painted.values_mut()[0] = 1.0;
        assert!(doc.is_dirty(&Scene::default(), &painted, 7), "a mask edit is an edit");
        assert!(!doc.is_dirty(&Scene::default(), &painted, 0), "undone back to the saved step");
    }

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
