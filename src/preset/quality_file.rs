//! A quality configuration on its own (`phongmix bench --target-flip` or
//! `--budget-ms` writes one, `phongmix render --quality FILE` applies it):
//! the scene's `quality` and, for grid shapes, the resolution N × M, with
//! what it was chosen for. RON, like presets, read through the same guarded
//! path (size cap, UTF-8, located syntax and range problems).

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::{LocatedProblem, PresetError};
use super::format::{FileKind, deserialize_as, to_ron};
use super::locate::locate;
use crate::scene::{MAX_SEGMENTS, Quality, Scene};

/// The version of the quality file this build writes and reads.
pub const QUALITY_FILE_VERSION: u32 = 1;

/// A quality configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QualityFile {
    /// [`QUALITY_FILE_VERSION`].
    pub version: u32,
    /// What it was chosen for and what it measured, in words.
    #[serde(default)]
    pub chosen_for: String,
    /// The quality settings.
    pub quality: Quality,
    /// The grid resolution (N, M) for a grid shape, None: the scene's own.
    #[serde(default)]
    pub resolution: Option<(u32, u32)>,
}

impl QualityFile {
    /// `scene` with this configuration (an imported model keeps its triangles).
    pub fn apply(&self, scene: &Scene) -> Scene {
        scene.with_quality(self.quality, self.resolution)
    }

    /// The file's text.
    pub fn to_text(&self) -> Result<String, ron::Error> {
        Ok(format!("{}\n", to_ron(self)?))
    }
}

/// Reads and checks a quality file: every value out of range is reported
/// with its line:column and field, naming the file.
pub fn load_quality(path: &Path) -> Result<QualityFile, PresetError> {
    parse_quality(path, &super::read_text(path)?)
}

/// [`load_quality`] of `text`, read from `path`.
fn parse_quality(path: &Path, text: &str) -> Result<QualityFile, PresetError> {
    // A newer file is refused as such before its (newer) layout is read.
    let probe: super::format::VersionProbe = deserialize_as(FileKind::Quality, path, text)?;
    if probe.version > QUALITY_FILE_VERSION {
        let position = locate(text, "version");
        let (version, supported) = (probe.version, QUALITY_FILE_VERSION);
        return Err(PresetError::TooNew { path: path.to_owned(), version, supported, position });
    }
    let file: QualityFile = deserialize_as(FileKind::Quality, path, text)?;
    let mut problems = Vec::new();
    let mut fail = |field: &str, problem: String| {
        problems.push(LocatedProblem { field: field.to_owned(), position: locate(text, field), problem });
    };
    if file.version != QUALITY_FILE_VERSION {
        fail("version", format!("must be {QUALITY_FILE_VERSION} (got {})", file.version));
    }
    if let Some((n, m)) = file.resolution
        && !((3..=MAX_SEGMENTS).contains(&n) && (3..=MAX_SEGMENTS).contains(&m))
    {
        fail("resolution", format!("each count must be in [3, {MAX_SEGMENTS}] (got {n} × {m})"));
    }
    // The quality's own ranges are the scene's: check them on a default scene.
    let probe = Scene { quality: file.quality, ..Scene::default() };
    if let Err(invalid) = probe.validate() {
        for p in invalid.problems {
            fail(&p.field, p.problem);
        }
    }
    if problems.is_empty() { Ok(file) } else { Err(PresetError::Invalid { path: path.to_owned(), problems }) }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    const GOOD: &str = "(version: 1, chosen_for: \"x\", quality: (mask_filter: Bilinear, msaa: 1), resolution: None)";

    fn problem(from: &str, to: &str) -> String {
        assert!(GOOD.contains(from), "{from}");
        super::parse_quality(Path::new("q.ron"), &GOOD.replacen(from, to, 1)).unwrap_err().to_string()
    }

    #[test]
    fn a_quality_files_problems_name_its_fields_in_its_own_words() {
        assert!(super::parse_quality(Path::new("q.ron"), GOOD).is_ok());
        for (from, to, expected) in [
            ("msaa: 1", "msaa: 4.5", "q.ron:1:70: field `quality.msaa`: must be a whole number (1 or 4); found `4.5`"),
            ("msaa: 1", "msaa: \"4\"", "field `quality.msaa`: must be a whole number (1 or 4); found `\"4\"`"),
            ("None", "Some((1.5, 3))", "field `resolution`: must be two whole numbers (N, M), each from 3 to"),
            ("(version", "QualityFile(version", "a quality file is written without a type name"),
            ("(version", "Quality(version", "a quality file is written without a type name"),
            ("None)", "None", "the quality file ends before this is closed"),
            ("msaa: 1)", "msaa: 1, shadows: (resolution: 3))", "field `quality.shadows`: expected a name here"),
            ("Bilinear", "Bilinearx", "`Bilinearx` is not one of `Nearest`, `Bilinear`"),
            ("version: 1", "version: 1.0", "field `version`: must be a whole number (the format version)"),
        ] {
            let message = problem(from, to);
            assert!(message.contains(expected), "{to}: {message}");
            for internal in ["QualityFile(", "VersionProbe", "Expected", "Scene", "struct", "RON"] {
                assert!(!message.replacen("found `QualityFile`", "", 1).contains(internal), "{to}: {message}");
            }
        }
    }
}
