//! A mesh past the device's limits is a clear error before anything is built.

use phongmix::gpu::GpuError;
use phongmix::mask::BlendMask;
use phongmix::scene::Scene;

#[test]
fn oversized_mesh_is_refused_with_a_message_and_the_renderer_keeps_working() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    let mut scene = Scene::default();
    scene.shape = scene.shape.with_resolution(65536, 65536);
    assert!(scene.validate().is_ok(), "valid per field, too large for any GPU");
    let err = offscreen.render_rgba8(&scene, &mask, (32, 32)).expect_err("too large");
    assert!(matches!(err, GpuError::MeshTooLarge { .. }), "{err}");
    assert!(err.to_string().contains("lower the resolution"), "{err}");
    let ok = offscreen.render_rgba8(&Scene::default(), &mask, (32, 32));
    assert!(ok.is_ok(), "the renderer still draws a normal scene");
    let err = offscreen.render_rgba8(&scene, &mask, (32, 32)).expect_err("a render never draws an older mesh");
    assert!(matches!(err, GpuError::MeshTooLarge { .. }), "{err}");
}

#[test]
fn the_editors_frame_keeps_the_last_mesh_and_says_why() {
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    let target = phongmix::gpu::RenderTarget::new(&offscreen.context.device, (32, 32), phongmix::gpu::COLOR_FORMAT, 1)
        .expect("target");
    let good = offscreen.renderer.prepare_with(&Scene::default(), &mask, &target, None).expect("draws");
    assert_eq!(good.stale_mesh, None);
    let drawn = offscreen.renderer.drawn_mesh();
    let mut scene = Scene::default();
    scene.shape = scene.shape.with_resolution(65536, 65536);
    let frame = offscreen.renderer.prepare_with(&scene, &mask, &target, None).expect("still a frame");
    let why = frame.stale_mesh.expect("says why");
    assert!(why.contains("lower the resolution"), "{why}");
    assert_eq!(offscreen.renderer.drawn_mesh(), drawn, "the last mesh stays on the GPU");
}
