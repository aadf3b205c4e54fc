//! A stroke's own layer: what one stroke has laid down so far, per texel,
//! composited onto what the layer held when the stroke began (as Krita's
//! and Photoshop's brushes do). Each dab adds to the stroke's coverage α at
//! its flow, α' = α + (1 − α)·w, and the layer shows the stroke at
//! a = α·opacity over its base — so a stroke never exceeds its opacity
//! however often it overlaps itself, while flow builds up within it.
//!
//! Only the tiles a stroke touches are stored (α, the opacity reached, the
//! base values), `TILE` × `TILE` texels each (smaller than the undo
//! history's: a new tile costs 16 bytes a texel, and a dab's edge touches
//! fewer of them).

use super::brush::blend_toward;

/// Side of a stroke tile, in texels.
const TILE: u32 = 32;
const TILE_TEXELS: usize = (TILE * TILE) as usize;
/// Marks a tile the stroke has not touched.
const NONE: u32 = u32::MAX;

/// How the stroke's coverage changes the layer under it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Composite {
    /// The tiled pattern (one plane): β toward `target` by a.
    Pattern {
        /// The β painted.
        target: f32,
    },
    /// The paint layer (value and coverage planes): paint of value `target`
    /// over what is there ("over" on straight values).
    Over {
        /// The β painted.
        target: f32,
    },
    /// The paint layer's eraser: coverage lowered by a, values kept.
    Erase,
}

/// One touched tile: the stroke's coverage, the largest opacity of the
/// dabs that reached each texel, and the layer's planes before the stroke.
struct StrokeTile {
    alpha: Box<[f32]>,
    opacity: Box<[f32]>,
    base: [Box<[f32]>; 2],
}

impl StrokeTile {
    /// Adds `weights` to the stroke's coverage of texels `t` at `opacity`
    /// and returns the amounts shown there, α × the largest opacity that reached each.
    /// (The run lies within one tile row: at most `TILE` texels.)
    fn accumulate(&mut self, t: std::ops::Range<usize>, weights: &[f32], opacity: f32) -> [f32; TILE as usize] {
        let (alpha, reached) = (&mut self.alpha[t.clone()], &mut self.opacity[t]);
        let mut shown = [0.0; TILE as usize];
        for (((alpha, reached), shown), &w) in alpha.iter_mut().zip(reached).zip(shown.iter_mut()).zip(weights) {
            let w = w.clamp(0.0, 1.0);
            *alpha += (1.0 - *alpha) * w;
            *reached = if w > 0.0 { reached.max(opacity) } else { *reached };
            *shown = *alpha * *reached;
        }
        shown
    }
}

/// The stroke's coverage over a `width × height` layer (see the module docs).
pub struct StrokeLayer {
    width: u32,
    height: u32,
    tiles_x: u32,
    /// Per tile of the layer, its index in `tiles` or `NONE`.
    slots: Vec<u32>,
    tiles: Vec<StrokeTile>,
}

impl StrokeLayer {
    /// An empty stroke over a `width × height` layer.
    pub fn new(width: u32, height: u32) -> Self {
        let (tiles_x, tiles_y) = (width.div_ceil(TILE), height.div_ceil(TILE));
        Self { width, height, tiles_x, slots: vec![NONE; tiles_x as usize * tiles_y as usize], tiles: Vec::new() }
    }

    /// Whether the stroke was made for a `width × height` layer.
    pub fn fits(&self, width: u32, height: u32) -> bool {
        (self.width, self.height) == (width, height)
    }

    /// Tiles the stroke has touched.
    pub fn tile_count(&self) -> usize {
        self.tiles.len()
    }

    /// Adds a dab to the texels `x0 .. x0 + weights.len()` of row `y` (all
    /// within the layer: the caller has wrapped them), `weights` being each
    /// texel's flow × falloff, at `opacity`; writes the composite into the
    /// planes (`planes[1]` is the paint layer's coverage, unused for the pattern).
    pub fn add_run(
        &mut self,
        (y, x0): (u32, u32),
        weights: &[f32],
        opacity: f32,
        composite: Composite,
        planes: [&mut [f32]; 2],
    ) {
        let [values, coverage] = planes;
        let mut x = x0;
        let mut rest = weights;
        while !rest.is_empty() {
            let in_tile = ((TILE - x % TILE) as usize).min(rest.len());
            let (run, next) = rest.split_at(in_tile);
            let slot = self.slot((y, x), [values, coverage]);
            let tile = &mut self.tiles[slot];
            let start = ((y % TILE) * TILE + x % TILE) as usize;
            let row = (y * self.width + x) as usize;
            let n = run.len();
            let (t, i) = (start..start + n, row..row + n);
            let shown = tile.accumulate(t.clone(), run, opacity);
            let a = &shown[..n];
            // The pattern has no coverage plane: its tiles keep none.
            let (v0, c0) = (&tile.base[0][t.clone()], tile.base[1].get(t).unwrap_or_default());
            // One loop per composite (no branch per texel: they vectorize).
            match composite {
                Composite::Pattern { target } => {
                    for ((v, &b), &a) in values[i].iter_mut().zip(v0).zip(a) {
                        *v = blend_toward(b, target, a);
                    }
                }
                Composite::Over { target } => {
                    let planes = values[i.clone()].iter_mut().zip(&mut coverage[i]);
                    for (((v, c), (&v0, &c0)), &a) in planes.zip(v0.iter().zip(c0)).zip(a) {
                        // v' = (v·c·(1 − a) + w·a) / c' = v + (w − v)·a / c'.
                        *v = blend_toward(v0, target, a / (c0 + (1.0 - c0) * a).max(1e-30));
                        *c = blend_toward(c0, 1.0, a);
                    }
                }
                Composite::Erase => {
                    for ((c, &c0), &a) in coverage[i].iter_mut().zip(c0).zip(a) {
                        *c = blend_toward(c0, 0.0, a);
                    }
                }
            }
            x += in_tile as u32;
            rest = next;
        }
    }

    /// The tile holding texel `(x, y)`, saving the planes' values under it on first touch.
    fn slot(&mut self, (y, x): (u32, u32), planes: [&[f32]; 2]) -> usize {
        let tile = ((y / TILE) * self.tiles_x + x / TILE) as usize;
        if self.slots[tile] != NONE {
            return self.slots[tile] as usize;
        }
        let (tx, ty) = ((x / TILE) * TILE, (y / TILE) * TILE);
        let save = |plane: &[f32]| {
            if plane.is_empty() {
                return Box::default();
            }
            let mut saved = vec![0.0f32; TILE_TEXELS].into_boxed_slice();
            for row in ty..(ty + TILE).min(self.height) {
                let n = (TILE.min(self.width - tx)) as usize;
                let from = (row * self.width + tx) as usize;
                if let Some(src) = plane.get(from..from + n) {
                    let to = ((row - ty) * TILE) as usize;
                    saved[to..to + n].copy_from_slice(src);
                }
            }
            saved
        };
        let base = [save(planes[0]), save(planes[1])];
        self.tiles.push(StrokeTile {
            alpha: vec![0.0; TILE_TEXELS].into_boxed_slice(),
            opacity: vec![0.0; TILE_TEXELS].into_boxed_slice(),
            base,
        });
        self.slots[tile] = (self.tiles.len() - 1) as u32;
        self.slots[tile] as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(layer: &mut StrokeLayer, values: &mut [f32], coverage: &mut [f32], weights: &[f32], composite: Composite) {
        layer.add_run((1, 60), weights, 0.5, composite, [values, coverage]);
    }

    #[test]
    fn a_stroke_never_exceeds_its_opacity_however_often_it_overlaps() {
        let (w, h) = (130u32, 3u32);
        let mut values = vec![0.0f32; (w * h) as usize];
        let mut coverage = vec![0.0f32; (w * h) as usize];
        let mut layer = StrokeLayer::new(w, h);
        for _ in 0..50 {
            run(&mut layer, &mut values, &mut coverage, &[0.3; 10], Composite::Pattern { target: 1.0 });
        }
        let row = &values[(w + 60) as usize..(w + 70) as usize];
        assert!(row.iter().all(|v| (v - 0.5).abs() <= 1.0 / 65535.0), "capped at the opacity: {row:?}");
        assert_eq!(layer.tile_count(), 2, "the run crosses a tile edge at x = 64");
        assert_eq!(values[(w + 59) as usize], 0.0, "nothing outside the run");
    }

    #[test]
    fn flow_builds_up_within_the_cap() {
        let (w, h) = (64u32, 2u32);
        let (mut values, mut coverage) = (vec![0.2f32; 128], vec![0.0f32; 128]);
        let mut layer = StrokeLayer::new(w, h);
        let mut last = 0.2;
        for k in 1..=6 {
            layer.add_run((0, 0), &[0.25], 1.0, Composite::Pattern { target: 1.0 }, [&mut values, &mut coverage]);
            let alpha = 1.0 - 0.75f32.powi(k);
            let expected = blend_toward(0.2, 1.0, alpha);
            assert!((values[0] - expected).abs() < 2e-5, "dab {k}: {} vs {expected}", values[0]);
            assert!(values[0] > last);
            last = values[0];
        }
    }

    #[test]
    fn over_and_erase_composite_from_the_base() {
        let (mut values, mut coverage) = (vec![0.0f32; 64], vec![0.5f32; 64]);
        let mut layer = StrokeLayer::new(64, 1);
        layer.add_run((0, 0), &[1.0], 1.0, Composite::Over { target: 1.0 }, [&mut values, &mut coverage]);
        assert_eq!((values[0], coverage[0]), (1.0, 1.0), "a full dab covers what was there");
        let mut erase = StrokeLayer::new(64, 1);
        let (mut values, mut coverage) = (vec![0.3f32; 64], vec![0.8f32; 64]);
        for _ in 0..4 {
            erase.add_run((0, 0), &[1.0], 0.5, Composite::Erase, [&mut values, &mut coverage]);
        }
        assert_eq!(values[0], 0.3, "the eraser keeps values");
        assert!((coverage[0] - 0.4).abs() < 1e-4, "half the coverage, however often: {}", coverage[0]);
    }
}
