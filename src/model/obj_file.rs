//! Wavefront OBJ through `tobj`: polygons triangulated, one index per
//! corner, materials ignored (phongmix's own two materials shade it).

use std::path::Path;

use glam::{Vec2, Vec3};

use super::builder::{MeshBuilder, Primitive};
use super::{ModelData, ModelError};
use crate::budget;

/// Parses OBJ text read from `path`.
pub(super) fn parse(bytes: &[u8], path: &Path) -> Result<ModelData, ModelError> {
    let options = tobj::LoadOptions { single_index: true, triangulate: true, ignore_points: true, ignore_lines: true };
    let prepared = prepare(bytes);
    let text = prepared.text.as_deref().map_or(bytes, str::as_bytes);
    // tobj resolves a relative (negative) index and bounds-checks an
    // index by arithmetic that wraps (an index below the first, or past
    // usize::MAX / 3, slips through to a panic): where a face has either,
    // the corners are checked by line before tobj sees them.
    if risky_indices(text)
        && let Some((line, problem)) = first_bad_face(&String::from_utf8_lossy(text))
    {
        return Err(ModelError::malformed(path, format!("line {line}"), problem));
    }
    let mut reader = Polled(std::io::Cursor::new(text));
    let parsed = tobj::load_obj_buf(&mut reader, &options, |_| Err(tobj::LoadError::OpenFileFailed));
    ModelError::stop_if_cancelled(path)?;
    let (objects, _) = parsed.map_err(|e| located(e, text, path))?;
    // tobj drops a texture coordinate or normal index past those defined
    // (none at all) without a word: where an attribute came out missing
    // and the faces name some, the corners are checked by line.
    let lacking = objects.iter().any(|o| o.mesh.texcoords.is_empty() || o.mesh.normals.is_empty());
    if lacking
        && text.contains(&b'/')
        && let Some((line, problem)) = first_bad_face(&String::from_utf8_lossy(text))
    {
        return Err(ModelError::malformed(path, format!("line {line}"), problem));
    }
    let mut builder = MeshBuilder::new(path);
    for _ in 0..prepared.left_out {
        builder.skip_primitive();
    }
    for (k, object) in objects.into_iter().enumerate() {
        ModelError::stop_if_cancelled(path)?;
        let primitive = primitive(k, object).map_err(|cause| ModelError::Budget { path: path.to_owned(), cause })?;
        builder.add(primitive)?;
    }
    Ok(builder.finish())
}

/// The text for tobj, read through a check of the import's cancel request:
/// once cancelled, the next read fails and tobj stops.
struct Polled<R>(R);

impl<R: std::io::Read> std::io::Read for Polled<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        self.0.read(buf)
    }
}

impl<R: std::io::BufRead> std::io::BufRead for Polled<R> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        if crate::cancel::requested() {
            return Err(std::io::Error::other("cancelled"));
        }
        self.0.fill_buf()
    }

    fn consume(&mut self, amount: usize) {
        self.0.consume(amount);
    }
}

/// The text tobj is given: point (`p`) and line (`l`) elements, and faces
/// of fewer than three corners, left out and counted (they are not
/// surfaces; tobj would read a polyline of three or more points as a
/// face, and drop a two-corner face without a word), and a one-component texture coordinate (`vt u`,
/// valid OBJ) given its v = 0. Lines keep their numbers, so messages still
/// name the file's own line.
struct Prepared {
    /// The rewritten text; None when the file needed no change.
    text: Option<String>,
    /// Point and line elements left out.
    left_out: u32,
}

fn prepare(bytes: &[u8]) -> Prepared {
    let needs = |line: &str| {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("l" | "p") => true,
            // A face of one or two corners is a point or a line, not a surface.
            Some("f") => words.count() < 3,
            Some("vt") => words.count() == 1,
            _ => false,
        }
    };
    let source = String::from_utf8_lossy(bytes);
    // A cancelled import stops scanning (tobj's first read then stops it).
    let scanning = |(k, _): &(usize, &str)| k % 65536 != 0 || !crate::cancel::requested();
    if !source.lines().enumerate().take_while(scanning).any(|(_, line)| needs(line)) {
        return Prepared { text: None, left_out: 0 };
    }
    let mut text = String::with_capacity(source.len() + 64);
    let mut left_out = 0;
    for line in source.lines() {
        if needs(line) {
            if line.trim_start().starts_with("vt") {
                text.push_str(line);
                text.push_str(" 0");
            } else {
                left_out += 1;
            }
        } else {
            text.push_str(line);
        }
        text.push('\n');
    }
    Prepared { text: Some(text), left_out }
}

/// One object as a primitive; its arrays reserved fallibly.
fn primitive(k: usize, object: tobj::Model) -> Result<Primitive, budget::BudgetError> {
    let mesh = object.mesh;
    let element = if object.name.is_empty() || object.name == "unnamed_object" {
        format!("object {k}")
    } else {
        format!("object `{}`", object.name.escape_debug())
    };
    let what = |array: &str| format!("{element}'s {array}");
    let positions: Vec<Vec3> =
        budget::try_collect(|| what("positions"), mesh.positions.chunks_exact(3).map(Vec3::from_slice))?;
    let count = positions.len();
    // tobj gives an attribute only some faces had as a short list: treat it as absent.
    let normals = (mesh.normals.len() == count * 3)
        .then(|| budget::try_collect(|| what("normals"), mesh.normals.chunks_exact(3).map(Vec3::from_slice)))
        .transpose()?;
    let uvs = (mesh.texcoords.len() == count * 2)
        .then(|| {
            budget::try_collect(|| what("texture coordinates"), mesh.texcoords.chunks_exact(2).map(Vec2::from_slice))
        })
        .transpose()?;
    Ok(Primitive { element, normals, tangents: None, uvs, positions, indices: mesh.indices })
}

/// tobj's error with the line it concerns, found by a second look at the text.
fn located(error: tobj::LoadError, bytes: &[u8], path: &Path) -> ModelError {
    use tobj::LoadError as E;
    let text = String::from_utf8_lossy(bytes);
    let found = match error {
        E::FaceVertexOutOfBounds | E::FaceTexCoordOutOfBounds | E::FaceNormalOutOfBounds => first_bad_face(&text),
        E::PositionParseError | E::ColorParseError | E::ScalingByZeroError => first_bad_element(&text, "v"),
        E::NormalParseError => first_bad_element(&text, "vn"),
        E::TexcoordParseError => first_bad_element(&text, "vt"),
        E::FaceParseError => first_unreadable_corner(&text),
        _ => None,
    };
    match found {
        Some((line, problem)) => ModelError::malformed(path, format!("line {line}"), problem),
        None => ModelError::malformed(path, "file", error.to_string()),
    }
}

/// Whether a face line has a relative (negative) index or one of ten or
/// more digits: a byte scan of the `f` lines, cheap beside tobj's parse.
fn risky_indices(text: &[u8]) -> bool {
    let scanning = |(k, _): &(usize, &[u8])| k % 65536 != 0 || !crate::cancel::requested();
    text.split(|&b| b == b'\n').enumerate().take_while(scanning).any(|(_, line)| {
        let line = line.trim_ascii_start();
        line.len() > 1
            && line[0] == b'f'
            && line[1].is_ascii_whitespace()
            && (line.contains(&b'-') || line.split(|b| !b.is_ascii_digit()).any(|digits| digits.len() >= 10))
    })
}

/// The first face corner that refers past the vertices, texture
/// coordinates or normals defined before it: (line, problem). One pass.
fn first_bad_face(text: &str) -> Option<(usize, String)> {
    let kinds = ["v", "vt", "vn"];
    let names = ["vertex", "texture coordinate", "normal"];
    let mut defined = [0i64; 3];
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else { continue };
        if let Some(kind) = kinds.iter().position(|k| *k == keyword) {
            defined[kind] += 1;
            continue;
        }
        if keyword != "f" {
            continue;
        }
        for corner in words {
            for (slot, part) in corner.split('/').enumerate().take(3) {
                let Ok(index) = part.parse::<i64>() else { continue };
                let resolved = if index < 0 { defined[slot] + index + 1 } else { index };
                if resolved < 1 || resolved > defined[slot] {
                    let problem = format!(
                        "face corner `{}` refers to {} {index}, but only {} are defined before it",
                        corner.escape_debug(),
                        names[slot],
                        defined[slot]
                    );
                    return Some((number + 1, problem));
                }
            }
        }
    }
    None
}

/// The first face corner that is not `v`, `v/vt`, `v//vn` or `v/vt/vn`
/// with non-zero whole numbers: (line, problem).
fn first_unreadable_corner(text: &str) -> Option<(usize, String)> {
    let readable = |corner: &str| {
        let parts: Vec<&str> = corner.split('/').collect();
        let index = |s: &str| s.parse::<i64>().is_ok_and(|i| i != 0);
        match parts.as_slice() {
            [v] => index(v),
            [v, t] => index(v) && index(t),
            [v, t, n] => index(v) && (t.is_empty() || index(t)) && index(n),
            _ => false,
        }
    };
    text.lines().enumerate().find_map(|(number, line)| {
        let mut words = line.split_whitespace();
        if words.next() != Some("f") {
            return None;
        }
        let bad = words.find(|corner| !readable(corner))?;
        let problem = format!(
            "face corner `{}` is not a corner: OBJ writes v, v/vt, v//vn or v/vt/vn with whole numbers",
            bad.escape_debug()
        );
        Some((number + 1, problem))
    })
}

/// The first `keyword` line (`v`, `vt`, `vn`) that is not that element:
/// a value that is not a number, too few or too many of them, or a w of
/// 0: (line, problem).
fn first_bad_element(text: &str, keyword: &str) -> Option<(usize, String)> {
    let (element, wants, allowed): (&str, &str, &[usize]) = match keyword {
        "v" => ("a vertex position", "3 (x y z), 4 (with w) or 6 (with a colour)", &[3, 4, 6]),
        "vt" => ("a texture coordinate", "1 to 3 (u v w)", &[1, 2, 3]),
        _ => ("a normal", "3 (x y z)", &[3]),
    };
    text.lines().enumerate().find_map(|(number, line)| {
        let mut words = line.split_whitespace();
        if words.next() != Some(keyword) {
            return None;
        }
        let values: Vec<&str> = words.collect();
        let shown = || line.chars().take(60).collect::<String>().escape_debug().to_string();
        let problem = if values.iter().any(|w| w.parse::<f32>().is_err()) {
            format!("`{}` has a value that is not a number", shown())
        } else if !allowed.contains(&values.len()) {
            format!("`{}` has {} numbers; {element} has {wants}", shown(), values.len())
        } else if keyword == "v" && values.len() == 4 && values[3].parse::<f32>().is_ok_and(|w| w == 0.0) {
            format!("`{}` has w = 0: the position is divided by w", shown())
        } else {
            return None;
        };
        Some((number + 1, problem))
    })
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    #[test]
    fn polylines_and_points_are_left_out_and_counted_not_read_as_faces() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nl 1 2 3 4\np 1\nf 1 2 3\n";
        let data = super::parse(text.as_bytes(), Path::new("lines.obj")).expect("a model");
        assert_eq!(data.triangle_count(), 1, "only the face is a surface");
        assert_eq!(data.report.skipped_primitives, 2);
        assert!(data.report.notes.iter().any(|n| n.contains("2 point or line")), "{:?}", data.report.notes);
    }

    #[test]
    fn an_element_with_the_wrong_count_of_numbers_names_its_line() {
        let face = "f 1 2 3\n";
        for (lists, expected) in [
            ("v 0 0 0\nv 1 0\nv 0 1 0\n", "line 2: `v 1 0` has 2 numbers; a vertex position has 3"),
            ("v 0 0 0\nv 1 0 0 1 1\nv 0 1 0\n", "line 2: `v 1 0 0 1 1` has 5 numbers"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0 0\n", "line 3: `v 0 1 0 0` has w = 0"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0\n", "line 4: `vn 0 0` has 2 numbers; a normal has 3"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt\n", "line 4: `vt` has 0 numbers; a texture coordinate has 1 to 3"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 z\n", "line 3: `v 0 1 z` has a value that is not a number"),
        ] {
            let text = format!("{lists}{face}");
            let message = super::parse(text.as_bytes(), Path::new("n.obj")).unwrap_err().to_string();
            assert!(message.contains("n.obj") && message.contains(expected), "{text}: {message}");
        }
    }

    #[test]
    fn faces_of_one_or_two_corners_are_left_out_and_counted() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\nf 3\nf 1 2 3\n";
        let data = super::parse(text.as_bytes(), Path::new("short.obj")).expect("a model");
        assert_eq!(data.triangle_count(), 1);
        assert_eq!(data.report.skipped_primitives, 2, "{:?}", data.report.notes);
    }

    #[test]
    fn a_corner_that_is_no_corner_or_refers_past_its_lists_names_its_line() {
        for (text, expected) in [
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "line 4: face corner `x` is not a corner"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/5 2 3\n", "line 4: face corner `1/5` refers to texture coordinate 5"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//2 2//1 3//1\n", "refers to normal 2"),
        ] {
            let message = super::parse(text.as_bytes(), Path::new("c.obj")).unwrap_err().to_string();
            assert!(message.contains("c.obj") && message.contains(expected), "{message}");
        }
    }

    #[test]
    fn a_one_component_texture_coordinate_is_read_with_v_0() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.25\nvt 0.5\nvt 0.75\nf 1/1 2/2 3/3\n";
        let data = super::parse(text.as_bytes(), Path::new("u.obj")).expect("a model");
        let uvs = data.uvs.expect("texture coordinates from the file");
        let mut us: Vec<f32> = uvs.iter().map(|uv| uv.x).collect();
        us.sort_by(f32::total_cmp);
        assert_eq!(us, [0.25, 0.5, 0.75]);
        assert!(uvs.iter().all(|uv| uv.y == 0.0), "v = 0: {uvs:?}");
    }
}
