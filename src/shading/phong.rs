//! The seed's appendix A (vertex) and B (fragment) shaders in f64.
//!
//! `shaders/phong.wgsl` follows these functions line by line, with the same
//! guards, so the GPU and the reference differ only by precision and by
//! interpolation across triangles.

use glam::DVec3;

use crate::geometry::{SurfacePoint, any_perpendicular};
use crate::scene::{MAX_LIGHTS, Material, Scene, SceneMatrices, ShadingMode};

/// Squared length below which a vector counts as zero and is not normalized.
/// Also used by the WGSL (`NORMALIZE_EPS_SQ`), so both take the same fallbacks.
pub const NORMALIZE_EPS_SQ: f64 = 1e-24;

/// `normalize(v)`, or `fallback` when `v` is (numerically) zero.
pub fn safe_normalize(v: DVec3, fallback: DVec3) -> DVec3 {
    let len_sq = v.length_squared();
    if len_sq > NORMALIZE_EPS_SQ && len_sq.is_finite() { v / len_sq.sqrt() } else { fallback }
}

/// The seed's `pow(max(R·V, 0), n)` with `pow(0, 0)` defined.
///
/// For n = 0 the term is 1 everywhere: the limit of xⁿ as n → 0 for every
/// x > 0, extended to x = 0 so shininess 0 gives a constant (not a NaN) specular.
pub fn specular_term(r_dot_v: f64, shininess: f64) -> f64 {
    if shininess <= 0.0 {
        1.0
    } else if r_dot_v <= 0.0 {
        0.0
    } else {
        r_dot_v.powf(shininess)
    }
}

/// The light and view directions in tangent space (the seed's `lightDir`,
/// `viewDir`), one light direction per shining light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentSpaceDirs {
    /// Each shining light's direction projected on (T, B, N); the first
    /// [`Lights::count`] are set, in scene order.
    pub lights: [DVec3; MAX_LIGHTS],
    /// View direction projected on (T, B, N).
    pub view: DVec3,
    /// How much of each light reaches the point: 1 lit, 0 in shadow (see
    /// `shadows::ShadowRays`); 1 unless a shadow was cast.
    pub shadow: [f64; MAX_LIGHTS],
    /// The shading normal in (T, B, N): +Z, the seed's, unless a normal map
    /// bends it (`normal_map::surface_normal`, set per fragment).
    pub normal: DVec3,
}

impl TangentSpaceDirs {
    /// One light's direction and the view direction (the seed's one light).
    pub fn one(light: DVec3, view: DVec3) -> Self {
        let mut lights = [DVec3::ZERO; MAX_LIGHTS];
        lights[0] = light;
        Self { lights, view, shadow: [1.0; MAX_LIGHTS], normal: DVec3::Z }
    }
}

/// Appendix A for one surface point: the TBN frame in view space and the
/// projected direction of each shining light and of the eye. A point light
/// shines from its position, a directional one from its direction; where
/// either is zero (a light on the surface, a zero direction) the light
/// comes along the normal.
pub fn vertex_stage(m: &SceneMatrices, point: &SurfacePoint) -> TangentSpaceDirs {
    let p = m.model_view.transform_point3(point.position);
    let n = safe_normalize(m.normal * point.normal, DVec3::Z);
    let t = safe_normalize(m.model_view.transform_vector3(point.tangent), any_perpendicular(n));
    let b = safe_normalize(n.cross(t), any_perpendicular(n));
    let t = b.cross(n);
    let project = |d: DVec3| DVec3::new(d.dot(t), d.dot(b), d.dot(n));
    let mut lights = [DVec3::ZERO; MAX_LIGHTS];
    for (dir, light) in lights.iter_mut().zip(m.lights()) {
        let toward = if light.w > 0.0 { light.truncate() - p } else { light.truncate() };
        *dir = project(safe_normalize(toward, n));
    }
    TangentSpaceDirs { lights, view: project(safe_normalize(-p, n)), shadow: [1.0; MAX_LIGHTS], normal: DVec3::Z }
}

/// One material after blending by β, in f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlendedMaterial {
    /// Ambient reflectance.
    pub ambient: DVec3,
    /// Diffuse reflectance.
    pub diffuse: DVec3,
    /// Specular reflectance.
    pub specular: DVec3,
    /// Phong exponent.
    pub shininess: f64,
}

impl From<&Material> for BlendedMaterial {
    fn from(m: &Material) -> Self {
        Self {
            ambient: m.ambient.as_dvec3(),
            diffuse: m.diffuse.as_dvec3(),
            specular: m.specular.as_dvec3(),
            shininess: f64::from(m.shininess),
        }
    }
}

/// `mix(P0, P1, β)` of all four properties, β clamped to [0, 1].
pub fn blend(materials: &[Material; 2], beta: f64) -> BlendedMaterial {
    let beta = beta.clamp(0.0, 1.0);
    let (a, b) = (BlendedMaterial::from(&materials[0]), BlendedMaterial::from(&materials[1]));
    BlendedMaterial {
        ambient: a.ambient.lerp(b.ambient, beta),
        diffuse: a.diffuse.lerp(b.diffuse, beta),
        specular: a.specular.lerp(b.specular, beta),
        shininess: a.shininess + (b.shininess - a.shininess) * beta,
    }
}

/// The scene's light colours in f64: the ambient light and what each
/// shining light brings (colour × intensity), in scene order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lights {
    /// `ambientLight`.
    pub ambient: DVec3,
    /// Each shining light's radiance (`light0Color` for the seed's light);
    /// the first `count` are set.
    pub radiance: [DVec3; MAX_LIGHTS],
    /// How many lights shine.
    pub count: usize,
}

impl Lights {
    /// The lights of a scene.
    pub fn of(scene: &Scene) -> Self {
        let mut radiance = [DVec3::ZERO; MAX_LIGHTS];
        let mut count = 0;
        for (slot, light) in radiance.iter_mut().zip(scene.shining_lights()) {
            *slot = light.radiance().as_dvec3();
            count += 1;
        }
        Self { ambient: scene.ambient_light.as_dvec3(), radiance, count }
    }

    /// The ambient light and one light of radiance `color` (the seed's lights).
    pub fn one(ambient: DVec3, color: DVec3) -> Self {
        let mut radiance = [DVec3::ZERO; MAX_LIGHTS];
        radiance[0] = color;
        Self { ambient, radiance, count: 1 }
    }

    /// The shining lights' radiances.
    pub fn shining(&self) -> &[DVec3] {
        &self.radiance[..self.count]
    }
}

/// Appendix B, summed over the shining lights:
/// `I = a·ambientLight + Σ (d·light·max(N·L, 0) + s·light·pow(max(R·V, 0), n))`,
/// with `R = 2(N·L)N − L` the reflection about the shading normal N
/// (`dirs.normal`; the seed's `(−Lx, −Ly, Lz)` for N = +Z, bit for bit),
/// each light's specular term only where that light is in front of
/// the surface and of N (`Lz > 0`, `N·L > 0`), and each light's terms times how much of it
/// reaches the point (`dirs.shadow`). The seed's formula adds it wherever R·V > 0, which lets a
/// highlight show on a surface lit from behind; phongmix does not.
pub fn phong(m: &BlendedMaterial, lights: &Lights, dirs: &TangentSpaceDirs) -> DVec3 {
    let terms = phong_terms(m, lights, dirs);
    let lit: DVec3 = terms.diffuse.iter().zip(&terms.specular).take(lights.count).map(|(d, s)| *d + *s).sum();
    terms.ambient + lit
}

/// The terms [`phong`] sums: the ambient term, and each shining light's
/// diffuse and specular terms (already times its shadow).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhongTerms {
    /// `a·ambientLight`.
    pub ambient: DVec3,
    /// Each light's `d·light·max(N·L, 0)` (the first `Lights::count`).
    pub diffuse: [DVec3; MAX_LIGHTS],
    /// Each light's `s·light·spec(R·V, n)` where `Lz > 0`.
    pub specular: [DVec3; MAX_LIGHTS],
}

/// Appendix B's terms one by one (see [`phong`]).
pub fn phong_terms(m: &BlendedMaterial, lights: &Lights, dirs: &TangentSpaceDirs) -> PhongTerms {
    let v = safe_normalize(dirs.view, DVec3::Z);
    let n = dirs.normal;
    let mut terms = PhongTerms {
        ambient: m.ambient * lights.ambient,
        diffuse: [DVec3::ZERO; MAX_LIGHTS],
        specular: [DVec3::ZERO; MAX_LIGHTS],
    };
    for (k, (dir, radiance)) in dirs.lights.iter().zip(lights.shining()).enumerate() {
        let l = safe_normalize(*dir, DVec3::Z);
        let n_dot_l = n.dot(l);
        let r = 2.0 * n_dot_l * n - l;
        let specular = if l.z > 0.0 && n_dot_l > 0.0 { specular_term(v.dot(r), m.shininess) } else { 0.0 };
        terms.diffuse[k] = m.diffuse * *radiance * n_dot_l.max(0.0) * dirs.shadow[k];
        terms.specular[k] = m.specular * *radiance * specular * dirs.shadow[k];
    }
    terms
}

/// The color of one fragment in the given shading mode, evaluated exactly.
///
/// `Modulated` is the seed's section 2 test: material 0's Phong lighting times
/// the texel (here evaluated per fragment; the GPU evaluates it per vertex).
pub fn fragment_color(scene: &Scene, lights: &Lights, dirs: &TangentSpaceDirs, beta: f64) -> DVec3 {
    match scene.shading {
        ShadingMode::TwoMaterialPhong => phong(&blend(&scene.materials, beta), lights, dirs),
        ShadingMode::Modulated => phong(&(&scene.materials[0]).into(), lights, dirs) * beta.clamp(0.0, 1.0),
        ShadingMode::BlendMask => DVec3::splat(beta.clamp(0.0, 1.0)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lights() -> Lights {
        Lights::one(DVec3::splat(0.2), DVec3::ONE)
    }

    #[test]
    fn head_on_light_and_eye_give_ambient_plus_diffuse_plus_specular() {
        let m = BlendedMaterial { ambient: DVec3::ONE, diffuse: DVec3::ONE, specular: DVec3::ONE, shininess: 10.0 };
        let dirs = TangentSpaceDirs::one(DVec3::Z, DVec3::Z);
        assert!((phong(&m, &lights(), &dirs) - DVec3::splat(2.2)).length() < 1e-12);
    }

    #[test]
    fn mirror_direction_is_the_highlight() {
        let m = BlendedMaterial { ambient: DVec3::ZERO, diffuse: DVec3::ZERO, specular: DVec3::ONE, shininess: 50.0 };
        let l = DVec3::new(0.6, 0.0, 0.8);
        let mirror = TangentSpaceDirs::one(l, DVec3::new(-0.6, 0.0, 0.8));
        let off = TangentSpaceDirs::one(l, DVec3::new(0.6, 0.0, 0.8));
        assert!((phong(&m, &lights(), &mirror).x - 1.0).abs() < 1e-12);
        assert!(phong(&m, &lights(), &off).x < 1e-6);
    }

    #[test]
    fn shininess_zero_and_zero_vectors_stay_finite() {
        assert_eq!(specular_term(0.0, 0.0), 1.0);
        assert_eq!(specular_term(-0.5, 3.0), 0.0);
        let m = BlendedMaterial { ambient: DVec3::ONE, diffuse: DVec3::ONE, specular: DVec3::ONE, shininess: 0.0 };
        let dirs = TangentSpaceDirs::one(DVec3::ZERO, DVec3::ZERO);
        assert!(phong(&m, &lights(), &dirs).is_finite());
    }

    #[test]
    fn no_highlight_with_the_light_behind_the_surface() {
        let m = BlendedMaterial { ambient: DVec3::ZERO, diffuse: DVec3::ZERO, specular: DVec3::ONE, shininess: 4.0 };
        // Light from below: the seed's R·V = 0.8 > 0 would give a highlight.
        let dirs = TangentSpaceDirs::one(DVec3::new(0.6, 0.0, -0.8), DVec3::new(-0.6, 0.0, -0.8));
        assert_eq!(phong(&m, &lights(), &dirs), DVec3::ZERO);
        let zero = BlendedMaterial { shininess: 0.0, ..m };
        assert_eq!(phong(&zero, &lights(), &dirs), DVec3::ZERO, "shininess 0: constant only where lit");
        let lit = TangentSpaceDirs::one(DVec3::Z, DVec3::X);
        assert_eq!(phong(&zero, &lights(), &lit), DVec3::ONE);
    }

    #[test]
    fn blend_clamps_beta() {
        let mats = [Material::glossy_blue(), Material::dull_red()];
        assert_eq!(blend(&mats, 2.0), blend(&mats, 1.0));
        assert_eq!(blend(&mats, -1.0).shininess, f64::from(mats[0].shininess));
    }
}
