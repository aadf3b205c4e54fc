//! The stroke engine: pointer samples in, dabs out. The brush point
//! follows the pointer on a lazy-mouse string (the stabilizer), dabs are
//! placed along its path every `spacing × radius` texels (exactly, across
//! pointer events), pressure is interpolated along each segment and scales
//! the radius and/or the opacity, and size and position jitter come from a
//! per-stroke seeded generator (the same stroke gives the same dabs).
//!
//! Coordinates are texels of the layer painted, unwrapped across closed
//! seams by the caller.

use super::brush::Brush;

/// One pointer sample: where it is and how hard it presses (a mouse: 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointerSample {
    /// Texel coordinates on the layer painted.
    pub at: (f32, f32),
    /// Pen pressure in [0, 1].
    pub pressure: f32,
}

impl PointerSample {
    /// A sample at full pressure (a mouse).
    pub fn mouse(at: (f32, f32)) -> Self {
        Self { at, pressure: 1.0 }
    }
}

/// One dab the stroke lays down.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dab {
    /// Its centre (texels, unwrapped), after jitter.
    pub center: (f32, f32),
    /// Its radius in texels, after pressure and jitter.
    pub radius: f32,
    /// What it adds to the stroke at its centre.
    pub flow: f32,
    /// The most the stroke reaches under it.
    pub opacity: f32,
    /// The previous dab's centre (where smudge drags from); its own for the first.
    pub from: (f32, f32),
}

impl Dab {
    /// A dab of `brush` at `center` at full pressure, without jitter.
    pub fn at(brush: &Brush, center: (f32, f32)) -> Self {
        Self { center, radius: brush.radius, flow: brush.flow.clamp(0.0, 1.0), opacity: brush.opacity, from: center }
    }
}

/// A stroke in progress (see the module docs).
#[derive(Clone, Debug)]
pub struct StrokeEngine {
    /// The brush point: where dabs go (the pointer's lazy follower).
    brush_point: (f32, f32),
    pressure: f32,
    /// Distance travelled since the last dab.
    carried: f32,
    last_dab: (f32, f32),
    rng: u64,
}

impl StrokeEngine {
    /// A stroke starting at `start`, its jitter seeded by `seed`; the first dab goes there.
    pub fn begin(brush: &Brush, start: PointerSample, seed: u64) -> (Self, Vec<Dab>) {
        let mut engine = Self {
            brush_point: start.at,
            pressure: start.pressure.clamp(0.0, 1.0),
            carried: 0.0,
            last_dab: start.at,
            rng: seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1,
        };
        let first = engine.dab(brush, start.at, engine.pressure);
        (engine, vec![first])
    }

    /// Where the brush point is (the string runs from it to the pointer).
    pub fn brush_point(&self) -> (f32, f32) {
        self.brush_point
    }

    /// Moves the pointer to `to`, returning the dabs on the brush point's way.
    pub fn to(&mut self, brush: &Brush, to: PointerSample) -> Vec<Dab> {
        let string = brush.stabilizer.max(0.0) * brush.radius;
        let (dx, dy) = (to.at.0 - self.brush_point.0, to.at.1 - self.brush_point.1);
        let distance = dx.hypot(dy);
        if distance <= string {
            return Vec::new();
        }
        // The string is taut: the brush point moves toward the pointer until it is `string` away.
        let f = (distance - string) / distance;
        let target = (self.brush_point.0 + dx * f, self.brush_point.1 + dy * f);
        self.segment(brush, target, to.pressure)
    }

    /// Ends the stroke at the pointer `to`: the brush point catches up with it.
    pub fn finish(&mut self, brush: &Brush, to: PointerSample) -> Vec<Dab> {
        if brush.stabilizer > 0.0 { self.segment(brush, to.at, to.pressure) } else { Vec::new() }
    }

    /// Restarts at `p` without a line to it (the pointer jumped), with the dab there.
    pub fn jump(&mut self, brush: &Brush, p: PointerSample) -> Vec<Dab> {
        self.brush_point = p.at;
        self.last_dab = p.at;
        self.carried = 0.0;
        self.pressure = p.pressure.clamp(0.0, 1.0);
        vec![self.dab(brush, p.at, self.pressure)]
    }

    /// A straight line from the brush point to `to` (Shift-click), ignoring the stabilizer.
    pub fn line_to(&mut self, brush: &Brush, to: PointerSample) -> Vec<Dab> {
        self.segment(brush, to.at, to.pressure)
    }

    /// Dabs every spacing along the straight segment from the brush point to `to`.
    fn segment(&mut self, brush: &Brush, to: (f32, f32), pressure: f32) -> Vec<Dab> {
        let from = self.brush_point;
        let (dx, dy) = (to.0 - from.0, to.1 - from.1);
        let length = dx.hypot(dy);
        let (p0, p1) = (self.pressure, pressure.clamp(0.0, 1.0));
        let mut dabs = Vec::new();
        if !length.is_finite() {
            return dabs;
        }
        // Spacing follows the radius the pressure gives, where it scales it.
        let spacing_at = |p: f32| brush.spacing_at(brush.radius * if brush.pressure.size { p.max(0.05) } else { 1.0 });
        // `placed`: how far along the segment the last dab is (behind its start: carried over).
        let (mut placed, mut p_last) = (-self.carried, p0);
        while dabs.len() < MAX_DABS_PER_SEGMENT {
            let along = placed + spacing_at(p_last);
            if along > length {
                break;
            }
            let f = (along / length.max(1e-30)).max(0.0);
            let p = p0 + (p1 - p0) * f;
            dabs.push(self.dab(brush, (from.0 + dx * f, from.1 + dy * f), p));
            (placed, p_last) = (along, p);
        }
        self.carried = (length - placed).clamp(0.0, spacing_at(p_last));
        self.brush_point = to;
        self.pressure = p1;
        dabs
    }

    /// The dab at `center` (on the stroke) under pressure `pressure`, jittered.
    fn dab(&mut self, brush: &Brush, center: (f32, f32), pressure: f32) -> Dab {
        let pressure = pressure.clamp(0.0, 1.0);
        let mut radius = brush.radius * if brush.pressure.size { pressure.max(0.05) } else { 1.0 };
        let opacity = brush.opacity.clamp(0.0, 1.0) * if brush.pressure.opacity { pressure } else { 1.0 };
        let mut center = center;
        if brush.jitter_size > 0.0 {
            radius *= 1.0 - brush.jitter_size.clamp(0.0, 1.0) * self.uniform();
        }
        if brush.jitter_position > 0.0 {
            // Uniform over the disc of the jitter's reach.
            let (r, angle) = (self.uniform().sqrt(), self.uniform() * std::f32::consts::TAU);
            let reach = brush.jitter_position * brush.radius * r;
            center = (center.0 + reach * angle.cos(), center.1 + reach * angle.sin());
        }
        let dab =
            Dab { center, radius: radius.max(0.25), flow: brush.flow.clamp(0.0, 1.0), opacity, from: self.last_dab };
        self.last_dab = center;
        dab
    }

    /// A uniform number in [0, 1) (xorshift64*).
    fn uniform(&mut self) -> f32 {
        self.rng ^= self.rng >> 12;
        self.rng ^= self.rng << 25;
        self.rng ^= self.rng >> 27;
        (self.rng.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// The most dabs one pointer move lays (a move across a huge layer with a
/// tiny brush would otherwise lay millions).
const MAX_DABS_PER_SEGMENT: usize = 100_000;

#[cfg(test)]
mod tests;
