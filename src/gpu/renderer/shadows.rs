//! The renderer's shadow maps: where each light's layers are this frame,
//! and whether they must be drawn again.

use super::Renderer;
use crate::scene::Scene;
use crate::shading::Features;
use crate::shading::shadows::ShadowLayout;

impl Renderer {
    /// The frame's shadow layout (none unless `features` look shadows up),
    /// with the layers made ready: a new texture rebinds the frame's bind
    /// group, and changed views mark the layers to be drawn at `encode`.
    pub(super) fn sync_shadows(&mut self, scene: &Scene, features: &Features) -> ShadowLayout {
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
        layout
    }
}
