//! The shipped library: presets and their masks built into the binary, so an
//! installed phongmix has them wherever it runs, and nothing can overwrite
//! them (saving one means Save As into the user's own folder).
//!
//! The files under `presets/` are the source: the list below includes each
//! one, and a test checks that it names every `.ron` there.

use std::path::{Path, PathBuf};

use super::{LoadedPreset, PresetError, format};
use crate::mask::{BlendMask, PaintLayer};

/// One built-in preset: its name, its RON text and its mask's PNG bytes.
#[derive(Clone, Copy, Debug)]
pub struct LibraryPreset {
    /// The name a user types (`phongmix render --preset seed-tube`): the file stem.
    pub name: &'static str,
    /// The preset's text, as in `presets/NAME.ron`.
    pub text: &'static str,
    /// The mask it names, as in `presets/NAME.mask.png`.
    pub mask_png: &'static [u8],
    /// The paint layer it names, as in `presets/NAME.paint.png`, if any.
    pub paint_png: Option<&'static [u8]>,
    /// The model it names (its `model` field, relative to `presets/`) and the file's bytes, if any.
    pub model: Option<(&'static str, &'static [u8])>,
    /// The normal maps it names (its `normal_maps`, relative to `presets/`) and their bytes.
    pub normal_maps: &'static [(&'static str, &'static [u8])],
}

macro_rules! shipped {
    ($($name:literal $(+ $paint:ident)? $(@ $model:literal)? $(% $normal:literal)*),* $(,)?) => {
        &[$(LibraryPreset {
            name: $name,
            text: include_str!(concat!("../../presets/", $name, ".ron")),
            mask_png: include_bytes!(concat!("../../presets/", $name, ".mask.png")),
            paint_png: shipped!(@paint $name $($paint)?),
            model: shipped!(@model $($model)?),
            normal_maps: &[$(($normal, include_bytes!(concat!("../../presets/", $normal)))),*],
        }),*]
    };
    (@paint $name:literal) => { None };
    (@paint $name:literal paint) => { Some(include_bytes!(concat!("../../presets/", $name, ".paint.png"))) };
    (@model) => { None };
    (@model $model:literal) => { Some(($model, include_bytes!(concat!("../../presets/", $model)))) };
}

/// Every built-in preset, sorted by name.
pub const LIBRARY: &[LibraryPreset] = shipped![
    "brushed-metal-vs-rubber",
    "candy-stripes",
    "glossy-plane",
    "glossy-sphere",
    "hammered-metal-vs-rubber" % "hammered-metal-vs-rubber.normal0.png" % "hammered-metal-vs-rubber.normal1.png",
    "high-tiling-checker",
    "painted-box" + paint @ "models/rounded-box.obj",
    "scratched-tube" + paint,
    "seed-tube",
    "single-material-copper",
    "studio-lights" @ "models/torus-knot.glb",
    "torus-knot" @ "models/torus-knot.glb",
];

/// The built-in preset called `name` (its file stem, `.ron` optional).
pub fn find(name: &str) -> Option<&'static LibraryPreset> {
    let name = name.strip_suffix(".ron").unwrap_or(name);
    LIBRARY.iter().find(|p| p.name == name)
}

/// The names of the built-in presets, for messages ("one of: …").
pub fn names() -> String {
    LIBRARY.iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
}

/// What `phongmix render --preset X` and the editor's command line open: the
/// file `X` if there is one (or if `X` names a folder), else the built-in
/// preset named `X`.
pub fn load_file_or_built_in(path: &Path) -> Result<LoadedPreset, PresetError> {
    let bare = path.components().count() == 1 && path.extension().is_none_or(|e| e == "ron");
    if path.exists() || !bare {
        return super::load(path);
    }
    match path.to_str().and_then(find) {
        Some(preset) => preset.load(),
        None => Err(PresetError::NotFound { path: path.to_owned(), built_in: names() }),
    }
}

impl LibraryPreset {
    /// How messages name it: `seed-tube (built-in)`.
    pub fn label(&self) -> PathBuf {
        PathBuf::from(format!("{} (built-in)", self.name))
    }

    /// Parses and validates the preset and decodes its mask, as
    /// [`super::load`] does for a file.
    pub fn load(&self) -> Result<LoadedPreset, PresetError> {
        let label = self.label();
        let file = format::parse(&label, self.text)?;
        let mask = BlendMask::decode_png(&label, self.mask_png).map_err(PresetError::Mask)?;
        let mut loaded = LoadedPreset::without_paint(file.scene, mask, label.clone());
        if let Some(png) = self.paint_png {
            loaded.paint = Some(PaintLayer::decode_png(&label, png).map_err(PresetError::Mask)?);
        }
        let (model, _, problem) =
            super::models::attach_with(self.text, file.model.as_deref(), &mut loaded.scene, |named| {
                let (shipped, bytes) = self.model.filter(|(name, _)| *name == named).ok_or("not a shipped model")?;
                let format = crate::model::ModelFormat::of(Path::new(shipped)).ok_or("not a model file")?;
                let data = crate::model::parse(bytes, format, Path::new(shipped)).map_err(|e| e.to_string())?;
                Ok((crate::geometry::adopt_model(data), label.join(shipped)))
            });
        let maps = super::normal_maps::attach_with(self.text, &file.normal_maps, &mut loaded.scene, |named| {
            let (shipped, bytes) =
                self.normal_maps.iter().find(|(name, _)| *name == named).ok_or("not a shipped map")?;
            let map = crate::mask::NormalMap::decode_png(Path::new(shipped), bytes).map_err(|e| e.to_string())?;
            Ok((map, label.join(shipped)))
        });
        let problems: Vec<_> = problem.into_iter().chain(maps.problems).collect();
        if !problems.is_empty() {
            return Err(PresetError::Invalid { path: label, problems });
        }
        loaded.model = model;
        Ok(loaded)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_built_in_preset_loads_with_its_own_mask() {
        for preset in LIBRARY {
            let loaded = preset.load().unwrap_or_else(|e| panic!("{}: {e}", preset.name));
            assert!(loaded.mask.width() > 1, "{} has its shipped mask", preset.name);
        }
    }

    #[test]
    fn the_library_names_every_shipped_file() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("presets");
        let files: Vec<String> =
            super::super::list(&dir).iter().filter_map(|p| p.file_stem()).map(|s| s.to_string_lossy().into()).collect();
        let built_in: Vec<String> = LIBRARY.iter().map(|p| p.name.to_owned()).collect();
        assert_eq!(files, built_in);
    }

    #[test]
    fn names_are_found_with_or_without_the_extension() {
        assert_eq!(find("seed-tube").map(|p| p.name), Some("seed-tube"));
        assert_eq!(find("seed-tube.ron").map(|p| p.name), Some("seed-tube"));
        assert!(find("no-such-preset").is_none());
        assert!(names().contains("glossy-sphere"));
    }

    #[test]
    fn a_missing_file_falls_back_to_the_library_by_name() {
        let loaded = load_file_or_built_in(Path::new("glossy-sphere")).unwrap();
        assert_eq!(loaded.scene.shape.kind(), crate::scene::ShapeKind::Sphere);
        let e = load_file_or_built_in(Path::new("nowhere/glossy-sphere.ron")).unwrap_err().to_string();
        assert!(e.contains("nowhere/glossy-sphere.ron") && e.contains("No such file"), "a path is a file: {e}");
        let e = load_file_or_built_in(Path::new("no-such")).unwrap_err().to_string();
        assert!(e.contains("no such file") && e.contains("built-in"), "{e}");
    }
}
