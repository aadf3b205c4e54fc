//! glTF node hierarchies: every node that places a mesh adds it to the one
//! surface under its whole transform — positions by the matrix, normals by
//! its inverse transpose — and a hierarchy too deep is refused.

use std::path::{Path, PathBuf};

use crate::model_import::message;
use glam::Vec3;
use phongmix::geometry::model_samples as samples;
use phongmix::model::{self, export};

fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

#[test]
fn gltf_node_transforms_place_the_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let original = samples::rounded_box(1.0, 0.2, 3);
    let json = export::to_gltf(&original).replace(
        r#""nodes":[{"mesh":0}]"#,
        r#""nodes":[{"children":[1],"scale":[2,1,1]},{"mesh":0,"rotation":[0,0,0.7071068,0.7071068]}]"#,
    );
    let data = model::load(&write(dir.path(), "placed.gltf", json)).unwrap();
    let (lo, hi) = data.bounds();
    let size = hi - lo;
    // Rotated 90° about Z, then stretched 2× along X: the unit box is 2 × 1 × 1.
    assert!((size - Vec3::new(2.0, 1.0, 1.0)).abs().max_element() < 1e-4, "{size}");
    for n in data.normals.as_ref().unwrap() {
        assert!((n.length() - 1.0).abs() < 1e-5, "normals stay unit: {n}");
    }
}

/// Normals go through the inverse transpose of a node's matrix, not the
/// matrix itself: under a rotated, non-uniformly scaled node every flat face
/// of the box keeps file normals perpendicular to the face as placed (the
/// matrix itself would tilt them toward the stretched axis).
#[test]
fn normals_under_a_rotated_stretched_node_stay_perpendicular_to_their_faces() {
    let dir = tempfile::tempdir().unwrap();
    let original = samples::rounded_box(1.0, 0.2, 3);
    // 40° about (1, 2, 3)/√14 inside a parent that stretches 3 × 1 × 0.5.
    let (axis, half) = (Vec3::new(1.0, 2.0, 3.0).normalize(), 20f32.to_radians());
    let q = [axis.x * half.sin(), axis.y * half.sin(), axis.z * half.sin(), half.cos()];
    let nodes = format!(
        r#""nodes":[{{"children":[1],"scale":[3,1,0.5]}},{{"mesh":0,"rotation":[{},{},{},{}]}}]"#,
        q[0], q[1], q[2], q[3]
    );
    let json = export::to_gltf(&original).replace(r#""nodes":[{"mesh":0}]"#, &nodes);
    let data = model::load(&write(dir.path(), "stretched.gltf", json)).unwrap();
    let normals = data.normals.as_ref().expect("the file's normals are kept");
    let mut flat = 0;
    for t in data.indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
        let same = |i: usize, j: usize| (normals[i] - normals[j]).length() < 1e-4;
        if !(same(a, b) && same(a, c)) {
            continue; // a rounded edge: smooth normals, not a face's
        }
        let face = (data.positions[b] - data.positions[a]).cross(data.positions[c] - data.positions[a]);
        if face.length() < 1e-6 {
            continue;
        }
        let alignment = face.normalize().dot(normals[a].normalize());
        assert!(
            alignment > 0.9999,
            "triangle {t:?}: normal {} against face {} ({alignment})",
            normals[a],
            face.normalize()
        );
        flat += 1;
    }
    assert!(flat >= 12, "the box's six flat faces were checked: {flat} triangles");
}

#[test]
fn every_node_placing_a_mesh_adds_its_primitives_to_the_one_surface() {
    let dir = tempfile::tempdir().unwrap();
    let original = samples::rounded_box(1.0, 0.2, 3);
    let nodes = r#""scene":0,"scenes":[{"nodes":[0,1]}],"nodes":[{"mesh":0},{"mesh":0,"translation":[3,0,0]}]"#;
    let json = export::to_gltf(&original).replace(r#""scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}]"#, nodes);
    let data = model::load(&write(dir.path(), "two.gltf", json)).unwrap();
    assert_eq!(data.report.primitives, 2);
    assert_eq!(data.triangle_count(), 2 * original.triangle_count());
    let (lo, hi) = data.bounds();
    assert!(((hi - lo).x - 4.0).abs() < 1e-4, "two boxes 3 apart, merged and centred: {lo} {hi}");
}

#[test]
fn a_node_hierarchy_deeper_than_64_levels_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let gltf = export::to_gltf(&samples::rounded_box(1.0, 0.2, 2));
    // `levels` nodes, each the only child of the one before; the last places the mesh.
    let chain = |levels: usize| {
        let mut nodes: Vec<String> = (1..levels).map(|child| format!(r#"{{"children":[{child}]}}"#)).collect();
        nodes.push(r#"{"mesh":0}"#.to_owned());
        gltf.replace(r#""nodes":[{"mesh":0}]"#, &format!(r#""nodes":[{}]"#, nodes.join(",")))
    };
    let deepest = model::load(&write(dir.path(), "deep.gltf", chain(65))).unwrap();
    assert_eq!(deepest.triangle_count(), samples::rounded_box(1.0, 0.2, 2).triangle_count());
    let text = message(model::load(&write(dir.path(), "deeper.gltf", chain(66))));
    assert!(text.contains("deeper.gltf") && text.contains("nodes[65]") && text.contains("too deep"), "{text}");
}

/// A mirroring node (negative determinant) flips the winding, as the glTF
/// spec requires: with file normals and with derived ones, every face's
/// winding normal and its shading normal point out of the mirrored box.
#[test]
fn a_mirroring_node_keeps_faces_and_normals_outside() {
    let dir = tempfile::tempdir().unwrap();
    let mirrored = r#""nodes":[{"mesh":0,"scale":[-1,1,1]}]"#;
    for with_normals in [true, false] {
        let mut original = samples::rounded_box(1.0, 0.2, 3);
        if !with_normals {
            original.normals = None;
        }
        let json = export::to_gltf(&original).replace(r#""nodes":[{"mesh":0}]"#, mirrored);
        let data = model::load(&write(dir.path(), "mirrored.gltf", json)).unwrap();
        let mesh = phongmix::geometry::model_mesh(&data, 30.0).expect("within the memory budget");
        let mut outward = 0;
        for t in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| mesh.positions[i as usize]);
            let centroid = (a + b + c) / 3.0;
            let winding = (b - a).cross(c - a);
            let shading = mesh.normals[t[0] as usize];
            assert!(winding.dot(centroid) > 0.0, "normals {with_normals}: a face wound inward at {centroid}");
            assert!(shading.dot(centroid) > 0.0, "normals {with_normals}: a normal pointing in at {centroid}");
            outward += 1;
        }
        assert!(outward > 100);
    }
}
