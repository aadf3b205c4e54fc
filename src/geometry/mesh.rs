//! The one mesh type every shape builds: a grid of vertices with the seed's attributes.

use glam::{Vec2, Vec3};

pub use crate::mesh::Mesh;

/// Grids with fewer vertices build on one thread (a thread costs more than it saves).
const PARALLEL_MIN_VERTICES: usize = 50_000;

impl Mesh {
    /// The (N + 1) × (M + 1) grid mesh whose vertices `fill` pushes, in
    /// order `(i, j)` with j fastest, written into `spare`'s arrays when
    /// given (see [`super::build_reusing`]). Large grids build their indices
    /// on a second thread meanwhile (the index list is as big as the vertex
    /// data); a spare of the same grid keeps its indices.
    pub fn grid(n: u32, m: u32, spare: Option<Mesh>, fill: impl FnOnce(&mut Mesh)) -> Self {
        let vertices = (n as usize + 1) * (m as usize + 1);
        let mut mesh = spare.unwrap_or_else(|| Self {
            positions: Vec::new(),
            normals: Vec::new(),
            tangents: Vec::new(),
            handedness: Vec::new(),
            uvs: Vec::new(),
            indices: Vec::new(),
            resolution: (0, 0),
        });
        let same_grid = mesh.resolution == (n, m) && mesh.indices.len() == n as usize * m as usize * 6;
        for stream in [&mut mesh.positions, &mut mesh.normals, &mut mesh.tangents] {
            stream.clear();
            stream.reserve(vertices);
        }
        mesh.uvs.clear();
        mesh.uvs.reserve(vertices);
        // A grid's surface (tube, sphere, plane) is right-handed everywhere:
        // `normal × tangent` points toward −v (`geometry::PARAMETRIC_HANDEDNESS`).
        mesh.handedness.clear();
        mesh.handedness.resize(vertices, super::PARAMETRIC_HANDEDNESS as f32);
        mesh.resolution = (n, m);
        let mut indices = std::mem::take(&mut mesh.indices);
        if same_grid {
            fill(&mut mesh);
        } else if vertices < PARALLEL_MIN_VERTICES {
            fill(&mut mesh);
            grid_indices_into(n, m, &mut indices);
        } else {
            std::thread::scope(|scope| {
                let worker = scope.spawn(|| grid_indices_into(n, m, &mut indices));
                fill(&mut mesh);
                worker.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            });
        }
        mesh.indices = indices;
        debug_assert_eq!(mesh.vertex_count(), vertices);
        mesh
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Appends one vertex.
    pub fn push(&mut self, position: Vec3, normal: Vec3, tangent: Vec3, uv: Vec2) {
        self.positions.push(position);
        self.normals.push(normal);
        self.tangents.push(tangent);
        self.uvs.push(uv);
    }
}

/// Indices of the two triangles of each grid cell; vertex `(i, j)` is `i·(M+1) + j`
/// (the seed's loop order: i along, j around).
pub fn grid_indices(n: u32, m: u32) -> Vec<u32> {
    let mut indices = Vec::new();
    grid_indices_into(n, m, &mut indices);
    indices
}

/// [`grid_indices`] written into `indices` (cleared first; its memory reused).
fn grid_indices_into(n: u32, m: u32, indices: &mut Vec<u32>) {
    let row = m + 1;
    indices.clear();
    indices.reserve(n as usize * m as usize * 6);
    // The first row of quads, then each further row as it shifted by whole
    // rows of vertices (a map over a slice: sized once, vectorized).
    let first: Vec<u32> = (0..m).flat_map(|j| [j, j + row, j + 1, j + 1, j + row, j + row + 1]).collect();
    for i in 0..n {
        let offset = i * row;
        indices.extend(first.iter().map(|v| v + offset));
    }
}

/// Texcoord `(i/N, j/M)` of grid vertex `(i, j)`, exact at the ends.
pub fn grid_uv(i: u32, j: u32, n: u32, m: u32) -> Vec2 {
    Vec2::new(i as f32 / n as f32, j as f32 / m as f32)
}
