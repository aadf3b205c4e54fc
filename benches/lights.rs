//! Frame time and whole-process CPU of the seed tube at the editor's
//! viewport size under one light, three lights that cast no shadow, three
//! shadowed lights fixed in the world (their maps drawn once and baked into
//! the shadow cache, as while orbiting), and the same three with their maps
//! drawn and looked up every frame (as while a light moves) — the figures
//! behind the look-dev lighting's cost in the README.
//!
//! Each round draws every variant back to back on the same renderer and
//! target, the order rotating each round (the machines drift over seconds);
//! the report is each variant's median and its ratio to the one-light
//! scene. `cargo bench -p phongmix-benches --bench lights`.

#[path = "support/mod.rs"]
mod support;

use std::time::Instant;

use glam::Vec3;
use phongmix::accuracy::process_cpu;
use phongmix::gpu::{COLOR_FORMAT, OffscreenRenderer};
use phongmix::mask::BlendMask;
use phongmix::scene::{Light, LightKind, LightSpace, Scene};
use support::median_ms;

const ROUNDS: usize = 24;
const WARM_UP: usize = 4;
const SIZE: (u32, u32) = (680, 750); // the viewport of the editor at 1280 × 800

fn three_lights(shadow: bool) -> Vec<Light> {
    let light = |kind, position: Vec3, color: Vec3, intensity| Light {
        kind,
        position,
        color,
        intensity,
        space: LightSpace::World,
        shadow,
        ..Light::default()
    };
    vec![
        light(LightKind::Point, Vec3::new(2.5, 3.0, 2.0), Vec3::new(1.0, 0.86, 0.7), 0.9),
        light(LightKind::Directional, Vec3::new(-1.0, 0.3, 0.6), Vec3::new(0.35, 0.55, 1.0), 0.8),
        light(LightKind::Directional, Vec3::new(0.4, 1.0, -1.2), Vec3::ONE, 1.2),
    ]
}

fn scenes() -> Vec<(&'static str, Scene)> {
    let one = Scene::default();
    let mut three = one.clone();
    three.lights = three_lights(false);
    let mut shadowed = one.clone();
    shadowed.lights = three_lights(true);
    let mut following = shadowed.clone();
    following.lights[0].space = LightSpace::View;
    vec![
        ("one light (the seed)", one),
        ("three lights, no shadows", three),
        ("three shadowed lights, orbiting", shadowed.clone()),
        ("three shadowed lights, their maps redrawn", shadowed),
        ("the same, one moving with the camera, orbiting", following),
    ]
}

/// Which renderer draws scene `i`: each shadowed variant after the
/// orbiting one has its own, so its maps stay its own between its frames
/// (0: the shared one; 1: the one with its cache off; 2: the one whose
/// light follows the camera).
fn renderer_of(i: usize) -> usize {
    i.saturating_sub(2)
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let (Ok(offscreen), Ok(mut redrawing), Ok(following)) =
        (OffscreenRenderer::new(), OffscreenRenderer::new(), OffscreenRenderer::new())
    else {
        eprintln!("no GPU adapter: skipping");
        return;
    };
    redrawing.renderer.set_shadow_cache(false);
    let mut renderers = [offscreen, redrawing, following];
    let mask = BlendMask::default();
    let scenes = scenes();
    let mut times = vec![Vec::new(); scenes.len()];
    let mut cpu = vec![Vec::new(); scenes.len()];
    for round in 0..WARM_UP + ROUNDS {
        for k in 0..scenes.len() {
            let i = (k + round) % scenes.len();
            let mut scene = scenes[i].1.clone();
            scene.camera.yaw_deg += (round % 4) as f32 * 0.25; // a new camera: every frame really draws
            let renderer = &mut renderers[renderer_of(i)];
            let (start, cpu_start) = (Instant::now(), process_cpu().unwrap_or_default());
            renderer.draw(&scene, &mask, SIZE, COLOR_FORMAT).map(|_| ()).expect("draw");
            if round >= WARM_UP {
                times[i].push(start.elapsed());
                cpu[i].push(process_cpu().unwrap_or_default().saturating_sub(cpu_start));
            }
        }
    }
    println!("{}; {}×{}, median of {ROUNDS} rotating rounds", renderers[0].context.adapter_summary(), SIZE.0, SIZE.1);
    println!("| scene | features | frame (wall) | × one light | process CPU | × one light |");
    println!("| --- | --- | --- | --- | --- | --- |");
    let (base, base_cpu) = (median_ms(times[0].clone()), median_ms(cpu[0].clone()));
    for (i, (((name, scene), t), c)) in scenes.iter().zip(times).zip(cpu).enumerate() {
        let renderer = &mut renderers[renderer_of(i)];
        renderer.draw(scene, &mask, SIZE, COLOR_FORMAT).map(|_| ()).expect("draw");
        let key = renderer.renderer.features().map(|f| f.to_string()).unwrap_or_default();
        let (m, c) = (median_ms(t), median_ms(c));
        println!("| {name} | {key} | {m:.1} ms | {:.2}× | {c:.1} ms | {:.2}× |", m / base, c / base_cpu);
    }
}
