//! Mask lookups in f64 with repeat wrapping, matching the GPU sampler's conventions
//! (texel centers at `(k + ½) / size`).

use glam::DVec2;

use super::BlendMask;
use crate::scene::MaskFilter;

/// How a lookup outside [0, 1) on each axis (u, v) finds its texel: true
/// repeats (the tiled pattern, the closed axes of a surface), false clamps
/// to the edge texel (an open axis: the plane's edges, the sphere's poles).
pub type Addressing = (bool, bool);

/// Repeats in both directions: the tiled pattern.
pub const REPEAT: Addressing = (true, true);

impl BlendMask {
    /// β at texcoord `uv` with the given filter, repeating outside [0, 1).
    ///
    /// The mip-mapped filters sample the bilinear reconstruction: a point
    /// lookup has no footprint, and the reference's supersampling does the
    /// area filtering those filters approximate.
    pub fn sample(&self, uv: DVec2, filter: MaskFilter) -> f64 {
        self.sample_addressed(uv, filter, REPEAT)
    }

    /// [`BlendMask::sample`] with each axis repeating or clamped to the edge.
    pub fn sample_addressed(&self, uv: DVec2, filter: MaskFilter, addressing: Addressing) -> f64 {
        match filter {
            MaskFilter::Nearest => self.sample_nearest_addressed(uv, addressing),
            MaskFilter::Bilinear | MaskFilter::Trilinear | MaskFilter::Anisotropic16 | MaskFilter::Auto => {
                self.sample_bilinear_addressed(uv, addressing)
            }
        }
    }

    /// The texel containing `uv`.
    pub fn sample_nearest(&self, uv: DVec2) -> f64 {
        self.sample_nearest_addressed(uv, REPEAT)
    }

    /// Bilinear interpolation between the four texel centers around `uv`.
    pub fn sample_bilinear(&self, uv: DVec2) -> f64 {
        self.sample_bilinear_addressed(uv, REPEAT)
    }

    fn sample_nearest_addressed(&self, uv: DVec2, addressing: Addressing) -> f64 {
        bilinear((self.width, self.height), uv, true, addressing, |x, y| f64::from(self.texel(x, y)))
    }

    fn sample_bilinear_addressed(&self, uv: DVec2, addressing: Addressing) -> f64 {
        bilinear((self.width, self.height), uv, false, addressing, |x, y| f64::from(self.texel(x, y)))
    }
}

/// A lookup of a `size` grid of texels (`texel(x, y)`) at `uv` with the GPU
/// sampler's conventions: the texel containing `uv` when `nearest`, else
/// the bilinear interpolation between the four texel centres around it;
/// each axis repeating or clamped to the edge. Masks and paint layers (whose
/// texels are premultiplied on the fly) sample through here.
pub fn bilinear(
    (width, height): (u32, u32),
    uv: DVec2,
    nearest: bool,
    (wrap_u, wrap_v): Addressing,
    texel: impl Fn(u32, u32) -> f64,
) -> f64 {
    if nearest {
        let x = texel_index((uv.x * f64::from(width)).floor(), width, wrap_u);
        let y = texel_index((uv.y * f64::from(height)).floor(), height, wrap_v);
        return texel(x, y);
    }
    let fx = uv.x * f64::from(width) - 0.5;
    let fy = uv.y * f64::from(height) - 0.5;
    let (x0, y0) = (fx.floor(), fy.floor());
    let (wx, wy) = (fx - x0, fy - y0);
    let (xa, xb) = texel_pair(x0, width, wrap_u);
    let (ya, yb) = texel_pair(y0, height, wrap_v);
    let top = texel(xa, ya) * (1.0 - wx) + texel(xb, ya) * wx;
    let bottom = texel(xa, yb) * (1.0 - wx) + texel(xb, yb) * wx;
    top * (1.0 - wy) + bottom * wy
}

/// The texels of integer-valued `k` and `k + 1` on an axis of `size`
/// texels (one remainder for both when the axis wraps).
fn texel_pair(k: f64, size: u32, wrap: bool) -> (u32, u32) {
    if wrap {
        let a = wrap_index(k, size);
        (a, if a + 1 == size { 0 } else { a + 1 })
    } else {
        (texel_index(k, size, false), texel_index(k + 1.0, size, false))
    }
}

/// The texel of integer-valued `k` on an axis of `size` texels: wrapped, or clamped to the edge.
fn texel_index(k: f64, size: u32, wrap: bool) -> u32 {
    if wrap { wrap_index(k, size) } else { k.clamp(0.0, f64::from(size - 1)) as u32 }
}

/// `k mod size` for any finite (possibly huge or negative) integer-valued `k`.
fn wrap_index(k: f64, size: u32) -> u32 {
    // Integer-valued and within ±2^62 (every texel index short of extreme
    // tiling): exact integer arithmetic. f64's `%` is a software loop here
    // (compiler_builtins' fmod), a tenth of the export's time.
    if k.abs() < WRAP_EXACT {
        return (k as i64).rem_euclid(i64::from(size)) as u32;
    }
    let r = k.rem_euclid(f64::from(size));
    // rem_euclid can round up to `size` for tiny negative k.
    (r as u32).min(size - 1)
}

/// Below this magnitude an integer-valued f64 converts to i64 exactly.
const WRAP_EXACT: f64 = (1u64 << 62) as f64;

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp() -> BlendMask {
        BlendMask::from_values(4, 1, vec![0.0, 1.0, 0.0, 1.0])
    }

    #[test]
    fn nearest_wraps_in_both_directions() {
        let m = ramp();
        assert_eq!(m.sample_nearest(DVec2::new(0.30, 0.5)), 1.0);
        assert_eq!(m.sample_nearest(DVec2::new(-0.70, 0.5)), 1.0);
        assert_eq!(m.sample_nearest(DVec2::new(5.30, 7.5)), 1.0);
    }

    #[test]
    fn bilinear_is_exact_at_texel_centers_and_halfway_between() {
        let m = ramp();
        assert_eq!(m.sample_bilinear(DVec2::new(0.375, 0.5)), 1.0);
        assert_eq!(m.sample_bilinear(DVec2::new(0.25, 0.5)), 0.5);
        // across the wrap: between texel 3 (1.0) and texel 0 (0.0)
        assert_eq!(m.sample_bilinear(DVec2::new(1.0, 0.5)), 0.5);
    }

    #[test]
    fn wrapped_indices_agree_with_float_remainders_at_every_magnitude() {
        for size in [1, 3, 4, 1000, 8192] {
            for k in [0.0_f64, 1.0, -1.0, 4.0, -4.0, 8191.0, -8193.0, 1e15, -1e15, 4.5e18, -4.7e18, 1e30, -1e30] {
                let want = (k.rem_euclid(f64::from(size)) as u32).min(size - 1);
                assert_eq!(wrap_index(k, size), want, "k = {k}, size = {size}");
                if k.abs() < 1e15 {
                    let next = texel_index(k + 1.0, size, true);
                    assert_eq!(texel_pair(k, size, true), (want, next), "k = {k}, size = {size}");
                }
            }
        }
    }

    #[test]
    fn clamped_axes_stop_at_the_edge_texel() {
        let m = ramp();
        let clamp = (false, false);
        assert_eq!(m.sample_addressed(DVec2::new(1.0, 0.5), MaskFilter::Bilinear, clamp), 1.0, "no wrap to texel 0");
        assert_eq!(m.sample_addressed(DVec2::new(-3.0, 9.0), MaskFilter::Nearest, clamp), 0.0);
        assert_eq!(m.sample_addressed(DVec2::new(0.99, -1.0), MaskFilter::Nearest, (true, false)), 1.0);
        assert_eq!(m.sample_addressed(DVec2::new(1.0, 0.5), MaskFilter::Bilinear, REPEAT), 0.5);
    }
}
