//! The surface as the paint layer sees it: how long its rows and columns
//! are (to size a layer whose texels are square on the surface) and its
//! positions at a layer's texel centres (for stamps that are round on it).

use glam::DVec2;

use super::Surface;
use crate::mask::{PaintLayer, SurfaceAtlas, layer_size};
use crate::scene::Shape;

/// Samples per row and rows measured by [`surface_lengths`].
const LENGTH_SAMPLES: (u32, u32) = (512, 64);

/// The longest line of constant v (a row of the paint layer, along u) and
/// the longest line of constant u (a column, along v) on `shape`, in model
/// units: for the tube its outer length along the curve and its
/// circumference, for the sphere its equator and a meridian.
pub fn surface_lengths(shape: &Shape) -> (f64, f64) {
    let surface = Surface::new(shape);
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

/// The size of a paint layer on `shape` at `density` texels per model unit.
pub fn paint_layer_size(shape: &Shape, density: f64) -> (u32, u32) {
    layer_size(surface_lengths(shape), density)
}

/// The texel density (texels per model unit along the longest row) a
/// layer of `width` texels has on `shape`.
pub fn paint_density(shape: &Shape, width: u32) -> f64 {
    let (row, _) = surface_lengths(shape);
    if row > 0.0 { f64::from(width) / row } else { 0.0 }
}

/// The positions of `shape` at the texel centres of `layer` (model space).
pub fn surface_atlas(shape: &Shape, layer: &PaintLayer) -> SurfaceAtlas {
    let surface = Surface::new(shape);
    SurfaceAtlas::new(layer.width(), layer.height(), shape.periodic(), |uv| surface.eval(uv).position)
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
        assert!((paint_density(&tube, w) - 256.0).abs() < 0.5);
    }
}
