//! Render pipelines specialized to a scene's features (WGSL `override`
//! constants), for each shading mode, target format and sample count.

use eframe::wgpu;

use super::target::DEPTH_FORMAT;
use crate::scene::ShadingMode;
use crate::shading::Features;

/// What distinguishes one pipeline from another; pipelines are cached by it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// Which shader entry points run.
    pub shading: ShadingMode,
    /// The `override` switches: mask, mix, specular, ambient.
    pub switches: [bool; 4],
    /// Color target format.
    pub format: wgpu::TextureFormat,
    /// Samples per pixel.
    pub sample_count: u32,
}

impl PipelineKey {
    /// The pipeline that simulates `features` into a target of `format` with `sample_count` samples.
    pub fn new(features: &Features, format: wgpu::TextureFormat, sample_count: u32) -> Self {
        let switches = [features.mask, features.mix, features.specular, features.ambient];
        Self { shading: features.shading, switches, format, sample_count }
    }

    fn constants(&self) -> [(&'static str, f64); 4] {
        let names = ["HAS_MASK", "HAS_MIX", "HAS_SPECULAR", "HAS_AMBIENT"];
        let mut constants = names.map(|n| (n, 0.0));
        for (c, on) in constants.iter_mut().zip(self.switches) {
            c.1 = f64::from(u8::from(on));
        }
        constants
    }
}

/// The vertex and fragment entry points of a shading mode in `phong.wgsl`.
fn entry_points(shading: ShadingMode) -> (&'static str, &'static str) {
    match shading {
        ShadingMode::TwoMaterialPhong => ("vs_phong", "fs_phong"),
        ShadingMode::Modulated => ("vs_modulated", "fs_modulated"),
        ShadingMode::BlendMask => ("vs_phong", "fs_blend_mask"),
    }
}

const POSITION: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x3];
const NORMAL: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![1 => Float32x3];
const TANGENT: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![2 => Float32x3];
const TEX_COORD: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![3 => Float32x2];

/// One vertex buffer per attribute stream of `geometry::Mesh`.
fn vertex_buffers() -> [Option<wgpu::VertexBufferLayout<'static>>; 4] {
    [(12, &POSITION), (12, &NORMAL), (12, &TANGENT), (8, &TEX_COORD)].map(|(stride, attributes)| {
        Some(wgpu::VertexBufferLayout { array_stride: stride, step_mode: wgpu::VertexStepMode::Vertex, attributes })
    })
}

/// Compiles the pipeline for `key`.
pub fn create_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    shader: &wgpu::ShaderModule,
    key: PipelineKey,
) -> wgpu::RenderPipeline {
    let (vs, fs) = entry_points(key.shading);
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
            module: shader,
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
