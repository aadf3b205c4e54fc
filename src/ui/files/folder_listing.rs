//! Listing a folder for the built-in file dialog off the UI thread: a
//! folder of 100 000 files or a slow network mount never stalls the
//! editor. A folder that lists within [`WAIT`] shows at once; a slower one
//! shows its progress until the worker is done. Entries come from the
//! directory's own file types (no `stat` per file but for links).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, TryRecvError};
use std::time::Duration;

use crate::fsio::shown;

/// How long opening a folder waits for its listing before showing progress.
const WAIT: Duration = Duration::from_millis(50);

/// One row of the folder listing.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct Entry {
    /// The file or folder name.
    pub(super) name: String,
    /// Whether it is a folder (or a link to one).
    pub(super) is_dir: bool,
}

/// A folder's listing: its entries (folders first, each sorted, hidden
/// ones left out, files filtered by extension unless `all_files`).
pub(super) type Listed = Result<Vec<Entry>, String>;

/// A listing under way on a worker.
pub(super) struct FolderListing {
    /// The folder being listed.
    pub(super) dir: PathBuf,
    /// Entries read so far (for the progress line).
    seen: Arc<AtomicUsize>,
    result: Receiver<Listed>,
}

impl FolderListing {
    /// Starts listing `dir`; returns the listing at once when it is done
    /// within [`WAIT`], else the listing under way.
    pub(super) fn start(dir: &Path, extensions: &'static [&'static str], all_files: bool) -> Result<Listed, Self> {
        let (tx, rx) = std::sync::mpsc::channel();
        let seen = Arc::new(AtomicUsize::new(0));
        let (owned, counter) = (dir.to_owned(), Arc::clone(&seen));
        std::thread::spawn(move || {
            let _ = tx.send(list_folder(&owned, extensions, all_files, &counter));
        });
        match rx.recv_timeout(WAIT) {
            Ok(listed) => Ok(listed),
            Err(RecvTimeoutError::Disconnected) => Ok(Err(format!("cannot list `{}`", shown(dir)))),
            Err(RecvTimeoutError::Timeout) => Err(Self { dir: dir.to_owned(), seen, result: rx }),
        }
    }

    /// The listing if the worker is done.
    pub(super) fn poll(&self) -> Option<Listed> {
        match self.result.try_recv() {
            Ok(listed) => Some(listed),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(Err(format!("cannot list `{}`", shown(&self.dir)))),
        }
    }

    /// Entries read so far.
    pub(super) fn seen(&self) -> usize {
        self.seen.load(Ordering::Relaxed)
    }
}

fn matches_filter(name: &str, extensions: &[&str]) -> bool {
    let ext = Path::new(name).extension().map(|e| e.to_string_lossy().to_lowercase());
    ext.is_some_and(|ext| extensions.contains(&ext.as_str()))
}

/// The folders and (filtered) files of `dir`, folders first, each sorted;
/// hidden entries left out; `seen` counts the entries read.
fn list_folder(dir: &Path, extensions: &[&str], all_files: bool, seen: &AtomicUsize) -> Listed {
    let read = std::fs::read_dir(dir).map_err(|e| format!("cannot list `{}`: {e}", shown(dir)))?;
    let mut entries: Vec<Entry> = read
        .flatten()
        .filter_map(|e| {
            seen.fetch_add(1, Ordering::Relaxed);
            let name = e.file_name().to_string_lossy().into_owned();
            let is_dir = match e.file_type() {
                Ok(t) if t.is_symlink() => e.path().is_dir(),
                Ok(t) => t.is_dir(),
                Err(_) => false,
            };
            let shown = !name.starts_with('.') && (is_dir || all_files || matches_filter(&name, extensions));
            shown.then_some(Entry { name, is_dir })
        })
        .collect();
    entries.sort_by(|a, b| b.is_dir.cmp(&a.is_dir).then_with(|| a.name.to_lowercase().cmp(&b.name.to_lowercase())));
    Ok(entries)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_large_folder_lists_on_the_worker_folders_first_filtered() {
        let dir = tempfile::tempdir().unwrap();
        for k in 0..3000 {
            std::fs::write(dir.path().join(format!("p{k:04}.ron")), "").unwrap();
        }
        std::fs::write(dir.path().join("note.txt"), "").unwrap();
        std::fs::create_dir(dir.path().join("zfolder")).unwrap();
        let listed = match FolderListing::start(dir.path(), &["ron"], false) {
            Ok(listed) => listed,
            Err(pending) => loop {
                if let Some(listed) = pending.poll() {
                    break listed;
                }
                std::thread::sleep(Duration::from_millis(5));
            },
        };
        let entries = listed.unwrap();
        assert_eq!(entries.len(), 3001, "3000 presets and the folder; the text file is filtered out");
        assert_eq!(entries[0], Entry { name: "zfolder".into(), is_dir: true }, "folders first");
        assert_eq!(entries[1].name, "p0000.ron");
    }
}
