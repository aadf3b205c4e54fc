//! Filtering from texel density: how many mask texels one pixel covers,
//! from the texture matrix, the surface's parameter speed and the
//! projection, and the filter that density calls for.
//!
//! At each visible sample the map from texture coordinates to pixels is the
//! 2 × 2 Jacobian J = ∂(pixel)/∂(s, t); the texture matrix and the mask's
//! size give L = ∂(texel)/∂(s, t). The footprint of one pixel in texels is
//! L·J⁻¹: its singular values σ₁ ≥ σ₂ are the texels per pixel along the
//! footprint's long and short axes. Samples are weighted by the screen area
//! they cover (|det J| times their texture-space area), so a silhouette,
//! where σ₁ grows without bound over a vanishing area, does not decide alone.

use glam::{DMat2, DVec2};

use super::ScreenView;
use super::samples::ViewSample;
use crate::scene::MaskFilter;

/// Share of the surface's screen area that must be minified (σ₁ > 1) before
/// the mip chain is used; leaving it again takes half that (hysteresis).
pub const MINIFIED_SHARE: f64 = 0.01;
/// Share of the screen area whose footprint must be stretched (σ₁ > 1 and
/// σ₁ / max(σ₂, 1) > [`STRETCH`]) before anisotropic filtering is used.
pub const STRETCHED_SHARE: f64 = 0.05;
/// The footprint's axis ratio from which it counts as stretched.
pub const STRETCH: f64 = 2.0;
/// The percentile of the screen area the reported texels per pixel is at.
const PERCENTILE: f64 = 0.99;

/// What the filter plan measured and chose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterPlan {
    /// The filter chosen.
    pub filter: MaskFilter,
    /// Texels per pixel along the footprint's long axis, at the 99th
    /// percentile of the surface's screen area.
    pub texels_per_px: f64,
    /// The footprint's axis ratio σ₁ / max(σ₂, 1) at the same percentile.
    pub anisotropy: f64,
    /// Share of the screen area where the mask is minified.
    pub minified_share: f64,
    /// Share of the screen area where the footprint is stretched.
    pub stretched_share: f64,
}

/// Singular values (σ₁ ≥ σ₂) of a 2 × 2 matrix.
pub fn singular_values(m: DMat2) -> (f64, f64) {
    let (a, b, c, d) = (m.x_axis.x, m.y_axis.x, m.x_axis.y, m.y_axis.y);
    let s1 = a * a + b * b + c * c + d * d;
    let det = a * d - b * c;
    let root = (s1 * s1 - 4.0 * det * det).max(0.0).sqrt();
    (((s1 + root) / 2.0).sqrt(), ((s1 - root) / 2.0).max(0.0).sqrt())
}

/// The value at `percentile` of the total weight, values sorted ascending.
fn weighted_percentile(values: &mut [(f64, f64)], percentile: f64) -> f64 {
    values.sort_by(|x, y| x.0.total_cmp(&y.0));
    let total: f64 = values.iter().map(|v| v.1).sum();
    let mut sum = 0.0;
    for &(value, weight) in values.iter() {
        sum += weight;
        if sum >= percentile * total {
            return value;
        }
    }
    values.last().map_or(0.0, |v| v.0)
}

/// The filter plan of `samples` seen in `view`, for textures whose texels
/// per texture coordinate are `texel_maps` (the tiled mask, the paint
/// layer): the densest of them decides. `previous` is the filter chosen
/// last (its thresholds are halved, so a view near one does not flicker).
/// Back-facing samples count only where `two_sided` (an open surface), and
/// samples hidden behind the surface itself not at all.
pub fn plan(
    samples: &[ViewSample],
    view: &ScreenView,
    texel_maps: &[DMat2],
    previous: Option<MaskFilter>,
    two_sided: bool,
) -> FilterPlan {
    let mut density = Vec::new();
    let mut stretch = Vec::new();
    let (mut total, mut minified, mut stretched) = (0.0, 0.0, 0.0);
    let seen = super::visibility::seen(samples, view);
    for (s, _) in samples.iter().zip(seen).filter(|(_, seen)| *seen) {
        let Some(jacobian) = view.texture_jacobian(s, two_sided) else { continue };
        let weight = jacobian.determinant().abs() * s.area;
        if !(weight.is_finite() && weight > 0.0) {
            continue;
        }
        let inverse = jacobian.inverse();
        let (s1, s2) = texel_maps
            .iter()
            .map(|l| singular_values(*l * inverse))
            .fold((0.0f64, 0.0f64), |acc, v| if v.0 > acc.0 { v } else { acc });
        let ratio = s1 / s2.max(1.0);
        total += weight;
        if s1 > 1.0 {
            minified += weight;
            stretch.push((ratio, weight));
            if ratio > STRETCH {
                stretched += weight;
            }
        }
        density.push((s1, weight));
    }
    let share = |x: f64| if total > 0.0 { x / total } else { 0.0 };
    let (minified_share, stretched_share) = (share(minified), share(stretched));
    let keep = |filter: MaskFilter| if previous == Some(filter) { 0.5 } else { 1.0 };
    let aniso = stretched_share >= STRETCHED_SHARE * keep(MaskFilter::Anisotropic16);
    let mipmapped = previous.is_some_and(MaskFilter::uses_mipmaps);
    let minify = minified_share >= MINIFIED_SHARE * if mipmapped { 0.5 } else { 1.0 };
    let filter = match (minify, aniso) {
        (false, _) => MaskFilter::Bilinear,
        (true, true) => MaskFilter::Anisotropic16,
        (true, false) => MaskFilter::Trilinear,
    };
    FilterPlan {
        filter,
        texels_per_px: weighted_percentile(&mut density, PERCENTILE),
        anisotropy: weighted_percentile(&mut stretch, PERCENTILE).max(1.0),
        minified_share,
        stretched_share,
    }
}

/// ∂(texel)/∂(s, t) of a `size` texture under the linear part `linear` of
/// a texture matrix (`DMat2::IDENTITY` for an untiled layer).
pub fn texel_map(size: (u32, u32), linear: DMat2) -> DMat2 {
    DMat2::from_diagonal(DVec2::new(f64::from(size.0), f64::from(size.1))) * linear
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn singular_values_of_known_matrices() {
        let (a, b) = singular_values(DMat2::from_diagonal(DVec2::new(3.0, -2.0)));
        assert!((a - 3.0).abs() < 1e-12 && (b - 2.0).abs() < 1e-12);
        let rotation = DMat2::from_angle(0.7);
        let (a, b) = singular_values(rotation * DMat2::from_diagonal(DVec2::new(5.0, 0.5)));
        assert!((a - 5.0).abs() < 1e-9 && (b - 0.5).abs() < 1e-9, "{a} {b}");
    }

    /// A plane of samples facing the default camera, each moving `speed`
    /// model units per texture coordinate along s and t.
    fn facing_samples(speed: (f64, f64)) -> (ScreenView, Vec<ViewSample>) {
        use glam::DVec3;
        let scene = crate::scene::Scene::default();
        let view = ScreenView::new(&scene, (400, 300));
        let eye = scene.camera.eye();
        let normal = eye.normalize();
        let right = normal.cross(DVec3::Z).normalize();
        let up = right.cross(normal);
        let sample = |k: f64| ViewSample {
            position: right * 0.1 * k,
            normal,
            d_ds: right * speed.0,
            d_dt: up * speed.1,
            area: 0.01,
            curvature: None,
        };
        (view, (0..5).map(|k| sample(f64::from(k))).collect())
    }

    #[test]
    fn the_footprint_decides_bilinear_trilinear_or_anisotropic() {
        let map = [DMat2::from_diagonal(DVec2::splat(256.0))];
        // Footprint along s against along t: magnified both ways, minified
        // evenly, minified and stretched 3 : 1, minified 5 : 3 (not stretched).
        let (view, slow) = facing_samples((4.0, 4.0));
        let p = plan(&slow, &view, &map, None, false);
        assert_eq!((p.filter, p.minified_share, p.stretched_share), (MaskFilter::Bilinear, 0.0, 0.0), "{p:?}");
        let (view, even) = facing_samples((0.1, 0.1));
        let p = plan(&even, &view, &map, None, false);
        assert_eq!((p.filter, p.minified_share, p.stretched_share), (MaskFilter::Trilinear, 1.0, 0.0), "{p:?}");
        let (view, stretched) = facing_samples((0.1, 0.3));
        let p = plan(&stretched, &view, &map, None, false);
        assert_eq!((p.filter, p.minified_share, p.stretched_share), (MaskFilter::Anisotropic16, 1.0, 1.0), "{p:?}");
        assert!((p.anisotropy - 3.0).abs() < 0.05, "{p:?}");
        let (view, mild) = facing_samples((0.06, 0.1));
        let p = plan(&mild, &view, &map, None, false);
        assert!((p.anisotropy - 10.0 / 6.0).abs() < 0.05 && p.filter == MaskFilter::Trilinear, "{p:?}");
        // A sample whose texture coordinates do not move, or move by NaN, counts for nothing.
        let (view, mut with_flat) = facing_samples((0.1, 0.1));
        with_flat.push(ViewSample { d_ds: glam::DVec3::ZERO, ..with_flat[0] });
        with_flat.push(ViewSample { d_dt: glam::DVec3::NAN, ..with_flat[0] });
        assert_eq!(plan(&with_flat, &view, &map, None, false), plan(&even, &view, &map, None, false));
        // Facing away: nothing counts unless the surface is open.
        let away: Vec<ViewSample> = even.iter().map(|s| ViewSample { normal: -s.normal, ..*s }).collect();
        assert_eq!(plan(&away, &view, &map, None, false).filter, MaskFilter::Bilinear);
        assert_eq!(plan(&away, &view, &map, None, true).filter, MaskFilter::Trilinear);
    }

    #[test]
    fn a_surface_hidden_behind_another_counts_for_nothing() {
        let map = [DMat2::from_diagonal(DVec2::splat(256.0))];
        // In front, magnified; straight behind it, minified: only the front is seen.
        let (view, front) = facing_samples((4.0, 4.0));
        let (_, behind) = facing_samples((0.1, 0.1));
        let away = front[0].normal;
        let behind: Vec<ViewSample> =
            behind.iter().map(|s| ViewSample { position: s.position - away * 0.5, ..*s }).collect();
        let both: Vec<ViewSample> = front.iter().chain(&behind).copied().collect();
        let seen = super::super::visibility::seen(&both, &view);
        assert_eq!(seen, [[true; 5], [false; 5]].concat(), "the back plane is hidden");
        assert_eq!(plan(&both, &view, &map, None, false), plan(&front, &view, &map, None, false));
        // Alone, the back plane is seen (and minified).
        assert_eq!(plan(&behind, &view, &map, None, false).filter, MaskFilter::Trilinear);
    }

    #[test]
    fn the_percentile_follows_the_weight() {
        let mut v = vec![(100.0, 0.001), (1.0, 0.5), (2.0, 0.499)];
        assert_eq!(weighted_percentile(&mut v, 0.99), 2.0);
        assert_eq!(weighted_percentile(&mut v, 0.9999), 100.0);
    }
}
