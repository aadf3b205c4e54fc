//! Procedural blend masks for the shipped presets and `phongmix mask`:
//! each is an antialiased coverage function of the unit square, tileable.

use serde::{Deserialize, Serialize};

use super::{BlendMask, figure_mask};

/// Subsamples per texel side used to antialias pattern edges.
const SUPERSAMPLE: u32 = 4;

/// A built-in mask pattern.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum MaskPattern {
    /// The star and dot figure (the default mask).
    Figure,
    /// A 2 × 2 checkerboard (one tile = four squares).
    Checker,
    /// A round dot in the middle of each tile (covering about 28 %).
    Dots,
    /// Diagonal stripes, two per tile.
    Stripes,
    /// The same β everywhere.
    Constant(f32),
}

/// β = the fraction of each texel's subsamples for which `inside(u, v)` holds,
/// quantized to 8 bits so the PNG round trip is exact.
fn coverage(size: u32, inside: impl Fn(f64, f64) -> bool) -> BlendMask {
    let n = SUPERSAMPLE * SUPERSAMPLE;
    let side = f64::from(size * SUPERSAMPLE);
    let mut values = Vec::with_capacity(size as usize * size as usize);
    for y in 0..size {
        for x in 0..size {
            let mut covered = 0;
            for s in 0..n {
                let u = (f64::from(x * SUPERSAMPLE + s % SUPERSAMPLE) + 0.5) / side;
                let v = (f64::from(y * SUPERSAMPLE + s / SUPERSAMPLE) + 0.5) / side;
                covered += u32::from(inside(u, v));
            }
            values.push(f32::from((f64::from(covered) / f64::from(n) * 255.0).round() as u8) / 255.0);
        }
    }
    BlendMask::from_values(size, size, values)
}

impl MaskPattern {
    /// The pattern at `size × size` texels.
    pub fn generate(self, size: u32) -> BlendMask {
        match self {
            Self::Figure => figure_mask(size),
            Self::Checker => coverage(size, |u, v| (u < 0.5) != (v < 0.5)),
            Self::Dots => coverage(size, |u, v| (u - 0.5).powi(2) + (v - 0.5).powi(2) < 0.3 * 0.3),
            Self::Stripes => coverage(size, |u, v| ((u + v) * 2.0).fract() < 0.5),
            Self::Constant(beta) => BlendMask::filled(size, size, beta),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mean(m: &BlendMask) -> f32 {
        m.values().iter().sum::<f32>() / m.values().len() as f32
    }

    #[test]
    fn coverage_fractions_match_the_geometry() {
        assert!((mean(&MaskPattern::Checker.generate(64)) - 0.5).abs() < 1e-3);
        assert!((mean(&MaskPattern::Stripes.generate(64)) - 0.5).abs() < 0.01);
        let dots = mean(&MaskPattern::Dots.generate(64));
        assert!((dots - std::f32::consts::PI * 0.09).abs() < 0.01, "{dots}");
        assert_eq!(MaskPattern::Constant(0.25).generate(4).values(), &[0.25; 16]);
    }
}
