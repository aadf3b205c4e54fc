//! A mesh past the device's limits is a clear error before anything is built.

mod common;

use phongmix::gpu::GpuError;
use phongmix::mask::BlendMask;
use phongmix::scene::Scene;

#[test]
fn oversized_mesh_is_refused_with_a_message_and_the_renderer_keeps_working() {
    let mut offscreen = common::offscreen();
    let mask = BlendMask::default();
    let mut scene = Scene::default();
    scene.shape = scene.shape.with_resolution(65536, 65536);
    assert!(scene.validate().is_ok(), "valid per field, too large for any GPU");
    let err = offscreen.render_rgba8(&scene, &mask, (32, 32)).expect_err("too large");
    assert!(matches!(err, GpuError::MeshTooLarge { .. }), "{err}");
    assert!(err.to_string().contains("lower the resolution"), "{err}");
    let ok = offscreen.render_rgba8(&Scene::default(), &mask, (32, 32));
    assert!(ok.is_ok(), "the renderer still draws a normal scene");
}
