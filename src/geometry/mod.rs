//! Curves, frames and the (N + 1) × (M + 1) grid meshes of the tube, sphere
//! and plane. Pure math: the same surface functions feed the GPU mesh and the
//! CPU reference.
//!
//! The curve, frame and grid formulas are specified in `docs/ARCHITECTURE.md` §3.

pub mod auto;
mod curve;
mod faces;
mod frame;
mod grouping;
mod mesh;
mod mesh_cache;
mod mikktspace;
mod model_atlas;
mod model_import;
mod model_mesh;
pub mod model_samples;
mod model_tangents;
mod occlusion;
mod paint_space;
mod pick;
mod pick_bvh;
mod plane;
mod rmf;
mod sphere;
mod surface_kind;
mod tube;
mod view_clip;

pub use crate::model::StoredModel;
pub use crate::scene::DEFAULT_CREASE_DEG;
pub use curve::ToroidalSpiral;
pub use faces::face_texels;
pub use frame::{Frame, any_perpendicular, frenet_frame};
pub use mesh::{Mesh, grid_indices};
pub use mesh_cache::{BACKGROUND_BUILD_VERTICES, MeshCache, ShapeMesh};
pub use model_atlas::{CHART_CHECK_TRIANGLES, UvCoverage, model_atlas, rasterize_uvs, triangle_texels, uv_one_to_one};
pub use model_import::{adopt_model, import_model};
pub use model_mesh::{
    derivation_bytes, flip_facing, inward_share, is_prepared, model_mesh, prepared_model_mesh,
    prepared_model_mesh_facing,
};
pub use model_tangents::{face_average_tangents, mikk_tangents, uses_mikktspace};
pub use occlusion::{generator_field, occlusion_field};
pub use paint_space::{
    MAX_DEFAULT_TEXELS, SurfaceLengths, capped_layer_size, default_paint_layer_size, paint_layer_size, surface_atlas,
    surface_atlas_sized, surface_lengths,
};
pub use pick::{PickHit, PickIndex, Ray, pick};
pub use pick_bvh::TriangleBvh;
pub use rmf::{CurveFrames, angle_between, frenet_degenerates, rotation_minimizing_normals};
pub use surface_kind::{SurfaceKind, surface_of};
pub use view_clip::{clip_to_view, needs_view_clip};

use glam::{DVec2, DVec3};

use crate::scene::Shape;

/// The exact surface at one parameter point, in model space, f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// Position on the surface.
    pub position: DVec3,
    /// Unit outward normal.
    pub normal: DVec3,
    /// Unit tangent (the seed's `vertexTangent`), perpendicular to `normal`.
    pub tangent: DVec3,
}

/// The bitangent sign of every parametric surface (tube, sphere, plane):
/// `normal × tangent` points toward −v, up the texture as images are
/// stored, so a normal map's green axis is the seed's bitangent (see
/// [`Mesh::handedness`]; a test checks it against the exact surfaces).
pub const PARAMETRIC_HANDEDNESS: f64 = 1.0;

/// Vertices the mesh of `shape` has: (N + 1)(M + 1) on a grid; for a model
/// its corners (the most derived normals and the box projection can split to).
pub fn vertex_estimate(shape: &Shape) -> u64 {
    surface_of(shape).vertex_count()
}

/// Asks the memory budget for the mesh of `shape`: its CPU copy and the
/// GPU's, and once what building it needs beside them (a model's
/// derivation, which the GPU never holds).
pub fn check_mesh_budget(shape: &Shape) -> Result<(), crate::budget::BudgetError> {
    let surface = surface_of(shape);
    let needed = surface.mesh_bytes().saturating_mul(2).saturating_add(surface.mesh_work_bytes());
    crate::budget::check(|| surface.mesh_name(), needed)
}

/// Builds the mesh of `shape` at its own resolution.
pub fn build(shape: &Shape) -> Mesh {
    build_reusing(shape, None)
}

/// [`build`] into the arrays of a mesh no longer needed (`spare`): their
/// memory is already mapped, so a rebuild writes without page faults
/// (fresh arrays of a 16384 × 128 tube cost ~47k faults), and a spare of
/// the same grid keeps its index list, which depends on the grid alone.
pub fn build_reusing(shape: &Shape, spare: Option<Mesh>) -> Mesh {
    surface_of(shape).mesh(spare)
}

/// [`build_reusing`], shared: an imported model's drawn mesh is the one its
/// model prepared (one copy on the CPU for the renderer, picking and the
/// paint atlas), a grid's is built.
pub fn build_shared(shape: &Shape, spare: Option<Mesh>) -> std::sync::Arc<Mesh> {
    surface_of(shape).shared_mesh(spare)
}

/// The exact surface of a shape, with what evaluating it needs precomputed
/// (the tube's frame table), for evaluating many points.
#[derive(Clone, Debug)]
pub struct Surface {
    shape: Shape,
    frames: Option<CurveFrames>,
}

impl Surface {
    /// Prepares `shape` for evaluation.
    pub fn new(shape: &Shape) -> Self {
        let frames = match shape {
            Shape::Tube(t) => Some(CurveFrames::new(t)),
            _ => None,
        };
        Self { shape: shape.clone(), frames }
    }

    /// The exact surface at texcoord `uv` ∈ [0, 1]².
    ///
    /// `uv` is the same `(i/N, j/M)` parameter the mesh vertices carry, so a point
    /// interpolated on a mesh triangle maps back onto the true surface. An
    /// imported model has no parametric surface: its point is the origin,
    /// facing +Z (callers shade models from their triangles instead).
    pub fn eval(&self, uv: DVec2) -> SurfacePoint {
        match (&self.shape, &self.frames) {
            (Shape::Tube(t), Some(frames)) => tube::eval(t, frames, uv),
            (Shape::Tube(t), None) => tube::eval(t, &CurveFrames::new(t), uv),
            (Shape::Sphere(s), _) => sphere::eval(s, uv),
            (Shape::Plane(p), _) => plane::eval(p, uv),
            (Shape::Model(_), _) => SurfacePoint { position: DVec3::ZERO, normal: DVec3::Z, tangent: DVec3::X },
        }
    }
}

/// Evaluates the exact surface of `shape` at `uv` (one point; for many, use [`Surface`]).
pub fn eval(shape: &Shape, uv: DVec2) -> SurfacePoint {
    Surface::new(shape).eval(uv)
}
