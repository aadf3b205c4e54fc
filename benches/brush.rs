//! Brush costs on a 2048² mask: one stamp of radius 32, and a 200-stamp
//! stroke, each with the undo recorder saving the touched tiles.

use criterion::{Criterion, criterion_group, criterion_main};
use phongmix::mask::{BlendMask, Brush, MaskHistory, Stroke};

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

criterion_group!(benches, brush);
criterion_main!(benches);
