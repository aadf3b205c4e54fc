//! Where a preset's mask may be, and what a saved mask is called.

use std::path::{Path, PathBuf};

use crate::fsio;

/// The file name of `preset` without `.ron`.
pub(super) fn stem(preset: &Path) -> String {
    preset.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
}

/// Resolves the `mask` field of the preset at `preset` under the path
/// policy ([`fsio::inside_folder_of`]): a relative path inside the preset's folder.
pub fn mask_location(preset: &Path, named: &str) -> Result<PathBuf, String> {
    fsio::inside_folder_of(preset, named)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mask_follows_the_path_policy() {
        let preset = Path::new("/tmp/phongmix-policy/a.ron");
        assert_eq!(mask_location(preset, "a.mask.png").unwrap(), Path::new("/tmp/phongmix-policy/a.mask.png"));
        assert!(mask_location(preset, "../secret.png").is_err());
    }
}
