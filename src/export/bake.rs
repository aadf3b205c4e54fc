//! The material after the mask, per texel of the surface's own texture
//! space: the untiled (s, t) square the paint layer lives in (the tube's,
//! sphere's and plane's parameter square, a model's texture coordinates or
//! its atlas). The tiled pattern and the normal maps are resolved through
//! the texture matrix into the bake, so a renderer that knows nothing of
//! tiling or β sees the material phongmix shows.
//!
//! **Filtering.** Each bake texel is the box average of the material over
//! its footprint: β is sampled (bilinearly, as the reference samples it) on
//! a k × k grid inside the texel, k per axis chosen so that the grid steps
//! no more than half a pattern texel nor a whole paint-layer texel
//! ([`MAX_SUBSAMPLES`] at most), and averaged. Because the blend is linear in β, the averaged β gives the
//! averaged ambient, diffuse, specular and shininess exactly. Normals are
//! averaged as vectors and renormalized. Where a texel covers more than one
//! whole period of the pattern on an axis, the pattern's own mean along that
//! axis is the limit the average tends to, and is used.

use glam::{DMat3, DVec2, DVec3};
use rayon::prelude::*;

use crate::budget::{self, BudgetError};
use crate::mask::{BlendLayers, MAX_MASK_SIDE, layer_size};
use crate::scene::{MaskFilter, Scene, texture_matrix};
use crate::shading::{BlendedMaterial, blend, normal_map::surface_normal, normal_map::uses_normal_maps};

/// Most subsamples per texel along one axis.
pub const MAX_SUBSAMPLES: u32 = 16;

/// How large a bake is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BakeSize {
    /// From the surface: its paint layer's texel density, raised where the
    /// tiled pattern has finer texels (within [`MAX_MASK_SIDE`]).
    Auto,
    /// This many texels per model unit along the surface.
    TexelsPerUnit(f64),
    /// Exactly this width × height.
    Texels(u32, u32),
}

/// The baked material: β and (where a material has a normal map) the
/// blended tangent-space normal per texel, row 0 at t = 0 (the image's top
/// row, as glTF's texture coordinates read it).
#[derive(Clone, Debug, PartialEq)]
pub struct BakedMaterial {
    /// Texels per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// The scene's two materials, which `beta` blends.
    pub materials: [crate::scene::Material; 2],
    /// Box-filtered β per texel, in [0, 1].
    pub beta: Vec<f32>,
    /// Unit tangent-space normal per texel, +Y along the glTF bitangent
    /// (`normal × tangent · w`): the OpenGL convention. None where neither
    /// material has a normal map (the surface's own normal, +Z).
    pub normal: Option<Vec<[f32; 3]>>,
}

impl BakedMaterial {
    /// The blended material at texel index `i`.
    pub fn material_at(&self, i: usize) -> BlendedMaterial {
        blend(&self.materials, f64::from(self.beta[i]))
    }

    /// The smallest and largest shininess the bake can hold (the two
    /// materials'), the range its 16-bit shininess map spans.
    pub fn shininess_range(&self) -> (f32, f32) {
        let [a, b] = [self.materials[0].shininess, self.materials[1].shininess];
        (a.min(b), a.max(b))
    }

    /// The bake's material bilinearly interpolated at surface coordinate
    /// `uv` (edge texels clamped), and its tangent-space normal (+Z without
    /// a normal map).
    pub fn sample(&self, uv: DVec2) -> (BlendedMaterial, DVec3) {
        let (w, h) = (self.width as usize, self.height as usize);
        let beta = crate::mask::bilinear((self.width, self.height), uv, false, (false, false), |x, y| {
            f64::from(self.beta[y as usize * w + x as usize])
        });
        let normal = match &self.normal {
            Some(normals) => {
                let channel = |k: usize| {
                    crate::mask::bilinear((self.width, self.height), uv, false, (false, false), |x, y| {
                        f64::from(normals[y as usize * w + x as usize][k])
                    })
                };
                DVec3::new(channel(0), channel(1), channel(2)).normalize_or(DVec3::Z)
            }
            None => DVec3::Z,
        };
        debug_assert!(w * h == self.beta.len());
        (blend(&self.materials, beta), normal)
    }
}

/// The width × height a bake of `scene` takes at `size`.
pub fn bake_size(scene: &Scene, layers: BlendLayers<'_>, size: BakeSize) -> (u32, u32) {
    let lengths = crate::geometry::surface_lengths(&scene.shape);
    let cap =
        |texels: f64| if texels.is_finite() { texels.round().clamp(1.0, f64::from(MAX_MASK_SIDE)) as u32 } else { 1 };
    match size {
        BakeSize::Texels(w, h) => (w.clamp(1, MAX_MASK_SIDE), h.clamp(1, MAX_MASK_SIDE)),
        BakeSize::TexelsPerUnit(density) => layer_size(lengths, density),
        BakeSize::Auto => {
            let (w, h) = match layers.paint {
                Some(paint) => (paint.width(), paint.height()),
                None => layer_size(lengths, crate::mask::DEFAULT_DENSITY),
            };
            let [across_u, across_v] = pattern_texels_across(scene, layers);
            (w.max(cap(across_u)), h.max(cap(across_v)))
        }
    }
}

/// How many pattern texels the untiled square spans along u and along v.
fn pattern_texels_across(scene: &Scene, layers: BlendLayers<'_>) -> [f64; 2] {
    let m = texture_matrix(&scene.texture_transform);
    let size = DVec2::new(f64::from(layers.pattern.width()), f64::from(layers.pattern.height()));
    [m.x_axis.truncate(), m.y_axis.truncate()].map(|axis| (axis * size).length())
}

/// Bakes `scene`'s material with `layers` at `width × height`, after asking
/// the memory budget for it.
pub fn bake(scene: &Scene, layers: BlendLayers<'_>, (width, height): (u32, u32)) -> Result<BakedMaterial, BudgetError> {
    let texels = u64::from(width) * u64::from(height);
    let with_normals = uses_normal_maps(scene);
    let per_texel = 4 + if with_normals { 12 } else { 0 };
    budget::check(|| format!("a {width}×{height} material bake"), texels * per_texel)?;
    let texture = texture_matrix(&scene.texture_transform);
    let grid = Subsamples::new(texture, layers, (width, height));
    let addressing = scene.shape.periodic();
    let rows: Vec<(Vec<f32>, Vec<[f32; 3]>)> = (0..height)
        .into_par_iter()
        .map(|y| {
            let mut betas = Vec::with_capacity(width as usize);
            let mut normals = Vec::with_capacity(if with_normals { width as usize } else { 0 });
            for x in 0..width {
                let (mut beta, mut normal) = (0.0, DVec3::ZERO);
                for uv in grid.points(x, y) {
                    let tiled = texture.transform_point2(uv);
                    let b = match grid.pattern_mean {
                        Some(mean) => {
                            layers.painted().map_or(mean, |p| p.over(mean, uv, MaskFilter::Bilinear, addressing))
                        }
                        None => layers.beta(tiled, uv, MaskFilter::Bilinear, addressing),
                    };
                    beta += b;
                    if with_normals {
                        normal += surface_normal(&scene.materials, tiled, b, 1.0, MaskFilter::Bilinear);
                    }
                }
                betas.push((beta / grid.count()) as f32);
                if with_normals {
                    normals.push(normal.normalize_or(DVec3::Z).as_vec3().to_array());
                }
            }
            (betas, normals)
        })
        .collect();
    let (beta, normal): (Vec<Vec<f32>>, Vec<Vec<[f32; 3]>>) = rows.into_iter().unzip();
    Ok(BakedMaterial {
        width,
        height,
        materials: scene.materials.clone(),
        beta: beta.concat(),
        normal: with_normals.then(|| normal.concat()),
    })
}

/// The subsample grid inside each bake texel.
struct Subsamples {
    size: DVec2,
    k: [u32; 2],
    /// The pattern's mean β, where each texel covers whole periods of it.
    pattern_mean: Option<f64>,
}

impl Subsamples {
    /// Enough subsamples per texel along each axis that neither the pattern
    /// (through `texture`), a normal map nor the paint layer is stepped over
    /// by more than half a texel.
    fn new(texture: DMat3, layers: BlendLayers<'_>, (width, height): (u32, u32)) -> Self {
        let size = DVec2::new(f64::from(width), f64::from(height));
        let pattern = DVec2::new(f64::from(layers.pattern.width()), f64::from(layers.pattern.height()));
        let paint = layers.paint.map_or(DVec2::ONE, |p| DVec2::new(f64::from(p.width()), f64::from(p.height())));
        // The footprint's area in pattern periods: several whole periods
        // average to the pattern's mean (the limit a box filter tends to).
        let periods = (texture.x_axis.truncate() / size.x).perp_dot(texture.y_axis.truncate() / size.y).abs();
        let spans = |axis: glam::DVec3, texels: f64| axis.truncate().length() / texels >= 1.0;
        let whole = periods >= 1.0 && spans(texture.x_axis, size.x) && spans(texture.y_axis, size.y);
        let values = layers.pattern.values();
        let pattern_mean =
            whole.then(|| values.iter().map(|&v| f64::from(v)).sum::<f64>() / values.len().max(1) as f64);
        let steps = |axis: glam::DVec3, paint_texels: f64, bake_texels: f64| {
            let pattern_texels = if whole { 0.0 } else { (axis.truncate() * pattern).length() };
            ((2.0 * pattern_texels).max(paint_texels) / bake_texels).ceil().clamp(1.0, f64::from(MAX_SUBSAMPLES)) as u32
        };
        let k = [steps(texture.x_axis, paint.x, size.x), steps(texture.y_axis, paint.y, size.y)];
        Self { size, k, pattern_mean }
    }

    /// Subsamples per texel.
    fn count(&self) -> f64 {
        f64::from(self.k[0] * self.k[1])
    }

    /// The surface coordinates of texel (x, y)'s subsamples.
    fn points(&self, x: u32, y: u32) -> impl Iterator<Item = DVec2> + '_ {
        let [kx, ky] = self.k;
        (0..ky).flat_map(move |j| {
            (0..kx).map(move |i| {
                let at = DVec2::new(
                    f64::from(x) + (f64::from(i) + 0.5) / f64::from(kx),
                    f64::from(y) + (f64::from(j) + 0.5) / f64::from(ky),
                );
                at / self.size
            })
        })
    }
}
