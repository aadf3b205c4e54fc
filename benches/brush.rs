//! Brush costs on a 2048² mask: one stamp of radius 32, and a 200-stamp
//! stroke, each with the undo recorder saving the touched tiles; the same on
//! a 4096-wide paint layer on the default tube (stamps round on the
//! surface), and building that layer's surface atlas.

use criterion::{Criterion, criterion_group, criterion_main};
use phongmix::geometry::{paint_layer_size, surface_atlas, surface_lengths};
use phongmix::mask::{BlendMask, Brush, MaskHistory, PaintLayer, Stroke};
use phongmix::scene::{Shape, ShapeKind};

fn brush(c: &mut Criterion) {
    let mut mask = BlendMask::filled(2048, 2048, 0.25);
    let history = MaskHistory::default();
    let brush = Brush { radius: 32.0, hardness: 0.5, strength: 0.5, value: 1.0, eraser: false };
    let mut group = c.benchmark_group("brush 2048²");
    let mut x = 100.0;
    group.bench_function("one stamp, radius 32", |b| {
        b.iter(|| {
            x = if x > 1900.0 { 100.0 } else { x + 3.0 };
            let mut recorder = history.begin_stroke(&mask);
            mask.paint(&brush, &[(x, 700.0)], &mut |v, f| recorder.before_stamp(v, f));
            recorder.tile_count()
        })
    });
    group.bench_function("one stamp, radius 32, no undo recording", |b| {
        b.iter(|| {
            x = if x > 1900.0 { 100.0 } else { x + 3.0 };
            mask.paint(&brush, &[(x, 700.0)], &mut |_, _| {});
        })
    });
    group.bench_function("200-stamp stroke, radius 32", |b| {
        b.iter(|| {
            let (mut stroke, mut centers) = Stroke::begin((100.0, 300.0));
            centers.extend(stroke.to((100.0 + 199.0 * brush.spacing(), 340.0), brush.spacing()));
            let mut recorder = history.begin_stroke(&mask);
            mask.paint(&brush, &centers, &mut |v, f| recorder.before_stamp(v, f));
            recorder.tile_count()
        })
    });
    group.finish();
}

fn paint_layer(c: &mut Criterion) {
    let tube = Shape::default_of(ShapeKind::Tube);
    let (w, h) = paint_layer_size(&tube, 4096.0 / surface_lengths(&tube).0);
    let mut layer = PaintLayer::empty(w, h);
    let atlas = surface_atlas(&tube, &layer).expect("within the memory budget");
    let history = MaskHistory::default();
    let brush = Brush { radius: 32.0, hardness: 0.5, strength: 0.5, value: 1.0, eraser: false };
    let mut group = c.benchmark_group(format!("paint layer {w}×{h} on the tube"));
    let mut x = 100.0;
    group.bench_function("one stamp, radius 32", |b| {
        b.iter(|| {
            x = if x > 3900.0 { 100.0 } else { x + 3.0 };
            let mut recorder = history.begin_stroke_on(&[1, 2], w, h);
            layer.paint_on_surface(&atlas, &brush, &[(x, 60.0)], &mut |p, f| recorder.before_stamp_planes(&p, f));
            recorder.tile_count()
        })
    });
    group.bench_function("one stamp, radius 32, no undo recording", |b| {
        b.iter(|| {
            x = if x > 3900.0 { 100.0 } else { x + 3.0 };
            layer.paint_on_surface(&atlas, &brush, &[(x, 60.0)], &mut |_, _| {});
        })
    });
    group.bench_function("200-stamp stroke, radius 32", |b| {
        b.iter(|| {
            let (mut stroke, mut centers) = Stroke::begin((100.0, 40.0));
            centers.extend(stroke.to((100.0 + 199.0 * brush.spacing(), 120.0), brush.spacing()));
            let mut recorder = history.begin_stroke_on(&[1, 2], w, h);
            layer.paint_on_surface(&atlas, &brush, &centers, &mut |p, f| recorder.before_stamp_planes(&p, f));
            recorder.tile_count()
        })
    });
    group.sample_size(10);
    group.bench_function("surface atlas", |b| {
        b.iter(|| surface_atlas(&tube, &layer).expect("within the memory budget").texel_size())
    });
    group.finish();
}

criterion_group!(benches, brush, paint_layer);
criterion_main!(benches);
