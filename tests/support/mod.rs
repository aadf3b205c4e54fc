//! Helpers shared by the test binaries (each takes `#[path = "../support/mod.rs"] mod support;`).
#![allow(dead_code)]

pub mod editor;
pub mod renderer;

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use phongmix::gpu::OffscreenRenderer;

/// The headless renderer. CI installs Mesa's lavapipe, so a missing adapter
/// is a failure, not a skip.
pub fn offscreen() -> OffscreenRenderer {
    OffscreenRenderer::new().unwrap_or_else(|e| panic!("{e}"))
}

/// The sample torus knot (240 × 12) as an imported model, framed for a
/// square view, in the default scene's materials and light.
pub fn knot_scene() -> phongmix::scene::Scene {
    use phongmix::scene::{ModelShape, Scene, Shape, ShapeKind};
    let knot = phongmix::geometry::model_samples::torus_knot(240, 12);
    let stored = std::sync::Arc::new(phongmix::model::StoredModel::new(knot));
    let mut scene = Scene::with_shape(ShapeKind::Model);
    scene.shape = Shape::Model(ModelShape::of(&stored));
    scene.camera = scene.framed_camera(1.0);
    scene
}

/// The lighting qualities a GPU-vs-reference test tries.
pub const LIGHTING_QUALITIES: [&str; 4] = ["f32", "f16", "per vertex", "frame per fragment"];

/// `scene` at the lighting quality `name` (one of [`LIGHTING_QUALITIES`]):
/// per fragment in f32 or f16, per vertex, or per fragment with the frame
/// projected per fragment; None for f16 where the
/// adapter has no shader-f16.
pub fn at_lighting_quality(
    offscreen: &OffscreenRenderer,
    scene: &phongmix::scene::Scene,
    name: &str,
) -> Option<phongmix::scene::Scene> {
    use phongmix::scene::{Lighting, Precision};
    let mut scene = scene.clone();
    match name {
        "f16" if !offscreen.renderer.supports_f16() => return None,
        "f16" => scene.quality.precision = Precision::F16,
        "per vertex" => scene.quality.lighting = Lighting::PerVertex,
        "frame per fragment" => scene.quality.lighting = Lighting::PerFragmentFrame,
        _ => {}
    }
    Some(scene)
}

/// A folder under target/ for images a failing test leaves to look at.
pub fn artifact_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("artifacts");
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

/// A paint layer on `shape` with a hard full stroke across the u seam, a
/// soft half-covering stamp at the v = 0 edge (the sphere's north pole) and
/// one in the middle, painted with the real brush on the real surface.
pub fn painted_layer(shape: &phongmix::scene::Shape) -> phongmix::mask::PaintLayer {
    use phongmix::geometry::{paint_layer_size, surface_atlas, surface_lengths};
    use phongmix::mask::{Brush, PaintLayer, PointerSample, StrokeEngine};
    let (w, h) = paint_layer_size(shape, 256.0 / surface_lengths(shape).0);
    let mut layer = PaintLayer::empty(w, h);
    let atlas = surface_atlas(shape, &layer).expect("within the memory budget");
    let (wf, hf) = (w as f32, h as f32);
    let hard = Brush { radius: 0.03 * wf, hardness: 0.8, value: 0.9, ..Brush::default() };
    let (mut stroke, mut dabs) = StrokeEngine::begin(&hard, PointerSample::mouse((wf - 0.06 * wf, 0.55 * hf)), 1);
    dabs.extend(stroke.to(&hard, PointerSample::mouse((wf + 0.06 * wf, 0.6 * hf))));
    let centers: Vec<(f32, f32)> = dabs.iter().map(|d| d.center).collect();
    layer.paint_stroke_on_surface(&atlas, &hard, &centers);
    let soft = Brush { radius: 0.04 * wf, hardness: 0.2, flow: 0.5, value: 0.2, ..Brush::default() };
    layer.paint_stroke_on_surface(&atlas, &soft, &[(0.3 * wf, 0.0), (0.55 * wf, 0.45 * hf)]);
    assert!(!layer.is_empty());
    layer
}

/// An empty folder `target/tmp/NAME` (emptied if a run left one), kept after
/// the test so its files can be looked at. Names carry their test file's
/// prefix (`hostile-fifo`), so tests of one binary never share one.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

/// The `phongmix` binary of this build, as a command to run.
pub fn phongmix() -> Command {
    Command::new(env!("CARGO_BIN_EXE_phongmix"))
}

/// Runs phongmix with `args` and `env`, capturing its output; a run that has
/// not ended after 60 s is killed and fails the test instead of hanging CI.
pub fn run_phongmix(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = phongmix();
    command.args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
    for (k, v) in env {
        command.env(k, v);
    }
    let mut child = command.spawn().expect("run phongmix");
    let start = Instant::now();
    while child.try_wait().expect("wait for phongmix").is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            child.kill().expect("kill phongmix");
            panic!("phongmix {args:?} hung");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("phongmix's output")
}

/// What a run printed, its standard error first.
pub fn stderr_and_stdout(out: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&out.stderr), String::from_utf8_lossy(&out.stdout))
}

/// The environment variable that marks a test binary started by [`in_own_process`].
const OWN_PROCESS: &str = "PHONGMIX_TEST_OWN_PROCESS";

/// Runs `body` in a process of its own: for a test that changes what is
/// process-wide (the memory budget), so the other tests of its binary,
/// running beside it, never see the change. `test` is the test's path as
/// the harness names it (`limits::a_mesh_over_the_budget…`); the test
/// binary runs itself with `--exact test` and fails when the child fails or
/// did not run exactly that test.
pub fn in_own_process(test: &str, body: impl FnOnce()) {
    if std::env::var(OWN_PROCESS).as_deref() == Ok(test) {
        body();
        return;
    }
    let exe = std::env::current_exe().expect("the test binary's path");
    let out = Command::new(exe)
        .args([test, "--exact", "--nocapture", "--test-threads=1"])
        .env(OWN_PROCESS, test)
        .output()
        .expect("run the test in its own process");
    let text = stderr_and_stdout(&out);
    assert!(out.status.success(), "{test} in its own process failed:\n{text}");
    assert!(text.contains("1 passed"), "{test} did not run in its own process:\n{text}");
}

/// A test's path as the harness names it, from its module's path
/// (`module_path!()`, which starts with the binary's name): in
/// `editor::limits`, `NAME` is `limits::NAME`.
pub fn test_path(module: &str, name: &str) -> String {
    match module.split_once("::") {
        Some((_, inner)) => format!("{inner}::{name}"),
        None => name.to_string(),
    }
}

/// The names in `dir`, sorted.
pub fn file_names(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}
