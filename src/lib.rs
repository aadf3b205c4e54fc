//! phongmix: a live editor for spatially varying two-material Phong shading.
//!
//! Layers (see docs/ARCHITECTURE.md): [`scene`], [`geometry`], [`shading`], [`mask`]
//! and [`model`] are pure; [`gpu`] holds all wgpu code and the one [`gpu::Renderer`] that
//! the editor, the CLI and the tests share.

pub mod accuracy;
pub mod allocator;
pub mod budget;
pub mod cancel;
pub mod compare;
pub mod editor;
pub mod export;
pub mod fsio;
pub mod geometry;
pub mod gpu;
pub mod mask;
pub mod mesh;
pub mod model;
pub mod preset;
pub mod scene;
pub mod shading;
pub mod ui;
