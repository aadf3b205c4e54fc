//! Brush costs: on a 2048² pattern mask, one dab of radius 32 and a
//! 200-dab stroke (with the undo recorder saving the touched tiles); on the
//! default tube's paint layer (dabs round on the surface), the same, a
//! 200-dab stroke with symmetry ×4 (4 repeats along the tube) and mirrored
//! across X and Y (each dab and the images the surface has), building the
//! surface atlas and its nearest-texel index; and the generators on the
//! default tube's paint layer.

use criterion::{Criterion, criterion_group, criterion_main};
use phongmix::geometry::{default_paint_layer_size, surface_atlas};
use phongmix::mask::{BlendMask, Brush, Dab, MaskHistory, PaintLayer, StrokeLayer, Symmetry};
use phongmix::scene::{Shape, ShapeKind};

/// A straight stroke of 200 dabs from `start`, one spacing apart.
fn line(brush: &Brush, start: (f32, f32), rise: f32) -> Vec<Dab> {
    let step = brush.spacing();
    brush.dabs_at(&(0..200).map(|k| (start.0 + k as f32 * step, start.1 + rise * k as f32 / 200.0)).collect::<Vec<_>>())
}

fn pattern(c: &mut Criterion) {
    let mut mask = BlendMask::filled(2048, 2048, 0.25);
    let history = MaskHistory::default();
    let brush = Brush { radius: 32.0, hardness: 0.5, flow: 0.5, ..Brush::default() };
    let mut group = c.benchmark_group("brush 2048²");
    let mut x = 100.0;
    group.bench_function("one dab, radius 32", |b| {
        b.iter(|| {
            x = if x > 1900.0 { 100.0 } else { x + 3.0 };
            let mut recorder = history.begin_stroke(&mask);
            let mut stroke = StrokeLayer::new(2048, 2048);
            mask.paint(&brush, &brush.dabs_at(&[(x, 700.0)]), &mut stroke, &mut |v, f| recorder.before_stamp(v, f));
            recorder.tile_count()
        })
    });
    group.bench_function("200-dab stroke, radius 32", |b| {
        b.iter(|| {
            let dabs = line(&brush, (100.0, 300.0), 40.0);
            let mut recorder = history.begin_stroke(&mask);
            let mut stroke = StrokeLayer::new(2048, 2048);
            mask.paint(&brush, &dabs, &mut stroke, &mut |v, f| recorder.before_stamp(v, f));
            recorder.tile_count()
        })
    });
    group.finish();
}

fn paint_layer(c: &mut Criterion) {
    let tube = Shape::default_of(ShapeKind::Tube);
    let (w, h) = default_paint_layer_size(&tube);
    let mut layer = PaintLayer::empty(w, h);
    let atlas = surface_atlas(&tube, &layer).expect("within the memory budget");
    let history = MaskHistory::default();
    let brush = Brush { radius: 16.0, hardness: 0.5, flow: 0.5, ..Brush::default() };
    let mut group = c.benchmark_group(format!("paint layer {w}×{h} on the default tube"));
    let mut x = 100.0;
    group.bench_function("one dab, radius 16", |b| {
        b.iter(|| {
            x = if x > w as f32 - 100.0 { 100.0 } else { x + 3.0 };
            let mut recorder = history.begin_stroke_on(&[1, 2], w, h);
            let mut stroke = StrokeLayer::new(w, h);
            let dabs = brush.dabs_at(&[(x, h as f32 / 2.0)]);
            layer.paint_on_surface(&atlas, &brush, &dabs, &mut stroke, &mut |p, f| recorder.before_stamp_planes(&p, f));
            recorder.tile_count()
        })
    });
    let stroke_of = |symmetry: Symmetry| {
        let dabs = line(&brush, (100.0, h as f32 * 0.3), h as f32 * 0.3);
        if symmetry.is_on() { dabs.iter().flat_map(|d| symmetry.copies(&atlas, d)).collect() } else { dabs }
    };
    // The tube's own symmetry: 4 repeats along its length (its mirror images
    // exist only where the spiral happens to be symmetric).
    let repeats = Symmetry { mirror: [false; 3], repeats: 4 };
    assert_eq!(stroke_of(repeats).len(), 800, "200 dabs ×4");
    let mirror = Symmetry { mirror: [true, true, false], repeats: 1 };
    // The index is built once per atlas, on the first mirrored dab (measured below).
    let _ = stroke_of(mirror);
    let runs = [
        ("200-dab stroke, radius 16", Symmetry::default()),
        ("200-dab stroke ×4 symmetry (4 repeats)", repeats),
        ("200-dab stroke, mirror X and Y", mirror),
    ];
    for (name, symmetry) in runs {
        group.bench_function(name, |b| {
            b.iter(|| {
                let dabs = stroke_of(symmetry);
                let mut recorder = history.begin_stroke_on(&[1, 2], w, h);
                let mut stroke = StrokeLayer::new(w, h);
                layer.paint_on_surface(&atlas, &brush, &dabs, &mut stroke, &mut |p, f| {
                    recorder.before_stamp_planes(&p, f)
                });
                (dabs.len(), recorder.tile_count())
            })
        });
    }
    group.sample_size(10);
    group.bench_function("surface atlas", |b| {
        b.iter(|| surface_atlas(&tube, &layer).expect("within the memory budget").texel_size())
    });
    group.bench_function("surface atlas + nearest-texel index", |b| {
        b.iter(|| {
            let atlas = surface_atlas(&tube, &layer).expect("within the memory budget");
            mirror.copies(&atlas, &Dab::at(&brush, (10.0, 10.0))).len()
        })
    });
    group.finish();
}

fn generators(c: &mut Criterion) {
    let tube = Shape::default_of(ShapeKind::Tube);
    let size = default_paint_layer_size(&tube);
    let atlas = phongmix::geometry::surface_atlas_sized(&tube, size).expect("within the memory budget");
    let mut group = c.benchmark_group(format!("generators on the default tube's {}×{} paint layer", size.0, size.1));
    group.sample_size(10);
    group.bench_function("ambient occlusion", |b| {
        b.iter(|| phongmix::geometry::occlusion_field(&tube, &atlas, 1.0).len())
    });
    group.bench_function("noise", |b| {
        b.iter(|| phongmix::mask::surface_field(&atlas, &phongmix::mask::Generator::Noise { scale: 4.0, seed: 1 }))
    });
    group.finish();
}

criterion_group!(benches, pattern, paint_layer, generators);
criterion_main!(benches);
