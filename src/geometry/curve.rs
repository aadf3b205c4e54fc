//! The toroidal spiral center curve and its analytic derivatives.

use std::f64::consts::TAU;

use glam::DVec3;

use crate::scene::Tube;

/// `C(t) = ((a + b cos qt) cos pt, (a + b cos qt) sin pt, b sin qt)`, t ∈ [0, 2π).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToroidalSpiral {
    /// Turns around the Z axis.
    pub p: f64,
    /// Windings around the torus core.
    pub q: f64,
    /// Core radius.
    pub a: f64,
    /// Spiral radius around the core.
    pub b: f64,
}

impl ToroidalSpiral {
    /// The center curve of a tube.
    pub fn of(tube: &Tube) -> Self {
        Self { p: f64::from(tube.p), q: f64::from(tube.q), a: f64::from(tube.a), b: f64::from(tube.b) }
    }

    /// Curve parameter t ∈ [0, 2π) of the texcoord s ∈ [0, 1].
    pub fn parameter(s: f64) -> f64 {
        TAU * s
    }

    /// `C(t)`.
    pub fn position(&self, t: f64) -> DVec3 {
        self.position_at(Angles::of(self, t))
    }

    /// `C′(t)`.
    pub fn first_derivative(&self, t: f64) -> DVec3 {
        self.first_derivative_at(Angles::of(self, t))
    }

    /// `C″(t)`.
    pub fn second_derivative(&self, t: f64) -> DVec3 {
        self.second_derivative_at(Angles::of(self, t))
    }

    /// `[C(t), C′(t), C″(t)]` from one evaluation of the sines and cosines
    /// (what a tube's ring needs: its centre and its frame).
    pub fn jet(&self, t: f64) -> [DVec3; 3] {
        let angles = Angles::of(self, t);
        [self.position_at(angles), self.first_derivative_at(angles), self.second_derivative_at(angles)]
    }

    /// `(t, jet(t))` at `t = 2π i / count` for i in 0..count, the sines and
    /// cosines stepped by a rotation from one sample to the next and taken
    /// afresh every 32 samples (so rounding cannot build up: within
    /// 1e-13 of [`Self::jet`], relative): a tube's rings, without two
    /// sin/cos evaluations each.
    pub fn jets_around(&self, count: u32) -> impl Iterator<Item = (f64, [DVec3; 3])> + '_ {
        let step = |k: f64| (k * TAU / f64::from(count.max(1))).sin_cos();
        let ((sdp, cdp), (sdq, cdq)) = (step(self.p), step(self.q));
        let mut angles = Angles::of(self, 0.0);
        (0..count).map(move |i| {
            let t = TAU * f64::from(i) / f64::from(count);
            if i % RESYNC_STEPS == 0 {
                angles = Angles::of(self, t);
            } else {
                let Angles { sp, cp, sq, cq } = angles;
                angles = Angles {
                    sp: sp * cdp + cp * sdp,
                    cp: cp * cdp - sp * sdp,
                    sq: sq * cdq + cq * sdq,
                    cq: cq * cdq - sq * sdq,
                };
            }
            (t, [self.position_at(angles), self.first_derivative_at(angles), self.second_derivative_at(angles)])
        })
    }

    fn position_at(&self, Angles { sp, cp, sq, cq }: Angles) -> DVec3 {
        let r = self.a + self.b * cq;
        DVec3::new(r * cp, r * sp, self.b * sq)
    }

    fn first_derivative_at(&self, Angles { sp, cp, sq, cq }: Angles) -> DVec3 {
        let (p, q, b) = (self.p, self.q, self.b);
        let r = self.a + b * cq;
        let dr = -b * q * sq;
        DVec3::new(dr * cp - r * p * sp, dr * sp + r * p * cp, b * q * cq)
    }

    fn second_derivative_at(&self, Angles { sp, cp, sq, cq }: Angles) -> DVec3 {
        let (p, q, b) = (self.p, self.q, self.b);
        let r = self.a + b * cq;
        let dr = -b * q * sq;
        let ddr = -b * q * q * cq;
        DVec3::new(
            ddr * cp - 2.0 * dr * p * sp - r * p * p * cp,
            ddr * sp + 2.0 * dr * p * cp - r * p * p * sp,
            -b * q * q * sq,
        )
    }
}

/// Samples between fresh sin/cos evaluations in [`ToroidalSpiral::jets_around`].
const RESYNC_STEPS: u32 = 32;

/// sin and cos of `p t` and `q t`.
#[derive(Clone, Copy)]
struct Angles {
    sp: f64,
    cp: f64,
    sq: f64,
    cq: f64,
}

impl Angles {
    fn of(curve: &ToroidalSpiral, t: f64) -> Self {
        let (sp, cp) = (curve.p * t).sin_cos();
        let (sq, cq) = (curve.q * t).sin_cos();
        Self { sp, cp, sq, cq }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stepped_jets_stay_within_rounding_of_the_direct_ones() {
        let c = ToroidalSpiral { p: 7.0, q: 13.0, a: 1.0, b: 0.45 };
        let mut count = 0;
        for (k, (t, jet)) in c.jets_around(1000).enumerate() {
            assert_eq!(t, TAU * k as f64 / 1000.0);
            for (stepped, direct) in jet.iter().zip(c.jet(t)) {
                let error = (*stepped - direct).length() / direct.length().max(1.0);
                assert!(error < 1e-13, "sample {k}: {stepped} vs {direct} ({error:e} relative)");
            }
            count += 1;
        }
        assert_eq!(count, 1000);
        assert_eq!(c.jets_around(1000).next().map(|(_, jet)| jet), Some(c.jet(0.0)), "the first is exact");
    }

    #[test]
    fn the_jet_is_the_position_and_derivatives_bit_for_bit() {
        let c = spiral();
        for k in 0..20 {
            let t = f64::from(k) * 0.37;
            assert_eq!(c.jet(t), [c.position(t), c.first_derivative(t), c.second_derivative(t)]);
        }
    }

    fn spiral() -> ToroidalSpiral {
        ToroidalSpiral { p: 2.0, q: 5.0, a: 1.0, b: 0.4 }
    }

    #[test]
    fn derivatives_match_central_differences() {
        let c = spiral();
        let h = 1e-5;
        for k in 0..50 {
            let t = f64::from(k) * 0.13;
            let d1 = (c.position(t + h) - c.position(t - h)) / (2.0 * h);
            let d2 = (c.first_derivative(t + h) - c.first_derivative(t - h)) / (2.0 * h);
            assert!((d1 - c.first_derivative(t)).length() < 1e-6, "C′ at t={t}");
            assert!((d2 - c.second_derivative(t)).length() < 1e-5, "C″ at t={t}");
        }
    }

    #[test]
    fn curve_closes() {
        let c = spiral();
        assert!((c.position(0.0) - c.position(TAU)).length() < 1e-12);
    }
}
