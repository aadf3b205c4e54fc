//! Managing the user's own presets: duplicate, rename and delete, each a
//! preset text with its mask and paint layer. Every new file goes through
//! the single-commit-point save; a delete removes the text first (the
//! commit) and then its image files, those no other preset in the folder names.

use std::path::{Path, PathBuf};

use super::{EXTENSION, PresetError, load, save};
use crate::fsio::{Writer, shown};

/// Writes a copy of the preset at `path` beside it, under the first free name
/// `STEM copy.ron`, `STEM copy 2.ron`, …; returns the new file.
pub fn duplicate(path: &Path) -> Result<PathBuf, PresetError> {
    let loaded = load(path)?;
    let stem = super::paths::stem(path);
    let dir = crate::fsio::folder(path);
    let copy = (1..)
        .map(|n| if n == 1 { format!("{stem} copy") } else { format!("{stem} copy {n}") })
        .map(|name| dir.join(name).with_extension(EXTENSION))
        .find(|candidate| !candidate.exists())
        .unwrap_or_else(|| dir.join(format!("{stem} copy.{EXTENSION}")));
    save(&copy, &loaded.scene, loaded.layers())?;
    Ok(copy)
}

/// Renames the preset at `path` to `new_name` (a file name in the same
/// folder, `.ron` added if missing); refuses a name that is taken or that
/// is not a plain file name. Returns the new file.
pub fn rename(path: &Path, new_name: &str) -> Result<PathBuf, PresetError> {
    let new_path = sibling(path, new_name)?;
    let loaded = load(path)?;
    save(&new_path, &loaded.scene, loaded.layers())?;
    delete(path)?;
    Ok(new_path)
}

/// Deletes the preset at `path` and its mask and paint layer (unless
/// another preset in the folder names the same file).
pub fn delete(path: &Path) -> Result<(), PresetError> {
    let files = super::save::referenced_files(path);
    Writer::default().remove(path).map_err(PresetError::Write)?;
    let kept: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    super::save::tidy_folder(path, &kept);
    let others = super::save::other_preset_texts(crate::fsio::folder(path), path);
    for file in &files {
        let name = file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let named_elsewhere = others.iter().any(|text| text.contains(&name));
        if !named_elsewhere && super::save::is_saved_file_name(&super::paths::stem(path), &name) {
            let _ = Writer::default().remove(file);
        }
    }
    Ok(())
}

/// `new_name` as a preset file beside `path`: one plain file name, not taken.
fn sibling(path: &Path, new_name: &str) -> Result<PathBuf, PresetError> {
    let name = new_name.trim();
    let plain = !name.is_empty() && !name.starts_with('.') && Path::new(name).components().count() == 1;
    let refuse = |why: String| PresetError::BadName { name: name.to_owned(), why };
    if !plain || name.contains(['/', '\\']) {
        return Err(refuse("a preset's name is one file name, without folders".to_owned()));
    }
    let file = if name.ends_with(&format!(".{EXTENSION}")) { name.to_owned() } else { format!("{name}.{EXTENSION}") };
    let new_path = crate::fsio::folder(path).join(file);
    if new_path.exists() {
        return Err(refuse(format!("`{}` already exists", shown(&new_path))));
    }
    Ok(new_path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mask::BlendMask;
    use crate::scene::Scene;

    fn folder(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("phongmix-manage-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn files(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> =
            std::fs::read_dir(dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into()).collect();
        names.sort();
        names
    }

    #[test]
    fn duplicate_rename_and_delete_keep_text_and_mask_together() {
        let dir = folder("all");
        let original = dir.join("mine.ron");
        let mut scene = Scene::default();
        scene.materials[0].shininess = 12.0;
        save(&original, &scene, &BlendMask::filled(4, 4, 1.0)).unwrap();
        let copy = duplicate(&original).unwrap();
        assert_eq!(copy, dir.join("mine copy.ron"));
        assert_eq!(duplicate(&original).unwrap(), dir.join("mine copy 2.ron"));
        let renamed = rename(&copy, "renamed").unwrap();
        assert_eq!(renamed, dir.join("renamed.ron"));
        let loaded = load(&renamed).unwrap();
        assert_eq!(loaded.scene.materials[0].shininess, 12.0);
        assert_eq!(loaded.mask.values()[0], 1.0);
        assert!(!copy.exists());
        delete(&renamed).unwrap();
        delete(&dir.join("mine copy 2.ron")).unwrap();
        let left = files(&dir);
        assert_eq!(left.iter().filter(|n| n.ends_with(".ron")).count(), 1, "{left:?}");
        assert_eq!(left.iter().filter(|n| n.ends_with(".png")).count(), 1, "only mine.ron's mask is left: {left:?}");
        assert!(load(&original).is_ok());
    }

    #[test]
    fn rename_refuses_taken_names_and_folders() {
        let dir = folder("refuse");
        let a = dir.join("a.ron");
        save(&a, &Scene::default(), &BlendMask::filled(2, 2, 0.0)).unwrap();
        save(&dir.join("b.ron"), &Scene::default(), &BlendMask::filled(2, 2, 1.0)).unwrap();
        for bad in ["b", "b.ron", "../x", "sub/x", "", "  ", ".hidden"] {
            let e = rename(&a, bad).expect_err(bad).to_string();
            assert!(e.contains("already exists") || e.contains("one file name"), "{bad}: {e}");
        }
        assert!(load(&a).is_ok(), "a refused rename leaves the preset as it was");
    }
}
