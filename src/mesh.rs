//! The one mesh type every surface becomes — a parametric shape's grid or
//! an imported model's triangles — with the seed's vertex attributes. Its
//! builders live in `geometry`; the type sits below both `geometry` and
//! `model`, so an imported model can keep its drawn mesh.

use glam::{Vec2, Vec3};

/// Vertex attributes in separate streams (one GPU buffer each), plus u32 indices.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// `vertexPosition`, model space.
    pub positions: Vec<Vec3>,
    /// `vertexNormal`, unit.
    pub normals: Vec<Vec3>,
    /// `vertexTangent`, unit, perpendicular to the normal.
    pub tangents: Vec<Vec3>,
    /// `vertexTexCoord`: exactly `(i/N, j/M)`.
    pub uvs: Vec<Vec2>,
    /// Triangle list over the grid cells (drawn without face culling).
    pub indices: Vec<u32>,
    /// Grid resolution `(N, M)` the mesh was built at.
    pub resolution: (u32, u32),
}
