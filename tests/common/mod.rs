//! Shared helpers of the GPU tests.
#![allow(dead_code)]

pub mod editor;

use std::path::PathBuf;

use phongmix::gpu::OffscreenRenderer;

/// The headless renderer. CI installs Mesa's lavapipe, so a missing adapter
/// is a failure, not a skip.
pub fn offscreen() -> OffscreenRenderer {
    OffscreenRenderer::new().unwrap_or_else(|e| panic!("{e}"))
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
    use phongmix::mask::{Brush, PaintLayer, Stroke};
    let (w, h) = paint_layer_size(shape, 256.0 / surface_lengths(shape).0);
    let mut layer = PaintLayer::empty(w, h);
    let atlas = surface_atlas(shape, &layer).expect("within the memory budget");
    let (wf, hf) = (w as f32, h as f32);
    let hard = Brush { radius: 0.03 * wf, hardness: 0.8, strength: 1.0, value: 0.9, eraser: false };
    let (mut stroke, mut centers) = Stroke::begin((wf - 0.06 * wf, 0.55 * hf));
    centers.extend(stroke.to((wf + 0.06 * wf, 0.6 * hf), hard.spacing()));
    layer.paint_on_surface(&atlas, &hard, &centers, &mut |_, _| {});
    let soft = Brush { radius: 0.04 * wf, hardness: 0.2, strength: 0.5, value: 0.2, eraser: false };
    layer.paint_on_surface(&atlas, &soft, &[(0.3 * wf, 0.0), (0.55 * wf, 0.45 * hf)], &mut |_, _| {});
    assert!(!layer.is_empty());
    layer
}
