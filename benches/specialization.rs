//! Frame time of scene-specialized pipelines against the full shader at
//! 1920×1080 with the tube filling the view, for (a) a single-material scene,
//! (b) no specular, (c) the full seed scene.
//!
//! Machines here are noisy and drift over seconds, so instead of timing one
//! variant after the other, each round draws both variants back to back on the
//! same renderer and target (alternating which goes first); the report is the
//! median of each and their ratio. `cargo bench -p phongmix-benches --bench specialization`.

#[path = "support/mod.rs"]
mod support;

use std::time::{Duration, Instant};

use glam::Vec3;
use phongmix::gpu::{COLOR_FORMAT, OffscreenRenderer, Specialization};
use phongmix::mask::BlendMask;
use phongmix::scene::Scene;
use support::median_ms;

const ROUNDS: usize = 40;
const WARM_UP: usize = 5;
const SIZE: (u32, u32) = (1920, 1080);

fn scenes() -> Vec<(&'static str, Scene)> {
    let mut seed = Scene::default();
    seed.camera.distance = 2.0;
    let mut single = seed.clone();
    single.materials[1] = single.materials[0].clone();
    let mut no_specular = seed.clone();
    no_specular.materials.iter_mut().for_each(|m| m.specular = Vec3::ZERO);
    vec![("(a) single material", single), ("(b) no specular", no_specular), ("(c) full seed scene", seed)]
}

fn frame(
    offscreen: &mut OffscreenRenderer,
    specialization: Specialization,
    scene: &Scene,
    mask: &BlendMask,
) -> Duration {
    offscreen.renderer.set_specialization(specialization);
    let start = Instant::now();
    offscreen.draw(scene, mask, SIZE, COLOR_FORMAT).map(|_| ()).expect("draw");
    start.elapsed()
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let Ok(mut offscreen) = OffscreenRenderer::new() else {
        eprintln!("no GPU adapter: skipping");
        return;
    };
    let mask = BlendMask::default();
    println!("{}; {}×{}, median of {ROUNDS} interleaved rounds", offscreen.context.adapter_summary(), SIZE.0, SIZE.1);
    println!("| scene | features | specialized | full shader | ratio |");
    println!("| --- | --- | --- | --- | --- |");
    for (name, scene) in scenes() {
        let (mut specialized, mut full) = (Vec::new(), Vec::new());
        for round in 0..WARM_UP + ROUNDS {
            let mut s = scene.clone();
            s.camera.yaw_deg += (round % 4) as f32 * 0.25; // a new camera: every frame really draws
            let order = if round % 2 == 0 { [true, false] } else { [false, true] };
            for is_specialized in order {
                let mode = if is_specialized { Specialization::ByScene } else { Specialization::Full };
                let t = frame(&mut offscreen, mode, &s, &mask);
                if round >= WARM_UP {
                    if is_specialized { specialized.push(t) } else { full.push(t) }
                }
            }
        }
        offscreen.renderer.set_specialization(Specialization::ByScene);
        offscreen.draw(&scene, &mask, SIZE, COLOR_FORMAT).map(|_| ()).expect("draw");
        let key = offscreen.renderer.features().map(|f| f.key()).unwrap_or_default();
        let (a, b) = (median_ms(specialized), median_ms(full));
        println!("| {name} | {key} | {a:.1} ms | {b:.1} ms | {:.2}× |", a / b);
    }
}
