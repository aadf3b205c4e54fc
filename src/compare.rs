//! How far an image is from a reference: NVIDIA FLIP (perceptual, per
//! pixel and its mean) and RMSE. Pure, so the accuracy ladder, the export's
//! fit and the tests all measure with the same function.

use image::RgbaImage;

/// Error of one image against a reference of the same size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageError {
    /// Mean FLIP error in [0, 1] (nv-flip, default viewing conditions).
    pub flip_mean: f32,
    /// Root-mean-square error over the RGB channels, in 8-bit units / 255.
    pub rmse: f64,
}

fn rgb_bytes(image: &RgbaImage) -> Vec<u8> {
    image.pixels().flat_map(|p| [p.0[0], p.0[1], p.0[2]]).collect()
}

/// The FLIP error map of `test` against `reference` (one value per pixel).
///
/// # Panics
/// If the sizes differ.
pub fn flip_map(reference: &RgbaImage, test: &RgbaImage) -> nv_flip::FlipImageFloat {
    assert_eq!(reference.dimensions(), test.dimensions(), "images must have the same size");
    let (w, h) = reference.dimensions();
    let r = nv_flip::FlipImageRgb8::with_data(w, h, &rgb_bytes(reference));
    let t = nv_flip::FlipImageRgb8::with_data(w, h, &rgb_bytes(test));
    nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE)
}

/// FLIP mean and RMSE of `test` against `reference`.
pub fn image_error(reference: &RgbaImage, test: &RgbaImage) -> ImageError {
    let map = flip_map(reference, test);
    let flip_mean = nv_flip::FlipPool::from_image(&map).mean();
    let (a, b) = (rgb_bytes(reference), rgb_bytes(test));
    let sum: f64 = a.iter().zip(&b).map(|(x, y)| (f64::from(*x) - f64::from(*y)).powi(2)).sum();
    let rmse = (sum / a.len() as f64).sqrt() / 255.0;
    ImageError { flip_mean, rmse }
}
