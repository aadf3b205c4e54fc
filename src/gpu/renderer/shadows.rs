//! The renderer's shadow maps and shadow cache: where each light's layers
//! are this frame, whether they must be drawn again, and whether the frame
//! reads its shadows from the cache.

use eframe::wgpu;

use super::{Renderer, Specialization};
use crate::gpu::pipelines::create_bake_pipeline;
use crate::gpu::shadow_cache::{LightState, MapsState};
use crate::scene::{LightSpace, MAX_LIGHTS, Scene};
use crate::shading::shadows::ShadowLayout;
use crate::shading::{Features, light_bits};

impl Renderer {
    /// The frame's shadow layout (none unless `features` look shadows up),
    /// with the layers made ready: a new texture rebinds the frame's bind
    /// group, and changed views mark the layers to be drawn at `encode`.
    /// Where some shadowed light's maps stay as they are and the surface
    /// holds a shadow cache, the frame reads the cache (`features.shadow_cache`),
    /// baked first if it does not show these maps yet, and looks up only
    /// the lights whose maps are drawn again (`features.shadow_lookups`).
    pub(super) fn sync_shadows(&mut self, scene: &Scene, features: &mut Features) -> ShadowLayout {
        features.shadow_cache = false;
        if !features.shadow {
            return ShadowLayout::none();
        }
        let layout = ShadowLayout::of(scene);
        let model = glam::DMat4::from_scale(scene.model_scale.as_dvec3());
        let view_to_world = scene.camera.view_matrix().inverse();
        let mesh = (self.stats.mesh_builds, model, view_to_world);
        if self.shadow_maps.sync(&self.device, &self.queue, &layout, mesh, self.cache_shadows) {
            self.bind_group = None;
        }
        let mut maps: MapsState = [None; MAX_LIGHTS];
        for ((slot, layers), light) in maps.iter_mut().zip(layout.lights).zip(scene.shining_lights()) {
            *slot = layers.map(|layers| LightState {
                maps: self.shadow_maps.light_maps(layers),
                world_fixed: light.space == LightSpace::World,
            });
        }
        let lookups = (features.shadow_taps, self.shadow_offset);
        // Only a frame specialized by the scene: the full and forced shaders
        // look the maps up, as the features they are given say.
        let enabled = self.cache_shadows && self.mesh.is_some() && self.specialization == Specialization::ByScene;
        let (direct, rebind) = self.shadow_cache.sync(&self.device, scene, &layout, maps, lookups, enabled);
        if rebind {
            self.bind_group = None;
        }
        features.shadow_cache = direct.is_some();
        if let Some(direct) = direct {
            features.shadow_lookups = light_bits(direct);
        }
        ShadowLayout { cache_texel: self.shadow_cache.texel(), ..layout }
    }

    /// Records the shadow cache's bake, if this frame needs one.
    pub(super) fn encode_shadow_cache(&mut self, encoder: &mut wgpu::CommandEncoder) {
        let (Some(mesh), Some(group)) = (&self.mesh, &self.bake_group) else { return };
        let (device, layout, shader) = (&self.device, &self.pipeline_layout, &self.shader);
        let baked =
            self.shadow_cache.encode(encoder, mesh, group, |key| create_bake_pipeline(device, layout, shader, key));
        self.stats.shadow_cache_layers += baked;
    }
}
