//! The older preset layouts and how each becomes the current [`PresetFile`]:
//! format 1 (no `model_scale`, `quality`, light `space`) and formats 2 to 7
//! (one `scene.light` where format 8 has the `lights` list).

use serde::Deserialize;

use super::format::{FORMAT_VERSION, PresetFile};
use crate::scene::{Camera, Light, Material, Quality, Scene, ShadingMode, Shape, ShapeMemory, TextureTransform};

/// The first format with a list of lights (earlier ones hold one light).
pub(super) const ONE_LIGHT_UNTIL: u32 = 8;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightV1 {
    position: glam::Vec3,
    color: glam::Vec3,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneV1 {
    shape: Shape,
    materials: [Material; 2],
    light: LightV1,
    ambient_light: glam::Vec3,
    texture_transform: TextureTransform,
    camera: Camera,
    shading: ShadingMode,
}

/// A format 1 preset.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PresetFileV1 {
    #[allow(dead_code)]
    version: u32,
    mask: String,
    scene: SceneV1,
}

impl From<PresetFileV1> for PresetFile {
    fn from(old: PresetFileV1) -> Self {
        let s = old.scene;
        let light = Light { position: s.light.position, color: s.light.color, ..Light::default() };
        let scene = Scene {
            shape: s.shape,
            materials: s.materials,
            lights: vec![light],
            ambient_light: s.ambient_light,
            texture_transform: s.texture_transform,
            camera: s.camera,
            shading: s.shading,
            ..Scene::default()
        };
        Self {
            version: FORMAT_VERSION,
            description: String::new(),
            mask: old.mask,
            paint: None,
            model: None,
            normal_maps: Default::default(),
            scene,
        }
    }
}

/// The scene of formats 2 to 7: one light, where format 8 has a list.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneV7 {
    shape: Shape,
    #[serde(default)]
    shape_memory: ShapeMemory,
    materials: [Material; 2],
    light: Light,
    ambient_light: glam::Vec3,
    texture_transform: TextureTransform,
    model_scale: glam::Vec3,
    camera: Camera,
    shading: ShadingMode,
    quality: Quality,
}

/// A preset of formats 2 to 7.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PresetFileV7 {
    #[allow(dead_code)]
    version: u32,
    #[serde(default)]
    description: String,
    mask: String,
    #[serde(default)]
    paint: Option<String>,
    #[serde(default)]
    model: Option<String>,
    scene: SceneV7,
}

impl From<PresetFileV7> for PresetFile {
    fn from(old: PresetFileV7) -> Self {
        let s = old.scene;
        let scene = Scene {
            shape: s.shape,
            shape_memory: s.shape_memory,
            materials: s.materials,
            // The old light reads as a point light of intensity 1 (the defaults of `Light`).
            lights: vec![s.light],
            ambient_light: s.ambient_light,
            texture_transform: s.texture_transform,
            model_scale: s.model_scale,
            camera: s.camera,
            shading: s.shading,
            quality: s.quality,
            description: String::new(),
        };
        Self {
            version: FORMAT_VERSION,
            description: old.description,
            mask: old.mask,
            paint: old.paint,
            model: old.model,
            normal_maps: Default::default(),
            scene,
        }
    }
}

/// The path a field of the current layout has in a file of formats 1 to 7,
/// where it differs: `scene.lights[0].…` was `scene.light.…`.
pub(super) fn older_path(field: &str) -> Option<String> {
    field.strip_prefix("scene.lights[0].").map(|rest| format!("scene.light.{rest}"))
}

/// The current layout's scene path of a path of formats 1 to 7, where it
/// differs: `light.…` is `lights[0].…`.
pub(super) fn current_path(scene_path: &str) -> Option<String> {
    scene_path.strip_prefix("light.").map(|rest| format!("lights[0].{rest}"))
}
