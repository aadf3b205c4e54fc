//! The renderer against the f64 reference and its own promises: geometry,
//! GPU vs reference, hard cases, specialization, accuracy and its ceilings,
//! Auto quality, the shaders, painting on the surface, and the numerical
//! properties. One test binary (see docs/testing.md, "Where a test goes").

#[path = "../support/mod.rs"]
mod support;

mod accuracy;
mod accuracy_ceilings;
mod auto_view;
mod geometry;
mod gpu_limits;
mod gpu_vs_reference;
mod hard_cases;
mod inspect;
mod lights;
mod mask_paint;
mod model_render;
mod normal_maps;
mod quality_search;
mod shader;
mod shadow_cache;
mod shadows;
mod specialization;
mod stability_props;
