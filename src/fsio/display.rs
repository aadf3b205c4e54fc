//! Paths as messages show them.

use std::path::Path;

/// Longest path a message shows whole, in characters.
const MAX_SHOWN_CHARS: usize = 160;

/// `path` for a message: control characters (and non-UTF-8 bytes, by
/// replacement) escaped so a file name cannot rewrite the terminal or the
/// banner, and a path longer than 160 characters shortened in the middle.
pub fn shown(path: &Path) -> String {
    let text = path.to_string_lossy();
    let escaped: String = text.chars().flat_map(escape).collect();
    let chars: Vec<char> = escaped.chars().collect();
    if chars.len() <= MAX_SHOWN_CHARS {
        return escaped;
    }
    let head: String = chars[..60].iter().collect();
    let tail: String = chars[chars.len() - 90..].iter().collect();
    format!("{head}…({} characters)…{tail}", chars.len() - 150)
}

fn escape(c: char) -> Vec<char> {
    if c.is_control() { c.escape_default().collect() } else { vec![c] }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_escaped() {
        let s = shown(Path::new("a\nb\u{1b}[31mc\td"));
        assert!(!s.chars().any(char::is_control), "{s}");
        assert!(s.contains("\\n") && s.contains("\\u{1b}") && s.contains("\\t"), "{s}");
    }

    #[test]
    fn long_paths_are_shortened_keeping_both_ends() {
        let long = format!("/start/{}/end.ron", "x".repeat(5000));
        let s = shown(Path::new(&long));
        assert!(s.chars().count() < 200, "{}", s.len());
        assert!(s.starts_with("/start/") && s.ends_with("/end.ron"), "{s}");
        assert_eq!(shown(Path::new("/short/path.ron")), "/short/path.ron");
    }
}
