//! Tangents of an imported model: MikkTSpace (phongmix's own run of it on
//! all cores, `super::mikktspace`), the basis every baker and engine
//! agrees on; face averages where the topology would make MikkTSpace
//! quadratic.

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

use super::any_perpendicular;
use super::grouping::unique_ids;
use super::mikktspace::{Input, corner_tangents};

/// MikkTSpace's work grows with the square of the corners that share one
/// vertex (its sub-groups compare every face around a vertex with every
/// other); above this many times the corner count it would take, the
/// tangents come from [`face_average_tangents`] instead (linear).
const MIKK_WORK_PER_CORNER: u64 = 64;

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
    if crate::cancel::requested() {
        return Vec::new();
    }
    if welds.work > MIKK_WORK_PER_CORNER * indices.len() as u64 {
        return face_average_tangents(positions, normals, uvs, indices);
    }
    let mut tangents = vertex_tangents(mesh, &welds);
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
/// and texture coordinate, compared as f32 values: −0 is 0, and a vertex
/// with a NaN equals none): one id per corner, and Σ k² over them (k the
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
                let values = [p.x, p.y, p.z, n.x, n.y, n.z, t.x, t.y];
                if values.iter().any(|v| v.is_nan()) {
                    // NaN bits in every slot but the last: no finite vertex has them.
                    let mut key = [u32::MAX; 8];
                    key[7] = i as u32;
                    return key;
                }
                // Adding 0 turns −0 into 0, as `==` sees them.
                values.map(|v| (v + 0.0).to_bits())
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
/// order, as a run over the mesh writes them), handedness in `w`; zero
/// where MikkTSpace gives none.
fn vertex_tangents(mesh: Arrays, welds: &Welds) -> Vec<Vec4> {
    let input = Input {
        positions: mesh.positions,
        normals: mesh.normals,
        uvs: mesh.uvs,
        indices: mesh.indices,
        welded: &welds.ids,
        welded_count: welds.count,
    };
    let mut tangents = vec![Vec4::ZERO; mesh.positions.len()];
    for (corner, tangent) in corner_tangents(input).into_iter().enumerate() {
        if tangent.w != 0.0 {
            tangents[mesh.indices[corner] as usize] = tangent;
        }
    }
    tangents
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
    use crate::geometry::{Mesh, model_samples};

    /// `bevy_mikktspace` over the whole mesh: the port phongmix's run follows.
    fn reference(mesh: Arrays) -> Vec<Vec4> {
        struct Run<'a>(Arrays<'a>, Vec<Vec4>);
        impl bevy_mikktspace::Geometry for Run<'_> {
            fn num_faces(&self) -> usize {
                self.0.indices.len() / 3
            }
            fn num_vertices_of_face(&self, _face: usize) -> usize {
                3
            }
            fn position(&self, face: usize, vert: usize) -> [f32; 3] {
                self.0.positions[self.0.indices[face * 3 + vert] as usize].to_array()
            }
            fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
                self.0.normals[self.0.indices[face * 3 + vert] as usize].to_array()
            }
            fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
                self.0.uvs[self.0.indices[face * 3 + vert] as usize].to_array()
            }
            fn set_tangent(&mut self, space: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
                if let Some(space) = space {
                    self.1[self.0.indices[face * 3 + vert] as usize] = Vec4::from_array(space.tangent_encoded());
                }
            }
        }
        let mut run = Run(mesh, vec![Vec4::ZERO; mesh.positions.len()]);
        let _ = bevy_mikktspace::generate_tangents(&mut run);
        run.1
    }

    /// Meshes that exercise every rule: a smooth knot, a creased box, a
    /// knot with mirrored and collapsed texture coordinates, shared and
    /// zero-area faces, and a duplicated vertex that welds.
    fn hard_meshes() -> Vec<(String, Mesh)> {
        let mut meshes: Vec<(String, Mesh)> =
            [model_samples::torus_knot(256, 48), model_samples::rounded_box(1.0, 0.2, 6)]
                .into_iter()
                .map(|data| {
                    (data.name.clone(), super::super::model_mesh(&data, 30.0).expect("within the memory budget"))
                })
                .collect();
        let mut odd =
            super::super::model_mesh(&model_samples::torus_knot(64, 12), 30.0).expect("within the memory budget");
        let vertices = odd.positions.len();
        for (k, uv) in odd.uvs.iter_mut().enumerate() {
            match k % 7 {
                0 => uv.x = 1.0 - uv.x,          // mirrored here and there
                3 => *uv = Vec2::new(0.25, 0.5), // collapsed
                _ => {}
            }
        }
        // A degenerate face (two corners at one position), a face repeated,
        // a vertex duplicated (welds with its original), a zero-area sliver.
        odd.positions.push(odd.positions[0]);
        odd.normals.push(odd.normals[0]);
        odd.uvs.push(odd.uvs[0]);
        let [a, b, c] = [odd.indices[0], odd.indices[1], odd.indices[2]];
        odd.indices.extend([a, a, b, vertices as u32, b, c, a, b, c, b, c, b]);
        meshes.push(("odd knot".into(), odd));
        // Every face with a texture-space derivative (the vertex-by-vertex
        // path), and an edge four faces share: a face repeated and reversed.
        let mut shared =
            super::super::model_mesh(&model_samples::torus_knot(64, 12), 30.0).expect("within the memory budget");
        let [a, b, c] = [shared.indices[30], shared.indices[31], shared.indices[32]];
        shared.indices.extend([a, b, c, a, c, b]);
        meshes.push(("knot with a shared edge".into(), shared));
        // Two faces running one edge the same way (inconsistent winding, same
        // texture orientation): MikkTSpace does not join them. Again with a
        // face of no texture-space area beside them (the whole-mesh walk).
        let folded = |sliver: bool| {
            let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(0.0, -1.0, 0.5), Vec3::new(3.0, 0.0, 0.0)];
            let uvs = vec![Vec2::ZERO, Vec2::new(1.0, 0.5), Vec2::Y, Vec2::new(0.2, 1.0), Vec2::ZERO];
            let mut indices = vec![0, 1, 2, 0, 1, 3];
            if sliver {
                indices.extend([1, 4, 0]);
            }
            Mesh { normals: vec![Vec3::Z; 5], positions, uvs, indices, ..Mesh::default() }
        };
        meshes.push(("folded pair".into(), folded(false)));
        meshes.push(("folded pair beside a sliver".into(), folded(true)));
        meshes
    }

    #[test]
    fn tangents_are_mikktspace_as_bevy_mikktspace_computes_them() {
        for (name, mesh) in hard_meshes() {
            let arrays =
                Arrays { positions: &mesh.positions, normals: &mesh.normals, uvs: &mesh.uvs, indices: &mesh.indices };
            let ours = vertex_tangents(arrays, &Welds::of(arrays));
            let theirs = reference(arrays);
            let mut worst = 0.0f32;
            for (v, (a, b)) in ours.iter().zip(&theirs).enumerate() {
                assert_eq!(a.w, b.w, "{name}: handedness at vertex {v}: {a} vs {b}");
                worst = worst.max((*a - *b).abs().max_element());
            }
            assert!(worst <= 1e-6, "{name}: tangents differ by up to {worst}");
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
