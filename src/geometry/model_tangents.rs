//! Tangents of an imported model: MikkTSpace (`bevy_mikktspace`), the basis
//! every baker and engine agrees on, run on all cores; face averages where
//! the topology would make MikkTSpace quadratic.
//!
//! MikkTSpace's tangent at a corner depends only on the faces around that
//! corner's vertex (as it welds vertices: equal position, normal and
//! texture coordinate). So the faces are cut into ranges, and each range
//! runs MikkTSpace on itself plus the faces that share a welded vertex with
//! it (its halo): the range's own corners come out as one run over the
//! whole mesh gives them, the halo's are discarded.

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

use super::any_perpendicular;
use super::grouping::{Buckets, unique_ids};

/// MikkTSpace's work grows with the square of the corners that share one
/// vertex (its sub-groups compare every face around a vertex with every
/// other); above this many times the corner count it would take, the
/// tangents come from [`face_average_tangents`] instead (linear).
const MIKK_WORK_PER_CORNER: u64 = 64;

/// Below this many faces MikkTSpace runs once (a range's halo and the
/// threads cost more than they save).
const PARALLEL_MIN_FACES: usize = 1 << 15;

/// A mesh's arrays, as the tangent passes read them.
#[derive(Clone, Copy)]
struct Arrays<'a> {
    positions: &'a [Vec3],
    normals: &'a [Vec3],
    uvs: &'a [Vec2],
    indices: &'a [u32],
}

/// Tangents per vertex with their handedness in `w` (phongmix's and glTF's:
/// the normal map's +Y is `w · normal × tangent`, up the texture, see
/// `Mesh::handedness`): MikkTSpace's unless the topology would make it
/// quadratic (a vertex shared by thousands of faces, a fan), then face
/// averages — O(n log n) either way. A vertex left without one (its faces
/// have no texture-space area) gets any perpendicular of its normal, `w` = 1.
pub fn mikk_tangents(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> Vec<Vec4> {
    let mesh = Arrays { positions, normals, uvs, indices };
    let welds = Welds::of(mesh);
    if welds.work > MIKK_WORK_PER_CORNER * indices.len() as u64 {
        return face_average_tangents(positions, normals, uvs, indices);
    }
    let mut tangents = mikktspace_tangents(mesh, &welds);
    for (t, n) in tangents.iter_mut().zip(normals) {
        if !(t.is_finite() && t.truncate().length_squared() > 1e-12) {
            *t = any_perpendicular(n.as_dvec3()).as_vec3().extend(1.0);
        }
    }
    tangents
}

/// Whether [`mikk_tangents`] runs MikkTSpace on this mesh (its work stays
/// within 64 per corner, Σ k² over vertices shared by k corners) or face averages.
pub fn uses_mikktspace(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> bool {
    let welds = Welds::of(Arrays { positions, normals, uvs, indices });
    welds.work <= MIKK_WORK_PER_CORNER * indices.len() as u64
}

/// The vertices MikkTSpace welds (vertices with equal position, normal
/// and texture coordinate): one id per corner, and Σ k² over them (k the
/// corners sharing each), the measure of its work.
struct Welds {
    ids: Vec<u32>,
    count: usize,
    work: u64,
}

impl Welds {
    /// The vertices' keys sorted (on all cores), the corners counted per id.
    fn of(mesh: Arrays) -> Self {
        let keys: Vec<[u32; 8]> = (0..mesh.positions.len())
            .into_par_iter()
            .map(|i| {
                let (p, n, t) = (mesh.positions[i], mesh.normals[i], mesh.uvs[i]);
                [p.x, p.y, p.z, n.x, n.y, n.z, t.x, t.y].map(f32::to_bits)
            })
            .collect();
        let (vertex_ids, count) = unique_ids(&keys);
        let ids: Vec<u32> = mesh.indices.par_iter().map(|&i| vertex_ids[i as usize]).collect();
        let mut corners = vec![0u64; count];
        ids.iter().for_each(|&w| corners[w as usize] += 1);
        Self { ids, count, work: corners.iter().map(|k| k * k).sum() }
    }
}

/// MikkTSpace tangents per vertex (a vertex's last corner's, in face
/// order, as one run writes them), handedness in `w`; zero where MikkTSpace gives none.
fn mikktspace_tangents(mesh: Arrays, welds: &Welds) -> Vec<Vec4> {
    let faces = mesh.indices.len() / 3;
    in_ranges(mesh, welds, if faces < PARALLEL_MIN_FACES { faces.max(1) } else { RANGE_FACES })
}

/// Faces per range: MikkTSpace's time per face grows with the faces it is
/// given, so ranges this small (with their halos) are faster in total than
/// one per core, and a cancelled import stops within one range's time.
const RANGE_FACES: usize = 16384;

/// [`mikktspace_tangents`] over ranges of `per_range` faces.
fn in_ranges(mesh: Arrays, welds: &Welds, per_range: usize) -> Vec<Vec4> {
    let faces = mesh.indices.len() / 3;
    let around = (faces > per_range).then(|| Buckets::of(welds.ids.len(), welds.count, |c| welds.ids[c]));
    let starts: Vec<usize> = (0..faces).step_by(per_range).collect();
    // The import's cancel request, polled before each range (on the pool's threads).
    let cancel = crate::cancel::current();
    let results: Vec<Vec<Option<Vec4>>> = starts
        .par_iter()
        .map(|&start| {
            if cancel.is_cancelled() {
                return Vec::new();
            }
            let range = start..(start + per_range).min(faces);
            let subset = match &around {
                Some(around) => with_halo(welds, around, &range),
                None => (0..faces as u32).collect(),
            };
            run_mikktspace(mesh, &subset, &range)
        })
        .collect();
    let mut tangents = vec![Vec4::ZERO; mesh.positions.len()];
    for (start, corners) in starts.iter().zip(&results) {
        for (k, tangent) in corners.iter().enumerate() {
            if let Some(t) = tangent {
                tangents[mesh.indices[start * 3 + k] as usize] = *t;
            }
        }
    }
    tangents
}

/// The faces of `range` and every face sharing a welded vertex with one of
/// them (found through `around`, the corners of each welded vertex), in
/// the mesh's order.
fn with_halo(welds: &Welds, around: &Buckets, range: &std::ops::Range<usize>) -> Vec<u32> {
    let mut subset: Vec<u32> = welds.ids[range.start * 3..range.end * 3]
        .iter()
        .flat_map(|&w| around.bucket(w as usize).iter().map(|&corner| corner / 3))
        .collect();
    subset.sort_unstable();
    subset.dedup();
    subset
}

/// MikkTSpace over the faces `subset` (mesh face numbers, ascending), and
/// the tangent it gives each corner of the faces of `range`.
fn run_mikktspace(mesh: Arrays, subset: &[u32], range: &std::ops::Range<usize>) -> Vec<Option<Vec4>> {
    struct Run<'a> {
        mesh: Arrays<'a>,
        subset: &'a [u32],
        range: &'a std::ops::Range<usize>,
        out: Vec<Option<Vec4>>,
    }
    impl Run<'_> {
        fn vertex(&self, face: usize, vert: usize) -> usize {
            self.mesh.indices[self.subset[face] as usize * 3 + vert] as usize
        }
    }
    impl bevy_mikktspace::Geometry for Run<'_> {
        fn num_faces(&self) -> usize {
            self.subset.len()
        }
        fn num_vertices_of_face(&self, _face: usize) -> usize {
            3
        }
        fn position(&self, face: usize, vert: usize) -> [f32; 3] {
            self.mesh.positions[self.vertex(face, vert)].to_array()
        }
        fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
            self.mesh.normals[self.vertex(face, vert)].to_array()
        }
        fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
            self.mesh.uvs[self.vertex(face, vert)].to_array()
        }
        fn set_tangent(&mut self, space: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
            let mesh_face = self.subset[face] as usize;
            if let Some(space) = space
                && self.range.contains(&mesh_face)
            {
                // Its sign is glTF's `TANGENT.w`, phongmix's handedness (a
                // test checks it against the exact surface and a mirrored mapping).
                let tangent = Vec4::from_array(space.tangent_encoded());
                self.out[(mesh_face - self.range.start) * 3 + vert] = Some(tangent);
            }
        }
    }
    let mut run = Run { mesh, subset, range, out: vec![None; range.len() * 3] };
    // An error means no face has texture-space area: every vertex falls back.
    let _ = bevy_mikktspace::generate_tangents(&mut run);
    run.out
}

/// Tangents from each face's texture-space derivative (∂P/∂u), weighted by
/// its corner angle and summed per vertex, then made perpendicular to the
/// normal, with the handedness of the summed ∂P/∂v in `w`: linear in the
/// triangles, for topologies MikkTSpace is slow on.
pub fn face_average_tangents(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> Vec<Vec4> {
    let mut sums = vec![glam::DVec3::ZERO; positions.len()];
    let mut down = vec![glam::DVec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| t[k] as usize);
        let p = [positions[a].as_dvec3(), positions[b].as_dvec3(), positions[c].as_dvec3()];
        let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
        let (d1, d2) = (uvs[b].as_dvec2() - uvs[a].as_dvec2(), uvs[c].as_dvec2() - uvs[a].as_dvec2());
        let det = d1.x * d2.y - d2.x * d1.y;
        if det.abs() < 1e-20 {
            continue;
        }
        let tangent = (e1 * d2.y - e2 * d1.y) / det;
        let along_v = (e2 * d1.x - e1 * d2.x) / det;
        if !(tangent.is_finite() && along_v.is_finite()) {
            continue;
        }
        for (k, &v) in [a, b, c].iter().enumerate() {
            let angle = (p[(k + 1) % 3] - p[k]).angle_between(p[(k + 2) % 3] - p[k]);
            let weight = if angle.is_finite() { angle } else { 0.0 };
            sums[v] += tangent.normalize_or_zero() * weight;
            down[v] += along_v.normalize_or_zero() * weight;
        }
    }
    sums.iter()
        .zip(&down)
        .zip(normals)
        .map(|((t, down), n)| {
            let n = n.as_dvec3();
            let t = (*t - n * n.dot(*t)).normalize_or_zero();
            if t == glam::DVec3::ZERO {
                return any_perpendicular(n).as_vec3().extend(1.0);
            }
            // +1 where normal × tangent points against ∂P/∂v (up the texture).
            let w = if n.cross(t).dot(*down) > 0.0 { -1.0 } else { 1.0 };
            t.as_vec3().extend(w)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::model_samples;

    /// MikkTSpace once over the whole mesh, as before ranges.
    fn whole(mesh: Arrays) -> Vec<Vec4> {
        let faces = mesh.indices.len() / 3;
        let subset: Vec<u32> = (0..faces as u32).collect();
        let corners = run_mikktspace(mesh, &subset, &(0..faces));
        let mut tangents = vec![Vec4::ZERO; mesh.positions.len()];
        for (k, t) in corners.iter().enumerate() {
            if let Some(t) = t {
                tangents[mesh.indices[k] as usize] = *t;
            }
        }
        tangents
    }

    #[test]
    fn ranges_with_their_halos_give_what_one_run_over_the_whole_mesh_gives() {
        // The knot (smooth, one piece) and the box (creases split its
        // vertices; faces of one side fall into several ranges).
        for data in [model_samples::torus_knot(256, 48), model_samples::rounded_box(1.0, 0.2, 6)] {
            let mesh = super::super::model_mesh(&data, 30.0);
            let arrays =
                Arrays { positions: &mesh.positions, normals: &mesh.normals, uvs: &mesh.uvs, indices: &mesh.indices };
            let welds = Welds::of(arrays);
            let per_range = (mesh.indices.len() / 3).div_ceil(5);
            assert_eq!(in_ranges(arrays, &welds, per_range), whole(arrays), "{}", data.name);
        }
    }

    #[test]
    fn handedness_follows_the_texture_as_on_the_exact_surface_and_flips_with_a_mirrored_mapping() {
        // The knot is the tube's own mesh: +1 everywhere on the exact surface.
        let knot = model_samples::torus_knot(128, 16);
        let normals = knot.normals.clone().expect("normals");
        let mut uvs = knot.uvs.clone().expect("uvs");
        for (name, expected) in [("as mapped", 1.0), ("v mirrored", -1.0)] {
            for tangents in [
                mikk_tangents(&knot.positions, &normals, &uvs, &knot.indices),
                face_average_tangents(&knot.positions, &normals, &uvs, &knot.indices),
            ] {
                let agree = tangents.iter().filter(|t| t.w == expected).count();
                assert!(agree as f64 > 0.99 * tangents.len() as f64, "{name}: {agree} of {}", tangents.len());
            }
            uvs.iter_mut().for_each(|uv| uv.y = 1.0 - uv.y);
        }
    }

    #[test]
    fn welds_are_corners_with_equal_position_normal_and_texture_coordinate() {
        let positions = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ZERO];
        let normals = [Vec3::Z; 4];
        let uvs = [Vec2::ZERO, Vec2::X, Vec2::Y, Vec2::ZERO];
        // Vertex 3 is vertex 0 again: welded, so four corners share it.
        let indices = [0, 1, 2, 3, 2, 1];
        let welds = Welds::of(Arrays { positions: &positions, normals: &normals, uvs: &uvs, indices: &indices });
        assert_eq!(welds.count, 3);
        assert_eq!(welds.ids[0], welds.ids[3]);
        assert_eq!(welds.work, 2 * 2 + 2 * 2 + 2 * 2, "each welded vertex has two corners");
    }
}
