//! Presets: a scene saved as `NAME.ron` with its blend mask as
//! `NAME.mask.png` beside it. Loading validates every field and reports
//! problems with line:column; saving is atomic for both files.

mod error;
mod format;
mod locate;

pub use error::{LocatedProblem, PresetError};
pub use format::{FORMAT_VERSION, PresetFile, parse, to_text};
pub use locate::{TextPosition, locate};

use std::path::{Path, PathBuf};

use crate::atomic_file;
use crate::mask::{BlendMask, MaskError};
use crate::scene::Scene;

/// File extension of presets.
pub const EXTENSION: &str = "ron";
/// What follows `NAME` in the file name of a preset's mask.
pub const MASK_SUFFIX: &str = ".mask.png";

/// A preset read from disk.
#[derive(Clone, Debug)]
pub struct LoadedPreset {
    /// The validated scene.
    pub scene: Scene,
    /// The blend mask (the built-in figure if the file's mask could not be read).
    pub mask: BlendMask,
    /// Where the mask was read from (or should have been).
    pub mask_path: PathBuf,
    /// Why the file's mask was replaced by the built-in one, if it was.
    pub mask_problem: Option<LocatedProblem>,
}

/// The mask file that belongs to the preset at `preset`: `NAME.mask.png` beside `NAME.ron`.
pub fn mask_path_for(preset: &Path) -> PathBuf {
    let stem = preset.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    preset.with_file_name(format!("{stem}{MASK_SUFFIX}"))
}

/// Reads, parses and validates a preset and its mask. A missing or broken mask
/// is not fatal: the built-in mask is used and `mask_problem` says why.
pub fn load(path: &Path) -> Result<LoadedPreset, PresetError> {
    let text = std::fs::read_to_string(path).map_err(|source| PresetError::Read { path: path.to_owned(), source })?;
    let file = parse(path, &text)?;
    let mask_path = match Path::new(&file.mask) {
        p if p.is_absolute() => p.to_owned(),
        p => path.parent().unwrap_or(Path::new(".")).join(p),
    };
    let (mask, mask_problem) = match BlendMask::load(&mask_path) {
        Ok(mask) => (mask, None),
        Err(e) => {
            let problem = format!("{e}; using the built-in figure mask instead");
            let located = LocatedProblem { field: "mask".to_owned(), position: locate(&text, "mask"), problem };
            (BlendMask::default(), Some(located))
        }
    };
    Ok(LoadedPreset { scene: file.scene, mask, mask_path, mask_problem })
}

/// Saves `scene` as `path` and `mask` as its `NAME.mask.png`, atomically:
/// both new files are complete on disk before either replaces its old one
/// (mask first, so the preset never names a mask that is not there).
/// On failure the previous files are intact and the error says why.
pub fn save(path: &Path, scene: &Scene, mask: &BlendMask) -> Result<(), PresetError> {
    if let Err(invalid) = scene.validate() {
        let problems = invalid
            .problems
            .into_iter()
            .map(|p| LocatedProblem { field: format!("scene.{}", p.field), position: None, problem: p.problem })
            .collect();
        return Err(PresetError::Invalid { path: path.to_owned(), problems });
    }
    let mask_path = mask_path_for(path);
    let mask_name = mask_path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let file = PresetFile { version: FORMAT_VERSION, mask: mask_name, scene: scene.clone() };
    let write_error = |source| PresetError::Write { path: path.to_owned(), source };
    let text = to_text(&file).map_err(|e| write_error(std::io::Error::other(e)))?;
    let mask_png = mask.to_png();
    atomic_file::write_all(&[(&mask_path, &mask_png), (path, text.as_bytes())]).map_err(|(failed, source)| {
        if failed == mask_path {
            PresetError::MaskWrite(MaskError::Write { path: failed, source })
        } else {
            write_error(source)
        }
    })
}

/// Every problem in the preset at `path`, its mask included (empty: the file is fine).
pub fn check(path: &Path) -> Result<Vec<LocatedProblem>, PresetError> {
    match load(path) {
        Ok(loaded) => Ok(loaded.mask_problem.into_iter().collect()),
        Err(e @ (PresetError::Syntax { .. } | PresetError::Invalid { .. })) => Ok(e.problems()),
        Err(e) => Err(e),
    }
}

/// The folder of shipped presets: `presets/` next to the executable, else the source tree's.
pub fn library_dir() -> PathBuf {
    let beside_exe = std::env::current_exe().ok().and_then(|exe| exe.parent().map(|d| d.join("presets")));
    match beside_exe {
        Some(dir) if dir.is_dir() => dir,
        _ => Path::new(env!("CARGO_MANIFEST_DIR")).join("presets"),
    }
}

/// The presets in `dir`, sorted by file name (an unreadable folder lists nothing).
pub fn list(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut presets: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == EXTENSION))
        .collect();
    presets.sort();
    presets
}
