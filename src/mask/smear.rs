//! The texels one dab covers, as row runs with a weight each, and what the
//! brush does with them: adds them to the stroke's layer (paint, erase),
//! or blurs or smudges β there.
//!
//! Blur moves each texel toward the mean of its 3 × 3 neighbourhood;
//! smudge toward the texel one dab step back along the stroke (dragging β
//! forward). On the paint layer both work on premultiplied values (value ×
//! coverage) and on coverage, so paint smears out over the pattern instead
//! of dragging unpainted values into it. New values are computed from the
//! dab's old ones before any is written (the result does not depend on the
//! order texels are visited in).

use super::brush::{Brush, BrushMode, blend_toward};
use super::sample::Addressing;
use super::stroke::Dab;
use super::stroke_layer::{Composite, StrokeLayer};

/// A layer's texel grid and its closed axes (neighbours wrap there, clamp elsewhere).
#[derive(Clone, Copy, Debug)]
pub(super) struct Grid {
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) addressing: Addressing,
}

impl Grid {
    /// The plane index of texel `(x, y)` (any integers), wrapped or clamped.
    fn index(self, x: i64, y: i64) -> usize {
        let axis = |k: i64, size: u32, wrap: bool| {
            let size = i64::from(size);
            if wrap { k.rem_euclid(size) } else { k.clamp(0, size - 1) }
        };
        let (x, y) = (axis(x, self.width, self.addressing.0), axis(y, self.height, self.addressing.1));
        (y * i64::from(self.width) + x) as usize
    }
}

/// Blur or smudge, with what smudge drags from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Smear {
    Blur,
    /// β comes from `back` texels behind each texel (the dab's step).
    Smudge {
        back: (i64, i64),
    },
}

impl Smear {
    /// The smear `brush` makes at `dab`, or None for a paint or erase dab.
    pub(super) fn of(brush: &Brush, dab: &Dab) -> Option<Self> {
        match brush.mode {
            BrushMode::Blur => Some(Self::Blur),
            BrushMode::Smudge => {
                let back = ((dab.center.0 - dab.from.0).round() as i64, (dab.center.1 - dab.from.1).round() as i64);
                Some(Self::Smudge { back })
            }
            BrushMode::Paint | BrushMode::Erase | BrushMode::Fill => None,
        }
    }
}

/// A dab's texels: runs `(y, x, length)` within the layer (already
/// wrapped), their weights one after the other.
#[derive(Clone, Debug, Default)]
pub(super) struct DabTexels {
    runs: Vec<(u32, u32, u32)>,
    weights: Vec<f32>,
    /// Blur and smudge's new values (index, weight, premultiplied value,
    /// coverage), kept between dabs so a stroke allocates once.
    smeared: Vec<(usize, f32, f32, f32)>,
}

impl DabTexels {
    pub(super) fn clear(&mut self) {
        self.runs.clear();
        self.weights.clear();
    }

    /// Appends a run of `length` texels from `x` on row `y` and hands out
    /// its weights (zero) to fill in place.
    pub(super) fn push_run_to_fill(&mut self, y: u32, x: u32, length: usize) -> &mut [f32] {
        let before = self.weights.len();
        if length > 0 {
            self.runs.push((y, x, length as u32));
        }
        self.weights.resize(before + length, 0.0);
        &mut self.weights[before..]
    }

    /// The runs with their weights.
    fn each(&self) -> impl Iterator<Item = ((u32, u32), &[f32])> {
        let mut start = 0;
        self.runs.iter().map(move |&(y, x, n)| {
            let weights = &self.weights[start..start + n as usize];
            start += n as usize;
            ((y, x), weights)
        })
    }

    /// Adds the dab to the stroke's layer at `opacity`.
    pub(super) fn add_to(&self, stroke: &mut StrokeLayer, opacity: f32, composite: Composite, planes: [&mut [f32]; 2]) {
        let [values, coverage] = planes;
        for (at, weights) in self.each() {
            stroke.add_run(at, weights, opacity, composite, [&mut *values, &mut *coverage]);
        }
    }

    /// Blurs or smudges the texels on `grid`; `planes[1]` is the paint
    /// layer's coverage (empty for the pattern).
    pub(super) fn smear(&mut self, smear: Smear, grid: Grid, planes: [&mut [f32]; 2]) {
        let [values, coverage] = planes;
        let layered = !coverage.is_empty();
        // Premultiplied on the paint layer: what a texel contributes is value × coverage.
        let sample = |values: &[f32], coverage: &[f32], k: usize| {
            if layered { (values[k] * coverage[k], coverage[k]) } else { (values[k], 1.0) }
        };
        let mut new = std::mem::take(&mut self.smeared);
        new.clear();
        for ((y, x0), weights) in self.each() {
            for (k, &w) in weights.iter().enumerate() {
                let (x, y) = (i64::from(x0) + k as i64, i64::from(y));
                let (pm, c) = match smear {
                    Smear::Blur => {
                        let mut sum = (0.0, 0.0);
                        for (dx, dy) in (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| (dx, dy))) {
                            let (p, q) = sample(values, coverage, grid.index(x + dx, y + dy));
                            sum = (sum.0 + p, sum.1 + q);
                        }
                        (sum.0 / 9.0, sum.1 / 9.0)
                    }
                    Smear::Smudge { back } => sample(values, coverage, grid.index(x - back.0, y - back.1)),
                };
                new.push((grid.index(x, y), w, pm, c));
            }
        }
        for &(k, w, pm, c) in &new {
            if layered {
                let (pm0, c0) = sample(values, coverage, k);
                let (pm1, c1) = (pm0 + (pm - pm0) * w.clamp(0.0, 1.0), blend_toward(c0, c, w));
                coverage[k] = c1;
                if c1 > 0.0 {
                    values[k] = blend_toward(0.0, (pm1 / c1).clamp(0.0, 1.0), 1.0);
                }
            } else {
                values[k] = blend_toward(values[k], pm, w);
            }
        }
        self.smeared = new;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(width: u32, height: u32) -> Grid {
        Grid { width, height, addressing: (true, true) }
    }

    #[test]
    fn blur_moves_toward_the_neighbourhood_mean_and_keeps_a_flat_field() {
        let (w, h) = (8u32, 8u32);
        let mut values = vec![0.0f32; 64];
        values[3 * 8 + 3] = 1.0;
        let mut texels = DabTexels::default();
        texels.push_run_to_fill(3, 2, 3).fill(1.0);
        texels.smear(Smear::Blur, grid(w, h), [&mut values, &mut []]);
        assert!((values[3 * 8 + 3] - 1.0 / 9.0).abs() < 1e-4, "the peak spreads: {}", values[27]);
        assert!((values[3 * 8 + 2] - 1.0 / 9.0).abs() < 1e-4, "from the old values, not the new: {}", values[26]);
        let mut flat = vec![0.4f32; 64];
        texels.smear(Smear::Blur, grid(w, h), [&mut flat, &mut []]);
        assert!(flat.iter().all(|v| (v - 0.4).abs() < 1e-4));
    }

    #[test]
    fn smudge_drags_from_behind_and_paint_smears_premultiplied() {
        let (w, h) = (8u32, 1u32);
        let mut values: Vec<f32> = (0..8).map(|x| x as f32 / 7.0).collect();
        let mut texels = DabTexels::default();
        texels.push_run_to_fill(0, 4, 1).fill(1.0);
        texels.smear(Smear::Smudge { back: (2, 0) }, grid(w, h), [&mut values, &mut []]);
        assert!((values[4] - 2.0 / 7.0).abs() < 1e-4, "texel 4 takes texel 2's β: {}", values[4]);
        // On the paint layer, smudging unpainted texels over paint thins its coverage, not its value.
        let (mut values, mut coverage) = (vec![0.8f32; 8], vec![1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        texels.smear(Smear::Smudge { back: (3, 0) }, grid(w, h), [&mut values, &mut coverage]);
        assert_eq!(coverage[4], 1.0, "paint dragged onto texel 4");
        let mut half = DabTexels::default();
        half.push_run_to_fill(0, 2, 1).fill(0.5);
        half.smear(Smear::Smudge { back: (1, 0) }, grid(w, h), [&mut values, &mut coverage]);
        assert!((coverage[2] - 0.5).abs() < 1e-4 && (values[2] - 0.8).abs() < 1e-4, "{} {}", coverage[2], values[2]);
    }
}
