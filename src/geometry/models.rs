//! Where imported models live while scenes refer to them (`geometry::models`).
//!
//! A [`crate::scene::Shape::Model`] stays a small `Copy` value (like the
//! parametric shapes): it names its model by a [`ModelKey`], the hash of the
//! model's content, and everything that needs the triangles (the mesh
//! build, the reference, picking) looks the key up here. The same content
//! imported twice gets the same key. A model stays findable while anything
//! holds it (a document keeps every model its history names), and the store
//! itself keeps the ones used most recently up to a quarter of the memory
//! budget (the latest always).

use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::{Arc, Mutex, MutexGuard, Weak};

use glam::Vec3;

use crate::budget;
use crate::model::{ModelData, VERTEX_BYTES};
use crate::scene::{ModelKey, ModelShape};

/// A model in the store, with what scenes need of it without the triangles.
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
    /// (see `geometry::prepared_model_mesh`).
    pub prepared: Mutex<Option<(u32, Arc<super::Mesh>)>>,
}

impl StoredModel {
    /// The shape that shades it, with the default crease angle.
    pub fn shape(&self) -> ModelShape {
        ModelShape { key: self.key, radius: self.radius, ..ModelShape::default() }
    }

    /// Bytes it holds.
    pub fn bytes(&self) -> u64 {
        self.data.positions.len() as u64 * VERTEX_BYTES + self.data.indices.len() as u64 * 4
    }
}

/// Every model still held somewhere, and the recent ones the store holds itself.
#[derive(Default)]
struct Store {
    known: Vec<Weak<StoredModel>>,
    recent: Vec<Arc<StoredModel>>,
}

static STORE: Mutex<Store> = Mutex::new(Store { known: Vec::new(), recent: Vec::new() });

fn store() -> MutexGuard<'static, Store> {
    STORE.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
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
    floats(data.tangents.as_deref().map_or(&[], bytemuck::cast_slice::<Vec3, f32>));
    floats(data.uvs.as_deref().map_or(&[], bytemuck::cast_slice::<glam::Vec2, f32>));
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
    let size = hi - lo;
    let model = Arc::new(StoredModel { key, data, center, size, radius, prepared: Mutex::new(None) });
    let mut store = store();
    store.known.retain(|m| m.strong_count() > 0);
    store.known.push(Arc::downgrade(&model));
    store.touch(&model);
    model
}

/// The model of `key`, if anything still holds it (it becomes the most recent).
pub fn get(key: ModelKey) -> Option<Arc<StoredModel>> {
    let mut store = store();
    let model = store.known.iter().filter_map(Weak::upgrade).find(|m| m.key == key)?;
    store.touch(&model);
    Some(model)
}

impl Store {
    /// Makes `model` the most recent, then drops the least recent until the
    /// rest fit a quarter of the budget.
    fn touch(&mut self, model: &Arc<StoredModel>) {
        if self.recent.last().is_some_and(|m| Arc::ptr_eq(m, model)) {
            return;
        }
        self.recent.retain(|m| !Arc::ptr_eq(m, model));
        self.recent.push(Arc::clone(model));
        let allowance = budget::limit() / 4;
        while self.recent.len() > 1 && self.recent.iter().map(|m| m.bytes()).sum::<u64>() > allowance {
            self.recent.remove(0);
        }
    }
}
