//! The hard-case catalogue on the GPU (float read-back) and in the f64
//! reference: no NaN or inf anywhere, FLIP within each case's bound, frames
//! orthonormal, and an oversized mesh refused with a clear error.

use phongmix::accuracy::hard_case_check::{check, table};
use phongmix::accuracy::hard_cases::catalogue;

#[test]
fn every_hard_case_is_finite_and_close_to_the_reference() {
    let mut offscreen = crate::support::offscreen();
    let results: Vec<_> = catalogue().iter().map(|case| check(case, &mut offscreen, (128, 96))).collect();
    let report = table(&results);
    for r in &results {
        assert!(r.passed, "{}: failed\n{report}", r.name);
        if r.refusal.is_none() {
            assert_eq!(r.gpu_non_finite, Some(0), "{}", r.name);
            assert_eq!(r.reference_non_finite, 0, "{}", r.name);
        }
    }
    assert!(results.iter().any(|r| r.refusal.is_some()), "the oversized case is refused, not drawn");
}

#[test]
fn rotation_minimizing_frame_removes_the_frenet_flip() {
    let results: Vec<_> = {
        let mut offscreen = crate::support::offscreen();
        catalogue().into_iter().take(2).map(|case| check(&case, &mut offscreen, (64, 48))).collect()
    };
    let (auto, frenet) = (&results[0], &results[1]);
    assert!(frenet.continuity_deg > 45.0, "Frenet flips: {}°", frenet.continuity_deg);
    assert!(auto.continuity_deg < 5.0, "the RMF turns smoothly: {}°", auto.continuity_deg);
}

#[test]
fn a_huge_texture_offset_renders_exactly_like_its_reduced_value() {
    use phongmix::mask::BlendMask;
    use phongmix::scene::{Scene, ShapeKind};
    let mut offscreen = crate::support::offscreen();
    let mask = BlendMask::default();
    let mut near = Scene::with_shape(ShapeKind::Plane);
    near.texture_transform.offset = glam::Vec2::new(0.25, 0.5);
    let mut far = near.clone();
    far.texture_transform.offset = glam::Vec2::new(1.0e6 + 0.25, -4.0e6 + 0.5);
    let a = offscreen.render_rgba8(&near, &mask, (128, 96)).unwrap();
    let b = offscreen.render_rgba8(&far, &mask, (128, 96)).unwrap();
    assert!(a == b, "the offset is reduced modulo one tile before it reaches f32");
}
