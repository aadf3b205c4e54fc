//! Bounded, non-blocking reads of regular files.

use std::fs::{File, OpenOptions};
use std::io::Read;
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;

use super::FileError;
use super::error::kind_of;

/// Largest preset file read, in bytes (a saved preset is about 2 KB).
pub const MAX_PRESET_BYTES: u64 = 4 << 20;

/// Opens the regular file at `path` for reading, with its size.
///
/// The file is opened with `O_NONBLOCK` (a FIFO cannot block the open), then
/// checked with `fstat`: anything but a regular file is refused by name
/// before a byte is read.
pub fn open_regular(path: &Path) -> Result<(File, u64), FileError> {
    let file = OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY)
        .open(path)
        .map_err(|e| FileError::io("read", path, e))?;
    let meta = file.metadata().map_err(|e| FileError::io("read", path, e))?;
    if !meta.is_file() {
        return Err(FileError::NotRegular { path: path.to_owned(), kind: kind_of(meta.file_type()) });
    }
    // A regular file never blocks; clear the flag so reads behave as usual.
    rustix::fs::fcntl_setfl(&file, rustix::fs::OFlags::empty()).map_err(|e| FileError::io("read", path, e.into()))?;
    Ok((file, meta.len()))
}

/// Reads the rest of `file` (opened from `path`), refusing more than
/// `max_bytes` in all: the read is bounded, so a file that grows meanwhile
/// cannot exceed the cap. `what` names the kind of file in the message.
pub fn read_capped(file: impl Read, path: &Path, what: &str, max_bytes: u64) -> Result<Vec<u8>, FileError> {
    let mut bytes = Vec::new();
    read_capped_into(&mut bytes, file, (path, what, max_bytes), &mut || true)?;
    Ok(bytes)
}

/// Bytes read at a time by [`read_capped_into`]: a stop asked between two
/// reads is seen within one's time (a few ms from the page cache).
const READ_CHUNK_BYTES: u64 = 8 << 20;

/// [`read_capped`] appending to `bytes` (which the caller may have
/// reserved fallibly), in chunks, asking `go_on` before each: false when
/// it said stop (what was read so far stays in `bytes`).
pub fn read_capped_into(
    bytes: &mut Vec<u8>,
    mut file: impl Read,
    (path, what, max_bytes): (&Path, &str, u64),
    go_on: &mut dyn FnMut() -> bool,
) -> Result<bool, FileError> {
    let mut capped = (&mut file).take(max_bytes.saturating_add(1));
    let start = bytes.len();
    loop {
        if !go_on() {
            return Ok(false);
        }
        let before = bytes.len();
        (&mut capped).take(READ_CHUNK_BYTES).read_to_end(bytes).map_err(|e| FileError::io("read", path, e))?;
        if bytes.len() == before {
            break;
        }
    }
    let size = (bytes.len() - start) as u64;
    if size > max_bytes {
        return Err(FileError::TooLarge { path: path.to_owned(), size, limit: max_bytes, what: what.to_owned() });
    }
    Ok(true)
}

/// Reads the regular file at `path` ([`open_regular`]), at most `max_bytes`
/// bytes: a larger file is refused before it is read.
pub fn read_regular(path: &Path, what: &str, max_bytes: u64) -> Result<Vec<u8>, FileError> {
    let (file, size) = open_regular(path)?;
    if size > max_bytes {
        return Err(FileError::TooLarge { path: path.to_owned(), size, limit: max_bytes, what: what.to_owned() });
    }
    read_capped(file, path, what, max_bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_and_folders_are_refused_before_reading() {
        for (path, kind) in [("/dev/zero", "character device"), ("/dev/null", "character device"), ("/", "folder")] {
            let err = read_regular(Path::new(path), "preset", MAX_PRESET_BYTES).unwrap_err();
            assert!(err.to_string().contains(kind), "{path}: {err}");
        }
    }

    #[test]
    fn a_file_over_the_cap_is_refused_with_both_numbers() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.ron");
        std::fs::write(&path, vec![b' '; 100]).unwrap();
        let err = read_regular(&path, "preset", 99).unwrap_err().to_string();
        assert!(err.contains("100 bytes") && err.contains("at most 99"), "{err}");
        assert_eq!(read_regular(&path, "preset", 100).unwrap().len(), 100);
    }
}
