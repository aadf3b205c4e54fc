//! Painting the mask: the undo history's memory bound, picking the texel
//! under a pixel on the plane and the tube, and stroke-sized GPU uploads.

use glam::{DVec2, Vec2};
use phongmix::geometry::{self, Ray, pick};
use phongmix::mask::{BlendMask, Brush, DEFAULT_BUDGET_BYTES, MaskHistory, PointerSample, StrokeEngine, StrokeLayer};
use phongmix::scene::{Scene, SceneMatrices, ShapeKind, TextureTransform};

/// A pseudo-random walk of `stamps` stamp centers across a `side²` mask.
fn random_stroke(seed: u64, side: f32, stamps: usize, brush: &Brush) -> Vec<(f32, f32)> {
    let spacing = brush.spacing();
    let mut state = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407) | 1;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % 10_000) as f32 / 10_000.0
    };
    let start = (next() * side, next() * side);
    let (mut stroke, first) = StrokeEngine::begin(brush, PointerSample::mouse(start), seed);
    let mut centers: Vec<(f32, f32)> = first.iter().map(|d| d.center).collect();
    let mut at = start;
    while centers.len() < stamps {
        let angle = next() * std::f32::consts::TAU;
        at = (at.0 + angle.cos() * spacing * 8.0, at.1 + angle.sin() * spacing * 8.0);
        centers.extend(stroke.to(brush, PointerSample::mouse(at)).iter().map(|d| d.center));
    }
    centers.truncate(stamps);
    centers
}

#[test]
fn a_hundred_strokes_on_2048_squared_fit_in_64_mb_and_undo_bit_exactly() {
    // 16-bit noise: no tile is uniform, so every saved tile costs its full 2 bytes per texel.
    let noise = (0..2048u64 * 2048).map(|i| ((i.wrapping_mul(2654435761) >> 7) % 65536) as f32 / 65535.0).collect();
    let mut mask = BlendMask::from_values(2048, 2048, noise);
    let original = mask.clone();
    let mut history = MaskHistory::default();
    let brush = Brush { radius: 32.0, hardness: 0.5, flow: 0.8, ..Brush::default() };
    for k in 0..100 {
        let centers = random_stroke(k, 2048.0, 100 + (k as usize * 37) % 100, &brush);
        let mut recorder = history.begin_stroke(&mask);
        let mut stroke = StrokeLayer::new(2048, 2048);
        mask.paint(&brush, &brush.dabs_at(&centers), &mut stroke, &mut |v, f| recorder.before_stamp(v, f));
        history.commit(recorder, &mask);
    }
    let bytes = history.bytes();
    assert!(bytes <= DEFAULT_BUDGET_BYTES, "history holds {} MB", bytes >> 20);
    assert_eq!(history.undo_len(), 100, "all 100 strokes kept ({} MB)", bytes >> 20);
    let painted = mask.clone();
    while history.undo(&mut mask) {}
    assert!(
        mask.values().iter().zip(original.values()).all(|(a, b)| a.to_bits() == b.to_bits()),
        "undo all = original"
    );
    while history.redo(&mut mask) {}
    assert!(mask.values().iter().zip(painted.values()).all(|(a, b)| a.to_bits() == b.to_bits()), "redo all = painted");
    eprintln!("100 strokes: {:.1} MB of history", bytes as f64 / 1048576.0);
}

/// The pixel (as NDC) where the exact surface point at `uv` appears.
fn ndc_of(scene: &Scene, matrices: &SceneMatrices, uv: DVec2) -> DVec2 {
    let clip = matrices.clip(geometry::eval(&scene.shape, uv).position);
    DVec2::new(clip.x / clip.w, clip.y / clip.w)
}

fn assert_pick(scene: &Scene, uv: DVec2, tolerance: f64) {
    let matrices = SceneMatrices::new(scene, 1.5);
    let mesh = geometry::build(&scene.shape);
    let ray = Ray::through(matrices.model_view_projection, ndc_of(scene, &matrices, uv)).expect("a ray");
    let hit = pick(&mesh, &ray).expect("the surface is under the pixel");
    assert!((hit.uv - uv).length() < tolerance, "picked {} for {uv}", hit.uv);
    // The texel the stroke lands on, through the texture matrix.
    let (expected, got) = (matrices.texcoord(uv), matrices.texcoord(hit.uv));
    let texels = (got - expected) * 256.0;
    let scale = f64::from(scene.texture_transform.scale.max_element());
    assert!(texels.length() < 256.0 * scale * tolerance * 2.0 + 1e-6, "{texels} texels off");
}

#[test]
fn picking_finds_the_uv_under_a_pixel_with_a_texture_matrix() {
    let mut plane = Scene::with_shape(ShapeKind::Plane);
    plane.texture_transform =
        TextureTransform { scale: Vec2::new(3.0, 2.0), offset: Vec2::new(0.1, 0.2), rotation_deg: 30.0 };
    for uv in [DVec2::new(0.37, 0.61), DVec2::new(0.5, 0.5), DVec2::new(0.9, 0.1)] {
        assert_pick(&plane, uv, 1e-6);
    }
    let tube = Scene::default();
    let matrices = SceneMatrices::new(&tube, 1.5);
    let mesh = geometry::build(&tube.shape);
    let mut checked = 0;
    for k in 0..40 {
        let uv = DVec2::new(f64::from(k) / 40.0 + 0.003, 0.3 + 0.01 * f64::from(k % 7));
        let ray = Ray::through(matrices.model_view_projection, ndc_of(&tube, &matrices, uv)).unwrap();
        // A point on a silhouette can lie just outside the chord mesh: no hit there is fine.
        let Some(hit) = pick(&mesh, &ray) else { continue };
        // Another strand may be in front: only points the eye sees are compared.
        let seen =
            geometry::eval(&tube.shape, hit.uv).position.distance(geometry::eval(&tube.shape, uv).position) < 0.05;
        if seen {
            // The mesh is a chord approximation of the exact surface: uv agrees
            // to within half a grid segment in each direction.
            let (n, m) = tube.shape.resolution();
            let error = (hit.uv - uv).abs();
            assert!(error.x < 0.5 / f64::from(n) && error.y < 0.5 / f64::from(m), "picked {} for {uv}", hit.uv);
            checked += 1;
        }
    }
    assert!(checked >= 10, "enough visible points checked ({checked})");
}

#[test]
fn a_small_stroke_uploads_only_its_rectangle() {
    let mut offscreen = crate::support::offscreen();
    let scene = Scene::default();
    let mut mask = BlendMask::filled(1024, 1024, 0.0);
    mask.values_mut()[0] = 0.5;
    offscreen.render_rgba8(&scene, &mask, (64, 48)).unwrap();
    let before = offscreen.renderer.stats();
    let brush = Brush { radius: 8.0, ..Brush::default() };
    let centers = random_stroke(7, 1000.0, 3, &brush)
        .iter()
        .map(|(x, y)| (x.clamp(20.0, 1000.0), y.clamp(20.0, 1000.0)))
        .collect::<Vec<_>>();
    let rect = brush.dirty_rect(&brush.dabs_at(&centers), 1024, 1024);
    mask.paint_stroke(&brush, &centers);
    offscreen.render_rgba8(&scene, &mask, (64, 48)).unwrap();
    let uploaded = offscreen.renderer.stats().mask_bytes_uploaded - before.mask_bytes_uploaded;
    assert_eq!(uploaded, rect.area() * 2, "{rect:?}");
    assert!(uploaded < 1024 * 1024 * 2 / 100, "a small stroke uploads under 1 % of the mask ({uploaded} bytes)");
}
