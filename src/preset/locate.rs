//! Finds where a field path such as `scene.materials[1].shininess` is written
//! in a RON text, so a validation problem can be reported at line:column.
//!
//! A small tokenizer is enough: RON values nest with `(`, `[` and `{`, fields
//! are `name: value`, enum variants are `Name(...)`, and vectors are tuples
//! whose elements the validator calls `x`, `y`, `z`.

/// A 1-based line and column (in characters) in a text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TextPosition {
    /// Line number, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub col: usize,
}

#[derive(Clone, Debug, PartialEq)]
enum Kind {
    Ident(String),
    Open,
    Close,
    Colon,
    Comma,
    Other,
}

struct Token {
    kind: Kind,
    at: TextPosition,
}

fn tokenize(text: &str) -> Vec<Token> {
    let chars: Vec<char> = text.chars().collect();
    let mut tokens = Vec::new();
    let (mut i, mut line, mut col) = (0, 1, 1);
    let advance = |i: &mut usize, line: &mut usize, col: &mut usize| {
        if chars[*i] == '\n' {
            *line += 1;
            *col = 1;
        } else {
            *col += 1;
        }
        *i += 1;
    };
    while i < chars.len() {
        let c = chars[i];
        let at = TextPosition { line, col };
        if c.is_whitespace() {
            advance(&mut i, &mut line, &mut col);
        } else if c == '/' && chars.get(i + 1) == Some(&'/') {
            while i < chars.len() && chars[i] != '\n' {
                advance(&mut i, &mut line, &mut col);
            }
        } else if c == '/' && chars.get(i + 1) == Some(&'*') {
            // Block comments nest in RON: `/* a /* b */ c */` is one comment.
            let mut depth = 0usize;
            while i < chars.len() {
                let pair = (chars[i], chars.get(i + 1).copied());
                let steps = match pair {
                    ('/', Some('*')) => {
                        depth += 1;
                        2
                    }
                    ('*', Some('/')) => {
                        depth -= 1;
                        2
                    }
                    _ => 1,
                };
                for _ in 0..steps {
                    advance(&mut i, &mut line, &mut col);
                }
                if depth == 0 {
                    break;
                }
            }
        } else if let Some(hashes) = raw_string_start(&chars[i..]) {
            // `r"…"` or `r#"…"#`: no escapes; ends at a quote followed by as many `#`.
            for _ in 0..hashes + 2 {
                advance(&mut i, &mut line, &mut col);
            }
            while i < chars.len() && !raw_string_end(&chars[i..], hashes) {
                advance(&mut i, &mut line, &mut col);
            }
            for _ in 0..(hashes + 1).min(chars.len() - i) {
                advance(&mut i, &mut line, &mut col);
            }
            tokens.push(Token { kind: Kind::Other, at });
        } else if c == '"' || c == '\'' {
            advance(&mut i, &mut line, &mut col);
            while i < chars.len() && chars[i] != c {
                if chars[i] == '\\' && i + 1 < chars.len() {
                    advance(&mut i, &mut line, &mut col);
                }
                advance(&mut i, &mut line, &mut col);
            }
            if i < chars.len() {
                advance(&mut i, &mut line, &mut col);
            }
            tokens.push(Token { kind: Kind::Other, at });
        } else if c.is_alphanumeric() || c == '_' || c == '-' || c == '+' || c == '.' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || "_-+.".contains(chars[i])) {
                advance(&mut i, &mut line, &mut col);
            }
            let word: String = chars[start..i].iter().collect();
            let is_ident = c.is_alphabetic() || c == '_';
            tokens.push(Token { kind: if is_ident { Kind::Ident(word) } else { Kind::Other }, at });
        } else {
            let kind = match c {
                '(' | '[' | '{' => Kind::Open,
                ')' | ']' | '}' => Kind::Close,
                ':' => Kind::Colon,
                ',' => Kind::Comma,
                _ => Kind::Other,
            };
            tokens.push(Token { kind, at });
            advance(&mut i, &mut line, &mut col);
        }
    }
    tokens
}

/// The number of `#` of a raw string starting at `rest[0]` (`r"`, `r#"`, …), if one does.
fn raw_string_start(rest: &[char]) -> Option<usize> {
    if rest.first() != Some(&'r') {
        return None;
    }
    let hashes = rest[1..].iter().take_while(|&&c| c == '#').count();
    (rest.get(1 + hashes) == Some(&'"')).then_some(hashes)
}

/// True when `rest` starts with the closing quote of a raw string with `hashes` `#`.
fn raw_string_end(rest: &[char], hashes: usize) -> bool {
    rest.first() == Some(&'"') && rest.len() > hashes && rest[1..=hashes].iter().all(|&c| c == '#')
}

/// The start token index of each element directly inside the bracket at `open`.
fn elements(tokens: &[Token], open: usize) -> Vec<usize> {
    let mut starts = Vec::new();
    let mut depth = 0usize;
    let mut expecting = true;
    for (i, token) in tokens.iter().enumerate().skip(open + 1) {
        match token.kind {
            Kind::Close if depth == 0 => break,
            Kind::Comma if depth == 0 => {
                expecting = true;
                continue;
            }
            _ => {}
        }
        if expecting {
            starts.push(i);
            expecting = false;
        }
        match token.kind {
            Kind::Open => depth += 1,
            Kind::Close => depth -= 1,
            _ => {}
        }
    }
    starts
}

/// The bracket that opens the value starting at `start` (skipping a struct or variant name).
fn opening(tokens: &[Token], start: usize) -> Option<usize> {
    match tokens.get(start)?.kind {
        Kind::Open => Some(start),
        Kind::Ident(_) if tokens.get(start + 1)?.kind == Kind::Open => Some(start + 1),
        _ => None,
    }
}

/// One step of the walk: returns the token where the next value starts.
fn step(tokens: &[Token], value: usize, segment: &str) -> Option<usize> {
    if let Some(index) = segment.strip_prefix('[').and_then(|s| s.strip_suffix(']')) {
        let open = opening(tokens, value)?;
        return elements(tokens, open).get(index.parse::<usize>().ok()?).copied();
    }
    // An enum variant: `Name(inner)`, or a struct variant `Name(field: …)`
    // whose fields sit directly inside its parentheses.
    if tokens.get(value)?.kind == Kind::Ident(segment.to_owned()) && tokens.get(value + 1)?.kind == Kind::Open {
        let first = elements(tokens, value + 1).first().copied()?;
        let struct_variant = matches!(tokens[first].kind, Kind::Ident(_))
            && tokens.get(first + 1).is_some_and(|t| t.kind == Kind::Colon);
        return Some(if struct_variant { value + 1 } else { first });
    }
    let open = opening(tokens, value)?;
    let children = elements(tokens, open);
    let named = children.iter().find(|&&i| {
        tokens[i].kind == Kind::Ident(segment.to_owned()) && tokens.get(i + 1).is_some_and(|t| t.kind == Kind::Colon)
    });
    if let Some(&i) = named {
        return Some(i + 2);
    }
    let axis = ["x", "y", "z", "w"].iter().position(|a| *a == segment)?;
    children.get(axis).copied()
}

/// Splits `a.b[1].c` into `a`, `b`, `[1]`, `c`.
fn segments(path: &str) -> Vec<String> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let mut rest = part;
        while let Some(i) = rest.find('[') {
            if i > 0 {
                out.push(rest[..i].to_owned());
            }
            let end = rest[i..].find(']').map_or(rest.len(), |e| i + e + 1);
            out.push(rest[i..end].to_owned());
            rest = &rest[end..];
        }
        if !rest.is_empty() {
            out.push(rest.to_owned());
        }
    }
    out
}

/// Where the value of `field_path` starts in `text`; None if the text does
/// not spell that path out (the caller then reports no position).
pub fn locate(text: &str, field_path: &str) -> Option<TextPosition> {
    let tokens = tokenize(text);
    let mut value = 0;
    for segment in segments(field_path) {
        value = step(&tokens, value, &segment)?;
    }
    tokens.get(value).map(|t| t.at)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "// comment (\n(\n    version: 2,\n    scene: (\n        shape: Tube((p: 2, a: 1.0)),\n        materials: [\n            (shininess: 90.0),\n            (shininess: NaN, s: \"x,)\"),\n        ],\n        light: (position: (1.0, 2.0, inf)),\n    ),\n)\n";

    fn at(path: &str) -> Option<(usize, usize)> {
        locate(TEXT, path).map(|p| (p.line, p.col))
    }

    #[test]
    fn finds_fields_indices_variants_and_axes() {
        assert_eq!(at("version"), Some((3, 14)));
        assert_eq!(at("scene.shape.Tube.a"), Some((5, 31)));
        assert_eq!(at("scene.materials[1].shininess"), Some((8, 25)));
        assert_eq!(at("scene.light.position.z"), Some((10, 38)));
        let text = "(quality: (tessellation: Auto(target_px: 0.5), msaa: 1))";
        assert_eq!(locate(text, "quality.tessellation.Auto.target_px").map(|p| p.col), Some(42));
        assert_eq!(locate(text, "quality.msaa").map(|p| p.col), Some(54));
        // RON lets a struct carry its name: `Scene(…)` opens like `(…)`.
        let named = "(scene: Scene(light: Light(position: (1.0, 2.0, 3.0))))";
        assert_eq!(locate(named, "scene.light.position.y").map(|p| p.col), Some(44));
    }

    #[test]
    fn raw_strings_and_nested_comments_keep_positions() {
        let text = "(\n    a: r#\"x \"( ]\"#, /* one /* two */ still ( */\n    b: 5,\n)\n";
        assert_eq!(locate(text, "b").map(|p| (p.line, p.col)), Some((3, 8)));
        assert_eq!(locate("(a: r\"(\", b: 1)", "b").map(|p| p.col), Some(14));
    }

    #[test]
    fn unknown_paths_give_none() {
        assert_eq!(at("scene.camera"), None);
        assert_eq!(at("scene.materials[5]"), None);
        assert_eq!(locate("", "a.b"), None);
        assert_eq!(locate("((((", "a[3].b"), None);
    }
}
