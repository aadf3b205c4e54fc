//! The shadow maps: one 32-bit depth layer per view of each light that casts
//! a shadow (`shading::shadows::ShadowLayout`), drawn from the scene's mesh
//! before the frame's pass, and drawn again only when what they show
//! changed: the mesh, a light's view of it (a light in view space moves with
//! the camera; one in the world does not: only the moved light's layers
//! are drawn again), or the map size.

use eframe::wgpu;

use super::mesh_buffers::GpuMesh;
use crate::shading::shadows::{MAX_SHADOW_VIEWS, ShadowLayout};

/// 4 × 4 f32 matrices, one per layer.
type Matrices = [[[f32; 4]; 4]; MAX_SHADOW_VIEWS];

/// What the layers hold: the mesh upload, each layer's model → clip matrix, the size.
#[derive(Clone, Debug, PartialEq)]
struct Drawn {
    mesh: u64,
    model_to_clip: Vec<[[f32; 4]; 4]>,
    resolution: u32,
}

/// The depth layers, their pipeline and the matrices both passes read.
pub(super) struct ShadowMaps {
    pipeline: wgpu::RenderPipeline,
    depth_buffer: wgpu::Buffer,
    depth_group: wgpu::BindGroup,
    /// View space → each layer's clip space, for the frame's lookups.
    lookup_buffer: wgpu::Buffer,
    lookup: Option<Box<Matrices>>,
    sampler: wgpu::Sampler,
    texture: wgpu::Texture,
    array_view: wgpu::TextureView,
    layer_views: Vec<wgpu::TextureView>,
    /// (resolution, layers) of the texture.
    size: (u32, u32),
    drawn: Option<Drawn>,
    /// What the layers are to hold after the next encode, and which of them
    /// it draws (None: they hold what the frame needs).
    pending: Option<(Drawn, Vec<bool>)>,
    /// Counts the redraws asked for: the same number, the same maps.
    revision: u64,
    /// Per layer, the revision that last drew it.
    layer_revisions: Vec<u64>,
}

/// One light's maps, as the shadow cache sees them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct LightMaps {
    /// The last revision that drew one of its layers: a new number, new maps.
    pub revision: u64,
    /// One of its layers is drawn again this frame.
    pub redrawn: bool,
}

/// A texture of `layers` layers of `format`, drawn into and sampled: its
/// array view (for a bind group) and one view per layer (to draw into).
pub(super) type Layers = (wgpu::Texture, wgpu::TextureView, Vec<wgpu::TextureView>);

/// [`Layers`] of `width` × `height` texels in `format`, named `label`.
pub(super) fn layered_texture(
    device: &wgpu::Device,
    label: &str,
    format: wgpu::TextureFormat,
    (width, height, layers): (u32, u32, u32),
) -> Layers {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: layers },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let array_view = texture.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    });
    let layer_views = (0..layers)
        .map(|layer| {
            texture.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_array_layer: layer,
                array_layer_count: Some(1),
                ..Default::default()
            })
        })
        .collect();
    (texture, array_view, layer_views)
}

fn depth_texture(device: &wgpu::Device, resolution: u32, layers: u32) -> Layers {
    layered_texture(device, "phongmix shadow maps", wgpu::TextureFormat::Depth32Float, (resolution, resolution, layers))
}

fn matrices_buffer(device: &wgpu::Device, label: &str) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: std::mem::size_of::<Matrices>() as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

fn depth_pipeline(device: &wgpu::Device, layout: &wgpu::BindGroupLayout) -> wgpu::RenderPipeline {
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("shadow_depth.wgsl"),
        source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/shadow_depth.wgsl").into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("phongmix shadow depth"),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    const POSITION: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x3];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("phongmix shadow depth"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &shader,
            entry_point: Some("vs_shadow_depth"),
            compilation_options: Default::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: 12,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &POSITION,
            })],
        },
        primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: wgpu::TextureFormat::Depth32Float,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            // Slope-scaled: surfaces seen at a grazing angle from the light
            // are pushed back more (the lookup adds a normal offset too).
            bias: wgpu::DepthBiasState { constant: 0, slope_scale: 1.5, clamp: 0.0 },
        }),
        multisample: Default::default(),
        fragment: None,
        multiview_mask: None,
        cache: None,
    })
}

impl ShadowMaps {
    /// A 1 × 1 stand-in layer (a frame without shadows binds it and never reads it).
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("phongmix shadow depth"),
            entries: &[super::layout::uniform(0, wgpu::ShaderStages::VERTEX, None)],
        });
        let depth_buffer = matrices_buffer(device, "phongmix shadow depth views");
        let depth_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("phongmix shadow depth"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: depth_buffer.as_entire_binding() }],
        });
        let (texture, array_view, layer_views) = depth_texture(device, 1, 1);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("phongmix shadow compare"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        Self {
            pipeline: depth_pipeline(device, &layout),
            depth_buffer,
            depth_group,
            lookup_buffer: matrices_buffer(device, "phongmix shadow lookup views"),
            lookup: None,
            sampler,
            texture,
            array_view,
            layer_views,
            size: (1, 1),
            drawn: None,
            pending: None,
            revision: 0,
            layer_revisions: Vec::new(),
        }
    }

    /// Makes the layers ready for `layout` (views of the mesh uploaded as
    /// `mesh`; `model` is the model matrix, `view_to_world` the camera's
    /// inverse view): a new texture if the size changed (true: rebind it),
    /// the lookup matrices written if they changed, and the layers marked
    /// to be drawn if what they show changed (or always, with `cache` off).
    pub fn sync(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &ShadowLayout,
        (mesh, model, view_to_world): (u64, glam::DMat4, glam::DMat4),
        cache: bool,
    ) -> bool {
        let layers = layout.views.len() as u32;
        let mut rebind = false;
        if layers > 0 && self.size != (layout.resolution, layers) {
            (self.texture, self.array_view, self.layer_views) = depth_texture(device, layout.resolution, layers);
            self.size = (layout.resolution, layers);
            self.drawn = None;
            rebind = true;
        }
        let f32s = |m: glam::DMat4| m.as_mat4().to_cols_array_2d();
        let mut lookup = Box::new([[[0.0; 4]; 4]; MAX_SHADOW_VIEWS]);
        for (slot, view) in lookup.iter_mut().zip(&layout.views) {
            *slot = f32s(view.world_to_clip * view_to_world);
        }
        if self.lookup.as_ref() != Some(&lookup) {
            queue.write_buffer(&self.lookup_buffer, 0, bytemuck::cast_slice(lookup.as_slice()));
            self.lookup = Some(lookup);
        }
        let wanted = Drawn {
            mesh,
            model_to_clip: layout.views.iter().map(|v| f32s(v.world_to_clip * model)).collect(),
            resolution: layout.resolution,
        };
        let stale = self.stale_layers(&wanted, cache);
        self.layer_revisions.resize(stale.len(), 0);
        if layers > 0 && stale.contains(&true) {
            self.revision += 1;
            for (drawn_at, _) in self.layer_revisions.iter_mut().zip(&stale).filter(|(_, s)| **s) {
                *drawn_at = self.revision;
            }
            self.pending = Some((wanted, stale));
        } else {
            self.pending = None;
        }
        rebind
    }

    /// Which layers must be drawn to hold `wanted`: only those whose view
    /// changed while the mesh and size stay (a light moving with the
    /// camera redraws its own map, not a world light's), every one when
    /// either changed or with `cache` off.
    fn stale_layers(&self, wanted: &Drawn, cache: bool) -> Vec<bool> {
        let count = wanted.model_to_clip.len();
        match &self.drawn {
            Some(drawn)
                if cache
                    && drawn.mesh == wanted.mesh
                    && drawn.resolution == wanted.resolution
                    && drawn.model_to_clip.len() == count =>
            {
                drawn.model_to_clip.iter().zip(&wanted.model_to_clip).map(|(was, is)| was != is).collect()
            }
            _ => vec![true; count],
        }
    }

    /// The maps of the light whose layers are `(first, count)`: which
    /// revision drew them last and whether the next encode draws them again.
    pub fn light_maps(&self, (first, count): (u32, u32)) -> LightMaps {
        let range = first as usize..(first + count) as usize;
        let revision = self.layer_revisions.get(range.clone()).and_then(|r| r.iter().max().copied()).unwrap_or(0);
        let redrawn =
            self.pending.as_ref().is_some_and(|(_, stale)| stale.get(range).is_some_and(|s| s.contains(&true)));
        LightMaps { revision, redrawn }
    }

    /// Draws the layers marked by [`ShadowMaps::sync`] from `mesh`; returns
    /// how many. `begin`: a query set and index the first pass writes its
    /// start time to (so a timed frame includes its shadow passes).
    pub fn encode(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        mesh: &GpuMesh,
        begin: Option<(&wgpu::QuerySet, u32)>,
    ) -> u64 {
        let Some((wanted, stale)) = self.pending.take() else { return 0 };
        let first = stale.iter().position(|s| *s);
        let mut matrices = Box::new([[[0.0f32; 4]; 4]; MAX_SHADOW_VIEWS]);
        for (slot, m) in matrices.iter_mut().zip(&wanted.model_to_clip) {
            *slot = *m;
        }
        queue.write_buffer(&self.depth_buffer, 0, bytemuck::cast_slice(matrices.as_slice()));
        let layers = self.layer_views.iter().enumerate().take(wanted.model_to_clip.len());
        for (layer, view) in layers.filter(|(layer, _)| stale[*layer]) {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("phongmix shadow map"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store }),
                    stencil_ops: None,
                }),
                timestamp_writes: begin.filter(|_| Some(layer) == first).map(|(query_set, index)| {
                    wgpu::RenderPassTimestampWrites {
                        query_set,
                        beginning_of_pass_write_index: Some(index),
                        end_of_pass_write_index: None,
                    }
                }),
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &self.depth_group, &[]);
            pass.set_vertex_buffer(0, mesh.streams[0].slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            let layer = layer as u32;
            pass.draw_indexed(0..mesh.index_count, 0, layer..layer + 1);
        }
        self.drawn = Some(wanted);
        stale.iter().filter(|s| **s).count() as u64
    }

    /// The layers, for the frame's bind group.
    pub fn array_view(&self) -> &wgpu::TextureView {
        &self.array_view
    }

    /// The comparison sampler (bilinear: one lookup compares 2 × 2 texels).
    pub fn sampler(&self) -> &wgpu::Sampler {
        &self.sampler
    }

    /// The view → layer clip matrices, for the frame's bind group.
    pub fn lookup_buffer(&self) -> &wgpu::Buffer {
        &self.lookup_buffer
    }
}
