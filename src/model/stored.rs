//! An imported model as a scene holds it: its content, its key (a hash of
//! the content), its bounds, and the drawn mesh last prepared from it. A
//! scene's [`crate::scene::ModelShape`] holds the model itself (no store
//! the process shares): whoever has the scene has its model.

use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::{Arc, Mutex};

use glam::Vec3;

use super::{ModelData, VERTEX_BYTES};
use crate::scene::ModelKey;

/// A drawn mesh prepared from a model: (crease angle's bits, normals
/// flipped) and the mesh.
pub type PreparedMesh = ((u32, bool), Arc<crate::mesh::Mesh>);

/// An imported model as scenes hold it (shared: every scene of a
/// document's history that shows it holds the same one), with what they
/// need of it without the triangles.
#[derive(Debug)]
pub struct StoredModel {
    /// Its key.
    pub key: ModelKey,
    /// The imported surface.
    pub data: ModelData,
    /// Centre of its bounding box (the origin once imported: models are centred).
    pub center: Vec3,
    /// Edge lengths of its bounding box, in the file's units.
    pub size: Vec3,
    /// Radius of the sphere around `center` through the box's corners.
    pub radius: f32,
    /// The drawn mesh last prepared from it, with the crease angle's bits
    /// and whether its normals are flipped (see `geometry::prepared_model_mesh`).
    pub prepared: Mutex<Option<PreparedMesh>>,
}

impl StoredModel {
    /// Bytes it holds.
    pub fn bytes(&self) -> u64 {
        self.data.positions.len() as u64 * VERTEX_BYTES + self.data.indices.len() as u64 * 4
    }
}

impl StoredModel {
    /// The model of `data`, its key and bounds computed (once, on import).
    pub fn new(data: ModelData) -> Self {
        let key = key_of(&data);
        let (lo, hi) = data.bounds();
        let (center, size) = ((lo + hi) * 0.5, hi - lo);
        let radius = ((hi - lo) * 0.5).length();
        Self { key, data, center, size, radius, prepared: Mutex::new(None) }
    }
}

/// The key of `data`: a hash of its triangles and attributes (never 0),
/// with −0 counted as +0 (a node transform turns one into the other).
pub fn key_of(data: &ModelData) -> ModelKey {
    let mut hasher = DefaultHasher::new();
    let mut floats = |values: &[f32]| {
        values.len().hash(&mut hasher);
        for v in values {
            (v + 0.0).to_bits().hash(&mut hasher);
        }
    };
    floats(bytemuck::cast_slice::<Vec3, f32>(&data.positions));
    floats(data.normals.as_deref().map_or(&[], bytemuck::cast_slice::<Vec3, f32>));
    floats(data.tangents.as_deref().map_or(&[], bytemuck::cast_slice::<glam::Vec4, f32>));
    floats(data.uvs.as_deref().map_or(&[], bytemuck::cast_slice::<glam::Vec2, f32>));
    data.indices.hash(&mut hasher);
    ModelKey(hasher.finish().max(1))
}
