//! Moving frames along a curve, and a robust perpendicular for degenerate cases.

use glam::DVec3;

/// An orthonormal frame: tangent, normal, binormal (the seed's T, N, B).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Unit tangent T.
    pub tangent: DVec3,
    /// Unit principal normal N.
    pub normal: DVec3,
    /// Unit binormal B = T × N.
    pub binormal: DVec3,
}

/// Relative size of |C′ × C″| below which the curvature counts as zero.
const CURVATURE_EPS: f64 = 1e-12;

/// The Frenet frame from the curve's first and second derivatives, as the seed builds it:
/// `T = C′/|C′|`, `B = C′ × C″/|C′ × C″|`, `N = B × T`.
///
/// Where the curvature vanishes the Frenet normal is undefined; the frame then
/// takes a fixed perpendicular of T so it stays orthonormal and finite.
pub fn frenet_frame(d1: DVec3, d2: DVec3) -> Frame {
    let tangent = d1.try_normalize().unwrap_or(DVec3::X);
    let b = d1.cross(d2);
    let scale = d1.length_squared() * d2.length().max(d1.length());
    let binormal = if b.length() > CURVATURE_EPS * scale.max(f64::MIN_POSITIVE) {
        b.normalize()
    } else {
        tangent.cross(any_perpendicular(tangent))
    };
    Frame { tangent, normal: binormal.cross(tangent), binormal }
}

/// A unit vector perpendicular to the unit vector `n`, continuous except
/// across `n.z = 0`'s sign change (Duff et al. 2017, "Building an Orthonormal
/// Basis, Revisited"): exact for every `n`, no branch on small values.
pub fn any_perpendicular(n: DVec3) -> DVec3 {
    let sign = if n.z >= 0.0 { 1.0 } else { -1.0 };
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_orthonormal(f: &Frame) {
        for v in [f.tangent, f.normal, f.binormal] {
            assert!((v.length() - 1.0).abs() < 1e-12);
        }
        assert!(f.tangent.dot(f.normal).abs() < 1e-12);
        assert!(f.tangent.dot(f.binormal).abs() < 1e-12);
        assert!(f.normal.dot(f.binormal).abs() < 1e-12);
    }

    #[test]
    fn circle_frame_points_inward() {
        let f = frenet_frame(DVec3::Y, -DVec3::X);
        assert_orthonormal(&f);
        assert!((f.normal + DVec3::X).length() < 1e-12);
    }

    #[test]
    fn straight_line_gets_a_finite_frame() {
        let f = frenet_frame(DVec3::new(0.0, 0.0, 2.0), DVec3::ZERO);
        assert_orthonormal(&f);
        let f = frenet_frame(DVec3::ZERO, DVec3::ZERO);
        assert_orthonormal(&f);
    }

    #[test]
    fn perpendicular_is_unit_and_orthogonal() {
        for n in [DVec3::Z, -DVec3::Z, DVec3::X, DVec3::new(1.0, -2.0, 0.5).normalize()] {
            let p = any_perpendicular(n);
            assert!((p.length() - 1.0).abs() < 1e-12 && p.dot(n).abs() < 1e-12, "{n}");
        }
    }
}
