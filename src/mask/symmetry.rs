//! Symmetric painting on the surface: each dab repeated at its mirror
//! images across the model's X, Y and Z planes (every combination of the
//! chosen planes, as Blender's sculpt symmetry does) and, on a surface
//! closed along its length (the tube), at N equal steps along it.
//!
//! A mirror image is found on the surface, not in texture space: the dab's
//! surface point is mirrored in model space and the paint layer's texel
//! nearest that point is looked up (a grid over the atlas's positions), so
//! it lands wherever the surface's texture coordinates put it. Where the
//! surface has no point there (it is not symmetric across that plane), the
//! copy is left out.

use std::sync::OnceLock;

use glam::{IVec3, Vec3};

use super::stroke::Dab;
use super::surface_atlas::SurfaceAtlas;

/// A mirror image further than this many texels from the surface is left out.
const REACH_TEXELS: f32 = 3.0;

/// Which symmetries a stroke paints with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Symmetry {
    /// Mirror across the model's X = 0, Y = 0 and Z = 0 planes.
    pub mirror: [bool; 3],
    /// Copies at equal steps along a closed length (1 = none).
    pub repeats: u32,
}

impl Symmetry {
    /// Whether any copy is made.
    pub fn is_on(&self) -> bool {
        self.mirror.iter().any(|m| *m) || self.repeats > 1
    }

    /// How many dabs each dab becomes (itself included), at most.
    pub fn multiplicity(&self) -> u32 {
        (1 << self.mirror.iter().filter(|m| **m).count()) * self.repeats.max(1)
    }

    /// `dab` and its symmetric copies on the surface of `atlas`.
    pub fn copies(&self, atlas: &SurfaceAtlas, dab: &Dab) -> Vec<Dab> {
        let repeats = if atlas.addressing.0 { self.repeats.clamp(1, 64) } else { 1 };
        let step = atlas.width as f32 / repeats as f32;
        let along: Vec<Dab> = (0..repeats)
            .map(|k| Dab {
                center: (dab.center.0 + step * k as f32, dab.center.1),
                from: (dab.from.0 + step * k as f32, dab.from.1),
                ..*dab
            })
            .collect();
        let signs = self.mirror_signs();
        if signs.is_empty() {
            return along;
        }
        let index = atlas.nearest_index();
        let mut out = along.clone();
        for d in &along {
            let (p, q) = (atlas.position_at(d.center), atlas.position_at(d.from));
            for sign in &signs {
                let Some(center) = index.nearest(atlas, p * *sign) else { continue };
                let from = index.nearest(atlas, q * *sign).unwrap_or(center);
                out.push(Dab { center, from, ..*d });
            }
        }
        out
    }

    /// The sign flips of every non-empty combination of the chosen planes.
    fn mirror_signs(&self) -> Vec<Vec3> {
        (1u8..8)
            .filter(|bits| (0..3).all(|axis| bits & (1 << axis) == 0 || self.mirror[axis]))
            .map(|bits| Vec3::from_array([0, 1, 2].map(|axis| if bits & (1 << axis) != 0 { -1.0 } else { 1.0 })))
            .collect()
    }
}

/// The atlas's texels bucketed by position, for finding the texel nearest a point.
#[derive(Clone, Debug)]
pub(super) struct NearestIndex {
    cell: f32,
    /// Texel indices sorted by their cell.
    texels: Vec<(IVec3, u32)>,
}

impl NearestIndex {
    fn new(atlas: &SurfaceAtlas) -> Self {
        let cell = (atlas.texel_size * REACH_TEXELS).max(1e-6);
        let mut texels: Vec<(IVec3, u32)> = (0..atlas.xs.len())
            .map(|k| (k, atlas.position(k)))
            .filter(|(_, p)| p.x < 1e29)
            .map(|(k, p)| (cell_of(p, cell), k as u32))
            .collect();
        texels.sort_unstable_by_key(|(c, _)| (c.x, c.y, c.z));
        Self { cell, texels }
    }

    /// The texel coordinates of the centre of the texel nearest `p` within
    /// the reach, or None where the surface has none.
    fn nearest(&self, atlas: &SurfaceAtlas, p: Vec3) -> Option<(f32, f32)> {
        let mut best: Option<(f32, u32)> = None;
        self.around(p, |texel| {
            let d = atlas.position(texel as usize).distance_squared(p);
            if best.is_none_or(|(b, _)| d < b) {
                best = Some((d, texel));
            }
        });
        let (d, texel) = best?;
        (d.sqrt() <= self.cell).then(|| {
            let w = atlas.width as usize;
            ((texel as usize % w) as f32 + 0.5, (texel as usize / w) as f32 + 0.5)
        })
    }
}

impl NearestIndex {
    /// The texels within `radius` (at most the index's cell) of `p`, into `out`.
    pub(super) fn within(&self, atlas: &SurfaceAtlas, p: Vec3, radius: f32, out: &mut Vec<usize>) {
        let r2 = radius.min(self.cell).powi(2);
        self.around(p, |texel| {
            if atlas.position(texel as usize).distance_squared(p) <= r2 {
                out.push(texel as usize);
            }
        });
    }

    /// Every texel in the 27 cells around `p`'s (none for a non-finite `p`).
    fn around(&self, p: Vec3, mut visit: impl FnMut(u32)) {
        if !p.is_finite() {
            return;
        }
        let home = cell_of(p, self.cell);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let c = home + IVec3::new(dx, dy, dz);
                    let key = (c.x, c.y, c.z);
                    let start = self.texels.partition_point(|(k, _)| (k.x, k.y, k.z) < key);
                    for &(_, texel) in self.texels[start..].iter().take_while(|(k, _)| (k.x, k.y, k.z) == key) {
                        visit(texel);
                    }
                }
            }
        }
    }
}

fn cell_of(p: Vec3, cell: f32) -> IVec3 {
    (p / cell).floor().as_ivec3()
}

impl SurfaceAtlas {
    /// The index of texels by position, built on first use.
    pub(super) fn nearest_index(&self) -> &NearestIndex {
        self.nearest.get_or_init(|| NearestIndex::new(self))
    }
}

/// Room in the atlas for its index (built only when symmetry is used).
pub(super) type NearestCell = OnceLock<NearestIndex>;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mask::Brush;
    use glam::{DVec2, DVec3};

    fn sphere(uv: DVec2) -> DVec3 {
        let (phi, theta) = (std::f64::consts::TAU * uv.x, std::f64::consts::PI * uv.y);
        DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos())
    }

    #[test]
    fn a_mirrored_dab_lands_within_a_texel_of_the_mirror_image_on_the_surface() {
        let atlas = SurfaceAtlas::new(256, 128, (true, false), sphere);
        let symmetry = Symmetry { mirror: [true, false, true], repeats: 1 };
        let brush = Brush::default();
        for center in [(37.3, 29.8), (200.1, 100.4), (128.0, 64.0)] {
            let dab = Dab::at(&brush, center);
            let copies = symmetry.copies(&atlas, &dab);
            assert_eq!(copies.len(), 4, "itself, X, Z and XZ");
            let p = atlas.position_at(center);
            for (copy, sign) in copies[1..].iter().zip([
                Vec3::new(-1.0, 1.0, 1.0),
                Vec3::new(1.0, 1.0, -1.0),
                Vec3::new(-1.0, 1.0, -1.0),
            ]) {
                let landed = atlas.position_at(copy.center);
                let miss = landed.distance(p * sign) / atlas.texel_size();
                assert!(miss <= 1.0, "{center:?} mirrored by {sign}: {miss} texels off");
            }
        }
    }

    #[test]
    fn repeats_step_along_a_closed_length_and_a_plane_with_no_image_is_skipped() {
        let atlas = SurfaceAtlas::new(240, 60, (true, true), |uv| {
            let (s, t) = (std::f64::consts::TAU * uv.x, std::f64::consts::TAU * uv.y);
            let r = 2.0 + 0.5 * t.cos();
            DVec3::new(r * s.cos(), r * s.sin(), 0.5 * t.sin())
        });
        let dab = Dab::at(&Brush::default(), (10.0, 20.0));
        let copies = Symmetry { mirror: [false; 3], repeats: 3 }.copies(&atlas, &dab);
        assert_eq!(copies.iter().map(|d| d.center.0).collect::<Vec<_>>(), [10.0, 90.0, 170.0]);
        // A hemisphere cap (z ≥ 0 only): mirroring across Z = 0 has nowhere to land.
        let cap = SurfaceAtlas::new(64, 32, (true, false), |uv| sphere(DVec2::new(uv.x, uv.y * 0.45)));
        let copies = Symmetry { mirror: [false, false, true], repeats: 1 }
            .copies(&cap, &Dab::at(&Brush::default(), (5.0, 10.0)));
        assert_eq!(copies.len(), 1, "only the dab itself");
    }
}
