//! glTF 2.0 (`.gltf` with embedded or external buffers, `.glb`) through the
//! `gltf` crate. Buffers are read here (never by the crate): a data URI is
//! decoded, an external file goes through the mask path policy and
//! [`crate::fsio`]. The default scene's nodes place the meshes; with no
//! scene, every mesh is taken as it is.

use std::path::{Path, PathBuf};

use base64::Engine;
use glam::{Mat3, Mat4, Vec2, Vec3};
use gltf::Semantic;
use gltf::mesh::Mode;

use super::builder::{MeshBuilder, Primitive};
use super::gltf_check::{Use, check_accessor, check_glb_framing, check_primitive_accessors};
use super::{MAX_MODEL_BYTES, ModelData, ModelError};
use crate::{budget, fsio};

/// Deepest node hierarchy followed, and most node visits (a hierarchy that
/// places one mesh many times cannot multiply without bound).
const MAX_DEPTH: usize = 64;
const MAX_NODE_VISITS: usize = 1 << 16;

/// Parses a glTF or GLB read from `path`.
pub(super) fn parse(bytes: &[u8], path: &Path) -> Result<ModelData, ModelError> {
    let invalid = |e: gltf::Error| {
        ModelError::malformed(path, "file", format!("not a valid glTF (truncated or malformed?): {e}"))
    };
    // Framed, read without the crate's validation, checked where that
    // validation would panic, then validated.
    if bytes.starts_with(b"glTF") {
        check_glb_framing(bytes, path)?;
    }
    let unchecked = gltf::Gltf::from_slice_without_validation(bytes).map_err(invalid)?;
    check_primitive_accessors(unchecked.document.as_json(), path)?;
    let document = gltf::Document::from_json(unchecked.document.into_json()).map_err(invalid)?;
    let gltf = gltf::Gltf { document, blob: unchecked.blob };
    let buffers = read_buffers(&gltf, path)?;
    let mut builder = MeshBuilder::new(path);
    let root = gltf.document.as_json();
    let mut add = |mesh: gltf::Mesh, transform: Mat4| add_mesh(&mut builder, root, &buffers, path, mesh, transform);
    match gltf.document.default_scene().or_else(|| gltf.document.scenes().next()) {
        Some(scene) => {
            let mut stack: Vec<(gltf::Node, Mat4, usize)> =
                scene.nodes().map(|node| (node, Mat4::IDENTITY, 0)).collect();
            let mut visits = 0;
            while let Some((node, parent, depth)) = stack.pop() {
                visits += 1;
                if depth > MAX_DEPTH || visits > MAX_NODE_VISITS {
                    let problem = "the node hierarchy is too deep or places meshes too many times";
                    return Err(ModelError::malformed(path, format!("nodes[{}]", node.index()), problem));
                }
                let transform = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
                if let Some(mesh) = node.mesh() {
                    add(mesh, transform)?;
                }
                stack.extend(node.children().map(|child| (child, transform, depth + 1)));
            }
        }
        None => {
            for mesh in gltf.document.meshes() {
                add(mesh, Mat4::IDENTITY)?;
            }
        }
    }
    Ok(builder.finish())
}

/// Every buffer's bytes, checked against the length the file declares.
fn read_buffers(gltf: &gltf::Gltf, path: &Path) -> Result<Vec<Vec<u8>>, ModelError> {
    gltf.document
        .buffers()
        .map(|buffer| {
            let element = format!("buffers[{}]", buffer.index());
            let data = match buffer.source() {
                gltf::buffer::Source::Bin => gltf
                    .blob
                    .clone()
                    .ok_or_else(|| ModelError::malformed(path, &element, "refers to a binary chunk the file lacks"))?,
                gltf::buffer::Source::Uri(uri) => read_uri(uri, path, &element)?,
            };
            if data.len() < buffer.length() {
                let problem = format!("holds {} bytes; the file declares {}", data.len(), buffer.length());
                return Err(ModelError::malformed(path, element, problem));
            }
            Ok(data)
        })
        .collect()
}

/// A buffer's `uri`: a base64 data URI, or a file beside the model.
fn read_uri(uri: &str, path: &Path, element: &str) -> Result<Vec<u8>, ModelError> {
    if let Some(data) = uri.strip_prefix("data:") {
        let (_, encoded) = data
            .split_once(";base64,")
            .ok_or_else(|| ModelError::malformed(path, element, "a data URI that is not base64"))?;
        return base64::engine::general_purpose::STANDARD
            .decode(encoded)
            .map_err(|e| ModelError::malformed(path, element, format!("its base64 data is broken: {e}")));
    }
    let named = percent_decoded(uri);
    let location = external_buffer(path, &named).map_err(|why| ModelError::malformed(path, element, why))?;
    fsio::read_regular(&location, "model buffer", MAX_MODEL_BYTES).map_err(|e| match e.is_not_found() {
        true => ModelError::malformed(path, element, format!("its file `{}` is missing", fsio::shown(&location))),
        false => e.into(),
    })
}

/// Where an external buffer may be: the path policy of a preset's mask.
fn external_buffer(model: &Path, named: &str) -> Result<PathBuf, String> {
    fsio::inside_folder_of(model, named)
}

/// `%20` and the like decoded; anything malformed kept as written.
fn percent_decoded(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if bytes[i] == b'%'
            && let (Some(hi), Some(lo)) =
                (bytes.get(i + 1).and_then(|&b| hex(b)), bytes.get(i + 2).and_then(|&b| hex(b)))
        {
            out.push((hi * 16 + lo) as u8);
            i += 3;
            continue;
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

fn add_mesh(
    builder: &mut MeshBuilder,
    root: &gltf::json::Root,
    buffers: &[Vec<u8>],
    path: &Path,
    mesh: gltf::Mesh,
    transform: Mat4,
) -> Result<(), ModelError> {
    let linear = Mat3::from_mat4(transform);
    for primitive in mesh.primitives() {
        let element = format!("meshes[{}].primitives[{}]", mesh.index(), primitive.index());
        let Some(triangles) = triangle_mode(primitive.mode()) else {
            builder.skip_primitive();
            continue;
        };
        check_primitive(root, &primitive, buffers, path, &element)?;
        let mut read = read_primitive(&primitive, buffers, transform, path, element)?;
        read.indices = triangles(&read.indices);
        if linear.determinant() < 0.0 {
            // A mirroring node turns the faces inside out: the spec has the
            // winding flipped so front faces (and derived normals) stay outside.
            read.indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
        }
        builder.add(read)?;
    }
    Ok(())
}

/// Checks each accessor `primitive` reads before the crate's readers see it.
fn check_primitive(
    root: &gltf::json::Root,
    primitive: &gltf::Primitive,
    buffers: &[Vec<u8>],
    path: &Path,
    element: &str,
) -> Result<(), ModelError> {
    let read = [
        (Semantic::Positions, Use::Position),
        (Semantic::Normals, Use::Normal),
        (Semantic::Tangents, Use::Tangent),
        (Semantic::TexCoords(0), Use::TexCoord),
    ];
    for (semantic, use_) in read {
        if let Some(accessor) = primitive.get(&semantic) {
            let at = format!("{element}.attributes[{semantic:?}]");
            check_accessor(root, accessor.index(), use_, buffers, path, &at)?;
        }
    }
    if let Some(indices) = primitive.indices() {
        check_accessor(root, indices.index(), Use::Indices, buffers, path, &format!("{element}.indices"))?;
    }
    Ok(())
}

/// A checked primitive's arrays, placed by `transform` (normals by its
/// inverse transpose), each reserved fallibly (the budget was asked for
/// each); its indices as the file lists them (all vertices in order when
/// it lists none).
fn read_primitive(
    primitive: &gltf::Primitive,
    buffers: &[Vec<u8>],
    transform: Mat4,
    path: &Path,
    element: String,
) -> Result<Primitive, ModelError> {
    let linear = Mat3::from_mat4(transform);
    let normal_matrix = if linear.determinant().abs() > 1e-30 { linear.inverse().transpose() } else { linear };
    let reader = primitive.reader(|buffer| buffers.get(buffer.index()).map(Vec::as_slice));
    // Each array's refusal names its primitive and attribute.
    let what = |array: &'static str| {
        let element = element.clone();
        move || format!("{element}'s {array} array")
    };
    let refused = |cause| ModelError::Budget { path: path.to_owned(), cause };
    let positions = reader
        .read_positions()
        .ok_or_else(|| ModelError::malformed(path, &element, "has no POSITION attribute"))?
        .map(|p| transform.transform_point3(Vec3::from(p)));
    let positions: Vec<Vec3> = budget::try_collect(what("POSITION"), positions).map_err(refused)?;
    ModelError::stop_if_cancelled(path)?;
    let normals = reader.read_normals().map(|it| it.map(|n| normal_matrix * Vec3::from(n)));
    let normals = normals.map(|it| budget::try_collect(what("NORMAL"), it)).transpose().map_err(refused)?;
    // A mirroring node (negative determinant) mirrors the texture's frame too.
    let mirror = if linear.determinant() < 0.0 { -1.0 } else { 1.0 };
    let tangents =
        reader.read_tangents().map(|it| it.map(|t| (linear * Vec3::new(t[0], t[1], t[2])).extend(t[3] * mirror)));
    let tangents = tangents.map(|it| budget::try_collect(what("TANGENT"), it)).transpose().map_err(refused)?;
    let uvs = reader.read_tex_coords(0).map(|it| it.into_f32().map(Vec2::from));
    let uvs = uvs.map(|it| budget::try_collect(what("TEXCOORD_0"), it)).transpose().map_err(refused)?;
    ModelError::stop_if_cancelled(path)?;
    let indices = match reader.read_indices() {
        Some(indices) => budget::try_collect(what("indices"), indices.into_u32()),
        None => budget::try_collect(what("indices"), 0..positions.len() as u32),
    }
    .map_err(refused)?;
    Ok(Primitive { element, positions, normals, tangents, uvs, indices })
}

/// Turns a primitive's index list into a triangle list.
type Triangulate = fn(&[u32]) -> Vec<u32>;

/// The function that turns a mode's index list into a triangle list, for surface modes.
fn triangle_mode(mode: Mode) -> Option<Triangulate> {
    match mode {
        Mode::Triangles => Some(|list| list[..list.len() / 3 * 3].to_vec()),
        Mode::TriangleStrip => Some(|list| {
            (2..list.len())
                .flat_map(|k| {
                    if k % 2 == 0 { [list[k - 2], list[k - 1], list[k]] } else { [list[k - 1], list[k - 2], list[k]] }
                })
                .collect()
        }),
        Mode::TriangleFan => Some(|list| (2..list.len()).flat_map(|k| [list[0], list[k - 1], list[k]]).collect()),
        Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangulated(mode: Mode, count: u32) -> Vec<u32> {
        let list: Vec<u32> = (0..count).collect();
        triangle_mode(mode).expect("a surface mode")(&list)
    }

    #[test]
    fn strips_and_fans_become_triangle_lists_with_the_same_winding() {
        // A strip flips every other triangle so all face the same way.
        let strip = [0, 1, 2, 2, 1, 3, 2, 3, 4, 4, 3, 5, 4, 5, 6];
        assert_eq!(triangulated(Mode::TriangleStrip, 7), strip);
        assert_eq!(triangulated(Mode::TriangleFan, 6), [0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5]);
        assert_eq!(triangulated(Mode::Triangles, 8), [0, 1, 2, 3, 4, 5], "a partial triangle is dropped");
        assert!(triangulated(Mode::TriangleStrip, 2).is_empty());
        assert!(triangle_mode(Mode::LineStrip).is_none() && triangle_mode(Mode::Points).is_none());
    }
}
