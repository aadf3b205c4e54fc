//! The shadow cache's extent. A light fixed relative to the surface (in
//! the world, while the camera orbits) casts the same shadows every frame,
//! so its visibility can be baked once into a texture over the surface's
//! own uv and read back with one filtered fetch per four lights, instead of
//! looking its maps up per pixel. This says which surfaces can hold one and
//! how many texels it takes.

use crate::geometry;
use crate::mesh::Mesh;
use crate::scene::Shape;

/// Most texels one cache layer holds (4 bytes each: 8 MiB a layer).
pub const CACHE_TEXELS: u64 = 2 << 20;

/// Cache texels per shadow-map texel, along each axis: a cache texel is
/// about two map texels long on the surface, within the 3 × 3 PCF's own
/// footprint, so its bilinear step adds little blur (FLIP 0.0002 against
/// the maps on the seed tube; at one map texel the same, for 4× the bake).
const TEXELS_PER_MAP_TEXEL: f64 = 0.5;

/// Whether `shape`, drawn as `mesh`, gives each surface point a texel of
/// its own: a parametric surface does (its uv covers the unit square once);
/// a model does where its texture coordinates are one-to-one
/// (`geometry::uv_one_to_one`: islands that overlap, as mirrored halves
/// do, or reach outside 0–1 would read one another's shadows), and the
/// bake draws a gutter around its islands (`gpu::shadow_cache`). Otherwise
/// its shadows are looked up in the maps.
pub fn holds_cache(shape: &Shape, mesh: &Mesh) -> bool {
    shape.is_parametric() || (matches!(shape, Shape::Model(_)) && geometry::uv_one_to_one(mesh))
}

/// Whether the bake of `shape` draws a gutter around its texture-space
/// islands: a model's islands have edges inside the unit square, which the
/// frame's bilinear fetch reads across; a parametric surface's uv has none.
pub fn needs_gutter(shape: &Shape) -> bool {
    !shape.is_parametric()
}

/// The cache's width and height for a surface whose longest row and column
/// measure `lengths` (model units, `geometry::surface_lengths`) at `scale`
/// (the largest model-scale factor), in a scene of bounding radius `radius`
/// whose maps are `resolution` texels wide: texels about twice as long as
/// the maps', within [`CACHE_TEXELS`] and 8192 a side.
pub fn cache_size(lengths: (f64, f64), scale: f64, radius: f64, resolution: u32) -> (u32, u32) {
    let density = f64::from(resolution.max(1)) / (2.0 * radius.max(1e-9)) * TEXELS_PER_MAP_TEXEL;
    let want = |length: f64| {
        let texels = (length * scale.abs() * density).ceil();
        if texels.is_finite() { texels.clamp(4.0, 8192.0) } else { 4.0 }
    };
    let (mut w, mut h) = (want(lengths.0), want(lengths.1));
    let shrink = (CACHE_TEXELS as f64 / (w * h)).sqrt();
    if shrink < 1.0 {
        (w, h) = ((w * shrink).floor().max(4.0), (h * shrink).floor().max(4.0));
    }
    (w as u32, h as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cache_texel_is_about_two_map_texels_long() {
        // A 10 × 1 surface in a scene 2 across, maps 512 wide: 256 map texels a unit.
        assert_eq!(cache_size((10.0, 1.0), 1.0, 1.0, 512), (1280, 128));
        assert_eq!(cache_size((10.0, 1.0), 2.0, 2.0, 512), (1280, 128), "scale and radius cancel");
    }

    #[test]
    fn the_cache_stays_within_its_budget_and_sides() {
        let (w, h) = cache_size((40.0, 1.0), 1.0, 1.0, 8192);
        assert!(u64::from(w) * u64::from(h) <= CACHE_TEXELS, "{w} × {h}");
        assert!(w <= 8192 && h >= 4);
        assert_eq!(cache_size((f64::NAN, f64::INFINITY), 1.0, 1.0, 1024), (4, 4), "non-finite lengths");
        assert_eq!(cache_size((0.0, 0.0), 1.0, 0.0, 1024), (4, 4), "a point");
    }

    #[test]
    fn a_model_holds_a_cache_where_its_texture_coordinates_are_one_to_one() {
        use crate::model::StoredModel;
        use crate::scene::{ModelShape, ShapeKind};
        let tube = Shape::default_of(ShapeKind::Tube);
        assert!(holds_cache(&tube, &geometry::build(&tube)), "parametric");
        let of = |data: crate::model::ModelData| {
            let stored = std::sync::Arc::new(StoredModel::new(data));
            let shape = Shape::Model(ModelShape::of(&stored));
            let mesh = geometry::build(&shape);
            holds_cache(&shape, &mesh)
        };
        let knot = geometry::model_samples::torus_knot(120, 8);
        assert!(of(knot.clone()), "the knot's uv covers the square once");
        let mut mirrored = knot.clone();
        mirrored.uvs.iter_mut().flatten().for_each(|uv| uv.x = 1.0 - (2.0 * uv.x - 1.0).abs());
        assert!(!of(mirrored), "two halves on the same texels");
        let mut tiled = knot;
        tiled.uvs.iter_mut().flatten().for_each(|uv| uv.x *= 2.0);
        assert!(!of(tiled), "texture coordinates outside 0–1");
    }
}
