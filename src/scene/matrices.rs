//! The seed's uniforms derived from a `Scene`, in f64: shared by the GPU path
//! (cast to f32) and the CPU reference, so both see the same transforms.

use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};

use super::{Light, LightKind, LightSpace, MAX_LIGHTS, Scene, TextureTransform};

/// All matrices and view-space light data the shaders need for one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneMatrices {
    /// `ModelViewMatrix`.
    pub model_view: DMat4,
    /// `NormalMatrix`: the inverse transpose of the model-view 3×3 (see [`normal_matrix`]).
    pub normal: DMat3,
    /// Projection (reversed-Z, infinite far).
    pub projection: DMat4,
    /// `ModelViewProjection`.
    pub model_view_projection: DMat4,
    /// `TextureMatrix` as a 2D affine map (third column is the translation).
    pub texture: DMat3,
    /// Each shining light in view coordinates, in scene order: a point
    /// light's position with w = 1, a directional light's direction toward
    /// it (not normalized) with w = 0. Only the first `light_count` are set.
    pub lights_view: [DVec4; MAX_LIGHTS],
    /// How many lights shine.
    pub light_count: usize,
}

impl SceneMatrices {
    /// The matrices of `scene` for a viewport of the given aspect ratio (width / height).
    pub fn new(scene: &Scene, aspect: f64) -> Self {
        let model = DMat4::from_scale(scene.model_scale.as_dvec3());
        let view = scene.camera.view_matrix();
        let model_view = view * model;
        let projection = scene.camera.projection(aspect);
        let mut lights_view = [DVec4::ZERO; MAX_LIGHTS];
        let mut light_count = 0;
        for (slot, light) in lights_view.iter_mut().zip(scene.shining_lights()) {
            *slot = light_in_view(light, &view);
            light_count += 1;
        }
        Self {
            model_view,
            normal: normal_matrix(DMat3::from_mat4(model_view)),
            projection,
            model_view_projection: projection * model_view,
            texture: texture_matrix(&scene.texture_transform),
            lights_view,
            light_count,
        }
    }

    /// The shining lights in view coordinates (see `lights_view`).
    pub fn lights(&self) -> &[DVec4] {
        &self.lights_view[..self.light_count]
    }

    /// Applies the texture matrix to a surface texcoord.
    pub fn texcoord(&self, uv: DVec2) -> DVec2 {
        self.texture.transform_point2(uv)
    }

    /// Transforms a model-space point to clip space.
    pub fn clip(&self, position: DVec3) -> DVec4 {
        self.model_view_projection * position.extend(1.0)
    }
}

/// A light in view coordinates: a point (w = 1) or a direction (w = 0).
fn light_in_view(light: &Light, view: &DMat4) -> DVec4 {
    let p = light.position.as_dvec3();
    match (light.kind, light.space) {
        (LightKind::Point, LightSpace::View) => p.extend(1.0),
        (LightKind::Point, LightSpace::World) => view.transform_point3(p).extend(1.0),
        (LightKind::Directional, LightSpace::View) => p.extend(0.0),
        (LightKind::Directional, LightSpace::World) => view.transform_vector3(p).extend(0.0),
    }
}

/// The normal matrix of a linear map `m`: its cofactor matrix, signed so it
/// equals `det(m) · (m⁻¹)ᵀ / |det(m)|` wherever `m` is invertible.
///
/// Normals are normalized after this transform, so the positive factor
/// `|det m|` does not matter, and unlike the inverse the cofactor matrix stays
/// finite for a degenerate (zero-scale) model: a surface flattened onto a plane
/// gets that plane's normal.
pub fn normal_matrix(m: DMat3) -> DMat3 {
    let cofactor = DMat3::from_cols(m.y_axis.cross(m.z_axis), m.z_axis.cross(m.x_axis), m.x_axis.cross(m.y_axis));
    if m.determinant() < 0.0 { -cofactor } else { cofactor }
}

/// The seed's `TextureMatrix`: uv ↦ offset + R(rotation) · (scale ⊙ uv).
///
/// The mask repeats with period 1, so the translation is reduced modulo 1 in
/// f64 before the matrix reaches f32: a huge offset keeps full precision.
/// (The scale·uv product itself is rounded in f32 on the GPU: an error of
/// about |scale|·2⁻²⁴ tiles, 0.6 % of a tile at a tiling of 10⁵.)
pub fn texture_matrix(t: &TextureTransform) -> DMat3 {
    let mut m = DMat3::from_translation(t.offset.as_dvec2())
        * DMat3::from_angle(f64::from(t.rotation_deg).to_radians())
        * DMat3::from_scale(t.scale.as_dvec2());
    m.z_axis.x = m.z_axis.x.rem_euclid(1.0);
    m.z_axis.y = m.z_axis.y.rem_euclid(1.0);
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_matrix_is_inverse_transpose_up_to_scale() {
        let m = DMat3::from_cols(DVec3::new(2.0, 0.3, 0.0), DVec3::new(-0.1, 0.5, 0.2), DVec3::new(0.0, 0.4, 3.0));
        let expected = m.inverse().transpose() * m.determinant();
        let got = normal_matrix(m);
        assert!((got - expected).abs().to_cols_array().iter().all(|e| *e < 1e-12));
    }

    #[test]
    fn normal_matrix_of_a_flattened_model_is_finite() {
        let n = normal_matrix(DMat3::from_diagonal(DVec3::new(1.0, 1.0, 0.0)));
        assert_eq!(n * DVec3::new(0.3, 0.4, 0.5), DVec3::new(0.0, 0.0, 0.5));
    }

    #[test]
    fn huge_offsets_are_reduced_to_one_period() {
        let t = TextureTransform { offset: glam::Vec2::new(1.0e6 + 0.25, -3.5), ..TextureTransform::default() };
        let m = texture_matrix(&t);
        assert_eq!((m.z_axis.x, m.z_axis.y), (0.25, 0.5));
        let f32_offset = m.as_mat3().z_axis.truncate();
        assert_eq!(f32_offset, glam::Vec2::new(0.25, 0.5), "exact in f32 too");
    }

    #[test]
    fn seed_texture_matrix_scales_38_by_2() {
        let m = texture_matrix(&TextureTransform::default());
        assert_eq!(m.transform_point2(DVec2::new(0.5, 0.5)), DVec2::new(19.0, 1.0));
    }
}
