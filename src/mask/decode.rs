//! Decoding an image into arrays phongmix reserves itself, and reading its
//! channels into planes the same way: every array is asked of the memory
//! budget and reserved fallibly ([`budget::try_vec`]), so neither the
//! decoder nor a conversion allocates what the machine cannot give (an
//! allocation failure aborts a process; a refusal here is a message).

use image::{DynamicImage, ImageBuffer, ImageDecoder, Pixel};

use crate::budget::{self, BudgetError};

/// Why a decode stopped: the memory it needed, or the file itself.
pub(super) enum DecodeFailure {
    /// An array was refused (by the budget or the allocator).
    Memory(BudgetError),
    /// The decoder's error.
    Image(image::ImageError),
}

impl From<BudgetError> for DecodeFailure {
    fn from(e: BudgetError) -> Self {
        Self::Memory(e)
    }
}

impl From<image::ImageError> for DecodeFailure {
    fn from(e: image::ImageError) -> Self {
        Self::Image(e)
    }
}

/// The decoded image, its pixels in one array reserved before the decoder
/// writes them. A colour type phongmix does not list (none of PNG's or
/// JPEG's) decodes through the image crate under its allocation limit.
pub(super) fn decode_reserved(decoder: impl ImageDecoder) -> Result<DynamicImage, DecodeFailure> {
    use DynamicImage as D;
    use image::ColorType as C;
    Ok(match decoder.color_type() {
        C::L8 => D::ImageLuma8(reserved(decoder)?),
        C::La8 => D::ImageLumaA8(reserved(decoder)?),
        C::Rgb8 => D::ImageRgb8(reserved(decoder)?),
        C::Rgba8 => D::ImageRgba8(reserved(decoder)?),
        C::L16 => D::ImageLuma16(reserved(decoder)?),
        C::La16 => D::ImageLumaA16(reserved(decoder)?),
        C::Rgb16 => D::ImageRgb16(reserved(decoder)?),
        C::Rgba16 => D::ImageRgba16(reserved(decoder)?),
        C::Rgb32F => D::ImageRgb32F(reserved(decoder)?),
        C::Rgba32F => D::ImageRgba32F(reserved(decoder)?),
        _ => DynamicImage::from_decoder(decoder)?,
    })
}

/// The decoder's pixels as `P`, in an array made by [`budget::try_filled`].
fn reserved<P>(decoder: impl ImageDecoder) -> Result<ImageBuffer<P, Vec<P::Subpixel>>, DecodeFailure>
where
    P: Pixel,
    P::Subpixel: bytemuck::Pod,
{
    let (width, height) = decoder.dimensions();
    let bytes = usize::try_from(decoder.total_bytes()).unwrap_or(usize::MAX);
    let what = || format!("decoding this {width}×{height} image");
    let mut raw = budget::try_filled(what, bytes / size_of::<P::Subpixel>(), bytemuck::Zeroable::zeroed())?;
    decoder.read_image(bytemuck::cast_slice_mut(&mut raw))?;
    ImageBuffer::from_raw(width, height, raw).ok_or_else(|| {
        let limit = image::error::LimitErrorKind::DimensionError;
        DecodeFailure::Image(image::ImageError::Limits(image::error::LimitError::from_kind(limit)))
    })
}

/// How one texel's channels become a number in [0, 1] (after dividing by
/// the format's full value).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ChannelRead {
    /// The first channel: red, or a grey image's grey.
    First,
    /// Rec. 709 luminance of the first three channels (grey: the grey).
    Luminance,
    /// The alpha channel; 1 for an image without one.
    Alpha,
    /// Channel k of a colour image (0 red, 1 green, 2 blue); a grey image's grey.
    Nth(usize),
}

/// One plane of `image`, each texel read by `read`, straight from the
/// decoded buffer (no converted copy of the whole image) into an array
/// made by [`budget::try_vec`]; exact `k / 255` and `k / 65535`.
pub(super) fn plane(image: &DynamicImage, read: ChannelRead) -> Result<Vec<f32>, BudgetError> {
    use DynamicImage as D;
    match image {
        D::ImageLuma8(b) => texels(b.as_raw(), 1, 255.0, read),
        D::ImageLumaA8(b) => texels(b.as_raw(), 2, 255.0, read),
        D::ImageRgb8(b) => texels(b.as_raw(), 3, 255.0, read),
        D::ImageRgba8(b) => texels(b.as_raw(), 4, 255.0, read),
        D::ImageLuma16(b) => texels(b.as_raw(), 1, 65535.0, read),
        D::ImageLumaA16(b) => texels(b.as_raw(), 2, 65535.0, read),
        D::ImageRgb16(b) => texels(b.as_raw(), 3, 65535.0, read),
        D::ImageRgba16(b) => texels(b.as_raw(), 4, 65535.0, read),
        D::ImageRgb32F(b) => texels(b.as_raw(), 3, 1.0, read),
        D::ImageRgba32F(b) => texels(b.as_raw(), 4, 1.0, read),
        other => texels(other.to_rgba32f().as_raw(), 4, 1.0, read),
    }
}

/// [`plane`] over interleaved channels, `channels` per texel (1 grey,
/// 2 grey + alpha, 3 RGB, 4 RGBA), each divided by `full`.
fn texels<T: Copy + Into<f32>>(
    raw: &[T],
    channels: usize,
    full: f32,
    read: ChannelRead,
) -> Result<Vec<f32>, BudgetError> {
    let has_alpha = channels.is_multiple_of(2);
    let colour = channels >= 3;
    let texel = |t: &[T]| match read {
        ChannelRead::First => t[0].into() / full,
        ChannelRead::Luminance if colour => (0.2126 * t[0].into() + 0.7152 * t[1].into() + 0.0722 * t[2].into()) / full,
        ChannelRead::Luminance => t[0].into() / full,
        ChannelRead::Alpha if has_alpha => t[channels - 1].into() / full,
        ChannelRead::Alpha => 1.0,
        ChannelRead::Nth(k) if colour => t[k.min(2)].into() / full,
        ChannelRead::Nth(_) => t[0].into() / full,
    };
    let count = raw.len() / channels;
    budget::try_collect(|| format!("a plane of {count} texels"), raw.chunks_exact(channels).map(texel))
}
