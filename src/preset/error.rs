//! Why a preset could not be read or written; every message names the file,
//! and where it can, the line:column and the field.

use std::fmt;
use std::path::PathBuf;

use thiserror::Error;

use super::locate::TextPosition;
use crate::fsio::{FileError, shown};
use crate::mask::MaskError;

/// One problem in a preset file, at a field.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LocatedProblem {
    /// Path of the field from the file's top level, e.g. `scene.materials[1].shininess`.
    pub field: String,
    /// Where the field's value is written, when the file spells it out.
    pub position: Option<TextPosition>,
    /// What is wrong.
    pub problem: String,
}

impl fmt::Display for LocatedProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.position {
            Some(p) if self.field.is_empty() => write!(f, "{}:{}: {}", p.line, p.col, self.problem),
            Some(p) => write!(f, "{}:{}: field `{}`: {}", p.line, p.col, self.field, self.problem),
            None if self.field.is_empty() => write!(f, " {}", self.problem),
            None => write!(f, " field `{}`: {}", self.field, self.problem),
        }
    }
}

fn lines(path: &std::path::Path, problems: &[LocatedProblem]) -> String {
    let all: Vec<String> = problems.iter().map(|p| format!("{}:{p}", shown(path))).collect();
    all.join("\n")
}

/// Why loading or saving a preset failed. The editor keeps its scene on any of these.
#[derive(Debug, Error)]
pub enum PresetError {
    /// The file could not be read (missing, not a regular file, too large).
    #[error("preset: {0}")]
    File(FileError),
    /// The file is not UTF-8 text.
    #[error("preset `{}`: not UTF-8 text (invalid byte at offset {offset})", shown(path))]
    NotText {
        /// The file.
        path: PathBuf,
        /// Where the first invalid byte is.
        offset: usize,
    },
    /// The text is not a preset: a RON syntax error, an unknown, missing or
    /// mistyped field. One problem: parsing stops at the first.
    #[error("{}", lines(path, std::slice::from_ref(problem)))]
    Syntax {
        /// The file.
        path: PathBuf,
        /// Where and in which field parsing stopped.
        problem: LocatedProblem,
    },
    /// The file parses, but values are out of range (NaN, negative colors, resolutions).
    #[error("{}", lines(path, problems))]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Every invalid value found.
        problems: Vec<LocatedProblem>,
    },
    /// The file was written by a newer phongmix.
    #[error(
        "preset `{}`: format version {version} is newer than this phongmix supports (up to {supported}); update phongmix to open it",
        shown(path)
    )]
    TooNew {
        /// The file.
        path: PathBuf,
        /// The file's `version`.
        version: u32,
        /// The newest version this build reads.
        supported: u32,
        /// Where the file writes its version.
        position: Option<TextPosition>,
    },
    /// The preset could not be written; the previous preset and its mask are untouched.
    #[error("preset: {0} (the previous preset is unchanged)")]
    Write(FileError),
    /// The scene could not be encoded as RON (a bug, not a user error).
    #[error("preset `{}`: cannot encode the scene: {problem}", shown(path))]
    Encode {
        /// The file.
        path: PathBuf,
        /// The encoder's message.
        problem: String,
    },
    /// The mask next to the preset could not be written; the previous files are untouched.
    #[error("{0} (the previous preset is unchanged)")]
    MaskWrite(MaskError),
    /// Neither a file nor a built-in preset has this name.
    #[error("preset `{}`: no such file, and no built-in preset of that name (built-in: {built_in})", shown(path))]
    NotFound {
        /// What was asked for.
        path: PathBuf,
        /// The built-in presets' names.
        built_in: String,
    },
    /// A new name for a preset (rename) is not usable.
    #[error("preset name `{name}`: {why}")]
    BadName {
        /// The name given.
        name: String,
        /// Why it is refused.
        why: String,
    },
    /// A built-in preset's mask could not be decoded (a broken build).
    #[error("{0}")]
    Mask(MaskError),
}

impl PresetError {
    /// Every located problem this error carries (at least one: an error
    /// without a place in the text is one problem without a position).
    pub fn problems(&self) -> Vec<LocatedProblem> {
        match self {
            Self::Syntax { problem, .. } => vec![problem.clone()],
            Self::Invalid { problems, .. } => problems.clone(),
            Self::TooNew { version, supported, position, .. } => vec![LocatedProblem {
                field: "version".to_owned(),
                position: *position,
                problem: format!(
                    "format {version} was written by a newer phongmix; this one reads formats 1 to {supported}"
                ),
            }],
            // Never none: a caller listing an error's problems must not
            // take it for a file without any.
            other => vec![LocatedProblem { field: String::new(), position: None, problem: other.to_string() }],
        }
    }
}
