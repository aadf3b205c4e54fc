//! Wavefront OBJ through `tobj`: polygons triangulated, one index per
//! corner, materials ignored (phongmix's own two materials shade it).

use std::path::Path;

use glam::{Vec2, Vec3};

use super::builder::{MeshBuilder, Primitive};
use super::{ModelData, ModelError};

/// Parses OBJ text read from `path`.
pub(super) fn parse(bytes: &[u8], path: &Path) -> Result<ModelData, ModelError> {
    let options = tobj::LoadOptions { single_index: true, triangulate: true, ignore_points: true, ignore_lines: true };
    let mut reader = std::io::Cursor::new(bytes);
    let (objects, _) = tobj::load_obj_buf(&mut reader, &options, |_| Err(tobj::LoadError::OpenFileFailed))
        .map_err(|e| located(e, bytes, path))?;
    let mut builder = MeshBuilder::new(path);
    for (k, object) in objects.iter().enumerate() {
        builder.add(primitive(k, object))?;
    }
    Ok(builder.finish())
}

fn primitive(k: usize, object: &tobj::Model) -> Primitive {
    let mesh = &object.mesh;
    let element = if object.name.is_empty() || object.name == "unnamed_object" {
        format!("object {k}")
    } else {
        format!("object `{}`", object.name.escape_debug())
    };
    let positions: Vec<Vec3> = mesh.positions.chunks_exact(3).map(Vec3::from_slice).collect();
    let count = positions.len();
    // tobj gives an attribute only some faces had as a short list: treat it as absent.
    let vec3s = |values: &[f32]| {
        let list: Vec<Vec3> = values.chunks_exact(3).map(Vec3::from_slice).collect();
        (list.len() == count).then_some(list)
    };
    let uvs: Vec<Vec2> = mesh.texcoords.chunks_exact(2).map(Vec2::from_slice).collect();
    Primitive {
        element,
        normals: vec3s(&mesh.normals),
        tangents: None,
        uvs: (uvs.len() == count).then_some(uvs),
        positions,
        indices: mesh.indices.clone(),
    }
}

/// tobj's error with the line it concerns, found by a second look at the text.
fn located(error: tobj::LoadError, bytes: &[u8], path: &Path) -> ModelError {
    use tobj::LoadError as E;
    let text = String::from_utf8_lossy(bytes);
    let found = match error {
        E::FaceVertexOutOfBounds => first_bad_face(&text, 0),
        E::FaceTexCoordOutOfBounds => first_bad_face(&text, 1),
        E::FaceNormalOutOfBounds => first_bad_face(&text, 2),
        E::PositionParseError => first_unparsable(&text, "v"),
        E::NormalParseError => first_unparsable(&text, "vn"),
        E::TexcoordParseError => first_unparsable(&text, "vt"),
        _ => None,
    };
    match found {
        Some((line, problem)) => ModelError::malformed(path, format!("line {line}"), problem),
        None => ModelError::malformed(path, "file", error.to_string()),
    }
}

/// The first face corner whose `slot` (0 vertex, 1 texture coordinate, 2
/// normal) refers past the entries defined before it: (line, problem).
fn first_bad_face(text: &str, slot: usize) -> Option<(usize, String)> {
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
            let Some(Ok(index)) = corner.split('/').nth(slot).filter(|s| !s.is_empty()).map(str::parse::<i64>) else {
                continue;
            };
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
    None
}

/// The first `keyword` line whose numbers do not parse: (line, problem).
fn first_unparsable(text: &str, keyword: &str) -> Option<(usize, String)> {
    text.lines().enumerate().find_map(|(number, line)| {
        let mut words = line.split_whitespace();
        (words.next() == Some(keyword) && words.any(|w| w.parse::<f32>().is_err())).then(|| {
            let shown: String = line.chars().take(60).collect();
            (number + 1, format!("`{}` has a value that is not a number", shown.escape_debug()))
        })
    })
}
