//! The preset file format: a pretty-printed RON document with a `version`,
//! the relative path of its blend mask and the whole `Scene`.
//!
//! Version history:
//! - 1: the scene without `model_scale` and `quality`, and a light without
//!   `space` (the light was always fixed in view space, as in the seed).
//!   Migrates by filling those fields with their defaults.
//! - 2: `shape.Tube.frame` may be left out (it defaults to `Auto`): files
//!   written before the frame choice existed read unchanged.
//! - 3: adds the optional top-level `description` and `scene.shape_memory`
//!   (each shape kind's parameters). Version 2 files read as version 3 with
//!   an empty description and the default parameters for the shapes not shown.
//! - 4: adds the optional `paint`, the file of the surface's paint layer
//!   (absent: nothing painted). Version 2 and 3 files read as version 4
//!   without a paint layer.
//! - 5: adds the optional `model`, the OBJ or glTF file of the user's own
//!   model (under the same path policy), which `scene.shape: Model(…)`
//!   shades. Older files read unchanged.
//! - 6: `scene.quality` adds the
//!   optional `tessellation` (`Fixed`, or `Auto(target_px: …)` from the
//!   screen-space error) and `mask_filter` may be `Auto`. Older files read
//!   unchanged (Fixed).
//! - 7: `shape.Model` adds `flip_normals`. Older files read unchanged.
//! - 8: the current layout, [`PresetFile`]: `scene.lights`, a list of 1 to 8
//!   lights (each point or directional, with an `intensity`, and `muted` or
//!   `solo` where set), replaces the one `scene.light`. Versions 2 to 7 read
//!   as one point light of intensity 1 ([`super::migrate`]).
//! - 9: adds the optional `normal_maps` (a PNG per material, `(None,
//!   Some("…"))`) and each material's `normal_map` settings (`green`,
//!   `strength`). Version 8 files read unchanged (no normal maps).

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::error::{LocatedProblem, PresetError};
use super::locate::locate;
use super::messages;
use super::migrate::{PresetFileV1, PresetFileV7};
use crate::scene::Scene;

/// The format version this build writes, and the newest it reads.
pub const FORMAT_VERSION: u32 = 9;

/// The first line of every saved preset.
const HEADER: &str =
    "// phongmix preset: edit freely; `phongmix check FILE` reports any mistake with its line and field.\n";

/// The document as stored on disk (current version).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PresetFile {
    /// Format version, [`FORMAT_VERSION`] when written by this build.
    pub version: u32,
    /// What the preset is for, shown in the preset browser (may be empty).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The blend mask PNG, a relative path inside the preset's folder (see [`super::mask_location`]).
    pub mask: String,
    /// The paint layer PNG (16-bit grey + alpha), under the same path
    /// policy as `mask`; absent when nothing is painted on the surface.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paint: Option<String>,
    /// The model file (.obj, .gltf, .glb) under the same path policy, when
    /// the scene's shape (or the shape it remembers) is an imported model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// Each material's normal map PNG (8 or 16 bit RGB), under the same
    /// path policy; absent where a material has none.
    #[serde(default, skip_serializing_if = "no_normal_maps")]
    pub normal_maps: [Option<String>; 2],
    /// Everything else the image depends on.
    pub scene: Scene,
}

fn no_normal_maps(named: &[Option<String>; 2]) -> bool {
    named.iter().all(Option::is_none)
}

/// A file's `version` alone, read before its layout (presets, quality files).
#[derive(Deserialize)]
pub(super) struct VersionProbe {
    pub(super) version: u32,
}

/// Deepest nesting a preset may have (the real format needs 6 levels).
pub(super) const MAX_NESTING: usize = 64;

/// Deserializes preset `text` as `T`, reporting the first problem with its position and field path.
pub(super) fn deserialize<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T, PresetError> {
    deserialize_as(FileKind::Preset, path, text)
}

/// [`deserialize`] for a file of `kind` (whose fields its messages name).
pub(super) fn deserialize_as<T: DeserializeOwned>(kind: FileKind, path: &Path, text: &str) -> Result<T, PresetError> {
    let syntax = |problem| PresetError::Syntax { path: path.to_owned(), problem };
    let problem = |field: String, e: &ron::error::SpannedError| messages::syntax_problem(kind, text, field, e);
    let options = ron::Options::default().with_recursion_limit(MAX_NESTING);
    let mut de =
        ron::Deserializer::from_str_with_options(text, &options).map_err(|e| syntax(problem(String::new(), &e)))?;
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let field = messages::field_path(e.path());
        syntax(problem(field, &de.span_error(e.into_inner())))
    })?;
    de.end().map_err(|e| syntax(problem(String::new(), &de.span_error(e))))?;
    Ok(value)
}

/// Which RON file phongmix reads: its messages name it and its fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum FileKind {
    /// A preset (`scene.…` holds the scene's fields).
    Preset,
    /// A quality file (`quality.…` is the scene's quality; `resolution` a grid's N × M).
    Quality,
}

impl FileKind {
    /// What the user calls the file.
    pub(super) fn name(self) -> &'static str {
        match self {
            Self::Preset => "preset",
            Self::Quality => "quality file",
        }
    }

    /// The scene field (the field table's path) at the file's `path`, if it is one.
    pub(super) fn scene_path(self, path: &str) -> Option<&str> {
        match self {
            Self::Preset => path.strip_prefix("scene."),
            Self::Quality => path.starts_with("quality.").then_some(path),
        }
    }
}

/// Parses a preset text of any supported version without validating its
/// values (`check` uses it to report every problem at once).
pub fn parse_unvalidated(path: &Path, text: &str) -> Result<PresetFile, PresetError> {
    let probe: VersionProbe = deserialize(path, text)?;
    let mut file: PresetFile = match probe.version {
        // Format 8 is format 9 without normal maps.
        8 | FORMAT_VERSION => deserialize::<PresetFile>(path, text)?,
        2..super::migrate::ONE_LIGHT_UNTIL => deserialize::<PresetFileV7>(path, text)?.into(),
        1 => deserialize::<PresetFileV1>(path, text)?.into(),
        v if v > FORMAT_VERSION => {
            let position = locate(text, "version");
            return Err(PresetError::TooNew { path: path.to_owned(), version: v, supported: FORMAT_VERSION, position });
        }
        v => {
            return Err(PresetError::Syntax {
                path: path.to_owned(),
                problem: LocatedProblem {
                    field: "version".to_owned(),
                    position: locate(text, "version"),
                    problem: format!("version {v} never existed (supported: 1 to {FORMAT_VERSION})"),
                },
            });
        }
    };
    file.version = FORMAT_VERSION;
    file.scene.description = file.description.clone();
    Ok(file)
}

/// Parses a preset text (any supported version) and validates its scene.
/// `path` only names the file in messages.
pub fn parse(path: &Path, text: &str) -> Result<PresetFile, PresetError> {
    let file = parse_unvalidated(path, text)?;
    match file.scene.validate() {
        Ok(()) => Ok(file),
        Err(invalid) => Err(PresetError::Invalid { path: path.to_owned(), problems: located(text, invalid) }),
    }
}

/// Validation problems as located problems: field paths from the file's
/// top level, positions where `text` spells the field out.
pub(super) fn located(text: &str, invalid: crate::scene::InvalidScene) -> Vec<LocatedProblem> {
    invalid
        .problems
        .into_iter()
        .map(|p| {
            let field = format!("scene.{}", p.field);
            // A file of an older layout names the field as it spells it.
            let older = super::migrate::older_path(&field).and_then(|old| Some((locate(text, &old)?, old)));
            match (locate(text, &field), older) {
                (None, Some((position, old))) => {
                    LocatedProblem { position: Some(position), field: old, problem: p.problem }
                }
                (position, _) => LocatedProblem { position, field, problem: p.problem },
            }
        })
        .collect()
}

/// The pretty-printed RON text of a preset, fields in declaration order.
pub fn to_text(file: &PresetFile) -> Result<String, ron::Error> {
    Ok(format!("{HEADER}{}\n", to_ron(file)?))
}

/// `value` as pretty RON, in the presets' style.
pub(super) fn to_ron<T: Serialize>(value: &T) -> Result<String, ron::Error> {
    let config = ron::ser::PrettyConfig::new().struct_names(false).separate_tuple_members(false).compact_arrays(true);
    ron::ser::to_string_pretty(value, config)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped candy-stripes preset with its text from `from` up to the
    /// first `until` after it replaced by `with`.
    fn candy_with(from: &str, until: &str, with: &str) -> String {
        let text = include_str!("../../presets/candy-stripes.ron");
        let at = text.find(from).expect("the field is in the preset");
        let end = at + text[at..].find(until).expect("the value ends") + until.len();
        format!("{}{with}{}", &text[..at], &text[end..])
    }

    #[test]
    fn a_mistyped_field_is_named_by_its_path_with_variants_by_name() {
        for (from, until, with, expected) in [
            ("radius: ", ",", "radius: \"thin\",", "scene.shape.Tube.radius"),
            ("frame: ", ",", "frame: Twisted,", "scene.shape.Tube.frame"),
            ("shape: Tube((", ")),", "shape: Tube(5),", "scene.shape.Tube"),
            ("shape: Tube((", ")),", "shape: Model((key: 1)),", "scene.shape.Model.key"),
            ("shininess: ", ",", "shininess: high,", "scene.materials[0].shininess"),
        ] {
            match parse(Path::new("candy.ron"), &candy_with(from, until, with)) {
                Err(PresetError::Syntax { problem, .. }) => assert_eq!(problem.field, expected, "{with}: {problem}"),
                other => panic!("{with} is a syntax error, not {other:?}"),
            }
        }
    }
}
