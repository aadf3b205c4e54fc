//! The normal map's part of the shading, in f64 (`shaders/common.wgsl`'s
//! `shading_normal` follows it line by line).
//!
//! A material's map texel `c` (its channels in [0, 1], sampled at the tiled
//! texcoord with the mask's filter) is the vector `e = 2c − 1` in the
//! seed's tangent frame (T, B, N): x along T (∂P/∂u), y along the
//! bitangent, up the image — B = `handedness` · N × T, with the green
//! channel's sign for its convention — and z along N. Its tangential part
//! is scaled by the material's `strength`: `n = normalize(s·e.x, s·g·h·e.y, e.z)`.
//! A material without a map has n = +Z.
//!
//! **The blend** by β is of the two materials' unit normals, as of their
//! other properties: `N = normalize(mix(n₀, n₁, β))` (+Z if that is zero),
//! so β = 0 and 1 show each map as it is and a β transition bends from one
//! to the other. Shading then uses N in place of the seed's +Z
//! (`phong::phong_terms`); without maps N = +Z exactly and the seed's
//! formulas are unchanged. Normal maps shade two-material Phong per
//! fragment; the per-vertex modes (Gouraud, modulated) have no per-fragment normal.

use glam::{DVec2, DVec3};

use super::phong::{TangentSpaceDirs, safe_normalize};
use crate::scene::{MaskFilter, Material, NormalMapping, Scene, ShadingMode};

/// Whether `scene` shades with a normal map: two-material Phong per
/// fragment, and a material with a map.
pub fn uses_normal_maps(scene: &Scene) -> bool {
    scene.shading == ShadingMode::TwoMaterialPhong
        && scene.quality.lighting.per_fragment()
        && scene.materials.iter().any(|m| m.normal_map.map().is_some())
}

/// One map texel `texel` (channels in [0, 1]) as a unit tangent-space
/// normal, read with `mapping`'s convention and strength where the
/// surface's bitangent sign is `handedness`.
pub fn mapped_normal(texel: DVec3, mapping: &NormalMapping, handedness: f64) -> DVec3 {
    let e = texel * 2.0 - 1.0;
    let s = f64::from(mapping.strength);
    let y = e.y * mapping.green.sign() * handedness.signum();
    safe_normalize(DVec3::new(s * e.x, s * y, e.z), DVec3::Z)
}

/// The material's normal at tiled texcoord `texcoord`: its map's, or +Z.
fn material_normal(material: &Material, texcoord: DVec2, handedness: f64, filter: MaskFilter) -> DVec3 {
    match material.normal_map.map() {
        Some(map) => mapped_normal(map.sample(texcoord, filter), &material.normal_map, handedness),
        None => DVec3::Z,
    }
}

/// The shading normal where β is `beta` (see the module docs for the blend).
pub fn surface_normal(
    materials: &[Material; 2],
    texcoord: DVec2,
    beta: f64,
    handedness: f64,
    filter: MaskFilter,
) -> DVec3 {
    let [n0, n1] = [0, 1].map(|k| material_normal(&materials[k], texcoord, handedness, filter));
    safe_normalize(n0.lerp(n1, beta.clamp(0.0, 1.0)), DVec3::Z)
}

/// The fragment stage's normal: `dirs` with the shading normal at tiled
/// texcoord `texcoord` where `scene` uses normal maps (unchanged, +Z, where not).
pub fn shade_with_maps(
    scene: &Scene,
    mut dirs: TangentSpaceDirs,
    texcoord: DVec2,
    beta: f64,
    handedness: f64,
) -> TangentSpaceDirs {
    if uses_normal_maps(scene) {
        dirs.normal = surface_normal(&scene.materials, texcoord, beta, handedness, scene.quality.mask_filter);
    }
    dirs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mask::NormalMap;
    use crate::scene::{GreenConvention, NormalMapRef};
    use std::sync::Arc;

    fn leaning(green: GreenConvention) -> Material {
        // One texel leaning toward +x and up the image (+y, OpenGL).
        let texel = DVec3::new(0.8, 0.7, 0.9).as_vec3();
        let map = NormalMap::from_planes(1, 1, [vec![texel.x], vec![texel.y], vec![texel.z]], "lean");
        let mut m = Material::glossy_blue();
        m.normal_map = NormalMapping { image: NormalMapRef::new(Arc::new(map)), green, strength: 1.0 };
        m
    }

    #[test]
    fn the_green_convention_and_the_handedness_each_mirror_y() {
        let uv = DVec2::new(0.5, 0.5);
        let opengl = material_normal(&leaning(GreenConvention::OpenGl), uv, 1.0, MaskFilter::Bilinear);
        let directx = material_normal(&leaning(GreenConvention::DirectX), uv, 1.0, MaskFilter::Bilinear);
        let mirrored = material_normal(&leaning(GreenConvention::OpenGl), uv, -1.0, MaskFilter::Bilinear);
        assert!(opengl.y > 0.0 && opengl.x > 0.0 && (opengl.length() - 1.0).abs() < 1e-12);
        assert!((directx - DVec3::new(opengl.x, -opengl.y, opengl.z)).length() < 1e-12);
        assert_eq!(directx, mirrored);
    }

    #[test]
    fn beta_blends_unit_normals_and_no_map_is_exactly_the_seed_normal() {
        let uv = DVec2::new(0.2, 0.9);
        let plain = [Material::glossy_blue(), Material::dull_red()];
        assert_eq!(surface_normal(&plain, uv, 0.4, 1.0, MaskFilter::Bilinear), DVec3::Z);
        let one = [leaning(GreenConvention::OpenGl), Material::dull_red()];
        let mapped = material_normal(&one[0], uv, 1.0, MaskFilter::Bilinear);
        assert!((surface_normal(&one, uv, 0.0, 1.0, MaskFilter::Bilinear) - mapped).length() < 1e-15);
        assert_eq!(surface_normal(&one, uv, 1.0, 1.0, MaskFilter::Bilinear), DVec3::Z);
        let half = surface_normal(&one, uv, 0.5, 1.0, MaskFilter::Bilinear);
        assert!((half - (mapped + DVec3::Z).normalize()).length() < 1e-12);
    }

    #[test]
    fn strength_zero_is_flat_and_a_degenerate_texel_stays_finite() {
        let mut m = leaning(GreenConvention::OpenGl);
        m.normal_map.strength = 0.0;
        let flat = material_normal(&m, DVec2::ZERO, 1.0, MaskFilter::Nearest);
        assert!((flat - DVec3::Z).length() < 1e-12);
        let zero = mapped_normal(DVec3::splat(0.5), &NormalMapping::default(), 1.0);
        assert_eq!(zero, DVec3::Z, "a (0, 0, 0) vector falls back to the seed's normal");
    }
}
