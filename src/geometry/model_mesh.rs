//! The drawn mesh of an imported model: what the file lacks derived here.
//!
//! - Normals: angle-weighted face normals, shared by every corner at the
//!   same position whose face is within the crease angle of the others in
//!   its group (greedy clustering around each group's first face); a vertex
//!   is split where its corners fall into different groups.
//! - Texture coordinates: a box projection laid out as a 3 × 2 atlas (one
//!   cell per axis direction, so no two faces share texels and painting
//!   stays unambiguous), scaled by the model's largest extent.
//! - Tangents: MikkTSpace (`bevy_mikktspace`), the tangent basis every
//!   baker and engine agrees on.

use std::collections::HashMap;

use glam::{DVec3, Vec2, Vec3};

use super::{Mesh, any_perpendicular};
use std::sync::Arc;

use super::StoredModel;
use crate::model::ModelData;

/// A mesh in the making: attributes present so far, and the triangles.
struct Working {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    tangents: Option<Vec<Vec3>>,
    uvs: Option<Vec<Vec2>>,
    indices: Vec<u32>,
}

/// The mesh phongmix draws for `data`, with normals derived at
/// `crease_deg` when the file has none.
pub fn model_mesh(data: &ModelData, crease_deg: f32) -> Mesh {
    let mut w = Working {
        positions: data.positions.clone(),
        normals: data.normals.clone(),
        tangents: data.tangents.clone(),
        uvs: data.uvs.clone(),
        indices: data.indices.clone(),
    };
    if w.normals.is_none() {
        derive_normals(&mut w, crease_deg);
    }
    if w.uvs.is_none() {
        box_project(&mut w);
    }
    let normals = w.normals.take().unwrap_or_default();
    let uvs = w.uvs.take().unwrap_or_default();
    let tangents = w.tangents.take().unwrap_or_else(|| mikk_tangents(&w.positions, &normals, &uvs, &w.indices));
    Mesh { positions: w.positions, normals, tangents, uvs, indices: w.indices, resolution: (0, 0) }
}

/// The drawn mesh of a stored model at `crease_deg`, prepared once and
/// shared (the renderer's copy, picking and the paint atlas all start here).
pub fn prepared_model_mesh(model: &StoredModel, crease_deg: f32) -> Arc<Mesh> {
    prepared_model_mesh_facing(model, crease_deg, false)
}

/// [`prepared_model_mesh`], with its normals and winding reversed when
/// `flip` (the Geometry panel's "Flip normals").
pub fn prepared_model_mesh_facing(model: &StoredModel, crease_deg: f32, flip: bool) -> Arc<Mesh> {
    let key = (crease_deg.to_bits(), flip);
    let mut slot = model.prepared.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some((made, mesh)) = slot.as_ref()
        && *made == key
    {
        return Arc::clone(mesh);
    }
    let mut mesh = model_mesh(&model.data, crease_deg);
    if flip {
        flip_facing(&mut mesh);
    }
    let mesh = Arc::new(mesh);
    *slot = Some((key, Arc::clone(&mesh)));
    mesh
}

/// The other side of the surface: normals reversed and each triangle's
/// winding with them (tangents stay perpendicular).
pub fn flip_facing(mesh: &mut Mesh) {
    mesh.normals.iter_mut().for_each(|n| *n = -*n);
    mesh.indices.chunks_exact_mut(3).for_each(|t| t.swap(1, 2));
}

/// The share of vertex normals (the file's, or the winding's where it has
/// none) that face the model's centre rather than away from it: near 1 for a
/// closed model whose normals point inward (it shades black from outside).
pub fn inward_share(data: &ModelData) -> f64 {
    let (lo, hi) = data.bounds_f64();
    let centre = (lo + hi) * 0.5;
    let mut facing = [0u64; 2];
    for t in data.indices.chunks_exact(3) {
        let p = [0, 1, 2].map(|k| data.positions[t[k] as usize].as_dvec3());
        let winding = (p[1] - p[0]).cross(p[2] - p[0]);
        let normal = match &data.normals {
            Some(normals) => [0, 1, 2].map(|k| normals[t[k] as usize].as_dvec3()).iter().sum::<DVec3>(),
            None => winding,
        };
        let out = (p[0] + p[1] + p[2]) / 3.0 - centre;
        if normal.length_squared() > 0.0 && out.length_squared() > 0.0 {
            facing[usize::from(normal.dot(out) < 0.0)] += 1;
        }
    }
    facing[1] as f64 / (facing[0] + facing[1]).max(1) as f64
}

/// Gives each corner the vertex of (its old vertex, `class[corner]`),
/// creating one per distinct pair, and returns each new vertex's pair.
fn split(w: &mut Working, class: &[u32]) -> Vec<(u32, u32)> {
    let mut made: HashMap<(u32, u32), u32> = HashMap::with_capacity(w.positions.len());
    let mut origin = Vec::with_capacity(w.positions.len());
    for (corner, index) in w.indices.iter_mut().enumerate() {
        let pair = (*index, class[corner]);
        *index = *made.entry(pair).or_insert_with(|| {
            origin.push(pair);
            origin.len() as u32 - 1
        });
    }
    w.positions = gather(&w.positions, &origin);
    w.normals = w.normals.as_deref().map(|list| gather(list, &origin));
    w.tangents = w.tangents.as_deref().map(|list| gather(list, &origin));
    w.uvs = w.uvs.as_deref().map(|list| gather(list, &origin));
    origin
}

/// `list` at each new vertex's old vertex.
fn gather<T: Copy>(list: &[T], origin: &[(u32, u32)]) -> Vec<T> {
    origin.iter().map(|&(o, _)| list[o as usize]).collect()
}

/// Unit normal and the three corner angles of each triangle, in f64.
fn face_geometry(positions: &[Vec3], indices: &[u32]) -> Vec<(DVec3, [f64; 3])> {
    indices
        .chunks_exact(3)
        .map(|t| {
            let p = [0, 1, 2].map(|k| positions[t[k] as usize].as_dvec3());
            let normal = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
            let angle = |k: usize| (p[(k + 1) % 3] - p[k]).angle_between(p[(k + 2) % 3] - p[k]);
            (normal, [angle(0), angle(1), angle(2)])
        })
        .collect()
}

fn derive_normals(w: &mut Working, crease_deg: f32) {
    let faces = face_geometry(&w.positions, &w.indices);
    let cos_crease = f64::from(crease_deg.clamp(0.0, 180.0)).to_radians().cos();
    // Corners grouped by position (so seams in the texture coordinates do
    // not crease the shading), then clustered by face normal.
    let key = |p: Vec3| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
    let mut corners: Vec<u32> = (0..w.indices.len() as u32).collect();
    corners.sort_unstable_by_key(|&c| key(w.positions[w.indices[c as usize] as usize]));
    let mut class = vec![0u32; w.indices.len()];
    let mut sums: Vec<DVec3> = Vec::new();
    for group in corners.chunk_by(|&a, &b| {
        key(w.positions[w.indices[a as usize] as usize]) == key(w.positions[w.indices[b as usize] as usize])
    }) {
        let first_cluster = sums.len();
        let mut seeds: Vec<DVec3> = Vec::new();
        for &corner in group {
            let (normal, angles) = faces[corner as usize / 3];
            let found = seeds.iter().position(|seed| seed.dot(normal) >= cos_crease);
            let cluster = found.unwrap_or_else(|| {
                seeds.push(normal);
                sums.push(DVec3::ZERO);
                seeds.len() - 1
            });
            sums[first_cluster + cluster] += normal * angles[corner as usize % 3];
            class[corner as usize] = (first_cluster + cluster) as u32;
        }
    }
    let origin = split(w, &class);
    let normals = origin
        .iter()
        .map(|&(_, cluster)| {
            let n = sums[cluster as usize].normalize_or_zero();
            if n == DVec3::ZERO { Vec3::Z } else { n.as_vec3() }
        })
        .collect();
    w.normals = Some(normals);
}

/// Which of ±X, ±Y, ±Z (0..6) a face's normal points most along.
fn dominant_axis(normal: DVec3) -> u32 {
    let a = normal.abs();
    let axis = if a.x >= a.y && a.x >= a.z {
        0
    } else if a.y >= a.z {
        1
    } else {
        2
    };
    axis * 2 + u32::from(normal[axis as usize] < 0.0)
}

fn box_project(w: &mut Working) {
    let faces = face_geometry(&w.positions, &w.indices);
    let class: Vec<u32> = (0..w.indices.len()).map(|c| dominant_axis(faces[c / 3].0)).collect();
    let (lo, hi) =
        w.positions.iter().fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    let extent = (hi - lo).max_element().max(f32::MIN_POSITIVE);
    let origin = split(w, &class);
    let uvs = origin
        .iter()
        .zip(&w.positions)
        .map(|(&(_, side), &p)| {
            let local = (p - lo) / extent;
            let (s, t) = match side / 2 {
                0 => (local.y, local.z),
                1 => (local.x, local.z),
                _ => (local.x, local.y),
            };
            let (column, row) = ((side % 3) as f32, (side / 3) as f32);
            Vec2::new((column + s.clamp(0.0, 1.0)) / 3.0, (row + t.clamp(0.0, 1.0)) / 2.0)
        })
        .collect();
    w.uvs = Some(uvs);
}

/// MikkTSpace's work grows with the square of the corners that share one
/// vertex (its sub-groups compare every face around a vertex with every
/// other); above this many times the corner count it would take, the
/// tangents come from [`face_average_tangents`] instead (linear).
const MIKK_WORK_PER_CORNER: u64 = 64;

/// Tangents per vertex: MikkTSpace's (the basis every baker and engine
/// agrees on), unless the topology would make it quadratic (a vertex
/// shared by thousands of faces, a fan), then face averages — O(n log n)
/// either way. A vertex left without one (its faces have no texture-space
/// area) gets any perpendicular of its normal.
pub fn mikk_tangents(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> Vec<Vec3> {
    if !uses_mikktspace(positions, normals, uvs, indices) {
        return face_average_tangents(positions, normals, uvs, indices);
    }
    mikktspace_tangents(positions, normals, uvs, indices)
}

/// Whether [`mikk_tangents`] runs MikkTSpace on this mesh (its work stays
/// within 64 per corner, Σ k² over vertices shared by k corners) or face averages.
pub fn uses_mikktspace(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> bool {
    mikk_work(positions, normals, uvs, indices) <= MIKK_WORK_PER_CORNER * indices.len() as u64
}

/// Σ k² over MikkTSpace's vertices (corners welded by position, normal and
/// texture coordinate, as it welds them), k the corners sharing each.
fn mikk_work(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> u64 {
    let key = |i: u32| {
        let (p, n, t) = (positions[i as usize], normals[i as usize], uvs[i as usize]);
        [p.x, p.y, p.z, n.x, n.y, n.z, t.x, t.y].map(f32::to_bits)
    };
    let mut keys: Vec<[u32; 8]> = indices.iter().map(|&i| key(i)).collect();
    keys.sort_unstable();
    keys.chunk_by(|a, b| a == b).map(|run| (run.len() as u64).pow(2)).sum()
}

/// Tangents from each face's texture-space derivative (∂P/∂u), weighted by
/// its corner angle and summed per vertex, then made perpendicular to the
/// normal: linear in the triangles, for topologies MikkTSpace is slow on.
pub fn face_average_tangents(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> Vec<Vec3> {
    let mut sums = vec![DVec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| t[k] as usize);
        let (p0, p1, p2) = (positions[a].as_dvec3(), positions[b].as_dvec3(), positions[c].as_dvec3());
        let (e1, e2) = (p1 - p0, p2 - p0);
        let (d1, d2) = (uvs[b].as_dvec2() - uvs[a].as_dvec2(), uvs[c].as_dvec2() - uvs[a].as_dvec2());
        let det = d1.x * d2.y - d2.x * d1.y;
        if det.abs() < 1e-20 {
            continue;
        }
        let tangent = (e1 * d2.y - e2 * d1.y) / det;
        if !tangent.is_finite() {
            continue;
        }
        for (k, &v) in [a, b, c].iter().enumerate() {
            let p = [p0, p1, p2];
            let angle = (p[(k + 1) % 3] - p[k]).angle_between(p[(k + 2) % 3] - p[k]);
            sums[v] += tangent.normalize_or_zero() * if angle.is_finite() { angle } else { 0.0 };
        }
    }
    sums.iter()
        .zip(normals)
        .map(|(t, n)| {
            let n = n.as_dvec3();
            let t = (*t - n * n.dot(*t)).normalize_or_zero();
            if t == DVec3::ZERO { any_perpendicular(n).as_vec3() } else { t.as_vec3() }
        })
        .collect()
}

/// MikkTSpace tangents per vertex (see [`mikk_tangents`]).
fn mikktspace_tangents(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> Vec<Vec3> {
    struct Geometry<'a> {
        positions: &'a [Vec3],
        normals: &'a [Vec3],
        uvs: &'a [Vec2],
        indices: &'a [u32],
        tangents: Vec<Vec3>,
    }
    impl Geometry<'_> {
        fn vertex(&self, face: usize, vert: usize) -> usize {
            self.indices[face * 3 + vert] as usize
        }
    }
    impl bevy_mikktspace::Geometry for Geometry<'_> {
        fn num_faces(&self) -> usize {
            self.indices.len() / 3
        }
        fn num_vertices_of_face(&self, _face: usize) -> usize {
            3
        }
        fn position(&self, face: usize, vert: usize) -> [f32; 3] {
            self.positions[self.vertex(face, vert)].to_array()
        }
        fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
            self.normals[self.vertex(face, vert)].to_array()
        }
        fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
            self.uvs[self.vertex(face, vert)].to_array()
        }
        fn set_tangent(&mut self, space: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
            if let Some(space) = space {
                let v = self.vertex(face, vert);
                self.tangents[v] = Vec3::from_array(space.tangent());
            }
        }
    }
    let mut geometry = Geometry { positions, normals, uvs, indices, tangents: vec![Vec3::ZERO; positions.len()] };
    // An error means no face has texture-space area: every vertex falls back below.
    let _ = bevy_mikktspace::generate_tangents(&mut geometry);
    let mut tangents = geometry.tangents;
    for (t, n) in tangents.iter_mut().zip(normals) {
        if !(t.is_finite() && t.length_squared() > 1e-12) {
            *t = any_perpendicular(n.as_dvec3()).as_vec3();
        }
    }
    tangents
}
