//! Why a model could not be imported; every message names the file and, for
//! a malformed file, the element.

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::budget::BudgetError;
use crate::fsio::{FileError, shown};

/// A refused or failed model import.
#[derive(Debug, Error)]
pub enum ModelError {
    /// The file could not be read (missing, not a regular file, too large).
    #[error(transparent)]
    File(#[from] FileError),
    /// The extension names no format phongmix reads.
    #[error("`{}` is not a model phongmix reads: use .obj, .gltf or .glb", shown(path))]
    UnknownFormat {
        /// The path.
        path: PathBuf,
    },
    /// The file's content is wrong; `element` says where.
    #[error("`{}`: {element}: {problem}", shown(path))]
    Malformed {
        /// The model file.
        path: PathBuf,
        /// Where in the file (`line 12`, `meshes[0].primitives[1].indices`, `buffers[0]`).
        element: String,
        /// What is wrong there.
        problem: String,
    },
    /// The model would not fit the memory budget.
    #[error("`{}`: {cause}", shown(path))]
    Budget {
        /// The model file.
        path: PathBuf,
        /// The refused allocation.
        cause: BudgetError,
    },
    /// The user cancelled the import.
    #[error("importing `{}` was cancelled", shown(path))]
    Cancelled {
        /// The model file.
        path: PathBuf,
    },
}

impl ModelError {
    /// A malformed-file error at `element` of `path`.
    pub fn malformed(path: &Path, element: impl Into<String>, problem: impl Into<String>) -> Self {
        Self::Malformed { path: path.to_owned(), element: element.into(), problem: problem.into() }
    }

    /// [`ModelError::Cancelled`] when the import on this thread was asked
    /// to stop ([`crate::cancel::requested`]): a stage's `?` after its work.
    pub fn stop_if_cancelled(path: &Path) -> Result<(), Self> {
        if crate::cancel::requested() { Err(Self::Cancelled { path: path.to_owned() }) } else { Ok(()) }
    }
}
