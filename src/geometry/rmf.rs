//! Frames along the tube's closed center curve: the seed's Frenet frame, a
//! rotation-minimizing frame (double reflection, Wang et al. 2008, with the
//! closure twist spread evenly so the frame meets itself), and the automatic
//! choice between them.

use std::f64::consts::TAU;
use std::sync::{Arc, Mutex};

use glam::{DQuat, DVec3};

use super::curve::ToroidalSpiral;
use super::frame::{Frame, any_perpendicular, frenet_frame};
use crate::scene::{Tube, TubeFrame};

/// Curve samples per turn of the curve for the rotation-minimizing table.
const SAMPLES_PER_TURN: usize = 2048;
/// Curve samples per turn when deciding whether the Frenet frame degenerates
/// (a flip shows as a half-turn of the normal between two samples).
const DETECT_SAMPLES_PER_TURN: usize = 256;
/// Most samples in a table (p, q up to 64).
const MAX_SAMPLES: usize = 1 << 18;
/// Relative |C′ × C″| below which the Frenet frame counts as undefined.
const FLAT_EPS: f64 = 1e-9;
/// Extra turn of the Frenet normal between neighbouring samples, beyond the
/// tangent's own turn, that counts as a flip.
const FLIP_EXCESS_RAD: f64 = 0.5;

/// How many curves' frames [`CurveFrames::shared`] keeps.
const RECENT_CURVES: usize = 4;

/// What decides a tube's frames: the curve's parameters (as bits) and the frame choice.
type CurveKey = ([u64; 4], TubeFrame);

/// The frames of one tube's curve, ready to evaluate at any parameter.
#[derive(Clone, Debug)]
pub struct CurveFrames {
    curve: ToroidalSpiral,
    /// Rotation-minimizing normals at `t_k = 2πk/K`, closure-corrected; empty: Frenet.
    normals: Vec<DVec3>,
}

/// The angle between two vectors, robust near 0 and π.
pub fn angle_between(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

fn samples(curve: &ToroidalSpiral) -> usize {
    let turns = (curve.p.abs() + curve.q.abs()).max(1.0) as usize;
    (SAMPLES_PER_TURN * turns).min(MAX_SAMPLES)
}

fn parameter(k: usize, count: usize) -> f64 {
    TAU * k as f64 / count as f64
}

/// Unit tangent at `t`; where C′ vanishes (a curve shrunk to a point), the
/// previous tangent or +X.
fn tangent(curve: &ToroidalSpiral, t: f64, previous: DVec3) -> DVec3 {
    curve.first_derivative(t).try_normalize().unwrap_or(previous)
}

/// Whether the Frenet frame is undefined somewhere (vanishing curvature) or
/// flips between neighbouring samples.
pub fn frenet_degenerates(curve: &ToroidalSpiral) -> bool {
    let turns = (curve.p.abs() + curve.q.abs()).max(1.0) as usize;
    let count = (DETECT_SAMPLES_PER_TURN * turns).min(MAX_SAMPLES);
    let mut previous: Option<Frame> = None;
    for k in 0..=count {
        let t = parameter(k, count);
        let (d1, d2) = (curve.first_derivative(t), curve.second_derivative(t));
        if d1.cross(d2).length() <= FLAT_EPS * d1.length_squared() * d1.length().max(d2.length()) {
            return true;
        }
        let frame = frenet_frame(d1, d2);
        if let Some(p) = previous
            && angle_between(p.normal, frame.normal) > angle_between(p.tangent, frame.tangent) + FLIP_EXCESS_RAD
        {
            return true;
        }
        previous = Some(frame);
    }
    false
}

/// One double-reflection step: the reference vector `r` at `x0` with tangent
/// `t0` carried to `x1` with tangent `t1`.
fn double_reflection(x0: DVec3, t0: DVec3, r: DVec3, x1: DVec3, t1: DVec3) -> DVec3 {
    let reflect = |v: DVec3, axis: DVec3| {
        let c = axis.length_squared();
        if c > 1e-30 { v - (2.0 / c) * axis.dot(v) * axis } else { v }
    };
    let v1 = x1 - x0;
    let (r_l, t_l) = (reflect(r, v1), reflect(t0, v1));
    reflect(r_l, t1 - t_l)
}

/// `v` made perpendicular to the unit `t` and unit (a perpendicular of `t` if that fails).
fn perpendicular_part(v: DVec3, t: DVec3) -> DVec3 {
    (v - v.dot(t) * t).try_normalize().unwrap_or_else(|| any_perpendicular(t))
}

/// Rotation-minimizing normals at the K + 1 samples `t_k = 2πk/K` (the last
/// one back at the start), with the closure twist removed: the uncorrected
/// frame comes back around rotated by some angle φ about the tangent; sample
/// k is turned back by φ·k/K, so sample K meets sample 0. Also returns φ.
pub fn rotation_minimizing_normals(curve: &ToroidalSpiral, count: usize) -> (Vec<DVec3>, f64) {
    let mut t_prev = tangent(curve, 0.0, DVec3::X);
    let (d1, d2) = (curve.first_derivative(0.0), curve.second_derivative(0.0));
    let mut r = perpendicular_part(frenet_frame(d1, d2).normal, t_prev);
    let mut x_prev = curve.position(0.0);
    let mut normals = Vec::with_capacity(count + 1);
    normals.push(r);
    for k in 1..=count {
        let t = parameter(k, count);
        let (x, tan) = (curve.position(t), tangent(curve, t, t_prev));
        r = perpendicular_part(double_reflection(x_prev, t_prev, r, x, tan), tan);
        normals.push(r);
        (x_prev, t_prev) = (x, tan);
    }
    let end = normals[count];
    let start_tangent = tangent(curve, 0.0, DVec3::X);
    let twist = start_tangent.dot(end.cross(normals[0])).atan2(end.dot(normals[0]));
    for (k, n) in normals.iter_mut().enumerate() {
        let axis = tangent(curve, parameter(k, count), start_tangent);
        *n = perpendicular_part(DQuat::from_axis_angle(axis, twist * k as f64 / count as f64) * *n, axis);
    }
    (normals, twist)
}

impl CurveFrames {
    /// The frames `tube.frame` asks for (Auto: Frenet unless it degenerates).
    pub fn new(tube: &Tube) -> Self {
        let curve = ToroidalSpiral::of(tube);
        let rmf = match tube.frame {
            TubeFrame::Frenet => false,
            TubeFrame::RotationMinimizing => true,
            TubeFrame::Auto => frenet_degenerates(&curve),
        };
        let mut normals = if rmf { rotation_minimizing_normals(&curve, samples(&curve)).0 } else { Vec::new() };
        normals.truncate(normals.len().saturating_sub(1)); // the last repeats the first
        Self { curve, normals }
    }

    /// [`Self::new`], shared with the last few tubes of the same curve and
    /// frame choice: a tube rebuilt at another resolution or radius (a
    /// slider drag) keeps its curve, and the frame table and the Frenet
    /// check (~0.25 ms for the default tube) are made once.
    pub fn shared(tube: &Tube) -> Arc<Self> {
        static RECENT: Mutex<Vec<(CurveKey, Arc<CurveFrames>)>> = Mutex::new(Vec::new());
        let curve = ToroidalSpiral::of(tube);
        let key = ([curve.p, curve.q, curve.a, curve.b].map(f64::to_bits), tube.frame);
        let mut recent = RECENT.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some(at) = recent.iter().position(|(k, _)| *k == key) {
            let entry = recent.remove(at);
            let frames = Arc::clone(&entry.1);
            recent.push(entry);
            return frames;
        }
        let frames = Arc::new(Self::new(tube));
        if recent.len() >= RECENT_CURVES {
            recent.remove(0);
        }
        recent.push((key, Arc::clone(&frames)));
        frames
    }

    /// True when the rotation-minimizing frame is in use.
    pub fn is_rotation_minimizing(&self) -> bool {
        !self.normals.is_empty()
    }

    /// The center curve.
    pub fn curve(&self) -> &ToroidalSpiral {
        &self.curve
    }

    /// The orthonormal frame at curve parameter `t` ∈ [0, 2π].
    pub fn at(&self, t: f64) -> Frame {
        self.ring(t).0
    }

    /// The frame at `t` and the curve's point there (one evaluation of the
    /// curve's sines and cosines for both).
    pub fn ring(&self, t: f64) -> (Frame, DVec3) {
        let [center, d1, d2] = self.curve.jet(t);
        (self.frame_from(t, d1, d2), center)
    }

    /// `(frame, centre)` at `t = 2π i / count` for i in 0..count (see
    /// [`ToroidalSpiral::jets_around`]): a tube's rings.
    pub fn rings(&self, count: u32) -> impl Iterator<Item = (Frame, DVec3)> + '_ {
        self.curve.jets_around(count).map(|(t, [center, d1, d2])| (self.frame_from(t, d1, d2), center))
    }

    fn frame_from(&self, t: f64, d1: DVec3, d2: DVec3) -> Frame {
        if self.normals.is_empty() {
            return frenet_frame(d1, d2);
        }
        let count = self.normals.len();
        let x = (t / TAU).rem_euclid(1.0) * count as f64;
        let k = (x.floor() as usize).min(count - 1);
        let f = x - k as f64;
        let n = self.normals[k].lerp(self.normals[(k + 1) % count], f);
        let tangent = d1.try_normalize().unwrap_or_else(|| self.normals[k].cross(any_perpendicular(self.normals[k])));
        let normal = perpendicular_part(n, tangent);
        Frame { tangent, normal, binormal: tangent.cross(normal) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_frames_are_made_once_per_curve_and_frame_choice() {
        let tube = Tube { p: 3, q: 7, ..Tube::default() };
        let finer = Tube { segments_along: tube.segments_along * 2, radius: tube.radius * 0.5, ..tube };
        assert!(Arc::ptr_eq(&CurveFrames::shared(&tube), &CurveFrames::shared(&finer)), "same curve, same frames");
        let other_curve = Tube { q: 6, ..tube };
        let other_frame = Tube { frame: TubeFrame::RotationMinimizing, ..tube };
        for other in [other_curve, other_frame] {
            assert!(!Arc::ptr_eq(&CurveFrames::shared(&tube), &CurveFrames::shared(&other)), "{other:?}");
            let (shared, fresh) = (CurveFrames::shared(&other), CurveFrames::new(&other));
            assert_eq!(shared.normals, fresh.normals);
            assert_eq!(shared.at(1.0), fresh.at(1.0));
        }
    }

    #[test]
    fn rotation_minimizing_frame_of_a_circle_is_the_frenet_frame_up_to_sign() {
        let curve = ToroidalSpiral { p: 1.0, q: 0.0, a: 1.0, b: 0.0 };
        let (normals, twist) = rotation_minimizing_normals(&curve, 256);
        assert!(twist.abs() < 1e-9, "a planar circle has no twist: {twist}");
        for (k, n) in normals.iter().enumerate().take(256) {
            let frenet =
                frenet_frame(curve.first_derivative(parameter(k, 256)), curve.second_derivative(parameter(k, 256)));
            assert!(n.dot(frenet.normal).abs() > 1.0 - 1e-9, "sample {k}");
        }
    }

    #[test]
    fn the_twist_is_removed_so_the_frame_closes() {
        for curve in [
            ToroidalSpiral { p: 2.0, q: 5.0, a: 1.0, b: 0.38 },
            ToroidalSpiral { p: 1.0, q: 2.0, a: 1.0, b: 0.2 },
            ToroidalSpiral { p: 3.0, q: 7.0, a: 0.6, b: 0.5 },
        ] {
            let (normals, twist) = rotation_minimizing_normals(&curve, 4096);
            let closure = angle_between(normals[4096], normals[0]);
            assert!(closure < 1e-6, "{curve:?}: closure twist {closure} rad after correcting {twist} rad");
            let worst = normals.windows(2).map(|w| angle_between(w[0], w[1])).fold(0.0, f64::max);
            assert!(worst < 0.05, "{curve:?}: no flip, largest turn {worst} rad");
        }
    }

    #[test]
    fn a_point_curve_still_gets_finite_orthonormal_frames() {
        let tube = Tube { p: 0, q: 0, a: 0.0, b: 0.0, frame: TubeFrame::Auto, ..Tube::default() };
        let frames = CurveFrames::new(&tube);
        for k in 0..16 {
            let f = frames.at(parameter(k, 16));
            assert!(f.tangent.is_finite() && f.normal.is_finite() && f.binormal.is_finite());
            assert!((f.tangent.cross(f.normal) - f.binormal).length() < 1e-12);
        }
    }
}
