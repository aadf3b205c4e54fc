//! The editor driven through AccessKit with egui_kittest and rendered with
//! wgpu on lavapipe: panels, files, the library, painting, the view, the
//! accuracy window and the frame cache. One test binary (see
//! docs/testing.md, "Where a test goes").

#[path = "../support/mod.rs"]
mod support;

mod accuracy;
mod auto;
mod brush;
mod export;
mod fields;
mod files;
mod frame_cache;
mod keys;
mod library;
mod lights;
mod limits;
mod model;
mod normal_maps;
mod paint;
mod recovery;
mod recovery_crash;
mod view;
mod window;
