//! Writes a [`ModelData`] as Wavefront OBJ or glTF 2.0, for the shipped
//! sample models and the tests that compare the two importers. Floats are
//! written in Rust's shortest round-trip form, so a model read back is the
//! same model bit for bit.

use std::fmt::Write as _;

use base64::Engine;

use super::ModelData;

/// The model as OBJ text: `v`, `vt`, `vn` and `f` lines (one index per corner).
pub fn to_obj(data: &ModelData) -> String {
    let mut out = format!("# {} — written by phongmix\n", data.name);
    for p in &data.positions {
        let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
    }
    for t in data.uvs.iter().flatten() {
        let _ = writeln!(out, "vt {} {}", t.x, t.y);
    }
    for n in data.normals.iter().flatten() {
        let _ = writeln!(out, "vn {} {} {}", n.x, n.y, n.z);
    }
    let corner = |i: u32| {
        let i = i + 1;
        match (data.uvs.is_some(), data.normals.is_some()) {
            (true, true) => format!("{i}/{i}/{i}"),
            (true, false) => format!("{i}/{i}"),
            (false, true) => format!("{i}//{i}"),
            (false, false) => format!("{i}"),
        }
    };
    for t in data.indices.chunks_exact(3) {
        let _ = writeln!(out, "f {} {} {}", corner(t[0]), corner(t[1]), corner(t[2]));
    }
    out
}

/// The binary buffer and the JSON that describes it, with `uri` naming the
/// buffer (`None`: the GLB's binary chunk).
fn gltf_parts(data: &ModelData, uri: Option<&str>) -> (String, Vec<u8>) {
    let mut bin: Vec<u8> = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut attributes = Vec::new();
    let mut add = |bytes: &[u8], count: usize, kind: &str, component: u32, target: u32, extra: String| {
        let offset = bin.len();
        bin.extend_from_slice(bytes);
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let view = views.len();
        views.push(format!(r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{},"target":{target}}}"#, bytes.len()));
        accessors.push(format!(
            r#"{{"bufferView":{view},"componentType":{component},"count":{count},"type":"{kind}"{extra}}}"#
        ));
        accessors.len() - 1
    };
    let (lo, hi) = data.bounds();
    let bounds = format!(r#","min":[{},{},{}],"max":[{},{},{}]"#, lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
    let n = data.positions.len();
    let position = add(bytemuck::cast_slice(&data.positions), n, "VEC3", 5126, 34962, bounds);
    attributes.push(format!(r#""POSITION":{position}"#));
    if let Some(normals) = &data.normals {
        let normal = add(bytemuck::cast_slice(normals), n, "VEC3", 5126, 34962, String::new());
        attributes.push(format!(r#""NORMAL":{normal}"#));
    }
    if let Some(tangents) = &data.tangents {
        let tangent = add(bytemuck::cast_slice(tangents), n, "VEC4", 5126, 34962, String::new());
        attributes.push(format!(r#""TANGENT":{tangent}"#));
    }
    if let Some(uvs) = &data.uvs {
        let uv = add(bytemuck::cast_slice(uvs), n, "VEC2", 5126, 34962, String::new());
        attributes.push(format!(r#""TEXCOORD_0":{uv}"#));
    }
    let indices = add(bytemuck::cast_slice(&data.indices), data.indices.len(), "SCALAR", 5125, 34963, String::new());
    let uri = uri.map(|u| format!(r#","uri":"{u}""#)).unwrap_or_default();
    let json = format!(
        concat!(
            r#"{{"asset":{{"version":"2.0","generator":"phongmix"}},"scene":0,"scenes":[{{"nodes":[0]}}],"#,
            r#""nodes":[{{"mesh":0}}],"meshes":[{{"primitives":[{{"attributes":{{{}}},"indices":{}}}]}}],"#,
            r#""buffers":[{{"byteLength":{}{}}}],"bufferViews":[{}],"accessors":[{}]}}"#
        ),
        attributes.join(","),
        indices,
        bin.len(),
        uri,
        views.join(","),
        accessors.join(",")
    );
    (json, bin)
}

/// The model as a `.gltf` whose buffer is embedded as a base64 data URI.
pub fn to_gltf(data: &ModelData) -> String {
    let (_, bin) = gltf_parts(data, None);
    let uri =
        format!("data:application/octet-stream;base64,{}", base64::engine::general_purpose::STANDARD.encode(&bin));
    gltf_parts(data, Some(&uri)).0
}

/// The model as a `.gltf` naming its buffer `bin_name` beside it: (JSON, buffer bytes).
pub fn to_gltf_external(data: &ModelData, bin_name: &str) -> (String, Vec<u8>) {
    gltf_parts(data, Some(bin_name))
}

/// The model as one binary glTF (`.glb`).
pub fn to_glb(data: &ModelData) -> Vec<u8> {
    let (json, bin) = gltf_parts(data, None);
    glb_container(json.as_bytes(), &bin)
}

/// A binary glTF of `json` and its binary chunk `bin`: the 12-byte header
/// and two chunks, each padded to 4 bytes (JSON with spaces, binary with zeros).
pub fn glb_container(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |len: usize| len.next_multiple_of(4) - len;
    let (json_len, bin_len) = (json.len() + pad(json.len()), bin.len() + pad(bin.len()));
    let total = 12 + 8 + json_len + 8 + bin_len;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json_len as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(json);
    out.extend(std::iter::repeat_n(b' ', pad(json.len())));
    out.extend_from_slice(&(bin_len as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(bin);
    out.extend(std::iter::repeat_n(0, pad(bin.len())));
    out
}

#[cfg(test)]
mod tests {
    use glam::{Vec2, Vec3};

    use super::*;
    use crate::model::tests::triangle_at;

    fn word(bytes: &[u8], at: usize) -> usize {
        u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]) as usize
    }

    #[test]
    fn a_glb_declares_its_whole_length_and_two_aligned_chunks() {
        let mut model = triangle_at(Vec3::ZERO);
        model.normals = Some(vec![Vec3::new(0.0, -3.0, 2.0).normalize(); 3]);
        model.uvs = Some(vec![Vec2::ZERO, Vec2::X, Vec2::Y]);
        let glb = to_glb(&model);
        assert_eq!(&glb[..4], b"glTF");
        assert_eq!(word(&glb, 4), 2, "version");
        assert_eq!(word(&glb, 8), glb.len(), "the header's length is the file's");
        let json_len = word(&glb, 12);
        assert_eq!(&glb[16..20], b"JSON");
        assert_eq!(json_len % 4, 0, "chunks stay 4-byte aligned");
        let bin_at = 20 + json_len;
        assert_eq!(&glb[bin_at + 4..bin_at + 8], b"BIN\0");
        assert_eq!(bin_at + 8 + word(&glb, bin_at), glb.len(), "the binary chunk ends the file");
    }
}
