//! The built-in blend mask: a white five-pointed star and a dot on black,
//! antialiased, so tiling, orientation and the two materials are easy to see.

use std::f64::consts::{FRAC_PI_2, PI};

use super::BlendMask;

/// Subsamples per texel side used to antialias the figure's edges.
const SUPERSAMPLE: u32 = 4;

/// The star's ten vertices in unit texture space (y down, pointing up).
fn star_polygon() -> Vec<(f64, f64)> {
    let (cx, cy, outer, inner) = (0.5, 0.53, 0.42, 0.17);
    (0..10)
        .map(|k| {
            let r = if k % 2 == 0 { outer } else { inner };
            let angle = -FRAC_PI_2 + f64::from(k) * PI / 5.0;
            (cx + r * angle.cos(), cy + r * angle.sin())
        })
        .collect()
}

/// Even-odd point-in-polygon test.
fn inside(polygon: &[(f64, f64)], x: f64, y: f64) -> bool {
    let mut hit = false;
    let mut prev = polygon[polygon.len() - 1];
    for &cur in polygon {
        if (cur.1 > y) != (prev.1 > y) && x < (prev.0 - cur.0) * (y - cur.1) / (prev.1 - cur.1) + cur.0 {
            hit = !hit;
        }
        prev = cur;
    }
    hit
}

fn in_figure(star: &[(f64, f64)], x: f64, y: f64) -> bool {
    let (dx, dy) = (x - 0.14, y - 0.14);
    inside(star, x, y) || dx * dx + dy * dy < 0.08 * 0.08
}

/// The figure mask at `size × size` texels: β = 1 inside the figure (material 1),
/// 0 outside (material 0), coverage-weighted on the edges and quantized to 8 bits.
pub fn figure_mask(size: u32) -> BlendMask {
    let star = star_polygon();
    let n = f64::from(SUPERSAMPLE * SUPERSAMPLE);
    let mut values = Vec::with_capacity(size as usize * size as usize);
    for y in 0..size {
        for x in 0..size {
            let mut covered = 0u32;
            for sy in 0..SUPERSAMPLE {
                for sx in 0..SUPERSAMPLE {
                    let u = (f64::from(x * SUPERSAMPLE + sx) + 0.5) / f64::from(size * SUPERSAMPLE);
                    let v = (f64::from(y * SUPERSAMPLE + sy) + 0.5) / f64::from(size * SUPERSAMPLE);
                    covered += u32::from(in_figure(&star, u, v));
                }
            }
            let level = (f64::from(covered) / n * 255.0).round() as u8;
            values.push(f32::from(level) / 255.0);
        }
    }
    BlendMask::from_values(size, size, values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figure_is_two_tone_with_soft_edges() {
        let m = figure_mask(64);
        assert_eq!(m.texel(32, 34), 1.0, "star center is material 1");
        assert_eq!(m.texel(60, 60), 0.0, "corner is material 0");
        assert!(m.values().iter().any(|v| *v > 0.0 && *v < 1.0), "edges are antialiased");
        let ones = m.values().iter().filter(|v| **v == 1.0).count();
        assert!(ones > 64 * 64 / 8 && ones < 64 * 64 / 2, "{ones}");
    }
}
