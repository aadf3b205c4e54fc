//! Where imported models live while scenes refer to them.
//!
//! A [`crate::scene::Shape::Model`] stays a small `Copy` value (like the
//! parametric shapes): it names its model by a [`ModelKey`], the hash of the
//! model's content, and everything that needs the triangles (the mesh
//! build, the reference, picking) looks the key up here. The same content
//! imported twice gets the same key. The store keeps the models used most
//! recently up to a quarter of the memory budget (the latest always), so an
//! undo back to a model imported earlier still finds it.

use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::{Arc, Mutex, MutexGuard};

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::{ModelData, VERTEX_BYTES};
use crate::budget;

/// The content hash a scene names its model by; 0 names none.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ModelKey(pub u64);

/// A model in the store, with what scenes need of it without the triangles.
#[derive(Debug)]
pub struct StoredModel {
    /// Its key.
    pub key: ModelKey,
    /// The imported surface.
    pub data: ModelData,
    /// Centre of its bounding box.
    pub center: Vec3,
    /// Radius of the sphere around `center` through the box's corners.
    pub radius: f32,
}

impl StoredModel {
    /// Bytes it holds.
    pub fn bytes(&self) -> u64 {
        self.data.positions.len() as u64 * VERTEX_BYTES + self.data.indices.len() as u64 * 4
    }
}

static STORE: Mutex<Vec<Arc<StoredModel>>> = Mutex::new(Vec::new());

fn store() -> MutexGuard<'static, Vec<Arc<StoredModel>>> {
    STORE.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The key of `data`: a hash of its triangles and attributes (never 0).
pub fn key_of(data: &ModelData) -> ModelKey {
    let mut hasher = DefaultHasher::new();
    bytemuck::cast_slice::<Vec3, u8>(&data.positions).hash(&mut hasher);
    data.normals.as_deref().map(bytemuck::cast_slice::<Vec3, u8>).hash(&mut hasher);
    data.tangents.as_deref().map(bytemuck::cast_slice::<Vec3, u8>).hash(&mut hasher);
    data.uvs.as_deref().map(bytemuck::cast_slice::<glam::Vec2, u8>).hash(&mut hasher);
    data.indices.hash(&mut hasher);
    ModelKey(hasher.finish().max(1))
}

/// Puts `data` in the store (or finds the same content there) and returns it.
pub fn insert(data: ModelData) -> Arc<StoredModel> {
    let key = key_of(&data);
    if let Some(found) = get(key) {
        return found;
    }
    let (lo, hi) = data.bounds();
    let center = (lo + hi) * 0.5;
    let radius = ((hi - lo) * 0.5).length();
    let model = Arc::new(StoredModel { key, data, center, radius });
    let mut models = store();
    models.push(Arc::clone(&model));
    evict(&mut models);
    model
}

/// The model of `key`, if the store has it (it becomes the most recent).
pub fn get(key: ModelKey) -> Option<Arc<StoredModel>> {
    let mut models = store();
    let at = models.iter().position(|m| m.key == key)?;
    let model = models.remove(at);
    models.push(Arc::clone(&model));
    Some(model)
}

/// Drops the least recent models until the rest fit a quarter of the budget.
fn evict(models: &mut Vec<Arc<StoredModel>>) {
    let allowance = budget::limit() / 4;
    while models.len() > 1 && models.iter().map(|m| m.bytes()).sum::<u64>() > allowance {
        models.remove(0);
    }
}
