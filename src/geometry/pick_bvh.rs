//! Picking on an arbitrary triangle mesh (an imported model): a binary BVH
//! (`obvhs`: PLOC build at its fastest settings, on all cores) finds the
//! triangles a ray may hit; each is then tested in f64 as the grid index
//! tests its rows, so both indices answer the same hit for the same triangle.

use obvhs::aabb::Aabb;
use obvhs::bvh2::Bvh2;
use obvhs::ploc::{PlocBuilder, PlocSearchDistance, SortPrecision};
use obvhs::ray::{Ray as BvhRay, RayHit};

use super::Mesh;
use super::pick::{Best, Ray, intersect};

/// A BVH over a mesh's triangles.
pub struct TriangleBvh {
    bvh: Bvh2,
}

impl std::fmt::Debug for TriangleBvh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "TriangleBvh({} nodes)", self.bvh.nodes.len())
    }
}

fn vec3a(v: glam::Vec3) -> obvhs_glam::Vec3A {
    obvhs_glam::Vec3A::new(v.x, v.y, v.z)
}

impl TriangleBvh {
    /// Builds the BVH of `mesh`'s triangles.
    pub fn new(mesh: &Mesh) -> Self {
        use rayon::prelude::*;
        // Each triangle's box, not the triangle: the build reads only boxes,
        // and a third less memory to fill is a third fewer page faults.
        let triangles: Vec<Aabb> = mesh
            .indices
            .par_chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| mesh.positions[i as usize]);
                Aabb::new(vec3a(a.min(b).min(c)), vec3a(a.max(b).max(c)))
            })
            .collect();
        // A binary BVH straight from PLOC: picking traces a few rays per
        // stroke, so the wide BVH's conversion (most of its build time) and
        // the reinsertion pass would cost more than they save.
        let bvh = if triangles.is_empty() {
            Bvh2::default()
        } else {
            let indices = (0..triangles.len() as u32).collect();
            PlocBuilder::with_capacity(triangles.len()).build(
                PlocSearchDistance::Minimum,
                &triangles,
                indices,
                SortPrecision::U64,
                0,
            )
        };
        Self { bvh }
    }

    /// The nearest triangle `ray` hits: (t, corners, u, v) as [`intersect`] gives them.
    pub(super) fn nearest(&self, mesh: &Mesh, ray: &Ray) -> Best {
        if self.bvh.nodes.is_empty() {
            return None;
        }
        // A unit direction (obvhs clamps components near zero, so their
        // scale matters), with −0 made +0 (its sign must agree with the
        // inverse obvhs computes); its t is ours times the direction's length.
        let scale = ray.direction.length();
        let d = (ray.direction / scale).as_vec3() + glam::Vec3::ZERO;
        let bvh_ray = BvhRay::new_inf(vec3a(ray.origin.as_vec3()), vec3a(d));
        let mut best: Best = None;
        let mut hit = RayHit::none();
        self.bvh.ray_traverse(bvh_ray, &mut hit, |_, id| {
            let triangle = self.bvh.primitive_indices[id] as usize;
            let corners = [0, 1, 2].map(|k| mesh.indices[triangle * 3 + k]);
            let [a, b, c] = corners.map(|i| mesh.positions[i as usize].as_dvec3());
            match intersect(ray, a, b, c) {
                Some((t, u, v)) => {
                    if best.is_none_or(|(bt, ..)| t < bt) {
                        best = Some((t, corners, u, v));
                    }
                    // Widened a hair so f32 rounding never prunes the f64 hit's own box.
                    (t * scale * (1.0 + 1e-6)) as f32
                }
                None => f32::INFINITY,
            }
        });
        best
    }

    /// Whether `ray` meets any triangle at a parameter in (`t_min`, `t_max`)
    /// (the shadow test: stops at the first such hit).
    pub fn occluded(&self, mesh: &Mesh, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        if self.bvh.nodes.is_empty() {
            return false;
        }
        let scale = ray.direction.length();
        let d = (ray.direction / scale).as_vec3() + glam::Vec3::ZERO;
        let bvh_ray = BvhRay::new(vec3a(ray.origin.as_vec3()), vec3a(d), 0.0, (t_max * scale * (1.0 + 1e-6)) as f32);
        let missed = self.bvh.ray_traverse_miss(bvh_ray, |_, id| {
            let triangle = self.bvh.primitive_indices[id] as usize;
            let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[mesh.indices[triangle * 3 + k] as usize].as_dvec3());
            let hits = intersect(ray, a, b, c).is_some_and(|(t, ..)| t > t_min && t < t_max);
            // Any hit in range ends the walk (0 is nearer than every limit).
            if hits { 0.0 } else { f32::INFINITY }
        });
        !missed
    }
}
