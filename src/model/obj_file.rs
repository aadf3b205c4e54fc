//! Wavefront OBJ: read on every core (`obj_reader`), polygons
//! triangulated as fans, materials ignored (phongmix's own two materials
//! shade it); a malformed file is read again line by line here, so its
//! message names the line and the element.

use std::path::Path;

use glam::{Vec2, Vec3};

use super::builder::{MeshBuilder, Primitive};
use super::obj_reader::{self, NONE, ObjObject, ObjText, Stop};
use super::{ModelData, ModelError};
use crate::budget;

/// Parses OBJ text read from `path`.
pub(super) fn parse(bytes: &[u8], path: &Path) -> Result<ModelData, ModelError> {
    let text = match obj_reader::read(bytes) {
        Ok(text) => text,
        Err(Stop::Cancelled) => return Err(ModelError::Cancelled { path: path.to_owned() }),
        Err(Stop::Budget(cause)) => return Err(ModelError::Budget { path: path.to_owned(), cause }),
        Err(Stop::Malformed) => return Err(diagnose(bytes, path)),
    };
    let mut builder = MeshBuilder::new(path);
    for _ in 0..text.left_out {
        builder.skip_primitive();
    }
    for (k, object) in text.objects.iter().enumerate() {
        ModelError::stop_if_cancelled(path)?;
        let primitive =
            primitive(k, object, &text).map_err(|cause| ModelError::Budget { path: path.to_owned(), cause })?;
        builder.add(primitive)?;
    }
    Ok(builder.finish())
}

/// One object as a primitive, its arrays reserved fallibly; an attribute
/// only some of its corners give is treated as absent.
fn primitive(k: usize, object: &ObjObject, text: &ObjText) -> Result<Primitive, budget::BudgetError> {
    let element = if object.name == "unnamed_object" {
        format!("object {k}")
    } else {
        format!("object `{}`", object.name.escape_debug())
    };
    let what = |array: &str| format!("{element}'s {array}");
    let vertices = &object.vertices;
    let positions =
        budget::try_collect(|| what("positions"), vertices.iter().map(|c| Vec3::from(text.positions[c[0] as usize])))?;
    let normals = vertices
        .iter()
        .all(|c| c[2] != NONE)
        .then(|| {
            budget::try_collect(|| what("normals"), vertices.iter().map(|c| Vec3::from(text.normals[c[2] as usize])))
        })
        .transpose()?;
    let uvs = vertices
        .iter()
        .all(|c| c[1] != NONE)
        .then(|| {
            budget::try_collect(
                || what("texture coordinates"),
                vertices.iter().map(|c| Vec2::from(text.uvs[c[1] as usize])),
            )
        })
        .transpose()?;
    let indices = budget::try_collect(|| what("indices"), object.indices.iter().copied())?;
    Ok(Primitive { element, normals, tangents: None, uvs, positions, indices })
}

/// The message for a file the reader found malformed: the first line
/// that breaks one of its rules (the same rules, read in file order).
fn diagnose(bytes: &[u8], path: &Path) -> ModelError {
    let text = String::from_utf8_lossy(bytes);
    let found = [
        first_bad_element(&text, "v"),
        first_bad_element(&text, "vt"),
        first_bad_element(&text, "vn"),
        first_unreadable_corner(&text),
        first_bad_face(&text),
    ]
    .into_iter()
    .flatten()
    .min_by_key(|(line, _)| *line);
    match found {
        Some((line, problem)) => ModelError::malformed(path, format!("line {line}"), problem),
        None => ModelError::malformed(path, "file", "is not an OBJ file phongmix can read"),
    }
}

/// A line's words as text, up to a `#` comment.
fn line_words(line: &str) -> impl Iterator<Item = &str> {
    line.split('#').next().unwrap_or_default().split_whitespace()
}

/// The first face corner that refers past the vertices, texture
/// coordinates or normals defined before it: (line, problem). One pass.
fn first_bad_face(text: &str) -> Option<(usize, String)> {
    let kinds = ["v", "vt", "vn"];
    let names = ["vertex", "texture coordinate", "normal"];
    let mut defined = [0i64; 3];
    for (number, line) in text.lines().enumerate() {
        let mut words = line_words(line);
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
        let mut words = line_words(line);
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
        let mut words = line_words(line);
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
        // Nothing but lines: the file is refused, saying what was left out.
        let message =
            crate::model::parse(b"v 0 0 0\nv 1 0 0\nf 1 2\n", crate::model::ModelFormat::Obj, Path::new("l.obj"))
                .unwrap_err()
                .to_string();
        assert!(message.contains("no triangles") && message.contains("1 point, line"), "{message}");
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
