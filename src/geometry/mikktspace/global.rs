//! MikkTSpace's grouping walk over the whole mesh in face order: the path
//! for meshes with faces that have no texture-space derivative, whose
//! orientation the first group to reach them decides (MikkTSpace's one
//! order dependency).

use glam::Vec4;
use rayon::prelude::*;

use super::local::Around;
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
/// k to k + 1), as the faces around each welded vertex pair them
/// ([`Around::pair`]: the one pairing rule both paths use): edge k is
/// corner k's outgoing edge.
fn neighbours(count: usize, welded_count: usize, welded: &impl Fn(usize, usize) -> u32) -> Vec<[u32; 3]> {
    let welded = |corner: usize| welded(corner / 3, corner % 3);
    let around = Buckets::of(count * 3, welded_count, welded);
    let mut neighbours = vec![[NONE; 3]; count];
    let mut faces = Around::default();
    for corners in around.iter() {
        faces.pair(corners, &welded);
        for (&corner, &partner) in corners.iter().zip(&faces.outgoing) {
            if partner != NONE {
                neighbours[corner as usize / 3][corner as usize % 3] = corners[partner as usize] / 3;
            }
        }
    }
    neighbours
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
