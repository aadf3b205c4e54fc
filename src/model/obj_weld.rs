//! The OBJ's face corners welded into vertices: each distinct (position,
//! texture coordinate, normal) once, in order of first appearance.

use rayon::prelude::*;

use super::obj_reader::Corner;
use crate::budget::{self, BudgetError};

/// Buckets up to this size are welded by comparing each corner with the
/// distinct ones before it; larger ones (a vertex many faces share with
/// many texture coordinates or normals) by sorting.
const SMALL_BUCKET: usize = 16;

/// The distinct corners in order of first appearance, and each corner's
/// index among them. Corners are bucketed by position (counting sort),
/// each bucket welded on its own on both cores: O(n) for ordinary meshes,
/// O(n log n) whatever the topology.
pub(super) fn weld(corners: &[Corner]) -> Result<(Vec<Corner>, Vec<u32>), BudgetError> {
    let what = || "the OBJ's vertex weld".to_owned();
    let positions = corners.iter().map(|c| c[0] as usize + 1).max().unwrap_or(0);
    let mut starts: Vec<u32> = budget::try_filled(what, positions + 1, 0)?;
    for c in corners {
        starts[c[0] as usize + 1] += 1;
    }
    for k in 1..starts.len() {
        starts[k] += starts[k - 1];
    }
    // Corners by position, each bucket in file order.
    let mut order: Vec<u32> = budget::try_filled(what, corners.len(), 0)?;
    let mut fill = starts.clone();
    for (k, c) in corners.iter().enumerate() {
        let slot = &mut fill[c[0] as usize];
        order[*slot as usize] = k as u32;
        *slot += 1;
    }
    // Each corner's first equal corner, bucket by bucket.
    let firsts: Vec<Vec<(u32, u32)>> = starts
        .par_windows(2)
        .with_min_len(4096)
        .fold(Vec::new, |mut out, bucket| {
            let members = &order[bucket[0] as usize..bucket[1] as usize];
            first_equal(members, corners, &mut out);
            out
        })
        .collect();
    let mut first: Vec<u32> = budget::try_filled(what, corners.len(), 0)?;
    for (k, f) in firsts.into_iter().flatten() {
        first[k as usize] = f;
    }
    let mut indices: Vec<u32> = budget::try_filled(what, corners.len(), 0)?;
    let distinct = first.iter().enumerate().filter(|&(k, &f)| f as usize == k).count();
    let mut vertices = budget::try_vec(what, distinct)?;
    for k in 0..corners.len() {
        let f = first[k] as usize;
        indices[k] = if f == k {
            vertices.push(corners[k]);
            (vertices.len() - 1) as u32
        } else {
            indices[f]
        };
    }
    Ok((vertices, indices))
}

/// For the `members` of one position's bucket (in file order): (corner,
/// the first corner equal to it) into `out`.
fn first_equal(members: &[u32], corners: &[Corner], out: &mut Vec<(u32, u32)>) {
    if members.len() <= SMALL_BUCKET {
        let mut distinct: [u32; SMALL_BUCKET] = [0; SMALL_BUCKET];
        let mut n = 0;
        for &k in members {
            let c = corners[k as usize];
            let f = distinct[..n].iter().copied().find(|&d| corners[d as usize] == c).unwrap_or_else(|| {
                distinct[n] = k;
                n += 1;
                k
            });
            out.push((k, f));
        }
        return;
    }
    let mut sorted: Vec<(Corner, u32)> = members.iter().map(|&k| (corners[k as usize], k)).collect();
    sorted.sort_unstable();
    for run in sorted.chunk_by(|a, b| a.0 == b.0) {
        out.extend(run.iter().map(|&(_, k)| (k, run[0].1)));
    }
}

#[cfg(test)]
mod tests {
    use super::super::obj_reader::{NONE, read};

    #[test]
    fn corners_weld_in_order_of_first_appearance() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0 2\nvn 0 0 1\nf 3//1 1//1 2//1\nf 3//1 2//1 4//1\nf 3 2 4\n";
        let read = read(text.as_bytes()).expect("reads");
        let object = &read.objects[0];
        assert_eq!(
            object.vertices,
            [[2, NONE, 0], [0, NONE, 0], [1, NONE, 0], [3, NONE, 0], [2, NONE, NONE], [1, NONE, NONE], [3, NONE, NONE]]
        );
        assert_eq!(object.indices, [0, 1, 2, 0, 2, 3, 4, 5, 6]);
        assert_eq!(read.positions[3], [0.5, 0.5, 0.0], "divided by w");
    }

    #[test]
    fn a_bucket_of_many_distinct_corners_welds_by_sorting() {
        // One position shared by 3000 corners with 1000 texture coordinates.
        let mut text = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
        for k in 0..1000 {
            text.push_str(&format!("vt {k} 0\n"));
        }
        for k in 1..=1000 {
            text.push_str(&format!("f 1/{k} 2/1 3/1\nf 1/{k} 3/1 2/1\n"));
        }
        let read = read(text.as_bytes()).expect("reads");
        let object = &read.objects[0];
        assert_eq!(object.vertices.len(), 1002, "1000 corners at the first position, one at each other");
        assert_eq!(object.indices[..6], [0, 1, 2, 0, 2, 1]);
    }
}
