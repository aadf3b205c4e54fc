//! The f64 reference of per-vertex (Gouraud) two-material lighting: both
//! materials lit at every grid vertex of the exact surface, interpolated
//! across each triangle of the grid as the GPU interpolates its varyings
//! (perspective-correct, which the interpolated surface parameter already
//! is), then mixed by β at the fragment.

use glam::{DVec2, DVec3};

use super::phong::{BlendedMaterial, Lights, phong};
use super::shadows::{ShadowRays, lit_stage};
use crate::geometry::Surface;
use crate::scene::{Scene, SceneMatrices};

/// Both materials' lit colours at each vertex of an (N + 1) × (M + 1) grid.
pub struct VertexColors {
    n: u32,
    m: u32,
    colors: Vec<[DVec3; 2]>,
}

impl VertexColors {
    /// Lights both materials of `scene` at every vertex of its `n × m` grid
    /// (each light's shadow, where `rays` casts them, taken at the vertex as
    /// the GPU takes it).
    pub fn new(
        scene: &Scene,
        matrices: &SceneMatrices,
        lights: &Lights,
        rays: Option<&ShadowRays>,
        (n, m): (u32, u32),
    ) -> Self {
        let surface = Surface::new(&scene.shape.clone().with_resolution(n, m));
        let materials: [BlendedMaterial; 2] = [(&scene.materials[0]).into(), (&scene.materials[1]).into()];
        let colors = (0..=n)
            .flat_map(|i| (0..=m).map(move |j| DVec2::new(f64::from(i) / f64::from(n), f64::from(j) / f64::from(m))))
            .map(|uv| {
                let dirs = lit_stage(matrices, rays, &surface.eval(uv));
                materials.each_ref().map(|material| phong(material, lights, &dirs))
            })
            .collect();
        Self { n, m, colors }
    }

    /// The interpolated colours at surface parameter `uv`, in the triangle of
    /// the grid cell that holds it (cells split as `grid_indices` splits them:
    /// (0,0)-(1,0)-(0,1) and (0,1)-(1,0)-(1,1)).
    pub fn at(&self, uv: DVec2) -> [DVec3; 2] {
        let (fi, fj) = (uv.x.clamp(0.0, 1.0) * f64::from(self.n), uv.y.clamp(0.0, 1.0) * f64::from(self.m));
        let (i, j) = ((fi.floor() as u32).min(self.n - 1), (fj.floor() as u32).min(self.m - 1));
        let (s, t) = (fi - f64::from(i), fj - f64::from(j));
        let corner = |di: u32, dj: u32| self.colors[((i + di) * (self.m + 1) + j + dj) as usize];
        let weighted = if s + t <= 1.0 {
            [(corner(0, 0), 1.0 - s - t), (corner(1, 0), s), (corner(0, 1), t)]
        } else {
            [(corner(1, 1), s + t - 1.0), (corner(1, 0), 1.0 - t), (corner(0, 1), 1.0 - s)]
        };
        [0, 1].map(|k| weighted.iter().map(|(c, w)| c[k] * *w).sum())
    }
}
