//! A parser error in the file's own language: the field it is in (the
//! field itself, not the struct around it, when a number runs on into
//! junk), what that field wants — from the field table, for numbers — and
//! what the file has there, without the program's type names.

use ron::error::SpannedError;

use super::error::LocatedProblem;
use super::format::{FileKind, MAX_NESTING};
use super::locate::TextPosition;
use crate::scene::fields::{self, FieldInfo, Kind};

/// A syntax or type problem at `error`'s span, in the file's own terms;
/// `field` is the path the deserializer had reached.
pub(super) fn syntax_problem(kind: FileKind, text: &str, field: String, error: &SpannedError) -> LocatedProblem {
    let at = value_start(text, position(error.span.start));
    let field = axes(&newtype_shape(text, &field));
    if ends_before(text, at) {
        let problem = format!("the {} ends before this is closed: a `)` or `]` is missing", kind.name());
        return LocatedProblem { field, position: Some(at), problem };
    }
    if is_number_error(&error.code)
        && let Some(token) = token_at(text, at)
    {
        let numeric = field_of(&field, &token);
        if let Some(problem) = number_problem(kind, &numeric, &token) {
            return LocatedProblem { field: numeric, position: Some(token.start), problem };
        }
    }
    LocatedProblem { field, position: Some(at), problem: words(kind, &error.code) }
}

/// Whether nothing but white space and comments follows the value at `at`.
fn ends_before(text: &str, at: TextPosition) -> bool {
    let rest: String = text
        .lines()
        .skip(at.line - 1)
        .enumerate()
        .map(|(k, line)| match k {
            0 => line.chars().skip(at.col - 1).skip_while(|c| is_token_char(*c)).collect(),
            _ => line.to_owned(),
        })
        .map(|line| line.split("//").next().unwrap_or_default().to_owned())
        .collect();
    rest.trim().is_empty()
}

/// `scene.shape[0]…` (how the parser reaches inside `Tube((…))`) as
/// `scene.shape.Tube…`, the variant named as the file writes it.
fn newtype_shape(text: &str, path: &str) -> String {
    for owner in ["scene.shape", "scene.shape_memory.model"] {
        let Some(rest) = path.strip_prefix(&format!("{owner}[0]")) else { continue };
        let variant = super::locate(text, owner).and_then(|at| {
            let line = text.lines().nth(at.line - 1)?;
            let name: String = line.chars().skip(at.col - 1).take_while(|c| c.is_alphanumeric()).collect();
            (!name.is_empty()).then_some(name)
        });
        return match variant {
            Some(variant) => format!("{owner}.{variant}{rest}"),
            None => format!("{owner}{rest}"),
        };
    }
    path.to_owned()
}

/// A vector's `[0]` `[1]` `[2]` as `.x` `.y` `.z` (the validation's names).
fn axes(path: &str) -> String {
    for (index, axis) in ["x", "y", "z"].iter().enumerate() {
        if let Some(base) = path.strip_suffix(&format!("[{index}]"))
            && lookup(base.trim_start_matches("scene.")).is_some_and(|(_, k)| k == Kind::Vec3)
        {
            return format!("{base}.{axis}");
        }
    }
    path.to_owned()
}

/// The field at a scene path of any format's layout (`light.color` of
/// formats 1 to 7 is `lights[0].color`).
fn lookup(path: &str) -> Option<(FieldInfo, Kind)> {
    fields::lookup(path).or_else(|| fields::lookup(&super::migrate::current_path(path)?))
}

/// Whether the error is what a malformed or out-of-range number gives.
fn is_number_error(code: &ron::Error) -> bool {
    use ron::Error as E;
    matches!(
        code,
        E::ExpectedComma
            | E::ExpectedInteger
            | E::ExpectedFloat
            | E::IntegerOutOfBounds
            | E::InvalidIntegerDigit { .. }
            | E::FloatUnderscore
            | E::UnderscoreAtBeginning
            | E::UnexpectedChar(_)
            | E::InvalidValueForType { .. }
            | E::ExpectedStructLikeEnd
            | E::ExpectedArrayEnd
            | E::TrailingCharacters
            | E::ExpectedString
            | E::ExpectedBoolean
            | E::ExpectedStructLike
    )
}

/// The parser's message for `code`, without the program's type names.
fn words(kind: FileKind, code: &ron::Error) -> String {
    use ron::Error as E;
    let listed = |names: &[&str]| {
        let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
        quoted.join(", ")
    };
    match code {
        E::ExceededRecursionLimit => format!("nested more than {MAX_NESTING} levels deep"),
        E::ExpectedDifferentStructName { found, .. } => {
            format!("a {} is written without a type name: found `{found}` before its `(`", kind.name())
        }
        E::ExpectedIdentifier => "expected a name here (one of the values this field takes)".to_owned(),
        E::ExpectedInteger => "expected a whole number".to_owned(),
        E::ExpectedFloat => "expected a number".to_owned(),
        E::ExpectedComma => "expected a `,` between two values (or the `)` that closes them)".to_owned(),
        E::NoSuchEnumVariant { expected, found, .. } => format!("`{found}` is not one of {}", listed(expected)),
        E::NoSuchStructField { expected, found, .. } => {
            format!("unknown field `{found}`; the fields here are {}", listed(expected))
        }
        E::MissingStructField { field, .. } => format!("the field `{field}` is missing"),
        E::DuplicateStructField { field, .. } => format!("the field `{field}` is given twice"),
        E::ExpectedDifferentLength { expected, found } => {
            format!("expected {}, found {found}", expected.replace("f32 values", "numbers"))
        }
        code => user_terms(kind, &code.to_string()),
    }
}

/// Replaces the program's internal type names in a parser message by what
/// the file calls those values (a format's `V7` suffix and all).
fn user_terms(kind: FileKind, message: &str) -> String {
    let terms: [(&str, &str); 7] = [
        ("VersionProbe", kind.name()),
        ("PresetFile", "preset"),
        ("QualityFile", "quality file"),
        ("Quality", "quality"),
        ("Scene", "scene"),
        ("Light", "light"),
        ("any valid RON value", "a value"),
    ];
    let mut out = message.to_owned();
    for (internal, term) in terms {
        let mut replaced = String::with_capacity(out.len());
        let mut rest = out.as_str();
        while let Some(at) = rest.find(internal) {
            replaced.push_str(&rest[..at]);
            replaced.push_str(term);
            rest = &rest[at + internal.len()..];
            // A format's version suffix: `SceneV7` is the scene.
            if let Some(digits) = rest.strip_prefix('V') {
                let version = digits.chars().take_while(char::is_ascii_digit).count();
                if version > 0 {
                    rest = &digits[version..];
                }
            }
        }
        replaced.push_str(rest);
        out = replaced;
    }
    out
}

/// The value written around a position: where it starts, its text, and
/// the name of the field it is the value of (`name: value`), if any.
struct Token {
    start: TextPosition,
    text: String,
    name: Option<String>,
    /// Which element of a `(x, y, z)` it is, counted from its `(`.
    element: Option<usize>,
}

fn is_token_char(c: char) -> bool {
    c.is_alphanumeric() || "+-._".contains(c)
}

/// The value around `at` (the whole run of number-like characters).
fn token_at(text: &str, at: TextPosition) -> Option<Token> {
    let chars: Vec<char> = text.lines().nth(at.line.checked_sub(1)?)?.chars().collect();
    let here = (at.col - 1).min(chars.len());
    let start = (0..here).rev().take_while(|&i| is_token_char(chars[i])).last().unwrap_or(here);
    let end = if chars.get(start) == Some(&'"') {
        // A string where a number belongs: the whole string.
        (start + 1..chars.len()).find(|&i| chars[i] == '"').map_or(chars.len(), |i| i + 1)
    } else {
        (start..chars.len()).take_while(|&i| is_token_char(chars[i])).last().map_or(start, |i| i + 1)
    };
    if start == end {
        return None;
    }
    let before: String = chars[..start].iter().collect();
    let before = before.trim_end();
    let name = before.strip_suffix(':').map(|b| {
        let b = b.trim_end();
        b.chars().rev().take_while(|c| c.is_alphanumeric() || *c == '_').collect::<Vec<_>>().into_iter().rev().collect()
    });
    let element = before.rfind('(').filter(|_| name.is_none()).map(|open| before[open..].matches(',').count());
    let text = chars[start..end].iter().collect();
    Some(Token { start: TextPosition { line: at.line, col: start + 1 }, text, name, element })
}

/// The path of the field the value is in: the deserializer's, or, when it
/// had only reached the struct around (a number running on into junk),
/// that struct's path and the field's name; `[i]` of a vector as `.x` `.y` `.z`.
fn field_of(path: &str, token: &Token) -> String {
    let path =
        match &token.name {
            Some(name) if !name.is_empty() && !path.ends_with(&format!(".{name}")) && path != name => {
                if path.is_empty() { name.clone() } else { format!("{path}.{name}") }
            }
            _ => path.to_owned(),
        };
    match token.element {
        Some(index) if index < 3 && lookup(path.trim_start_matches("scene.")).is_some_and(|(_, k)| k == Kind::Vec3) => {
            format!("{path}.{}", ["x", "y", "z"][index])
        }
        _ => path,
    }
}

/// What a numeric field wants and what the file has, when `path` is one.
fn number_problem(kind: FileKind, path: &str, token: &Token) -> Option<String> {
    let found = &token.text;
    if path == "version" {
        return Some(format!("must be a whole number (the format version); found `{found}`"));
    }
    if kind == FileKind::Quality && path.starts_with("resolution") {
        let max = crate::scene::MAX_SEGMENTS;
        return Some(format!("must be two whole numbers (N, M), each from 3 to {max}; found `{found}`"));
    }
    let scene_path = kind.scene_path(path)?;
    let (info, whole) = field_kind(scene_path)?;
    let radix =
        if found.trim_start_matches(['+', '-']).starts_with("0x") || found.contains("0b") || found.contains("0o") {
            " (decimal: hexadecimal, octal and binary numbers are not read)"
        } else {
            ""
        };
    let range = range_words(&info);
    Some(if whole {
        format!("must be a whole number {range}; found `{found}`")
    } else {
        format!("must be a number {range}; found `{found}`{radix}")
    })
}

/// The field at a scene path and whether it is a whole number; a vector's
/// component (`light.position.y`) is its vector's field.
fn field_kind(path: &str) -> Option<(FieldInfo, bool)> {
    if let Some((info, kind)) = lookup(path) {
        return Some((info, kind == Kind::Count));
    }
    let base = ["x", "y", "z"].iter().find_map(|axis| path.strip_suffix(&format!(".{axis}")))?;
    lookup(base).filter(|(_, kind)| *kind == Kind::Vec3).map(|(info, _)| (info, false))
}

fn range_words(info: &FieldInfo) -> String {
    if let Some((last, rest)) = info.choices.split_last() {
        let listed: Vec<String> = rest.iter().map(u32::to_string).collect();
        return format!("({} or {last})", listed.join(", "));
    }
    let low = if info.above_min { "above" } else { "from" };
    format!("{low} {} to {}", info.min, info.max)
}

fn position(p: ron::error::Position) -> TextPosition {
    TextPosition { line: p.line.max(1), col: p.col.max(1) }
}

/// Where the value at `at` begins: the parser's span may start at the
/// white space (or comment-free gap) before it.
fn value_start(text: &str, at: TextPosition) -> TextPosition {
    let Some(line) = text.lines().nth(at.line - 1) else { return at };
    let skipped = line.chars().skip(at.col - 1).take_while(|c| c.is_whitespace()).count();
    if at.col - 1 + skipped < line.chars().count() { TextPosition { line: at.line, col: at.col + skipped } } else { at }
}

/// The field path of a deserialization error in the file's own terms
/// (`scene.shape.Tube.radius`, `scene.materials[1].shininess`): an enum's
/// variant is named (the format has no tuple variants, so no index follows
/// one), and a path deeper than the format is shortened.
pub(super) fn field_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for (depth, segment) in path.iter().enumerate() {
        if depth >= 12 {
            out.push_str(".…");
            break;
        }
        match segment {
            Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            Segment::Map { key } => push_name(&mut out, key),
            Segment::Enum { variant } => push_name(&mut out, variant),
            Segment::Unknown => {}
        }
    }
    out
}

fn push_name(out: &mut String, name: &str) {
    if !out.is_empty() {
        out.push('.');
    }
    out.push_str(name);
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use crate::preset::{PresetError, parse};

    const SEED: &str = include_str!("../../presets/seed-tube.ron");

    fn problem(from: &str, to: &str) -> String {
        assert!(SEED.contains(from), "{from}");
        match parse(Path::new("p.ron"), &SEED.replacen(from, to, 1)) {
            Err(e @ PresetError::Syntax { .. }) => e.to_string(),
            other => panic!("{to}: a syntax error, not {other:?}"),
        }
    }

    #[test]
    fn a_number_that_runs_on_names_its_field_and_what_it_wants() {
        let m = problem("segments_along: 600,", "segments_along: 600.5,");
        assert!(
            m.contains(
                "field `scene.shape.Tube.segments_along`: must be a whole number from 3 to 65536; found `600.5`"
            ),
            "{m}"
        );
        let m = problem("shininess: 90.0,", "shininess: 0x5A,");
        assert!(
            m.contains("field `scene.materials[0].shininess`: must be a number from 0 to 10000; found `0x5A`"),
            "{m}"
        );
        assert!(m.contains("hexadecimal"), "{m}");
        let m = problem("version: 3,", "version: 2.0,");
        assert!(m.contains("field `version`: must be a whole number (the format version); found `2.0`"), "{m}");
        let m = problem("p: 2,", "p: -2,");
        assert!(m.contains("field `scene.shape.Tube.p`: must be a whole number from 0 to 64; found `-2`"), "{m}");
        let m = problem("radius: 0.12,", "radius: 0.12.3,");
        assert!(
            m.contains("field `scene.shape.Tube.radius`: must be a number above 0 to 1000000; found `0.12.3`"),
            "{m}"
        );
        let m = problem("position: (2.0, 3.0, 2.0)", "position: (2.0, \"a\", 2.0)");
        assert!(
            m.contains("field `scene.light.position.y`: must be a number from -1000000 to 1000000; found `\"a\"`"),
            "{m}"
        );
        let m = problem("position: (2.0, 3.0, 2.0)", "position: (2.0, 3.0)");
        assert!(m.contains("field `scene.light.position`: expected a sequence of 3 numbers, found 2"), "{m}");
        let m = problem("position: (2.0, 3.0, 2.0)", "position: (2.0, 3.5.1, 2.0)");
        assert!(
            m.contains("field `scene.light.position.y`: must be a number from -1000000 to 1000000; found `3.5.1`"),
            "{m}"
        );
    }

    #[test]
    fn no_type_name_of_the_program_reaches_the_user() {
        let m = problem("(\n    version", "PresetFile(\n    version");
        assert!(m.contains("without a type name: found `PresetFile`"), "{m}");
        let m = problem("shading: TwoMaterialPhong", "shading: Foo");
        assert!(m.contains("`Foo` is not one of `TwoMaterialPhong`"), "{m}");
        assert!(!m.contains("ShadingMode"), "{m}");
    }
}
