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
    /// `vertexTangent`, unit, perpendicular to the normal (along ∂P/∂u).
    pub tangents: Vec<Vec3>,
    /// Per vertex, the sign that turns `normal × tangent` into the
    /// normal map's +Y (green) axis: +1 where `normal × tangent` points up
    /// the texture (toward −v, as images are stored top row first), −1
    /// where the texture is mirrored there (glTF's `TANGENT.w`). The tube,
    /// sphere and plane are +1 everywhere; a model's comes from MikkTSpace
    /// or its file.
    pub handedness: Vec<f32>,
    /// `vertexTexCoord`: exactly `(i/N, j/M)`.
    pub uvs: Vec<Vec2>,
    /// Triangle list over the grid cells (drawn without face culling).
    pub indices: Vec<u32>,
    /// Grid resolution `(N, M)` the mesh was built at.
    pub resolution: (u32, u32),
}
