//! The material leaves phongmix: baked maps in the surface's own texture
//! space ([`mod@bake`], [`maps`]) and a glTF 2.0 binary whose PBR material is
//! fitted to the Phong material ([`pbr`], [`fit`], [`glb`]). Pure: no wgpu,
//! no egui; the CLI's `export` and the editor's File → Export material… both
//! call [`export`].

pub mod bake;
pub mod fit;
pub mod glb;
pub mod maps;
pub mod pbr;

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::budget::BudgetError;
use crate::fsio::{FileError, shown};
use crate::mask::BlendLayers;
use crate::scene::Scene;

pub use bake::{BakeSize, BakedMaterial, bake, bake_size};
pub use fit::{Conversion, FitReport};

/// Why an export did not happen.
#[derive(Debug, Error)]
pub enum ExportError {
    /// A file could not be written.
    #[error(transparent)]
    File(#[from] FileError),
    /// The bake or the fit would not fit the memory budget.
    #[error(transparent)]
    Budget(#[from] BudgetError),
    /// An image or the JSON could not be encoded.
    #[error("could not encode the export: {0}")]
    Encode(String),
    /// The destination names neither a folder nor a `.glb` file.
    #[error("`{}`: export to a folder (the baked maps) or a .glb file", shown(path))]
    Destination {
        /// The destination given.
        path: PathBuf,
    },
}

/// What an export wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct ExportSummary {
    /// The files written, in order.
    pub files: Vec<PathBuf>,
    /// The bake's width × height.
    pub size: (u32, u32),
    /// The glTF conversion and what the fit measured (a GLB only).
    pub fit: Option<FitReport>,
}

/// Where an export goes: a folder of maps or a GLB.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Destination {
    /// The baked maps and `material.json` into this folder (made if missing).
    Maps(PathBuf),
    /// A glTF binary.
    Glb(PathBuf),
}

impl Destination {
    /// A path ending in `.glb` (any case) is a GLB; anything else a folder
    /// of maps. An existing regular file that is not a GLB is refused.
    pub fn of(path: &Path) -> Result<Self, ExportError> {
        let glb = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("glb"));
        if glb {
            return Ok(Self::Glb(path.to_owned()));
        }
        if path.is_file() {
            return Err(ExportError::Destination { path: path.to_owned() });
        }
        Ok(Self::Maps(path.to_owned()))
    }
}

/// Bakes `scene` with `layers` at `size` and writes it to `destination`:
/// the maps (every file complete before any is replaced), or a GLB whose
/// material is fitted first.
pub fn export(
    scene: &Scene,
    layers: BlendLayers<'_>,
    size: BakeSize,
    destination: &Destination,
) -> Result<ExportSummary, ExportError> {
    let (w, h) = bake_size(scene, layers, size);
    let baked = bake(scene, layers, (w, h))?;
    match destination {
        Destination::Maps(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| FileError::io("make the folder", dir, e))?;
            let files = maps::map_files(&baked)?;
            let paths: Vec<PathBuf> = files.iter().map(|(name, _)| dir.join(name)).collect();
            let set: Vec<(&Path, &[u8])> =
                paths.iter().map(PathBuf::as_path).zip(files.iter().map(|(_, b)| b.as_slice())).collect();
            crate::fsio::Writer::default().write_set(&set)?;
            Ok(ExportSummary { files: paths, size: (w, h), fit: None })
        }
        Destination::Glb(path) => {
            let report = fit::fit(scene, layers, &baked)?;
            let bytes = glb::write_glb(scene, &baked, &report.conversion)?;
            crate::fsio::Writer::default().write(path, &bytes)?;
            Ok(ExportSummary { files: vec![path.clone()], size: (w, h), fit: Some(report) })
        }
    }
}
