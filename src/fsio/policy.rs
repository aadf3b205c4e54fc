//! The path policy for files that name other files (a preset its mask, a
//! glTF its buffers): only a relative path inside the naming file's folder.

use std::path::{Component, Path, PathBuf};

use super::{folder, shown};

/// Resolves `named`, written inside the file at `file`, under the path
/// policy: a non-empty relative path of plain names inside `file`'s folder.
/// An absolute path, `..`, or a symbolic link that leads out of the folder is
/// refused; the message says why and quotes the path escaped.
pub fn inside_folder_of(file: &Path, named: &str) -> Result<PathBuf, String> {
    let relative = Path::new(named);
    let refuse = |why: &str| {
        Err(format!("`{}` {why}: a file may name only a file in its own folder or below it", shown(relative)))
    };
    if named.is_empty() {
        return Err("the path is empty".to_owned());
    }
    if relative.is_absolute() {
        return refuse("is an absolute path");
    }
    if relative.components().any(|c| !matches!(c, Component::Normal(_) | Component::CurDir)) {
        return refuse("leaves the folder (`..`)");
    }
    let dir = folder(file);
    let joined = dir.join(relative);
    // A link inside the folder may still point elsewhere: compare real paths.
    if let (Ok(real), Ok(real_dir)) = (joined.canonicalize(), dir.canonicalize())
        && !real.starts_with(&real_dir)
    {
        return refuse("is a symbolic link that leads out of the folder");
    }
    Ok(joined)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_paths_inside_the_folder_are_accepted() {
        let file = Path::new("/tmp/phongmix-policy/a.ron");
        assert_eq!(inside_folder_of(file, "a.mask.png").unwrap(), Path::new("/tmp/phongmix-policy/a.mask.png"));
        assert!(inside_folder_of(file, "masks/a.png").is_ok());
        for bad in ["/etc/passwd", "../secret.png", "masks/../../x.png", ""] {
            assert!(inside_folder_of(file, bad).is_err(), "{bad}");
        }
        let message = inside_folder_of(file, "../\u{1b}[2Jx.png").unwrap_err();
        assert!(!message.chars().any(char::is_control), "escaped: {message}");
    }
}
