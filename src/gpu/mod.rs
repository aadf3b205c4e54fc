//! wgpu only: the headless context, render targets, the one `Renderer` that
//! serves the editor, the CLI and the tests, and its read-back.
//!
//! `docs/ARCHITECTURE.md` §1–2 (layers, the path of a frame) and §3 (the
//! rendering specification the shaders implement).

mod composite;
mod context;
mod export;
mod frame_cache;
pub mod layout;
mod mask_texture;
mod mesh_buffers;
mod normal_map_texture;
mod offscreen;
mod paint_texture;
mod pipelines;
mod renderer;
mod shadow_cache;
mod shadow_maps;
mod target;
mod ui_painter;
mod uniforms;

pub use composite::{Composite, ViewBackground};
pub use context::GpuContext;
pub use export::{ImageKind, MAX_SUPERSAMPLE, render_image};
pub use frame_cache::{FrameCache, PixelRect, intersect, outward_pixels};
pub use offscreen::{FrameTime, OffscreenRenderer};
pub use pipelines::PipelineKey;
pub use renderer::{DrawSettings, PreparedFrame, RenderStats, Renderer, Specialization};
pub use target::{COLOR_FORMAT, DEPTH_FORMAT, FLOAT_COLOR_FORMAT, RenderTarget};
pub use ui_painter::{UI_VERTEX_SIZE, UiDraw, UiFrame, UiPainter, UiShading};
pub use uniforms::FrameUniforms;

use thiserror::Error;

/// The WGSL source of the seed's shaders (common declarations + entry points).
pub const PHONG_WGSL: &str = concat!(
    include_str!("../../shaders/real_f32.wgsl"),
    include_str!("../../shaders/common.wgsl"),
    include_str!("../../shaders/lighting.wgsl"),
    include_str!("../../shaders/phong.wgsl")
);

/// The half-precision fragment stage (needs the adapter's `shader-f16`).
pub const PHONG_F16_WGSL: &str = concat!(
    include_str!("../../shaders/real_f16.wgsl"),
    include_str!("../../shaders/common.wgsl"),
    include_str!("../../shaders/lighting.wgsl"),
    include_str!("../../shaders/phong_f16.wgsl")
);

/// What to install or try when no GPU driver works: said by the headless
/// renderer and by the editor when its window cannot get a GPU surface.
pub const NO_DRIVER_HELP: &str = "Install a Vulkan driver; without a GPU, Mesa's software driver works: \
     `apt-get install mesa-vulkan-drivers libvulkan1` (Debian/Ubuntu). WGPU_BACKEND=vulkan or WGPU_BACKEND=gl \
     chooses the Vulkan or the OpenGL backend.";

/// Why the GPU path could not run.
#[derive(Debug, Error)]
pub enum GpuError {
    /// No adapter: no GPU driver and no software driver installed.
    #[error("no GPU adapter found ({0}). {NO_DRIVER_HELP}")]
    NoAdapter(String),
    /// The adapter refused to create a device.
    #[error("the GPU adapter `{adapter}` could not create a device: {reason}")]
    NoDevice {
        /// Adapter name.
        adapter: String,
        /// wgpu's reason.
        reason: String,
    },
    /// A mesh does not fit the device's buffer limits.
    #[error(
        "the mesh is too large for this GPU: {vertices} vertices need a {bytes}-byte buffer, the device allows {limit} bytes; lower the resolution"
    )]
    MeshTooLarge {
        /// Vertex count of the mesh.
        vertices: usize,
        /// Size of the largest buffer it needs.
        bytes: u64,
        /// The device's `max_buffer_size`.
        limit: u64,
    },
    /// An image (the blend mask, a normal map) is larger than the device's texture limit.
    #[error("the {what} is {width}×{height}; this GPU allows at most {limit} texels per side")]
    MaskTooLarge {
        /// What the image is ("blend mask", "normal map").
        what: &'static str,
        /// Mask width.
        width: u32,
        /// Mask height.
        height: u32,
        /// The device's `max_texture_dimension_2d`.
        limit: u32,
    },
    /// Reading a rendered image back failed.
    #[error("reading the rendered image back from the GPU failed: {0}")]
    ReadBack(String),
    /// A render target larger than the device allows.
    #[error("a {width}×{height} image is larger than this GPU allows ({limit} pixels per side); choose a smaller size")]
    TargetTooLarge {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The device's `max_texture_dimension_2d`.
        limit: u32,
    },
    /// The device could not allocate what was asked (its own memory, not the budget).
    #[error("the GPU could not allocate {what}: {reason}")]
    OutOfDeviceMemory {
        /// What was being allocated.
        what: String,
        /// wgpu's error.
        reason: String,
    },
    /// An allocation would exceed the memory budget.
    #[error("{0}")]
    Budget(#[from] crate::budget::BudgetError),
}
