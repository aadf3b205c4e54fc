//! The glTF 2.0 metallic-roughness BRDF in f64, from the specification's
//! Appendix B, with `KHR_materials_specular`'s F0 and the
//! `KHR_lights_punctual` lights: the reference an exported GLB is judged by.
//!
//! For a dielectric (metallic 0, as every export is):
//! `f = (1 − F)·c/π + F·D·V`, where
//! - `D = α²·χ⁺(N·H) / (π((N·H)²(α² − 1) + 1)²)` (Trowbridge-Reitz),
//! - `V = χ⁺(H·L)/(|N·L| + √(α² + (1 − α²)(N·L)²)) · χ⁺(H·V)/(|N·V| + √(α² + (1 − α²)(N·V)²))`
//!   (height-correlated Smith, with the 1/(4|N·L||N·V|) folded in),
//! - `F = F0 + (1 − F0)(1 − |V·H|)⁵`, `F0 = ((ior − 1)/(ior + 1))² · specularColor` (per channel, at most 1),
//! - `α = roughness²`, `c` the base colour (linear).
//!
//! A light of illuminance `E` (a directional light's `intensity · color`,
//! a point light's `intensity · color / d²`) adds `f · E · max(N·L, 0)`;
//! the emissive colour adds itself. The displayed value is the radiance
//! encoded to sRGB, as a glTF viewer shows it.

use glam::DVec3;

/// A glTF PBR material at one point, linear values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PbrMaterial {
    /// `baseColorFactor × baseColorTexture`, linear RGB.
    pub base_color: DVec3,
    /// Perceptual roughness in [0, 1] (α = roughness²).
    pub roughness: f64,
    /// The dielectric F0 per channel (after `KHR_materials_specular` and `KHR_materials_ior`).
    pub f0: DVec3,
    /// Emitted radiance, linear RGB.
    pub emissive: DVec3,
}

/// The smallest α the BRDF uses, so a mirror-smooth roughness stays finite.
pub const MIN_ALPHA: f64 = 1e-4;

/// `F0` of a dielectric of index `ior` in air (`KHR_materials_ior`).
pub fn ior_f0(ior: f64) -> f64 {
    ((ior - 1.0) / (ior + 1.0)).powi(2)
}

/// The BRDF times `max(N·L, 0)` for unit `n`, `v` (toward the eye) and `l`
/// (toward the light): what one unit of illuminance reflects toward `v`.
pub fn reflected(m: &PbrMaterial, n: DVec3, v: DVec3, l: DVec3) -> DVec3 {
    let n_dot_l = n.dot(l);
    if n_dot_l <= 0.0 {
        return DVec3::ZERO;
    }
    let n_dot_v = n.dot(v);
    let h = (l + v).normalize_or(n);
    let v_dot_h = v.dot(h).abs();
    let fresnel = m.f0 + (DVec3::ONE - m.f0) * (1.0 - v_dot_h).powi(5);
    let diffuse = m.base_color / std::f64::consts::PI;
    let specular =
        if n_dot_v > 0.0 { microfacet(m.roughness, n.dot(h), n_dot_l, n_dot_v, h.dot(l), h.dot(v)) } else { 0.0 };
    ((DVec3::ONE - fresnel) * diffuse + fresnel * specular) * n_dot_l
}

/// `D · V` of the specular lobe.
fn microfacet(roughness: f64, n_dot_h: f64, n_dot_l: f64, n_dot_v: f64, h_dot_l: f64, h_dot_v: f64) -> f64 {
    if n_dot_h <= 0.0 || h_dot_l <= 0.0 || h_dot_v <= 0.0 {
        return 0.0;
    }
    let a2 = (roughness.clamp(0.0, 1.0).powi(2)).max(MIN_ALPHA).powi(2);
    let denom = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    let d = a2 / (std::f64::consts::PI * denom * denom);
    let smith = |c: f64| c.abs() + (a2 + (1.0 - a2) * c * c).sqrt();
    d / (smith(n_dot_l) * smith(n_dot_v))
}

/// A display value in [0, 1] (as phongmix shows colours, an sRGB value) in linear light.
pub fn srgb_to_linear(c: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

/// Linear light to a display value in [0, 1] (the sRGB transfer function, clamped).
pub fn linear_to_srgb(c: f64) -> f64 {
    let c = if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) };
    if c <= 0.003_130_8 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}

/// [`srgb_to_linear`] per channel.
pub fn decode(c: DVec3) -> DVec3 {
    DVec3::new(srgb_to_linear(c.x), srgb_to_linear(c.y), srgb_to_linear(c.z))
}

/// [`linear_to_srgb`] per channel.
pub fn encode(c: DVec3) -> DVec3 {
    DVec3::new(linear_to_srgb(c.x), linear_to_srgb(c.y), linear_to_srgb(c.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rough(roughness: f64) -> PbrMaterial {
        PbrMaterial { base_color: DVec3::splat(0.5), roughness, f0: DVec3::splat(0.04), emissive: DVec3::ZERO }
    }

    /// ∫ f·cos over the hemisphere for view angle `view_deg`: the albedo.
    fn albedo(m: &PbrMaterial, view_deg: f64) -> f64 {
        let v = DVec3::new(view_deg.to_radians().sin(), 0.0, view_deg.to_radians().cos());
        let (steps, mut sum) = (400, 0.0);
        for i in 0..steps {
            for j in 0..steps {
                let cos_theta = (f64::from(i) + 0.5) / f64::from(steps);
                let phi = (f64::from(j) + 0.5) / f64::from(steps) * std::f64::consts::TAU;
                let sin_theta = (1.0 - cos_theta * cos_theta).sqrt();
                let l = DVec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta);
                // d(solid angle) = d(cos θ) dφ; `reflected` already holds cos θ.
                sum += reflected(m, DVec3::Z, v, l).x * std::f64::consts::TAU / f64::from(steps * steps);
            }
        }
        sum
    }

    #[test]
    fn the_specular_lobe_never_reflects_more_than_arrives() {
        // Single-scattering GGX with height-correlated Smith and F ≤ 1 loses
        // energy, never makes it, at any view. (Appendix B's (1 − F) diffuse
        // mix is an approximation that can exceed 1 at grazing views with a
        // white base; it is not what this checks.)
        // Rough enough for a 400 × 400 grid to resolve the lobe.
        for roughness in [0.5, 0.7, 1.0] {
            for view_deg in [0.0_f64, 45.0, 80.0] {
                let m = PbrMaterial { base_color: DVec3::ZERO, f0: DVec3::ONE, ..rough(roughness) };
                let a = albedo(&m, view_deg);
                assert!(a <= 1.0 + 1e-2 && a > 0.3, "roughness {roughness}, view {view_deg}°: {a}");
            }
            for view_deg in [0.0_f64, 45.0] {
                let m = PbrMaterial { base_color: DVec3::ONE, ..rough(roughness) };
                let a = albedo(&m, view_deg);
                assert!(a <= 1.0 + 1e-2 && a > 0.5, "white base, roughness {roughness}, view {view_deg}°: {a}");
            }
        }
    }

    #[test]
    fn lambert_when_nothing_is_specular() {
        let m = PbrMaterial { f0: DVec3::ZERO, roughness: 1.0, ..rough(1.0) };
        let l = DVec3::new(0.6, 0.0, 0.8);
        let fresnel_free = reflected(&m, DVec3::Z, DVec3::Z, l);
        // F0 = 0 still has Schlick's grazing term; at V·H ≈ 0.95 it is tiny.
        assert!((fresnel_free.x - 0.5 / std::f64::consts::PI * 0.8).abs() < 2e-3, "{fresnel_free}");
        assert_eq!(reflected(&m, DVec3::Z, DVec3::Z, -l), DVec3::ZERO, "light from behind");
    }

    #[test]
    fn hard_cases_stay_finite() {
        for roughness in [0.0, 1e-9, 1.0] {
            let m = rough(roughness);
            for (v, l) in [(DVec3::Z, DVec3::Z), (DVec3::X, DVec3::Z), (-DVec3::Z, DVec3::Z), (DVec3::ZERO, DVec3::Z)] {
                assert!(reflected(&m, DVec3::Z, v, l).is_finite(), "roughness {roughness}, v {v}, l {l}");
            }
        }
        assert_eq!(linear_to_srgb(f64::NAN), 0.0);
        for c in [0.0, 0.02, 0.5, 1.0] {
            assert!((linear_to_srgb(srgb_to_linear(c)) - c).abs() < 1e-12);
        }
    }
}
