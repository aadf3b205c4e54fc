use std::f64::consts::{PI, TAU};

use glam::{DVec2, DVec3};

use super::*;

/// The unit sphere as phongmix parameterizes it: u = φ/2π, v = θ/π from the north pole.
fn sphere(uv: DVec2) -> DVec3 {
    let (phi, theta) = (TAU * uv.x, PI * uv.y);
    DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos())
}

/// A torus (closed in u and v, like the tube): core radius 2, tube radius 0.5.
fn torus(uv: DVec2) -> DVec3 {
    let (s, t) = (TAU * uv.x, TAU * uv.y);
    let r = 2.0 + 0.5 * t.cos();
    DVec3::new(r * s.cos(), r * s.sin(), 0.5 * t.sin())
}

fn plane(uv: DVec2) -> DVec3 {
    DVec3::new(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0)
}

fn hard(radius: f32) -> Brush {
    Brush { radius, hardness: 1.0, ..Brush::default() }
}

/// One stroke of `brush` with dabs at `centers`.
fn stamp(layer: &mut PaintLayer, atlas: &SurfaceAtlas, brush: &Brush, centers: &[(f32, f32)]) {
    let dabs: Vec<Dab> = centers.iter().map(|c| Dab::at(brush, *c)).collect();
    let mut stroke = StrokeLayer::new(layer.width(), layer.height());
    layer.paint_on_surface(atlas, brush, &dabs, &mut stroke, &mut |_, _| {});
}

/// How many texels are painted where they should not be or not where they
/// should: within `radius` (model units) of `center` on the surface.
fn misplaced(layer: &PaintLayer, atlas: &SurfaceAtlas, center: Vec3, radius: f32) -> (usize, usize) {
    let inside = (0..atlas.xs.len()).map(|k| atlas.position(k).distance(center) < radius);
    let painted = layer.coverage().values().iter().map(|c| *c > 0.0);
    let wrong = inside.zip(painted).filter(|(i, p)| i != p).count();
    (wrong, layer.coverage().values().iter().filter(|c| **c > 0.0).count())
}

#[test]
fn a_stamp_is_round_on_the_sphere_not_in_texture_space() {
    let (w, h) = (256, 128);
    let atlas = SurfaceAtlas::new(w, h, (true, false), sphere);
    // At 60° from the pole a row is sin 60° as long as the equator: the stamp is wider in texels there.
    let width_at = |v: f32| {
        let mut layer = PaintLayer::empty(w, h);
        stamp(&mut layer, &atlas, &hard(6.0), &[(128.0, v * h as f32)]);
        let row = (v * h as f32) as u32;
        (0..w).filter(|x| layer.coverage().texel(*x, row) > 0.0).count() as f64
    };
    let (equator, north) = (width_at(0.5), width_at(1.0 / 6.0));
    let expected = 1.0 / (PI / 6.0).sin();
    assert!((north / equator - expected).abs() < 0.25, "{north} / {equator} texels, expected ×{expected:.2}");
}

#[test]
fn a_stamp_at_the_pole_covers_whole_rows_and_only_the_disc() {
    let (w, h) = (256, 128);
    let atlas = SurfaceAtlas::new(w, h, (true, false), sphere);
    let mut layer = PaintLayer::empty(w, h);
    let brush = hard(5.0);
    stamp(&mut layer, &atlas, &brush, &[(40.0, 0.0)]);
    let center = atlas.position_at((40.0, 0.0));
    let (wrong, painted) = misplaced(&layer, &atlas, center, brush.radius * atlas.texel_size());
    assert_eq!(wrong, 0, "exactly the texels within the radius on the surface ({painted} painted)");
    assert!((0..w).all(|x| layer.coverage().texel(x, 0) == 1.0), "the row at the pole all round");
    let rows = (0..h).filter(|y| layer.coverage().texel(0, *y) > 0.0).count();
    assert!((1..6).contains(&rows), "a few rows from the pole ({rows})");
}

#[test]
fn a_stamp_across_the_seam_paints_both_sides_once() {
    let (w, h) = (512, 64);
    let atlas = SurfaceAtlas::new(w, h, (true, true), torus);
    let mut layer = PaintLayer::empty(w, h);
    let brush = Brush { flow: 0.5, ..hard(6.0) };
    stamp(&mut layer, &atlas, &brush, &[(0.0, 0.0)]);
    let c = |x, y| layer.coverage().texel(x, y);
    assert_eq!(c(0, 0), c(w - 1, 0), "symmetric about u = 0");
    assert_eq!(c(0, 0), c(0, h - 1), "symmetric about v = 0");
    assert!((c(0, 0) - 0.5).abs() < 1e-4, "one stamp, not two: {}", c(0, 0));
    let (wrong, painted) = misplaced(&layer, &atlas, atlas.position_at((0.0, 0.0)), brush.radius * atlas.texel_size());
    assert_eq!(wrong, 0, "{painted} painted");
}

#[test]
fn a_stamp_on_twisting_rows_is_still_exactly_the_disc() {
    // The torus with each row's texels turned one period over the rows (as
    // the tube's frame twists its rows): a row's nearest texel to the stamp
    // moves 8 columns a row, right going down and left going up.
    let (w, h) = (512, 64);
    let twisted = |uv: DVec2| torus(DVec2::new(uv.x + uv.y, uv.y));
    let atlas = SurfaceAtlas::new(w, h, (true, true), twisted);
    let brush = hard(7.0);
    for center in [(100.0, 20.0), (3.0, 62.0)] {
        let mut layer = PaintLayer::empty(w, h);
        stamp(&mut layer, &atlas, &brush, &[center]);
        let (wrong, painted) = misplaced(&layer, &atlas, atlas.position_at(center), brush.radius * atlas.texel_size());
        assert_eq!(wrong, 0, "{center:?}: {painted} painted");
        let rows = (0..h).filter(|&y| (0..w).any(|x| layer.coverage().texel(x, y) > 0.0)).count();
        assert!(rows >= 5, "{center:?}: the disc spans several twisted rows ({rows})");
    }
}

#[test]
fn a_soft_stamp_covers_each_texel_by_the_falloff_of_its_distance_on_the_surface() {
    let (w, h) = (256, 128);
    let atlas = SurfaceAtlas::new(w, h, (true, false), sphere);
    let brush = Brush { radius: 9.0, hardness: 0.2, flow: 0.7, ..Brush::default() };
    // Off the equator and off the seam: every coordinate of the centre is non-zero.
    let center_uv = (37.0, 29.0);
    let mut layer = PaintLayer::empty(w, h);
    stamp(&mut layer, &atlas, &brush, &[center_uv]);
    let center = atlas.position_at(center_uv);
    assert!(center.abs().min_element() > 0.1, "{center}");
    let radius = brush.radius * atlas.texel_size();
    let mut covered = 0;
    for (k, &got) in layer.coverage().values().iter().enumerate() {
        let weight = crate::mask::falloff(atlas.position(k).distance(center) / radius, brush.hardness);
        let expected = crate::mask::blend_toward(0.0, 1.0, weight * brush.flow);
        assert!((got - expected).abs() < 1e-4, "texel {k}: {got} vs {expected}");
        covered += usize::from(got > 0.0);
    }
    assert!(covered > 100, "{covered} texels covered");
}

#[test]
fn small_stamps_on_a_closed_surface_cover_exactly_their_disc() {
    // Radii of a texel or two, where the row and column windows' one-texel
    // margins decide whether a row or a column is searched at all.
    let (w, h) = (256, 64);
    let atlas = SurfaceAtlas::new(w, h, (true, true), torus);
    for radius in [0.5, 0.9, 1.4, 2.2] {
        for k in 0..25 {
            let center = (100.0 + (k % 5) as f32 * 0.2, 30.0 + (k / 5) as f32 * 0.2);
            let mut layer = PaintLayer::empty(w, h);
            stamp(&mut layer, &atlas, &hard(radius), &[center]);
            let (wrong, painted) = misplaced(&layer, &atlas, atlas.position_at(center), radius * atlas.texel_size());
            assert_eq!(wrong, 0, "radius {radius} at {center:?}: {painted} painted");
        }
    }
}

#[test]
fn a_stroke_across_the_seam_leaves_no_gap() {
    let (w, h) = (512, 64);
    let atlas = SurfaceAtlas::new(w, h, (true, true), torus);
    let mut layer = PaintLayer::empty(w, h);
    let brush = hard(3.0);
    let start = (w as f32 - 20.0, 32.0);
    // The pointer's next pick is just past the seam, at u ≈ 0: unwrapped next to the start.
    let next = atlas.unwrap_near((20.0, 32.0), start);
    assert_eq!(next, (w as f32 + 20.0, 32.0));
    let (mut engine, mut dabs) = crate::mask::StrokeEngine::begin(&brush, crate::mask::PointerSample::mouse(start), 1);
    dabs.extend(engine.to(&brush, crate::mask::PointerSample::mouse(next)));
    let mut stroke = StrokeLayer::new(w, h);
    layer.paint_on_surface(&atlas, &brush, &dabs, &mut stroke, &mut |_, _| {});
    for x in (w - 20..w).chain(0..20) {
        assert_eq!(layer.coverage().texel(x, 32), 1.0, "texel {x} on the stroke");
    }
}

#[test]
fn an_open_edge_does_not_wrap() {
    let (w, h) = (64, 64);
    let atlas = SurfaceAtlas::new(w, h, (false, false), plane);
    let mut layer = PaintLayer::empty(w, h);
    stamp(&mut layer, &atlas, &hard(4.0), &[(0.0, 0.0)]);
    assert_eq!(layer.coverage().texel(0, 0), 1.0);
    assert_eq!(layer.coverage().texel(w - 1, 0), 0.0);
    assert_eq!(layer.coverage().texel(0, h - 1), 0.0);
}

#[test]
fn the_eraser_removes_coverage_and_keeps_the_value() {
    let (w, h) = (128, 64);
    let atlas = SurfaceAtlas::new(w, h, (true, false), sphere);
    let mut layer = PaintLayer::empty(w, h);
    stamp(&mut layer, &atlas, &Brush { value: 0.4, ..hard(8.0) }, &[(64.0, 32.0)]);
    assert!((layer.value_at(64, 32) - 0.4).abs() < 1e-4);
    let soft = Brush { mode: crate::mask::BrushMode::Erase, flow: 0.5, ..hard(8.0) };
    stamp(&mut layer, &atlas, &soft, &[(64.0, 32.0)]);
    assert!((layer.coverage().texel(64, 32) - 0.5).abs() < 1e-4);
    assert!((layer.value_at(64, 32) - 0.4).abs() < 1e-4, "erasing keeps the value, lowers the coverage");
    stamp(&mut layer, &atlas, &Brush { value: 1.0, flow: 0.5, ..hard(8.0) }, &[(64.0, 32.0)]);
    let (v, c) = (layer.value_at(64, 32), layer.coverage().texel(64, 32));
    assert!(
        (c - 0.75).abs() < 1e-4 && (v - (0.4 * 0.5 * 0.5 + 0.5) / 0.75).abs() < 1e-4,
        "paint over paint: {v} at {c}"
    );
    stamp(&mut layer, &atlas, &Brush { mode: crate::mask::BrushMode::Erase, ..hard(8.0) }, &[(64.0, 32.0)]);
    assert!(layer.is_empty(), "erased back to nothing");
}

#[test]
fn the_undo_footprint_covers_every_texel_a_stamp_changes() {
    let (w, h) = (256, 128);
    let atlas = SurfaceAtlas::new(w, h, (true, false), sphere);
    for center in [(10.0, 1.0), (250.0, 64.0), (128.0, 127.0)] {
        let mut layer = PaintLayer::empty(w, h);
        let mut footprints = Vec::new();
        let (brush, mut stroke) = (hard(9.0), StrokeLayer::new(w, h));
        layer.paint_on_surface(&atlas, &brush, &[Dab::at(&brush, center)], &mut stroke, &mut |_, f| footprints.push(f));
        let (x0, y0, x1, y1) = footprints[0];
        for (k, c) in layer.coverage().values().iter().enumerate() {
            if *c > 0.0 {
                let (x, y) = ((k % w as usize) as i64, (k / w as usize) as i64);
                let in_x = (x0..x1).any(|u| u.rem_euclid(i64::from(w)) == x);
                assert!(in_x && (y0..y1).contains(&y), "texel ({x}, {y}) outside {:?} for {center:?}", footprints[0]);
            }
        }
    }
}

#[test]
fn the_footprint_outline_encloses_exactly_the_rows_and_ends_a_dab_paints() {
    let (w, h) = (256, 128);
    let atlas = SurfaceAtlas::new(w, h, (true, false), sphere);
    for center in [(37.0, 29.0), (250.0, 64.0), (128.0, 2.0)] {
        let mut layer = PaintLayer::empty(w, h);
        stamp(&mut layer, &atlas, &hard(9.0), &[center]);
        let outline = atlas.footprint_outline(9.0, center);
        let rows = outline.len() / 2;
        let painted_rows = (0..h).filter(|&y| (0..w).any(|x| layer.coverage().texel(x, y) > 0.0)).count();
        assert_eq!(rows, painted_rows, "{center:?}: one left and one right end per painted row");
        for &(x, y) in &outline[..rows] {
            let (x, y) = ((x as i64).rem_euclid(i64::from(w)) as u32, y as u32);
            assert!(layer.coverage().texel(x, y) > 0.0, "{center:?}: the left end ({x}, {y}) is painted");
            let before = (i64::from(x) - 1).rem_euclid(i64::from(w)) as u32;
            let whole_row = (0..w).all(|k| layer.coverage().texel(k, y) > 0.0);
            assert!(
                whole_row || layer.coverage().texel(before, y) == 0.0,
                "{center:?}: and the texel before it is not"
            );
        }
    }
}
