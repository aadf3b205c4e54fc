//! Bind group layout entries shared by the scene, composite and user
//! interface pipelines, and the screen-space pipeline the last two (and the
//! frame cache) are built with.

use eframe::wgpu;

/// A filterable 2D float texture visible to the fragment stage.
pub fn fragment_texture(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A 2D array of depth layers visible to the vertex and fragment stages (shadow maps).
pub fn depth_array(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Depth,
            view_dimension: wgpu::TextureViewDimension::D2Array,
            multisampled: false,
        },
        count: None,
    }
}

/// A filterable 2D array of float layers visible to the vertex and fragment stages (the shadow cache).
pub fn float_array(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2Array,
            multisampled: false,
        },
        count: None,
    }
}

/// A filtering sampler visible to the vertex and fragment stages.
pub fn filtering_sampler(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

/// A comparison sampler visible to the vertex and fragment stages.
pub fn comparison_sampler(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
        count: None,
    }
}

/// A filtering sampler visible to the fragment stage.
pub fn fragment_sampler(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

/// A uniform buffer visible to `stages`, of at least `min_size` bytes (None: any).
pub fn uniform(binding: u32, stages: wgpu::ShaderStages, min_size: Option<u64>) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: stages,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: min_size.and_then(wgpu::BufferSize::new),
        },
        count: None,
    }
}

/// A pipeline that draws in screen space onto one colour target (no depth,
/// no multisampling): the composite, the frame cache and the user interface.
pub struct ScreenPipeline<'a> {
    /// Debug label.
    pub label: &'static str,
    /// Bind groups it uses.
    pub layout: &'a wgpu::PipelineLayout,
    /// The module holding both entry points.
    pub shader: &'a wgpu::ShaderModule,
    /// Vertex and fragment entry points.
    pub entry_points: (&'a str, &'a str),
    /// Vertex buffers (none: positions from the vertex index).
    pub buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    /// The target's format, blending and write mask.
    pub target: wgpu::ColorTargetState,
    /// Values of the module's override constants.
    pub constants: &'a [(&'a str, f64)],
}

impl ScreenPipeline<'_> {
    /// Compiles the pipeline.
    pub fn create(&self, device: &wgpu::Device) -> wgpu::RenderPipeline {
        let options =
            wgpu::PipelineCompilationOptions { constants: self.constants, zero_initialize_workgroup_memory: true };
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(self.label),
            layout: Some(self.layout),
            vertex: wgpu::VertexState {
                module: self.shader,
                entry_point: Some(self.entry_points.0),
                compilation_options: options.clone(),
                buffers: self.buffers,
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: self.shader,
                entry_point: Some(self.entry_points.1),
                compilation_options: options,
                targets: &[Some(self.target.clone())],
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}
