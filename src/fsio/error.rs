//! Why a file could not be read or written.

use std::io;
use std::path::{Path, PathBuf};

use thiserror::Error;

use super::shown;
use crate::budget::bytes_text;

/// A refused or failed file operation; every message names the file.
#[derive(Debug, Error)]
pub enum FileError {
    /// The path names something other than a regular file.
    #[error("`{}` is {kind}, not a regular file", shown(path))]
    NotRegular {
        /// The path.
        path: PathBuf,
        /// What it is ("a FIFO", "a folder", "a character device", …).
        kind: &'static str,
    },
    /// The file is larger than what this kind of file may be.
    #[error("`{}` is {} ({size} bytes); a {what} may be at most {}", shown(path), bytes_text(*size), bytes_text(*limit))]
    TooLarge {
        /// The path.
        path: PathBuf,
        /// Its size.
        size: u64,
        /// The cap for this kind of file.
        limit: u64,
        /// The kind of file ("preset", "mask image").
        what: String,
    },
    /// The operating system refused or failed the operation.
    #[error("cannot {action} `{}`: {cause}", shown(path))]
    Io {
        /// What was being done ("read", "write", "replace").
        action: &'static str,
        /// The path.
        path: PathBuf,
        /// The operating system's error (not a `source`: the message already says it).
        cause: io::Error,
    },
}

impl FileError {
    /// An I/O failure while doing `action` on `path`.
    pub fn io(action: &'static str, path: &Path, cause: io::Error) -> Self {
        Self::Io { action, path: path.to_owned(), cause }
    }

    /// True when the file does not exist.
    pub fn is_not_found(&self) -> bool {
        matches!(self, Self::Io { cause, .. } if cause.kind() == io::ErrorKind::NotFound)
    }
}

/// A name for the kind of a non-regular file.
pub(super) fn kind_of(file_type: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if file_type.is_dir() {
        "a folder"
    } else if file_type.is_fifo() {
        "a FIFO (named pipe)"
    } else if file_type.is_char_device() {
        "a character device"
    } else if file_type.is_block_device() {
        "a block device"
    } else if file_type.is_socket() {
        "a socket"
    } else if file_type.is_symlink() {
        "a symbolic link"
    } else {
        "not a regular file"
    }
}
