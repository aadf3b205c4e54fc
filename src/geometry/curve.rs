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
