//! Atomic file replacement: write a temporary file in the same folder, fsync
//! it, rename it over the target, fsync the folder. A crash or a failed write
//! leaves the previous file untouched.

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Replaces `path` with `bytes` atomically.
pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_all(&[(path, bytes)]).map_err(|(_, e)| e)
}

/// Replaces several files: every new content is first complete and synced
/// on disk under a temporary name, and only then renamed into place, in
/// order. If any content cannot be written (read-only folder, full disk),
/// no file is touched. The error names the file that failed.
pub fn write_all(files: &[(&Path, &[u8])]) -> Result<(), (PathBuf, io::Error)> {
    let mut staged: Vec<(PathBuf, &Path)> = Vec::with_capacity(files.len());
    let cleanup = |staged: &[(PathBuf, &Path)]| {
        for (tmp, _) in staged {
            let _ = fs::remove_file(tmp);
        }
    };
    for &(path, bytes) in files {
        let tmp = match temporary_name(path) {
            Ok(tmp) => tmp,
            Err(e) => {
                cleanup(&staged);
                return Err((path.to_owned(), e));
            }
        };
        if let Err(e) = write_synced(&tmp, bytes) {
            let _ = fs::remove_file(&tmp);
            cleanup(&staged);
            return Err((path.to_owned(), e));
        }
        staged.push((tmp, path));
    }
    for (i, (tmp, path)) in staged.iter().enumerate() {
        if let Err(e) = fs::rename(tmp, path) {
            cleanup(&staged[i..]);
            return Err((path.to_path_buf(), e));
        }
        // Make the rename itself durable; not every platform can open a folder.
        if let Ok(d) = File::open(folder(path)) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

fn folder(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// `.NAME.tmp-PID` in the same folder, so the rename never crosses file systems.
fn temporary_name(path: &Path) -> io::Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "path has no file name"))?;
    Ok(folder(path).join(format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id())))
}

fn write_synced(tmp: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut file = OpenOptions::new().write(true).create(true).truncate(true).open(tmp)?;
    file.write_all(bytes)?;
    file.sync_all()
}
