//! Importing models: the OBJ and glTF readers agree, what a file lacks is
//! derived (angle-weighted normals split at the crease angle, a box
//! projection for texture coordinates, MikkTSpace tangents), and malformed
//! files give a message naming the file and the element — never a panic.

use std::path::{Path, PathBuf};

use glam::{DVec2, Vec3};
use phongmix::geometry::model_samples as samples;
use phongmix::geometry::{self, model_mesh};
use phongmix::model as store;
use phongmix::model::{self, ModelData, ModelError, export};
use phongmix::scene::{Shape, Sphere};

fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// Every triangle corner's position, normal and texture coordinate, in triangle order.
fn corners(data: &ModelData) -> Vec<(Vec3, Option<Vec3>, Option<glam::Vec2>)> {
    data.indices
        .iter()
        .map(|&i| {
            let i = i as usize;
            (data.positions[i], data.normals.as_ref().map(|n| n[i]), data.uvs.as_ref().map(|t| t[i]))
        })
        .collect()
}

pub(crate) fn message(result: Result<ModelData, ModelError>) -> String {
    match result {
        Ok(data) => panic!("imported {} triangles from a broken file", data.triangle_count()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn obj_glb_and_embedded_gltf_import_the_same_model_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let original = samples::rounded_box(1.6, 0.25, 6);
    let obj = model::load(&write(dir.path(), "box.obj", export::to_obj(&original))).unwrap();
    let glb = model::load(&write(dir.path(), "box.glb", export::to_glb(&original))).unwrap();
    let gltf = model::load(&write(dir.path(), "box.gltf", export::to_gltf(&original))).unwrap();
    let (json, bin) = export::to_gltf_external(&original, "box%20data.bin");
    write(dir.path(), "box data.bin", bin);
    let external = model::load(&write(dir.path(), "external.gltf", json)).unwrap();
    for (name, data) in [("obj", &obj), ("glb", &glb), ("gltf", &gltf), ("external", &external)] {
        // The importer keeps vertices in first-use order: compare corner by corner.
        let (got, want) = (corners(data), corners(&original));
        let first = got.iter().zip(&want).position(|(a, b)| a != b);
        assert!(
            got.len() == want.len() && first.is_none(),
            "{name}: corner {first:?} differs: {:?}",
            first.map(|k| (got[k], want[k]))
        );
    }
    // glTF keeps the file's vertex order, so a model phongmix wrote reads back
    // as the same arrays (the same store key); OBJ's one index per corner
    // comes in first-use order.
    assert_eq!(glb.positions, original.positions);
    assert_eq!(store::key_of(&glb), store::key_of(&original), "the same content has the same key");
    assert_eq!(store::key_of(&gltf), store::key_of(&external));
}

#[test]
fn missing_normals_are_derived_and_split_at_the_crease_angle() {
    // A cube of 6 flat faces, 2 triangles each, 8 shared corners, no normals.
    let corners: Vec<Vec3> =
        (0..8).map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, (i >> 2) as f32) - 0.5).collect();
    let faces = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]];
    // Wound counter-clockwise seen from outside, as files are.
    let outward = |t: [u32; 3]| {
        let [a, b, c] = t.map(|i| corners[i as usize]);
        if (b - a).cross(c - a).dot(a + b + c) > 0.0 { t } else { [t[0], t[2], t[1]] }
    };
    let indices =
        faces.iter().flat_map(|f| outward([f[0], f[1], f[2]]).into_iter().chain(outward([f[0], f[2], f[3]]))).collect();
    let cube = ModelData {
        name: "cube".into(),
        positions: corners,
        normals: None,
        tangents: None,
        uvs: None,
        indices,
        report: Default::default(),
    };
    let sharp = model_mesh(&cube, 30.0).expect("within the memory budget");
    // 90° edges exceed 30°: every corner splits into 3 (one per face), each normal a face axis.
    assert_eq!(sharp.vertex_count(), 24, "8 corners × 3 faces");
    for n in &sharp.normals {
        assert!((n.abs().max_element() - 1.0).abs() < 1e-6, "flat face normal, got {n}");
    }
    let smooth = model_mesh(&cube, 180.0).expect("within the memory budget");
    // Smoothed, each corner's normal is the diagonal (angle-weighted: all three faces weigh 90°).
    for (p, n) in smooth.positions.iter().zip(&smooth.normals) {
        assert!(n.distance(p.normalize()) < 1e-5, "{p}: {n}");
    }
    // Every triangle is in one cell of the box atlas, so no two faces share texels.
    for t in sharp.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]) {
        let uvs = t.map(|i| sharp.uvs[i as usize]);
        let cell = ((uvs[0] + uvs[1] + uvs[2]) / 3.0 * glam::Vec2::new(3.0, 2.0)).floor();
        let (lo, hi) = (cell / glam::Vec2::new(3.0, 2.0), (cell + 1.0) / glam::Vec2::new(3.0, 2.0));
        for uv in uvs {
            assert!(uv.cmpge(lo - 1e-6).all() && uv.cmple(hi + 1e-6).all(), "{uv} outside cell {cell}");
        }
    }
}

#[test]
fn mikktspace_tangents_of_a_uv_sphere_follow_the_analytic_ones() {
    let coarse = worst_tangent_error(32);
    let fine = worst_tangent_error(64);
    println!("MikkTSpace vs analytic tangents: worst {coarse:.5} rad at 64×32, {fine:.5} at 128×64");
    assert!(fine < 0.03, "worst angle {fine} rad");
    assert!(fine < 0.6 * coarse, "first-order convergence: {coarse} → {fine}");
}

/// The largest angle between MikkTSpace's and the sphere's own tangents at
/// the vertices between latitudes 0.2 and 0.8 of a 2m × m sphere.
fn worst_tangent_error(m: u32) -> f64 {
    let shape = Shape::Sphere(Sphere { segments_around: 2 * m, segments_pole_to_pole: m, ..Sphere::default() });
    let analytic = geometry::build(&shape);
    let data = ModelData {
        name: "sphere".into(),
        positions: analytic.positions.clone(),
        normals: Some(analytic.normals.clone()),
        tangents: None,
        uvs: Some(analytic.uvs.clone()),
        indices: analytic.indices.clone(),
        report: Default::default(),
    };
    let derived = model_mesh(&data, 30.0).expect("within the memory budget");
    let mut worst = 0.0f64;
    let mut checked = 0;
    for (k, uv) in derived.uvs.iter().enumerate() {
        // Away from the poles, where the sphere's own tangent is defined.
        if !(0.2..=0.8).contains(&uv.y) {
            continue;
        }
        let exact = geometry::eval(&shape, DVec2::new(f64::from(uv.x), f64::from(uv.y))).tangent;
        let mikk = derived.tangents[k].as_dvec3().normalize();
        worst = worst.max(mikk.angle_between(exact));
        checked += 1;
    }
    assert!(checked > 100 * m as usize / 16, "{checked} vertices checked");
    worst
}

#[test]
fn non_finite_vertices_and_degenerate_triangles_are_skipped_and_counted() {
    let dir = tempfile::tempdir().unwrap();
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 0\nv 2 2 2\nf 1 2 3\nf 1 2 4\nf 1 1 3\nf 1 2 5\nf 2 2 2\n";
    let data = model::load(&write(dir.path(), "nan.obj", text)).unwrap();
    assert_eq!(data.report.skipped_vertices, 1);
    assert_eq!(data.report.skipped_triangles, 3, "{:?}", data.report);
    assert_eq!(data.triangle_count(), 2);
    assert!(data.positions.iter().all(|p| p.is_finite()));
    assert!(data.normals.is_none() && data.uvs.is_none());
    let mesh = model_mesh(&data, 30.0).expect("within the memory budget");
    assert!(mesh.normals.iter().chain(&mesh.tangents).all(|v| v.is_finite() && (v.length() - 1.0).abs() < 1e-4));
}

#[test]
fn malformed_files_name_the_file_and_the_element() {
    let dir = tempfile::tempdir().unwrap();
    let good = samples::rounded_box(1.0, 0.2, 2);
    let glb = export::to_glb(&good);
    let obj = export::to_obj(&good);
    let (json, _) = export::to_gltf_external(&good, "gone.bin");
    let cases: Vec<(&str, Vec<u8>, &[&str])> = vec![
        ("face.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n".to_vec(), &["line 5", "vertex 9", "only 3"]),
        ("normal.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//4\n".to_vec(), &["line 5", "normal 4"]),
        ("number.obj", b"v 0 0 0\nv 1 zero 0\n".to_vec(), &["line 2", "not a number"]),
        ("empty.obj", b"# nothing\n".to_vec(), &["no triangles"]),
        ("truncated.glb", glb[..glb.len() / 2].to_vec(), &["truncated.glb"]),
        ("garbage.glb", b"glTF\x02\0\0\0\xff\xff\xff\xff".to_vec(), &["garbage.glb", "file"]),
        ("missing.gltf", json.into_bytes(), &["buffers[0]", "gone.bin", "missing"]),
        ("truncated.obj", obj.as_bytes()[..obj.len() / 2].to_vec(), &[]),
    ];
    for (name, bytes, expected) in cases {
        let path = write(dir.path(), name, &bytes);
        let result = model::load(&path);
        if expected.is_empty() {
            // A truncated OBJ is a shorter model or a named error, never a panic.
            if let Err(e) = result {
                assert!(e.to_string().contains(name), "{name}: {e}");
            }
            continue;
        }
        let text = message(result);
        println!("{name}: {text}");
        assert!(text.contains(name), "{name}: the message names the file: {text}");
        for part in expected {
            assert!(text.contains(part), "{name}: `{part}` in {text}");
        }
    }
}

#[test]
fn gltf_index_out_of_range_nan_and_escaping_buffers_are_refused_or_skipped() {
    let dir = tempfile::tempdir().unwrap();
    let mut bad = samples::rounded_box(1.0, 0.2, 2);
    let vertices = bad.positions.len() as u32;
    bad.indices[7] = vertices + 5;
    let text = message(model::load(&write(dir.path(), "index.glb", export::to_glb(&bad))));
    assert!(text.contains("meshes[0].primitives[0].indices") && text.contains(&format!("{}", vertices + 5)), "{text}");

    let mut nan = samples::rounded_box(1.0, 0.2, 2);
    nan.positions[0].x = f32::NAN;
    let data = model::load(&write(dir.path(), "nan.glb", export::to_glb(&nan))).unwrap();
    assert_eq!(data.report.skipped_vertices, 1);
    assert!(data.report.skipped_triangles >= 1);

    let (json, bin) = export::to_gltf_external(&samples::rounded_box(1.0, 0.2, 2), "../outside.bin");
    std::fs::write(dir.path().join("outside.bin"), bin).unwrap();
    let inner = dir.path().join("inner");
    std::fs::create_dir(&inner).unwrap();
    let text = message(model::load(&write(&inner, "escape.gltf", json)));
    assert!(text.contains("buffers[0]") && text.contains("its own folder"), "{text}");

    let text = model::load(&write(dir.path(), "model.stl", "solid")).unwrap_err().to_string();
    assert!(text.contains("model.stl") && text.contains(".obj"), "{text}");
    let text = model::load(&dir.path().join("absent.obj")).unwrap_err().to_string();
    assert!(text.contains("absent.obj"), "{text}");
}

#[test]
fn a_model_is_centred_and_its_shape_frames_it() {
    let mut data = samples::rounded_box(2.0, 0.3, 3);
    for p in &mut data.positions {
        *p += Vec3::new(10.0, -4.0, 1.0);
    }
    let dir = tempfile::tempdir().unwrap();
    let loaded = model::load(&write(dir.path(), "offset.obj", export::to_obj(&data))).unwrap();
    let (lo, hi) = loaded.bounds();
    assert!(((lo + hi) * 0.5).length() < 1e-5, "centred: {lo} {hi}");
    assert!(loaded.report.notes.iter().any(|n| n.contains("centred")), "{:?}", loaded.report.notes);
    let stored = std::sync::Arc::new(store::StoredModel::new(loaded));
    let shape = phongmix::scene::ModelShape::of(&stored);
    assert!((shape.radius - 3f32.sqrt()).abs() < 1e-4, "{}", shape.radius);
    let mesh = geometry::build(&Shape::Model(shape));
    assert_eq!(mesh.triangle_count(), stored.data.triangle_count());
}

#[test]
fn a_model_without_texture_coordinates_says_how_it_is_mapped() {
    let mut data = samples::rounded_box(1.0, 0.2, 3);
    data.uvs = None;
    let stored = phongmix::geometry::adopt_model(data);
    assert!(stored.data.report.warnings.iter().any(|w| w.contains("box projection")), "{:?}", stored.data.report);
    assert!(stored.data.report.banner().is_some(), "the editor shows it in a banner");
}

/// Mutated OBJ, GLB and glTF bytes: every result is a model or a message
/// naming the file, and no parser panics (a panic would be reported as
/// "the parser failed", which this counts).
#[test]
fn mutated_model_files_never_panic() {
    let small = samples::rounded_box(1.0, 0.2, 2);
    let inputs = [
        ("m.obj", model::ModelFormat::Obj, export::to_obj(&small).into_bytes()),
        ("m.glb", model::ModelFormat::Glb, export::to_glb(&small)),
        ("m.gltf", model::ModelFormat::Gltf, export::to_gltf(&small).into_bytes()),
    ];
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let (mut parsed, mut refused, mut panicked) = (0, 0, 0);
    for (name, format, bytes) in &inputs {
        for _ in 0..700 {
            let mut mutated = bytes.clone();
            for _ in 0..1 + next() % 4 {
                let at = (next() % mutated.len() as u64) as usize;
                match next() % 3 {
                    0 => mutated[at] = next() as u8,
                    1 => mutated.truncate(at.max(1)),
                    _ => mutated.insert(at, b"0123456789-.e/ \n"[(next() % 16) as usize]),
                }
            }
            match model::parse(&mutated, *format, std::path::Path::new(name)) {
                Ok(data) => {
                    parsed += 1;
                    assert!(data.positions.iter().all(|p| p.is_finite()), "{name}: only finite vertices are kept");
                    assert!(
                        data.indices.iter().all(|&i| (i as usize) < data.positions.len()),
                        "{name}: indices in range"
                    );
                }
                Err(e) => {
                    let text = e.to_string();
                    assert!(text.contains(name), "{name}: {text}");
                    refused += 1;
                    panicked += usize::from(text.contains("the parser failed"));
                }
            }
        }
    }
    println!("{parsed} mutated files parsed, {refused} refused with a message, {panicked} of them by a caught panic");
    assert_eq!(panicked, 0, "no parser panicked");
    assert!(parsed > 100 && refused > 100);
}

#[test]
fn point_and_line_primitives_are_counted_and_left_out() {
    let dir = tempfile::tempdir().unwrap();
    let original = samples::rounded_box(1.0, 0.2, 2);
    let json = export::to_gltf(&original);
    let start = json.find(r#""primitives":["#).unwrap() + r#""primitives":["#.len();
    let end = start + json[start..].find("}]").unwrap() + 1;
    let triangles = &json[start..end];
    let points = triangles.replacen('{', r#"{"mode":0,"#, 1);
    let lines = triangles.replacen('{', r#"{"mode":3,"#, 1);
    let json = format!("{}{triangles},{points},{lines}{}", &json[..start], &json[end..]);
    let data = model::load(&write(dir.path(), "mixed.gltf", json)).unwrap();
    assert_eq!((data.report.primitives, data.report.skipped_primitives), (1, 2), "{:?}", data.report);
    assert_eq!(data.triangle_count(), original.triangle_count());
    assert!(data.report.notes.iter().any(|n| n.contains("2 point or line primitives")), "{:?}", data.report.notes);
}

#[test]
fn an_accessor_needing_more_bytes_than_its_buffer_view_holds_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let original = samples::rounded_box(1.0, 0.2, 2);
    let n = original.positions.len();
    let gltf = export::to_gltf(&original);
    let position = format!(r#""bufferView":0,"componentType":5126,"count":{n},"#);
    assert!(gltf.contains(&position), "the writer's position accessor");
    let one_more = gltf.replace(&position, &format!(r#""bufferView":0,"componentType":5126,"count":{},"#, n + 1));
    let text = message(model::load(&write(dir.path(), "overrun.gltf", one_more)));
    let needed = format!("{} values need {} bytes of buffer view 0, which has {}", n + 1, 12 * (n + 1), 12 * n);
    assert!(text.contains("overrun.gltf") && text.contains(&needed), "{text}");
}
