//! Undo and redo of mask edits, storing only the tiles an edit changed.
//!
//! A stroke saves each 32 × 32 tile the first time it touches it; undo swaps
//! the saved tiles with the mask's (so the same storage then holds the redo).
//! Tiles are kept losslessly and compactly: one value if uniform, 16-bit if
//! every value is on the 1/65535 grid (brush output always is, so are masks
//! read from 8- or 16-bit PNGs), else f32. Whole-mask edits keep the old mask.
//!
//! One history serves every plane of a document — the pattern mask and the
//! paint layer's two planes — so strokes on either are steps of one timeline
//! under one memory budget. A plane is named by its index in the slice of
//! masks the history is handed (`&mut [&mut BlendMask]`); a one-mask
//! caller's mask is plane 0.

use std::collections::VecDeque;

use super::{BlendMask, TexelRect};

/// Tile side in texels.
pub const TILE: u32 = 32;
/// Default memory budget of a history: the oldest steps go first beyond it.
pub const DEFAULT_BUDGET_BYTES: usize = 64 << 20;

#[derive(Clone, Debug)]
enum TileData {
    Uniform(f32),
    Quantized(Box<[u16]>),
    Exact(Box<[f32]>),
}

impl TileData {
    fn encode(values: Vec<f32>) -> Self {
        let first = values[0];
        if values.iter().all(|v| v.to_bits() == first.to_bits()) {
            return Self::Uniform(first);
        }
        // The brush's own rounding (`blend_toward`): exact for every value it writes.
        let quantize = |v: f32| (v * 65535.0 + 0.5) as u16;
        let on_grid = |v: f32| (0.0..=1.0).contains(&v) && (f32::from(quantize(v)) / 65535.0).to_bits() == v.to_bits();
        if values.iter().all(|v| on_grid(*v)) {
            Self::Quantized(values.iter().map(|v| quantize(*v)).collect())
        } else {
            Self::Exact(values.into_boxed_slice())
        }
    }

    fn value(&self, k: usize) -> f32 {
        match self {
            Self::Uniform(v) => *v,
            Self::Quantized(q) => f32::from(q[k]) / 65535.0,
            Self::Exact(e) => e[k],
        }
    }

    fn bytes(&self) -> usize {
        match self {
            Self::Uniform(_) => 4,
            Self::Quantized(q) => q.len() * 2,
            Self::Exact(e) => e.len() * 4,
        }
    }
}

#[derive(Clone, Debug)]
struct Tile {
    plane: usize,
    rect: TexelRect,
    data: TileData,
}

/// The unwrapped texel range `lo..hi` of a repeating axis of `size` texels,
/// as runs `(start, length)` inside `0..size` (at most one full period).
pub fn wrapped_runs(lo: i64, hi: i64, size: u32) -> Vec<(u32, u32)> {
    let size_i = i64::from(size);
    let hi = hi.min(lo + size_i);
    let mut runs = Vec::with_capacity(2);
    let mut x = lo;
    while x < hi {
        let start = x.rem_euclid(size_i);
        let run = (hi - x).min(size_i - start);
        runs.push((start as u32, run as u32));
        x += run;
    }
    runs
}

fn tile_rect(index: u32, width: u32, height: u32) -> TexelRect {
    let per_row = width.div_ceil(TILE);
    let (x, y) = ((index % per_row) * TILE, (index / per_row) * TILE);
    TexelRect { x, y, width: TILE.min(width - x), height: TILE.min(height - y) }
}

fn read_raw(values: &[f32], width: u32, rect: TexelRect) -> Vec<f32> {
    let mut out = Vec::with_capacity(rect.area() as usize);
    read_raw_into(values, width, rect, &mut out);
    out
}

/// Appends the values of `rect` (row by row) to `out`.
fn read_raw_into(values: &[f32], width: u32, rect: TexelRect, out: &mut Vec<f32>) {
    for y in rect.y..rect.y + rect.height {
        let start = (y * width + rect.x) as usize;
        out.extend_from_slice(&values[start..start + rect.width as usize]);
    }
}

fn read_tile(values: &[f32], width: u32, rect: TexelRect) -> TileData {
    TileData::encode(read_raw(values, width, rect))
}

/// Collects the tiles a stroke is about to change, before it changes them
/// (raw while painting, the cheapest copy; encoded when the stroke is committed).
pub struct StrokeRecorder {
    width: u32,
    height: u32,
    planes: Vec<usize>,
    touched: Vec<bool>,
    /// Each saved tile: its plane, its rectangle and where its values start in `data`.
    saved: Vec<(usize, TexelRect, usize)>,
    /// The saved tiles' values, one after the other (one growing buffer, not one allocation per tile).
    data: Vec<f32>,
}

impl StrokeRecorder {
    /// Saves every tile under a stamp's footprint `(x0, y0, x1, y1)` (texels,
    /// unwrapped: the mask repeats) unless this stroke already did.
    pub fn before_stamp(&mut self, values: &[f32], footprint: (i64, i64, i64, i64)) {
        self.before_stamp_planes(&[values], footprint);
    }

    /// [`StrokeRecorder::before_stamp`] for a stroke on several planes of one
    /// size: `values[k]` is the content of the recorder's k-th plane.
    pub fn before_stamp_planes(&mut self, values: &[&[f32]], footprint: (i64, i64, i64, i64)) {
        let (x0, y0, x1, y1) = footprint;
        let tiles_x = self.width.div_ceil(TILE);
        for (ys, yn) in wrapped_runs(y0, y1, self.height) {
            for ty in ys / TILE..=(ys + yn - 1) / TILE {
                for (xs, xn) in wrapped_runs(x0, x1, self.width) {
                    for tx in xs / TILE..=(xs + xn - 1) / TILE {
                        let tile = (ty * tiles_x + tx) as usize;
                        if !self.touched[tile] {
                            self.touched[tile] = true;
                            let rect = tile_rect(tile as u32, self.width, self.height);
                            for (plane, values) in self.planes.iter().zip(values) {
                                self.saved.push((*plane, rect, self.data.len()));
                                read_raw_into(values, self.width, rect, &mut self.data);
                            }
                        }
                    }
                }
            }
        }
    }

    /// Tiles saved so far.
    pub fn tile_count(&self) -> usize {
        self.saved.len()
    }
}

#[derive(Clone, Debug)]
enum Change {
    Tiles(Vec<Tile>),
    Replace(Vec<(usize, BlendMask)>),
}

impl Change {
    fn bytes(&self) -> usize {
        match self {
            Self::Tiles(tiles) => tiles.iter().map(|t| t.data.bytes() + std::mem::size_of::<Tile>()).sum(),
            Self::Replace(masks) => masks.iter().map(|(_, mask)| mask.values().len() * 4).sum(),
        }
    }

    /// Puts the stored content into `planes` and keeps what was there instead.
    fn swap(&mut self, planes: &mut [&mut BlendMask]) {
        match self {
            Self::Replace(others) => {
                for (plane, other) in others.iter_mut() {
                    if let Some(mask) = planes.get_mut(*plane) {
                        std::mem::swap(&mut **mask, other);
                    }
                }
            }
            Self::Tiles(tiles) => {
                for (plane, mask) in planes.iter_mut().enumerate() {
                    swap_tiles(tiles, plane, mask);
                }
            }
        }
    }
}

/// Swaps the stored tiles of `plane` with `mask`'s.
fn swap_tiles(tiles: &mut [Tile], plane: usize, mask: &mut BlendMask) {
    let (w, h) = (mask.width(), mask.height());
    let union = tiles.iter().filter(|t| t.plane == plane).fold(TexelRect::default(), |r, t| r.union(t.rect));
    if union.is_empty() {
        return;
    }
    let values = mask.values_mut_within(union.clamped(w, h));
    for tile in tiles.iter_mut().filter(|t| t.plane == plane) {
        let current = read_tile(values, w, tile.rect);
        let mut k = 0;
        for y in tile.rect.y..tile.rect.y + tile.rect.height {
            let start = (y * w + tile.rect.x) as usize;
            for v in &mut values[start..start + tile.rect.width as usize] {
                *v = tile.data.value(k);
                k += 1;
            }
        }
        tile.data = current;
    }
}

#[derive(Clone, Debug)]
struct Entry {
    before: u64,
    after: u64,
    change: Change,
}

/// The undo and redo stacks of one document's mask.
#[derive(Clone, Debug)]
pub struct MaskHistory {
    undo: VecDeque<Entry>,
    redo: Vec<Entry>,
    current: u64,
    next_id: u64,
    budget: usize,
}

impl Default for MaskHistory {
    fn default() -> Self {
        Self::with_budget(DEFAULT_BUDGET_BYTES)
    }
}

impl MaskHistory {
    /// An empty history that keeps at most `budget` bytes of saved tiles.
    pub fn with_budget(budget: usize) -> Self {
        Self { undo: VecDeque::new(), redo: Vec::new(), current: 0, next_id: 1, budget }
    }

    /// Identifies the mask's current state in this history (0 = as loaded).
    pub fn current(&self) -> u64 {
        self.current
    }

    /// Bytes held by all undo and redo steps.
    pub fn bytes(&self) -> usize {
        self.undo.iter().chain(&self.redo).map(|e| e.change.bytes()).sum()
    }

    /// Steps that can be undone.
    pub fn undo_len(&self) -> usize {
        self.undo.len()
    }

    /// A recorder for a stroke on `mask` (plane 0).
    pub fn begin_stroke(&self, mask: &BlendMask) -> StrokeRecorder {
        self.begin_stroke_on(&[0], mask.width(), mask.height())
    }

    /// A recorder for a stroke on `planes` (indices), all `width × height`.
    pub fn begin_stroke_on(&self, planes: &[usize], width: u32, height: u32) -> StrokeRecorder {
        let tiles = width.div_ceil(TILE) * height.div_ceil(TILE);
        StrokeRecorder {
            width,
            height,
            planes: planes.to_vec(),
            touched: vec![false; tiles as usize],
            saved: Vec::new(),
            data: Vec::new(),
        }
    }

    /// Ends a stroke on `mask` (plane 0): one undo step holding the tiles it
    /// really changed, if any. Returns the new state id.
    pub fn commit(&mut self, stroke: StrokeRecorder, mask: &BlendMask) -> u64 {
        self.commit_planes(stroke, &[mask])
    }

    /// Ends a stroke on the planes `planes[k]` it recorded.
    pub fn commit_planes(&mut self, stroke: StrokeRecorder, planes: &[&BlendMask]) -> u64 {
        let data = &stroke.data;
        let old = |rect: TexelRect, start: usize| &data[start..start + rect.area() as usize];
        let changed: Vec<Tile> = stroke
            .saved
            .iter()
            .filter(|(plane, rect, start)| {
                let Some(mask) = planes.get(*plane) else { return false };
                let now = read_raw(mask.values(), mask.width(), *rect);
                now.iter().zip(old(*rect, *start)).any(|(a, b)| a.to_bits() != b.to_bits())
            })
            .map(|&(plane, rect, start)| Tile { plane, rect, data: TileData::encode(old(rect, start).to_vec()) })
            .collect();
        if !changed.is_empty() {
            self.push(Change::Tiles(changed));
        }
        self.current
    }

    /// Records a whole-mask edit (new, clear, invert, fill, import): `previous` is the mask before it.
    pub fn record_replace(&mut self, previous: BlendMask) -> u64 {
        self.record_replace_planes(vec![(0, previous)])
    }

    /// Records one step that replaced several planes: `(plane, previous content)`.
    pub fn record_replace_planes(&mut self, previous: Vec<(usize, BlendMask)>) -> u64 {
        self.push(Change::Replace(previous));
        self.current
    }

    fn push(&mut self, change: Change) {
        let after = self.next_id;
        self.next_id += 1;
        self.undo.push_back(Entry { before: self.current, after, change });
        self.current = after;
        self.redo.clear();
        while self.undo.len() > 1 && self.bytes() > self.budget {
            self.undo.pop_front();
        }
    }

    /// Undoes the last step on `mask`; false if there is none.
    pub fn undo(&mut self, mask: &mut BlendMask) -> bool {
        self.undo_planes(&mut [mask])
    }

    /// Redoes the last undone step on `mask`; false if there is none.
    pub fn redo(&mut self, mask: &mut BlendMask) -> bool {
        self.redo_planes(&mut [mask])
    }

    fn undo_planes(&mut self, planes: &mut [&mut BlendMask]) -> bool {
        let Some(mut entry) = self.undo.pop_back() else { return false };
        entry.change.swap(planes);
        self.current = entry.before;
        self.redo.push(entry);
        true
    }

    fn redo_planes(&mut self, planes: &mut [&mut BlendMask]) -> bool {
        let Some(mut entry) = self.redo.pop() else { return false };
        entry.change.swap(planes);
        self.current = entry.after;
        self.undo.push_back(entry);
        true
    }

    /// Undoes or redoes until the mask is in state `target`; false if that
    /// state is no longer reachable (older than the budget kept).
    pub fn seek(&mut self, mask: &mut BlendMask, target: u64) -> bool {
        self.seek_planes(&mut [mask], target)
    }

    /// [`MaskHistory::seek`] on every plane the history's steps refer to.
    pub fn seek_planes(&mut self, planes: &mut [&mut BlendMask], target: u64) -> bool {
        if self.undo.iter().any(|e| e.before == target) || self.current == target {
            while self.current != target && self.undo_planes(planes) {}
        } else if self.redo.iter().any(|e| e.after == target) {
            while self.current != target && self.redo_planes(planes) {}
        }
        self.current == target
    }
}

#[cfg(test)]
mod tests;
