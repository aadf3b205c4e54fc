//! Generators that fill β from the surface: noise (3D Perlin fBm of the
//! surface point, so it is seamless across every texture seam), a height
//! gradient along an axis, curvature (mean curvature from the paint
//! layer's surface points), and ambient occlusion (in `geometry`, which
//! casts the rays) — each a raw field mapped through [`Levels`].

use glam::Vec3;

use super::surface_atlas::SurfaceAtlas;

/// Which field a generator makes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Generator {
    /// Perlin noise of the surface point: `scale` features per model unit, four octaves.
    Noise {
        /// Features per model unit.
        scale: f32,
        /// Picks another noise.
        seed: u32,
    },
    /// The height along a model axis (0 = X, 1 = Y, 2 = Z), 0 at the lowest point, 1 at the highest.
    Height {
        /// The axis.
        axis: u8,
    },
    /// Mean curvature, scaled so ±`range` (1 / model units) spans 0–1 (0.5 = flat).
    Curvature {
        /// The curvature mapped to 1.
        range: f32,
    },
    /// Ambient occlusion within `reach` model units (1 = open sky, 0 = enclosed).
    Occlusion {
        /// How far a ray looks for an occluder.
        reach: f32,
    },
}

impl Generator {
    /// The generator's name in the editor.
    pub fn label(&self) -> &'static str {
        match self {
            Self::Noise { .. } => "Noise",
            Self::Height { .. } => "Height",
            Self::Curvature { .. } => "Curvature",
            Self::Occlusion { .. } => "Occlusion",
        }
    }
}

/// Levels: the raw field's `black`…`white` stretched to 0–1, then an
/// optional hard threshold and inversion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Levels {
    /// The raw value that becomes 0.
    pub black: f32,
    /// The raw value that becomes 1.
    pub white: f32,
    /// Values at or above it become 1, below 0 (None: smooth).
    pub threshold: Option<f32>,
    /// β ↦ 1 − β at the end.
    pub invert: bool,
}

impl Default for Levels {
    fn default() -> Self {
        Self { black: 0.0, white: 1.0, threshold: None, invert: false }
    }
}

impl Levels {
    /// The β of raw value `v`.
    pub fn apply(&self, v: f32) -> f32 {
        let span = self.white - self.black;
        let mut b = if span.abs() > 1e-9 { (v - self.black) / span } else { f32::from(v >= self.black) };
        b = if b.is_finite() { b.clamp(0.0, 1.0) } else { 0.0 };
        if let Some(t) = self.threshold {
            b = f32::from(b >= t);
        }
        if self.invert { 1.0 - b } else { b }
    }
}

/// The raw field of noise, height or curvature at every texel of `atlas`
/// (0 where no surface is); None for occlusion (see `geometry::occlusion`).
pub fn surface_field(atlas: &SurfaceAtlas, generator: &Generator) -> Option<Vec<f32>> {
    let n = atlas.xs.len();
    let covered = |k: usize| atlas.xs[k] < 1e29;
    Some(match *generator {
        Generator::Noise { scale, seed } => {
            let offset = seed_offset(seed);
            (0..n).map(|k| if covered(k) { fbm(atlas.position(k) * scale + offset) } else { 0.0 }).collect()
        }
        Generator::Height { axis } => {
            let along = |k: usize| atlas.position(k)[usize::from(axis.min(2))];
            let (lo, hi) =
                (0..n).filter(|k| covered(*k)).map(along).fold((f32::MAX, f32::MIN), |(a, b), v| (a.min(v), b.max(v)));
            let span = (hi - lo).max(1e-9);
            (0..n).map(|k| if covered(k) { (along(k) - lo) / span } else { 0.0 }).collect()
        }
        Generator::Curvature { range } => {
            let range = range.abs().max(1e-9);
            (0..n).map(|k| mean_curvature(atlas, k).map_or(0.5, |h| (0.5 + 0.5 * h / range).clamp(0.0, 1.0))).collect()
        }
        Generator::Occlusion { .. } => return None,
    })
}

/// Mean curvature at texel `k` from its four neighbours (the umbrella
/// Laplacian of position, Δp = 2H·n, on texels square on the surface);
/// positive where the surface bends away from its normal u × v. None at an
/// uncovered texel or one with an uncovered neighbour.
pub fn mean_curvature(atlas: &SurfaceAtlas, k: usize) -> Option<f32> {
    let (w, h) = (atlas.width as i64, atlas.height as i64);
    let (x, y) = (k as i64 % w, k as i64 / w);
    let at = |dx: i64, dy: i64| -> Option<Vec3> {
        let (mut nx, mut ny) = (x + dx, y + dy);
        if atlas.addressing.0 {
            nx = nx.rem_euclid(w);
        }
        if atlas.addressing.1 {
            ny = ny.rem_euclid(h);
        }
        ((0..w).contains(&nx) && (0..h).contains(&ny))
            .then(|| atlas.position((ny * w + nx) as usize))
            .filter(|p| p.x < 1e29)
    };
    let (p, l, r, d, u) = (at(0, 0)?, at(-1, 0)?, at(1, 0)?, at(0, -1)?, at(0, 1)?);
    let (du, dv) = ((r - l) * 0.5, (u - d) * 0.5);
    let normal = du.cross(dv).try_normalize()?;
    let laplacian =
        (l + r - 2.0 * p) / du.length_squared().max(1e-20) + (d + u - 2.0 * p) / dv.length_squared().max(1e-20);
    Some(-0.5 * laplacian.dot(normal))
}

/// Where seed `seed` moves the noise to (far apart for neighbouring seeds).
fn seed_offset(seed: u32) -> Vec3 {
    let h = |k: u32| (hash(seed.wrapping_mul(3).wrapping_add(k)) & 0xFFFF) as f32 * 0.618_034;
    Vec3::new(h(0), h(1), h(2))
}

/// Four octaves of Perlin noise, in about [−1, 1] mapped to [0, 1].
fn fbm(p: Vec3) -> f32 {
    let (mut sum, mut amplitude, mut frequency, mut norm) = (0.0, 1.0, 1.0, 0.0);
    for _ in 0..4 {
        sum += amplitude * perlin(p * frequency);
        norm += amplitude;
        amplitude *= 0.5;
        frequency *= 2.0;
    }
    (0.5 + 0.5 * sum / norm).clamp(0.0, 1.0)
}

fn hash(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^ (x >> 16)
}

/// Improved Perlin noise (Perlin 2002: quintic fade, 12 edge gradients).
pub fn perlin(p: Vec3) -> f32 {
    if !p.is_finite() {
        return 0.0;
    }
    let cell = p.floor();
    let f = p - cell;
    let c = cell.as_ivec3();
    let fade = |t: f32| t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
    let (u, v, w) = (fade(f.x), fade(f.y), fade(f.z));
    let grad = |dx: i32, dy: i32, dz: i32| {
        let h = hash((c.x + dx) as u32 ^ hash((c.y + dy) as u32 ^ hash((c.z + dz) as u32))) % 12;
        let q = f - Vec3::new(dx as f32, dy as f32, dz as f32);
        const G: [[f32; 3]; 12] = [
            [1., 1., 0.],
            [-1., 1., 0.],
            [1., -1., 0.],
            [-1., -1., 0.],
            [1., 0., 1.],
            [-1., 0., 1.],
            [1., 0., -1.],
            [-1., 0., -1.],
            [0., 1., 1.],
            [0., -1., 1.],
            [0., 1., -1.],
            [0., -1., -1.],
        ];
        Vec3::from_array(G[h as usize]).dot(q)
    };
    let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
    let x0 = lerp(lerp(grad(0, 0, 0), grad(1, 0, 0), u), lerp(grad(0, 1, 0), grad(1, 1, 0), u), v);
    let x1 = lerp(lerp(grad(0, 0, 1), grad(1, 0, 1), u), lerp(grad(0, 1, 1), grad(1, 1, 1), u), v);
    lerp(x0, x1, w)
}

#[cfg(test)]
mod tests;
