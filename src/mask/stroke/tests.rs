use super::*;
use crate::mask::PressureUse;

fn distance(a: (f32, f32), b: (f32, f32)) -> f32 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

fn stroke(brush: &Brush, points: &[(f32, f32)]) -> Vec<Dab> {
    let (mut engine, mut dabs) = StrokeEngine::begin(brush, PointerSample::mouse(points[0]), 7);
    for p in &points[1..] {
        dabs.extend(engine.to(brush, PointerSample::mouse(*p)));
    }
    dabs
}

#[test]
fn dabs_are_exactly_one_spacing_apart_along_the_path_across_pointer_events() {
    let brush = Brush { radius: 10.0, spacing: 0.3, ..Brush::default() };
    // A straight path cut into uneven pointer moves: every gap is the spacing.
    let points: Vec<(f32, f32)> = [0.0, 0.4, 1.1, 7.9, 8.0, 20.5, 33.3, 64.0].iter().map(|x| (*x + 5.0, 9.0)).collect();
    let dabs = stroke(&brush, &points);
    assert_eq!(dabs.len(), 1 + (64.0f32 / 3.0).floor() as usize);
    for w in dabs.windows(2) {
        assert!((distance(w[0].center, w[1].center) - 3.0).abs() < 1e-4, "{:?} → {:?}", w[0].center, w[1].center);
        assert_eq!(w[1].from, w[0].center, "smudge drags from the previous dab");
    }
    // Around a corner the spacing is measured along the path.
    let dabs = stroke(&brush, &[(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)]);
    let along: Vec<f32> = dabs.iter().map(|d| d.center.0 + d.center.1).collect();
    for w in along.windows(2) {
        assert!((w[1] - w[0] - 3.0).abs() < 1e-4, "{along:?}");
    }
}

#[test]
fn the_stabilizer_trails_the_pointer_by_its_string_and_catches_up_at_the_end() {
    let brush = Brush { radius: 4.0, stabilizer: 2.5, spacing: 0.25, ..Brush::default() };
    let (mut engine, _) = StrokeEngine::begin(&brush, PointerSample::mouse((0.0, 0.0)), 1);
    assert!(engine.to(&brush, PointerSample::mouse((6.0, 8.0))).is_empty(), "slack: 10 texels of string");
    let dabs = engine.to(&brush, PointerSample::mouse((30.0, 40.0)));
    assert!((distance(engine.brush_point(), (30.0, 40.0)) - 10.0).abs() < 1e-4, "taut at its length");
    assert!(dabs.iter().all(|d| distance(d.center, (0.0, 0.0)) <= 40.0 + 1e-3), "no dab beyond the brush point");
    let end = engine.finish(&brush, PointerSample::mouse((30.0, 40.0)));
    assert_eq!(engine.brush_point(), (30.0, 40.0));
    assert!(!end.is_empty() && distance(end[end.len() - 1].center, (30.0, 40.0)) < 1.0 + 1e-3);
    // Jitter-free dabs of a stabilized stroke lie on the smoothed path: a zig-zag smaller than the string is flattened.
    let (mut engine, _) = StrokeEngine::begin(&brush, PointerSample::mouse((0.0, 0.0)), 1);
    let mut dabs = Vec::new();
    for k in 1..=40 {
        let y = if k % 2 == 0 { 3.0 } else { -3.0 };
        dabs.extend(engine.to(&brush, PointerSample::mouse((k as f32 * 2.0, y))));
    }
    let wobble = dabs.iter().map(|d| d.center.1.abs()).fold(0.0, f32::max);
    assert!(wobble < 1.5, "the zig-zag of ±3 texels stays within {wobble}");
}

#[test]
fn jitter_stays_within_its_reach_and_repeats_with_the_seed() {
    let brush = Brush { radius: 8.0, jitter_size: 0.5, jitter_position: 0.75, ..Brush::default() };
    let line = [(0.0, 0.0), (400.0, 0.0)];
    let dabs = stroke(&brush, &line);
    assert!(dabs.len() > 150);
    assert!(dabs.iter().all(|d| d.radius <= 8.0 && d.radius >= 4.0 - 1e-4), "radius within ×0.5–1");
    assert!(dabs.iter().all(|d| d.center.1.abs() <= 6.0 + 1e-4), "within 0.75 radii of the path");
    let spread = dabs.iter().map(|d| d.center.1.abs()).fold(0.0, f32::max);
    assert!(spread > 4.0, "jitter actually moves dabs: {spread}");
    assert_eq!(dabs, stroke(&brush, &line), "the same seed, the same dabs");
    let (_, other) = StrokeEngine::begin(&brush, PointerSample::mouse((0.0, 0.0)), 8);
    assert_ne!(other[0], dabs[0], "another seed, other dabs");
}

#[test]
fn pressure_scales_size_and_opacity_only_where_asked_and_is_interpolated() {
    let both =
        Brush { radius: 10.0, opacity: 0.8, pressure: PressureUse { size: true, opacity: true }, ..Brush::default() };
    let (mut engine, first) = StrokeEngine::begin(&both, PointerSample { at: (0.0, 0.0), pressure: 0.5 }, 3);
    assert_eq!((first[0].radius, first[0].opacity), (5.0, 0.4));
    let dabs = engine.to(&both, PointerSample { at: (100.0, 0.0), pressure: 1.0 });
    assert!(dabs.windows(2).all(|w| w[1].radius >= w[0].radius), "growing with the pressure");
    for d in &dabs {
        let expected = 0.5 + 0.5 * d.center.0 / 100.0;
        assert!((d.radius - 10.0 * expected).abs() < 1e-3, "{d:?}");
    }
    let none = Brush { pressure: PressureUse::default(), ..both };
    let (_, first) = StrokeEngine::begin(&none, PointerSample { at: (0.0, 0.0), pressure: 0.2 }, 3);
    assert_eq!((first[0].radius, first[0].opacity), (10.0, 0.8), "a mouse brush ignores pressure");
}

#[test]
fn a_straight_line_ignores_the_stabilizer_and_a_jump_lays_no_line() {
    let brush = Brush { radius: 4.0, stabilizer: 5.0, ..Brush::default() };
    let (mut engine, _) = StrokeEngine::begin(&brush, PointerSample::mouse((0.0, 0.0)), 1);
    let line = engine.line_to(&brush, PointerSample::mouse((50.0, 0.0)));
    assert_eq!(line.len(), 50, "every texel along 50 texels");
    assert_eq!(engine.brush_point(), (50.0, 0.0));
    let jumped = engine.jump(&brush, PointerSample::mouse((500.0, 3.0)));
    assert_eq!(jumped.len(), 1);
    assert_eq!(jumped[0].center, (500.0, 3.0));
    let huge = Brush { radius: 0.5, spacing: 0.01, ..Brush::default() };
    let (mut engine, _) = StrokeEngine::begin(&huge, PointerSample::mouse((0.0, 0.0)), 1);
    assert!(engine.to(&huge, PointerSample::mouse((1e9, 0.0))).len() <= MAX_DABS_PER_SEGMENT);
    assert!(engine.to(&huge, PointerSample::mouse((f32::NAN, 0.0))).is_empty(), "a NaN pointer lays nothing");
}
