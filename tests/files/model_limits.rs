//! Huge models: a 1 M-triangle glTF imports within the default memory
//! budget, and is refused with the numbers (and the file's name) under a
//! small one — by the command line as by the library.

use std::path::PathBuf;
use std::process::Command;

use phongmix::geometry::model_samples as samples;
use phongmix::mask::BlendMask;
use phongmix::model::{self, export};
use phongmix::scene::{ModelShape, Scene, Shape, ShapeKind};

fn big_model() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("model-limits");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("million.glb");
    static WRITE: std::sync::Once = std::sync::Once::new();
    WRITE.call_once(|| {
        let knot = samples::torus_knot(4096, 128);
        assert_eq!(knot.triangle_count(), 1 << 20);
        std::fs::write(&path, export::to_glb(&knot)).unwrap();
    });
    path
}

#[test]
fn a_million_triangles_import_within_the_budget() {
    let path = big_model();
    let started = std::time::Instant::now();
    let data = model::load(&path).unwrap_or_else(|e| panic!("{e}"));
    println!("1 M triangles imported in {:.0} ms", started.elapsed().as_secs_f64() * 1e3);
    assert_eq!(data.triangle_count(), 1 << 20);
    assert_eq!(data.report.skipped_triangles, 0);
}

/// Runs `phongmix render ARGS SOURCE… --out OUT` under the memory budget
/// `budget` (e.g. "64M"). `source` names what it draws: `--mesh FILE` or
/// `--preset FILE`.
fn render_under(
    args: &[&str],
    source: [&std::ffi::OsStr; 2],
    out: &std::path::Path,
    budget: &str,
) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_phongmix"))
        .arg("render")
        .args(args)
        .args(source)
        .arg("--out")
        .arg(out)
        .env("PHONGMIX_MEMORY_BUDGET", budget)
        .output()
        .unwrap()
}

/// Runs `phongmix render ARGS --mesh MODEL --out OUT` under `budget`, expecting a
/// refusal that writes nothing; returns what it said.
fn refused_render(args: &[&str], model: &std::path::Path, out: &str, budget: &str) -> String {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("model-limits").join(out);
    let _ = std::fs::remove_file(&out);
    let result = render_under(args, ["--mesh".as_ref(), model.as_os_str()], &out, budget);
    let text = String::from_utf8_lossy(&result.stderr).into_owned();
    println!("{text}");
    assert!(!result.status.success(), "{text}");
    assert!(!out.exists(), "nothing written");
    text
}

#[test]
fn a_model_over_the_budget_is_refused_with_the_numbers() {
    let text = refused_render(&["--size", "32x32"], &big_model(), "out.png", "64M");
    assert!(text.contains("million.glb") && text.contains("MiB") && text.contains("budget of 64.0 MiB"), "{text}");
}

/// A model whose arrays fit the budget but whose derived normals and
/// tangents would not is refused before the derivation starts, with the
/// numbers and the file's name (the derivation's working set is asked
/// whole: about 250 bytes per triangle, several times the file's arrays).
#[test]
fn a_model_whose_derivation_is_over_the_budget_is_refused_with_the_numbers() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("model-limits");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bare-knot.glb");
    let mut bare = samples::torus_knot(512, 64);
    (bare.normals, bare.tangents) = (None, None);
    let derived = phongmix::geometry::derivation_bytes(&bare);
    std::fs::write(&path, export::to_glb(&bare)).unwrap();
    let text = refused_render(&["--size", "32x32"], &path, "bare.png", "12M");
    assert!(derived > 12 << 20, "the derivation ({derived} bytes) is what the budget refuses");
    assert!(text.contains("bare-knot.glb") && text.contains("deriving the drawn mesh"), "{text}");
    assert!(text.contains("65536 triangles") && text.contains("budget of 12.0 MiB"), "{text}");
    // Under a budget that holds it, the same file renders.
    let ok = render_under(&["--size", "32x32"], ["--mesh".as_ref(), path.as_os_str()], &dir.join("bare-ok.png"), "64M");
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
}

/// The mesh is asked of the budget twice (the CPU's copy and the GPU's),
/// its derivation once: the GPU never holds the derivation's working set.
/// A preset whose crease angle the model was not prepared at derives its
/// normals before drawing; under a budget between that ask and one
/// counting the derivation twice, it renders.
#[test]
fn a_models_derivation_is_asked_of_the_budget_once() {
    let dir = crate::support::temp_dir("model-limits-derivation-once");
    let mut bare = samples::torus_knot(512, 64);
    (bare.normals, bare.tangents) = (None, None);
    let derived = phongmix::geometry::derivation_bytes(&bare);
    let corners = bare.indices.len() as u64;
    let drawn = corners * phongmix::model::VERTEX_BYTES + corners / 3 * 12;
    let (asked, twice) = (2 * drawn + derived, 2 * (drawn + derived));
    let budget_mib = asked.div_ceil(1 << 20) + 1;
    assert!(budget_mib << 20 < twice, "the budget ({budget_mib} MiB) lies under the double count ({twice} bytes)");
    let model = ModelShape::of(&phongmix::geometry::adopt_model(bare));
    let shape = ModelShape { crease_angle_deg: 33.0, ..model };
    let mut scene = Scene::with_shape(ShapeKind::Model);
    scene.shape = Shape::Model(shape.clone());
    scene.shape_memory.model = Some(shape);
    let preset = dir.join("knot.ron");
    phongmix::preset::save(&preset, &scene, &BlendMask::default()).unwrap();
    let out = dir.join("knot.png");
    let run =
        render_under(&["--size", "32x32"], ["--preset".as_ref(), preset.as_os_str()], &out, &format!("{budget_mib}M"));
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(out.exists());
}

#[test]
fn a_model_reference_over_the_budget_is_refused_with_the_numbers() {
    // A small model: the samples (4096² × 4² of them), not the mesh, are what the budget refuses.
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("model-limits");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("box.glb");
    std::fs::write(&path, export::to_glb(&samples::rounded_box(1.0, 0.2, 4))).unwrap();
    let args = ["--reference", "--size", "4096x4096", "--supersample", "4"];
    let text = refused_render(&args, &path, "reference.png", "256M");
    assert!(text.contains("f64 reference of a") && text.contains("budget of 256.0 MiB"), "{text}");
}

/// Hostile topologies: the import's work stays bounded by the input (no
/// stage is quadratic), duplicates are dropped and counted, and what is
/// left shades with tangents perpendicular to its normals.
#[test]
fn a_face_bomb_and_a_one_vertex_fan_import_without_quadratic_work() {
    let path = std::path::Path::new("bomb.obj");
    let bomb = model::parse(samples::face_bomb_obj(200_000).as_bytes(), model::ModelFormat::Obj, path).unwrap();
    assert_eq!(bomb.triangle_count(), 1, "200 000 copies of one face are one face");
    assert_eq!(bomb.report.skipped_duplicates, 199_999);
    let said = bomb.report.skipped().unwrap_or_default();
    assert!(said.contains("199999 duplicate triangles"), "{said}");
    let fan = samples::one_vertex_fan(50_000);
    let normals = vec![glam::Vec3::Z; fan.positions.len()];
    let uvs = fan.uvs.clone().unwrap();
    assert!(
        !phongmix::geometry::uses_mikktspace(&fan.positions, &normals, &uvs, &fan.indices),
        "one vertex shared by 50 000 faces takes the linear tangent pass"
    );
    let knot = samples::torus_knot(64, 16);
    let knot_uvs = knot.uvs.clone().unwrap();
    let knot_normals = knot.normals.clone().unwrap();
    assert!(phongmix::geometry::uses_mikktspace(&knot.positions, &knot_normals, &knot_uvs, &knot.indices));
    let mesh = phongmix::geometry::model_mesh(&fan, 30.0).expect("within the memory budget");
    for (t, n) in mesh.tangents.iter().zip(&mesh.normals) {
        assert!(t.is_finite() && (t.length() - 1.0).abs() < 1e-3 && t.dot(*n).abs() < 1e-3, "{t} at {n}");
    }
    // The rim's tangent follows ∂P/∂u: on this disc u grows with x.
    assert!(mesh.tangents[1].x > 0.99, "{}", mesh.tangents[1]);
}

/// Every triangle of a model whose faces all collapse to points or lines
/// is dropped, and the message says how many were.
#[test]
fn a_model_with_nothing_left_to_shade_says_what_was_skipped() {
    let text = "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 2 3\nf 2 3 1\n";
    let error = model::parse(text.as_bytes(), model::ModelFormat::Obj, std::path::Path::new("flat.obj")).unwrap_err();
    let message = error.to_string();
    assert!(message.contains("flat.obj") && message.contains("3 degenerate triangles"), "{message}");
    assert!(message.contains("nothing left to shade"), "{message}");
}

/// Coordinates near f32's largest number: bounds and centring in f64 (no
/// −inf shift), and a model wider than phongmix can shade is refused with
/// the file and its size instead of drawing nothing or panicking a worker.
#[test]
fn a_model_too_wide_for_f32_lighting_is_refused_by_name() {
    let text = "v -3.3e38 0 0\nv 3.3e38 0 0\nv 0 3.3e38 0\nf 1 2 3\n";
    let error = model::parse(text.as_bytes(), model::ModelFormat::Obj, std::path::Path::new("huge.obj")).unwrap_err();
    let message = error.to_string();
    assert!(message.contains("huge.obj") && message.contains("6.600e38 units"), "{message}");
    // Far from the origin but small: centred exactly in f64.
    let text = "v 3.0e38 0 0\nv 3.0e38 1 0\nv 3.0e38 0 1\nf 1 2 3\n";
    let data = model::parse(text.as_bytes(), model::ModelFormat::Obj, std::path::Path::new("far.obj")).unwrap();
    let (lo, hi) = data.bounds();
    assert!(lo.is_finite() && hi.is_finite() && (hi - lo).max_element() <= 1.0, "{lo} {hi}");
}

/// A model wound and normalled inside out is named at import (most normals
/// face its centre) and "Flip normals" shades its outside.
#[test]
fn an_inward_model_is_named_and_flip_normals_turns_it_outward() {
    let mut inside_out = samples::rounded_box(1.0, 0.2, 3);
    inside_out.indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
    if let Some(normals) = &mut inside_out.normals {
        normals.iter_mut().for_each(|n| *n = -*n);
    }
    assert!(phongmix::geometry::inward_share(&inside_out) > 0.95);
    assert!(phongmix::geometry::inward_share(&samples::rounded_box(1.0, 0.2, 3)) < 0.05);
    let stored = phongmix::geometry::adopt_model(inside_out);
    assert!(stored.data.report.warnings.iter().any(|w| w.contains("normals face inward")), "{:?}", stored.data.report);
    let outward = |flip: bool| {
        let mesh =
            phongmix::geometry::prepared_model_mesh_facing(&stored, 30.0, flip).expect("within the memory budget");
        let facing_out = mesh.normals.iter().zip(&mesh.positions).filter(|(n, p)| n.dot(**p) > 0.0).count();
        facing_out as f64 / mesh.normals.len() as f64
    };
    assert!(outward(false) < 0.05, "as the file has it: inward");
    assert!(outward(true) > 0.95, "flipped: outward");
    let shape = phongmix::scene::ModelShape { flip_normals: true, ..phongmix::scene::ModelShape::of(&stored) };
    let mesh = phongmix::geometry::build(&phongmix::scene::Shape::Model(shape));
    let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[mesh.indices[k] as usize]);
    assert!((b - a).cross(c - a).dot(mesh.normals[mesh.indices[0] as usize]) > 0.0, "winding follows the normals");
}

#[test]
fn a_cancelled_import_ends_as_cancelled_whatever_its_stage() {
    // Asked before it starts, and a moment into the parse, of a 1/4 M
    // triangle model in each format (each takes over 100 ms to import
    // here): the import ends with Cancelled, not a model.
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("model-cancel");
    std::fs::create_dir_all(&dir).unwrap();
    let mut knot = samples::torus_knot(1024, 128);
    knot.normals = None;
    knot.tangents = None;
    let files = [("quarter.obj", export::to_obj(&knot).into_bytes()), ("quarter.glb", export::to_glb(&knot))];
    for (name, bytes) in files {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        for delay_ms in [0, 1, 30] {
            let cancel = phongmix::cancel::Cancel::new();
            let (request, owned) = (cancel.clone(), path.clone());
            let worker = std::thread::spawn(move || {
                phongmix::cancel::scope(&request, || phongmix::geometry::import_model(&owned))
            });
            std::thread::sleep(std::time::Duration::from_millis(delay_ms));
            cancel.cancel();
            match worker.join().expect("the import worker does not panic") {
                Err(model::ModelError::Cancelled { path: named }) => assert_eq!(named, path),
                Err(other) => panic!("{name} after {delay_ms} ms: {other}"),
                Ok(_) => panic!("{name} after {delay_ms} ms: imported although cancelled"),
            }
        }
        // Never cancelled, the same file imports.
        assert!(phongmix::geometry::import_model(&path).is_ok(), "{name}");
    }
}
