//! The preset file format: a pretty-printed RON document with a `version`,
//! the relative path of its blend mask and the whole `Scene`.
//!
//! Version history:
//! - 1: the scene without `model_scale` and `quality`, and a light without
//!   `space` (the light was always fixed in view space, as in the seed).
//!   Migrates by filling those fields with their defaults.
//! - 2: the current layout, [`PresetFile`]. `shape.Tube.frame` may be left
//!   out (it defaults to `Auto`): files written before the frame choice
//!   existed read unchanged.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::error::{LocatedProblem, PresetError};
use super::locate::{TextPosition, locate};
use crate::scene::{Camera, Light, LightSpace, Material, Quality, Scene, ShadingMode, Shape, TextureTransform};

/// The format version this build writes, and the newest it reads.
pub const FORMAT_VERSION: u32 = 2;

/// The first line of every saved preset.
const HEADER: &str =
    "// phongmix preset: edit freely; `phongmix check FILE` reports any mistake with its line and field.\n";

/// The document as stored on disk (current version).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PresetFile {
    /// Format version, [`FORMAT_VERSION`] when written by this build.
    pub version: u32,
    /// The blend mask PNG, relative to the preset's folder (or absolute).
    pub mask: String,
    /// Everything else the image depends on.
    pub scene: Scene,
}

#[derive(Deserialize)]
struct VersionProbe {
    version: u32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightV1 {
    position: glam::Vec3,
    color: glam::Vec3,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneV1 {
    shape: Shape,
    materials: [Material; 2],
    light: LightV1,
    ambient_light: glam::Vec3,
    texture_transform: TextureTransform,
    camera: Camera,
    shading: ShadingMode,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetFileV1 {
    #[allow(dead_code)]
    version: u32,
    mask: String,
    scene: SceneV1,
}

impl From<PresetFileV1> for PresetFile {
    fn from(old: PresetFileV1) -> Self {
        let s = old.scene;
        let light = Light { position: s.light.position, color: s.light.color, space: LightSpace::View };
        let scene = Scene {
            shape: s.shape,
            materials: s.materials,
            light,
            ambient_light: s.ambient_light,
            texture_transform: s.texture_transform,
            model_scale: glam::Vec3::ONE,
            camera: s.camera,
            shading: s.shading,
            quality: Quality::default(),
        };
        Self { version: FORMAT_VERSION, mask: old.mask, scene }
    }
}

fn position(p: ron::error::Position) -> TextPosition {
    TextPosition { line: p.line.max(1), col: p.col.max(1) }
}

/// Deserializes `text` as `T`, reporting the first problem with its position and field path.
fn deserialize<T: DeserializeOwned>(path: &Path, text: &str) -> Result<T, PresetError> {
    let syntax = |field: String, error: ron::error::SpannedError| PresetError::Syntax {
        path: path.to_owned(),
        problem: LocatedProblem { field, position: Some(position(error.span.start)), problem: error.code.to_string() },
    };
    let mut de = ron::Deserializer::from_str(text).map_err(|e| syntax(String::new(), e))?;
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let field = e.path().to_string();
        let field = if field == "." { String::new() } else { field };
        syntax(field, de.span_error(e.into_inner()))
    })?;
    de.end().map_err(|e| syntax(String::new(), de.span_error(e)))?;
    Ok(value)
}

/// Parses a preset text (any supported version) and validates its scene.
/// `path` only names the file in messages.
pub fn parse(path: &Path, text: &str) -> Result<PresetFile, PresetError> {
    let probe: VersionProbe = deserialize(path, text)?;
    let file: PresetFile = match probe.version {
        FORMAT_VERSION => deserialize(path, text)?,
        1 => deserialize::<PresetFileV1>(path, text)?.into(),
        v if v > FORMAT_VERSION => {
            return Err(PresetError::TooNew { path: path.to_owned(), version: v, supported: FORMAT_VERSION });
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
    if let Err(invalid) = file.scene.validate() {
        let problems = invalid
            .problems
            .into_iter()
            .map(|p| {
                let field = format!("scene.{}", p.field);
                LocatedProblem { position: locate(text, &field), field, problem: p.problem }
            })
            .collect();
        return Err(PresetError::Invalid { path: path.to_owned(), problems });
    }
    Ok(file)
}

/// The pretty-printed RON text of a preset, fields in declaration order.
pub fn to_text(file: &PresetFile) -> Result<String, ron::Error> {
    let config = ron::ser::PrettyConfig::new().struct_names(false).separate_tuple_members(false).compact_arrays(true);
    Ok(format!("{HEADER}{}\n", ron::ser::to_string_pretty(file, config)?))
}
