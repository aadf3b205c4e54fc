//! Rendering an image to a file: what `phongmix render` and the editor's
//! File → Export image… both do, so the two write the same pixels — the
//! GPU render at `supersample`× the size in each direction, averaged down
//! (a box filter, as an MSAA resolve does) from a float target, so each
//! pixel is rounded to 8 bits once, as the f64 reference's is.

use std::path::Path;

use image::RgbaImage;

use super::{GpuError, OffscreenRenderer};
use crate::mask::BlendLayers;
use crate::scene::Scene;

/// The largest supersampling factor per direction.
pub const MAX_SUPERSAMPLE: u32 = 8;

/// What an exported image is written as, by the file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageKind {
    /// `.png`: 8-bit RGBA.
    Png,
    /// `.jpg`, `.jpeg`: 8-bit RGB.
    Jpeg,
}

impl ImageKind {
    /// The kind `path`'s extension names, if it names one.
    pub fn of(path: &Path) -> Option<Self> {
        let ext = path.extension().map(|e| e.to_string_lossy().to_lowercase());
        match ext.as_deref() {
            Some("png") => Some(Self::Png),
            Some("jpg" | "jpeg") => Some(Self::Jpeg),
            _ => None,
        }
    }

    /// `image` encoded as this kind (JPEG has no alpha: the opaque render's colour channels).
    pub fn encode(self, image: &RgbaImage) -> Result<Vec<u8>, image::ImageError> {
        let mut bytes = Vec::new();
        let mut cursor = std::io::Cursor::new(&mut bytes);
        match self {
            Self::Png => image.write_to(&mut cursor, image::ImageFormat::Png)?,
            Self::Jpeg => image::DynamicImage::ImageRgba8(image.clone())
                .to_rgb8()
                .write_to(&mut cursor, image::ImageFormat::Jpeg)?,
        }
        Ok(bytes)
    }
}

/// Renders `scene` at `size` with `supersample`² samples per pixel (1: one).
pub fn render_image<'a>(
    offscreen: &mut OffscreenRenderer,
    scene: &Scene,
    mask: impl Into<BlendLayers<'a>>,
    size: (u32, u32),
    supersample: u32,
) -> Result<RgbaImage, GpuError> {
    let k = supersample.clamp(1, MAX_SUPERSAMPLE);
    if k == 1 {
        return offscreen.render_rgba8(scene, mask, size);
    }
    let large = (size.0.saturating_mul(k), size.1.saturating_mul(k));
    if scene.quality.msaa > 1 {
        // A float target is not multisampled everywhere: the 8-bit one, averaged.
        let image = offscreen.render_rgba8(scene, mask, large)?;
        let floats = image::DynamicImage::ImageRgba8(image).to_rgba32f();
        return Ok(box_down(&floats, k));
    }
    Ok(box_down(&offscreen.render_rgba32f(scene, mask, large)?, k))
}

/// Each `k` × `k` block of `image` averaged into one pixel, each channel
/// clamped to [0, 1] and rounded to 8 bits (as `ReferenceImage::to_rgba8`).
fn box_down(image: &image::Rgba32FImage, k: u32) -> RgbaImage {
    let (w, h) = (image.width() / k, image.height() / k);
    let count = f64::from(k * k);
    RgbaImage::from_fn(w, h, |x, y| {
        let mut sum = [0f64; 4];
        for dy in 0..k {
            for dx in 0..k {
                let p = image.get_pixel(x * k + dx, y * k + dy).0;
                for (s, v) in sum.iter_mut().zip(p) {
                    *s += f64::from(v);
                }
            }
        }
        image::Rgba(sum.map(|s| ((s / count).clamp(0.0, 1.0) * 255.0).round() as u8))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_box_filter_averages_each_block_and_rounds_once() {
        let image = RgbaImage::from_fn(4, 2, |x, _| {
            if x % 2 == 0 { image::Rgba([0, 0, 0, 255]) } else { image::Rgba([255, 100, 2, 255]) }
        });
        let down = box_down(&image::DynamicImage::ImageRgba8(image).to_rgba32f(), 2);
        assert_eq!(down.dimensions(), (2, 1));
        assert_eq!(down.get_pixel(0, 0).0, [128, 50, 1, 255]);
    }

    #[test]
    fn kinds_follow_the_extension() {
        assert_eq!(ImageKind::of(Path::new("a.PNG")), Some(ImageKind::Png));
        assert_eq!(ImageKind::of(Path::new("a.jpeg")), Some(ImageKind::Jpeg));
        assert_eq!(ImageKind::of(Path::new("a.tif")), None);
    }
}
