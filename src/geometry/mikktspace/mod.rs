//! MikkTSpace for triangle meshes, on all cores.
//!
//! This follows Morten S. Mikkelsen's MikkTSpace (github.com/mmikk/MikkTSpace,
//! zlib licence) as `bevy_mikktspace` ports it, step for step and in the
//! same f32 arithmetic (but for the corner angle's arccosine, taken in f32
//! where the port takes it in f64), so a normal map baked by any
//! MikkTSpace tool lands as baked; a test holds it to that crate (within
//! 1e-6, the same handedness) on meshes with seams, mirrored mappings,
//! creases, shared edges, folds and degenerate faces.
//!
//! What differs is how the work is done. Vertices come welded (phongmix's
//! sorted keys) and the faces' derivatives are computed on all cores. A
//! mesh whose every face has a texture-space derivative is then done
//! vertex by vertex on all cores (`local`); only a mesh with faces that
//! have none takes MikkTSpace's own order-dependent walk over the whole
//! mesh (`global`), its groups' tangents still on all cores.
//!
//! Knowingly different: on an edge shared by three or more faces around
//! the welded vertex with the largest id, the original pairs faces in a
//! pseudo-random order (an off-by-one in its sort); here they pair in face
//! order, as they do everywhere else in both.

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

mod global;
mod local;

/// No neighbour or group (the u32 slot's "none").
pub(super) const NONE: u32 = u32::MAX;

/// MikkTSpace's angular threshold as `bevy_mikktspace::generate_tangents`
/// uses it: cos 180°, so a group splits only between exactly opposite
/// derivatives.
const LINEAR_THRESHOLD: f32 = -1.0;

/// The mesh as MikkTSpace reads it: per-vertex arrays, triangle corners,
/// and each corner's welded vertex (equal position, normal and texture
/// coordinate share one id).
#[derive(Clone, Copy)]
pub(in crate::geometry) struct Input<'a> {
    /// Per-vertex positions, unit normals and texture coordinates.
    pub positions: &'a [Vec3],
    /// See `positions`.
    pub normals: &'a [Vec3],
    /// See `positions`.
    pub uvs: &'a [Vec2],
    /// Three vertex numbers a triangle.
    pub indices: &'a [u32],
    /// Each corner's welded vertex (one id per distinct position, normal
    /// and texture coordinate), and how many there are.
    pub welded: &'a [u32],
    /// See `welded`.
    pub welded_count: usize,
}

impl Input<'_> {
    /// The position at a corner (a face's corners are 3f, 3f + 1, 3f + 2).
    pub(super) fn position(&self, corner: usize) -> Vec3 {
        self.positions[self.indices[corner] as usize]
    }
    /// The unit normal at a corner.
    pub(super) fn normal(&self, corner: usize) -> Vec3 {
        self.normals[self.indices[corner] as usize]
    }
    fn uv(&self, corner: usize) -> Vec2 {
        self.uvs[self.indices[corner] as usize]
    }
}

/// One non-degenerate triangle's first-order tangent space.
#[derive(Clone, Copy)]
pub(super) struct Triangle {
    /// Mesh face number.
    pub face: u32,
    /// ∂P/∂s, normalized, times the orientation's sign.
    pub s: Vec3,
    /// ∂P/∂t, likewise.
    pub t: Vec3,
    /// No usable texture-space derivative: joins whichever group reaches it.
    pub group_with_any: bool,
    /// Positive texture-space area (MikkTSpace's "orientation preserving").
    pub orientation: bool,
}

/// MikkTSpace's `normalize_or_zero`: unchanged when every component is
/// below the smallest normal f32.
pub(super) fn normalize_or_zero(v: Vec3) -> Vec3 {
    if v.abs().max_element() > f32::MIN_POSITIVE { v * v.length().recip() } else { v }
}

fn not_zero(x: f32) -> bool {
    x.abs() > f32::MIN_POSITIVE
}

/// `v` without its component along the unit normal `n`.
pub(super) fn project(v: Vec3, n: Vec3) -> Vec3 {
    v - n.dot(v) * n
}

/// Whether two corners of the face share a position (MikkTSpace leaves
/// such faces out and copies their tangents from a neighbour).
fn is_degenerate(mesh: &Input, face: usize) -> bool {
    let (a, b, c) = (mesh.position(face * 3), mesh.position(face * 3 + 1), mesh.position(face * 3 + 2));
    a == b || b == c || c == a
}

fn triangle(mesh: &Input, face: usize) -> Triangle {
    let v = [mesh.position(face * 3), mesh.position(face * 3 + 1), mesh.position(face * 3 + 2)];
    let tx = [mesh.uv(face * 3), mesh.uv(face * 3 + 1), mesh.uv(face * 3 + 2)];
    let d_tx = [tx[1] - tx[0], tx[2] - tx[0]];
    let d_v = [v[1] - v[0], v[2] - v[0]];
    let signed_area = d_tx[0].x * d_tx[1].y - d_tx[0].y * d_tx[1].x;
    let area = signed_area.abs();
    let s = d_tx[1].y * d_v[0] - d_tx[0].y * d_v[1];
    let t = -d_tx[1].x * d_v[0] + d_tx[0].x * d_v[1];
    let orientation = signed_area > 0.0;
    let mut triangle = Triangle { face: face as u32, s: Vec3::ZERO, t: Vec3::ZERO, group_with_any: true, orientation };
    if not_zero(area) {
        let sign = if orientation { 1.0 } else { -1.0 };
        triangle.s = normalize_or_zero(s) * sign;
        triangle.t = normalize_or_zero(t) * sign;
        triangle.group_with_any = !(not_zero(s.length() / area) && not_zero(t.length() / area));
    }
    triangle
}

/// MikkTSpace's tangent at each corner (handedness in `w`, ±1), zero where
/// it gives none (a corner only faces without texture-space area reach).
/// A mesh where every face has a texture-space derivative (nearly every
/// mesh) is done vertex by vertex on all cores; otherwise the grouping walk
/// runs over the whole mesh in face order, as MikkTSpace's does (the first
/// group to reach such a face gives it its orientation). A cancelled
/// import gets no tangents.
pub(in crate::geometry) fn corner_tangents(mesh: Input) -> Vec<Vec4> {
    let faces = mesh.indices.len() / 3;
    let (good, degenerate): (Vec<u32>, Vec<u32>) =
        (0..faces as u32).into_par_iter().partition(|&f| !is_degenerate(&mesh, f as usize));
    let mut triangles: Vec<Triangle> = good.par_iter().map(|&f| triangle(&mesh, f as usize)).collect();
    if crate::cancel::requested() {
        return Vec::new();
    }
    let mut out = if triangles.iter().any(|t| t.group_with_any) {
        global::corner_tangents(&mesh, &good, &mut triangles)
    } else {
        local::corner_tangents(&mesh, &good, &triangles)
    };
    if crate::cancel::requested() {
        return Vec::new();
    }
    copy_to_degenerate(&mesh, &good, &degenerate, &mut out);
    out
}

/// The tangent (handedness in `w`) the group of `members` (good-triangle
/// numbers) around welded `vertex` gives its corners: each member's
/// sub-group (the members whose projected derivatives are not opposite to
/// its own) evaluated once. Nearly always every member's sub-group is the
/// whole group, so `scratch` is all it allocates.
pub(super) fn group_tangent(
    members: &[u32],
    (vertex, orientation): (u32, bool),
    mesh: &Input,
    triangles: &[Triangle],
    scratch: &mut Scratch,
) -> GroupTangent {
    let corner_of = |f: u32| {
        let face = triangles[f as usize].face as usize * 3;
        if mesh.welded[face] == vertex {
            face
        } else if mesh.welded[face + 1] == vertex {
            face + 1
        } else {
            face + 2
        }
    };
    // Every member's corner is welded to `vertex`: one normal for all.
    let n = mesh.normal(corner_of(members[0]));
    scratch.projected.clear();
    scratch.projected.extend(members.iter().map(|&f| {
        let tri = &triangles[f as usize];
        (f, normalize_or_zero(project(tri.s, n)), normalize_or_zero(project(tri.t, n)), tri.group_with_any)
    }));
    let group = Group { projected: &scratch.projected, corner_of };
    let joins = |a: usize, b: usize| {
        let ((_, s_a, t_a, any_a), (_, s_b, t_b, any_b)) = (group.projected[a], group.projected[b]);
        any_a || any_b || a == b || (s_a.dot(s_b) > LINEAR_THRESHOLD && t_a.dot(t_b) > LINEAR_THRESHOLD)
    };
    let w = if orientation { 1.0 } else { -1.0 };
    let k = members.len();
    let by_face = |list: &mut Vec<u32>| list.sort_unstable_by_key(|&place| members[place as usize]);
    if (0..k).all(|a| (0..k).all(|b| joins(a, b))) {
        scratch.sorted.clear();
        scratch.sorted.extend(0..k as u32);
        by_face(&mut scratch.sorted);
        return GroupTangent::One(evaluate(&scratch.sorted, &group, mesh, n).extend(w));
    }
    let mut sub_groups: Vec<(Vec<u32>, Vec3)> = Vec::new();
    let per_member = (0..k)
        .map(|a| {
            let mut sub: Vec<u32> = (0..k as u32).filter(|&b| joins(a, b as usize)).collect();
            by_face(&mut sub);
            let tangent = match sub_groups.iter().find(|(members, _)| *members == sub) {
                Some((_, tangent)) => *tangent,
                None => {
                    let tangent = evaluate(&sub, &group, mesh, n);
                    sub_groups.push((sub, tangent));
                    tangent
                }
            };
            tangent.extend(w)
        })
        .collect();
    GroupTangent::PerMember(per_member)
}

/// What a group gives its corners.
pub(super) enum GroupTangent {
    /// One tangent for every member (one sub-group).
    One(Vec4),
    /// Each member's sub-group's tangent, in member order.
    PerMember(Vec<Vec4>),
}

impl GroupTangent {
    /// The tangent of the group's member number `k`.
    pub(super) fn of(&self, k: usize) -> Vec4 {
        match self {
            Self::One(tangent) => *tangent,
            Self::PerMember(list) => list[k],
        }
    }
}

/// Buffers a worker thread reuses from group to group.
#[derive(Default)]
pub(super) struct Scratch {
    projected: Vec<(u32, Vec3, Vec3, bool)>,
    sorted: Vec<u32>,
}

/// A sub-group's tangent: its members' projected ∂P/∂s weighted by their
/// corner angles at the vertex, normalized (faces without a usable
/// derivative add nothing).
/// `sub` gives each member as its place in the group, in ascending face
/// order (MikkTSpace sums in that order); `n` is the vertex's normal.
fn evaluate<F: Fn(u32) -> usize>(sub: &[u32], group: &Group<F>, mesh: &Input, n: Vec3) -> Vec3 {
    let mut sum = Vec3::ZERO;
    for &place in sub {
        let (f, projected_s, _, any) = group.projected[place as usize];
        if any {
            continue;
        }
        let corner = (group.corner_of)(f);
        let face = corner - corner % 3;
        let (i, after, before) = (corner, face + (corner + 1) % 3, face + (corner + 2) % 3);
        let at = mesh.position(i);
        let along = normalize_or_zero(project(mesh.position(after) - at, n));
        let back = normalize_or_zero(project(mesh.position(before) - at, n));
        let angle = along.dot(back).clamp(-1.0, 1.0).acos();
        sum += angle * projected_s;
    }
    normalize_or_zero(sum)
}

/// A group's members as [`evaluate`] reads them.
struct Group<'a, F: Fn(u32) -> usize> {
    /// (good-triangle number, ∂P/∂s and ∂P/∂t projected on the tangent
    /// plane, without a usable derivative) per member.
    projected: &'a [(u32, Vec3, Vec3, bool)],
    /// The corner a good triangle has at the group's vertex.
    corner_of: F,
}

/// A degenerate face's corner takes the tangent of the first good corner
/// (in face order) welded to the same vertex, as MikkTSpace does.
fn copy_to_degenerate(mesh: &Input, good: &[u32], degenerate: &[u32], out: &mut [Vec4]) {
    if degenerate.is_empty() {
        return;
    }
    let mut first = vec![NONE; mesh.welded_count];
    for &f in good {
        for c in f as usize * 3..f as usize * 3 + 3 {
            let slot = &mut first[mesh.welded[c] as usize];
            if *slot == NONE {
                *slot = c as u32;
            }
        }
    }
    for &f in degenerate {
        for c in f as usize * 3..f as usize * 3 + 3 {
            let source = first[mesh.welded[c] as usize];
            out[c] = if source == NONE { Vec4::ZERO } else { out[source as usize] };
        }
    }
}
