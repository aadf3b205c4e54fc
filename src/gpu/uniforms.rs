//! The uniform block of `shaders/phong.wgsl`, filled from a `Scene`.

use bytemuck::{Pod, Zeroable};
use glam::{DMat3, DMat4, Vec3};

use crate::scene::{MAX_LIGHTS, Material, Scene, SceneMatrices, ShadingMode};
use crate::shading::shadows::ShadowLayout;
use crate::shading::{BlendedMaterial, Features, blend};

/// One material as the WGSL `Material` struct (`specular.w` = shininess;
/// `ambient.w` and `diffuse.w` its normal map's strength and green sign).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MaterialUniform {
    ambient: [f32; 4],
    diffuse: [f32; 4],
    specular: [f32; 4],
}

/// One light as the WGSL `LightUniform` struct.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct LightUniform {
    /// View space: a position with w = 1, or a direction toward the light with w = 0.
    position: [f32; 4],
    /// rgb = colour × intensity.
    radiance: [f32; 4],
    /// First shadow layer (−1: none), layer count, a texel's world size, perspective (1) or not.
    shadow: [f32; 4],
}

/// The WGSL `Frame` uniform block: matrices, both materials and the lights.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct FrameUniforms {
    model_view_projection: [[f32; 4]; 4],
    model_view: [[f32; 4]; 4],
    normal_matrix: [[f32; 4]; 3],
    texture_matrix: [[f32; 4]; 3],
    ambient_light: [f32; 4],
    materials: [MaterialUniform; 2],
    lights: [LightUniform; MAX_LIGHTS],
    /// x: a shadow layer's texels per side, y: the normal offset's factor (the
    /// filter is the pipeline's `SHADOW_TAPS`), zw: a shadow cache texel's
    /// size in uv (the bake's gutter step).
    shadow_params: [f32; 4],
    /// The camera's view → world rotation (the shader picks a light's cube face with it).
    view_to_world: [[f32; 4]; 3],
}

fn vec4(v: Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

fn mat4(m: DMat4) -> [[f32; 4]; 4] {
    m.as_mat4().to_cols_array_2d()
}

/// A mat3x3f in a uniform block: each column padded to 16 bytes.
fn mat3(m: DMat3) -> [[f32; 4]; 3] {
    let m = m.as_mat3();
    [vec4(m.x_axis, 0.0), vec4(m.y_axis, 0.0), vec4(m.z_axis, 0.0)]
}

impl From<&Material> for MaterialUniform {
    fn from(m: &Material) -> Self {
        Self { ambient: vec4(m.ambient, 0.0), diffuse: vec4(m.diffuse, 0.0), specular: vec4(m.specular, m.shininess) }
            .with_normal_map(m)
    }
}

impl MaterialUniform {
    /// This uniform with `m`'s normal-map settings (the shader reads each
    /// material's own, also where material 0 is the premixed one).
    fn with_normal_map(mut self, m: &Material) -> Self {
        self.ambient[3] = m.normal_map.strength;
        self.diffuse[3] = m.normal_map.green.sign() as f32;
        self
    }
}

/// A material blended on the CPU (the same `blend` the f64 reference uses).
impl From<&BlendedMaterial> for MaterialUniform {
    fn from(m: &BlendedMaterial) -> Self {
        Self {
            ambient: vec4(m.ambient.as_vec3(), 0.0),
            diffuse: vec4(m.diffuse.as_vec3(), 0.0),
            specular: vec4(m.specular.as_vec3(), m.shininess as f32),
        }
    }
}

/// The shining lights in scene order (the shaders read the first
/// `LIGHT_COUNT`), each with where its shadow layers are in `shadows`.
fn lights(scene: &Scene, m: &SceneMatrices, shadows: &ShadowLayout) -> [LightUniform; MAX_LIGHTS] {
    let mut out = [LightUniform::zeroed(); MAX_LIGHTS];
    let lights = out.iter_mut().zip(m.lights()).zip(scene.shining_lights()).zip(shadows.lights);
    for (((slot, view), light), layers) in lights {
        let shadow = match layers {
            Some((first, count)) => {
                let v = shadows.views[first as usize];
                [first as f32, count as f32, v.texel as f32, f32::from(u8::from(v.perspective))]
            }
            None => [-1.0, 0.0, 0.0, 0.0],
        };
        *slot = LightUniform { position: view.as_vec4().to_array(), radiance: vec4(light.radiance(), 0.0), shadow };
    }
    out
}

impl FrameUniforms {
    /// The uniforms of `scene` for a target of aspect ratio `aspect`, as the
    /// shader specialized to `features` reads them: where the mask is constant
    /// (`constant_beta`) its β rides in `ambient_light.w`, and where no mixing
    /// runs, material 0 is the premixed material; `shadows` places each
    /// light's shadow layers.
    pub fn new(
        scene: &Scene,
        aspect: f64,
        features: &Features,
        constant_beta: Option<f32>,
        shadows: &ShadowLayout,
    ) -> Self {
        let m = SceneMatrices::new(scene, aspect);
        let beta = constant_beta.unwrap_or(0.0).clamp(0.0, 1.0);
        let [m0, m1] = &scene.materials;
        let premixed = features.shading == ShadingMode::TwoMaterialPhong && !features.mix;
        let first = if premixed {
            MaterialUniform::from(&blend(&scene.materials, f64::from(beta))).with_normal_map(m0)
        } else {
            m0.into()
        };
        Self {
            model_view_projection: mat4(m.model_view_projection),
            model_view: mat4(m.model_view),
            normal_matrix: mat3(m.normal),
            texture_matrix: mat3(m.texture),
            ambient_light: vec4(scene.ambient_light, beta),
            materials: [first, m1.into()],
            lights: lights(scene, &m, shadows),
            shadow_params: [
                shadows.resolution as f32,
                shadows.offset_scale,
                shadows.cache_texel.0,
                shadows.cache_texel.1,
            ],
            view_to_world: mat3(DMat3::from_mat4(scene.camera.view_matrix()).transpose()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_size_matches_the_wgsl_layout() {
        // 2 mat4 + 2 mat3 (48 bytes each) + 1 vec4 + 2 × 3 vec4 + 8 × 3 vec4 + 1 vec4 + 1 mat3.
        assert_eq!(std::mem::size_of::<FrameUniforms>(), 128 + 96 + 16 + 96 + 384 + 16 + 48);
    }
}
