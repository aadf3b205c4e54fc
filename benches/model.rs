//! Importing and picking your own model: parsing a 1 M-triangle binary glTF
//! and OBJ, deriving normals and MikkTSpace tangents for it, building its
//! BVH; and one pick through the BVH against the grid-row index on the
//! same 4096 × 64 tube (both test the same triangles in f64).

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DVec2;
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
        b.iter(|| model_mesh(&bare, 30.0).vertex_count())
    });
    let mesh = model_mesh(&knot, 30.0);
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
    group.bench_function("knot: derive normals and tangents", |b| b.iter(|| model_mesh(&quarter, 30.0).vertex_count()));
    let fan = samples::one_vertex_fan(TRIANGLES);
    group.bench_function("one-vertex fan: derive normals and tangents", |b| {
        b.iter(|| model_mesh(&fan, 30.0).vertex_count())
    });
    let bomb = samples::face_bomb_obj(TRIANGLES);
    group.bench_function("face bomb (one face repeated): parse and derive", |b| {
        b.iter(|| {
            let data = model::parse(bomb.as_bytes(), ModelFormat::Obj, Path::new("bomb.obj")).expect("parses");
            model_mesh(&data, 30.0).vertex_count()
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

criterion_group!(benches, import, pick);
criterion_main!(benches);
