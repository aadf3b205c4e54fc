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
        let (sp, cp) = (self.p * t).sin_cos();
        let (sq, cq) = (self.q * t).sin_cos();
        let r = self.a + self.b * cq;
        DVec3::new(r * cp, r * sp, self.b * sq)
    }

    /// `C′(t)`.
    pub fn first_derivative(&self, t: f64) -> DVec3 {
        let (p, q, b) = (self.p, self.q, self.b);
        let (sp, cp) = (p * t).sin_cos();
        let (sq, cq) = (q * t).sin_cos();
        let r = self.a + b * cq;
        let dr = -b * q * sq;
        DVec3::new(dr * cp - r * p * sp, dr * sp + r * p * cp, b * q * cq)
    }

    /// `C″(t)`.
    pub fn second_derivative(&self, t: f64) -> DVec3 {
        let (p, q, b) = (self.p, self.q, self.b);
        let (sp, cp) = (p * t).sin_cos();
        let (sq, cq) = (q * t).sin_cos();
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

#[cfg(test)]
mod tests {
    use super::*;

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
