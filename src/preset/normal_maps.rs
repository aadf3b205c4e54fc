//! The normal maps a preset names (`normal_maps`, one per material): read
//! under the path policy through the masks' guarded image path and
//! attached to the scene's materials. A missing or broken map is not
//! fatal: the preset opens with that material flat and the problem names
//! its field (`normal_maps[1]`).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::error::LocatedProblem;
use super::files::NORMAL_MAPS;
use super::locate::locate;
use super::mask_location;
use crate::mask::NormalMap;
use crate::scene::{NormalMapRef, Scene};

/// What [`attach`] read: where each map came from, and what went wrong.
#[derive(Clone, Debug, Default)]
pub(super) struct Attached {
    /// The files read (for tidying the folder).
    pub paths: Vec<PathBuf>,
    /// Each map that was left out, with its field.
    pub problems: Vec<LocatedProblem>,
}

/// Reads each map `named` by the preset at `path` (text `text`) into
/// `scene`'s materials.
pub(super) fn attach(path: &Path, text: &str, named: &[Option<String>; 2], scene: &mut Scene) -> Attached {
    let real = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned());
    attach_with(text, named, scene, |name| {
        let at = mask_location(&real, name)?;
        NormalMap::load(&at).map(|map| (map, at)).map_err(|e| e.to_string())
    })
}

/// [`attach`] with each map read by `read` (from a file, or from the bytes
/// a built-in preset carries): the map and where it came from.
pub(super) fn attach_with(
    text: &str,
    named: &[Option<String>; 2],
    scene: &mut Scene,
    mut read: impl FnMut(&str) -> Result<(NormalMap, PathBuf), String>,
) -> Attached {
    let mut attached = Attached::default();
    for ((slot, name), material) in NORMAL_MAPS.iter().zip(named).zip(&mut scene.materials) {
        let Some(name) = name else { continue };
        match read(name) {
            Ok((map, at)) => {
                material.normal_map.image = NormalMapRef::new(Arc::new(map));
                attached.paths.push(at);
            }
            Err(why) => attached.problems.push(LocatedProblem {
                field: slot.field.to_owned(),
                position: locate(text, slot.field),
                problem: format!("{why}; this material is shaded without it"),
            }),
        }
    }
    attached
}
