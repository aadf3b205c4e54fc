//! The document follows its file: when the window gains focus, the open
//! preset is looked at again. Renamed (the same file under another name in
//! its folder): the title follows. Deleted or moved away: the document
//! becomes untitled and unsaved and says so, so Save never silently writes
//! the old name again. Changed by another program: the user is asked
//! whether to reload it or keep their own.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use eframe::egui;

use crate::fsio::shown;
use crate::ui::files::FileDesk;

/// What identifies the file the document was read from or saved to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(in crate::ui) struct FileStamp {
    path: PathBuf,
    len: u64,
    modified: Option<SystemTime>,
    /// Device and inode, where the platform has them.
    id: Option<(u64, u64)>,
}

#[cfg(unix)]
fn id_of(meta: &std::fs::Metadata) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    Some((meta.dev(), meta.ino()))
}

#[cfg(not(unix))]
fn id_of(_: &std::fs::Metadata) -> Option<(u64, u64)> {
    None
}

impl FileStamp {
    /// The stamp of `path` now (None when it cannot be read).
    pub(in crate::ui) fn of(path: &Path) -> Option<Self> {
        let meta = std::fs::metadata(path).ok()?;
        Some(Self { path: path.to_owned(), len: meta.len(), modified: meta.modified().ok(), id: id_of(&meta) })
    }

    /// The same file (by device and inode) under another name in its folder.
    fn renamed(&self) -> Option<PathBuf> {
        let id = self.id?;
        let folder = self.path.parent()?;
        std::fs::read_dir(folder).ok()?.flatten().map(|e| e.path()).find(|p| {
            p.extension().is_some_and(|e| e == crate::preset::EXTENSION)
                && std::fs::metadata(p).ok().and_then(|m| id_of(&m)) == Some(id)
        })
    }
}

/// What became of the document's file since its stamp was taken.
#[derive(Debug, PartialEq)]
enum FileNews {
    Same,
    Renamed(PathBuf),
    Gone,
    Changed,
}

fn news(stamp: &FileStamp) -> FileNews {
    match FileStamp::of(&stamp.path) {
        Some(now) if now == *stamp => FileNews::Same,
        Some(_) => FileNews::Changed,
        None => stamp.renamed().map_or(FileNews::Gone, FileNews::Renamed),
    }
}

impl FileDesk<'_> {
    /// Takes the stamp of the document's file (after opening or saving it).
    pub(in crate::ui) fn stamp_file(&mut self) {
        self.flow.stamp = self.work.document.path().and_then(FileStamp::of);
    }

    /// Looks at the document's file again (on focus) and follows what became of it.
    pub(in crate::ui) fn check_file(&mut self) {
        let Some(stamp) = self.flow.stamp.clone() else { return };
        if self.work.document.path() != Some(stamp.path.as_path()) {
            self.stamp_file();
            return;
        }
        let name = |p: &Path| p.file_name().map_or_else(|| shown(p), |n| n.to_string_lossy().into_owned());
        match news(&stamp) {
            FileNews::Same => {}
            FileNews::Renamed(to) => {
                self.session.recent.retain(|p| *p != stamp.path);
                self.session.remember(&to);
                self.work.document.moved_to(&to);
                self.say.notify(self.work.now, format!("{} was renamed to {}", name(&stamp.path), name(&to)));
                self.stamp_file();
            }
            FileNews::Gone => {
                self.work.document.lose_file();
                self.flow.stamp = None;
                self.session.recent.retain(|p| *p != stamp.path);
                self.say.warn(format!(
                    "{} was deleted or moved away: the document is unsaved now (Save asks where)",
                    shown(&stamp.path)
                ));
            }
            FileNews::Changed => self.flow.changed_on_disk = Some(stamp.path),
        }
    }

    /// The question while the document's file was changed by another program.
    pub(in crate::ui) fn changed_on_disk_modal(&mut self, ctx: &egui::Context) {
        let Some(path) = self.flow.changed_on_disk.clone() else { return };
        let mut answer = None;
        egui::Modal::new(egui::Id::unique("changed on disk")).show(ctx, |ui| {
            ui.heading("Changed on disk");
            ui.label(format!("{} was changed by another program since it was opened or saved here.", shown(&path)));
            ui.horizontal(|ui| {
                if ui.button("Reload it").on_hover_text("Open the file as it is now (changes here are lost)").clicked()
                {
                    answer = Some(true);
                }
                if ui.button("Keep mine").on_hover_text("Keep this document; Save overwrites the file").clicked() {
                    answer = Some(false);
                }
            });
        });
        match answer {
            Some(true) => {
                self.flow.changed_on_disk = None;
                self.open_path(&path);
            }
            Some(false) => {
                self.flow.changed_on_disk = None;
                self.work.document.mark_unsaved();
                self.stamp_file();
            }
            None => {}
        }
    }
}
