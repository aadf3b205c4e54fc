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
