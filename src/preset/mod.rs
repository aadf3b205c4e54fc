//! Presets: a scene saved as `NAME.ron` with its blend mask as a PNG beside
//! it. Loading reads through the guarded file path ([`crate::fsio`]),
//! validates every field and reports problems with line:column; saving has a
//! single commit point (see [`save`]).
//!
//! Path policy: a preset's `mask` is a relative path inside the preset's own
//! folder (or below it). Absolute paths, `..` and symbolic links that lead
//! out of the folder are refused with a message and the built-in mask is
//! used, so opening a downloaded preset never reads a file elsewhere.

mod error;
pub mod files;
mod format;
mod library;
mod locate;
mod manage;
mod messages;
mod migrate;
mod models;
mod normal_maps;
mod paths;
mod quality_file;
pub mod recovery;
mod save;

pub use error::{LocatedProblem, PresetError};
pub use format::{FORMAT_VERSION, PresetFile, parse, parse_unvalidated, to_text};
pub use library::{LIBRARY, LibraryPreset, load_file_or_built_in};
pub use locate::{TextPosition, locate};
pub use manage::{delete, duplicate, rename};
pub use paths::mask_location;
pub use quality_file::{QUALITY_FILE_VERSION, QualityFile, load_quality};
pub use save::{save, save_with, tidy_folder};

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::fsio::{self, MAX_PRESET_BYTES};
use crate::geometry::StoredModel;
use crate::mask::{BlendLayers, BlendMask, MaskError, PaintLayer};
use crate::scene::Scene;

/// File extension of presets.
pub const EXTENSION: &str = "ron";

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
    /// The surface's paint layer, if the preset names one that could be read.
    pub paint: Option<PaintLayer>,
    /// Where the paint layer was read from, if the preset names one.
    pub paint_path: Option<PathBuf>,
    /// Why the paint layer the preset names was left out, if it was.
    pub paint_problem: Option<LocatedProblem>,
    /// The imported model the scene shades (its shape holds it too), if the preset names one.
    pub model: Option<Arc<StoredModel>>,
    /// Where the model was read from, if the preset names one.
    pub model_path: Option<PathBuf>,
    /// Why the model was left out (the scene then shows the tube), if it was.
    pub model_problem: Option<LocatedProblem>,
    /// Where the materials' normal maps were read from (the scene's
    /// materials hold the maps).
    pub normal_map_paths: Vec<PathBuf>,
    /// Why a normal map the preset names was left out (that material is flat).
    pub normal_map_problems: Vec<LocatedProblem>,
}

impl LoadedPreset {
    /// A preset with a mask and no paint layer.
    pub fn without_paint(scene: Scene, mask: BlendMask, mask_path: PathBuf) -> Self {
        Self {
            scene,
            mask,
            mask_path,
            mask_problem: None,
            paint: None,
            paint_path: None,
            paint_problem: None,
            model: None,
            model_path: None,
            model_problem: None,
            normal_map_paths: Vec::new(),
            normal_map_problems: Vec::new(),
        }
    }

    /// The pattern mask and the paint layer, as the renderers take them.
    pub fn layers(&self) -> BlendLayers<'_> {
        BlendLayers { pattern: &self.mask, paint: self.paint.as_ref() }
    }

    /// The files it was read from (mask, paint layer, model and normal maps if any), for tidying the folder.
    pub fn files(&self) -> Vec<&Path> {
        std::iter::once(self.mask_path.as_path())
            .chain(self.paint_path.as_deref())
            .chain(self.model_path.as_deref())
            .chain(self.normal_map_paths.iter().map(PathBuf::as_path))
            .collect()
    }

    /// Every problem with a file it names (the preset opened without it).
    pub fn problems(&self) -> impl Iterator<Item = &LocatedProblem> {
        self.mask_problem.iter().chain(&self.paint_problem).chain(&self.model_problem).chain(&self.normal_map_problems)
    }
}

/// Reads a preset's text: a regular file of at most [`MAX_PRESET_BYTES`],
/// UTF-8, with a leading byte-order mark dropped.
pub fn read_text(path: &Path) -> Result<String, PresetError> {
    let bytes = fsio::read_regular(path, "preset", MAX_PRESET_BYTES)?;
    let mut text = String::from_utf8(bytes)
        .map_err(|e| PresetError::NotText { path: path.to_owned(), offset: e.utf8_error().valid_up_to() })?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

/// Reads, parses and validates a preset and its mask. A missing, broken or
/// refused mask is not fatal: the built-in mask is used and `mask_problem`
/// says why.
pub fn load(path: &Path) -> Result<LoadedPreset, PresetError> {
    let text = read_text(path)?;
    let file = parse(path, &text)?;
    let (mask, mask_path, mask_problem) = load_mask(path, &text, &file.mask);
    let (paint, paint_path, paint_problem) = match &file.paint {
        Some(named) => load_paint(path, &text, named),
        None => (None, None, None),
    };
    let mut scene = file.scene;
    let (model, model_path, model_problem) = models::attach(path, &text, file.model.as_deref(), &mut scene);
    let normal_maps = normal_maps::attach(path, &text, &file.normal_maps, &mut scene);
    Ok(LoadedPreset {
        scene,
        mask,
        mask_path,
        mask_problem,
        paint,
        paint_path,
        paint_problem,
        model,
        model_path,
        model_problem,
        normal_map_paths: normal_maps.paths,
        normal_map_problems: normal_maps.problems,
    })
}

/// The paint layer a preset names, or none and the problem with its field
/// (the preset still opens, with nothing painted).
fn load_paint(path: &Path, text: &str, named: &str) -> (Option<PaintLayer>, Option<PathBuf>, Option<LocatedProblem>) {
    let (read, at) = read_named(path, text, (files::PAINT, "opening without the paint layer"), named, PaintLayer::load);
    match read {
        Ok(layer) => (Some(layer), at, None),
        Err(problem) => (None, at, Some(problem)),
    }
}

/// The mask a preset names, or the built-in one and the problem with its field.
fn load_mask(path: &Path, text: &str, named: &str) -> (BlendMask, PathBuf, Option<LocatedProblem>) {
    let instead = "using the built-in figure mask instead";
    let (read, at) = read_named(path, text, (files::MASK, instead), named, BlendMask::load);
    // Through a link, the mask is beside the file the link names.
    let at =
        at.unwrap_or_else(|| fsio::folder(&std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned())).to_owned());
    match read {
        Ok(mask) => (mask, at, None),
        Err(problem) => (BlendMask::default(), at, Some(problem)),
    }
}

/// Reads the image a preset's `field` names with `read`, under the path
/// policy (beside the file a link names). A problem says which field and,
/// with `instead`, what the preset does without it; the path is None when
/// the policy refused the name.
fn read_named<T>(
    path: &Path,
    text: &str,
    (slot, instead): (files::FileSlot, &str),
    named: &str,
    read: impl FnOnce(&Path) -> Result<T, MaskError>,
) -> (Result<T, LocatedProblem>, Option<PathBuf>) {
    let located = |problem: String| LocatedProblem {
        field: slot.field.to_owned(),
        position: locate(text, slot.field),
        problem: format!("{problem}; {instead}"),
    };
    let real = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned());
    let at = match mask_location(&real, named) {
        Ok(p) => p,
        Err(refused) => return (Err(located(refused)), None),
    };
    let result = read(&at).map_err(|e| {
        let message = e.to_string();
        // Image problems name their role already; a file problem says "mask:".
        let message = match message.strip_prefix("mask: ") {
            Some(rest) if slot != files::MASK => format!("{}: {rest}", slot.what),
            _ => message,
        };
        located(message)
    });
    (result, Some(at))
}

/// What [`check`] found in one preset.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CheckReport {
    /// What makes the file invalid or its mask unusable (empty: the file is fine).
    pub problems: Vec<LocatedProblem>,
    /// What a valid file will meet when used (e.g. a mesh over the memory budget).
    pub warnings: Vec<LocatedProblem>,
}

/// Every problem in the preset at `path`: syntax, each invalid value and its
/// mask, all at once, and warnings for a valid scene too large for the memory
/// budget. Errors only when the file itself cannot be read.
pub fn check(path: &Path) -> Result<CheckReport, PresetError> {
    let text = read_text(path)?;
    let file = match parse_unvalidated(path, &text) {
        Ok(file) => file,
        Err(e) => return Ok(CheckReport { problems: e.problems(), warnings: Vec::new() }),
    };
    let mut report = CheckReport::default();
    match file.scene.validate() {
        Ok(()) => {
            if let Err(e) = crate::geometry::check_mesh_budget(&file.scene.shape) {
                let field = "scene.shape".to_owned();
                let position = locate(&text, &field);
                report.warnings.push(LocatedProblem {
                    field,
                    position,
                    problem: format!("{e}; drawing it will be refused"),
                });
            }
        }
        Err(invalid) => report.problems = format::located(&text, invalid),
    }
    report.problems.extend(load_mask(path, &text, &file.mask).2);
    if let Some(named) = &file.paint {
        report.problems.extend(load_paint(path, &text, named).2);
    }
    let mut scene = file.scene;
    report.problems.extend(models::attach(path, &text, file.model.as_deref(), &mut scene).2);
    report.problems.extend(normal_maps::attach(path, &text, &file.normal_maps, &mut scene).problems);
    Ok(report)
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
