//! Property tests over random valid scenes: geometry stays finite with
//! orthonormal frames, and shading of arbitrary (even degenerate) directions
//! stays finite and within [0, the largest possible value].

use glam::{DVec3, Vec3};
use proptest::prelude::*;

use phongmix::geometry::{self, SurfacePoint, ToroidalSpiral, angle_between, rotation_minimizing_normals};
use phongmix::scene::{Light, LightKind, Material, Plane, Scene, SceneMatrices, Shape, Sphere, Tube, TubeFrame};
use phongmix::shading::{BlendedMaterial, Lights, phong, vertex_stage};

fn tube() -> impl Strategy<Value = Shape> {
    (0u32..9, 0u32..9, 0.0f32..5.0, 0.0f32..3.0, 0.001f32..2.0, 3u32..64, 3u32..24, 0usize..3).prop_map(
        |(p, q, a, b, radius, segments_along, segments_around, frame)| {
            let frame = [TubeFrame::Frenet, TubeFrame::RotationMinimizing, TubeFrame::Auto][frame];
            Shape::Tube(Tube { p, q, a, b, radius, segments_along, segments_around, frame })
        },
    )
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        tube(),
        (0.001f32..100.0, 3u32..64, 3u32..64).prop_map(|(radius, n, m)| Shape::Sphere(Sphere {
            radius,
            segments_around: n,
            segments_pole_to_pole: m
        })),
        (0.001f32..100.0, 3u32..64).prop_map(|(size, segments)| Shape::Plane(Plane { size, segments })),
    ]
}

fn vec3(range: std::ops::Range<f32>) -> impl Strategy<Value = Vec3> {
    (range.clone(), range.clone(), range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn material() -> impl Strategy<Value = Material> {
    (vec3(0.0..2.0), vec3(0.0..2.0), vec3(0.0..2.0), prop_oneof![Just(0.0f32), 0.0f32..1.0e4]).prop_map(
        |(ambient, diffuse, specular, shininess)| Material {
            ambient,
            diffuse,
            specular,
            shininess,
            normal_map: Default::default(),
        },
    )
}

/// Directions including exact zeros and near-zeros, the cases normalize must survive.
fn direction() -> impl Strategy<Value = DVec3> {
    prop_oneof![
        Just(DVec3::ZERO),
        (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_map(|(x, y, z)| DVec3::new(x, y, z)),
        (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_map(|(x, y, z)| DVec3::new(x, y, z) * 1e-13),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn meshes_are_finite_with_orthonormal_frames(shape in shape()) {
        let mesh = geometry::build(&shape);
        for ((p, n), t) in mesh.positions.iter().zip(&mesh.normals).zip(&mesh.tangents) {
            prop_assert!(p.is_finite() && n.is_finite() && t.is_finite(), "{shape:?}");
            prop_assert!((n.length() - 1.0).abs() < 1e-5 && (t.length() - 1.0).abs() < 1e-5, "{shape:?}: unit");
            prop_assert!(n.dot(*t).abs() < 1e-5, "{shape:?}: T ⊥ N ({})", n.dot(*t));
        }
        for tri in mesh.indices.chunks(3) {
            let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[tri[k] as usize]);
            prop_assert!((b - a).cross(c - a).is_finite(), "{shape:?}: triangle normal");
        }
    }

    #[test]
    fn shading_any_directions_is_finite_and_bounded(
        position in direction(),
        normal in direction(),
        tangent in direction(),
        lights in prop::collection::vec((vec3(-5.0..5.0), any::<bool>(), 0.0f32..3.0), 1..=8),
        eye_distance in 0.0f32..10.0,
        materials in (material(), material()),
        beta in -1.0f64..2.0,
        model_scale in vec3(-2.0..2.0),
    ) {
        let lights = lights
            .iter()
            .map(|&(position, directional, intensity)| {
                let kind = if directional { LightKind::Directional } else { LightKind::Point };
                Light { kind, position, intensity, ..Light::default() }
            })
            .collect();
        let mut scene = Scene { lights, ..Scene::default() };
        scene.camera.distance = eye_distance.max(1e-6);
        scene.model_scale = model_scale;
        scene.materials = [materials.0, materials.1];
        let matrices = SceneMatrices::new(&scene, 1.5);
        let dirs = vertex_stage(&matrices, &SurfacePoint { position, normal, tangent });
        let m = phongmix::shading::blend(&scene.materials, beta);
        let lights = Lights::of(&scene);
        let color = phong(&m, &lights, &dirs);
        let radiance: DVec3 = lights.shining().iter().sum();
        let max = |b: &BlendedMaterial| b.ambient * lights.ambient + (b.diffuse + b.specular) * radiance;
        prop_assert!(color.is_finite(), "{color}");
        prop_assert!(color.min_element() >= 0.0, "{color}");
        prop_assert!((color - max(&m)).max_element() <= 1e-9, "{color} > {}", max(&m));
    }

    #[test]
    fn rotation_minimizing_frames_never_flip(p in 0u32..8, q in 0u32..8, a in 0.0f64..3.0, b in 0.0f64..2.0) {
        let curve = ToroidalSpiral { p: f64::from(p), q: f64::from(q), a, b };
        let (normals, _) = rotation_minimizing_normals(&curve, 4096);
        prop_assert!(angle_between(normals[4096], normals[0]) < 1e-6, "closes");
        let step = std::f64::consts::TAU / 4096.0;
        for (k, w) in normals.windows(2).enumerate() {
            let t = step * k as f64;
            let turn = angle_between(curve.first_derivative(t), curve.first_derivative(t + step));
            let frame_turn = angle_between(w[0], w[1]);
            prop_assert!(w[0].is_finite() && (w[0].length() - 1.0).abs() < 1e-9);
            // A rotation-minimizing normal turns no more than the tangent does, plus the spread closure twist.
            prop_assert!(frame_turn <= turn + 1e-3 + 0.01, "k={k}: frame {frame_turn} vs tangent {turn}");
        }
    }
}
