//! The shadow cache (`shading::shadow_cache`): each light's visibility baked
//! from its shadow maps into an RGBA8 texture over the surface's own uv,
//! four lights a layer, and read by the frame with one filtered fetch per
//! layer, and kept while the maps and the lights' layout stay the same: a
//! camera orbiting lights fixed in the world never looks a map up per
//! pixel. Each light is decided on its own: it is read from the cache on
//! a frame that does not redraw its maps, or that redraws them right after
//! a still one while it is fixed in the world (opening a scene, one light
//! edit: the orbit that follows needs no bake). A light whose maps are
//! drawn again frame after frame (one dragged, one moving with the camera)
//! is looked up in them directly, per pixel, beside the others' cached
//! visibility; the cache is baked again only when a light read from it
//! shows other maps than it holds.

use std::collections::HashMap;

use eframe::wgpu;

use super::mask_texture;
use super::mesh_buffers::GpuMesh;
use super::shadow_maps::{Layers, LightMaps, layered_texture};
use crate::geometry;
use crate::mask::Addressing;
use crate::mesh::Mesh;
use crate::scene::Shape;
use crate::scene::{MAX_LIGHTS, MaskFilter, Scene};
use crate::shading::light_bits;
use crate::shading::shadow_cache::{cache_size, holds_cache, needs_gutter};
use crate::shading::shadows::ShadowLayout;

/// Texel format of a cache layer (visibility needs no more than 8 bits).
pub(super) const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Lights a layer holds (one per channel).
const LIGHTS_PER_LAYER: u32 = 4;
/// Instances a layer's bake draws where the surface needs a gutter: the
/// surface shifted a texel each way (eight), then in place, over them
/// (`vs_shadow_bake`).
const GUTTER_INSTANCES: u32 = 9;

/// A shadowed light's maps this frame, as the cache sees them.
#[derive(Clone, Copy, Debug)]
pub(super) struct LightState {
    /// Which maps it has and whether they are drawn again this frame.
    pub maps: LightMaps,
    /// Fixed in the world: the camera moving leaves its maps as they are.
    pub world_fixed: bool,
}

/// The frame's shining lights in scene order: each shadowed one's maps
/// (None for a light without them).
pub(super) type MapsState = [Option<LightState>; MAX_LIGHTS];

/// Per shining light, true where the frame looks its shadows up in the
/// maps rather than reading them from the cache.
pub(super) type DirectLights = [bool; MAX_LIGHTS];

/// What a bake shows: for each light, its layers and the maps they were
/// looked up in; how they are filtered and offset; the cache's extent.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Baked {
    /// Each shining light's layers and the revision of its maps baked.
    pub lights: [Option<((u32, u32), u64)>; MAX_LIGHTS],
    /// Shining lights (the channels written).
    pub light_count: u32,
    /// Lookups per light.
    pub taps: u32,
    /// The normal offset's factor, as bits.
    pub offset: u32,
    /// Width, height and layers of the cache.
    pub size: (u32, u32, u32),
    /// A gutter drawn around the surface's texture-space islands.
    pub gutter: bool,
}

/// The cache's texture, bake pipelines and what it holds.
pub(super) struct ShadowCache {
    texture: wgpu::Texture,
    array_view: wgpu::TextureView,
    layer_views: Vec<wgpu::TextureView>,
    size: (u32, u32, u32),
    /// A 1 × 1 layer bound where the cache itself cannot be (while baking).
    stand_in: wgpu::TextureView,
    samplers: HashMap<Addressing, wgpu::Sampler>,
    /// Bake pipelines by (lights, lookups per light, lights with maps as bits).
    pipelines: HashMap<(u32, u32, u32), wgpu::RenderPipeline>,
    /// The surface lengths of the last shape asked about.
    lengths: geometry::SurfaceLengths,
    baked: Option<Baked>,
    /// The bake to record at the next encode.
    pending: Option<Baked>,
    /// Per shining light, whether the last frame redrew its maps.
    last_redrawn: [bool; MAX_LIGHTS],
    /// The shape last drawn and whether it holds a cache (`holds_cache`,
    /// found once per shape).
    surface: Option<(Shape, bool)>,
}

fn layers_texture(device: &wgpu::Device, size: (u32, u32, u32)) -> Layers {
    layered_texture(device, "phongmix shadow cache", FORMAT, size)
}

impl Baked {
    /// Whether this bake serves a frame wanting `wanted`: the same
    /// filtering, offset, extent and gutter, and the same maps for every light the
    /// frame reads from it (a light looked up in its maps may differ).
    fn shows(&self, wanted: &Baked, direct: &DirectLights) -> bool {
        let same_light = |((was, is), direct): ((&Option<_>, &Option<_>), &bool)| *direct || was == is;
        (self.light_count, self.taps, self.offset, self.size, self.gutter)
            == (wanted.light_count, wanted.taps, wanted.offset, wanted.size, wanted.gutter)
            && self.lights.iter().zip(&wanted.lights).zip(direct).all(same_light)
    }
}

impl ShadowCache {
    /// An empty cache (a 1 × 1 layer that no frame reads).
    pub fn new(device: &wgpu::Device) -> Self {
        let (texture, array_view, layer_views) = layers_texture(device, (1, 1, 1));
        let (_, stand_in, _) = layers_texture(device, (1, 1, 1));
        Self {
            texture,
            array_view,
            layer_views,
            size: (1, 1, 1),
            stand_in,
            samplers: HashMap::new(),
            pipelines: HashMap::new(),
            lengths: Default::default(),
            baked: None,
            pending: None,
            last_redrawn: [false; MAX_LIGHTS],
            surface: None,
        }
    }

    /// Which lights of this frame of `scene` are looked up in their maps
    /// where the frame reads the cache (None: it does not), and makes the
    /// cache ready: a new texture if its extent changed (the second value:
    /// rebind it), a bake marked for `encode` if a light read from it shows
    /// other maps than it holds. The frame does not read it where caching
    /// is off, the surface holds no cache, or every shadowed light is
    /// looked up (its maps redrawn this frame as they were the last, or
    /// after a still one while it moves with the camera).
    pub fn sync(
        &mut self,
        device: &wgpu::Device,
        scene: &Scene,
        layout: &ShadowLayout,
        maps: MapsState,
        taps_offset: (u32, f32),
        enabled: bool,
    ) -> (Option<DirectLights>, bool) {
        self.pending = None;
        let direct = self.direct_lights(&maps);
        let cached = maps.iter().zip(&direct).filter(|(m, d)| m.is_some() && !**d).count();
        let holds = self.surface.as_ref().is_some_and(|(shape, holds)| *shape == scene.shape && *holds);
        if !enabled || cached == 0 || layout.views.is_empty() || !holds {
            return (None, false);
        }
        let light_count = scene.shining_lights().count() as u32;
        let size = self.size_for(device, scene, layout.resolution, light_count);
        let mut rebind = false;
        if self.size != size {
            (self.texture, self.array_view, self.layer_views) = layers_texture(device, size);
            self.size = size;
            self.baked = None;
            rebind = true;
        }
        let mut lights = [None; MAX_LIGHTS];
        for ((slot, layers), light) in lights.iter_mut().zip(layout.lights).zip(&maps) {
            *slot = layers.zip(light.map(|l| l.maps.revision));
        }
        let (taps, offset, gutter) = (taps_offset.0, taps_offset.1.to_bits(), needs_gutter(&scene.shape));
        let wanted = Baked { lights, light_count, taps, offset, size, gutter };
        if !self.baked.as_ref().is_some_and(|baked| baked.shows(&wanted, &direct)) {
            self.pending = Some(wanted);
        }
        (Some(direct), rebind)
    }

    /// Per light, whether this frame looks it up in its maps: they are drawn
    /// again, and not just after a still frame for a light fixed in the world.
    fn direct_lights(&mut self, maps: &MapsState) -> DirectLights {
        let mut direct = [false; MAX_LIGHTS];
        for ((direct, last), light) in direct.iter_mut().zip(&mut self.last_redrawn).zip(maps) {
            let redrawn = light.is_some_and(|l| l.maps.redrawn);
            let after_still = !std::mem::replace(last, redrawn);
            *direct = light.is_some_and(|l| redrawn && !(after_still && l.world_fixed));
        }
        direct
    }

    /// The cache's (width, height, layers) for `scene` whose maps are
    /// `resolution` texels wide, lit by `light_count` shining lights.
    fn size_for(&mut self, device: &wgpu::Device, scene: &Scene, resolution: u32, light_count: u32) -> (u32, u32, u32) {
        let lengths = self.lengths.of(&scene.shape);
        let scale = f64::from(scene.model_scale.max_element());
        let (w, h) = cache_size(lengths, scale, f64::from(scene.bounding_radius()), resolution);
        let side = device.limits().max_texture_dimension_2d;
        (w.min(side), h.min(side), light_count.div_ceil(LIGHTS_PER_LAYER).max(1))
    }

    /// Records the bake [`ShadowCache::sync`] marked, if any, drawing `mesh`
    /// with `group` (the frame's bindings with the stand-in for the cache);
    /// returns the layers baked. `pipeline` builds the bake pipeline for
    /// (lights, lookups per light, lights with maps) the first time it is needed.
    pub fn encode(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        mesh: &GpuMesh,
        group: &wgpu::BindGroup,
        pipeline: impl FnOnce((u32, u32, u32)) -> wgpu::RenderPipeline,
    ) -> u64 {
        let Some(wanted) = self.pending.take() else { return 0 };
        let key = (wanted.light_count, wanted.taps, light_bits(wanted.lights.map(|l| l.is_some())));
        let pipeline = self.pipelines.entry(key).or_insert_with(|| pipeline(key));
        for (layer, view) in self.layer_views.iter().enumerate() {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("phongmix shadow cache"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, group, &[]);
            for (slot, buffer) in mesh.streams.iter().enumerate() {
                pass.set_vertex_buffer(slot as u32, buffer.slice(..));
            }
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            // Instance k of layer l is l × 9 + k; the last of each is in place.
            let end = (layer as u32 + 1) * GUTTER_INSTANCES;
            let count = if wanted.gutter { GUTTER_INSTANCES } else { 1 };
            pass.draw_indexed(0..mesh.index_count, 0, end - count..end);
        }
        let baked = self.layer_views.len() as u64;
        self.baked = Some(wanted);
        baked
    }

    /// Learns whether `shape`, drawn as `mesh`, holds a cache (once per
    /// shape: a model's texture coordinates are checked).
    pub fn learn_surface(&mut self, shape: &Shape, mesh: &Mesh) {
        if self.surface.as_ref().is_none_or(|(known, _)| known != shape) {
            self.surface = Some((shape.clone(), holds_cache(shape, mesh)));
        }
    }

    /// A cache texel's size in uv, (1 / width, 1 / height): the bake's gutter step.
    pub fn texel(&self) -> (f32, f32) {
        (1.0 / self.size.0 as f32, 1.0 / self.size.1 as f32)
    }

    /// The cache's layers, for the frame's bind group.
    pub fn array_view(&self) -> &wgpu::TextureView {
        &self.array_view
    }

    /// A layer to bind in the cache's place while it is the bake's target.
    pub fn stand_in(&self) -> &wgpu::TextureView {
        &self.stand_in
    }

    /// The bilinear sampler that reads the cache, addressed like the paint layer.
    pub fn sampler(&mut self, device: &wgpu::Device, addressing: Addressing) -> wgpu::Sampler {
        self.samplers
            .entry(addressing)
            .or_insert_with(|| mask_texture::sampler(device, MaskFilter::Bilinear, addressing))
            .clone()
    }
}
