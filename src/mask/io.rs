//! Reading and writing masks as images. β is the red channel (grey images:
//! their grey value); 8- and 16-bit PNG and JPEG are read.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use image::{DynamicImage, ImageFormat, ImageReader, Limits};
use thiserror::Error;

use super::BlendMask;
use crate::atomic_file;

/// Largest mask width or height accepted, in texels.
pub const MAX_MASK_SIDE: u32 = 8192;

/// Why a mask file could not be read or written.
#[derive(Debug, Error)]
pub enum MaskError {
    /// The file could not be opened or read.
    #[error("mask `{path}`: cannot read: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not a decodable image.
    #[error("mask `{path}`: not a valid image: {source}")]
    Decode {
        /// The file.
        path: PathBuf,
        /// The decoder's error.
        source: image::ImageError,
    },
    /// The image is larger than [`MAX_MASK_SIDE`] or empty.
    #[error("mask `{path}`: {width}×{height} is outside the supported size (1 to {MAX_MASK_SIDE} texels per side)")]
    Size {
        /// The file.
        path: PathBuf,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
    },
    /// The file could not be written.
    #[error("mask `{path}`: cannot save: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The I/O or encoder error.
        source: std::io::Error,
    },
}

/// Which channel of an imported image becomes β.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ImportChannel {
    /// The red channel (the seed's convention; a grey image's grey).
    #[default]
    Red,
    /// Luminance (Rec. 709 weights of the stored values, no gamma decoding).
    Luminance,
}

impl BlendMask {
    /// Reads a mask from an image file; β = the red (or grey) channel in [0, 1].
    pub fn load(path: &Path) -> Result<Self, MaskError> {
        Self::load_channel(path, ImportChannel::Red)
    }

    /// Reads a mask from an image file, β from `channel`.
    pub fn load_channel(path: &Path, channel: ImportChannel) -> Result<Self, MaskError> {
        let read_err = |source| MaskError::Read { path: path.to_owned(), source };
        let decode_err = |source| MaskError::Decode { path: path.to_owned(), source };
        let bytes = std::fs::read(path).map_err(read_err)?;
        let reader = ImageReader::new(Cursor::new(&bytes)).with_guessed_format().map_err(read_err)?;
        let (width, height) = reader.into_dimensions().map_err(decode_err)?;
        if !(1..=MAX_MASK_SIDE).contains(&width) || !(1..=MAX_MASK_SIDE).contains(&height) {
            return Err(MaskError::Size { path: path.to_owned(), width, height });
        }
        let mut reader = ImageReader::new(Cursor::new(&bytes)).with_guessed_format().map_err(read_err)?;
        let mut limits = Limits::default();
        limits.max_image_width = Some(MAX_MASK_SIDE);
        limits.max_image_height = Some(MAX_MASK_SIDE);
        reader.limits(limits);
        let image = reader.decode().map_err(decode_err)?;
        Ok(Self::from_channel(&image, channel))
    }

    /// β from the luminance of a decoded image, at the image's own bit depth.
    pub fn from_image_luminance(image: &DynamicImage) -> Self {
        Self::from_channel(image, ImportChannel::Luminance)
    }

    /// β from the red channel of any decoded image (grey images: their grey value),
    /// as `k / 255` for 8-bit and `k / 65535` for 16-bit channels.
    pub fn from_image(image: &DynamicImage) -> Self {
        Self::from_channel(image, ImportChannel::Red)
    }

    /// β from `channel` at the image's own bit depth (exact `k / 255`, `k / 65535`).
    fn from_channel(image: &DynamicImage, channel: ImportChannel) -> Self {
        let color = image.color();
        let luma = channel == ImportChannel::Luminance;
        let values = match color.bytes_per_pixel() / color.channel_count() {
            1 if luma => image.to_luma8().pixels().map(|p| f32::from(p.0[0]) / 255.0).collect(),
            1 => image.to_rgba8().pixels().map(|p| f32::from(p.0[0]) / 255.0).collect(),
            2 if luma => image.to_luma16().pixels().map(|p| f32::from(p.0[0]) / 65535.0).collect(),
            2 => image.to_rgba16().pixels().map(|p| f32::from(p.0[0]) / 65535.0).collect(),
            _ if luma => image.to_luma32f().pixels().map(|p| p.0[0]).collect(),
            _ => image.to_rgba32f().pixels().map(|p| p.0[0]).collect(),
        };
        Self::from_values(image.width(), image.height(), values)
    }

    /// Encodes the mask as a grey PNG: 8-bit when every value is a multiple of
    /// 1/255, else 16-bit. Values are clamped to [0, 1].
    pub fn to_png(&self) -> Vec<u8> {
        let clamped = self.values.iter().map(|v| v.clamp(0.0, 1.0));
        let eight_bit = clamped.clone().all(|v| ((v * 255.0).round() / 255.0 - v).abs() < 1e-6);
        let image = if eight_bit {
            let data = clamped.map(|v| (v * 255.0).round() as u8).collect();
            image::GrayImage::from_raw(self.width, self.height, data).map(DynamicImage::ImageLuma8)
        } else {
            let data = clamped.map(|v| (v * 65535.0).round() as u16).collect();
            image::ImageBuffer::from_raw(self.width, self.height, data).map(DynamicImage::ImageLuma16)
        };
        let mut out = Vec::new();
        if let Some(image) = image {
            // Encoding an in-memory image of matching size cannot fail.
            let _ = image.write_to(&mut Cursor::new(&mut out), ImageFormat::Png);
        }
        out
    }

    /// Saves the mask as PNG, atomically: an existing file is replaced only once
    /// the new one is completely on disk.
    pub fn save(&self, path: &Path) -> Result<(), MaskError> {
        atomic_file::write(path, &self.to_png()).map_err(|source| MaskError::Write { path: path.to_owned(), source })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eight_bit_round_trip_is_exact() {
        let dir = std::env::temp_dir().join(format!("phongmix-mask-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("m.png");
        let mask =
            BlendMask::from_values(3, 2, [0u8, 255, 128, 51, 255, 0].iter().map(|k| f32::from(*k) / 255.0).collect());
        mask.save(&path).unwrap();
        assert_eq!(BlendMask::load(&path).unwrap(), mask);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn sixteen_bit_keeps_fine_values() {
        let mask = BlendMask::from_values(2, 1, vec![0.1234, 0.9876]);
        let image = image::load_from_memory(&mask.to_png()).unwrap();
        assert!(matches!(image, DynamicImage::ImageLuma16(_)));
        let back = BlendMask::from_image(&image);
        for (a, b) in back.values().iter().zip(mask.values()) {
            assert!((a - b).abs() < 1.0 / 65535.0);
        }
    }

    #[test]
    fn rgb_imports_as_red_or_luminance() {
        let rgb = DynamicImage::ImageRgb8(image::RgbImage::from_pixel(2, 2, image::Rgb([255, 0, 0])));
        assert_eq!(BlendMask::from_image(&rgb).texel(0, 0), 1.0);
        let luma = BlendMask::from_image_luminance(&rgb).texel(0, 0);
        assert!((luma - 0.2126).abs() < 0.01, "{luma}");
        let grey16 = DynamicImage::ImageLuma16(image::ImageBuffer::from_pixel(1, 1, image::Luma([32768u16])));
        assert_eq!(BlendMask::from_image_luminance(&grey16).texel(0, 0), 32768.0 / 65535.0);
    }

    #[test]
    fn missing_and_corrupt_files_name_the_path() {
        let err = BlendMask::load(Path::new("/nonexistent/mask.png")).unwrap_err();
        assert!(err.to_string().contains("/nonexistent/mask.png"), "{err}");
        let dir = std::env::temp_dir().join(format!("phongmix-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bad.png");
        std::fs::write(&path, b"\x89PNG\r\n\x1a\nnot really").unwrap();
        let err = BlendMask::load(&path).unwrap_err();
        assert!(matches!(err, MaskError::Decode { .. }), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
