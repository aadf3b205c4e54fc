//! The one interface every surface phongmix shades provides — the
//! parametric grid shapes (tube, sphere, plane) and an imported triangle
//! mesh alike — covering what the renderer, picking, the f64 reference, the
//! paint layer and the quality ladder need of it (after pbrt-v4's `Shape`:
//! the callers ask the surface, not its kind). [`surface_of`] hands out the
//! one a [`Shape`] holds; the free functions of `geometry` delegate to it.

use super::auto::ViewSample;
use super::{Mesh, PickIndex, Surface, plane, prepared_model_mesh_facing, sphere, tube};
use crate::budget::BudgetError;
use crate::mask::SurfaceAtlas;
use crate::scene::{ModelShape, Shape};

/// What a surface provides.
pub trait SurfaceKind {
    /// The mesh the GPU draws and picking tests, written into `spare`'s
    /// arrays when given (see `geometry::build_reusing`).
    fn mesh(&self, spare: Option<Mesh>) -> Mesh;
    /// The same mesh, shared: a model's is the one prepared once from it
    /// (not a copy), a grid's a fresh one.
    fn shared_mesh(&self, spare: Option<Mesh>) -> std::sync::Arc<Mesh> {
        std::sync::Arc::new(self.mesh(spare))
    }
    /// Vertices that mesh has (for a model: at most, before it is built).
    fn vertex_count(&self) -> u64;
    /// Bytes that mesh takes on the CPU (the GPU holds a copy of the same size).
    fn mesh_bytes(&self) -> u64;
    /// Bytes building that mesh needs for a while beside it, on the CPU
    /// alone (a model's derivation of normals and tangents); 0 where
    /// nothing is derived.
    fn mesh_work_bytes(&self) -> u64 {
        0
    }
    /// What the memory budget's message calls the mesh.
    fn mesh_name(&self) -> String;
    /// The exact surface behind the mesh, which the reference shades and the
    /// geometric error measures against; None for a triangle mesh, which is
    /// its own surface (the reference shades its triangles).
    fn exact(&self) -> Option<Surface>;
    /// The longest row and column of the texture square on the surface
    /// (model units): what a paint layer with square texels is sized by.
    fn paint_lengths(&self) -> (f64, f64);
    /// Positions at the texel centres of a `width × height` paint layer.
    fn paint_atlas(&self, width: u32, height: u32) -> Result<SurfaceAtlas, BudgetError>;
    /// The grids the quality ladder's tessellation levels try, coarse to
    /// fine; empty where tessellation does not apply.
    fn tessellation_levels(&self) -> Vec<(u32, u32)>;
    /// The index that makes picking on `mesh` fast.
    fn pick_index(&self, mesh: &Mesh) -> PickIndex;
    /// Whether one part of the surface can hide another from a light: false
    /// only where that never happens whatever the light (a convex or a flat
    /// surface); conservatively true for any other.
    fn self_shadows(&self) -> bool;
    /// The triangles the f64 reference casts shadow rays against: a mesh
    /// finer than any the ladder draws for a grid shape, the model itself.
    fn occluder_mesh(&self) -> std::sync::Arc<Mesh> {
        self.shared_mesh(None)
    }
    /// Bytes the occluder mesh and its BVH take, asked of the budget first.
    fn occluder_bytes(&self) -> u64 {
        // A model's vertex count is its corner count: three per triangle.
        let triangles = self.vertex_count() / 3;
        let mesh = self.mesh_bytes().saturating_add(self.mesh_work_bytes());
        mesh.saturating_add(triangles.saturating_mul(BVH_BYTES_PER_TRIANGLE))
    }
    /// Points of the surface the Auto planner projects (see `geometry::auto`):
    /// a grid over texture space on an exact surface, the triangles of a mesh.
    fn view_samples(&self) -> Vec<ViewSample>;
}

/// The surface `shape` holds.
pub fn surface_of(shape: &Shape) -> Box<dyn SurfaceKind> {
    match shape {
        Shape::Model(model) => Box::new(TriangleSurface(model.clone())),
        _ => Box::new(GridSurface(shape.clone())),
    }
}

/// What the shadow rays' BVH holds per triangle (its triangle, index and
/// share of the nodes), for the budget.
const BVH_BYTES_PER_TRIANGLE: u64 = 48 + 4 + 64;

/// A parametric shape: an exact surface and its (N + 1) × (M + 1) grid.
struct GridSurface(Shape);

impl GridSurface {
    /// The grid the shadow rays test: 4 × finer than the shape's, within 512…4096 × 64…128.
    fn occluder_shape(&self) -> Shape {
        let (n, m) = self.0.resolution();
        self.0.clone().with_resolution(n.saturating_mul(4).clamp(512, 4096), m.saturating_mul(4).clamp(64, 128))
    }
}

impl SurfaceKind for GridSurface {
    fn mesh(&self, spare: Option<Mesh>) -> Mesh {
        match &self.0 {
            Shape::Tube(t) => tube::mesh(t, spare),
            Shape::Sphere(s) => sphere::mesh(s, spare),
            Shape::Plane(p) => plane::mesh(p, spare),
            Shape::Model(m) => TriangleSurface(m.clone()).mesh(spare),
        }
    }

    fn vertex_count(&self) -> u64 {
        let (n, m) = self.0.resolution();
        (u64::from(n) + 1) * (u64::from(m) + 1)
    }

    fn mesh_bytes(&self) -> u64 {
        let (n, m) = self.0.resolution();
        let cells = u64::from(n) * u64::from(m);
        self.vertex_count().saturating_mul(crate::model::VERTEX_BYTES).saturating_add(cells.saturating_mul(6 * 4))
    }

    fn mesh_name(&self) -> String {
        let (n, m) = self.0.resolution();
        format!("a {n}×{m} mesh")
    }

    fn exact(&self) -> Option<Surface> {
        Some(Surface::new(&self.0))
    }

    fn paint_lengths(&self) -> (f64, f64) {
        super::paint_space::grid_lengths(&Surface::new(&self.0))
    }

    fn paint_atlas(&self, width: u32, height: u32) -> Result<SurfaceAtlas, BudgetError> {
        let surface = Surface::new(&self.0);
        Ok(SurfaceAtlas::new(width, height, self.0.periodic(), |uv| surface.eval(uv).position))
    }

    fn tessellation_levels(&self) -> Vec<(u32, u32)> {
        match self.0 {
            Shape::Tube(_) => vec![(64, 8), (128, 12), (256, 16), (600, 32), (1024, 32), (2048, 48), (4096, 64)],
            Shape::Sphere(_) => vec![(12, 6), (24, 12), (48, 24), (96, 48), (192, 96), (384, 192)],
            Shape::Plane(_) => vec![(1, 1), (4, 4), (16, 16), (64, 64)],
            Shape::Model(_) => Vec::new(),
        }
    }

    fn pick_index(&self, mesh: &Mesh) -> PickIndex {
        PickIndex::rows(mesh)
    }

    fn self_shadows(&self) -> bool {
        // A sphere is convex and a plane flat (under any model scale too):
        // a ray toward a light from a point that faces it meets nothing.
        matches!(self.0, Shape::Tube(_))
    }

    fn occluder_mesh(&self) -> std::sync::Arc<Mesh> {
        std::sync::Arc::new(Self(self.occluder_shape()).mesh(None))
    }

    fn occluder_bytes(&self) -> u64 {
        let fine = Self(self.occluder_shape());
        let (n, m) = fine.0.resolution();
        let triangles = 2 * u64::from(n) * u64::from(m);
        fine.mesh_bytes().saturating_add(triangles.saturating_mul(BVH_BYTES_PER_TRIANGLE))
    }

    fn view_samples(&self) -> Vec<ViewSample> {
        // Dense enough along the tube's curve to follow its curvature's
        // lobes, and on the sphere to reach near the poles.
        let (columns, rows) = match self.0 {
            Shape::Tube(_) => (512, 16),
            Shape::Sphere(_) => (128, 64),
            _ => (8, 8),
        };
        super::auto::samples::surface_samples(&Surface::new(&self.0), columns, rows)
    }
}

/// An imported model: its triangles are the surface.
struct TriangleSurface(ModelShape);

impl TriangleSurface {
    fn stored(&self) -> Option<std::sync::Arc<crate::model::StoredModel>> {
        self.0.model.get().cloned()
    }

    /// The model's drawn mesh at this shape's crease angle and facing.
    fn prepared(&self) -> Option<std::sync::Arc<Mesh>> {
        let stored = self.stored()?;
        prepared_model_mesh_facing(&stored, self.0.crease_angle_deg, self.0.flip_normals).ok()
    }
}

impl SurfaceKind for TriangleSurface {
    fn shared_mesh(&self, _spare: Option<Mesh>) -> std::sync::Arc<Mesh> {
        // A shape without its model (no file loaded) draws nothing; so does
        // one whose derivation the budget refused (the mesh cache asked the
        // same bytes through `mesh_work_bytes` first and reported the refusal).
        self.prepared().unwrap_or_default()
    }

    fn mesh(&self, _spare: Option<Mesh>) -> Mesh {
        self.prepared().map(|mesh| (*mesh).clone()).unwrap_or_default()
    }

    fn vertex_count(&self) -> u64 {
        // Derived normals and the box projection split vertices: at most one per corner.
        self.stored().map_or(0, |m| m.data.indices.len() as u64)
    }

    fn mesh_bytes(&self) -> u64 {
        let Some(stored) = self.stored() else { return 0 };
        let triangles = stored.data.triangle_count() as u64;
        self.vertex_count() * crate::model::VERTEX_BYTES + triangles * 12
    }

    fn mesh_work_bytes(&self) -> u64 {
        let Some(stored) = self.stored() else { return 0 };
        // A crease angle or facing not prepared yet is derived first.
        let derived = !super::is_prepared(&stored, self.0.crease_angle_deg, self.0.flip_normals);
        if derived { super::derivation_bytes(&stored.data) } else { 0 }
    }

    fn mesh_name(&self) -> String {
        "the imported model's mesh".to_owned()
    }

    fn exact(&self) -> Option<Surface> {
        None
    }

    fn paint_lengths(&self) -> (f64, f64) {
        self.stored().map_or((1.0, 1.0), |m| super::paint_space::model_lengths(&m.data))
    }

    fn paint_atlas(&self, width: u32, height: u32) -> Result<SurfaceAtlas, BudgetError> {
        let Some(stored) = self.stored() else {
            return Ok(SurfaceAtlas::from_texels(width, height, &vec![None; width as usize * height as usize]));
        };
        let mesh = prepared_model_mesh_facing(&stored, self.0.crease_angle_deg, self.0.flip_normals)?;
        super::model_atlas(&mesh, width, height).map(|(atlas, _)| atlas)
    }

    fn tessellation_levels(&self) -> Vec<(u32, u32)> {
        Vec::new()
    }

    fn self_shadows(&self) -> bool {
        // Conservatively: a model may fold over itself.
        true
    }

    fn pick_index(&self, mesh: &Mesh) -> PickIndex {
        PickIndex::Triangles(Box::new(super::TriangleBvh::new(mesh)))
    }

    fn view_samples(&self) -> Vec<ViewSample> {
        self.prepared().map_or_else(Vec::new, |mesh| super::auto::samples::triangle_samples(&mesh))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::ShapeKind;

    #[test]
    fn grids_and_a_triangle_mesh_answer_the_same_interface() {
        let model = crate::geometry::adopt_model(crate::geometry::model_samples::rounded_box(1.0, 0.2, 4));
        let shapes = ShapeKind::ALL
            .map(Shape::default_of)
            .into_iter()
            .chain([Shape::Model(crate::scene::ModelShape::of(&model))]);
        for shape in shapes {
            let surface = surface_of(&shape);
            let mesh = surface.mesh(None);
            let parametric = shape.is_parametric();
            assert!(mesh.triangle_count() > 0, "{shape:?}");
            if parametric {
                assert_eq!(mesh.vertex_count() as u64, surface.vertex_count(), "{shape:?}");
            } else {
                assert!(mesh.vertex_count() as u64 <= surface.vertex_count(), "an upper bound: {shape:?}");
            }
            assert_eq!(surface.exact().is_some(), parametric, "only a grid shape has an exact surface");
            assert_eq!(!surface.tessellation_levels().is_empty(), parametric, "tessellation applies to grids");
            assert_eq!(
                matches!(surface.pick_index(&mesh), PickIndex::Rows(_)),
                parametric,
                "rows for grids, a BVH else"
            );
            let (row, column) = surface.paint_lengths();
            assert!(row > 0.0 && column > 0.0 && row.is_finite() && column.is_finite(), "{shape:?}");
            let atlas = surface.paint_atlas(64, 32).unwrap();
            assert!(atlas.texel_size() > 0.0, "{shape:?}");
        }
    }
}
