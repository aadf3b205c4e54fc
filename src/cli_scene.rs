//! The scene a CLI command works on: a preset file or built-in preset, or
//! the seed's tube. A file the preset names that cannot be used (missing,
//! refused by the path policy, over the memory budget, unreadable) stops
//! the command with exit 1 and every such problem printed: its output
//! would not be the preset's look. (The editor opens such a preset with
//! a banner instead; `check` lists the problems.)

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
            let problems: Vec<String> = loaded.problems().map(|p| format!("{}:{p}", shown(path))).collect();
            if !problems.is_empty() {
                anyhow::bail!(
                    "{}\n{} cannot be drawn as it describes: {} of the files it names could not be used",
                    problems.join("\n"),
                    shown(path),
                    problems.len()
                );
            }
            (loaded.scene, loaded.mask, loaded.paint)
        }
        None => (Scene::default(), BlendMask::default(), None),
    })
}
