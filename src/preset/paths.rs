//! Where a preset's mask may be, and what a saved mask is called.

use std::path::{Component, Path, PathBuf};

use crate::fsio::{folder, shown};

/// The file name of `preset` without `.ron`.
pub(super) fn stem(preset: &Path) -> String {
    preset.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
}

/// Resolves the `mask` field of the preset at `preset` under the path policy:
/// a non-empty relative path of plain names inside the preset's folder. An
/// absolute path, `..`, or a symbolic link that leads out of the folder is
/// refused; the message says why and quotes the path escaped.
pub fn mask_location(preset: &Path, named: &str) -> Result<PathBuf, String> {
    let relative = Path::new(named);
    let refuse = |why: &str| {
        Err(format!("`{}` {why}: a preset may name only a file in its own folder or below it", shown(relative)))
    };
    if named.is_empty() {
        return Err("the mask path is empty".to_owned());
    }
    if relative.is_absolute() {
        return refuse("is an absolute path");
    }
    if relative.components().any(|c| !matches!(c, Component::Normal(_) | Component::CurDir)) {
        return refuse("leaves the preset's folder (`..`)");
    }
    let dir = folder(preset);
    let joined = dir.join(relative);
    // A link inside the folder may still point elsewhere: compare real paths.
    if let (Ok(real), Ok(real_dir)) = (joined.canonicalize(), dir.canonicalize())
        && !real.starts_with(&real_dir)
    {
        return refuse("is a symbolic link that leads out of the preset's folder");
    }
    Ok(joined)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_paths_inside_the_folder_are_accepted() {
        let preset = Path::new("/tmp/phongmix-policy/a.ron");
        assert_eq!(mask_location(preset, "a.mask.png").unwrap(), Path::new("/tmp/phongmix-policy/a.mask.png"));
        assert!(mask_location(preset, "masks/a.png").is_ok());
        for bad in ["/etc/passwd", "../secret.png", "masks/../../x.png", ""] {
            assert!(mask_location(preset, bad).is_err(), "{bad}");
        }
        let message = mask_location(preset, "../\u{1b}[2Jx.png").unwrap_err();
        assert!(!message.chars().any(char::is_control), "escaped: {message}");
    }
}
