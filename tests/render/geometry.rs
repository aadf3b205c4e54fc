//! Mesh invariants of the tube, sphere and plane (issue: rendering core).

use glam::{DVec2, Vec3};
use phongmix::geometry::{self, Mesh, ToroidalSpiral, frenet_frame};
use phongmix::scene::{Plane, Shape, Sphere, Tube};

fn shapes() -> Vec<Shape> {
    vec![
        Shape::Tube(Tube { segments_along: 120, segments_around: 12, ..Tube::default() }),
        Shape::Sphere(Sphere { segments_around: 40, segments_pole_to_pole: 20, ..Sphere::default() }),
        Shape::Plane(Plane { segments: 7, ..Plane::default() }),
    ]
}

fn vertex(mesh: &Mesh, i: u32, j: u32) -> usize {
    (i * (mesh.resolution.1 + 1) + j) as usize
}

#[test]
fn vertex_and_index_counts_follow_the_grid() {
    for shape in shapes() {
        let mesh = geometry::build(&shape);
        let (n, m) = shape.resolution();
        let vertices = ((n + 1) * (m + 1)) as usize;
        assert_eq!(mesh.vertex_count(), vertices, "{shape:?}");
        for stream in [mesh.normals.len(), mesh.tangents.len(), mesh.uvs.len()] {
            assert_eq!(stream, vertices);
        }
        assert_eq!(mesh.triangle_count(), (2 * n * m) as usize);
        assert!(mesh.indices.iter().all(|&k| (k as usize) < vertices));
    }
}

#[test]
fn texcoords_are_exactly_i_over_n_and_j_over_m() {
    for shape in shapes() {
        let mesh = geometry::build(&shape);
        let (n, m) = mesh.resolution;
        for i in 0..=n {
            for j in 0..=m {
                let uv = mesh.uvs[vertex(&mesh, i, j)];
                assert_eq!(uv.x, i as f32 / n as f32);
                assert_eq!(uv.y, j as f32 / m as f32);
            }
        }
    }
}

#[test]
fn normals_are_unit_and_perpendicular_to_tangents() {
    for shape in shapes() {
        let mesh = geometry::build(&shape);
        for (n, t) in mesh.normals.iter().zip(&mesh.tangents) {
            assert!((n.length() - 1.0).abs() < 1e-5, "{shape:?}: |N| = {}", n.length());
            assert!((t.length() - 1.0).abs() < 1e-5, "{shape:?}: |T| = {}", t.length());
            assert!(n.dot(*t).abs() < 1e-5, "{shape:?}: N·T = {}", n.dot(*t));
        }
    }
}

#[test]
fn tube_seam_row_and_column_repeat_the_first_exactly() {
    let shape = shapes()[0].clone();
    let mesh = geometry::build(&shape);
    let (n, m) = mesh.resolution;
    let same = |a: usize, b: usize| {
        assert_eq!(mesh.positions[a], mesh.positions[b]);
        assert_eq!(mesh.normals[a], mesh.normals[b]);
        assert_eq!(mesh.tangents[a], mesh.tangents[b]);
    };
    for j in 0..=m {
        same(vertex(&mesh, 0, j), vertex(&mesh, n, j));
    }
    for i in 0..=n {
        same(vertex(&mesh, i, 0), vertex(&mesh, i, m));
    }
}

#[test]
fn sphere_seam_matches_and_poles_have_finite_tangents() {
    let shape = shapes()[1].clone();
    let mesh = geometry::build(&shape);
    let (n, m) = mesh.resolution;
    for j in 0..=m {
        assert_eq!(mesh.positions[vertex(&mesh, 0, j)], mesh.positions[vertex(&mesh, n, j)]);
    }
    for i in 0..=n {
        for j in [0, m] {
            let t = mesh.tangents[vertex(&mesh, i, j)];
            assert!(t.is_finite() && (t.length() - 1.0).abs() < 1e-5);
        }
    }
}

#[test]
fn tube_frenet_frames_are_orthonormal_and_vertices_lie_on_the_tube() {
    let tube = Tube::default();
    let curve = ToroidalSpiral::of(&tube);
    for k in 0..1000 {
        let t = f64::from(k) * std::f64::consts::TAU / 1000.0;
        let f = frenet_frame(curve.first_derivative(t), curve.second_derivative(t));
        for v in [f.tangent, f.normal, f.binormal] {
            assert!((v.length() - 1.0).abs() < 1e-5);
        }
        assert!(f.tangent.dot(f.normal).abs() < 1e-5);
        assert!(f.tangent.dot(f.binormal).abs() < 1e-5);
        assert!(f.normal.dot(f.binormal).abs() < 1e-5);
        assert!((f.tangent.cross(f.normal) - f.binormal).length() < 1e-5, "right-handed");
    }
    let shape = Shape::Tube(tube);
    let mesh = geometry::build(&shape);
    let (n, m) = mesh.resolution;
    for i in (0..=n).step_by(37) {
        let center = curve.position(ToroidalSpiral::parameter(f64::from(i) / f64::from(n))).as_vec3();
        for j in 0..=m {
            let k = vertex(&mesh, i, j);
            let offset = mesh.positions[k] - center;
            assert!((offset.length() - tube.radius).abs() < 1e-5, "vertex at distance R from C(t)");
            assert!((offset / tube.radius - mesh.normals[k]).length() < 1e-4, "normal = (P − C)/R");
        }
    }
}

#[test]
fn mesh_vertices_agree_with_the_exact_surface() {
    for shape in shapes() {
        let mesh = geometry::build(&shape);
        let surface = geometry::Surface::new(&shape);
        let (n, m) = mesh.resolution;
        for i in 0..=n {
            for j in 0..=m {
                let uv = DVec2::new(f64::from(i) / f64::from(n), f64::from(j) / f64::from(m));
                let exact = surface.eval(uv);
                let k = vertex(&mesh, i, j);
                let close = |a: Vec3, b: glam::DVec3| (a.as_dvec3() - b).length() < 1e-5;
                assert!(close(mesh.positions[k], exact.position), "{shape:?} ({i},{j})");
                assert!(close(mesh.normals[k], exact.normal));
                assert!(close(mesh.tangents[k], exact.tangent));
            }
        }
    }
}

/// The normal map's frame on every parametric surface: the tangent points
/// along +u and `normal × tangent` up the texture (toward −v, rows grow
/// down the image), so `geometry::PARAMETRIC_HANDEDNESS` (+1) is right on
/// the tube (each frame), the sphere and the plane; the meshes carry it.
#[test]
fn every_parametric_surface_is_right_handed_up_its_texture() {
    use phongmix::scene::TubeFrame;
    let mut surfaces = shapes();
    for frame in [TubeFrame::Frenet, TubeFrame::RotationMinimizing] {
        surfaces.push(Shape::Tube(Tube { frame, segments_along: 120, segments_around: 12, ..Tube::default() }));
    }
    let eps = 1e-5;
    for shape in surfaces {
        let mesh = geometry::build(&shape);
        assert!(mesh.handedness.iter().all(|h| f64::from(*h) == geometry::PARAMETRIC_HANDEDNESS));
        assert_eq!(mesh.handedness.len(), mesh.vertex_count());
        for (i, j) in (1..16).flat_map(|i| (1..16).map(move |j| (i, j))) {
            let uv = DVec2::new(f64::from(i) / 16.0, f64::from(j) / 16.0);
            let at = |d: DVec2| geometry::eval(&shape, uv + d).position;
            let (du, dv) = (at(DVec2::X * eps) - at(-DVec2::X * eps), at(DVec2::Y * eps) - at(-DVec2::Y * eps));
            let p = geometry::eval(&shape, uv);
            let up = p.normal.cross(p.tangent).dot(-dv) * geometry::PARAMETRIC_HANDEDNESS;
            assert!(up > 0.0 && p.tangent.dot(du) > 0.0, "{shape:?} at {uv}: up {up}, along {}", p.tangent.dot(du));
        }
    }
}
