//! One mesh per shape, built once per shape change and shared through an
//! `Arc` by everything that needs it: the renderer's upload and the
//! editor's picking (whose index is built from the same mesh, once, on the
//! first pick). Large meshes can be built on a worker thread while the
//! previous one stays in use ([`MeshCache::request`]).

use std::sync::{Arc, OnceLock};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::{Mesh, PickIndex, build_shared, check_mesh_budget};
use crate::budget::BudgetError;
use crate::scene::Shape;

/// A shape's mesh with its pick index (built on first use).
#[derive(Debug)]
pub struct ShapeMesh {
    /// The shape it was built from.
    pub shape: Shape,
    /// The mesh (a model's is shared with its prepared mesh, not copied).
    pub mesh: Arc<Mesh>,
    pick: OnceLock<PickIndex>,
}

impl ShapeMesh {
    /// The index picking uses, built from this mesh the first time it is
    /// asked for (on the warm-up worker or the first pick). A build that
    /// panics (a bug) is reported once and leaves an empty index: picks
    /// miss, nothing retries it each frame, no thread dies of it.
    pub fn pick_index(&self) -> &PickIndex {
        self.pick.get_or_init(|| {
            let build = || super::surface_of(&self.shape).pick_index(&self.mesh);
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(build)).unwrap_or_else(|_| {
                eprintln!(
                    "phongmix: building the picking index of a {} failed (a bug); painting and picking on it are off",
                    self.shape.kind().label()
                );
                PickIndex::Rows(Vec::new())
            })
        })
    }
}

/// Meshes with more vertices than this are built on a worker thread by
/// [`MeshCache::request`] (a 1024 × 128 tube builds in about 2 ms; 4096 × 64
/// in about 6 ms on this machine's cores).
pub const BACKGROUND_BUILD_VERTICES: u64 = 1 << 18;

/// The current shape's mesh, rebuilt only when the shape changes.
#[derive(Debug, Default)]
pub struct MeshCache {
    current: Option<Arc<ShapeMesh>>,
    pending: Option<(Shape, JoinHandle<(ShapeMesh, Duration)>)>,
    /// The shape last asked for by [`MeshCache::request`]: a worker building
    /// another one (the user has moved on) is no longer "building".
    wanted: Option<Shape>,
    /// The arrays of the mesh replaced last, when nothing else held it:
    /// the next build writes into them.
    spare: Option<Mesh>,
    builds: u64,
    last_build: Duration,
    /// A shape whose background build failed (a bug): reported once and
    /// not built again on every frame.
    failed: Option<Shape>,
}

fn build_entry(shape: &Shape, spare: Option<Mesh>) -> (ShapeMesh, Duration) {
    let start = Instant::now();
    let mesh = ShapeMesh { shape: shape.clone(), mesh: build_shared(shape, spare), pick: OnceLock::new() };
    (mesh, start.elapsed())
}

impl MeshCache {
    /// The mesh of `shape`: the cached one, or a new build (after asking the
    /// memory budget) that replaces it.
    pub fn get(&mut self, shape: &Shape) -> Result<Arc<ShapeMesh>, BudgetError> {
        if let Some(current) = self.current.as_ref().filter(|m| m.shape == *shape) {
            return Ok(Arc::clone(current));
        }
        check_mesh_budget(shape)?;
        let (entry, took) = build_entry(shape, self.spare.take());
        Ok(self.install(entry, took))
    }

    /// Like [`MeshCache::get`], but a mesh of more than
    /// [`BACKGROUND_BUILD_VERTICES`] vertices is built on a worker thread:
    /// until it is ready this returns the previous mesh (of another shape),
    /// so the view keeps showing it; ask again each frame while
    /// [`MeshCache::is_building`].
    pub fn request(&mut self, shape: &Shape) -> Result<Arc<ShapeMesh>, BudgetError> {
        self.wanted = Some(shape.clone());
        // A finished worker is collected whatever is asked now: its mesh is
        // installed if it is this shape's, dropped if the user has left it.
        if let Some(built) = self.collect_finished(shape) {
            return Ok(built);
        }
        if let Some(current) = self.current.as_ref().filter(|m| m.shape == *shape) {
            return Ok(Arc::clone(current));
        }
        let large = super::vertex_estimate(shape) > BACKGROUND_BUILD_VERTICES;
        let Some(previous) = self.current.clone().filter(|_| large) else { return self.get(shape) };
        check_mesh_budget(shape)?;
        // One worker at a time: while it runs, the previous mesh stays; a
        // shape whose build failed keeps the previous mesh too.
        if self.pending.is_some() || self.failed.as_ref() == Some(shape) {
            return Ok(previous);
        }
        let owned = shape.clone();
        let spare = self.spare.take();
        self.pending = Some((shape.clone(), std::thread::spawn(move || build_entry(&owned, spare))));
        Ok(previous)
    }

    /// True while a background build of the shape last asked for is under
    /// way (not while a worker finishes a shape the user has since left).
    pub fn is_building(&self) -> bool {
        self.pending.as_ref().is_some_and(|(shape, _)| self.wanted.as_ref() == Some(shape))
    }

    /// Takes a finished worker's mesh: installed (and returned) when it was
    /// built for `shape`, dropped otherwise; None while it runs or when none does.
    fn collect_finished(&mut self, shape: &Shape) -> Option<Arc<ShapeMesh>> {
        let finished = self.pending.as_ref().is_some_and(|(_, worker)| worker.is_finished());
        let (built_for, worker) = self.pending.take_if(|_| finished)?;
        let Ok((entry, took)) = worker.join() else {
            eprintln!(
                "phongmix: building the mesh of a {} failed (a bug); the previous mesh stays",
                built_for.kind().label()
            );
            self.failed = Some(built_for);
            return None;
        };
        (built_for == *shape).then(|| self.install(entry, took))
    }

    fn install(&mut self, entry: ShapeMesh, took: Duration) -> Arc<ShapeMesh> {
        let entry = Arc::new(entry);
        // A model's BVH takes long to build (0.65 s for 1 M triangles):
        // start it now on a worker, so the first pick finds it (or waits
        // for it) instead of building it then.
        if !entry.shape.is_parametric() && entry.mesh.triangle_count() > 0 {
            let warm = Arc::clone(&entry);
            std::thread::spawn(move || {
                warm.pick_index();
            });
        }
        self.last_build = took;
        self.builds += 1;
        if let Some(previous) = self.current.replace(Arc::clone(&entry)) {
            self.keep_spare(previous);
        }
        entry
    }

    /// Keeps the replaced mesh's arrays for the next build when nothing
    /// else (a frame in flight, a pick) still holds the mesh.
    fn keep_spare(&mut self, previous: Arc<ShapeMesh>) {
        // A grid's arrays, when nothing else holds them (a model's mesh
        // stays with its model).
        if let Ok(previous) = Arc::try_unwrap(previous)
            && let Ok(mesh) = Arc::try_unwrap(previous.mesh)
        {
            self.spare = Some(mesh);
        }
    }

    /// Whether the next build can write into a replaced mesh's arrays.
    pub fn has_spare(&self) -> bool {
        self.spare.is_some()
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
    fn a_pick_index_that_panics_is_an_empty_index_built_once() {
        // A grid mesh whose arrays do not match its resolution: the row
        // index would slice past them (the kind of bug the guard is for).
        let broken = Mesh { resolution: (4, 4), ..Mesh::default() };
        let entry = ShapeMesh { shape: Shape::Tube(Tube::default()), mesh: Arc::new(broken), pick: OnceLock::new() };
        let index = entry.pick_index();
        assert!(matches!(index, PickIndex::Rows(rows) if rows.is_empty()), "{index:?}");
        assert!(std::ptr::eq(index, entry.pick_index()), "kept, not rebuilt on the next pick");
        let ray = super::super::Ray { origin: glam::DVec3::Z, direction: -glam::DVec3::Z };
        assert_eq!(index.pick(&entry.mesh, &ray), None, "picks miss");
    }

    #[test]
    fn a_models_mesh_is_the_one_its_model_prepared_not_a_copy() {
        let stored = crate::geometry::adopt_model(crate::geometry::model_samples::rounded_box(1.0, 0.2, 2));
        let shape = Shape::Model(crate::scene::ModelShape::of(&stored));
        let mut cache = MeshCache::default();
        let entry = cache.get(&shape).unwrap();
        let prepared = crate::geometry::prepared_model_mesh(&stored, crate::scene::DEFAULT_CREASE_DEG)
            .expect("within the memory budget");
        assert!(Arc::ptr_eq(&entry.mesh, &prepared), "one drawn mesh on the CPU, shared");
    }

    #[test]
    fn a_rebuild_into_a_replaced_mesh_equals_a_fresh_build() {
        let mut cache = MeshCache::default();
        let shapes = [
            Shape::Tube(Tube { segments_along: 700, segments_around: 40, ..Tube::default() }),
            Shape::Tube(Tube { segments_along: 700, segments_around: 40, radius: 0.2, ..Tube::default() }),
            Shape::Tube(Tube { segments_along: 300, segments_around: 12, ..Tube::default() }),
            Shape::Sphere(Sphere::default()),
            Shape::Tube(Tube { segments_along: 2000, segments_around: 64, ..Tube::default() }),
        ];
        let first = cache.get(&shapes[0]).unwrap();
        drop(first);
        for shape in &shapes[1..] {
            assert!(cache.has_spare() || cache.builds() == 1, "the replaced mesh is kept for the next build");
            let reused = cache.get(shape).unwrap();
            assert_eq!(*reused.mesh, crate::geometry::build(shape), "{shape:?}");
        }
        assert!(cache.has_spare());
        // A mesh still held elsewhere is not reused.
        let held = cache.get(&shapes[0]).unwrap();
        let _ = cache.get(&shapes[1]).unwrap();
        assert_eq!(*held.mesh, crate::geometry::build(&shapes[0]));
    }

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

    /// Polls `done` every 2 ms until it is true; fails after 30 s.
    fn within_30_s(what: &str, mut done: impl FnMut() -> bool) {
        let start = Instant::now();
        while !done() {
            assert!(start.elapsed() < Duration::from_secs(30), "{what}");
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    #[test]
    fn a_large_mesh_builds_in_the_background_while_the_previous_one_stays() {
        let mut cache = MeshCache::default();
        let small = Shape::Tube(Tube::default());
        let large = Shape::Tube(Tube { segments_along: 8192, segments_around: 64, ..Tube::default() });
        cache.request(&small).unwrap();
        let first = cache.request(&large).unwrap();
        assert_eq!(first.shape, small, "the previous mesh until the new one is ready");
        assert!(cache.is_building());
        let mut done = None;
        within_30_s("the build finishes", || {
            let mesh = cache.request(&large).unwrap();
            let ready = mesh.shape == large;
            done = ready.then_some(mesh);
            ready
        });
        let done = done.expect("the large mesh");
        assert!(!cache.is_building());
        assert_eq!(done.mesh.vertex_count(), 8193 * 65);
        assert_eq!(cache.builds(), 2, "built once, not once per request");
    }

    #[test]
    fn a_background_build_the_user_left_is_not_building_and_is_collected() {
        let mut cache = MeshCache::default();
        let small = Shape::Tube(Tube::default());
        let large = Shape::Tube(Tube { segments_along: 8192, segments_around: 64, ..Tube::default() });
        cache.request(&small).unwrap();
        cache.request(&large).unwrap();
        assert!(cache.is_building());
        // The user goes back to a small shape before the large one is done.
        let sphere = Shape::Sphere(Sphere::default());
        assert_eq!(cache.request(&sphere).unwrap().shape, sphere, "a small shape is built at once");
        assert!(!cache.is_building(), "the worker for the shape left behind is no busy state");
        within_30_s("the finished worker is collected", || {
            assert_eq!(cache.request(&sphere).unwrap().shape, sphere, "its mesh is dropped, not shown");
            cache.pending.is_none()
        });
        assert!(!cache.is_building());
    }
}
