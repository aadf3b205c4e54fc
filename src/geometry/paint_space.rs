//! The surface as the paint layer sees it: how long its rows and columns
//! are (to size a layer whose texels are square on the surface) and its
//! positions at a layer's texel centres (for stamps that are round on it).

use glam::DVec2;

use super::Surface;
use crate::budget::BudgetError;
use crate::mask::{DEFAULT_DENSITY, PaintLayer, SurfaceAtlas, layer_size};
use crate::scene::Shape;

/// Samples per line and lines measured by [`surface_lengths`] (a new
/// document measures its surface once: about 3 ms for the tube).
const LENGTH_SAMPLES: (u32, u32) = (256, 16);

/// The longest line of constant v (a row of the paint layer, along u) and
/// the longest line of constant u (a column, along v) on `shape`, in model
/// units: for the tube its outer length along the curve and its
/// circumference, for the sphere its equator and a meridian.
pub fn surface_lengths(shape: &Shape) -> (f64, f64) {
    super::surface_of(shape).paint_lengths()
}

/// [`surface_lengths`] of the last shape asked about: measured again only
/// when the shape changes (about 3 ms for the tube), for the paint layer's
/// sizing and the shadow cache's extent.
#[derive(Clone, Debug, Default)]
pub struct SurfaceLengths(Option<(Shape, (f64, f64))>);

impl SurfaceLengths {
    /// `shape`'s [`surface_lengths`], measured once per shape.
    pub fn of(&mut self, shape: &Shape) -> (f64, f64) {
        match &self.0 {
            Some((s, lengths)) if s == shape => *lengths,
            _ => self.0.insert((shape.clone(), surface_lengths(shape))).1,
        }
    }
}

/// [`surface_lengths`] of a parametric surface, measured along its lines.
pub(super) fn grid_lengths(surface: &Surface) -> (f64, f64) {
    let (n, m) = LENGTH_SAMPLES;
    let line = |along_u: bool, at: f64| -> f64 {
        let point = |k: u32| {
            let s = f64::from(k) / f64::from(n);
            surface.eval(if along_u { DVec2::new(s, at) } else { DVec2::new(at, s) }).position
        };
        (1..=n).map(|k| point(k).distance(point(k - 1))).sum()
    };
    let longest = |along_u: bool| {
        (0..=m).map(|k| line(along_u, f64::from(k) / f64::from(m))).filter(|l| l.is_finite()).fold(0.0, f64::max)
    };
    (longest(true), longest(false))
}

/// An imported model's stand-in for [`surface_lengths`]: the side of the
/// square the unit texture square stands for on the surface, √(surface
/// area / texture area), along both axes. Without texture coordinates, the
/// box atlas's: each cell (a third by a half) spans the largest extent.
pub(super) fn model_lengths(data: &crate::model::ModelData) -> (f64, f64) {
    let Some(uvs) = &data.uvs else {
        let (lo, hi) = data.bounds();
        let extent = f64::from((hi - lo).max_element());
        return (3.0 * extent, 2.0 * extent);
    };
    let (mut surface, mut texture) = (0.0, 0.0);
    for t in data.indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| data.positions[i as usize].as_dvec3());
        surface += (b - a).cross(c - a).length() / 2.0;
        let [p, q, r] = [t[0], t[1], t[2]].map(|i| uvs[i as usize].as_dvec2());
        texture += (q - p).perp_dot(r - p).abs() / 2.0;
    }
    let side = if texture > 0.0 { (surface / texture).sqrt() } else { 1.0 };
    (side, side)
}

/// The size of a paint layer on `shape` at `density` texels per model unit.
pub fn paint_layer_size(shape: &Shape, density: f64) -> (u32, u32) {
    layer_size(surface_lengths(shape), density)
}

/// Most texels a new document's empty paint layer gets: its density is
/// lowered below the default on a surface so large that the default would
/// need more (the user can raise it, within the memory budget).
pub const MAX_DEFAULT_TEXELS: u64 = 1 << 22;

/// The size of a new document's (empty) paint layer on `shape`: the default
/// density, or less where that would exceed [`MAX_DEFAULT_TEXELS`].
pub fn default_paint_layer_size(shape: &Shape) -> (u32, u32) {
    capped_layer_size(surface_lengths(shape), DEFAULT_DENSITY)
}

/// [`layer_size`] at `density`, or at the lower density that keeps it
/// within [`MAX_DEFAULT_TEXELS`] (texels stay square): the size an empty
/// layer is given without the user asking for one.
pub fn capped_layer_size(lengths: (f64, f64), density: f64) -> (u32, u32) {
    let area = lengths.0 * lengths.1 * density * density;
    let shrink = if area > MAX_DEFAULT_TEXELS as f64 { (MAX_DEFAULT_TEXELS as f64 / area).sqrt() } else { 1.0 };
    layer_size(lengths, density * shrink)
}

/// The positions of `shape` at the texel centres of `layer` (model space),
/// after asking the memory budget for them (12 bytes per texel).
pub fn surface_atlas(shape: &Shape, layer: &PaintLayer) -> Result<SurfaceAtlas, BudgetError> {
    surface_atlas_sized(shape, (layer.width(), layer.height()))
}

/// [`surface_atlas`] for a layer of `(w, h)` texels (one about to be made).
pub fn surface_atlas_sized(shape: &Shape, (w, h): (u32, u32)) -> Result<SurfaceAtlas, BudgetError> {
    crate::budget::check(
        || format!("the surface's positions at a {w}×{h} paint layer"),
        u64::from(w) * u64::from(h) * 12,
    )?;
    super::surface_of(shape).paint_atlas(w, h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Plane, Sphere};

    #[test]
    fn lengths_are_the_equator_and_meridian_and_the_plane_side() {
        let (row, column) = surface_lengths(&Shape::Sphere(Sphere::default()));
        assert!((row - std::f64::consts::TAU).abs() < 1e-3 && (column - std::f64::consts::PI).abs() < 1e-3);
        let (row, column) = surface_lengths(&Shape::Plane(Plane::default()));
        assert!((row - 2.0).abs() < 1e-9 && (column - 2.0).abs() < 1e-9);
        let tube = Shape::default_of(crate::scene::ShapeKind::Tube);
        let (w, h) = paint_layer_size(&tube, 256.0);
        assert!(w > 10 * h, "the tube's layer is long and thin: {w} × {h}");
        assert!((crate::mask::layer_density(surface_lengths(&tube), w) - 256.0).abs() < 0.5);
        assert_eq!(default_paint_layer_size(&tube), (w, h), "the default density where it fits");
        let huge = Shape::Sphere(Sphere { radius: 500.0, ..Sphere::default() });
        let (w, h) = default_paint_layer_size(&huge);
        assert!(u64::from(w) * u64::from(h) <= MAX_DEFAULT_TEXELS + 4096, "a huge sphere gets fewer texels: {w} × {h}");
        assert!(w > 1000 && (f64::from(w) / f64::from(h) - 2.0).abs() < 0.01, "still square texels: {w} × {h}");
    }
}
