//! The face of a surface at a texture coordinate, as paint-layer texels:
//! an imported model's triangle there, a grid shape's mesh cell — what a
//! fill by face covers.

use glam::DVec2;

use super::Mesh;
use super::model_atlas::triangle_texels;
use crate::scene::Shape;

/// The texels of a `size` paint layer on the face of `shape` (drawn as
/// `mesh`) at texture coordinate `uv`; empty where no face is there.
pub fn face_texels(shape: &Shape, mesh: &Mesh, uv: DVec2, size: (u32, u32)) -> Vec<u32> {
    match shape {
        Shape::Model(_) => model_face(mesh, uv, size),
        _ => grid_cell(shape.resolution(), uv, size),
    }
}

/// The triangle whose texture coordinates contain `uv` (the first one).
fn model_face(mesh: &Mesh, uv: DVec2, size: (u32, u32)) -> Vec<u32> {
    let corners = |t: &[u32]| [t[0], t[1], t[2]].map(|i| mesh.uvs.get(i as usize).map_or(DVec2::NAN, |c| c.as_dvec2()));
    mesh.indices
        .chunks_exact(3)
        .map(corners)
        .find(|c| {
            let area = (c[1] - c[0]).perp_dot(c[2] - c[0]);
            let b1 = (uv - c[0]).perp_dot(c[2] - c[0]) / area;
            let b2 = (c[1] - c[0]).perp_dot(uv - c[0]) / area;
            area.abs() > 1e-18 && b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0
        })
        .map_or_else(Vec::new, |c| triangle_texels(c, size))
}

/// The texels whose centres lie in the `n × m` grid's cell around `uv`.
fn grid_cell((n, m): (u32, u32), uv: DVec2, (width, height): (u32, u32)) -> Vec<u32> {
    if !uv.is_finite() || n == 0 || m == 0 {
        return Vec::new();
    }
    let cell = |c: f64, cells: u32| (c.clamp(0.0, 1.0 - 1e-12) * f64::from(cells)).floor();
    let (i, j) = (cell(uv.x, n), cell(uv.y, m));
    // Texel centres (x + 0.5) / width within [i / n, (i + 1) / n).
    let span = |k: f64, cells: u32, texels: u32| {
        let t = f64::from(texels) / f64::from(cells);
        let lo = (k * t - 0.5).ceil().max(0.0) as u32;
        let hi = (((k + 1.0) * t - 0.5).ceil().max(0.0) as u32).min(texels);
        lo..hi
    };
    let (xs, ys) = (span(i, n, width), span(j, m, height));
    ys.flat_map(|y| xs.clone().map(move |x| y * width + x)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_cell_covers_the_texel_centres_inside_it() {
        // 4 × 2 cells on a 16 × 8 layer: each cell is 4 × 4 texels.
        let texels = grid_cell((4, 2), DVec2::new(0.3, 0.7), (16, 8));
        assert_eq!(texels.len(), 16);
        assert!(texels.iter().all(|k| (4..8).contains(&(k % 16)) && (4..8).contains(&(k / 16))), "{texels:?}");
        let all: usize = (0..4)
            .flat_map(|i| (0..2).map(move |j| (i, j)))
            .map(|(i, j)| grid_cell((4, 2), DVec2::new((i as f64 + 0.5) / 4.0, (j as f64 + 0.5) / 2.0), (16, 8)).len())
            .sum();
        assert_eq!(all, 128, "the cells tile the layer");
    }

    #[test]
    fn a_model_face_is_its_triangle_in_texture_space() {
        let mesh = Mesh {
            uvs: vec![glam::Vec2::new(0.0, 0.0), glam::Vec2::new(1.0, 0.0), glam::Vec2::new(0.0, 1.0)],
            indices: vec![0, 1, 2],
            positions: vec![glam::Vec3::ZERO; 3],
            ..Mesh::default()
        };
        let texels = model_face(&mesh, DVec2::new(0.2, 0.2), (10, 10));
        assert_eq!(texels.len(), 55, "the centres with x + y ≤ 9: 10 + 9 + … + 1");
        assert!(model_face(&mesh, DVec2::new(0.9, 0.9), (10, 10)).is_empty(), "outside every triangle");
    }
}
