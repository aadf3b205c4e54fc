//! MikkTSpace vertex by vertex, on all cores. When every face has a
//! texture-space derivative, a corner's group depends only on the faces
//! around its welded vertex: their shared edges (paired in face order, as
//! the whole-mesh pairing pairs them, since both ends of an edge see the
//! same faces in the same order) and their orientations. So each vertex
//! pairs, walks and evaluates its own faces, and no edge list of the whole
//! mesh is ever sorted.

use std::ops::Range;

use glam::Vec4;
use rayon::prelude::*;

use super::{Input, NONE, Scratch, Triangle, group_tangent};
use crate::geometry::grouping::Buckets;

/// Welded vertices per parallel task (and between two cancel polls).
const VERTICES_PER_TASK: usize = 8192;

/// Each corner's tangent, for the faces in `good` (their `triangles`, none
/// without a texture-space derivative): every good corner gets one.
pub(super) fn corner_tangents(mesh: &Input, good: &[u32], triangles: &[Triangle]) -> Vec<Vec4> {
    // Good-triangle corners (g · 3 + k), bucketed by welded vertex in face order.
    let welded = |corner: usize| mesh.welded[good[corner / 3] as usize * 3 + corner % 3];
    let around = Buckets::of(good.len() * 3, mesh.welded_count, welded);
    let mut result = vec![Vec4::ZERO; around.order.len()];
    let tasks = split_by_vertices(&around, &mut result);
    // The import's cancel request, polled before each task (on the pool's threads).
    let cancel = crate::cancel::current();
    tasks.into_par_iter().for_each_init(Around::default, |around_vertex, (vertices, slots)| {
        if cancel.is_cancelled() {
            return;
        }
        let base = around.offsets[vertices.start] as usize;
        for v in vertices {
            let range = around.offsets[v] as usize..around.offsets[v + 1] as usize;
            let slots = &mut slots[range.start - base..range.end - base];
            around_vertex.tangents(v as u32, around.bucket(v), &welded, (mesh, triangles), slots);
        }
    });
    let mut out = vec![Vec4::ZERO; mesh.indices.len()];
    for (&corner, tangent) in around.order.iter().zip(result) {
        let face = triangles[corner as usize / 3].face as usize;
        out[face * 3 + corner as usize % 3] = tangent;
    }
    out
}

/// `result` (one slot per bucketed corner) cut at every
/// `VERTICES_PER_TASK`-th vertex, with the vertices each piece holds.
fn split_by_vertices<'a>(around: &Buckets, result: &'a mut [Vec4]) -> Vec<(Range<usize>, &'a mut [Vec4])> {
    let vertices = around.offsets.len() - 1;
    let mut rest = result;
    let mut tasks = Vec::with_capacity(vertices.div_ceil(VERTICES_PER_TASK));
    for start in (0..vertices).step_by(VERTICES_PER_TASK) {
        let end = (start + VERTICES_PER_TASK).min(vertices);
        let len = (around.offsets[end] - around.offsets[start]) as usize;
        let (piece, tail) = std::mem::take(&mut rest).split_at_mut(len);
        tasks.push((start..end, piece));
        rest = tail;
    }
    tasks
}

/// One worker's buffers for the faces around one vertex (reused).
#[derive(Default)]
pub(super) struct Around {
    /// (the edge's other welded end, the corner's place, outgoing from the vertex).
    edges: Vec<(u32, u32, bool)>,
    /// The neighbour across each corner's outgoing and incoming edge (places).
    pub(super) outgoing: Vec<u32>,
    incoming: Vec<u32>,
    assigned: Vec<u32>,
    members: Vec<u32>,
    places: Vec<u32>,
    stack: Vec<u32>,
    scratch: Scratch,
}

impl Around {
    /// The tangents of `corners` (good-triangle corners at welded vertex
    /// `vertex`, in face order) into `slots`, one per corner.
    fn tangents(
        &mut self,
        vertex: u32,
        corners: &[u32],
        welded: &impl Fn(usize) -> u32,
        (mesh, triangles): (&Input, &[Triangle]),
        slots: &mut [Vec4],
    ) {
        self.pair(corners, welded);
        self.assigned.clear();
        self.assigned.resize(corners.len(), NONE);
        let orientation = |place: u32| triangles[corners[place as usize] as usize / 3].orientation;
        for seed in 0..corners.len() as u32 {
            if self.assigned[seed as usize] != NONE {
                continue;
            }
            let side = orientation(seed);
            self.places.clear();
            self.stack.clear();
            self.stack.push(seed);
            // Depth first, the incoming edge's neighbour before the outgoing
            // one's, as MikkTSpace's recursion visits them.
            while let Some(place) = self.stack.pop() {
                if place == NONE || self.assigned[place as usize] != NONE || orientation(place) != side {
                    continue;
                }
                self.assigned[place as usize] = seed;
                self.places.push(place);
                self.stack.extend([self.outgoing[place as usize], self.incoming[place as usize]]);
            }
            self.members.clear();
            self.members.extend(self.places.iter().map(|&p| corners[p as usize] / 3));
            let tangent = group_tangent(&self.members, (vertex, side), mesh, triangles, &mut self.scratch);
            for (k, &place) in self.places.iter().enumerate() {
                slots[place as usize] = tangent.of(k);
            }
        }
    }

    /// Pairs the faces around the vertex across each edge: on one welded
    /// edge, each face not yet paired with the first later face (in face
    /// order) that runs it the other way and is not paired either.
    pub(super) fn pair(&mut self, corners: &[u32], welded: &impl Fn(usize) -> u32) {
        self.edges.clear();
        for (place, &corner) in corners.iter().enumerate() {
            let (face, k) = (corner as usize / 3 * 3, corner as usize % 3);
            self.edges.push((welded(face + (k + 1) % 3), place as u32, true));
            self.edges.push((welded(face + (k + 2) % 3), place as u32, false));
        }
        self.edges.sort_unstable();
        for list in [&mut self.outgoing, &mut self.incoming] {
            list.clear();
            list.resize(corners.len(), NONE);
        }
        for run in self.edges.chunk_by(|a, b| a.0 == b.0) {
            for (i, &(_, a, a_out)) in run.iter().enumerate() {
                let slot = |place: u32, out: bool, outgoing: &[u32], incoming: &[u32]| {
                    if out { outgoing[place as usize] } else { incoming[place as usize] }
                };
                if slot(a, a_out, &self.outgoing, &self.incoming) != NONE {
                    continue;
                }
                let partner = run[i + 1..]
                    .iter()
                    .find(|&&(_, b, b_out)| b_out != a_out && slot(b, b_out, &self.outgoing, &self.incoming) == NONE);
                if let Some(&(_, b, _)) = partner {
                    let (a_list, b_list) = if a_out {
                        (&mut self.outgoing, &mut self.incoming)
                    } else {
                        (&mut self.incoming, &mut self.outgoing)
                    };
                    a_list[a as usize] = b;
                    b_list[b as usize] = a;
                }
            }
        }
    }
}
