//! The eframe editor: panels that edit the scene live around a wgpu viewport.
//! The only egui code in phongmix.
//!
//! The editor is in rooms, each a state of its own that the panels and
//! windows take only what they need of: the document room (`work`: the
//! working copy, the document, the stroke in progress, the mesh), the view
//! room (`screen`: the adapter, the viewport's and the frame cache's GPU
//! side, Auto's plan, the layout), the files room (`files`), the painting
//! room (`painting`), the windows (`windows`), the messages
//! (`messages`) and the [`Session`], and the recovery copies (`recovery`). `EditorApp` is implemented in three
//! files only: here (the rooms and how they are lent out), `frame` (one
//! frame: the panels, the menus, the actions) and `api` (what tests and
//! scripts call).
//!
//! `docs/ARCHITECTURE.md` §2 follows one edit from a widget to the screen.

mod actions;
mod api;
mod chrome;
mod files;
mod frame;
mod frame_cache;
mod messages;
mod painting;
mod panels;
mod recovery;
mod screen;
mod session;
mod start;
mod viewport;
mod widgets;
mod windows;
mod work;

pub use files::browser::{BrowserAction, PresetRef, THUMBNAIL_SIZE};
pub use files::dialogs::{DialogSource, NativeDialogFn};
pub use files::{Banner, DialogKind, Pending};
pub use frame_cache::FrameCacheStats;
pub use painting::{PaintTarget, PaintTool, StrokeEvent};
pub use recovery::{AUTOSAVE_VAR, BOUND_SECONDS, IDLE_SECONDS, RECOVERY_DIR_VAR, RecoveryChoice};
pub use session::Session;
pub use start::{StartError, run};
pub use viewport::view_controls::{NavigationResolution, ViewTool};
pub use viewport::{ViewportResources, ViewportStatus};
pub use windows::export::ExportSettings;

use std::path::{Path, PathBuf};

use crate::mask::BlendMask;
use crate::scene::Scene;
use files::{FileDesk, FileFlow};
use messages::Messages;
use painting::Painting;
use recovery::Recovery;
use screen::Screen;
use windows::Windows;
use windows::accuracy_panel::AccuracyDesk;
use work::Work;

/// eframe storage key of the [`Session`].
const SESSION_KEY: &str = "phongmix-session";

/// Environment variable naming a file that receives each frame's CPU time
/// in ms, one per line (for the README's measurements).
pub const FRAME_LOG_VAR: &str = "PHONGMIX_FRAME_LOG";

/// Environment variable: `egui` leaves the panels to egui-wgpu's own
/// pipeline instead of [`crate::gpu::UiPainter`] (for comparisons).
pub const UI_PAINTER_VAR: &str = "PHONGMIX_UI_PAINTER";

/// The editor application: its rooms.
pub struct EditorApp {
    /// The document room: working copy, document, stroke in progress, mesh.
    work: Work,
    /// The view room: adapter, viewport and frame cache, Auto's plan, layout.
    screen: Screen,
    /// The files room: dialogs, reads in flight, presets folder, browser.
    flow: FileFlow,
    /// The painting room: brush, target layer, canvas.
    tool: PaintTool,
    /// The windows beside the view: accuracy, export, shortcuts.
    windows: Windows,
    /// The banner and the status bar's confirmation.
    say: Messages,
    /// What the next start restores.
    session: Session,
    /// Autosave for recovery, and the copies left by editors that stopped.
    recovery: Recovery,
}

/// The user's presets folder: `PHONGMIX_PRESETS_DIR`, else `presets/` in
/// the platform's data folder (`~/.local/share/phongmix/presets` on Linux).
pub fn default_presets_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("PHONGMIX_PRESETS_DIR").filter(|d| !d.is_empty()) {
        return PathBuf::from(dir);
    }
    eframe::storage_dir("phongmix").map_or_else(|| PathBuf::from("phongmix-presets"), |d| d.join("presets"))
}

impl EditorApp {
    /// The editor as the `phongmix` binary starts it: `preset` if given, else
    /// the file open in the last session (restored from eframe storage), else the default scene.
    pub fn new(cc: &eframe::CreationContext<'_>, preset: Option<PathBuf>) -> Self {
        let mut app = Self::with_recovery_root(cc, preset, recovery::default_root());
        app.flow.thumbnails.set_cache(files::thumbnail_cache::ThumbnailCache::user());
        app
    }

    /// [`EditorApp::new`] keeping its recovery copies under `root` (tests: a
    /// temporary folder, never the user's own), and its thumbnails nowhere
    /// until [`EditorApp::set_thumbnail_cache`] names a folder.
    pub fn with_recovery_root(cc: &eframe::CreationContext<'_>, preset: Option<PathBuf>, root: PathBuf) -> Self {
        let session: Session = cc.storage.and_then(|s| eframe::get_value(s, SESSION_KEY)).unwrap_or_default();
        let mut app = Self::with_scene(cc, Scene::default(), BlendMask::default());
        app.session = session;
        let (recovery, problem) = Recovery::new(root, app.session.autosave && recovery::enabled_by_environment());
        app.recovery = recovery;
        if let Some(problem) = problem {
            app.say.error(problem);
        }
        if let Some(why) = files::dialogs::native_unavailable() {
            app.flow.use_built_in_dialogs(&why);
        }
        match preset.or_else(|| app.session.document.clone()) {
            Some(path) if !path.exists() && crate::preset::LIBRARY.iter().any(|p| path == Path::new(p.name)) => {
                app.files().open_built_in_preset(&path.to_string_lossy());
            }
            Some(path) => app.files().start_open(&cc.egui_ctx, &path),
            None => {}
        }
        app
    }

    /// The editor on a given untitled scene and mask, with a fresh session.
    pub fn with_scene(cc: &eframe::CreationContext<'_>, scene: Scene, mask: BlendMask) -> Self {
        Self {
            work: Work::new(scene, mask),
            screen: Screen::new(cc),
            flow: FileFlow::default(),
            tool: PaintTool::default(),
            windows: Windows::default(),
            say: Messages::default(),
            session: Session::default(),
            recovery: Recovery::disabled(),
        }
    }

    /// The painting room, lent with the document it paints on.
    fn painting(&mut self) -> Painting<'_> {
        Painting { tool: &mut self.tool, work: &mut self.work, say: &mut self.say }
    }

    /// The files room, lent with what opening, saving and importing touch.
    fn files(&mut self) -> FileDesk<'_> {
        FileDesk {
            flow: &mut self.flow,
            session: &mut self.session,
            work: &mut self.work,
            tool: &mut self.tool,
            say: &mut self.say,
            export: &mut self.windows.export,
        }
    }

    /// The Accuracy window's panel, lent with the document it measures.
    fn accuracy_desk(&mut self) -> AccuracyDesk<'_> {
        AccuracyDesk {
            accuracy: &mut self.windows.accuracy,
            work: &mut self.work,
            export: &mut self.windows.export.settings,
        }
    }
}
