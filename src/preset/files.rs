//! The files a preset names beside its text, listed once. Saving (which
//! files to write and under which names), tidying and deleting (which
//! names are a preset's own), loading (which field a problem is in) and the
//! crash tests all take the list from here; a new kind of file (a material
//! map) is one more slot and one more field of [`PresetFile`].

use super::format::PresetFile;

/// One kind of file beside a preset.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FileSlot {
    /// The preset field that names it.
    pub field: &'static str,
    /// Its tag in the names saves write (`STEM.TAG-<hash>.EXT`; older
    /// saves and the shipped presets use `STEM.TAG.EXT`).
    pub tag: &'static str,
    /// Its extension in those names.
    pub ext: &'static str,
    /// What it is, in messages.
    pub what: &'static str,
}

/// The blend mask PNG (always named).
pub const MASK: FileSlot = FileSlot { field: "mask", tag: "mask", ext: "png", what: "mask" };
/// The paint layer PNG (named when anything is painted).
pub const PAINT: FileSlot = FileSlot { field: "paint", tag: "paint", ext: "png", what: "paint layer" };
/// The imported model (named when the scene shows or remembers one).
pub const MODEL: FileSlot = FileSlot { field: "model", tag: "model", ext: "glb", what: "model" };

/// Each material's normal map PNG (named when the material has one).
pub const NORMAL_MAPS: [FileSlot; 2] = [
    FileSlot { field: "normal_maps[0]", tag: "normal0", ext: "png", what: "normal map" },
    FileSlot { field: "normal_maps[1]", tag: "normal1", ext: "png", what: "normal map" },
];

/// Every kind of file a preset can name, in the order a save writes them.
pub const SLOTS: [FileSlot; 5] = [MASK, PAINT, MODEL, NORMAL_MAPS[0], NORMAL_MAPS[1]];

impl PresetFile {
    /// Each file this preset names, with its slot, in [`SLOTS`] order.
    pub fn named_files(&self) -> Vec<(FileSlot, &str)> {
        let [normal0, normal1] = &self.normal_maps;
        let named = [
            Some(self.mask.as_str()),
            self.paint.as_deref(),
            self.model.as_deref(),
            normal0.as_deref(),
            normal1.as_deref(),
        ];
        SLOTS.into_iter().zip(named).filter_map(|(slot, name)| name.map(|n| (slot, n))).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    #[test]
    fn each_named_file_comes_with_its_slot() {
        let mut file = PresetFile {
            version: super::super::FORMAT_VERSION,
            description: String::new(),
            mask: "a.mask.png".into(),
            paint: None,
            model: Some("a.model.glb".into()),
            normal_maps: [None, Some("a.normal1.png".into())],
            scene: Scene::default(),
        };
        assert_eq!(
            file.named_files(),
            [(MASK, "a.mask.png"), (MODEL, "a.model.glb"), (NORMAL_MAPS[1], "a.normal1.png")]
        );
        file.paint = Some("a.paint.png".into());
        let fields: Vec<&str> = file.named_files().iter().map(|(slot, _)| slot.field).collect();
        assert_eq!(fields, ["mask", "paint", "model", "normal_maps[1]"]);
    }
}
