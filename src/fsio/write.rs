//! Durable, all-or-nothing replacement of files.

use std::fs::{self, File, Permissions};
use std::io::{self, Write};
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use super::FileError;
use super::error::kind_of;

/// One step of a write, in the order the [`Writer`] takes them. A hook sees
/// each step before it is taken and may fail it (tests inject full disks and
/// check the durable order this way).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Op {
    /// A temporary file is created exclusively, beside `dest`.
    Create {
        /// The final destination.
        dest: PathBuf,
    },
    /// The content is written into the temporary file of `dest`.
    Write {
        /// The final destination.
        dest: PathBuf,
    },
    /// The temporary file of `dest` is flushed to disk (`fsync`).
    SyncFile {
        /// The final destination.
        dest: PathBuf,
    },
    /// The temporary file is renamed over `dest`.
    Rename {
        /// The final destination.
        dest: PathBuf,
    },
    /// The folder holding the renamed entry is flushed to disk.
    SyncDir {
        /// The folder.
        dir: PathBuf,
    },
    /// A file is removed.
    Remove {
        /// The removed file.
        path: PathBuf,
    },
}

type Hook<'a> = Box<dyn FnMut(&Op) -> io::Result<()> + 'a>;

/// Writes files through the guarded path; see the module docs.
#[derive(Default)]
pub struct Writer<'a> {
    hook: Option<Hook<'a>>,
}

/// A new file's permission bits before the umask (as `open(2)` would give).
const NEW_FILE_MODE: u32 = 0o666;
/// Symbolic links followed before a destination is refused (as Linux's ELOOP).
const MAX_LINKS: usize = 40;

/// The file a write to `path` replaces: `path` itself, or, through any chain
/// of symbolic links, the file they name (so a link stays a link and its
/// target gets the new content, as editors do). Refuses destinations that
/// exist and are not regular files (devices, FIFOs, folders), a folder that
/// does not exist, and link loops. Call it before a long run so a bad
/// destination is reported before the work, not after.
pub fn resolve_destination(path: &Path) -> Result<PathBuf, FileError> {
    let mut current = path.to_owned();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let target = fs::read_link(&current).map_err(|e| FileError::io("write", path, e))?;
                current = folder(&current).join(target);
            }
            Ok(meta) if meta.is_file() => return Ok(current),
            Ok(meta) => return Err(FileError::NotRegular { path: current, kind: kind_of(meta.file_type()) }),
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                let dir = folder(&current);
                return match fs::metadata(dir) {
                    Ok(meta) if meta.is_dir() => Ok(current),
                    Ok(meta) => Err(FileError::NotRegular { path: dir.to_owned(), kind: kind_of(meta.file_type()) }),
                    Err(e) => Err(FileError::io("write into the folder of", &current, e)),
                };
            }
            Err(e) => return Err(FileError::io("write", &current, e)),
        }
    }
    Err(FileError::io("write", path, io::Error::other("too many levels of symbolic links")))
}

/// The folder `path` is in (`.` for a bare file name).
pub(crate) fn folder(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

impl<'a> Writer<'a> {
    /// A writer whose `hook` sees every [`Op`] before it is taken; an error
    /// from the hook fails that step as the operating system would.
    pub fn with_hook(hook: impl FnMut(&Op) -> io::Result<()> + 'a) -> Self {
        Self { hook: Some(Box::new(hook)) }
    }

    fn step(&mut self, op: Op) -> io::Result<()> {
        self.hook.as_mut().map_or(Ok(()), |hook| hook(&op))
    }

    /// Replaces `path` with `bytes` durably; returns the file that was written
    /// (the target when `path` is a symbolic link).
    pub fn write(&mut self, path: &Path, bytes: &[u8]) -> Result<PathBuf, FileError> {
        let mut written = self.write_set(&[(path, bytes)])?;
        Ok(written.remove(0))
    }

    /// Replaces several files: every new content is complete and synced under
    /// a temporary name before any old file is replaced, so a failure while
    /// writing (a full disk, a read-only folder) leaves the whole old set as
    /// it was. Returns the files written, in order.
    pub fn write_set(&mut self, files: &[(&Path, &[u8])]) -> Result<Vec<PathBuf>, FileError> {
        let mut staged = Vec::with_capacity(files.len());
        for &(path, bytes) in files {
            let dest = resolve_destination(path)?;
            let temp = self.stage(&dest, bytes).map_err(|e| FileError::io("write", &dest, e))?;
            staged.push((temp, dest));
        }
        let mut written = Vec::with_capacity(staged.len());
        for (temp, dest) in staged {
            self.commit(temp, &dest).map_err(|e| FileError::io("replace", &dest, e))?;
            written.push(dest);
        }
        Ok(written)
    }

    /// Writes `bytes` into a new exclusive temporary file beside `dest`, with
    /// the mode (and, where allowed, owner) of the file it will replace.
    fn stage(&mut self, dest: &Path, bytes: &[u8]) -> io::Result<NamedTempFile> {
        let old = fs::metadata(dest).ok();
        self.step(Op::Create { dest: dest.to_owned() })?;
        let mode = old.as_ref().map_or(NEW_FILE_MODE, |m| m.permissions().mode() & 0o7777);
        let mut temp = tempfile::Builder::new()
            .prefix(".pmx")
            .suffix(".tmp")
            .rand_bytes(8)
            .permissions(Permissions::from_mode(mode))
            .tempfile_in(folder(dest))?;
        if let Some(old) = &old {
            use std::os::unix::fs::MetadataExt;
            temp.as_file().set_permissions(Permissions::from_mode(mode))?;
            // Keeping the owner needs privileges; without them the writer owns it.
            let _ = std::os::unix::fs::fchown(temp.as_file(), Some(old.uid()), Some(old.gid()));
        }
        self.step(Op::Write { dest: dest.to_owned() })?;
        temp.write_all(bytes)?;
        self.step(Op::SyncFile { dest: dest.to_owned() })?;
        temp.as_file().sync_all()?;
        Ok(temp)
    }

    /// Renames a staged file over `dest`, then makes the rename durable.
    fn commit(&mut self, temp: NamedTempFile, dest: &Path) -> io::Result<()> {
        self.step(Op::Rename { dest: dest.to_owned() })?;
        temp.persist(dest).map_err(|e| e.error)?;
        self.sync_dir(folder(dest))
    }

    fn sync_dir(&mut self, dir: &Path) -> io::Result<()> {
        self.step(Op::SyncDir { dir: dir.to_owned() })?;
        File::open(dir)?.sync_all()
    }

    /// Removes `path` (gone already is fine) and makes the removal durable.
    pub fn remove(&mut self, path: &Path) -> Result<(), FileError> {
        let removed = self.step(Op::Remove { path: path.to_owned() }).and_then(|()| fs::remove_file(path));
        match removed {
            Ok(()) => self.sync_dir(folder(path)).map_err(|e| FileError::io("remove", path, e)),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
            Err(e) => Err(FileError::io("remove", path, e)),
        }
    }
}

/// Removes temporary files a killed writer left in `dir` (named as this
/// writer names them, and older than an hour so a save in progress elsewhere
/// keeps its own). Errors are ignored: this is tidying, not saving.
pub(crate) fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else { return };
    let hour = std::time::Duration::from_secs(3600);
    for entry in entries.flatten() {
        let name = entry.file_name();
        let name = name.to_string_lossy();
        let ours = name.starts_with(".pmx") && name.ends_with(".tmp") && name.len() == ".pmx.tmp".len() + 8;
        let old = entry.metadata().ok().and_then(|m| m.modified().ok()).and_then(|t| t.elapsed().ok());
        if ours && old.is_some_and(|age| age > hour) {
            let _ = fs::remove_file(entry.path());
        }
    }
}
