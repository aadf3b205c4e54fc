//! Importing and picking your own model: parsing a 1 M-triangle binary glTF
//! and OBJ, deriving normals and MikkTSpace tangents for it, building its
//! BVH; one pick through the BVH against the grid-row index on the same
//! 4096 × 64 tube (both test the same triangles in f64); and how soon a
//! cancelled import stops.

use std::path::Path;

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use glam::DVec2;
use phongmix::cancel::Cancel;
use phongmix::geometry::model_samples as samples;
use phongmix::geometry::{self, PickIndex, Ray, TriangleBvh, model_mesh};
use phongmix::model::{self, ModelFormat, export};
use phongmix::scene::{Scene, SceneMatrices, Shape, Tube};

fn import(c: &mut Criterion) {
    let knot = samples::torus_knot(4096, 128);
    let glb = export::to_glb(&knot);
    let obj = export::to_obj(&knot);
    let mut group = c.benchmark_group("model import, 1 M triangles");
    group.sample_size(10);
    group.bench_function("parse binary glTF (38 MB)", |b| {
        b.iter(|| model::parse(&glb, ModelFormat::Glb, Path::new("million.glb")).map(|d| d.triangle_count()))
    });
    group.bench_function("parse OBJ (text)", |b| {
        b.iter(|| model::parse(obj.as_bytes(), ModelFormat::Obj, Path::new("million.obj")).map(|d| d.triangle_count()))
    });
    let mut bare = knot.clone();
    bare.normals = None;
    bare.tangents = None;
    group.bench_function("derive normals (30° crease) and MikkTSpace tangents", |b| {
        b.iter(|| model_mesh(&bare, 30.0).expect("within the memory budget").vertex_count())
    });
    let mesh = model_mesh(&knot, 30.0).expect("within the memory budget");
    group.bench_function("BVH build", |b| b.iter(|| TriangleBvh::new(&mesh)));
    group.finish();
    hostile(c, &bare);
}

/// The hostile topologies at 1/4 M triangles, against the knot's time per
/// triangle (goal: each within 2× of it).
fn hostile(c: &mut Criterion, knot: &model::ModelData) {
    const TRIANGLES: u32 = 1 << 18;
    let mut group = c.benchmark_group("hostile models, 1/4 M triangles");
    group.sample_size(10);
    let quarter = model::ModelData { indices: knot.indices[..TRIANGLES as usize * 3].to_vec(), ..knot.clone() };
    group.bench_function("knot: derive normals and tangents", |b| {
        b.iter(|| model_mesh(&quarter, 30.0).expect("within the memory budget").vertex_count())
    });
    let fan = samples::one_vertex_fan(TRIANGLES);
    group.bench_function("one-vertex fan: derive normals and tangents", |b| {
        b.iter(|| model_mesh(&fan, 30.0).expect("within the memory budget").vertex_count())
    });
    let bomb = samples::face_bomb_obj(TRIANGLES);
    group.bench_function("face bomb (one face repeated): parse and derive", |b| {
        b.iter(|| {
            let data = model::parse(bomb.as_bytes(), ModelFormat::Obj, Path::new("bomb.obj")).expect("parses");
            model_mesh(&data, 30.0).expect("within the memory budget").vertex_count()
        })
    });
    group.finish();
}

fn pick(c: &mut Criterion) {
    let tube = Shape::Tube(Tube { segments_along: 4096, segments_around: 64, ..Tube::default() });
    let mut mesh = geometry::build(&tube);
    let scene = Scene { shape: tube, ..Scene::default() };
    let matrices = SceneMatrices::new(&scene, 4.0 / 3.0);
    let rays: Vec<Ray> = (0..64)
        .filter_map(|k| {
            Ray::through(
                matrices.model_view_projection,
                DVec2::new((k % 8) as f64 / 4.0 - 0.9, (k / 8) as f64 / 4.0 - 0.9),
            )
        })
        .collect();
    let rows = PickIndex::rows(&mesh);
    let mut group = c.benchmark_group("pick on a 4096×64 tube (64 rays)");
    group
        .bench_function("grid-row index", |b| b.iter(|| rays.iter().filter(|r| rows.pick(&mesh, r).is_some()).count()));
    // The same triangles without the grid: what an imported model gets.
    mesh.resolution = (0, 0);
    let bvh = PickIndex::new(&mesh);
    group.bench_function("BVH", |b| b.iter(|| rays.iter().filter(|r| bvh.pick(&mesh, r).is_some()).count()));
    let hits = rays.iter().filter(|r| bvh.pick(&mesh, r).is_some()).count();
    assert!(hits > 8, "the rays hit the tube ({hits})");
    group.finish();
}

/// How long an import takes to stop once cancelled (the editor's Cancel),
/// at moments spread over a whole 1 M-triangle OBJ import: parsing,
/// checking texture coordinates, deriving normals, MikkTSpace. Goal: the
/// worst within 100 ms (printed after the group).
fn cancel(c: &mut Criterion) {
    use std::time::{Duration, Instant};
    let dir = std::env::temp_dir().join(format!("phongmix-bench-cancel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let mut knot = samples::torus_knot(4096, 128);
    knot.normals = None;
    knot.tangents = None;
    let path = dir.join("million.obj");
    std::fs::write(&path, export::to_obj(&knot)).expect("the model written");
    let started = Instant::now();
    geometry::import_model(&path).expect("the model imports");
    let whole = started.elapsed();
    let mut group = c.benchmark_group("cancel a 1 M-triangle OBJ import");
    group.sample_size(10).sampling_mode(SamplingMode::Flat).warm_up_time(Duration::from_millis(1));
    let (mut worst, mut finished_first) = (Duration::ZERO, 0);
    for percent in [5u32, 20, 35, 50, 65, 80] {
        let delay = whole * percent / 100;
        let name = format!("cancelled {percent} % into its {:.2} s", whole.as_secs_f64());
        group.bench_function(name, |b| {
            b.iter_custom(|iterations| {
                let mut waited = Duration::ZERO;
                for _ in 0..iterations {
                    let cancel = Cancel::new();
                    let (request, owned) = (cancel.clone(), path.clone());
                    let worker = std::thread::spawn(move || {
                        phongmix::cancel::scope(&request, || geometry::import_model(&owned).is_ok())
                    });
                    std::thread::sleep(delay);
                    let asked = Instant::now();
                    cancel.cancel();
                    let imported = worker.join().expect("the import worker does not panic");
                    let took = asked.elapsed();
                    // A run faster than the one timed may finish first: no stop to time.
                    if imported {
                        finished_first += 1;
                    } else {
                        worst = worst.max(took);
                    }
                    waited += took;
                }
                waited
            })
        });
    }
    group.finish();
    println!(
        "cancel: the slowest stop took {:.1} ms ({finished_first} imports finished before their cancel)",
        worst.as_secs_f64() * 1e3
    );
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, import, pick, cancel);
criterion_main!(benches);
