//! GPU-side costs on the current adapter (lavapipe in CI-like machines):
//! a mesh rebuild + upload as when dragging the resolution slider (new
//! buffers) or the radius slider (buffers rewritten in place), one
//! default-scene frame at the editor's size. (Specialized against full
//! shader: `benches/specialization.rs`.)

use criterion::{Criterion, criterion_group};
use phongmix::gpu::{COLOR_FORMAT, OffscreenRenderer, RenderTarget};
use phongmix::mask::BlendMask;
use phongmix::scene::{Scene, Shape, Tube};

fn gpu(c: &mut Criterion) {
    let Ok(mut offscreen) = OffscreenRenderer::new() else {
        eprintln!("no GPU adapter: skipping GPU benchmarks");
        return;
    };
    let mask = BlendMask::default();
    let mut scene = Scene::default();
    let target = RenderTarget::new(&offscreen.context.device, (1280, 800), COLOR_FORMAT, 1).expect("a target");
    let mut group = c.benchmark_group("gpu");
    group.sample_size(20);
    let mut flip = false;
    group.bench_function("tube 4096x64 rebuild + upload", |b| {
        b.iter(|| {
            flip = !flip;
            let n = if flip { 4096 } else { 4095 };
            scene.shape = Shape::Tube(Tube { segments_along: n, segments_around: 64, ..Tube::default() });
            offscreen.renderer.prepare(&scene, &mask, &target).expect("prepare");
            // Submit (as a frame would) so the device finishes the upload and
            // frees the replaced buffers; without it memory grows each iteration.
            offscreen.context.queue.submit([]);
            let _ = offscreen.context.device.poll(eframe::wgpu::PollType::wait_indefinitely());
        })
    });
    let mut wide = false;
    group.bench_function("tube 4096x64 radius edit (same grid) + upload", |b| {
        b.iter(|| {
            wide = !wide;
            let radius = if wide { 0.13 } else { 0.12 };
            scene.shape = Shape::Tube(Tube { segments_along: 4096, segments_around: 64, radius, ..Tube::default() });
            offscreen.renderer.prepare(&scene, &mask, &target).expect("prepare");
            offscreen.context.queue.submit([]);
            let _ = offscreen.context.device.poll(eframe::wgpu::PollType::wait_indefinitely());
        })
    });
    let scene = Scene::default();
    group.bench_function("default frame 1280x800 draw + wait", |b| {
        let mut yaw = 0.0;
        b.iter(|| {
            yaw += 1.0;
            let mut s = scene.clone();
            s.camera.yaw_deg = yaw;
            offscreen.draw(&s, &mask, (1280, 800), COLOR_FORMAT).map(|_| ()).expect("draw");
        })
    });
    group.finish();
}

criterion_group!(benches, gpu);
/// criterion's main, after the allocator set-up the program itself makes
/// (`phongmix::allocator`), so the figures are the program's.
fn main() {
    phongmix::allocator::reexec_with_tunables();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
