//! One mesh per shape, built once per shape change and shared through an
//! `Arc` by everything that needs it: the renderer's upload and the
//! editor's picking (whose index is built from the same mesh, once, on the
//! first pick).

use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use super::{Mesh, PickIndex, build, check_mesh_budget};
use crate::budget::BudgetError;
use crate::scene::Shape;

/// A shape's mesh with its pick index (built on first use).
#[derive(Debug)]
pub struct ShapeMesh {
    /// The shape it was built from.
    pub shape: Shape,
    /// The mesh.
    pub mesh: Mesh,
    pick: OnceLock<PickIndex>,
}

impl ShapeMesh {
    /// The index picking uses, built from this mesh the first time it is asked for.
    pub fn pick_index(&self) -> &PickIndex {
        self.pick.get_or_init(|| PickIndex::new(&self.mesh))
    }
}

/// The current shape's mesh, rebuilt only when the shape changes.
#[derive(Debug, Default)]
pub struct MeshCache {
    current: Option<Arc<ShapeMesh>>,
    builds: u64,
    last_build: Duration,
}

impl MeshCache {
    /// The mesh of `shape`: the cached one, or a new build (after asking the
    /// memory budget) that replaces it.
    pub fn get(&mut self, shape: &Shape) -> Result<Arc<ShapeMesh>, BudgetError> {
        if let Some(current) = self.current.as_ref().filter(|m| m.shape == *shape) {
            return Ok(Arc::clone(current));
        }
        check_mesh_budget(shape)?;
        let start = Instant::now();
        let entry = Arc::new(ShapeMesh { shape: *shape, mesh: build(shape), pick: OnceLock::new() });
        self.last_build = start.elapsed();
        self.builds += 1;
        self.current = Some(Arc::clone(&entry));
        Ok(entry)
    }

    /// The mesh built last, if any.
    pub fn current(&self) -> Option<&Arc<ShapeMesh>> {
        self.current.as_ref()
    }

    /// How many meshes this cache has built.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// How long the last build took.
    pub fn last_build(&self) -> Duration {
        self.last_build
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Sphere, Tube};

    #[test]
    fn a_shape_is_built_once_and_shared() {
        let mut cache = MeshCache::default();
        let tube = Shape::Tube(Tube::default());
        let a = cache.get(&tube).unwrap();
        let b = cache.get(&tube).unwrap();
        assert!(Arc::ptr_eq(&a, &b));
        assert_eq!(cache.builds(), 1);
        let _ = a.pick_index();
        cache.get(&Shape::Sphere(Sphere::default())).unwrap();
        cache.get(&Shape::Tube(Tube { radius: 0.2, ..Tube::default() })).unwrap();
        assert_eq!(cache.builds(), 3);
    }
}
