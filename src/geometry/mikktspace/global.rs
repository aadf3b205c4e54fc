//! MikkTSpace's grouping walk over the whole mesh in face order: the path
//! for meshes with faces that have no texture-space derivative, whose
//! orientation the first group to reach them decides (MikkTSpace's one
//! order dependency).

use glam::Vec4;
use rayon::prelude::*;

use super::{GroupTangent, Input, NONE, Scratch, Triangle, group_tangent};
use crate::geometry::grouping::Buckets;

/// Each corner's tangent, for the faces in `good` (their `triangles`,
/// whose orientation the walk may set); zero where no group reaches a corner.
pub(super) fn corner_tangents(mesh: &Input, good: &[u32], triangles: &mut [Triangle]) -> Vec<Vec4> {
    // The welded vertex at corner k of good triangle g.
    let welded = |g: usize, k: usize| mesh.welded[good[g] as usize * 3 + k];
    let neighbours = neighbours(good.len(), mesh.welded_count, &welded);
    if crate::cancel::requested() {
        return Vec::new();
    }
    let groups = Groups::build(triangles, &neighbours, &welded);
    let triangles = &*triangles;
    // The import's cancel request, polled for each group (on the pool's threads).
    let cancel = crate::cancel::current();
    let spaces: Vec<GroupTangent> = (0..groups.heads.len())
        .into_par_iter()
        .map_init(Scratch::default, |scratch, g| {
            if cancel.is_cancelled() {
                return GroupTangent::One(Vec4::ZERO);
            }
            group_tangent(groups.members(g), groups.heads[g], mesh, triangles, scratch)
        })
        .collect();
    let mut out = vec![Vec4::ZERO; mesh.indices.len()];
    for (g, space) in spaces.iter().enumerate() {
        for (k, &corner) in groups.corners(g).iter().enumerate() {
            out[corner as usize] = space.of(k);
        }
    }
    out
}

/// Each good triangle's neighbour across each edge (edge k runs from corner
/// k to k + 1): the first later face in face order on the same welded edge,
/// running it the other way, not yet paired. The edges are bucketed by
/// their smaller welded vertex (a counting sort, in face order), and each
/// bucket sorted by the other end.
fn neighbours(count: usize, welded_count: usize, welded: &impl Fn(usize, usize) -> u32) -> Vec<[u32; 3]> {
    let ends = |e: usize| (welded(e / 3, e % 3), welded(e / 3, (e % 3 + 1) % 3));
    let by_low = Buckets::of(count * 3, welded_count, |e| {
        let (a, b) = ends(e);
        a.min(b)
    });
    let mut neighbours = vec![[NONE; 3]; count];
    let mut bucket: Vec<(u32, u32)> = Vec::new();
    for edges in by_low.iter() {
        bucket.clear();
        bucket.extend(edges.iter().map(|&e| {
            let (a, b) = ends(e as usize);
            (a.max(b), e)
        }));
        bucket.sort_unstable();
        for run in bucket.chunk_by(|a, b| a.0 == b.0) {
            pair_faces(run, &ends, &mut neighbours);
        }
    }
    neighbours
}

/// Pairs the faces of one welded edge (`run`: edge numbers g·3 + k, in face order).
fn pair_faces(run: &[(u32, u32)], ends: &impl Fn(usize) -> (u32, u32), neighbours: &mut [[u32; 3]]) {
    let slot = |e: u32| (e as usize / 3, e as usize % 3);
    for (i, &(_, a)) in run.iter().enumerate() {
        let (fa, ka) = slot(a);
        if neighbours[fa][ka] != NONE {
            continue;
        }
        let (from, to) = ends(a as usize);
        let partner = run[i + 1..].iter().map(|&(_, b)| b).find(|&b| {
            let (fb, kb) = slot(b);
            neighbours[fb][kb] == NONE && ends(b as usize) == (to, from)
        });
        if let Some(b) = partner {
            let (fb, kb) = slot(b);
            neighbours[fa][ka] = fb as u32;
            neighbours[fb][kb] = fa as u32;
        }
    }
}

/// MikkTSpace's groups: the faces around one welded vertex, connected
/// through shared edges, of one orientation.
struct Groups {
    /// The welded vertex and orientation of each group.
    heads: Vec<(u32, bool)>,
    /// Group g's faces (good-triangle numbers, in the order the walk
    /// reached them) are `faces[starts[g]..starts[g + 1]]`.
    faces: Vec<u32>,
    /// The mesh corner each entry of `faces` has at the group's vertex.
    corners: Vec<u32>,
    starts: Vec<u32>,
}

impl Groups {
    /// The walk: every corner of every good triangle in order seeds a group
    /// unless already in one; the walk turns both ways around the vertex,
    /// depth first as MikkTSpace's recursion does (a face without a usable
    /// derivative takes the orientation of the first group that reaches it).
    fn build(triangles: &mut [Triangle], neighbours: &[[u32; 3]], welded: &impl Fn(usize, usize) -> u32) -> Self {
        let mut groups = Groups { heads: Vec::new(), faces: Vec::new(), corners: Vec::new(), starts: vec![0] };
        let mut assigned = vec![[NONE; 3]; triangles.len()];
        let mut stack: Vec<u32> = Vec::new();
        for f in 0..triangles.len() {
            // A cancelled import stops here (its tangents are dropped).
            if f % 65_536 == 0 && crate::cancel::requested() {
                break;
            }
            for i in 0..3 {
                if triangles[f].group_with_any || assigned[f][i] != NONE {
                    continue;
                }
                let id = groups.heads.len() as u32;
                let (vertex, orientation) = (welded(f, i), triangles[f].orientation);
                groups.heads.push((vertex, orientation));
                groups.faces.push(f as u32);
                groups.corners.push(triangles[f].face * 3 + i as u32);
                assigned[f][i] = id;
                stack.extend([neighbours[f][i], neighbours[f][(i + 2) % 3]]);
                while let Some(t) = stack.pop() {
                    if t == NONE {
                        continue;
                    }
                    let t = t as usize;
                    let Some(j) = (0..3).find(|&j| welded(t, j) == vertex) else { continue };
                    if assigned[t][j] != NONE {
                        continue;
                    }
                    if triangles[t].group_with_any && assigned[t] == [NONE; 3] {
                        triangles[t].orientation = orientation;
                    }
                    if triangles[t].orientation != orientation {
                        continue;
                    }
                    groups.faces.push(t as u32);
                    groups.corners.push(triangles[t].face * 3 + j as u32);
                    assigned[t][j] = id;
                    stack.extend([neighbours[t][j], neighbours[t][(j + 2) % 3]]);
                }
                groups.starts.push(groups.faces.len() as u32);
            }
        }
        groups
    }

    fn members(&self, g: usize) -> &[u32] {
        &self.faces[self.starts[g] as usize..self.starts[g + 1] as usize]
    }

    fn corners(&self, g: usize) -> &[u32] {
        &self.corners[self.starts[g] as usize..self.starts[g + 1] as usize]
    }
}
