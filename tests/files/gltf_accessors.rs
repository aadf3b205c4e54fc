//! Every glTF accessor rule phongmix checks before the `gltf` crate reads
//! (`model::gltf_check`), one violation each on a one-triangle file: each
//! is refused with the file, the accessor and what the spec wants — never
//! a caught panic, an abort or a wrapped size — and the valid variants of
//! the same rules import.

use std::path::Path;

use base64::Engine;
use phongmix::model::{self, ModelFormat};

/// The file's one buffer: positions (0..36), u16 indices (36..42), uvs
/// (44..68), a sparse index (68) and a sparse value (72..84).
fn buffer() -> String {
    let mut bytes = Vec::new();
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bytes.extend(v.to_le_bytes());
    }
    for i in [0u16, 1, 2, 0] {
        bytes.extend(i.to_le_bytes());
    }
    for v in [0.0f32, 0.0, 1.0, 0.0, 0.0, 1.0] {
        bytes.extend(v.to_le_bytes());
    }
    bytes.extend([1u8, 0, 0, 0]);
    for v in [1.0f32, 1.0, 0.0] {
        bytes.extend(v.to_le_bytes());
    }
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

const POSITION: &str = r#"{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}"#;
const INDICES: &str = r#"{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}"#;
const UVS: &str = r#"{"bufferView":2,"componentType":5126,"count":3,"type":"VEC2"}"#;
const POSITION_VIEW: &str = r#"{"buffer":0,"byteOffset":0,"byteLength":36}"#;
const INDEX_VIEW: &str = r#"{"buffer":0,"byteOffset":36,"byteLength":6}"#;

/// The file with its accessors and first two views replaced.
fn gltf(position: &str, indices: &str, uvs: &str, position_view: &str, index_view: &str) -> String {
    format!(
        r#"{{"asset":{{"version":"2.0"}},
"buffers":[{{"byteLength":84,"uri":"data:application/octet-stream;base64,{}"}}],
"bufferViews":[{position_view},{index_view},{{"buffer":0,"byteOffset":44,"byteLength":24}},
  {{"buffer":0,"byteOffset":68,"byteLength":1}},{{"buffer":0,"byteOffset":72,"byteLength":12}}],
"accessors":[{position},{indices},{uvs}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"TEXCOORD_0":2}},"indices":1}}]}}]}}"#,
        buffer()
    )
}

fn import(text: &str) -> Result<model::ModelData, String> {
    model::parse(text.as_bytes(), ModelFormat::Gltf, Path::new("rules.gltf")).map_err(|e| e.to_string())
}

#[test]
fn the_one_triangle_file_imports() {
    let data = import(&gltf(POSITION, INDICES, UVS, POSITION_VIEW, INDEX_VIEW)).expect("valid");
    assert_eq!(data.triangle_count(), 1);
}

#[test]
fn each_accessor_rule_refuses_its_violation_naming_the_accessor() {
    let sparse = |count: &str, extra: &str| {
        format!(
            r#"{{"componentType":5126,"count":{count},"type":"VEC3","min":[0,0,0],"max":[1,1,0],"sparse":{{"count":1,"indices":{{"bufferView":3,"componentType":{extra}}},"values":{{"bufferView":4}}}}}}"#
        )
    };
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "stride below the element",
            gltf(POSITION, INDICES, UVS, r#"{"buffer":0,"byteLength":36,"byteStride":4}"#, INDEX_VIEW),
            "do not fit the view's byteStride 4",
        ),
        (
            "stride not a multiple of 4",
            gltf(POSITION, INDICES, UVS, r#"{"buffer":0,"byteLength":36,"byteStride":14}"#, INDEX_VIEW),
            "byteStride 14; glTF requires a multiple of 4",
        ),
        (
            "FLOAT indices",
            gltf(POSITION, &INDICES.replace("5123", "5126"), UVS, POSITION_VIEW, INDEX_VIEW),
            "glTF allows only SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT",
        ),
        (
            "normalized FLOAT positions",
            gltf(
                &POSITION.replace(r#""type""#, r#""normalized":true,"type""#),
                INDICES,
                UVS,
                POSITION_VIEW,
                INDEX_VIEW,
            ),
            "(normalized); glTF allows only VEC3 of FLOAT",
        ),
        (
            "VEC2 positions",
            gltf(&POSITION.replace("VEC3", "VEC2"), INDICES, UVS, POSITION_VIEW, INDEX_VIEW),
            "glTF allows only VEC3 of FLOAT",
        ),
        (
            "unnormalized byte texture coordinates",
            gltf(POSITION, INDICES, &UVS.replace("5126", "5121"), POSITION_VIEW, INDEX_VIEW),
            "normalized UNSIGNED_BYTE or UNSIGNED_SHORT",
        ),
        (
            "misaligned offset",
            gltf(&POSITION.replace(r#""count""#, r#""byteOffset":2,"count""#), INDICES, UVS, POSITION_VIEW, INDEX_VIEW),
            "byteOffset 2 is not a multiple of its 4-byte component",
        ),
        (
            "count 0",
            gltf(&POSITION.replace(r#""count":3"#, r#""count":0"#), INDICES, UVS, POSITION_VIEW, INDEX_VIEW),
            "count 0",
        ),
        (
            "count whose extent wraps 64 bits",
            gltf(
                &POSITION.replace(r#""count":3"#, r#""count":4611686018427387904"#),
                INDICES,
                UVS,
                POSITION_VIEW,
                INDEX_VIEW,
            ),
            "overflow any buffer",
        ),
        (
            "view past its buffer",
            gltf(POSITION, INDICES, UVS, r#"{"buffer":0,"byteOffset":60,"byteLength":36}"#, INDEX_VIEW),
            "ends at byte 96, past the 84 bytes of buffer 0",
        ),
        (
            "indices view with a stride",
            gltf(
                POSITION,
                INDICES,
                UVS,
                POSITION_VIEW,
                r#"{"buffer":0,"byteOffset":36,"byteLength":6,"byteStride":4}"#,
            ),
            "of indices has a byteStride",
        ),
        (
            "sparse positions of 2⁴⁰ values without a view (the reader would allocate them)",
            gltf(&sparse("1099511627776", "5121"), INDICES, UVS, POSITION_VIEW, INDEX_VIEW),
            "needs 16.0 TiB of memory, over phongmix's budget",
        ),
        (
            "FLOAT sparse indices",
            gltf(&sparse("3", "5126"), INDICES, UVS, POSITION_VIEW, INDEX_VIEW),
            "accessors[0].sparse.indices.componentType: Invalid value",
        ),
        (
            "sparse count above the count",
            gltf(
                &sparse("3", "5121").replace(r#""sparse":{"count":1"#, r#""sparse":{"count":4"#),
                INDICES,
                UVS,
                POSITION_VIEW,
                INDEX_VIEW,
            ),
            "sparse count 4 is not between 1 and its count 3",
        ),
        (
            "sparse indices out of order",
            gltf(
                &sparse("3", "5121").replace(r#""sparse":{"count":1"#, r#""sparse":{"count":2"#),
                INDICES,
                UVS,
                POSITION_VIEW,
                INDEX_VIEW,
            )
            .replace(r#"{"buffer":0,"byteOffset":68,"byteLength":1}"#, r#"{"buffer":0,"byteOffset":68,"byteLength":2}"#)
            .replace(
                r#"{"buffer":0,"byteOffset":72,"byteLength":12}"#,
                r#"{"buffer":0,"byteOffset":60,"byteLength":24}"#,
            ),
            "its sparse indices do not strictly increase: entry 1 is 0, after 1",
        ),
        (
            "sparse values off their components' alignment",
            gltf(&sparse("3", "5121"), INDICES, UVS, POSITION_VIEW, INDEX_VIEW).replace(
                r#"{"buffer":0,"byteOffset":72,"byteLength":12}"#,
                r#"{"buffer":0,"byteOffset":70,"byteLength":12}"#,
            ),
            "its sparse values start at byte 70, not a multiple of 4",
        ),
        (
            "byte texture coordinates packed 2 bytes apart",
            gltf(
                POSITION,
                INDICES,
                &UVS.replace("5126", "5121").replace(r#""type""#, r#""normalized":true,"type""#),
                POSITION_VIEW,
                INDEX_VIEW,
            ),
            "its 2-byte elements are packed 2 bytes apart",
        ),
        (
            "sparse index past the count",
            gltf(&sparse("1", "5121"), INDICES, UVS, POSITION_VIEW, INDEX_VIEW),
            "sparse index 1 (entry 0) is past its 1 values",
        ),
    ];
    for (rule, text, expected) in cases {
        let message = import(&text).map(|d| format!("imported {} triangles", d.triangle_count())).unwrap_or_else(|e| e);
        assert!(message.contains("rules.gltf") && message.contains("accessors["), "{rule}: {message}");
        assert!(message.contains(expected), "{rule}: expected `{expected}` in: {message}");
        assert!(!message.contains("parser failed"), "{rule}: checked before the crate reads: {message}");
    }
}

#[test]
fn the_valid_variants_of_the_same_rules_import() {
    let interleaved = r#"{"buffer":0,"byteLength":36,"byteStride":12}"#;
    let normalized_uvs = UVS.replace("5126", "5123").replace(r#""type""#, r#""normalized":true,"type""#);
    let sparse = r#"{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0],"sparse":{"count":1,"indices":{"bufferView":3,"componentType":5121},"values":{"bufferView":4}}}"#;
    for (rule, text) in [
        ("a stride equal to the element", gltf(POSITION, INDICES, UVS, interleaved, INDEX_VIEW)),
        ("normalized short texture coordinates", gltf(POSITION, INDICES, &normalized_uvs, POSITION_VIEW, INDEX_VIEW)),
        ("a sparse override of one position", gltf(sparse, INDICES, UVS, POSITION_VIEW, INDEX_VIEW)),
    ] {
        let data = import(&text).unwrap_or_else(|e| panic!("{rule}: {e}"));
        assert_eq!(data.triangle_count(), 1, "{rule}");
    }
}
