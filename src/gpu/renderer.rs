//! The one renderer: keeps the scene's mesh, mask and uniforms on the GPU,
//! doing only the work a change asks for, and draws into a `RenderTarget`.

use std::collections::HashMap;
use std::sync::Arc;

use eframe::wgpu;

use super::mask_texture::{UploadedMask, mask_sampler};
use super::mesh_buffers::{self, GpuMesh, check_mesh_size};
use super::normal_map_texture::NormalMapTextures;
use super::paint_texture::PaintTextures;
use super::pipelines::{PipelineKey, create_pipeline};
use super::shadow_cache::ShadowCache;
use super::shadow_maps::ShadowMaps;
use super::target::RenderTarget;
use super::uniforms::FrameUniforms;
use super::{GpuError, PHONG_F16_WGSL, PHONG_WGSL, layout};
use crate::geometry::{self, MeshCache, ShapeMesh};
use crate::mask::{Addressing, BlendLayers, TexturesRevision};
use crate::scene::{BACKGROUND, MaskFilter, Precision, Scene, SceneMatrices};
use crate::shading::Features;

mod shadows;
mod textures;

/// Counters of the work the renderer has done, for tests and the debug panel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RenderStats {
    /// Meshes built and uploaded.
    pub mesh_builds: u64,
    /// Pipelines compiled.
    pub pipeline_compiles: u64,
    /// Uniform buffer writes.
    pub uniform_writes: u64,
    /// Mask uploads (whole or partial).
    pub mask_uploads: u64,
    /// Mask bytes sent to the GPU.
    pub mask_bytes_uploaded: u64,
    /// Paint layer uploads (whole or partial, both planes).
    pub paint_uploads: u64,
    /// Paint layer bytes sent to the GPU.
    pub paint_bytes_uploaded: u64,
    /// Syncs that uploaded a normal map (or a material's flat stand-in).
    pub normal_map_uploads: u64,
    /// Frames drawn.
    pub frames: u64,
    /// Shadow-map layers drawn (each a depth pass over the mesh).
    pub shadow_layers: u64,
    /// Shadow-cache layers baked (each a pass over the mesh at its uv).
    pub shadow_cache_layers: u64,
}

/// What [`Renderer::prepare`] decided for one frame; [`Renderer::draw`]
/// uses exactly this.
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedFrame {
    /// The effects the frame simulates.
    pub features: Features,
    /// The pipeline it draws with (compiled by `prepare`).
    pub key: PipelineKey,
    /// Why the scene's mesh could not be uploaded, when the frame draws the
    /// last mesh that could (the editor keeps it on screen and says why).
    pub stale_mesh: Option<String>,
}

/// Draws scenes with the seed's shaders. Holds clones of the device and queue.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    shader: wgpu::ShaderModule,
    f16_shader: Option<wgpu::ShaderModule>,
    bind_group_layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    pipelines: HashMap<PipelineKey, wgpu::RenderPipeline>,
    uniform_buffer: wgpu::Buffer,
    uniforms: Option<FrameUniforms>,
    mesh: Option<GpuMesh>,
    mask: Option<UploadedMask>,
    paint: PaintTextures,
    normal_maps: NormalMapTextures,
    samplers: [wgpu::Sampler; 4],
    bind_group: Option<(wgpu::BindGroup, MaskFilter, Addressing)>,
    /// The frame's bindings with a stand-in for the shadow cache: the
    /// cache's bake reads the maps through it while it writes the cache.
    bake_group: Option<wgpu::BindGroup>,
    /// The images' revision (and whether mipmapped) the textures hold: a
    /// frame with the same has no texture to look at.
    synced: Option<(TexturesRevision, bool)>,
    stats: RenderStats,
    meshes: MeshCache,
    specialization: Specialization,
    features: Option<Features>,
    /// Clear to alpha 0 (the editor composites its chosen background there).
    transparent_background: bool,
    shadow_maps: ShadowMaps,
    shadow_cache: ShadowCache,
    /// Keep shadow maps while what they show is unchanged (off: draw them
    /// every frame, as when the light moves: what the ladder times).
    cache_shadows: bool,
    /// Factor on the shadow lookup's normal offset (1; tests inject −1).
    shadow_offset: f32,
}

/// How the renderer picks the features a pipeline simulates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Specialization {
    /// `Features::of(scene, mask)`: only what the scene calls for (the default).
    ByScene,
    /// Every effect on: the unspecialized shader (for comparisons and benchmarks).
    Full,
    /// Exactly these features, whatever the scene (for tests and debugging).
    Forced(Features),
}

/// The settings that change what a renderer draws: two renderers (of one
/// adapter) with equal settings draw a frame alike.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrawSettings {
    specialization: Specialization,
    transparent_background: bool,
    shadow_offset: f32,
}

fn filter_index(filter: MaskFilter) -> usize {
    MaskFilter::ALL.iter().position(|f| *f == filter).unwrap_or(1)
}

impl Renderer {
    /// A renderer on `device`; nothing is uploaded until [`Renderer::prepare`].
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("phong.wgsl"),
            source: wgpu::ShaderSource::Wgsl(PHONG_WGSL.into()),
        });
        let f16_shader = device.features().contains(wgpu::Features::SHADER_F16).then(|| {
            device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("phong_f16.wgsl"),
                source: wgpu::ShaderSource::Wgsl(PHONG_F16_WGSL.into()),
            })
        });
        let bind_group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("phongmix frame"),
            entries: &[
                layout::uniform(0, wgpu::ShaderStages::VERTEX_FRAGMENT, None),
                layout::fragment_texture(1),
                layout::fragment_sampler(2),
                layout::fragment_texture(3),
                layout::fragment_texture(4),
                layout::fragment_sampler(5),
                layout::depth_array(6),
                layout::comparison_sampler(7),
                layout::uniform(8, wgpu::ShaderStages::VERTEX_FRAGMENT, None),
                layout::fragment_texture(9),
                layout::fragment_texture(10),
                layout::float_array(11),
                layout::filtering_sampler(12),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("phongmix"),
            bind_group_layouts: &[Some(&bind_group_layout)],
            immediate_size: 0,
        });
        let uniform_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("phongmix frame uniforms"),
            size: std::mem::size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self {
            samplers: MaskFilter::ALL.map(|f| mask_sampler(device, f)),
            device: device.clone(),
            queue: queue.clone(),
            shader,
            f16_shader,
            bind_group_layout,
            pipeline_layout,
            pipelines: HashMap::new(),
            uniform_buffer,
            uniforms: None,
            mesh: None,
            mask: None,
            paint: PaintTextures::default(),
            normal_maps: NormalMapTextures::default(),
            bind_group: None,
            bake_group: None,
            synced: None,
            stats: RenderStats::default(),
            meshes: MeshCache::default(),
            specialization: Specialization::ByScene,
            features: None,
            transparent_background: false,
            shadow_maps: ShadowMaps::new(device),
            shadow_cache: ShadowCache::new(device),
            cache_shadows: true,
            shadow_offset: 1.0,
        }
    }

    /// Scales the shadow lookup's normal offset (1 by default). For tests:
    /// −1 is the bug "bias sign flipped", which the comparisons must catch.
    pub fn set_shadow_offset(&mut self, scale: f32) {
        self.shadow_offset = scale;
    }

    /// Keeps shadow maps while what they show is unchanged (the default), or
    /// draws them every frame (`false`: a frame's cost when a light moves).
    pub fn set_shadow_cache(&mut self, cache: bool) {
        self.cache_shadows = cache;
    }

    /// Clears the background to alpha 0 instead of 1 (its colour stays the
    /// scene background): the editor's viewport composites a chosen
    /// background where nothing is drawn. Images (`render`, tests) keep alpha 1.
    pub fn set_transparent_background(&mut self, transparent: bool) {
        self.transparent_background = transparent;
    }

    /// Chooses how pipelines are specialized (by default to the scene's [`Features`]).
    pub fn set_specialization(&mut self, specialization: Specialization) {
        self.specialization = specialization;
        self.features = None;
        self.uniforms = None;
    }

    /// What the renderer's settings make of a frame (a kept image is stale once they change).
    pub fn draw_settings(&self) -> DrawSettings {
        DrawSettings {
            specialization: self.specialization,
            transparent_background: self.transparent_background,
            shadow_offset: self.shadow_offset,
        }
    }

    /// Whether the device runs the half-precision shader (`shader-f16`).
    pub fn supports_f16(&self) -> bool {
        self.f16_shader.is_some()
    }

    /// The features the last [`Renderer::prepare`] chose.
    pub fn features(&self) -> Option<Features> {
        self.features
    }

    /// Vertices and triangles of the mesh on the GPU (the one drawn), if any.
    pub fn drawn_mesh(&self) -> Option<(usize, usize)> {
        self.mesh.as_ref().map(|m| (m.vertex_count, m.index_count as usize / 3))
    }

    /// Brings the GPU state up to date with `scene` and `layers` (a pattern
    /// mask, and a paint layer if the scene has one) for `target` and
    /// decides the frame once: the features, the one pipeline it will use
    /// (compiled now if new) and its uniforms. Only what changed is redone:
    /// the mesh when the shape changed (built through the renderer's own
    /// [`MeshCache`]), the masks' dirty rectangles, uniforms that differ.
    pub fn prepare<'a>(
        &mut self,
        scene: &Scene,
        layers: impl Into<BlendLayers<'a>>,
        target: &RenderTarget,
    ) -> Result<PreparedFrame, GpuError> {
        self.prepare_frame(scene, layers.into(), target, None, false)
    }

    /// [`Renderer::prepare`] for the editor, with a mesh the caller built for
    /// `scene.shape` (the editor shares its mesh with picking; None: the
    /// renderer's own). A mesh the device refuses keeps the last one drawn
    /// on screen, if there is one, and the frame's `stale_mesh` says why.
    pub fn prepare_with<'a>(
        &mut self,
        scene: &Scene,
        layers: impl Into<BlendLayers<'a>>,
        target: &RenderTarget,
        mesh: Option<Arc<ShapeMesh>>,
    ) -> Result<PreparedFrame, GpuError> {
        self.prepare_frame(scene, layers.into(), target, mesh, true)
    }

    fn prepare_frame(
        &mut self,
        scene: &Scene,
        layers: BlendLayers<'_>,
        target: &RenderTarget,
        mesh: Option<Arc<ShapeMesh>>,
        keep_last_mesh: bool,
    ) -> Result<PreparedFrame, GpuError> {
        // Auto settings the caller has not planned are planned for this one
        // frame (the editor plans with hysteresis and passes the result).
        let resolved;
        let scene = if geometry::auto::has_auto(scene) {
            let plan = geometry::auto::plan_once(scene, target.size, geometry::auto::Textures::of(layers));
            resolved = geometry::auto::resolve(scene, &plan);
            &resolved
        } else {
            scene
        };
        let stale_mesh = match self.sync_mesh(scene, target.aspect(), mesh) {
            Ok(()) => None,
            Err(e) if keep_last_mesh && self.mesh.is_some() => Some(e.to_string()),
            Err(e) => return Err(e),
        };
        let mipmapped = scene.quality.mask_filter.uses_mipmaps();
        let images = (layers.revision(), mipmapped);
        if self.synced != Some(images) {
            self.synced = None;
            self.sync_mask(layers.pattern, mipmapped)?;
            self.sync_paint(layers, mipmapped)?;
            self.synced = Some(images);
        }
        self.sync_normal_maps(scene, mipmapped)?;
        let mut features = match self.specialization {
            Specialization::ByScene => Features::of(scene, layers),
            Specialization::Full => Features::full(scene),
            Specialization::Forced(features) => features,
        };
        if !self.supports_f16() {
            features.precision = Precision::F32;
        }
        let mut shadows = self.sync_shadows(scene, &mut features);
        shadows.offset_scale = self.shadow_offset;
        self.features = Some(features);
        let key = PipelineKey::new(&features, target.format, target.sample_count);
        if !self.pipelines.contains_key(&key) {
            let pipeline =
                create_pipeline(&self.device, &self.pipeline_layout, &self.shader, self.f16_shader.as_ref(), key);
            self.pipelines.insert(key, pipeline);
            self.stats.pipeline_compiles += 1;
        }
        self.sync_bind_group(scene.quality.mask_filter, scene.shape.periodic());
        let uniforms = FrameUniforms::new(scene, target.aspect(), &features, layers.pattern.uniform_value(), &shadows);
        if self.uniforms != Some(uniforms) {
            self.queue.write_buffer(&self.uniform_buffer, 0, bytemuck::bytes_of(&uniforms));
            self.uniforms = Some(uniforms);
            self.stats.uniform_writes += 1;
        }
        Ok(PreparedFrame { features, key, stale_mesh })
    }

    /// Uploads the mesh to draw if it is not the one on the GPU: the given
    /// one (the editor's, which may still be the previous shape's while a
    /// large mesh builds in the background), else the renderer's own
    /// [`MeshCache`] mesh of `scene.shape`. Triangles huge next to the eye's
    /// distance are clipped in f64 first (see `geometry::clip_to_view`);
    /// such a mesh follows the camera.
    fn sync_mesh(&mut self, scene: &Scene, aspect: f64, given: Option<Arc<ShapeMesh>>) -> Result<(), GpuError> {
        let shape = given.as_ref().map_or_else(|| scene.shape.clone(), |g| g.shape.clone());
        // A previous shape's mesh (shown while a new one builds) is drawn unclipped.
        let clip = shape == scene.shape && geometry::needs_view_clip(scene);
        let view = clip.then_some((scene.camera, aspect.to_bits()));
        if self.mesh.as_ref().is_some_and(|m| m.shape == shape && m.view == view) {
            return Ok(());
        }
        if shape.is_parametric() {
            let (n, m) = shape.resolution();
            check_mesh_size(&self.device, (n as usize + 1) * (m as usize + 1), n as usize * m as usize * 6)?;
        }
        let shared = match given {
            Some(mesh) => mesh,
            None => self.meshes.get(&shape)?,
        };
        // An imported model's size is known once it is built.
        check_mesh_size(&self.device, shared.mesh.vertex_count(), shared.mesh.indices.len())?;
        let clipped = view.map(|_| {
            let matrices = SceneMatrices::new(scene, aspect);
            geometry::clip_to_view(&shared.mesh, &matrices.model_view_projection, scene.camera.near())
        });
        let mesh = clipped.as_ref().unwrap_or(&shared.mesh);
        self.shadow_cache.learn_surface(&shape, &shared.mesh);
        mesh_buffers::upload(&self.device, &self.queue, &mut self.mesh, shape, mesh, view.is_none())?;
        if let Some(gpu) = &mut self.mesh {
            gpu.view = view;
        }
        self.stats.mesh_builds += 1;
        Ok(())
    }

    /// Records the prepared frame into `target` (cleared first).
    pub fn encode(&mut self, encoder: &mut wgpu::CommandEncoder, target: &RenderTarget, frame: &PreparedFrame) {
        self.encode_timed(encoder, target, frame, None);
    }

    /// [`Renderer::encode`], writing GPU timestamps at the start and end of
    /// the frame when `timestamps` is given (the device needs
    /// `TIMESTAMP_QUERY`): the start at the first shadow pass where shadow
    /// maps are drawn, else at the scene pass.
    pub fn encode_timed(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        target: &RenderTarget,
        frame: &PreparedFrame,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        // A timed frame starts at its first shadow pass, if it draws any.
        let begin = timestamps.as_ref().and_then(|t| Some((t.query_set, t.beginning_of_pass_write_index?)));
        let drawn = match &self.mesh {
            Some(mesh) => self.shadow_maps.encode(&self.queue, encoder, mesh, begin),
            None => 0,
        };
        self.stats.shadow_layers += drawn;
        self.encode_shadow_cache(encoder);
        let timestamps = timestamps.map(|t| wgpu::RenderPassTimestampWrites {
            beginning_of_pass_write_index: t.beginning_of_pass_write_index.filter(|_| drawn == 0),
            ..t
        });
        let bg = BACKGROUND.as_dvec3();
        let (view, resolve_target) = match &target.msaa_view {
            Some(msaa) => (msaa, Some(&target.color_view)),
            None => (&target.color_view, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("phongmix scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: bg.x,
                        g: bg.y,
                        b: bg.z,
                        a: if self.transparent_background { 0.0 } else { 1.0 },
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.depth_view,
                depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(0.0), store: wgpu::StoreOp::Discard }),
                stencil_ops: None,
            }),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.draw(frame, &mut pass);
    }

    /// Draws the prepared frame into `pass` with exactly the pipeline
    /// [`Renderer::prepare`] chose (nothing if it has not succeeded yet).
    pub fn draw(&mut self, frame: &PreparedFrame, pass: &mut wgpu::RenderPass<'_>) {
        let (Some(mesh), Some((bind_group, ..)), Some(pipeline)) =
            (&self.mesh, &self.bind_group, self.pipelines.get(&frame.key))
        else {
            return;
        };
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        for (slot, buffer) in mesh.streams.iter().enumerate() {
            pass.set_vertex_buffer(slot as u32, buffer.slice(..));
        }
        pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.index_count, 0, 0..1);
        self.stats.frames += 1;
    }

    /// The work counters so far.
    pub fn stats(&self) -> RenderStats {
        self.stats
    }
}
