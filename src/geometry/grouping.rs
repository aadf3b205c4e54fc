//! Grouping a mesh's corners by a key of their vertex (equal position, or
//! equal position, normal and texture coordinate) in O(n log n) over the
//! vertices and O(n) over the corners: the vertices' keys are sorted (on
//! all cores), the corners bucketed by the ids that gives.

use rayon::prelude::*;

/// An id per item, equal exactly where the keys are equal, numbered in the
/// order the items first use them (so what is near in the items' order is
/// near in the ids'; sorted keys would scatter it), and how many distinct
/// keys there are.
pub(super) fn unique_ids<K: Ord + Copy + Send + Sync>(keys: &[K]) -> (Vec<u32>, usize) {
    let mut sorted: Vec<(K, u32)> = keys.par_iter().enumerate().map(|(i, &k)| (k, i as u32)).collect();
    sorted.par_sort_unstable_by(|a, b| a.0.cmp(&b.0));
    let mut run_ids = vec![0u32; keys.len()];
    let mut count = 0usize;
    for run in sorted.chunk_by(|a, b| a.0 == b.0) {
        run.iter().for_each(|&(_, i)| run_ids[i as usize] = count as u32);
        count += 1;
    }
    let mut renumbered = vec![u32::MAX; count];
    let mut next = 0u32;
    let ids = run_ids
        .iter()
        .map(|&run| {
            let id = &mut renumbered[run as usize];
            if *id == u32::MAX {
                *id = next;
                next += 1;
            }
            *id
        })
        .collect();
    (ids, count)
}

/// Corners bucketed by `group_of(corner)` (in `0..groups`), each bucket in
/// corner order: `order[offsets[g]..offsets[g + 1]]` are group `g`'s corners.
pub(super) struct Buckets {
    /// The corners, bucket after bucket.
    pub order: Vec<u32>,
    /// Where each bucket starts in `order` (one more entry than buckets).
    pub offsets: Vec<u32>,
}

impl Buckets {
    /// A counting sort of `corners` corners by their group.
    pub fn of(corners: usize, groups: usize, group_of: impl Fn(usize) -> u32) -> Self {
        let mut offsets = vec![0u32; groups + 1];
        (0..corners).for_each(|c| offsets[group_of(c) as usize + 1] += 1);
        for g in 0..groups {
            offsets[g + 1] += offsets[g];
        }
        let mut next = offsets.clone();
        let mut order = vec![0u32; corners];
        for c in 0..corners {
            let slot = &mut next[group_of(c) as usize];
            order[*slot as usize] = c as u32;
            *slot += 1;
        }
        Self { order, offsets }
    }

    /// The corners of group `g`.
    pub fn bucket(&self, g: usize) -> &[u32] {
        &self.order[self.offsets[g] as usize..self.offsets[g + 1] as usize]
    }

    /// The buckets, in group order.
    pub fn iter(&self) -> impl Iterator<Item = &[u32]> {
        self.offsets.windows(2).map(|w| &self.order[w[0] as usize..w[1] as usize])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_keys_share_an_id_and_buckets_keep_corner_order() {
        let (ids, count) = unique_ids(&[7, 3, 7, 9, 3]);
        assert_eq!(count, 3);
        assert_eq!(ids, [0, 1, 0, 2, 1], "numbered in first-use order");
        assert_eq!((ids[0], ids[1], ids[3]), (ids[2], ids[4], ids[3]));
        assert!(ids[0] != ids[1] && ids[1] != ids[3] && ids[0] != ids[3]);
        let buckets = Buckets::of(6, 3, |c| [2, 0, 2, 1, 0, 2][c]);
        let listed: Vec<&[u32]> = buckets.iter().collect();
        assert_eq!(listed, [&[1, 4][..], &[3], &[0, 2, 5]]);
    }
}
