//! The CPU reference: the seed's shader math in f64 and a small rasterizer
//! that renders a whole scene from the exact surface. The oracle for tests and
//! for accuracy measurements.
//!
//! The math is specified in `docs/ARCHITECTURE.md` §3 (the seed = the
//! original assignment it describes).

mod features;
mod gouraud;
mod model_reference;
pub mod normal_map;
mod phong;
mod raster;
mod reference;
pub mod shadow_cache;
pub mod shadows;

pub use features::{
    FRAGMENT_FRAME, Features, LIGHT_COUNT, SHADOW_CACHE, SHADOW_LOOKUPS, SHADOW_TAPS, SWITCH_COUNT, Switch, light_bits,
};
pub use phong::{
    BlendedMaterial, Lights, NORMALIZE_EPS_SQ, PhongTerms, TangentSpaceDirs, blend, fragment_color, phong, phong_terms,
    safe_normalize, specular_term, vertex_stage,
};
pub use raster::{ClipVertex, SampleHit, rasterize};
pub use reference::{
    PixelSample, ReferenceImage, ReferenceOptions, pixel_samples, reference_bytes, reference_pixel, render_reference,
};
