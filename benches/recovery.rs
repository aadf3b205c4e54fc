//! Autosave costs on the default tube with its paint layer painted (the
//! size a new document's layer has): what the UI thread does to start a
//! recovery copy (a snapshot: the scene's clone and the copy-on-write
//! images), what a stroke's first stamp costs while a copy still shares the
//! layer against once the worker has let go of it, and the worker's copy
//! (its own pixels, then the files written and synced).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use phongmix::mask::{BlendMask, PaintLayer, SceneTextures};
use phongmix::preset::recovery::{RecoveryFolder, Snapshot};
use phongmix::scene::Scene;

fn painted_tube() -> (Scene, SceneTextures) {
    let scene = Scene::default();
    let (w, h) = phongmix::geometry::default_paint_layer_size(&scene.shape);
    let texels = w as usize * h as usize;
    let values: Vec<f32> = (0..texels).map(|k| (k as f32 * 0.37).sin() * 0.5 + 0.5).collect();
    let coverage: Vec<f32> = (0..texels).map(|k| ((k % 977) as f32 / 977.0).min(1.0)).collect();
    let paint = PaintLayer::from_straight(w, h, &values, &coverage);
    (scene, SceneTextures::new(BlendMask::default(), paint))
}

/// What the worker holds of the document's images while a copy runs.
type HeldByWorker = fn(&SceneTextures) -> SceneTextures;

fn recovery(c: &mut Criterion) {
    let (scene, textures) = painted_tube();
    let (w, h) = (textures.paint().width(), textures.paint().height());
    let mut group = c.benchmark_group(format!("autosave, tube paint layer {w}×{h}"));
    group.bench_function("UI thread: the snapshot a copy starts from", |b| {
        b.iter(|| Snapshot::new(scene.clone(), textures.clone(), None, "untitled".to_owned()))
    });
    // What the worker holds while the stroke's first stamp edits the layer:
    // the document's own planes (shared), or a copy of its own (let go).
    let cases: [(&str, HeldByWorker); 2] = [
        ("UI thread: a stroke's first edit while a copy shares the layer", SceneTextures::clone),
        ("UI thread: a stroke's first edit once the worker let go", SceneTextures::detached),
    ];
    for (name, held_by_worker) in cases {
        group.bench_function(name, |b| {
            b.iter_batched(
                || {
                    let document = textures.detached();
                    (held_by_worker(&document), document)
                },
                |(held, mut document)| {
                    document.planes_mut()[1].values_mut()[0] = 0.5;
                    (held, document)
                },
                BatchSize::LargeInput,
            )
        });
    }
    let root = std::env::temp_dir().join(format!("phongmix-bench-recovery-{}", std::process::id()));
    let mut folder = RecoveryFolder::claim(&root).expect("a recovery folder");
    group.sample_size(10);
    group.bench_function("worker: the copy (own pixels, files written and synced)", |b| {
        b.iter(|| {
            let snapshot = Snapshot::new(scene.clone(), textures.clone(), None, "untitled".to_owned()).detached();
            folder.write(&snapshot).expect("written")
        })
    });
    group.finish();
    folder.remove();
}

criterion_group!(benches, recovery);
criterion_main!(benches);
