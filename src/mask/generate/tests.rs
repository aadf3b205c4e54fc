use glam::{DVec2, DVec3};

use super::*;

fn torus(uv: DVec2) -> DVec3 {
    let (s, t) = (std::f64::consts::TAU * uv.x, std::f64::consts::TAU * uv.y);
    let r = 2.0 + 0.5 * t.cos();
    DVec3::new(r * s.cos(), r * s.sin(), 0.5 * t.sin())
}

fn sphere(radius: f64) -> impl Fn(DVec2) -> DVec3 + Sync {
    move |uv: DVec2| {
        let (phi, theta) = (std::f64::consts::TAU * uv.x, std::f64::consts::PI * uv.y);
        DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()) * radius
    }
}

#[test]
fn noise_is_seamless_across_both_seams_of_a_closed_surface() {
    let (w, h) = (512u32, 128u32);
    let atlas = SurfaceAtlas::new(w, h, (true, true), torus);
    let field = surface_field(&atlas, &Generator::Noise { scale: 3.0, seed: 7 }).expect("a surface field");
    let at = |x: u32, y: u32| field[(y * w + x) as usize];
    // Neighbours across a seam differ no more than neighbours inside the layer do.
    let inside = (0..h).map(|y| (at(100, y) - at(101, y)).abs()).fold(0.0, f32::max);
    let across_u = (0..h).map(|y| (at(w - 1, y) - at(0, y)).abs()).fold(0.0, f32::max);
    let across_v = (0..w).map(|x| (at(x, h - 1) - at(x, 0)).abs()).fold(0.0, f32::max);
    let inside_v = (0..w).map(|x| (at(x, 60) - at(x, 61)).abs()).fold(0.0, f32::max);
    assert!(across_u <= 2.0 * inside.max(1e-3), "across u: {across_u} vs {inside}");
    assert!(across_v <= 2.0 * inside_v.max(1e-3), "across v: {across_v} vs {inside_v}");
    let (lo, hi) = field.iter().fold((1.0f32, 0.0f32), |(a, b), v| (a.min(*v), b.max(*v)));
    assert!(lo < 0.35 && hi > 0.65, "the noise varies: {lo}…{hi}");
    let other = surface_field(&atlas, &Generator::Noise { scale: 3.0, seed: 8 }).expect("a surface field");
    assert_ne!(field, other, "another seed, another noise");
}

#[test]
fn height_runs_from_zero_at_the_bottom_to_one_at_the_top() {
    let atlas = SurfaceAtlas::new(64, 32, (true, false), sphere(2.0));
    let field = surface_field(&atlas, &Generator::Height { axis: 2 }).expect("a surface field");
    let (lo, hi) = field.iter().fold((1.0f32, 0.0f32), |(a, b), v| (a.min(*v), b.max(*v)));
    assert!(lo.abs() < 1e-6 && (hi - 1.0).abs() < 1e-6);
    assert!(field[0] > 0.99 && field[field.len() - 1] < 0.01, "the north pole (v = 0) is the top");
}

#[test]
fn the_curvature_of_a_sphere_is_its_inverse_radius_and_a_plane_is_flat() {
    for radius in [0.5f64, 2.0] {
        let atlas = SurfaceAtlas::new(256, 128, (true, false), sphere(radius));
        // Away from the poles, where texels are square enough.
        let k = 64 * 256 + 17;
        let h = mean_curvature(&atlas, k).expect("covered neighbours").abs();
        assert!((f64::from(h) - 1.0 / radius).abs() < 0.02 / radius, "radius {radius}: |H| = {h}");
    }
    let flat = SurfaceAtlas::new(32, 32, (false, false), |uv| DVec3::new(uv.x * 2.0, uv.y * 2.0, 0.0));
    assert!(mean_curvature(&flat, 16 * 32 + 16).expect("inside").abs() < 1e-4);
    assert_eq!(mean_curvature(&flat, 0), None, "an edge texel has no left neighbour");
}

#[test]
fn levels_stretch_threshold_and_invert() {
    let levels = Levels { black: 0.2, white: 0.6, threshold: None, invert: false };
    assert_eq!((levels.apply(0.1), levels.apply(0.9)), (0.0, 1.0));
    assert!((levels.apply(0.4) - 0.5).abs() < 1e-6);
    let hard = Levels { threshold: Some(0.5), ..levels };
    assert_eq!((hard.apply(0.39), hard.apply(0.41)), (0.0, 1.0));
    assert_eq!(Levels { invert: true, ..levels }.apply(0.9), 0.0);
    assert_eq!(levels.apply(f32::NAN), 0.0, "a NaN becomes 0, not NaN");
}
