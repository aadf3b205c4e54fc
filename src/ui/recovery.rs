//! The recovery room: autosave of unsaved work into this editor's own
//! recovery folder ([`crate::preset::recovery`]), and the copies left by
//! editors that no longer run, offered back on start.
//!
//! While the document has unsaved changes, a copy is written once the
//! pointer and keys have been idle for [`IDLE_SECONDS`], and at the latest
//! [`BOUND_SECONDS`] after the first change not yet copied. The copy is taken
//! from a snapshot (the scene's clone and the copy-on-write images: no
//! pixel is copied on the UI thread) and written on a worker. Save and a
//! clean quit remove it.

use std::path::PathBuf;
use std::sync::mpsc::{Receiver, TryRecvError};

use eframe::egui;

use crate::mask::TexturesRevision;
use crate::preset::recovery::{Orphan, RecoveryFolder, Snapshot};
use crate::scene::Scene;
use crate::ui::files::browser::{PresetRef, Thumbnails};
use crate::ui::messages::Messages;
use crate::ui::work::Work;

/// Idle time (pointer and keys) after an unsaved change before it is copied.
pub const IDLE_SECONDS: f64 = 2.0;
/// Longest time an unsaved change goes uncopied, however busy the user is.
pub const BOUND_SECONDS: f64 = 30.0;
/// Environment variable: `off` keeps no recovery copies; `IDLE,BOUND`
/// (seconds, e.g. `0.5,10`) sets the idle time and the bound.
pub const AUTOSAVE_VAR: &str = "PHONGMIX_AUTOSAVE";
/// Environment variable naming the recovery folder (default: `recovery/` in
/// the platform's data folder, `~/.local/share/phongmix/recovery` on Linux).
pub const RECOVERY_DIR_VAR: &str = "PHONGMIX_RECOVERY_DIR";

/// What a copy holds: the document's content and its images' revision.
struct Copied {
    content: Scene,
    textures: TexturesRevision,
    path: Option<PathBuf>,
}

impl Copied {
    fn of(work: &Work) -> Self {
        let document = &work.document;
        Self {
            content: document.scene().clone(),
            textures: document.textures().revision(),
            path: document.path().map(ToOwned::to_owned),
        }
    }

    /// True when the copy holds what `work`'s document holds now (compared
    /// in place: this runs every frame the document is dirty).
    fn holds(&self, work: &Work) -> bool {
        let document = &work.document;
        self.textures == document.textures().revision()
            && self.path.as_deref() == document.path()
            && self.content == *document.scene()
    }
}

/// A copy being written: the folder comes back with the result.
struct Job {
    answer: Receiver<(RecoveryFolder, Result<(), String>)>,
    copied: Copied,
}

/// What the user chose for an offered copy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RecoveryChoice {
    /// Open it as an unsaved document.
    Restore(usize),
    /// Open it and ask where to save it.
    SaveAs(usize),
    /// Remove it.
    Discard(usize),
}

/// The recovery room's state.
pub(in crate::ui) struct Recovery {
    root: PathBuf,
    /// This editor's folder (None while a copy is being written, or when it could not be made).
    folder: Option<RecoveryFolder>,
    job: Option<Job>,
    /// What the current copy holds (None: there is none).
    copied: Option<Copied>,
    /// When the first change not yet copied was noticed.
    dirty_since: Option<f64>,
    /// When the pointer or a key last did something.
    last_activity: f64,
    /// False: no copies are kept (the setting, or the folder could not be made).
    pub(in crate::ui) enabled: bool,
    /// A failure was reported (once per run of failures).
    failing: bool,
    /// Copies left by editors that no longer run, offered until answered.
    pub(in crate::ui) offered: Vec<Orphan>,
    /// Restored copies, kept until this editor's own copy (or a save) holds their work.
    restored: Vec<Orphan>,
    /// Idle time and bound (seconds); tests shorten them.
    pub(in crate::ui) timing: (f64, f64),
}

impl Recovery {
    /// The recovery room on `root`: claims this editor's folder and finds
    /// the copies left behind (unless autosave is off by `enabled`).
    pub(in crate::ui) fn new(root: PathBuf, enabled: bool) -> (Self, Option<String>) {
        let offered = if enabled { crate::preset::recovery::orphans(&root) } else { Vec::new() };
        let (folder, problem) = match enabled.then(|| RecoveryFolder::claim(&root)) {
            Some(Ok(folder)) => (Some(folder), None),
            Some(Err(e)) => (None, Some(format!("{e}: unsaved work is not copied for recovery this session"))),
            None => (None, None),
        };
        let recovery = Self {
            enabled: folder.is_some(),
            root,
            folder,
            job: None,
            copied: None,
            dirty_since: None,
            last_activity: 0.0,
            failing: false,
            offered,
            restored: Vec::new(),
            timing: timing_from_environment().unwrap_or((IDLE_SECONDS, BOUND_SECONDS)),
        };
        (recovery, problem)
    }

    /// A recovery room that keeps no copies and offers none.
    pub(in crate::ui) fn disabled() -> Self {
        Self::new(PathBuf::new(), false).0
    }

    /// The recovery folder's root.
    pub(in crate::ui) fn root(&self) -> &std::path::Path {
        &self.root
    }

    /// This editor's own folder, while it has one and no copy is being written.
    pub(in crate::ui) fn folder(&self) -> Option<&RecoveryFolder> {
        self.folder.as_ref()
    }

    /// True while a copy is being written.
    pub(in crate::ui) fn writing(&self) -> bool {
        self.job.is_some()
    }

    /// Once a frame, after the frame's edits reached the document: collects
    /// a finished copy, and starts the next one when it is due.
    pub(in crate::ui) fn tick(&mut self, ctx: &egui::Context, work: &Work, say: &mut Messages) {
        let active = ctx.input(|i| !i.events.is_empty() || i.pointer.is_moving() || i.pointer.any_down());
        if active {
            self.last_activity = work.now;
        }
        self.collect(say);
        let Some(folder) = &mut self.folder else { return };
        if !self.enabled || !work.is_dirty() {
            if self.copied.take().is_some() {
                folder.clear();
            }
            self.dirty_since = None;
            self.restored.drain(..).for_each(Orphan::discard);
            return;
        }
        if self.copied.as_ref().is_some_and(|copy| copy.holds(work)) {
            self.dirty_since = None;
            return;
        }
        let since = *self.dirty_since.get_or_insert(work.now);
        let (idle, bound) = self.timing;
        let quiet = work.now - self.last_activity;
        if work.stroke.is_none() && (quiet >= idle || work.now - since >= bound) {
            self.start(ctx, work, Copied::of(work));
        } else {
            let wait = (idle - quiet).min(bound - (work.now - since)).max(0.01);
            ctx.request_repaint_after(std::time::Duration::from_secs_f64(wait));
        }
    }

    /// Writes a copy of `work` on a worker.
    fn start(&mut self, ctx: &egui::Context, work: &Work, copied: Copied) {
        let Some(mut folder) = self.folder.take() else { return };
        let document = &work.document;
        let snapshot = Snapshot::new(
            document.compose(work.scene.camera),
            document.textures().clone(),
            document.path().map(ToOwned::to_owned),
            document.name().unwrap_or_else(|| "untitled".to_owned()),
        );
        let (tx, rx) = std::sync::mpsc::channel();
        let ctx = ctx.clone();
        std::thread::spawn(move || {
            lowest_priority();
            // The pixels are copied here, not on the UI thread, and the
            // document's planes let go at once: a stroke meanwhile copies nothing.
            let snapshot = snapshot.detached();
            let result = folder.write(&snapshot).map_err(|e| e.to_string());
            let _ = tx.send((folder, result));
            ctx.request_repaint();
        });
        self.job = Some(Job { answer: rx, copied });
        self.dirty_since = None;
    }

    fn collect(&mut self, say: &mut Messages) {
        let Some(job) = &self.job else { return };
        let (folder, result) = match job.answer.try_recv() {
            Ok(answer) => answer,
            Err(TryRecvError::Empty) => return,
            Err(TryRecvError::Disconnected) => {
                self.job = None;
                self.enabled = false;
                say.error("the recovery copy's writer stopped; unsaved work is not copied any more this session");
                return;
            }
        };
        let Some(job) = self.job.take() else { return };
        self.folder = Some(folder);
        match result {
            Ok(()) => {
                self.copied = Some(job.copied);
                self.restored.drain(..).for_each(Orphan::discard);
                if std::mem::take(&mut self.failing) {
                    say.warn("Recovery copies are written again.".to_owned());
                }
            }
            Err(e) if !self.failing => {
                self.failing = true;
                say.error(format!("{e}; the session goes on, and the copy is tried again after the next change"));
            }
            Err(_) => {}
        }
    }

    /// Keeps `orphan` (restored: its work is now the document) until this
    /// editor's own copy, or a save, holds that work.
    pub(in crate::ui) fn keep_until_copied(&mut self, orphan: Orphan) {
        self.copied = None;
        self.restored.push(orphan);
    }

    /// A clean quit: nothing is left to recover (a copy being written is waited for).
    pub(in crate::ui) fn quit(&mut self) {
        if let Some(job) = self.job.take()
            && let Ok((folder, _)) = job.answer.recv()
        {
            self.folder = Some(folder);
        }
        if let Some(folder) = self.folder.take() {
            folder.remove();
        }
        self.restored.drain(..).for_each(Orphan::discard);
    }

    /// The "Recover unsaved work" window while copies are offered; returns the user's choice.
    pub(in crate::ui) fn window(&mut self, ctx: &egui::Context, thumbnails: &mut Thumbnails) -> Option<RecoveryChoice> {
        if self.offered.is_empty() {
            return None;
        }
        let mut choice = None;
        egui::Window::new("Recover unsaved work").collapsible(false).default_width(420.0).show(ctx, |ui| {
            ui.label("phongmix stopped before these documents were saved. Their last recovery copies:");
            ui.separator();
            for (k, orphan) in self.offered.iter().enumerate() {
                ui.horizontal(|ui| {
                    match (
                        orphan.meta.as_ref().map_err(ToString::to_string),
                        orphan.document_path().map_err(|e| e.to_string()),
                    ) {
                        (Ok(meta), Ok(document)) => {
                            thumbnails.thumbnail(ui, &PresetRef::File(document.to_owned()));
                            ui.vertical(|ui| {
                                ui.strong(&meta.title);
                                let file = meta.document.as_deref().map_or("untitled".to_owned(), crate::fsio::shown);
                                ui.label(format!("{file} · copied {}", age(meta.saved_unix_ms)));
                                ui.horizontal(|ui| {
                                    if ui.button("Restore").on_hover_text("Open it as an unsaved document").clicked() {
                                        choice = Some(RecoveryChoice::Restore(k));
                                    }
                                    if ui.button("Save as…").clicked() {
                                        choice = Some(RecoveryChoice::SaveAs(k));
                                    }
                                    if ui.button("Discard").clicked() {
                                        choice = Some(RecoveryChoice::Discard(k));
                                    }
                                });
                            });
                        }
                        (Err(e), _) | (_, Err(e)) => {
                            ui.vertical(|ui| {
                                ui.colored_label(ui.visuals().error_fg_color, format!("A broken copy: {e}"));
                                if ui.button("Discard").clicked() {
                                    choice = Some(RecoveryChoice::Discard(k));
                                }
                            });
                        }
                    }
                });
                ui.separator();
            }
        });
        choice
    }
}

/// Puts the calling thread last in the scheduler's queue (nice 19 on
/// Linux): a copy waits for the frames the user sees, never the other way.
fn lowest_priority() {
    // On Linux a thread id names the thread alone; failing leaves the priority as it was.
    #[cfg(target_os = "linux")]
    let _ = rustix::process::setpriority_process(Some(rustix::thread::gettid()), 19);
}

/// "12 s ago", "5 min ago", "3 h ago", "2 days ago" for a Unix time in ms.
fn age(unix_ms: u64) -> String {
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_millis() as u64);
    let s = now.saturating_sub(unix_ms) / 1000;
    match s {
        0..60 => format!("{s} s ago"),
        60..3600 => format!("{} min ago", s / 60),
        3600..86_400 => format!("{} h ago", s / 3600),
        _ => format!("{} days ago", s / 86_400),
    }
}

/// The recovery folder's default root: [`RECOVERY_DIR_VAR`], else `recovery/` in the data folder.
pub(in crate::ui) fn default_root() -> PathBuf {
    if let Some(dir) = std::env::var_os(RECOVERY_DIR_VAR).filter(|d| !d.is_empty()) {
        return PathBuf::from(dir);
    }
    eframe::storage_dir("phongmix").map_or_else(|| PathBuf::from("phongmix-recovery"), |d| d.join("recovery"))
}

/// The idle time and bound [`AUTOSAVE_VAR`] sets (`IDLE,BOUND` in seconds), if it does.
fn timing_from_environment() -> Option<(f64, f64)> {
    let value = std::env::var(AUTOSAVE_VAR).ok()?;
    let (idle, bound) = value.split_once(',')?;
    let seconds = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite() && *v >= 0.0);
    Some((seconds(idle)?, seconds(bound)?))
}

/// False when [`AUTOSAVE_VAR`] is `off`.
pub(in crate::ui) fn enabled_by_environment() -> bool {
    std::env::var_os(AUTOSAVE_VAR).is_none_or(|v| v != "off")
}
