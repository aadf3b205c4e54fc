//! Render pipelines specialized to a scene's features (WGSL `override`
//! constants), for each shading mode, target format and sample count.

use eframe::wgpu;

use super::target::DEPTH_FORMAT;
use crate::scene::{Lighting, Precision, ShadingMode};
use crate::shading::{
    FRAGMENT_FRAME, Features, LIGHT_COUNT, SHADOW_CACHE, SHADOW_LOOKUPS, SHADOW_TAPS, SWITCH_COUNT, Switch,
};

/// What distinguishes one pipeline from another; pipelines are cached by it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// Which shader entry points run.
    pub shading: ShadingMode,
    /// The `override` switches, in [`Switch::ALL`] order.
    pub switches: [bool; SWITCH_COUNT],
    /// Length of the light loop.
    pub lights: u32,
    /// Shadow lookups per light (1 or 9).
    pub shadow_taps: u32,
    /// Shadows read from the shadow cache, not the maps.
    pub shadow_cache: bool,
    /// Lights a fragment looks up in their shadow maps, a bit each.
    pub shadow_lookups: u32,
    /// Per-fragment or per-vertex lighting.
    pub lighting: Lighting,
    /// f32 or f16 fragment lighting.
    pub precision: Precision,
    /// Color target format.
    pub format: wgpu::TextureFormat,
    /// Samples per pixel.
    pub sample_count: u32,
}

impl PipelineKey {
    /// The pipeline that simulates `features` into a target of `format` with `sample_count` samples.
    pub fn new(features: &Features, format: wgpu::TextureFormat, sample_count: u32) -> Self {
        Self {
            shading: features.shading,
            switches: features.switches(),
            lights: features.lights,
            shadow_taps: features.shadow_taps,
            shadow_cache: features.shadow_cache,
            shadow_lookups: if features.shadow { features.shadow_lookups } else { 0 },
            lighting: features.lighting,
            precision: features.precision,
            format,
            sample_count,
        }
    }

    /// The WGSL `override` constants: the switches, then the light count,
    /// the shadow lookups per light, the shadow cache, the lights looked up
    /// beside it and the per-fragment frame.
    fn constants(&self) -> [(&'static str, f64); SWITCH_COUNT + 5] {
        std::array::from_fn(|k| match Switch::ALL.get(k) {
            Some(switch) => (switch.constant(), f64::from(u8::from(self.switches[k]))),
            None if k == SWITCH_COUNT => (LIGHT_COUNT, f64::from(self.lights)),
            None if k == SWITCH_COUNT + 1 => (SHADOW_TAPS, f64::from(self.shadow_taps)),
            None if k == SWITCH_COUNT + 2 => (SHADOW_CACHE, f64::from(u8::from(self.shadow_cache))),
            None if k == SWITCH_COUNT + 3 => (SHADOW_LOOKUPS, f64::from(self.shadow_lookups)),
            None => (FRAGMENT_FRAME, f64::from(u8::from(self.lighting == Lighting::PerFragmentFrame))),
        })
    }
}

/// The vertex and fragment entry points of a pipeline (`fs_phong_f16` is in the f16 module).
fn entry_points(key: &PipelineKey) -> (&'static str, &'static str) {
    match (key.shading, key.lighting, key.precision) {
        (ShadingMode::TwoMaterialPhong, Lighting::PerVertex, _) => ("vs_gouraud", "fs_gouraud"),
        (ShadingMode::TwoMaterialPhong, _, Precision::F16) => ("vs_phong", "fs_phong_f16"),
        (ShadingMode::TwoMaterialPhong, _, Precision::F32) => ("vs_phong", "fs_phong"),
        (ShadingMode::Modulated, ..) => ("vs_modulated", "fs_modulated"),
        (ShadingMode::BlendMask, ..) => ("vs_phong", "fs_blend_mask"),
    }
}

const POSITION: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x3];
const NORMAL: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![1 => Float32x3];
const TANGENT: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![2 => Float32x3];
const TEX_COORD: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![3 => Float32x2];
const HANDEDNESS: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![4 => Float32];

/// One vertex buffer per attribute stream of `geometry::Mesh`.
fn vertex_buffers() -> [Option<wgpu::VertexBufferLayout<'static>>; 5] {
    [(12, &POSITION), (12, &NORMAL), (12, &TANGENT), (8, &TEX_COORD), (4, &HANDEDNESS)].map(|(stride, attributes)| {
        Some(wgpu::VertexBufferLayout { array_stride: stride, step_mode: wgpu::VertexStepMode::Vertex, attributes })
    })
}

/// Compiles the pipeline for `key`; `f16_shader` is the half-precision module
/// (None where the device lacks `shader-f16`: then the key must be f32).
pub fn create_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    f16_shader: Option<&wgpu::ShaderModule>,
    key: PipelineKey,
) -> wgpu::RenderPipeline {
    let (vs, fs) = entry_points(&key);
    let fragment_module = if key.precision == Precision::F16 { f16_shader.unwrap_or(shader) } else { shader };
    let buffers = vertex_buffers();
    let constants = key.constants();
    let compilation_options =
        wgpu::PipelineCompilationOptions { constants: &constants, zero_initialize_workgroup_memory: true };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("phongmix scene"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some(vs),
            compilation_options: compilation_options.clone(),
            buffers: &buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Greater),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState { count: key.sample_count, ..Default::default() },
        fragment: Some(wgpu::FragmentState {
            module: fragment_module,
            entry_point: Some(fs),
            compilation_options,
            targets: &[Some(wgpu::ColorTargetState {
                format: key.format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The shadow cache's bake pipeline (`vs_shadow_bake`, `fs_shadow_bake`) for
/// `lights` shining lights, those of bit set `lookups` with maps, each
/// looked up `taps` times: the surface drawn
/// at its uv into one RGBA8 cache layer, no depth test.
pub fn create_bake_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    (lights, taps, lookups): (u32, u32, u32),
) -> wgpu::RenderPipeline {
    let buffers = vertex_buffers();
    let constants = [
        (Switch::Shadow.constant(), 1.0),
        (LIGHT_COUNT, f64::from(lights)),
        (SHADOW_TAPS, f64::from(taps)),
        (SHADOW_LOOKUPS, f64::from(lookups)),
    ];
    let compilation_options =
        wgpu::PipelineCompilationOptions { constants: &constants, zero_initialize_workgroup_memory: true };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("phongmix shadow cache bake"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module: shader,
            entry_point: Some("vs_shadow_bake"),
            compilation_options: compilation_options.clone(),
            buffers: &buffers,
        },
        primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: shader,
            entry_point: Some("fs_shadow_bake"),
            compilation_options,
            targets: &[Some(wgpu::ColorTargetState {
                format: super::shadow_cache::FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}
