//! `phongmix check-hard-cases`: renders every hard case on the GPU into a
//! float target (an 8-bit target would hide NaN) and with the f64 reference,
//! and measures the mesh's frames.

use std::fmt::Write as _;

use glam::Vec3;

use super::hard_cases::{Drawn, HardCase};
use super::image_error;
use crate::geometry::{self, Mesh, angle_between};
use crate::gpu::{GpuError, OffscreenRenderer};
use crate::shading::{ReferenceOptions, render_reference};

/// Largest grid the reference rasterizes (it shades the exact surface, so
/// only silhouettes depend on this).
const REFERENCE_GRID: (u32, u32) = (512, 256);

/// What one hard case measured.
#[derive(Clone, Debug)]
pub struct HardCaseResult {
    /// The case's name.
    pub name: &'static str,
    /// What phongmix does about it.
    pub handling: &'static str,
    /// NaN or infinite channels in the GPU's float image (None: refused).
    pub gpu_non_finite: Option<usize>,
    /// NaN or infinite channels in the reference image.
    pub reference_non_finite: usize,
    /// Mean FLIP of the GPU image against the reference.
    pub flip: Option<f32>,
    /// The case's bound on `flip`.
    pub flip_bound: f32,
    /// Largest |dot| or |length − 1| among the mesh's tangent and normal (0 = orthonormal).
    pub orthonormality_error: f64,
    /// Largest angle between the frames of neighbouring vertices along the grid, degrees.
    pub continuity_deg: f64,
    /// The renderer's refusal, for cases that must be refused.
    pub refusal: Option<String>,
    /// Fraction of pixels that differ from the background: GPU, reference.
    pub coverage: (f32, f32),
    /// Whether every requirement of the case holds.
    pub passed: bool,
    /// The GPU image (8-bit) and the reference, to look at.
    pub images: Option<(image::RgbaImage, image::RgbaImage)>,
}

/// Orthonormality error and continuity (degrees) of a mesh's per-vertex frames.
pub fn frame_metrics(mesh: &Mesh) -> (f64, f64) {
    let mut ortho = 0.0f64;
    for (t, n) in mesh.tangents.iter().zip(&mesh.normals) {
        let (t, n) = (t.as_dvec3(), n.as_dvec3());
        ortho = ortho.max(t.dot(n).abs()).max((t.length() - 1.0).abs()).max((n.length() - 1.0).abs());
    }
    let (n, m) = mesh.resolution;
    let rows = m as usize + 1;
    let mut worst = 0.0f64;
    for i in 0..n as usize {
        for j in 0..rows {
            let (a, b) = (i * rows + j, (i + 1) * rows + j);
            let turn = |v: &[Vec3]| angle_between(v[a].as_dvec3(), v[b].as_dvec3());
            worst = worst.max(turn(&mesh.normals)).max(turn(&mesh.tangents));
        }
    }
    (ortho, worst.to_degrees())
}

/// Fraction of pixels more than 2/255 away from the background colour.
fn coverage(image: &image::RgbaImage) -> f32 {
    let background = crate::scene::BACKGROUND.to_array().map(|c| (c * 255.0).round() as i32);
    let differs = |p: &image::Rgba<u8>| (0..3).any(|c| (i32::from(p.0[c]) - background[c]).abs() > 2);
    image.pixels().filter(|p| differs(p)).count() as f32 / (image.width() * image.height()).max(1) as f32
}

/// Standard deviation of the pixels' luminance (0…1).
fn luminance_spread(image: &image::RgbaImage) -> f32 {
    let luma: Vec<f32> = image
        .pixels()
        .map(|p| (0.2126 * f32::from(p.0[0]) + 0.7152 * f32::from(p.0[1]) + 0.0722 * f32::from(p.0[2])) / 255.0)
        .collect();
    let mean = luma.iter().sum::<f32>() / luma.len().max(1) as f32;
    (luma.iter().map(|l| (l - mean).powi(2)).sum::<f32>() / luma.len().max(1) as f32).sqrt()
}

fn non_finite(values: impl Iterator<Item = f64>) -> usize {
    values.filter(|v| !v.is_finite()).count()
}

/// Runs one case at `size` pixels.
pub fn check(case: &HardCase, offscreen: &mut OffscreenRenderer, size: (u32, u32)) -> HardCaseResult {
    let mut result = HardCaseResult {
        name: case.name,
        handling: case.handling,
        gpu_non_finite: None,
        reference_non_finite: 0,
        flip: None,
        flip_bound: case.flip_bound,
        orthonormality_error: 0.0,
        continuity_deg: 0.0,
        refusal: None,
        coverage: (0.0, 0.0),
        passed: false,
        images: None,
    };
    let gpu = match offscreen.render_rgba32f(&case.scene, case.layers(), size) {
        Ok(image) => image,
        Err(e) => {
            result.passed = case.must_refuse && matches!(e, GpuError::MeshTooLarge { .. });
            result.refusal = Some(e.to_string());
            return result;
        }
    };
    let gpu_non_finite = non_finite(gpu.pixels().flat_map(|p| p.0.map(f64::from)));
    let (n, m) = case.scene.shape.resolution();
    let options =
        ReferenceOptions { supersample: 2, raster_grid: Some((n.min(REFERENCE_GRID.0), m.min(REFERENCE_GRID.1))) };
    let reference = match render_reference(&case.scene, case.layers(), size.0, size.1, options) {
        Ok(reference) => reference,
        Err(e) => {
            result.refusal = Some(e.to_string());
            return result;
        }
    };
    result.reference_non_finite = non_finite(reference.pixels.iter().flat_map(|p| p.to_array()));
    let quantize = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    let gpu8 = image::RgbaImage::from_fn(size.0, size.1, |x, y| image::Rgba(gpu.get_pixel(x, y).0.map(quantize)));
    let reference8 = reference.to_rgba8();
    let flip = image_error(&reference8, &gpu8).flip_mean;
    result.coverage = (coverage(&gpu8), coverage(&reference8));
    let drawn_ok = match case.drawn {
        Drawn::AtLeast(fraction) => result.coverage.0 >= fraction && result.coverage.1 >= fraction,
        Drawn::Varied { at_least, spread } => {
            result.coverage.0 >= at_least && result.coverage.1 >= at_least && luminance_spread(&gpu8) >= spread
        }
        Drawn::Nothing(_) => result.coverage == (0.0, 0.0),
    };
    result.images = Some((gpu8, reference8));
    (result.orthonormality_error, result.continuity_deg) = frame_metrics(&geometry::build(&case.scene.shape));
    result.passed = !case.must_refuse
        && gpu_non_finite == 0
        && result.reference_non_finite == 0
        && flip <= case.flip_bound
        && drawn_ok
        && result.orthonormality_error < 1e-5;
    result.gpu_non_finite = Some(gpu_non_finite);
    result.flip = Some(flip);
    result
}

/// The results as a markdown table.
pub fn table(results: &[HardCaseResult]) -> String {
    let mut out = String::from(
        "| hard case | NaN/inf GPU | NaN/inf ref | FLIP (bound) | drawn GPU / ref | frame ortho. err | max frame turn | result | what phongmix does |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for r in results {
        let verdict = if r.passed { "ok" } else { "FAIL" };
        let row = match (&r.refusal, r.gpu_non_finite, r.flip) {
            (Some(why), _, _) => {
                format!("| {} | refused | – | – | – | – | – | {verdict} | {} ({why}) |", r.name, r.handling)
            }
            (None, Some(nan), Some(flip)) => format!(
                "| {} | {nan} | {} | {flip:.4} ({}) | {:.0} % / {:.0} % | {:.1e} | {:.1}° | {verdict} | {} |",
                r.name,
                r.reference_non_finite,
                r.flip_bound,
                r.coverage.0 * 100.0,
                r.coverage.1 * 100.0,
                r.orthonormality_error,
                r.continuity_deg,
                r.handling
            ),
            _ => format!("| {} | – | – | – | – | – | – | {verdict} | {} |", r.name, r.handling),
        };
        let _ = writeln!(out, "{row}");
    }
    out
}
