//! Where an image's error is: each pixel of a view falls in one region,
//! decided from the f64 reference's own sample at the pixel's centre, and a
//! FLIP map splits into what each region contributes to its mean (the
//! parts sum to the whole), so a user sees which setting fixes which error.
//!
//! Regions, first match wins: **edges** (a silhouette — a neighbour shows
//! the background while this pixel shows the surface, or the other way —
//! or an occlusion edge, a neighbour's point more than four pixels' width
//! away in depth or across), **highlights** (the specular terms bring more
//! than 0.1 of luminance), **β transitions** (β differs from a neighbour's
//! by more than 0.05), and **the rest** (flat shading and the background).

use glam::DVec3;

use crate::budget::BudgetError;
use crate::mask::BlendLayers;
use crate::scene::{Scene, SceneMatrices};
use crate::shading::{Lights, PixelSample, blend, phong_terms, pixel_samples};

/// One kind of pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Region {
    /// Silhouettes and occlusion edges.
    Edges,
    /// Specular highlights.
    Highlights,
    /// Where β changes: the materials' borders.
    Beta,
    /// Everything else.
    Rest,
}

impl Region {
    /// Every region, in the order splits list them.
    pub const ALL: [Region; 4] = [Region::Edges, Region::Highlights, Region::Beta, Region::Rest];

    /// Its name in reports.
    pub fn label(self) -> &'static str {
        match self {
            Region::Edges => "edges",
            Region::Highlights => "highlights",
            Region::Beta => "β transitions",
            Region::Rest => "rest",
        }
    }
}

/// Each pixel's region in a `width × height` view.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionMap {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major regions, row 0 at the top.
    pub regions: Vec<Region>,
}

/// How much luminance the specular terms must bring for a highlight.
const HIGHLIGHT: f64 = 0.1;
/// How much β must change to a neighbour for a transition.
const BETA_STEP: f64 = 0.05;
/// How many pixels' width apart two neighbours' points must be for an occlusion edge.
const EDGE_PIXELS: f64 = 4.0;

impl RegionMap {
    /// The regions of `scene` seen at `size` (an imported model's from its
    /// triangles, as its reference samples them).
    pub fn of<'a>(scene: &Scene, layers: impl Into<BlendLayers<'a>>, size: (u32, u32)) -> Result<Self, BudgetError> {
        let samples = pixel_samples(scene, layers, size)?;
        let matrices = SceneMatrices::new(scene, f64::from(size.0) / f64::from(size.1));
        let lights = Lights::of(scene);
        let view = |s: &PixelSample| matrices.model_view.transform_point3(s.point.position);
        let pixel = 2.0 * (f64::from(scene.camera.fov_y_deg).to_radians() * 0.5).tan() / f64::from(size.1);
        let (w, h) = (size.0 as usize, size.1 as usize);
        let regions = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                let neighbours = [(x.wrapping_sub(1), y), (x + 1, y), (x, y.wrapping_sub(1)), (x, y + 1)]
                    .into_iter()
                    .filter(|&(nx, ny)| nx < w && ny < h)
                    .map(|(nx, ny)| samples[ny * w + nx].as_ref());
                let Some(here) = &samples[i] else {
                    let edge = neighbours.into_iter().any(|n| n.is_some());
                    return if edge { Region::Edges } else { Region::Rest };
                };
                let p = view(here);
                let reach = EDGE_PIXELS * pixel * p.z.abs().max(1e-9);
                let mut beta_step = 0.0_f64;
                for n in neighbours {
                    let Some(n) = n else { return Region::Edges };
                    if view(n).distance(p) > reach {
                        return Region::Edges;
                    }
                    beta_step = beta_step.max((n.beta - here.beta).abs());
                }
                let terms = phong_terms(&blend(&scene.materials, here.beta), &lights, &here.dirs);
                let specular: DVec3 = terms.specular.iter().take(lights.count).sum();
                if specular.dot(DVec3::new(0.2126, 0.7152, 0.0722)) > HIGHLIGHT {
                    Region::Highlights
                } else if beta_step > BETA_STEP {
                    Region::Beta
                } else {
                    Region::Rest
                }
            })
            .collect();
        Ok(Self { width: size.0, height: size.1, regions })
    }

    /// What each region contributes to the mean of `flip` (one value per
    /// pixel, this map's size), in [`Region::ALL`] order: the parts sum to the mean.
    pub fn split(&self, flip: &[f32]) -> [f32; 4] {
        let n = self.regions.len().max(1) as f64;
        let mut sums = [0f64; 4];
        for (region, value) in self.regions.iter().zip(flip) {
            let k = Region::ALL.iter().position(|r| r == region).unwrap_or(3);
            sums[k] += f64::from(*value);
        }
        sums.map(|s| (s / n) as f32)
    }

    /// The share of the pixels in each region, in [`Region::ALL`] order.
    pub fn shares(&self) -> [f64; 4] {
        let n = self.regions.len().max(1) as f64;
        Region::ALL.map(|r| self.regions.iter().filter(|x| **x == r).count() as f64 / n)
    }
}
