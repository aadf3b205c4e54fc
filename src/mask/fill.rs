//! Fills: the texels of a connected region — of similar β (a bucket fill,
//! within a tolerance of the seed's β), of a texture-space island (the
//! texels a model's texture coordinates cover, connected), or of one face —
//! set to a value at an opacity. Regions are 4-connected on the layer's
//! grid and cross its closed seams; a region of β on a surface also
//! crosses the surface's own seams (a model's texture islands meeting on
//! the surface, the sphere's poles) through the texels near each other there.

use super::brush::blend_toward;
use super::paint_layer::PaintLayer;
use super::sample::Addressing;
use super::surface_atlas::SurfaceAtlas;
use super::{BlendMask, TexelRect};

/// What a fill covers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FillBy {
    /// The connected texels whose β is within the tolerance of the seed's.
    #[default]
    Region,
    /// The connected texels the surface covers (a model's texture island).
    Island,
    /// The face under the pointer (a model's triangle, a grid shape's cell).
    Face,
}

impl FillBy {
    /// Every kind, in the Mask tab's order.
    pub const ALL: [Self; 3] = [Self::Region, Self::Island, Self::Face];

    /// The kind's name in the editor.
    pub fn label(self) -> &'static str {
        match self {
            Self::Region => "Region of β",
            Self::Island => "Texture island",
            Self::Face => "Face",
        }
    }
}

/// The texels (row-major indices) 4-connected to `seed` on a `width ×
/// height` grid (wrapping on the closed axes of `addressing`) for which
/// `include` holds; empty when the seed does not.
pub fn flood(size: (u32, u32), addressing: Addressing, seed: (u32, u32), include: impl Fn(usize) -> bool) -> Vec<u32> {
    flood_across(size, addressing, seed, include, |_, _| {})
}

/// [`flood`], texel `k` also meeting the texels `across(k, out)` lists (a
/// surface's seams).
fn flood_across(
    (width, height): (u32, u32),
    addressing: Addressing,
    seed: (u32, u32),
    include: impl Fn(usize) -> bool,
    mut across: impl FnMut(usize, &mut Vec<usize>),
) -> Vec<u32> {
    let (w, h) = (width as usize, height as usize);
    if seed.0 >= width || seed.1 >= height {
        return Vec::new();
    }
    let start = seed.1 as usize * w + seed.0 as usize;
    if !include(start) {
        return Vec::new();
    }
    let mut seen = vec![false; w * h];
    let (mut region, mut stack, mut far) = (Vec::new(), vec![start], Vec::new());
    seen[start] = true;
    while let Some(k) = stack.pop() {
        region.push(k as u32);
        let (x, y) = (k % w, k / w);
        let step = |v: usize, size: usize, closed: bool, forward: bool| -> Option<usize> {
            match (forward, v) {
                (true, v) if v + 1 < size => Some(v + 1),
                (true, _) => closed.then_some(0),
                (false, 0) => closed.then_some(size - 1),
                (false, v) => Some(v - 1),
            }
        };
        let neighbours = [
            step(x, w, addressing.0, true).map(|nx| y * w + nx),
            step(x, w, addressing.0, false).map(|nx| y * w + nx),
            step(y, h, addressing.1, true).map(|ny| ny * w + x),
            step(y, h, addressing.1, false).map(|ny| ny * w + x),
        ];
        far.clear();
        across(k, &mut far);
        for n in neighbours.into_iter().flatten().chain(far.iter().copied()) {
            if n < seen.len() && !seen[n] && include(n) {
                seen[n] = true;
                stack.push(n);
            }
        }
    }
    region.sort_unstable();
    region
}

/// The bucket fill's region: texels connected to `seed` whose β is within
/// `tolerance` of the seed's (a NaN β is within none: a wall).
pub fn beta_region(
    beta: &[f32],
    size: (u32, u32),
    addressing: Addressing,
    seed: (u32, u32),
    tolerance: f32,
) -> Vec<u32> {
    let Some(similar) = similar_to_seed(beta, size, seed, tolerance) else { return Vec::new() };
    flood(size, addressing, seed, similar)
}

/// Whether a texel's β is within `tolerance` of the seed's (a NaN β is
/// within none); None when the seed is outside `beta`.
fn similar_to_seed(beta: &[f32], size: (u32, u32), seed: (u32, u32), tolerance: f32) -> Option<impl Fn(usize) -> bool> {
    let at = *beta.get(seed.1 as usize * size.0 as usize + seed.0 as usize)?;
    let tolerance = tolerance.clamp(0.0, 1.0) + 1e-6;
    Some(move |k: usize| beta.get(k).is_some_and(|b| (b - at).abs() <= tolerance))
}

/// How near (texel sizes) two texels on the surface are to meet across a seam.
const SEAM_REACH: f32 = 2.0;

impl SurfaceAtlas {
    /// The texels of the texture-space island under `seed`: connected texels the surface covers.
    pub fn island(&self, seed: (u32, u32)) -> Vec<u32> {
        flood((self.width, self.height), self.addressing, seed, |k| self.xs[k] < 1e29)
    }

    /// The bucket fill's region on this surface: [`beta_region`] of the
    /// visible `beta` (uncovered texels are walls), also crossing the
    /// surface's seams: a texel at the edge of its island meets the texels
    /// within two texels of it on the surface.
    pub fn beta_region(&self, beta: &[f32], seed: (u32, u32), tolerance: f32) -> Vec<u32> {
        let size = (self.width, self.height);
        let Some(similar) = similar_to_seed(beta, size, seed, tolerance) else { return Vec::new() };
        let include = |k: usize| self.covers(k) && similar(k);
        let reach = self.texel_size * SEAM_REACH;
        flood_across(size, self.addressing, seed, include, |k, out| {
            if self.at_island_edge(k) {
                self.nearest_index().within(self, self.position(k), reach, out);
            }
        })
    }

    /// Whether texel `k` has a 4-neighbour the surface does not cover (or
    /// the layer's open edge).
    fn at_island_edge(&self, k: usize) -> bool {
        let (w, h) = (self.width as usize, self.height as usize);
        let (x, y) = (k % w, k / w);
        let (open_x, open_y) = (!self.addressing.0, !self.addressing.1);
        let wrap = |v: usize, d: isize, n: usize| (v as isize + d).rem_euclid(n as isize) as usize;
        (open_x && (x == 0 || x + 1 == w))
            || (open_y && (y == 0 || y + 1 == h))
            || [(-1, 0), (1, 0), (0, -1), (0, 1)]
                .into_iter()
                .any(|(dx, dy)| !self.covers(wrap(y, dy, h) * w + wrap(x, dx, w)))
    }
}

/// The bounding rectangle of row-major `texels` on a layer `width` wide.
fn bounds(texels: &[u32], width: u32) -> TexelRect {
    texels
        .iter()
        .fold(TexelRect::default(), |r, &k| r.union(TexelRect { x: k % width, y: k / width, width: 1, height: 1 }))
}

impl BlendMask {
    /// `texels` moved toward β = `value` by `opacity`.
    pub fn fill_texels(&mut self, texels: &[u32], value: f32, opacity: f32) {
        let rect = bounds(texels, self.width());
        let values = self.values_mut_within(rect);
        for &k in texels {
            if let Some(v) = values.get_mut(k as usize) {
                *v = blend_toward(*v, value, opacity);
            }
        }
    }
}

impl PaintLayer {
    /// Paint of β = `value` laid over `texels` at `opacity`.
    pub fn fill_texels(&mut self, texels: &[u32], value: f32, opacity: f32) {
        let rect = bounds(texels, self.width());
        let [paint, coverage] = self.planes_mut();
        let (paint, coverage) = (paint.values_mut_within(rect), coverage.values_mut_within(rect));
        let a = opacity.clamp(0.0, 1.0);
        for &k in texels {
            let k = k as usize;
            let (Some(v), Some(c)) = (paint.get(k).copied(), coverage.get(k).copied()) else { continue };
            let after = c + (1.0 - c) * a;
            paint[k] = blend_toward(v, value, a / after.max(1e-30));
            coverage[k] = blend_toward(c, 1.0, a);
        }
    }

    /// β as the surface shows it at each texel: the paint over the pattern,
    /// `pattern_beta(k)` giving the pattern's β under texel `k`.
    pub fn visible_beta(&self, pattern_beta: impl Fn(usize) -> f32) -> Vec<f32> {
        let (values, coverage) = (self.values().values(), self.coverage().values());
        (0..values.len()).map(|k| pattern_beta(k) * (1.0 - coverage[k]) + values[k] * coverage[k]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An independent flood: label every texel by repeated relaxation to
    /// the smallest label of an included neighbour, until nothing changes.
    fn relaxed(beta: &[f32], (w, h): (usize, usize), wrap: (bool, bool), seed: usize, tolerance: f32) -> Vec<u32> {
        let inside: Vec<bool> = beta.iter().map(|b| (b - beta[seed]).abs() <= tolerance + 1e-6).collect();
        let mut label: Vec<usize> = (0..w * h).collect();
        loop {
            let mut changed = false;
            for k in 0..w * h {
                if !inside[k] {
                    continue;
                }
                let (x, y) = (k % w, k / w);
                let mut around = Vec::new();
                if x + 1 < w || wrap.0 {
                    around.push(y * w + (x + 1) % w);
                }
                if x > 0 || wrap.0 {
                    around.push(y * w + (x + w - 1) % w);
                }
                if y + 1 < h || wrap.1 {
                    around.push(((y + 1) % h) * w + x);
                }
                if y > 0 || wrap.1 {
                    around.push(((y + h - 1) % h) * w + x);
                }
                for n in around {
                    if inside[n] && label[n] < label[k] {
                        label[k] = label[n];
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        (0..w * h).filter(|&k| inside[k] && label[k] == label[seed]).map(|k| k as u32).collect()
    }

    #[test]
    fn the_bucket_fill_matches_an_independent_flood_fill_across_seams() {
        let (w, h) = (37usize, 23usize);
        let mut state = 12345u64;
        let beta: Vec<f32> = (0..w * h)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                // Few levels: regions that wind around and across the edges.
                ((state % 4) as f32) / 3.0
            })
            .collect();
        for wrap in [(false, false), (true, false), (true, true)] {
            for (seed, tolerance) in [(0usize, 0.0f32), (400, 0.34), (w * h - 1, 0.0), (123, 0.7)] {
                let got =
                    beta_region(&beta, (w as u32, h as u32), wrap, ((seed % w) as u32, (seed / w) as u32), tolerance);
                assert_eq!(
                    got,
                    relaxed(&beta, (w, h), wrap, seed, tolerance),
                    "{wrap:?} seed {seed} tolerance {tolerance}"
                );
            }
        }
    }

    #[test]
    fn fills_set_exactly_the_region_at_the_opacity() {
        let mut mask = BlendMask::filled(8, 8, 0.2);
        mask.fill_texels(&[9, 10, 63], 1.0, 0.5);
        assert!((mask.texel(1, 1) - 0.6).abs() < 1e-4 && (mask.texel(7, 7) - 0.6).abs() < 1e-4);
        assert_eq!(mask.texel(0, 0), 0.2);
        let mut layer = PaintLayer::empty(8, 8);
        layer.fill_texels(&[3], 0.7, 1.0);
        assert_eq!((layer.value_at(3, 0), layer.coverage().texel(3, 0)), (blend_toward(0.0, 0.7, 1.0), 1.0));
        assert_eq!(layer.coverage().texel(4, 0), 0.0);
        let shown = layer.visible_beta(|_| 0.25);
        assert!((shown[3] - 0.7).abs() < 1e-4 && shown[4] == 0.25);
    }

    #[test]
    fn an_island_is_the_connected_covered_texels() {
        use glam::Vec3;
        // Two islands: columns 0–2 and 5–7 of an 8 × 4 layer.
        let texels: Vec<Option<Vec3>> = (0..32)
            .map(|k| ((k % 8) < 3 || (k % 8) > 4).then(|| Vec3::new((k % 8) as f32, (k / 8) as f32, 0.0)))
            .collect();
        let atlas = SurfaceAtlas::from_texels(8, 4, &texels);
        let island = atlas.island((6, 2));
        assert_eq!(island.len(), 12);
        assert!(island.iter().all(|k| k % 8 > 4));
        assert!(atlas.island((3, 0)).is_empty(), "an uncovered texel is no island");
    }

    /// A 16 × 8 square of surface cut in two texture islands 10 texels
    /// apart on a 32 × 12 layer: texels (2..10, 2..10) hold its left half,
    /// (20..28, 2..10) its right half.
    fn two_islands() -> SurfaceAtlas {
        let texels: Vec<Option<glam::Vec3>> = (0..32 * 12)
            .map(|k| {
                let (x, y) = (k % 32, k / 32);
                let at = |u: usize| Some(glam::Vec3::new(u as f32 + 0.5, (y - 2) as f32 + 0.5, 0.0));
                match (x, y) {
                    (2..10, 2..10) => at(x - 2),
                    (20..28, 2..10) => at(x - 20 + 8),
                    _ => None,
                }
            })
            .collect();
        SurfaceAtlas::from_texels(32, 12, &texels)
    }

    #[test]
    fn a_region_of_beta_crosses_the_surfaces_seams_and_an_island_does_not() {
        let atlas = two_islands();
        let covered: Vec<u32> = (0..32 * 12).filter(|k| atlas.covers(*k as usize)).collect();
        let even = vec![0.5; 32 * 12];
        assert_eq!(atlas.beta_region(&even, (3, 5), 0.0), covered, "both halves of the square");
        assert_eq!(atlas.island((3, 5)).len(), covered.len() / 2, "the texture island is one half");
        // The right half's β differs: the region stops at the seam.
        let split: Vec<f32> = (0..32 * 12).map(|k| if k % 32 >= 20 { 1.0 } else { 0.5 }).collect();
        assert_eq!(atlas.beta_region(&split, (3, 5), 0.1), atlas.island((3, 5)), "only the left half");
        // From the other side the same, and only texels the surface covers.
        let near_seam = atlas.beta_region(&even, (25, 5), 0.0);
        assert!(near_seam.iter().all(|k| atlas.covers(*k as usize)));
        assert_eq!(near_seam, covered, "from either side");
    }
}
