//! The drawn mesh of an imported model: what the file lacks derived here.
//!
//! - Normals: angle-weighted face normals, shared by every corner at the
//!   same position whose face is within the crease angle of the others in
//!   its group (greedy clustering around each group's first face); a vertex
//!   is split where its corners fall into different groups.
//! - Texture coordinates: a box projection laid out as a 3 × 2 atlas (one
//!   cell per axis direction, so no two faces share texels and painting
//!   stays unambiguous), scaled by the model's largest extent.
//! - Tangents: MikkTSpace (`geometry::mikktspace`), the tangent basis every
//!   baker and engine agrees on.

use rayon::prelude::*;
use rustc_hash::FxHashMap;

use glam::{DVec3, Vec2, Vec3, Vec4};

use super::grouping::{Buckets, unique_ids};
use super::{Mesh, mikk_tangents};
use std::sync::Arc;

use super::StoredModel;
use crate::budget::{self, BudgetError};
use crate::model::ModelData;

/// A mesh in the making: attributes present so far, and the triangles.
struct Working {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    tangents: Option<Vec<Vec4>>,
    uvs: Option<Vec<Vec2>>,
    indices: Vec<u32>,
}

/// Working memory [`model_mesh`] needs beyond its input, at most: the
/// arrays of the normal, box-projection and tangent passes and the mesh
/// they make. Measured peaks (1 M-triangle knot and the same triangles as
/// an unwelded soup, VmHWM) were 204 and 323 bytes per triangle; this
/// asks 224 per triangle and 64 per vertex of the file (256 and 416).
/// A file with normals, texture coordinates and tangents derives nothing:
/// its mesh is a copy of its arrays.
pub fn derivation_bytes(data: &ModelData) -> u64 {
    let (triangles, vertices) = (data.indices.len() as u64 / 3, data.positions.len() as u64);
    if data.normals.is_some() && data.uvs.is_some() && data.tangents.is_some() {
        return budget::product(&[vertices, crate::model::VERTEX_BYTES])
            .saturating_add(budget::product(&[triangles, 12]));
    }
    budget::product(&[triangles, 224]).saturating_add(budget::product(&[vertices, 64]))
}

/// The mesh phongmix draws for `data`, with normals derived at
/// `crease_deg` when the file has none. Its whole working set
/// ([`derivation_bytes`]) is asked of the memory budget first and probed
/// on the allocator, so a model too large for this machine is an error
/// with the numbers before any of its arrays exists.
pub fn model_mesh(data: &ModelData, crease_deg: f32) -> Result<Mesh, BudgetError> {
    let triangles = data.triangle_count();
    budget::check(
        || format!("deriving the drawn mesh (normals, tangents) of a model of {triangles} triangles"),
        derivation_bytes(data),
    )?;
    Ok(derive(data, crease_deg))
}

fn derive(data: &ModelData, crease_deg: f32) -> Mesh {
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
    if w.uvs.is_none() && !crate::cancel::requested() {
        box_project(&mut w);
    }
    if crate::cancel::requested() {
        // A cancelled import drops its model whole: no mesh is needed.
        return Mesh::default();
    }
    let normals = w.normals.take().unwrap_or_default();
    let uvs = w.uvs.take().unwrap_or_default();
    let encoded = w.tangents.take().unwrap_or_else(|| mikk_tangents(&w.positions, &normals, &uvs, &w.indices));
    if crate::cancel::requested() {
        return Mesh::default();
    }
    let tangents = encoded.iter().map(|t| t.truncate()).collect();
    let handedness = encoded.iter().map(|t| if t.w < 0.0 { -1.0 } else { 1.0 }).collect();
    Mesh { positions: w.positions, normals, tangents, handedness, uvs, indices: w.indices, resolution: (0, 0) }
}

/// The drawn mesh of a stored model at `crease_deg`, prepared once and
/// shared (the renderer's copy, picking and the paint atlas all start here).
pub fn prepared_model_mesh(model: &StoredModel, crease_deg: f32) -> Result<Arc<Mesh>, BudgetError> {
    prepared_model_mesh_facing(model, crease_deg, false)
}

/// [`prepared_model_mesh`], with its normals and winding reversed when
/// `flip` (the Geometry panel's "Flip normals").
pub fn prepared_model_mesh_facing(model: &StoredModel, crease_deg: f32, flip: bool) -> Result<Arc<Mesh>, BudgetError> {
    let key = (crease_deg.to_bits(), flip);
    let mut slot = model.prepared.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some((made, mesh)) = slot.as_ref()
        && *made == key
    {
        return Ok(Arc::clone(mesh));
    }
    let mut mesh = model_mesh(&model.data, crease_deg)?;
    if flip {
        flip_facing(&mut mesh);
    }
    let mesh = Arc::new(mesh);
    *slot = Some((key, Arc::clone(&mesh)));
    Ok(mesh)
}

/// Whether `model`'s drawn mesh at `crease_deg` (flipped when `flip`) is
/// the one already prepared, so asking for it derives nothing.
pub fn is_prepared(model: &StoredModel, crease_deg: f32, flip: bool) -> bool {
    let slot = model.prepared.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    slot.as_ref().is_some_and(|(made, _)| *made == (crease_deg.to_bits(), flip))
}

/// The other side of the surface: normals reversed and each triangle's
/// winding with them (tangents stay perpendicular; the handedness turns
/// so the normal map's +Y stays up the texture).
pub fn flip_facing(mesh: &mut Mesh) {
    mesh.normals.iter_mut().for_each(|n| *n = -*n);
    mesh.handedness.iter_mut().for_each(|h| *h = -*h);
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
///
/// Most old vertices keep one class: its first (class, new vertex) sits in
/// an array by old vertex, and only the pairs after it go through a map.
fn split(w: &mut Working, class: &[u32]) -> Vec<(u32, u32)> {
    let mut first: Vec<(u32, u32)> = vec![(u32::MAX, u32::MAX); w.positions.len()];
    let mut more: FxHashMap<(u32, u32), u32> = FxHashMap::default();
    let mut origin = Vec::with_capacity(w.positions.len());
    for (corner, index) in w.indices.iter_mut().enumerate() {
        let pair = (*index, class[corner]);
        let mut make = || {
            origin.push(pair);
            origin.len() as u32 - 1
        };
        let slot = &mut first[pair.0 as usize];
        *index = if slot.1 == u32::MAX {
            *slot = (pair.1, make());
            slot.1
        } else if slot.0 == pair.1 {
            slot.1
        } else {
            *more.entry(pair).or_insert_with(make)
        };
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

/// Unit normal and the three corner angles of each triangle, in f64 (on all cores).
fn face_geometry(positions: &[Vec3], indices: &[u32]) -> Vec<(DVec3, [f64; 3])> {
    indices
        .par_chunks_exact(3)
        .map(|t| {
            let p = [0, 1, 2].map(|k| positions[t[k] as usize].as_dvec3());
            let normal = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
            let angle = |k: usize| (p[(k + 1) % 3] - p[k]).angle_between(p[(k + 2) % 3] - p[k]);
            (normal, [angle(0), angle(1), angle(2)])
        })
        .collect()
}

/// The most normal clusters at one position a corner is compared with.
const MAX_SEEDS: usize = 64;

fn derive_normals(w: &mut Working, crease_deg: f32) {
    let faces = face_geometry(&w.positions, &w.indices);
    if crate::cancel::requested() {
        return;
    }
    let cos_crease = f64::from(crease_deg.clamp(0.0, 180.0)).to_radians().cos();
    // Corners grouped by position (so seams in the texture coordinates do
    // not crease the shading), in face order within a position, then
    // clustered by face normal around each group's first face.
    let keys: Vec<[u32; 3]> = w.positions.par_iter().map(|p| [p.x, p.y, p.z].map(f32::to_bits)).collect();
    let (position_ids, groups) = unique_ids(&keys);
    if crate::cancel::requested() {
        return;
    }
    let buckets = Buckets::of(w.indices.len(), groups, |c| position_ids[w.indices[c] as usize]);
    let mut class = vec![0u32; w.indices.len()];
    let mut sums: Vec<DVec3> = Vec::new();
    let mut seeds: Vec<DVec3> = Vec::new();
    for (k, group) in buckets.iter().enumerate() {
        // A cancelled import stops here (its mesh is dropped whole).
        if k % 16_384 == 0 && crate::cancel::requested() {
            return;
        }
        let first_cluster = sums.len();
        seeds.clear();
        for &corner in group {
            let (normal, angles) = faces[corner as usize / 3];
            // Among the newest MAX_SEEDS seeds only: at most 64 clusters meet
            // at one position unless the crease angle is under ~15°, and a
            // fan of a million distinct normals stays linear.
            let from = seeds.len().saturating_sub(MAX_SEEDS);
            let found = seeds[from..].iter().position(|seed| seed.dot(normal) >= cos_crease).map(|k| from + k);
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
