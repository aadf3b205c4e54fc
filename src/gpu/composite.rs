//! Draws the scene's offscreen color target into another render pass (the
//! editor's egui pass). egui's pass has no depth buffer, so the scene is rendered with depth (and
//! MSAA) into its own target first and only copied here — over the viewport
//! background the user chose, where nothing was drawn.

use eframe::wgpu;

use super::layout;
use crate::scene::BACKGROUND;

/// What the viewport shows behind the surface (a view setting, not part of
/// the scene: images keep the scene's own background).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ViewBackground {
    /// The scene's own dark background.
    #[default]
    Dark,
    /// Light grey.
    Light,
    /// A grey checkerboard.
    Checker,
}

impl ViewBackground {
    /// All choices, in menu order.
    pub const ALL: [Self; 3] = [Self::Dark, Self::Light, Self::Checker];

    /// The menu label.
    pub fn label(self) -> &'static str {
        match self {
            Self::Dark => "Dark background",
            Self::Light => "Light background",
            Self::Checker => "Checker background",
        }
    }

    fn index(self) -> usize {
        match self {
            Self::Dark => 0,
            Self::Light => 1,
            Self::Checker => 2,
        }
    }
}

/// The copy pipelines (one per background, made when first used), and the
/// bind group of the current target.
pub struct Composite {
    shader: wgpu::ShaderModule,
    pipeline_layout: wgpu::PipelineLayout,
    surface_format: wgpu::TextureFormat,
    pipelines: [Option<wgpu::RenderPipeline>; 3],
    background: ViewBackground,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    bind_group: Option<wgpu::BindGroup>,
}

impl Composite {
    /// A copy pipeline writing to egui's surface format.
    pub fn new(device: &wgpu::Device, surface_format: wgpu::TextureFormat) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("composite.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/composite.wgsl").into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("phongmix composite"),
            entries: &[layout::fragment_texture(0), layout::fragment_sampler(1)],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("phongmix composite"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        // Linear: a target made smaller while the camera moves is scaled up
        // smoothly (at equal sizes every pixel samples one texel centre).
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("phongmix composite"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let mut composite = Self {
            shader,
            pipeline_layout,
            surface_format,
            pipelines: [None, None, None],
            background: ViewBackground::Dark,
            layout,
            sampler,
            bind_group: None,
        };
        composite.set_background(device, ViewBackground::Dark);
        composite
    }

    /// Chooses the background drawn where the scene's target is transparent
    /// (its pipeline is compiled the first time it is chosen).
    pub fn set_background(&mut self, device: &wgpu::Device, background: ViewBackground) {
        self.background = background;
        if self.pipelines[background.index()].is_none() {
            let pipeline = self.create_pipeline(device, background);
            self.pipelines[background.index()] = Some(pipeline);
        }
    }

    fn create_pipeline(&self, device: &wgpu::Device, background: ViewBackground) -> wgpu::RenderPipeline {
        let constants = [
            ("background_kind", background.index() as f64),
            ("clear_r", f64::from(BACKGROUND.x)),
            ("clear_g", f64::from(BACKGROUND.y)),
            ("clear_b", f64::from(BACKGROUND.z)),
        ];
        layout::ScreenPipeline {
            label: "phongmix composite",
            layout: &self.pipeline_layout,
            shader: &self.shader,
            entry_points: ("vs_main", "fs_main"),
            buffers: &[],
            target: self.surface_format.into(),
            constants: &constants,
        }
        .create(device)
    }

    /// Points the copy at a new color target.
    pub fn set_source(&mut self, device: &wgpu::Device, view: &wgpu::TextureView) {
        self.bind_group = Some(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("phongmix composite"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(view) },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&self.sampler) },
            ],
        }));
    }

    /// Records the copy; egui has set the viewport to the callback's rectangle.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        let pipeline = self.pipelines[self.background.index()].as_ref();
        if let (Some(bind_group), Some(pipeline)) = (&self.bind_group, pipeline) {
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, bind_group, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}
