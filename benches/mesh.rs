//! Mesh build and reference-shading micro-benchmarks.

use std::hint::black_box;

use criterion::{Criterion, criterion_group};
use phongmix::geometry;
use phongmix::mask::BlendMask;
use phongmix::scene::{Scene, Shape, Tube};
use phongmix::shading::{ReferenceOptions, render_reference};

fn tube_mesh(c: &mut Criterion) {
    let shape = Shape::Tube(Tube { segments_along: 4096, segments_around: 64, ..Tube::default() });
    c.bench_function("tube mesh 4096x64", |b| b.iter(|| geometry::build(black_box(&shape))));
    let default = Scene::default().shape;
    c.bench_function("tube mesh default 600x32", |b| b.iter(|| geometry::build(black_box(&default))));
}

/// The tube build against its floor at three sizes, the README's scaling
/// table. Fresh: the build allocates its five arrays (positions, normals,
/// tangents, uvs, indices); its floor allocates the same and fills them by
/// copying a finished mesh. Rebuild (as the editor's mesh cache does, into
/// the replaced mesh's arrays, another grid each time so the index list is
/// rebuilt too): its floor copies a finished mesh into arrays already
/// mapped. Each floor is the least a build must do: write its output once.
fn tube_scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("tube scaling");
    group.sample_size(20);
    for (n, m) in [(1024, 32), (4096, 64), (16384, 128)] {
        let shape = Shape::Tube(Tube { segments_along: n, segments_around: m, ..Tube::default() });
        let finished = geometry::build(&shape);
        group.bench_function(format!("build {n}x{m}"), |b| b.iter(|| geometry::build(black_box(&shape))));
        group.bench_function(format!("floor {n}x{m}"), |b| b.iter(|| copy_of(black_box(&finished))));
        let other = Shape::Tube(Tube { segments_along: n - 1, segments_around: m, ..Tube::default() });
        let mut spare = Some(geometry::build(&other));
        let mut flip = false;
        group.bench_function(format!("rebuild {n}x{m}"), |b| {
            b.iter(|| {
                flip = !flip;
                spare = Some(geometry::build_reusing(if flip { &shape } else { &other }, spare.take()));
            })
        });
        let mut target = copy_of(&finished);
        group.bench_function(format!("rebuild floor {n}x{m}"), |b| {
            b.iter(|| copy_into(black_box(&finished), &mut target))
        });
    }
    group.finish();
}

/// A fresh copy of `mesh`'s arrays (new allocations, one memcpy each).
fn copy_of(mesh: &geometry::Mesh) -> geometry::Mesh {
    geometry::Mesh {
        positions: mesh.positions.to_vec(),
        normals: mesh.normals.to_vec(),
        tangents: mesh.tangents.to_vec(),
        handedness: mesh.handedness.to_vec(),
        uvs: mesh.uvs.to_vec(),
        indices: mesh.indices.to_vec(),
        resolution: mesh.resolution,
    }
}

/// `mesh`'s arrays copied into `target`'s (same sizes, already mapped).
fn copy_into(mesh: &geometry::Mesh, target: &mut geometry::Mesh) {
    target.positions.copy_from_slice(&mesh.positions);
    target.normals.copy_from_slice(&mesh.normals);
    target.tangents.copy_from_slice(&mesh.tangents);
    target.handedness.copy_from_slice(&mesh.handedness);
    target.uvs.copy_from_slice(&mesh.uvs);
    target.indices.copy_from_slice(&mesh.indices);
}

fn picking(c: &mut Criterion) {
    use glam::{DVec2, DVec3};
    use phongmix::geometry::{PickIndex, Ray, pick};
    use phongmix::scene::SceneMatrices;
    let shape = Shape::Tube(Tube { segments_along: 4096, segments_around: 64, ..Tube::default() });
    let scene = Scene { shape, ..Scene::default() };
    let mesh = geometry::build(&scene.shape);
    let index = PickIndex::new(&mesh);
    let matrices = SceneMatrices::new(&scene, 1.5);
    let ray = Ray::through(matrices.model_view_projection, DVec2::new(0.1, -0.2))
        .unwrap_or(Ray { origin: DVec3::ZERO, direction: DVec3::Z });
    c.bench_function("pick 4096x64, every triangle", |b| b.iter(|| pick(black_box(&mesh), &ray)));
    c.bench_function("pick 4096x64, row index", |b| b.iter(|| index.pick(black_box(&mesh), &ray)));
}

fn reference(c: &mut Criterion) {
    let scene = Scene::default();
    let mask = BlendMask::default();
    let mut group = c.benchmark_group("reference");
    group.sample_size(10);
    group.bench_function("tube 128x128 1 spp", |b| {
        b.iter(|| render_reference(black_box(&scene), &mask, 128, 128, ReferenceOptions::default()).unwrap())
    });
    group.finish();
}

criterion_group!(benches, tube_mesh, tube_scaling, picking, reference);
/// criterion's main, after the allocator set-up the program itself makes
/// (`phongmix::allocator`), so the figures are the program's.
fn main() {
    phongmix::allocator::reexec_with_tunables();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
