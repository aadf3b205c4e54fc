//! The scene a CLI command works on: a preset file or built-in preset, or
//! the seed's tube; a preset's problems are printed as warnings.

use std::path::Path;

use anyhow::Result;

use phongmix::fsio::shown;
use phongmix::mask::{BlendMask, PaintLayer};
use phongmix::preset;
use phongmix::scene::Scene;

/// The preset's scene, pattern and paint layer (default: the seed's tube).
pub fn load(preset_path: Option<&Path>) -> Result<(Scene, BlendMask, Option<PaintLayer>)> {
    Ok(match preset_path {
        Some(path) => {
            let loaded = preset::load_file_or_built_in(path)?;
            for problem in loaded.problems() {
                eprintln!("phongmix: warning: {}:{problem}", shown(path));
            }
            (loaded.scene, loaded.mask, loaded.paint)
        }
        None => (Scene::default(), BlendMask::default(), None),
    })
}
