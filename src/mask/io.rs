//! Reading and writing masks as images. β is the red channel (grey images:
//! their grey value); 8- and 16-bit PNG and JPEG are read.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use std::io::Read;

use image::{DynamicImage, ImageDecoder, ImageFormat, ImageReader, Limits};
use thiserror::Error;

use super::BlendMask;
use super::decode::{self, ChannelRead, DecodeFailure};
use crate::budget::{self, BudgetError};
use crate::fsio::{self, FileError, shown};

/// Largest mask width or height accepted, in texels.
pub const MAX_MASK_SIDE: u32 = 8192;

/// Bytes of a mask file read to learn its declared size before the rest.
const HEADER_BYTES: u64 = 256 << 10;
/// Most bytes per texel any accepted file needs (16-bit RGBA, uncompressed),
/// plus room for metadata: a file larger than its declared size can explain is refused.
const MAX_FILE_BYTES_PER_TEXEL: u64 = 9;

/// Why a mask file could not be read or written.
#[derive(Debug, Error)]
pub enum MaskError {
    /// The file could not be read or written (missing, not a regular file, too large).
    #[error("mask: {0}")]
    File(FileError),
    /// The file is not a decodable image.
    #[error("{what} `{}`: not a valid image: {source}", shown(path))]
    Decode {
        /// What the image is for ("mask", "paint layer").
        what: &'static str,
        /// The file.
        path: PathBuf,
        /// The decoder's error.
        source: image::ImageError,
    },
    /// The image is larger than [`MAX_MASK_SIDE`] or empty.
    #[error(
        "{what} `{}`: {width}×{height} is outside the supported size (1 to {MAX_MASK_SIDE} texels per side)",
        shown(path)
    )]
    Size {
        /// What the image is for ("mask", "paint layer").
        what: &'static str,
        /// The file.
        path: PathBuf,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
    },
    /// The image has no colour channels where its role needs three.
    #[error("{what} `{}`: a grey image; a normal map needs red, green and blue channels", shown(path))]
    NotColour {
        /// What the image is for ("normal map").
        what: &'static str,
        /// The file.
        path: PathBuf,
    },
    /// Decoding would need more memory than the budget allows.
    #[error("{what} `{}`: {error}", shown(path))]
    Budget {
        /// What the image is for ("mask", "paint layer").
        what: &'static str,
        /// The file.
        path: PathBuf,
        /// The budget's refusal.
        error: BudgetError,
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

    /// Reads a mask from an image file, β from `channel`, through the guarded
    /// path: a regular file only; its declared size (read from the header
    /// first) must be within [`MAX_MASK_SIDE`], the file no larger than that
    /// size can explain, and the decoded image within the memory budget.
    pub fn load_channel(path: &Path, channel: ImportChannel) -> Result<Self, MaskError> {
        let image = read_image(path, ImageRole::Mask)?;
        Self::from_channel(&image, channel).map_err(|error| MaskError::Budget {
            what: "mask",
            path: path.to_owned(),
            error,
        })
    }

    /// Decodes a mask from image bytes in memory (β = red), with the same
    /// size and memory checks as a file; `label` names it in messages.
    pub fn decode_png(label: &Path, bytes: &[u8]) -> Result<Self, MaskError> {
        let image = decode_image(label, bytes, ImageRole::Mask)?;
        Self::from_image(&image).map_err(|error| MaskError::Budget { what: "mask", path: label.to_owned(), error })
    }

    /// β from the luminance of a decoded image, at the image's own bit depth.
    pub fn from_image_luminance(image: &DynamicImage) -> Result<Self, BudgetError> {
        Self::from_channel(image, ImportChannel::Luminance)
    }

    /// β from the red channel of any decoded image (grey images: their grey value),
    /// as `k / 255` for 8-bit and `k / 65535` for 16-bit channels.
    pub fn from_image(image: &DynamicImage) -> Result<Self, BudgetError> {
        Self::from_channel(image, ImportChannel::Red)
    }

    /// β from `channel` at the image's own bit depth (exact `k / 255`,
    /// `k / 65535`), read straight from the decoded buffer into an array
    /// reserved fallibly (see [`decode::plane`]).
    fn from_channel(image: &DynamicImage, channel: ImportChannel) -> Result<Self, BudgetError> {
        let read = match channel {
            ImportChannel::Red => ChannelRead::First,
            ImportChannel::Luminance => ChannelRead::Luminance,
        };
        Ok(Self::from_values(image.width(), image.height(), decode::plane(image, read)?))
    }

    /// Encodes the mask as a grey PNG: 8-bit when every value is a multiple of
    /// 1/255, else 16-bit. Values are clamped to [0, 1].
    pub fn to_png(&self) -> Vec<u8> {
        unit_png(self.width, self.height, 1, &self.values)
    }

    /// Saves the mask as PNG, atomically: an existing file is replaced only once
    /// the new one is completely on disk.
    pub fn save(&self, path: &Path) -> Result<(), MaskError> {
        fsio::Writer::default().write(path, &self.to_png()).map(drop).map_err(MaskError::File)
    }
}

/// Reads an image file through the guarded path: a regular file only; its
/// declared size (read from the header first) must be within
/// [`MAX_MASK_SIDE`], the file no larger than that size can explain, and the
/// decoded image within the memory budget. Masks and paint layers both read
/// through here.
pub(super) fn read_image(path: &Path, role: ImageRole) -> Result<DynamicImage, MaskError> {
    let (mut file, file_size) = fsio::open_regular(path).map_err(MaskError::File)?;
    let mut bytes = fsio::read_capped((&mut file).take(HEADER_BYTES), path, "mask header", HEADER_BYTES)
        .map_err(MaskError::File)?;
    let (width, height) = declared_size(path, &bytes, role)?;
    let cap = budget::product(&[u64::from(width), u64::from(height), MAX_FILE_BYTES_PER_TEXEL]) + HEADER_BYTES;
    let what = format!("{} image of {width}×{height}", role.label());
    if file_size > cap {
        let e = FileError::TooLarge { path: path.to_owned(), size: file_size, limit: cap, what };
        return Err(MaskError::File(e));
    }
    bytes.extend(fsio::read_capped(file, path, &what, cap - bytes.len() as u64).map_err(MaskError::File)?);
    decode(path, &bytes, (width, height), role)
}

/// Decodes image bytes in memory with the checks of [`read_image`].
pub(super) fn decode_image(label: &Path, bytes: &[u8], role: ImageRole) -> Result<DynamicImage, MaskError> {
    let (width, height) = declared_size(label, bytes, role)?;
    decode(label, bytes, (width, height), role)
}

/// What an image is read as: its name in messages, and the bytes per
/// texel its conversion after decoding needs (asked with the decode).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ImageRole {
    /// A blend mask: β, one f32 per texel.
    Mask,
    /// A paint layer: value and coverage as f32 (8 bytes), which become
    /// the layer's planes in place (`PaintLayer::from_image`).
    PaintLayer,
    /// A normal map: red, green and blue as f32 planes (12 bytes).
    NormalMap,
}

impl ImageRole {
    fn label(self) -> &'static str {
        match self {
            ImageRole::Mask => "mask",
            ImageRole::PaintLayer => "paint layer",
            ImageRole::NormalMap => "normal map",
        }
    }

    fn converted_bytes_per_texel(self) -> u64 {
        match self {
            ImageRole::Mask => 4,
            ImageRole::PaintLayer => 8,
            ImageRole::NormalMap => 12,
        }
    }
}

/// Interleaved channel values (`channels` per texel: 1 grey, 3 RGB) as a
/// PNG: 8-bit when every value is a multiple of 1/255, else 16-bit;
/// values clamped to [0, 1]. Masks and normal maps are written through here.
pub(super) fn unit_png(width: u32, height: u32, channels: usize, values: &[f32]) -> Vec<u8> {
    let clamped = values.iter().map(|v| v.clamp(0.0, 1.0));
    let eight_bit = clamped.clone().all(|v| ((v * 255.0).round() / 255.0 - v).abs() < 1e-6);
    let image = match (eight_bit, channels) {
        (true, 3) => image::RgbImage::from_raw(width, height, clamped.map(|v| (v * 255.0).round() as u8).collect())
            .map(DynamicImage::ImageRgb8),
        (true, _) => image::GrayImage::from_raw(width, height, clamped.map(|v| (v * 255.0).round() as u8).collect())
            .map(DynamicImage::ImageLuma8),
        (false, 3) => {
            image::ImageBuffer::from_raw(width, height, clamped.map(|v| (v * 65535.0).round() as u16).collect())
                .map(DynamicImage::ImageRgb16)
        }
        (false, _) => {
            image::ImageBuffer::from_raw(width, height, clamped.map(|v| (v * 65535.0).round() as u16).collect())
                .map(DynamicImage::ImageLuma16)
        }
    };
    image.map(|i| png_bytes(&i)).unwrap_or_default()
}

/// Encodes an in-memory image as PNG (cannot fail for a buffer of matching size).
pub(super) fn png_bytes(image: &DynamicImage) -> Vec<u8> {
    let mut out = Vec::new();
    let _ = image.write_to(&mut Cursor::new(&mut out), ImageFormat::Png);
    out
}

/// Decodes `bytes` (declared `width`×`height`) within the image crate's
/// limits, after asking the memory budget for the decoded image and β.
/// The width and height an image's header declares, within [`MAX_MASK_SIDE`].
fn declared_size(path: &Path, header: &[u8], role: ImageRole) -> Result<(u32, u32), MaskError> {
    let what = role.label();
    let decode_err = |source| MaskError::Decode { what, path: path.to_owned(), source };
    let (width, height) = ImageReader::new(Cursor::new(header))
        .with_guessed_format()
        .map_err(|e| decode_err(e.into()))?
        .into_dimensions()
        .map_err(decode_err)?;
    if !(1..=MAX_MASK_SIDE).contains(&width) || !(1..=MAX_MASK_SIDE).contains(&height) {
        return Err(MaskError::Size { what, path: path.to_owned(), width, height });
    }
    Ok((width, height))
}

fn decode(path: &Path, bytes: &[u8], (width, height): (u32, u32), role: ImageRole) -> Result<DynamicImage, MaskError> {
    let what = role.label();
    let decode_err = |source| MaskError::Decode { what, path: path.to_owned(), source };
    let mut decoder = ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| decode_err(e.into()))?
        .into_decoder()
        .map_err(decode_err)?;
    let texels = u64::from(width) * u64::from(height);
    // The decoded image and everything the conversion after it makes.
    let needed = decoder.total_bytes().saturating_add(texels.saturating_mul(role.converted_bytes_per_texel()));
    budget::check(|| format!("decoding this {width}×{height} image"), needed).map_err(|error| MaskError::Budget {
        what,
        path: path.to_owned(),
        error,
    })?;
    let mut limits = Limits::default();
    limits.max_image_width = Some(MAX_MASK_SIDE);
    limits.max_image_height = Some(MAX_MASK_SIDE);
    limits.max_alloc = Some(budget::limit());
    decoder.set_limits(limits).map_err(decode_err)?;
    decode::decode_reserved(decoder).map_err(|failure| match failure {
        DecodeFailure::Memory(error) => MaskError::Budget { what, path: path.to_owned(), error },
        DecodeFailure::Image(source) => decode_err(source),
    })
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
        let back = BlendMask::from_image(&image).unwrap();
        for (a, b) in back.values().iter().zip(mask.values()) {
            assert!((a - b).abs() < 1.0 / 65535.0);
        }
    }

    #[test]
    fn rgb_imports_as_red_or_luminance() {
        let rgb = DynamicImage::ImageRgb8(image::RgbImage::from_pixel(2, 2, image::Rgb([255, 0, 0])));
        assert_eq!(BlendMask::from_image(&rgb).unwrap().texel(0, 0), 1.0);
        let luma = BlendMask::from_image_luminance(&rgb).unwrap().texel(0, 0);
        assert!((luma - 0.2126).abs() < 0.01, "{luma}");
        let grey16 = DynamicImage::ImageLuma16(image::ImageBuffer::from_pixel(1, 1, image::Luma([32768u16])));
        assert_eq!(BlendMask::from_image_luminance(&grey16).unwrap().texel(0, 0), 32768.0 / 65535.0);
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
